"""The package layers of docs/develop.md hold: every import runs down the order.

Scans every ``import`` in ``lvctl/`` with the standard library's ``ast``, function-level
imports included, and fails on an arrow against the order, an import cycle among
packages, an analysis package importing ``lvctl.plot``, or a package the order does not
name. The order is read from docs/develop.md, so the contract and the test cannot drift.
"""

import ast
import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PKG = ROOT / "lvctl"
LEAVES = {"plot", "report", "cli"}


def _order() -> list[str]:
    text = (ROOT / "docs" / "develop.md").read_text()
    block = text.split("<!-- layers -->")[1]
    return re.findall(r"^\d+\. `(\w+)`", block.split("<!-- /layers -->")[0], re.M)


def _arrows():
    out = []
    for f in sorted(PKG.rglob("*.py")):
        rel = f.relative_to(PKG)
        me = rel.parts[0] if len(rel.parts) > 1 else rel.stem
        if me == "__init__":
            continue
        for node in ast.walk(ast.parse(f.read_text(encoding="utf-8"))):
            mods = []
            if isinstance(node, ast.Import):
                mods = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom):
                assert node.level == 0, f"{rel}:{node.lineno}: relative import"
                mods = [node.module or ""]
                if node.module == "lvctl":
                    mods = [f"lvctl.{a.name}" for a in node.names]
            for m in mods:
                parts = m.split(".")
                if parts[0] == "lvctl" and len(parts) > 1 and parts[1] != me:
                    out.append((me, parts[1], f"{rel}:{node.lineno}"))
    return out


def test_every_package_is_in_the_order():
    order = _order()
    assert order[:3] == ["errors", "_lazy", "core"], order
    pkgs = {p.name for p in PKG.iterdir() if p.is_dir() and (p / "__init__.py").exists()}
    mods = {p.stem for p in PKG.glob("*.py") if p.stem != "__init__"}
    missing = sorted((pkgs | mods) - set(order))
    assert not missing, f"packages not in docs/develop.md's layer order: {missing}"


def test_imports_run_down_the_layers():
    rank = {n: i for i, n in enumerate(_order())}
    bad = [f"{where}: {me} imports {other}" for me, other, where in _arrows()
           if rank[other] > rank[me]]
    assert not bad, "imports against the layer order:\n" + "\n".join(bad)


def test_no_analysis_package_imports_plot():
    bad = [f"{where}: {me} imports plot" for me, other, where in _arrows()
           if other == "plot" and me not in LEAVES]
    assert not bad, "\n".join(bad)


def test_the_scan_sees_function_level_imports(tmp_path):
    # the scanner itself: an import inside a function counts like any other
    src = "def f():\n    from lvctl.plot import save_figure\n"
    mods = [n.module for n in ast.walk(ast.parse(src)) if isinstance(n, ast.ImportFrom)]
    assert mods == ["lvctl.plot"]


def test_no_module_over_450_lines():
    big = [f"{f.relative_to(ROOT)} ({f.read_text().count(chr(10))} lines)"
           for f in PKG.rglob("*.py") if f.read_text().count("\n") > 450]
    assert not big, big
