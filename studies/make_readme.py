"""Regenerate ``studies/README.md``: every study run, its comparison printed.

Each study prints our numbers beside the paper's with the deviation and the basis of
each number (``studies/_basis.py``: reproduced, not reproduced, calibrated, input,
not comparable, no paper number); this script runs them all (``main()``), captures
what they print and the classified numbers they record, and writes the index (the
paper, what is compared, a summary of the bases) and the full classification table.

Run: ``OPENBLAS_NUM_THREADS=1 .venv/bin/python studies/make_readme.py``.
"""

from __future__ import annotations

import contextlib
import importlib.util
import io
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent

#: study module, paper, what it compares with
STUDIES = [
    ("reconstruct_saturn_v_class", "Sleeper (1966)", "appendix B mass and centre-of-mass "
     "laws; max q 670 psf; burnout 7,500 ft/s at 237,000 ft (the bundled vehicle)"),
    ("saturn_v_model", "Sleeper (1966)", "p. 17: first bending 1.2 Hz, slosh ~0.4 Hz; "
     "rigid divergence root ~ +sqrt(mu_alpha) (issue 3)"),
    ("reconstruct_uniform_beam", "Baron (1961)", "appendix A slender-body aerodynamics "
     "(the bundled uniform_beam vehicle)"),
    ("reconstruct_h1_class", "Mori (1999) and public H-I figures", "the bundled h1_class "
     "vehicle (no paper comparison)"),
    ("wind_profiles", "Mori (1999); Ryan & Scoggins (1966)", "synthetic design profiles "
     "peaking 2-15 km; 95 % ellipse; turbulence spectrum in flight time"),
    ("h1_pitch_program", "Mori (1999)", "Fig. 4: H-I pitch program, kick turn, ~90 s "
     "zero-lift turn, alpha_w ~10 deg in winter"),
    ("ryan_drift_root", "Ryan & Scoggins (1966)", "Fig. 17 drift root against alpha gain "
     "and control frequency; eq. 23 step-wind bending moments"),
    ("saturn_v_stability", "Mori (1999); Sleeper (1966)", "time-slice stability of "
     "saturn_v_class with the bending filter, 25 ms sampling, multirate guidance loop"),
    ("saturn_v_slosh_damping", "Sleeper (1966)", "lvctl's own finding, no paper number: the "
     "least slosh damping (baffles) at which saturn_v_class meets every margin, against "
     "Sleeper's p. 17 value 0.005 (an input)"),
    ("baron_shear_reversal", "Baron (1961)", "frozen against time-varying coefficients, "
     "attitude against alpha control through shear reversals (Baron: ~20 % with theta-control)"),
    ("ryan_ensembles", "Ryan & Scoggins (1966)", "99.8 % loads of unfiltered, filtered "
     "and turbulence ensembles; turbulence share; accelerometer-gain trade; synthetic "
     "profile exceedance"),
    ("sleeper_winds", "Sleeper (1966)", "autopilot loads through his six winds"),
    ("h1_pogo", "Mori (1999)", "Tables 1-2: resonant bubble frequencies, Nyquist of the "
     "H-I POGO periods"),
    ("hopkins_pogo_control", "Hopkins & Davis (1972)", "damping superposition, "
     "interaction coefficient, stable + stable = unstable, on a model built to show them"),
    ("saturn_v_pogo", "public Apollo 6 history (NASA SP-4204; not a seed paper)", "first "
     "longitudinal mode and POGO of the S-IC late in the burn"),
    ("saturn_v_flight", "Sleeper (1966); Baron (1961)", "lvctl's own flight verification, no "
     "paper number: the nonlinear closed-loop ascent of the shipped design against its "
     "program, a dispersed Monte Carlo, time-domain against frequency-domain margins, the "
     "nonlinear flight against the linear loads"),
    ("saturn_v_three_axes", "none (no seed paper treats yaw or roll)", "lvctl's own, no "
     "paper number: the yaw plane against the pitch plane (closed form), the roll axis and "
     "its gains, the engine mixing and an engine out, the sign-off of the three axes and "
     "the multi-loop disk margins"),
    ("sleeper_missing_numbers", "Sleeper (1966)", "p. 21 rigid loop 0.12 Hz / 0.35 with his "
     "gains and filter; appendix B generalized mass 108,200 - 416 t slug; p. 17 coupled slosh "
     "'near 0.4 cps' (issue 20 item 3: causes and sizes)"),
    ("baron_missing_numbers", "Baron (1961)", "Fig. 3 text theta-control frozen/varying ~20 %; "
     "Fig. 5 x = 0.3 trend with T/W at his frequency ratios 3 and 7 (issue 20 item 3: causes)"),
    ("hopkins_missing_numbers", "Hopkins & Davis (1972)", "S5 0.27 % damped by control "
     "coupling; 21 % interaction at structural gain x4; 20 % in the S7/F1 transition (issue "
     "20 item 3: why not reproducible)"),
]


def _load(name: str):
    spec = importlib.util.spec_from_file_location(name, HERE / f"{name}.py")
    mod = importlib.util.module_from_spec(spec)
    sys.modules[name] = mod
    spec.loader.exec_module(mod)
    return mod


KINDS = ("reproduced", "reproduced (statement)", "not reproduced",
         "not reproduced (statement)", "calibrated", "input", "not comparable",
         "no paper number")


def _summary(rows: list[dict]) -> str:
    """Counts of each basis and the calibrations the study's numbers rest on."""
    import _basis as B

    if not rows:
        return "no paper comparison"
    n = {k: 0 for k in KINDS}
    tags: list[str] = []
    for r in rows:
        k = B.kind(r["basis"])
        n[k + " (statement)" if r["basis"].startswith(k + " (statement)") else k] += 1
        tags += [t for t in B.tags(r["basis"]) if t not in tags]
    out = ", ".join(f"{v} {k}" for k, v in n.items() if v)
    return out + (f"; rests on: {', '.join(tags)}" if tags else "")


def _cell(text: str) -> str:
    return text.replace("|", "\\|")


def main() -> str:
    """Run every study and write the index; return its text."""
    sys.path.insert(0, str(HERE))
    import _basis as B

    runs = []
    for name, paper, what in STUDIES:
        if not (HERE / f"{name}.py").exists():
            continue
        buf = io.StringIO()
        B.ROWS.clear()
        t0 = time.perf_counter()
        with contextlib.redirect_stdout(buf):
            _load(name).main()
        dt = time.perf_counter() - t0
        runs.append((name, paper, what, dt, buf.getvalue().rstrip(), list(B.ROWS)))
        print(f"{name}: {dt:.1f} s", file=sys.stderr)
    parts = ["# Studies", "",
             "Each study sets lvctl's numbers on a bundled vehicle beside a paper's, with the "
             "deviation and the basis of every number. Several numbers agree by construction "
             "(a model input was tuned to them) or are inputs printed back: the basis says "
             "which, and only a number computed without tuning toward it, agreeing within the "
             "paper's precision, is called reproduced. This page is regenerated by "
             "`studies/make_readme.py`, which runs them all; what follows is what they "
             "printed. Every study is also run by the test suite.", "",
             "Basis of a number (`studies/_basis.py`):", "",
             "- **reproduced**: computed from the paper's data (and the stated "
             "reconstructions), nothing tuned toward it, agreeing within the paper's precision "
             "(half a unit of its last printed digit, or the tolerance printed beside it);",
             "- **not reproduced**: computed the same way, differing beyond that precision;",
             "- **calibrated: <input> tuned to <target>**: the number is the target of a "
             "tuning, or fixed by one; agreement holds by construction and tests nothing;",
             "- **input**: a number taken from the paper (or another source) and printed back;",
             "- **not comparable**: computed on synthetic or invented data that stand in for "
             "the paper's;",
             "- **no paper number**: lvctl's own result, the paper gives no digits.",
             "",
             "`[tag]` after a label names the calibrations the model under that number carries:",
             ""]
    parts += [f"- `[{t}]` {_cell(a)} tuned to {_cell(b)} ({_cell(c)})"
              for t, (a, b, c) in B.CALIBRATIONS.items()]
    parts += ["", "| study | paper | compares with | basis of its numbers |", "|---|---|---|---|"]
    for name, paper, what, _, _, rows in runs:
        parts.append(f"| [`{name}`]({name}.py) | {paper} | {what} | {_summary(rows)} |")
    parts += ["", "## Classification of every compared number", "",
              "| study | number | ours | paper | basis |", "|---|---|---|---|---|"]
    for name, _, _, _, _, rows in runs:
        for r in rows:
            parts.append(f"| `{name}` | {_cell(r['quantity'])} | {_cell(r['ours'])} | "
                         f"{_cell(r['paper'])} | {_cell(r['basis'])} |")
    for name, paper, what, dt, out, _ in runs:
        parts += ["", f"## {name}", "", f"{paper}: {what}. Ran in {dt:.1f} s.", "", "```text",
                  out, "```"]
    text = "\n".join(parts) + "\n"
    from lvctl.io import atomic_write

    with atomic_write(HERE / "README.md") as fh:
        fh.write(text)
    return text


if __name__ == "__main__":
    main()
