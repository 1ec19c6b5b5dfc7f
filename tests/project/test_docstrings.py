"""Public functions document exactly their parameters (numpydoc ``Parameters``).

For every function in a package's ``__all__`` (the packages of ``docs/api.md``): every
parameter of the signature is documented and every documented parameter exists
(``*args`` / ``**kwargs`` by name).
"""

import importlib
import importlib.util
import inspect
import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def _packages():
    spec = importlib.util.spec_from_file_location("make_api", ROOT / "docs" / "make_api.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod.PACKAGES


def _documented(doc: str) -> list[str] | None:
    m = re.search(r"\nParameters\n-{5,}\n(.*?)(\n\n[A-Z][a-z]+\n-{3,}|\Z)", "\n" + doc, re.S)
    if not m:
        return None
    names = []
    for line in m.group(1).splitlines():
        head = re.match(r"^(\*{0,2}[A-Za-z_]\w*(?:\s*,\s*\*{0,2}[A-Za-z_]\w*)*)\s*(:|$)", line)
        if head:
            names += [n.strip().lstrip("*") for n in head.group(1).split(",")]
    return names


def test_public_functions_document_their_parameters():
    bad, seen = [], set()
    for pkg in _packages():
        mod = importlib.import_module(pkg)
        for name in getattr(mod, "__all__", ()):
            obj = getattr(mod, name, None)
            if not inspect.isfunction(obj) or id(obj) in seen:
                continue
            seen.add(id(obj))
            params = list(inspect.signature(obj).parameters)
            documented = _documented(inspect.getdoc(obj) or "")
            if documented is None:
                if params:
                    bad.append(f"{pkg}.{name}: no Parameters section for {params}")
                continue
            missing = [p for p in params if p not in documented]
            stale = [d for d in documented if d not in params]
            if missing or stale:
                bad.append(f"{pkg}.{name}: undocumented {missing}, stale {stale}")
    assert len(seen) > 150, "the scan found the public functions"
    assert not bad, "\n".join(bad)


def test_the_parser_reads_numpydoc():
    doc = "Summary.\n\nParameters\n----------\na, b : float\n    Two.\n**kw\n    More.\n\n" \
          "Returns\n-------\nx : float\n"
    assert _documented(doc) == ["a", "b", "kw"]
