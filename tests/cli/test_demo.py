"""``lvctl demo`` end to end (fast grids): products, and the shipped design's requirements.

The requirement limits restated here are the issue-7 ones the demo's sign-off checks
(Jang et al., Ares-I: rigid |GM| >= 6 dB, |PM| >= 30 deg at every crossover; each
bending mode gain stabilised, peak <= -6 dB, or phase stabilised, loop phase in
(-60, 60) deg; closed loop stable, the drift root of the drift-minimum law accepted).
They are re-applied to the margins the demo writes, so the tests fail when a shipped
design stops meeting them, and a deliberately degraded design must make ``lvctl demo``
exit 1 naming the failed step.
"""

from __future__ import annotations

import contextlib
import dataclasses
import io

import numpy as np
import pytest

from lvctl.cli.main import main as cli
from lvctl.io import read_table

GM_DB, PM_DEG, MODE_GAIN_DB, WINDOW_DEG = 6.0, 30.0, -6.0, 60.0


@pytest.fixture(scope="module")
def demo(tmp_path_factory):
    out = tmp_path_factory.mktemp("demo") / "demo"
    with contextlib.redirect_stdout(io.StringIO()) as o, \
            contextlib.redirect_stderr(io.StringIO()) as e:
        rc = cli(["demo", "--fast", "--out", str(out)])
    return rc, out, o.getvalue(), e.getvalue()


def _requirements_met(tab) -> np.ndarray:
    """Per slice: every requirement met, from the written margins (not the meets column)."""
    ok = (tab["stable"] == 1) & (np.abs(tab["min_abs_gm_db"]) >= GM_DB) & \
        (np.abs(tab["min_pm_deg"]) >= PM_DEG)
    for col in tab.columns:
        if col.startswith("bending_") and col.endswith("_gain_db"):
            mode = col[: -len("_gain_db")]
            phase = (tab[f"{mode}_phase_deg"] + 180.0) % 360.0 - 180.0
            ok &= (tab[col] <= MODE_GAIN_DB) | (np.abs(phase) <= WINDOW_DEG)
    return ok


def test_demo_writes_every_product(demo):
    rc, out, printed, _ = demo
    assert rc == 0
    for part in ("trajectory/pitch.csv", "autopilot/gains.csv", "filters/bending_filter.toml",
                 "stability/margins_nominal.csv", "loads/ensemble_percentiles.csv",
                 "loads/envelope.png", "pogo/vehicle_modes.csv", "winds/synthetic_profiles.png",
                 "vehicles/saturn_v_class_mass_thrust.png", "report.md"):
        assert (out / part).exists(), part
    report = (out / "report.md").read_text()
    for section in ("Pitch program", "Autopilot gain schedule", "Bending filter", "Stability",
                    "Wind loads", "POGO", "## Summary"):
        assert section in report, section
    assert "demo finished in" in printed and "worst load" in printed
    # the gain schedule written by the demo reads back
    from lvctl.autopilot import GainSchedule

    assert len(GainSchedule.from_csv(out / "autopilot" / "gains.csv").t_s) == 40


def test_demo_shipped_designs_meet_every_requirement(demo):
    rc, out, printed, err = demo
    assert rc == 0 and "requirement not met" not in err, err
    tab = read_table(out / "stability" / "margins_nominal.csv")
    assert tab.n_rows == 12  # --fast: 12 slices
    met = _requirements_met(tab)
    assert met.all(), f"slices failing the requirements: {tab['time_s'][~met]}"
    assert np.array_equal(tab["meets"] == 1, met), "the meets column follows the limits"
    assert np.all(tab["n_failures"] == 0)
    g = read_table(out / "stability" / "guidance.csv")
    assert g.n_rows >= 1 and np.all(g["stable"] == 1) and np.all(g["spectral_radius"] < 1)
    assert np.all(g["min_abs_gm_db"] >= GM_DB) and np.all(g["min_pm_deg"] >= PM_DEG)
    report = (out / "report.md").read_text()
    assert "## Stability (requirement not met)" not in report
    assert "Requirements not met (nominal): none." in report
    # the baffled-tank design is signed off beside the blended one (not in the step's ok)
    assert "co-designed for slosh damping 0.02) meets every requirement on these slices" \
        in report
    assert any(line.split()[:3] == ["requirements", "met", "yes"]
               for line in printed.splitlines())


def test_degraded_design_fails_the_demo_naming_the_step(tmp_path, capsys, monkeypatch):
    """The shipped blended design with its forward bending filter removed: the real
    sign-off step must report the failure and ``lvctl demo`` exit 1 naming it."""
    import lvctl.cli._demo.pipeline as pipeline
    from lvctl.cli._demo import steps

    def degraded_filter(ctx):
        r = steps.bending_filter(ctx)
        ff = ctx.products["filter_file"]
        ctx.products["filter_file"] = dataclasses.replace(ff, forward=())
        assert ctx.products["filter_file"].forward_filter() is None
        return r

    # the steps the sign-off needs (the schedule and stability steps fly the vehicle's
    # nominal trajectory without the pitch-program step; the bundled vehicle gets its
    # shipped design without needing one)
    monkeypatch.setattr(pipeline, "STEPS", (
        ("vehicles", steps.vehicles), ("design", steps.design), ("autopilot", steps.schedule),
        ("bending filter (forward filter removed)", degraded_filter),
        ("stability", steps.stability)))
    out = tmp_path / "d"
    assert cli(["demo", "--fast", "--out", str(out)]) == 1
    cap = capsys.readouterr()
    bad = [line for line in cap.err.splitlines() if "requirement not met" in line]
    assert len(bad) == 1 and "in step 'Stability'" in bad[0], cap.err
    assert "requirements met: NO" in bad[0]
    assert "requirements not met in: Stability" in cap.out
    report = (out / "report.md").read_text()
    assert "## Stability (requirement not met)" in report
    assert "Requirements not met (nominal): none." not in report
    tab = read_table(out / "stability" / "margins_nominal.csv")
    met = _requirements_met(tab)
    assert not met.all(), "without the bending filter some slice fails a requirement"
    assert np.array_equal(tab["meets"] == 1, met)


def test_demo_on_a_vehicle_file_designs_its_own_and_skips_pogo_without_a_feed(tmp_path):
    """No borrowed defaults: a vehicle file (here a copy of h1_class, five propulsion
    segments, no [nominal]) is co-designed within the demo budget, never flown with the
    Saturn design; without a feed file POGO is skipped with a note; the demo finishes."""
    from lvctl import examples
    from lvctl.cli._demo.steps.design import BUDGET_FAST
    from lvctl.design.filter_file import read_filter

    vfile = tmp_path / "my_launcher.toml"
    vfile.write_text(examples.path("h1_class").read_text())
    out, pitch = tmp_path / "demo", tmp_path / "pitch.csv"
    with contextlib.redirect_stdout(io.StringIO()) as o, \
            contextlib.redirect_stderr(io.StringIO()):
        assert cli(["optimise-pitch", str(vfile), "--n-intervals", "60", "--out",
                    str(pitch)]) == 0
        rc = cli(["demo", "--fast", "--vehicle", str(vfile), "--trajectory", str(pitch),
                  "--out", str(out)])
    assert rc in (0, 1), o.getvalue()  # 1: the demo-budget design may miss a requirement
    report = (out / "report.md").read_text()
    assert "saturn_v_filter" not in report and "no design shipped with it" in report
    ff = read_filter(out / "design" / "codesign_filter.toml")
    assert ff.design["vehicle"] == "h1_class"
    assert ff.design["slices"] == BUDGET_FAST["slices"]
    flown = read_filter(out / "filters" / "bending_filter.toml")
    assert flown.forward == ff.forward
    assert dataclasses.replace(flown.schedule, where="") == \
        dataclasses.replace(ff.schedule, where=""), "the demo flies the design it made"
    # steered flight only: the schedule ends at the core stage's burnout (then a coast)
    gains = read_table(out / "autopilot" / "gains.csv")
    v = examples.load("h1_class")
    assert abs(gains["time_s"][-1] - v.controlled_end_s) < 1e-6
    assert abs(v.controlled_end_s - v.stages[2].t_burnout_s) < 1e-12
    assert "POGO not checked" in report and not (out / "pogo").exists()
    # --trajectory: the demo flies the program given, not one of its own
    assert (out / "trajectory" / "pitch.csv").read_text() == pitch.read_text()
    assert f"given with `--trajectory {pitch}`" in report
    assert "POGO" in o.getvalue() and "not checked: no feed file" in o.getvalue()
