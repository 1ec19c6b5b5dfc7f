"""Options objects: one frozen dataclass per public function with many settings.

A function takes ``options`` (its dataclass, defaults named once there) and, for
convenience, any of its fields as keywords that override it::

    codesign(vehicle, t, template=tpl, space=space, options=CodesignOptions(maxiter=80))
    codesign(vehicle, t, template=tpl, space=space, maxiter=80)          # the same

:func:`resolve_options` builds the effective object and names an unknown keyword.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any, TypeVar

from lvctl.errors import InputError

__all__ = ["resolve_options", "require_int", "require_real"]

T = TypeVar("T")


def resolve_options(cls: type[T], options: T | None, changes: dict[str, Any], *,
                    where: str) -> T:
    """``options`` (default ``cls()``) with the fields in ``changes`` replaced.

    Parameters
    ----------
    cls : dataclass type
        The options class.
    options : cls or None
    changes : dict
        Keyword overrides of fields of ``cls``.
    where : str
        The function's name, for messages.

    Returns
    -------
    cls instance

    Raises
    ------
    InputError
        ``options`` is not a ``cls``; a keyword is not a field of ``cls``; a value
        fails the class's own checks.
    """
    if options is None:
        options = cls()
    elif not isinstance(options, cls):
        raise InputError(f"{where}: options={options!r} is not a {cls.__name__}")
    if changes:
        names = [f.name for f in dataclasses.fields(cls)]
        bad = sorted(set(changes) - set(names))
        if bad:
            raise InputError(f"{where}: unknown option(s) {bad}; {cls.__name__} has "
                             f"{names}")
        options = dataclasses.replace(options, **changes)
    return options


def require_int(where: str, name: str, value, lo: int | None = None) -> None:
    """Raise :class:`InputError` unless ``value`` is an integer (not a bool) ``>= lo``."""
    if not isinstance(value, int) or isinstance(value, bool) or (lo is not None and value < lo):
        raise InputError(f"{where}: {name}={value!r} must be an integer"
                         + ("" if lo is None else f" >= {lo}"))


def require_real(where: str, name: str, value, *, lo: float | None = None,
                 strict: bool = False) -> None:
    """Raise :class:`InputError` unless ``value`` is a finite number (``>`` or ``>= lo``)."""
    ok = isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)
    if ok and lo is not None:
        ok = value > lo if strict else value >= lo
    if not ok:
        raise InputError(f"{where}: {name}={value!r} must be finite"
                         + ("" if lo is None else f" and {'>' if strict else '>='} {lo:g}"))
