"""Optimiser kernels that do not depend on the numbers, and a safe disk cache.

Checked against: closed forms (a cubic reproduced by its own spline), the unpadded
table (padding changes nothing), the virtual machine (same optimum to 1e-9), and the
cache's own rules (checksum, folder ownership and mode, bounded compile, nothing left
by a stopped compile). The cold-cache CLI run is what a newcomer meets.
"""

import os
import shutil
import stat
import subprocess
import sys
from pathlib import Path

import casadi as ca
import numpy as np
import pytest

from lvctl.io import read_table, write_table
from lvctl.models.ascent import ascent_model
from lvctl.core.interp import smooth_table
from lvctl.core.tables import hermite_table
from lvctl.trajectory import AscentOptions, optimise_ascent
from lvctl.trajectory import kernel_cache as C
from lvctl.trajectory import kernels as K
from lvctl.vehicle import load_vehicle

HAVE_CC = shutil.which(os.environ.get("CC", "cc")) is not None
needs_cc = pytest.mark.skipif(not HAVE_CC, reason="no C compiler: kernels stay in the VM")
ROOT = Path(__file__).resolve().parents[2]


def _wind(n, seed=0):
    rng = np.random.default_rng(seed)
    alt = np.concatenate([[0.0], np.sort(rng.uniform(100.0, 30_000.0, n - 1))])
    return alt, 25.0 * np.sin(alt / 4000.0) + rng.normal(0.0, 1.5, n)


def _jet(n, seed=0):
    """A smooth jet-stream headwind on ``n`` rows (one per seed): a wind the optimiser flies."""
    alt = np.linspace(0.0, 28_000.0, n)
    return alt, -(15.0 + seed) * np.exp(-(((alt - 11_000.0) / 4000.0) ** 2))


def test_hermite_table_reproduces_a_cubic_exactly():
    # a not-a-knot cubic spline through samples of a cubic is that cubic (closed form)
    x = np.array([0.0, 0.7, 1.1, 2.9, 3.0, 5.5])
    p = np.poly1d([0.3, -1.2, 0.5, 2.0])
    tab = hermite_table("cubic", x, p(x), method="cubic", extrapolate="linear")
    xs = np.linspace(0.0, 5.5, 301)
    f = tab.function()
    got = np.asarray(f(xs.reshape(1, -1))).ravel()
    assert np.max(np.abs(got - p(xs))) < 1e-9, "closed form: the cubic itself"
    h = ca.MX.sym("h")
    d2 = ca.Function("d2", [h], [ca.hessian(f(h), h)[0]])
    assert abs(float(d2(2.0)) - p.deriv(2)(2.0)) < 1e-9, "second derivative of the cubic"
    # linear extrapolation along the end slopes
    assert abs(float(f(7.0)) - (p(5.5) + p.deriv()(5.5) * 1.5)) < 1e-9


def test_hermite_table_equals_smooth_table_and_padding_changes_nothing():
    alt, w = _wind(281)
    ref = smooth_table("w", alt, w, method="pchip", extrapolate="constant")
    tab = hermite_table("w", alt, w, method="pchip")
    xs = np.linspace(-500.0, 31_000.0, 2001)
    a = np.asarray(tab.function()(xs.reshape(1, -1))).ravel()
    b = np.asarray(ref(xs.reshape(1, -1))).ravel()
    assert np.max(np.abs(a - b)) < 1e-12, "same piecewise cubic as the if_else table"
    from lvctl.core.tables import hermite_eval

    h = ca.MX.sym("h")
    padded = ca.Function("p", [h], [hermite_eval(h, *tab.inputs(1024), k=1)])
    c = np.asarray(padded(xs.reshape(1, -1))).ravel()
    assert np.array_equal(a, c), "padding to a capacity changes no bit"
    jac = ca.Function("j", [h], [ca.jacobian(tab.function()(h), h)])
    jref = ca.Function("jr", [h], [ca.jacobian(ref(h), h)])
    inside = xs[(xs > 0.0) & (xs < alt[-1])][::17]
    assert max(abs(float(jac(v)) - float(jref(v))) for v in inside) < 1e-12


def test_structure_does_not_depend_on_vehicle_or_wind():
    keys = set()
    for name, n in (("saturn_v_class", 6), ("h1_class", 281), ("uniform_beam", 500)):
        model = ascent_model(load_vehicle(name), wind=_wind(n, seed=n))
        keys.add(K.kernel_structure(model).key())
    assert len(keys) == 1, "one library for three vehicles and three winds"
    big = ascent_model(load_vehicle("saturn_v_class"), wind=_wind(700))
    assert K.kernel_structure(big).wind_capacity == 1024, "a longer wind doubles capacity"


@needs_cc
def test_new_wind_on_known_structure_never_compiles_and_matches_vm():
    veh = load_vehicle("saturn_v_class")
    alt, w = _jet(281, seed=3)
    kern = K.shooting_kernels(ascent_model(veh), veh.liftoff_mass_kg)  # the session library
    assert kern.compiled
    libs = sorted(C.cache_dir().glob("lvk_*.so"))
    opts = dict(n_intervals=60)
    sol_c = optimise_ascent(veh, wind=(alt, w), options=AscentOptions(**opts))
    assert sol_c.stats["kernels"] in ("memory", "cache"), "a new wind loads, never compiles"
    assert sorted(C.cache_dir().glob("lvk_*.so")) == libs, "nothing new in the cache"
    sol_v = optimise_ascent(veh, wind=(alt, w),
                            options=AscentOptions(compile_kernels=False, **opts))
    assert sol_v.stats["kernels"] == "virtual machine"
    dm = abs(sol_c.final["mass_kg"] - sol_v.final["mass_kg"]) / sol_v.final["mass_kg"]
    assert dm < 1e-9, f"compiled and VM optima differ by {dm:.2e} (same mathematics)"
    for k, v in sol_v.times.items():
        assert abs(sol_c.times[k] - v) < 1e-6, k


@needs_cc
def test_checksum_mismatch_is_not_loaded(tmp_path):
    veh = load_vehicle("h1_class")
    K.shooting_kernels(ascent_model(veh), veh.liftoff_mass_kg)
    lib = next(p for p in C.cache_dir().glob("lvk_*.so")  # the optimiser's library
               if not p.name.startswith(("lvk_flight_", "lvk_lateral_")))
    copy = tmp_path / lib.name
    shutil.copy(lib, copy)
    shutil.copy(lib.with_suffix(".sha256"), copy.with_suffix(".sha256"))
    assert C.load_library(copy, K._NAMES) is not None, "an intact copy loads"
    with open(copy, "r+b") as fh:  # one byte changed after the checksum was recorded
        fh.seek(100)
        b = fh.read(1)
        fh.seek(100)
        fh.write(bytes([b[0] ^ 0xFF]))
    assert C.load_library(copy, K._NAMES) is None, "a changed library is refused"
    copy.with_suffix(".sha256").unlink()
    assert C.load_library(copy, K._NAMES) is None, "a library without its checksum is refused"


def test_folder_writable_by_others_is_refused(tmp_path):
    folder = tmp_path / "cache"
    folder.mkdir(mode=0o700)
    assert C.folder_problem(folder) == ""
    folder.chmod(0o777)
    assert "writable by others" in C.folder_problem(folder)
    folder.chmod(stat.S_IRWXU | stat.S_IWGRP)
    assert "writable by others" in C.folder_problem(folder)


def test_safe_cache_refusal_runs_in_vm_with_a_note(tmp_path, monkeypatch, capsys):
    folder = tmp_path / "shared"
    folder.mkdir()
    folder.chmod(0o777)
    monkeypatch.setenv("LVCTL_CACHE_DIR", str(folder))
    monkeypatch.setattr(K, "_memo", {})
    veh = load_vehicle("saturn_v_class")
    kern = K.shooting_kernels(ascent_model(veh), veh.liftoff_mass_kg)
    assert not kern.compiled and "writable by others" in kern.note
    assert "virtual machine" in capsys.readouterr().err
    assert list(folder.iterdir()) == [], "nothing written into an unsafe folder"


@needs_cc
def test_compile_past_the_time_limit_leaves_nothing(tmp_path, monkeypatch):
    folder = tmp_path / "cache"
    folder.mkdir(mode=0o700)
    monkeypatch.setenv("LVCTL_COMPILE_TIMEOUT_S", "0.3")
    st = K.KernelStructure("bspline", 512, 64)
    lib, why = C.compile_library(K._parametric(st), st.key(), folder)
    assert lib is None and "LVCTL_COMPILE_TIMEOUT_S" in why
    assert list(folder.iterdir()) == [], "a stopped compile leaves nothing"


def test_generated_code_over_the_size_limit_is_abandoned(tmp_path, monkeypatch):
    folder = tmp_path / "cache"
    folder.mkdir(mode=0o700)
    monkeypatch.setenv("LVCTL_KERNEL_MAX_C_BYTES", "1000")
    monkeypatch.setenv("CC", sys.executable)  # never run: the size check comes first
    st = K.KernelStructure("bspline", 512, 64)
    lib, why = C.compile_library(K._parametric(st), st.key(), folder)
    assert lib is None and "LVCTL_KERNEL_MAX_C_BYTES" in why
    assert list(folder.iterdir()) == []


@needs_cc
def test_cold_cache_cli_optimise_pitch_with_a_new_wind(tmp_path):
    # what a newcomer meets: an empty cache, compilation on, a wind never seen
    alt, w = _jet(281, seed=11)
    wind = tmp_path / "wind.csv"
    write_table(wind, {"altitude_m": alt, "wind_m_s": w})
    env = dict(os.environ, LVCTL_CACHE_DIR=str(tmp_path / "cold"), LVCTL_COMPILE_KERNELS="1")
    cmd = [sys.executable, "-m", "lvctl.cli.main", "optimise-pitch", "saturn_v_class",
           "--wind", str(wind), "--out", str(tmp_path / "pitch.csv")]
    run = subprocess.run(cmd, env=env, capture_output=True, text=True, timeout=300, cwd=ROOT)
    assert run.returncode == 0, run.stderr
    assert "compiling the optimiser kernels once" in run.stderr
    libs = list((tmp_path / "cold").glob("lvk_*.so"))
    assert len(libs) == 1 and libs[0].with_suffix(".sha256").exists()
    assert not [p for p in (tmp_path / "cold").iterdir() if p.name.startswith(".")], \
        "no temporary build folder left"
    # the same wind on the now warm cache: loads, compiles nothing, the same optimum
    cold = read_table(tmp_path / "pitch.csv")
    run2 = subprocess.run(cmd, env=env, capture_output=True, text=True, timeout=300, cwd=ROOT)
    assert run2.returncode == 0, run2.stderr
    assert "compiling" not in run2.stderr
    warm = read_table(tmp_path / "pitch.csv")
    for col in ("time_s", "altitude_m", "pitch_rate_cmd_deg_s", "mass_kg"):
        a, b = np.asarray(cold[col]), np.asarray(warm[col])
        assert np.max(np.abs(a - b)) <= 1e-9 * max(1.0, np.max(np.abs(a))), col
    # a wind never seen: still nothing compiled
    write_table(wind, {"altitude_m": alt, "wind_m_s": 0.5 * w})
    run3 = subprocess.run(cmd, env=env, capture_output=True, text=True, timeout=300, cwd=ROOT)
    assert run3.returncode == 0 and "compiling" not in run3.stderr, run3.stderr
    assert len(list((tmp_path / "cold").glob("lvk_*.so"))) == 1


@needs_cc
def test_cold_cache_demo_pitch_program_step(tmp_path):
    # the README's first command meets this step first: empty cache, compilation on
    code = (
        "import sys, time\n"
        "from pathlib import Path\n"
        "from lvctl.cli._demo.common import Context\n"
        "from lvctl.cli._demo.steps.trajectory import trajectory\n"
        "from lvctl.vehicle import load_vehicle\n"
        "ctx = Context('saturn_v_class', Path(sys.argv[1]))\n"
        "ctx.products['vehicle'] = load_vehicle('saturn_v_class')\n"
        "t = time.perf_counter(); trajectory(ctx)\n"
        "print(ctx.products['ascent'].stats['kernels'], time.perf_counter() - t)\n")
    env = dict(os.environ, LVCTL_CACHE_DIR=str(tmp_path / "cold"), LVCTL_COMPILE_KERNELS="1")
    run = subprocess.run([sys.executable, "-c", code, str(tmp_path / "out")], env=env,
                         capture_output=True, text=True, timeout=300, cwd=ROOT)
    assert run.returncode == 0, run.stderr
    kind, seconds = run.stdout.split()
    assert kind == "compiled", "an empty cache: this run built the library"
    assert (tmp_path / "out" / "trajectory" / "pitch.csv").exists()
