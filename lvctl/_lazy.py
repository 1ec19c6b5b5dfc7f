"""Lazy public namespaces: a package names its exports without importing them.

``lvctl check`` needs the vehicle schema, not python-control or matplotlib; a package
``__init__`` that imported every sub-module made each command pay for all of them
(about 3 s before it did anything). A package built with :func:`lazy_exports` imports
the sub-module that defines a name on first access (PEP 562 module ``__getattr__``),
so ``from lvctl.models import linearize`` works as before and importing
``lvctl.models.slices`` no longer imports the rest of :mod:`lvctl.models`.
"""

from __future__ import annotations

import importlib
import sys
import types

__all__ = ["lazy_exports"]


class _LazyPackage(types.ModuleType):
    """A package whose exported names win over its sub-modules of the same name.

    Importing ``lvctl.stability.margins`` makes the import system set the attribute
    ``margins`` of :mod:`lvctl.stability` to the sub-module, hiding the function
    ``margins`` it exports. Here the exported object is stored instead.
    """

    def __setattr__(self, name, value):
        exports = self.__dict__.get("_EXPORTS", {})
        if (isinstance(value, types.ModuleType) and exports.get(name) == name
                and value.__name__ == f"{self.__name__}.{name}"):
            value = getattr(value, name)
        super().__setattr__(name, value)


def lazy_exports(package: str, exports: dict[str, str]):
    """Module ``__getattr__`` and ``__dir__`` for ``package``.

    Parameters
    ----------
    package : str
        The package's ``__name__``.
    exports : dict of str to str
        Public name -> module that defines it: a sub-module of ``package`` (relative
        name) or an earlier layer (absolute ``lvctl.`` name).

    Returns
    -------
    (callable, callable)
        ``__getattr__`` and ``__dir__`` to assign in the package's ``__init__``.
    """

    def __getattr__(name: str):
        try:
            mod = exports[name]
        except KeyError:
            raise AttributeError(f"module {package!r} has no attribute {name!r}") from None
        target = mod if mod.startswith("lvctl.") else f"{package}.{mod}"
        value = getattr(importlib.import_module(target), name)
        setattr(sys.modules[package], name, value)  # later lookups skip __getattr__
        return value

    def __dir__():
        return sorted(set(exports) | set(importlib.import_module(package).__dict__))

    sys.modules[package].__class__ = _LazyPackage
    return __getattr__, __dir__
