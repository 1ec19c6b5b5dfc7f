"""The package layers of docs/develop.md hold: every import runs down the order.

Scans every ``import`` in ``lvctl/`` with the standard library's ``ast``, function-level
imports included, and fails on an arrow against the order, an import cycle among
packages, an analysis package importing ``lvctl.plot``, or a package the order does not
name. The order is read from docs/develop.md, so the contract and the test cannot drift.

An ``lvctl`` import inside a function needs a reason to be there (the package cycles it
once dodged are gone): each one is listed in ``FUNCTION_LEVEL_IMPORTS`` with its reason,
and any other fails ``test_function_level_imports_are_listed``.
"""

import ast
import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
PKG = ROOT / "lvctl"
LEAVES = {"plot", "report", "cli"}


def _order() -> list[str]:
    text = (ROOT / "docs" / "develop.md").read_text()
    block = text.split("<!-- layers -->")[1]
    return re.findall(r"^\d+\. `(\w+)`", block.split("<!-- /layers -->")[0], re.M)


def _imported(node: ast.Import | ast.ImportFrom) -> list[str]:
    """The modules an import statement names (``from lvctl import x`` names ``lvctl.x``)."""
    if isinstance(node, ast.Import):
        return [a.name for a in node.names]
    if node.module == "lvctl":
        return [f"lvctl.{a.name}" for a in node.names]
    return [node.module or ""]


def _arrows():
    out = []
    for f in sorted(PKG.rglob("*.py")):
        rel = f.relative_to(PKG)
        me = rel.parts[0] if len(rel.parts) > 1 else rel.stem
        if me == "__init__":
            continue
        for node in ast.walk(ast.parse(f.read_text(encoding="utf-8"))):
            if not isinstance(node, (ast.Import, ast.ImportFrom)):
                continue
            assert getattr(node, "level", 0) == 0, f"{rel}:{node.lineno}: relative import"
            for m in _imported(node):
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


# -- function-level imports ----------------------------------------------------------------
# Every ``lvctl`` import inside a function, keyed "path:imported module" (one entry covers
# every such import of that module in that file), with the reason it is not at the top of
# its module. Reasons: it defers a heavy third-party package (casadi, python-control,
# which also imports matplotlib and scipy, cvxpy, matplotlib, dask, scipy) that the
# module does not otherwise load; or it keeps a module that `lvctl --help` imports light.
# "pending hoist" marks imports that could move to the top (no cycle, nothing heavy) in
# packages that were being edited when the list was made: hoist them and drop the entry.
_CTRL = "python-control (and the matplotlib and scipy it imports)"
_HELP = "lvctl --help imports every cmd_* module; this keeps it from loading "
_STEP = "the demo step loads its own dependencies when it runs: defers "
_PENDING = "pending hoist (cli/ was being edited): "
_LOADED = _PENDING + "already loaded by `import lvctl`, no cycle"

FUNCTION_LEVEL_IMPORTS = {
    # env, loads, models, plot, pogo: a module whose light parts have light users
    "lvctl/env/atmosphere.py:lvctl.core.interp":
        "defers scipy.interpolate (core.interp) to atmosphere_function(); us76() is numpy "
        "(models.flight, lvctl check)",
    "lvctl/loads/equations.py:lvctl.modes":
        "defers scipy.linalg (modes.fem) to bending_partials(); the axial-load helpers "
        "(loads.model imports them) are numpy",
    "lvctl/loads/model.py:lvctl.env.wind":
        "defers scipy.stats (env.wind.ensemble) to LoadModel.alpha_w(); the module keeps "
        "scipy and control out of its import (see LoadModel.statespace)",
    "lvctl/loads/model.py:lvctl.autopilot":
        f"defers {_CTRL} and cvxpy (autopilot.law, autopilot.schedule) to load_model()",
    "lvctl/loads/model.py:lvctl.models":
        f"defers casadi and {_CTRL} (models.linearize) to load_model()",
    "lvctl/loads/model.py:lvctl.signoff.vehicle_loops":
        f"defers {_CTRL} (closed_loops) to load_model()",
    "lvctl/loads/vertical.py:lvctl.models.ascent":
        "defers casadi to vertical_rise(); sleeper_autopilot() does not need it",
    "lvctl/loads/vertical.py:lvctl.trajectory.simulate":
        "defers casadi and scipy.integrate to vertical_rise(); sleeper_autopilot() does not "
        "need them",
    "lvctl/loads/vertical.py:lvctl.autopilot":
        f"defers {_CTRL} to sleeper_autopilot(); vertical_rise() does not need it",
    "lvctl/loads/vertical.py:lvctl.filters":
        f"defers {_CTRL} to sleeper_autopilot(); vertical_rise() does not need it",
    "lvctl/loads/vertical.py:lvctl.signoff.vehicle_loops":
        f"defers {_CTRL} to sleeper_autopilot(); vertical_rise() does not need it",
    "lvctl/models/flight.py:lvctl.env.atmosphere":
        "defers casadi (env.atmosphere imports it) to flight_conditions(); TrajectoryTable, "
        "read_trajectory and models.slices (lvctl check) do not need it",
    "lvctl/models/linearize.py:lvctl.models.roll":
        "cycle: lvctl.models.roll builds its LinearModels (linearize(axis='roll') defers it)",
    "lvctl/models/slices.py:lvctl.modes":
        "defers scipy.linalg (modes.fem) to beam modes and load partials; rigid slices "
        "(rigid_coefficients, n_modes=0) and modal tables are numpy",
    "lvctl/plot/loads.py:lvctl.loads.statistics":
        "defers scipy (loads.statistics -> loads.simulate) to plot_exceedance()",
    "lvctl/pogo/vehicle_modes.py:lvctl.modes":
        "defers scipy.linalg (modes.axial) to vehicle_pogo_modes(); lvctl pogo uses the "
        "module for bundled_feed_path without modes",
    # signoff (being edited when the list was made)
    "lvctl/signoff/slosh.py:lvctl.signoff.run":
        "pending hoist (signoff/ was being edited): the module's one function needs "
        "vehicle_signoff, signoff.run does not import signoff.slosh",
    "lvctl/signoff/slosh.py:lvctl.vehicle":
        "pending hoist (signoff/ was being edited): already loaded by `import lvctl`",
    # cli: the command modules
    "lvctl/cli/main.py:lvctl": _PENDING + "the parent package, already imported",
    "lvctl/cli/main.py:lvctl.cli": _PENDING + "the parent package, already imported",
    "lvctl/cli/cmd_check.py:lvctl.errors": _LOADED,
    "lvctl/cli/cmd_check.py:lvctl.vehicle": _LOADED,
    "lvctl/cli/cmd_check.py:lvctl.models.slices": _HELP + "models.slices and models.flight",
    "lvctl/cli/cmd_check.py:lvctl.models.axes": _HELP + "models.slices (the yaw plane's beam)",
    "lvctl/cli/cmd_codesign.py:lvctl.design.codesign_job": _HELP + f"casadi, cvxpy, {_CTRL}",
    "lvctl/cli/cmd_codesign.py:lvctl.design.filter_file": _HELP + f"cvxpy, {_CTRL}",
    "lvctl/cli/cmd_codesign.py:lvctl.design.options":
        _HELP + "design.options, signoff.requirements, signoff.dispersions",
    "lvctl/cli/cmd_codesign.py:lvctl.io": _PENDING + "io.atomic, already loaded by --help",
    "lvctl/cli/cmd_demo.py:lvctl.pogo.config": _HELP + "the feed-file reader (checked first)",
    "lvctl/cli/cmd_demo.py:lvctl.models": _HELP + "casadi and scipy (trajectory reader)",
    "lvctl/cli/cmd_demo.py:lvctl.cli._demo":
        _HELP + "the demo's 12 modules; tests/cli/test_demo.py patches lvctl.cli._demo.run_demo, "
        "which this import reads at call time",
    "lvctl/cli/cmd_export.py:lvctl.autopilot": _HELP + f"cvxpy, {_CTRL}",
    "lvctl/cli/cmd_export.py:lvctl.design.filter_export": _HELP + f"cvxpy, {_CTRL}",
    "lvctl/cli/cmd_export.py:lvctl.design.loop_export": _HELP + f"casadi, cvxpy, {_CTRL}",
    "lvctl/cli/cmd_export.py:lvctl.design.filter_file": _HELP + f"cvxpy, {_CTRL}",
    "lvctl/cli/cmd_export.py:lvctl.models": _HELP + f"casadi and {_CTRL} (models.linearize)",
    "lvctl/cli/cmd_export.py:lvctl.models.export": _HELP + f"{_CTRL} and scipy.io",
    "lvctl/cli/cmd_export.py:lvctl.vehicle": _LOADED,
    "lvctl/cli/cmd_filter_design.py:lvctl.autopilot": _HELP + f"cvxpy, {_CTRL}",
    "lvctl/cli/cmd_filter_design.py:lvctl.design.filter_file": _HELP + f"cvxpy, {_CTRL}",
    "lvctl/cli/cmd_filter_design.py:lvctl.design.filter_job":
        _HELP + "control, scipy and casadi (the filter search)",
    "lvctl/cli/cmd_filter_design.py:lvctl.io": _PENDING + "io.table, already loaded by --help",
    "lvctl/cli/cmd_loads.py:lvctl.models": _HELP + "casadi and scipy (trajectory reader)",
    "lvctl/cli/cmd_loads.py:lvctl.autopilot": _HELP + f"cvxpy, {_CTRL}",
    "lvctl/cli/cmd_loads.py:lvctl.design.filter_file": _HELP + f"cvxpy, {_CTRL}",
    "lvctl/cli/cmd_loads.py:lvctl.env.wind": _HELP + "scipy.stats (env.wind.ensemble)",
    "lvctl/cli/cmd_loads.py:lvctl.env.wind.measured": _HELP + "scipy (wind readers, --mean-wind)",
    "lvctl/cli/cmd_loads.py:lvctl.io": _PENDING + "io.table, io.atomic: loaded by --help",
    "lvctl/cli/cmd_loads.py:lvctl.loads": _HELP + "scipy (loads.distributed, loads.statistics)",
    "lvctl/cli/cmd_loads.py:lvctl.loads.distributed":
        _HELP + "scipy (loads.distributed -> loads.simulate); SchedulerError, not exported",
    "lvctl/cli/cmd_loads.py:lvctl.plot.loads": _HELP + "matplotlib",
    "lvctl/cli/cmd_loads.py:lvctl.vehicle": _LOADED,
    "lvctl/cli/cmd_modes.py:lvctl.models.modal_tables":
        _HELP + "models.slices and models.flight (and scipy.linalg when the modes are solved)",
    "lvctl/cli/cmd_optimise_pitch.py:lvctl.io": _PENDING + "io.table, already loaded by --help",
    "lvctl/cli/cmd_optimise_pitch.py:lvctl.plot.trajectory": _HELP + "matplotlib",
    "lvctl/cli/cmd_optimise_pitch.py:lvctl.env.wind.measured": _HELP + "scipy (wind readers)",
    "lvctl/cli/cmd_optimise_pitch.py:lvctl.trajectory": _HELP + "casadi and scipy (optimiser)",
    "lvctl/cli/cmd_optimise_pitch.py:lvctl.vehicle": _LOADED,
    "lvctl/cli/cmd_pogo.py:lvctl.examples": _LOADED,
    "lvctl/cli/cmd_pogo.py:lvctl.plot.pogo": _HELP + "matplotlib",
    "lvctl/cli/cmd_pogo.py:lvctl.pogo.config": _HELP + "pogo.config and pogo.model",
    "lvctl/cli/cmd_pogo.py:lvctl.pogo.survey": _HELP + "scipy (pogo.survey)",
    "lvctl/cli/cmd_pogo.py:lvctl.pogo.vehicle_modes": _HELP + "pogo.vehicle_modes, models.slices",
    "lvctl/cli/cmd_pogo.py:lvctl.vehicle": _LOADED,
    "lvctl/cli/cmd_schedule.py:lvctl.autopilot": _HELP + f"cvxpy, {_CTRL}",
    "lvctl/cli/cmd_schedule.py:lvctl.design.filter_file": _HELP + f"cvxpy, {_CTRL}",
    "lvctl/cli/cmd_schedule.py:lvctl.errors": _LOADED,
    "lvctl/cli/cmd_schedule.py:lvctl.io": _PENDING + "io.atomic, already loaded by --help",
    "lvctl/cli/cmd_schedule.py:lvctl.models": _HELP + "models.flight (read_trajectory)",
    "lvctl/cli/cmd_schedule.py:lvctl.plot.autopilot": _HELP + f"matplotlib, cvxpy, {_CTRL}",
    "lvctl/cli/cmd_schedule.py:lvctl.vehicle": _LOADED,
    "lvctl/cli/_flight.py:lvctl.autopilot": _HELP + f"cvxpy, {_CTRL}",
    "lvctl/cli/_flight.py:lvctl.design.filter_file": _HELP + f"cvxpy, {_CTRL}",
    "lvctl/cli/_flight.py:lvctl.vehicle": _LOADED,
    "lvctl/cli/cmd_fly.py:lvctl.errors": _LOADED,
    "lvctl/cli/cmd_fly.py:lvctl.flight.dispersions": _HELP + "casadi (flight package)",
    "lvctl/cli/cmd_fly.py:lvctl.flight.job": _HELP + f"casadi, scipy, {_CTRL} (flight)",
    "lvctl/cli/cmd_fly.py:lvctl.flight.lateral": _HELP + f"casadi, {_CTRL} (flight)",
    "lvctl/cli/cmd_fly.py:lvctl.flight.montecarlo": _HELP + "casadi (flight package)",
    "lvctl/cli/cmd_fly.py:lvctl.flight.pitch": _HELP + "casadi (flight package)",
    "lvctl/cli/cmd_fly.py:lvctl.flight.plan": _HELP + f"casadi, {_CTRL} (flight)",
    "lvctl/cli/cmd_fly.py:lvctl.loads.distributed": _HELP + "scipy (loads package)",
    "lvctl/cli/cmd_fly.py:lvctl.report.flight": _HELP + "matplotlib",
    "lvctl/cli/cmd_td_margins.py:lvctl.flight.job": _HELP + f"casadi, scipy, {_CTRL}",
    "lvctl/cli/cmd_td_margins.py:lvctl.flight.pitch": _HELP + "casadi (flight package)",
    "lvctl/cli/cmd_td_margins.py:lvctl.flight.plan": _HELP + f"casadi, {_CTRL} (flight)",
    "lvctl/cli/cmd_td_margins.py:lvctl.report.flight": _HELP + "matplotlib",
    "lvctl/cli/cmd_stability.py:lvctl.models": _HELP + "casadi and scipy (trajectory reader)",
    "lvctl/cli/_vehicle.py:lvctl.models": _HELP + "casadi and scipy (trajectory reader)",
    "lvctl/cli/_vehicle.py:lvctl.vehicle": _LOADED,
    "lvctl/cli/cmd_stability.py:lvctl.autopilot": _HELP + f"cvxpy, {_CTRL}",
    "lvctl/cli/cmd_stability.py:lvctl.design.filter_file": _HELP + f"cvxpy, {_CTRL}",
    "lvctl/cli/cmd_stability.py:lvctl.design.templates": _HELP + f"casadi, cvxpy, {_CTRL}",
    "lvctl/cli/cmd_stability.py:lvctl.errors": _LOADED,
    "lvctl/cli/cmd_stability.py:lvctl.report.signoff": _HELP + f"casadi, cvxpy, {_CTRL}",
    "lvctl/cli/cmd_stability.py:lvctl.signoff.guidance": _HELP + f"cvxpy, {_CTRL}",
    "lvctl/cli/cmd_stability.py:lvctl.signoff.run": _HELP + f"casadi, cvxpy, {_CTRL}",
    "lvctl/cli/cmd_stability.py:lvctl.signoff.axes": _HELP + f"casadi, cvxpy, {_CTRL}",
    "lvctl/cli/cmd_stability.py:lvctl.signoff.slices": _HELP + f"cvxpy, {_CTRL}",
    "lvctl/cli/cmd_stability.py:lvctl.vehicle": _LOADED,
    "lvctl/cli/cmd_wind.py:lvctl.cli": _HELP + "scipy.stats (cli._wind_actions -> env.wind)",
    "lvctl/cli/_requirements.py:lvctl.signoff.requirements":
        _HELP + "signoff.requirements (cmd_codesign and cmd_filter_design import this module)",
    "lvctl/cli/_wind_actions.py:lvctl.plot.wind": "defers matplotlib to the --plot action",
    "lvctl/cli/_types.py:lvctl.plot.common":
        _HELP + "matplotlib (figure_file runs only when a figure path is given)",
    # cli: the demo steps (lvctl demo imports every step before the first one runs)
    "lvctl/cli/_demo/steps/design.py:lvctl.design": _STEP + f"casadi, cvxpy, {_CTRL} (codesign)",
    "lvctl/cli/_demo/steps/design.py:lvctl.design.filter_file": _STEP + f"cvxpy, {_CTRL}",
    "lvctl/cli/_demo/steps/design.py:lvctl.errors": _LOADED,
    "lvctl/cli/_demo/steps/design.py:lvctl.examples": _LOADED,
    "lvctl/cli/_demo/steps/design.py:lvctl.models": _PENDING + "models.flight, no cycle",
    "lvctl/cli/_demo/steps/design.py:lvctl.vehicle": _LOADED,
    "lvctl/cli/_demo/steps/filter.py:lvctl.design.filter_file": _STEP + f"cvxpy, {_CTRL}",
    "lvctl/cli/_demo/steps/filter.py:lvctl.filters": _STEP + _CTRL,
    "lvctl/cli/_demo/steps/filter.py:lvctl.plot.common": _STEP + "matplotlib",
    "lvctl/cli/_demo/steps/filter.py:lvctl.plot.filters": _STEP + f"matplotlib, {_CTRL}",
    "lvctl/cli/_demo/steps/loads.py:lvctl.env.wind": _STEP + "scipy.stats (env.wind.ensemble)",
    "lvctl/cli/_demo/steps/loads.py:lvctl.io": _PENDING + "io.table, no cycle",
    "lvctl/cli/_demo/steps/loads.py:lvctl.loads": _STEP + "scipy (loads.simulate)",
    "lvctl/cli/_demo/steps/loads.py:lvctl.plot.loads": _STEP + "matplotlib",
    "lvctl/cli/_demo/steps/loads.py:lvctl.signoff.vehicle_loops": _STEP + f"cvxpy, {_CTRL}",
    "lvctl/cli/_demo/steps/pogo.py:lvctl.cli": _PENDING + "cmd_pogo is light, no cycle",
    "lvctl/cli/_demo/steps/pogo.py:lvctl.io": _PENDING + "io.table, no cycle",
    "lvctl/cli/_demo/steps/pogo.py:lvctl.pogo.vehicle_modes": _STEP + "scipy (pogo modes)",
    "lvctl/cli/_demo/steps/schedule.py:lvctl.autopilot": _STEP + f"cvxpy, {_CTRL}",
    "lvctl/cli/_demo/steps/schedule.py:lvctl.plot.autopilot": _STEP + f"matplotlib, {_CTRL}",
    "lvctl/cli/_demo/steps/stability.py:lvctl.design.filter_file": _STEP + f"cvxpy, {_CTRL}",
    "lvctl/cli/_demo/steps/stability.py:lvctl.design.templates": _STEP + f"casadi, {_CTRL}",
    "lvctl/cli/_demo/steps/stability.py:lvctl.examples": _LOADED,
    "lvctl/cli/_demo/steps/stability.py:lvctl.report.signoff": _STEP + f"casadi, {_CTRL}",
    "lvctl/cli/_demo/steps/stability.py:lvctl.signoff.guidance": _STEP + _CTRL,
    "lvctl/cli/_demo/steps/stability.py:lvctl.signoff.run": _STEP + f"casadi, {_CTRL}",
    "lvctl/cli/_demo/steps/stability.py:lvctl.vehicle": _LOADED,
    "lvctl/cli/_demo/steps/trajectory.py:lvctl.env.wind": _STEP + "scipy.stats (env.wind)",
    "lvctl/cli/_demo/steps/trajectory.py:lvctl.models": _PENDING + "models.flight, no cycle",
    "lvctl/cli/_demo/steps/trajectory.py:lvctl.plot.trajectory": _STEP + "matplotlib",
    "lvctl/cli/_demo/steps/trajectory.py:lvctl.trajectory": _STEP + "casadi (optimiser)",
    "lvctl/cli/_demo/steps/vehicles.py:lvctl.examples": _LOADED,
    "lvctl/cli/_demo/steps/vehicles.py:lvctl.plot": _STEP + "matplotlib",
    "lvctl/cli/_demo/steps/vehicles.py:lvctl.vehicle": _LOADED,
    "lvctl/cli/_demo/steps/winds.py:lvctl.env.wind": _STEP + "scipy.stats (env.wind)",
    "lvctl/cli/_demo/steps/winds.py:lvctl.env.wind.measured": _STEP + "scipy.stats (env.wind)",
    "lvctl/cli/_demo/steps/winds.py:lvctl.plot.common": _STEP + "matplotlib",
    "lvctl/cli/_demo/steps/winds.py:lvctl.plot.wind": _STEP + "matplotlib",
}


def _function_level_imports(tree: ast.AST) -> list[tuple[int, str]]:
    """``(line, module)`` of each ``lvctl`` import inside a function (nested ones too)."""
    out = []

    def visit(node, in_function):
        for child in ast.iter_child_nodes(node):
            if in_function and isinstance(child, (ast.Import, ast.ImportFrom)):
                out.extend((child.lineno, m) for m in _imported(child)
                           if m == "lvctl" or m.startswith("lvctl."))
            visit(child, in_function or isinstance(child, (ast.FunctionDef,
                                                           ast.AsyncFunctionDef)))

    visit(tree, False)
    return out


def _function_level_keys(files, root=ROOT) -> dict[str, list[str]]:
    """``"path:module"`` -> the ``path:line`` of each such import in ``files``."""
    found: dict[str, list[str]] = {}
    for f in files:
        rel = f.relative_to(root).as_posix()
        for line, mod in _function_level_imports(ast.parse(f.read_text(encoding="utf-8"))):
            found.setdefault(f"{rel}:{mod}", []).append(f"{rel}:{line}")
    return found


def _unlisted(found: dict[str, list[str]], listed: dict[str, str]) -> list[str]:
    return [f"{where}: {key.split(':', 1)[1]}" for key, wheres in sorted(found.items())
            if key not in listed for where in wheres]


def test_function_level_imports_are_listed():
    bad = _unlisted(_function_level_keys(sorted(PKG.rglob("*.py"))), FUNCTION_LEVEL_IMPORTS)
    assert not bad, (
        "lvctl imports inside functions that FUNCTION_LEVEL_IMPORTS (tests/project/test_layers.py) "
        "does not list: move them to the top of their module, or list them with the reason "
        "(a heavy dependency deferred, a cycle):\n" + "\n".join(bad))
    empty = [k for k, reason in FUNCTION_LEVEL_IMPORTS.items() if not reason.strip()]
    assert not empty, f"entries without a reason: {empty}"


def test_function_level_import_list_has_no_stale_entries():
    found = _function_level_keys(sorted(PKG.rglob("*.py")))
    stale = sorted(set(FUNCTION_LEVEL_IMPORTS) - set(found))
    assert not stale, ("FUNCTION_LEVEL_IMPORTS lists imports that are no longer inside a "
                       "function (hoisted or removed): drop the entries\n" + "\n".join(stale))


def test_the_function_level_scan_flags_an_unlisted_import(tmp_path):
    # the scanner itself: function, method and nested-function imports count; the module
    # level, a class body and third-party imports do not; an unlisted one is reported
    src = (
        "import lvctl.io\n"
        "from lvctl.errors import InputError\n"
        "class C:\n"
        "    from lvctl.vehicle import Vehicle\n"
        "    def m(self):\n"
        "        from lvctl import plot\n"
        "def f():\n"
        "    import numpy\n"
        "    from lvctl.models.slices import slice_data\n"
        "    def g():\n"
        "        import lvctl.loads as loads\n"
    )
    assert _function_level_imports(ast.parse(src)) == [
        (6, "lvctl.plot"), (9, "lvctl.models.slices"), (11, "lvctl.loads")]
    (tmp_path / "lvctl").mkdir()
    mod = tmp_path / "lvctl" / "mod.py"
    mod.write_text(src)
    found = _function_level_keys([mod], root=tmp_path)
    listed = {"lvctl/mod.py:lvctl.plot": "a reason", "lvctl/mod.py:lvctl.loads": "a reason"}
    assert _unlisted(found, listed) == ["lvctl/mod.py:9: lvctl.models.slices"]
