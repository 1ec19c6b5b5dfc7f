"""``lvctl demo`` end to end (fast grids)."""

from lvctl.cli.main import main as cli


def test_demo_writes_every_product(tmp_path, capsys):
    out = tmp_path / "demo"
    assert cli(["demo", "--fast", "--out", str(out)]) == 0
    printed = capsys.readouterr().out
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


def test_demo_exits_1_and_names_the_failed_requirement(tmp_path, capsys, monkeypatch):
    # the demo's exit code follows its steps' requirement checks (test above: all met)
    import lvctl.cli._demo as demo
    from lvctl.cli._demo.common import StepResult

    def fake(out, *, vehicle, fast):
        return [StepResult(name="Pitch program", lines=(), summary=(("ok", "yes"),)),
                StepResult(name="Stability", lines=(), ok=False,
                           summary=(("requirements met", "NO (see report)"),))]

    monkeypatch.setattr(demo, "run_demo", fake)
    assert cli(["demo", "--out", str(tmp_path / "d")]) == 1
    err = capsys.readouterr().err
    assert "'Stability'" in err and "requirements met: NO" in err and "Pitch" not in err
