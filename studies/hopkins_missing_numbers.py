"""Hopkins & Davis's S5 at 0.27 % damping and their 21 % / 20 % interactions (issue 20, item 3).

Hopkins & Davis (1972) give three numbers that lvctl's representative model
(:func:`lvctl.pogo.representative_model`) does not show:

* "the second flexible mode [S5], which is normally only 0.27 percent damped due to
  control coupling" (section "Sensitivity", with fig. 19); lvctl: 0.89 % (control only),
  0.94 % (both loops);
* "a 21 percent deviation from linearity ... at four times the nominal structural gain
  in the third flexible structure mode [S6] and the first feedline mode [F1]" (fig. 21);
* "an interaction (not illustrated) of 20 percent ... in the two modes, S7 and F1" where
  F1 and S7 exchange character as the structural frequencies are lowered (fig. 22; the
  sweep points are not given).

Why they cannot be reproduced: all three are properties of H&D's 14-mode Shuttle model
(booster 256-20B with orbiter 0050), and its data are not in the seed. The natural
frequencies are "presented in table 1" and the feedline segments "in table 2"; the OCR
holds neither table, nor figs. 2-3 (the idealisation), and the mode shapes at the gimbal,
tank bottom, rate gyro and attitude reference (which set every coupling) were never
printed. lvctl's model has four flexible modes with invented shapes ([HD]).

What this study shows, on that invented model:

1. Which input sets S5's control damping, with its size: zeta_C - zeta_0 of S5 is
   proportional, to first order, to the product of S5's rate-gyro slope and its lateral
   gimbal shape divided by its generalised mass (the control loop's modal gain): -0.12
   points in lvctl, -0.73 in H&D. The factor on the rate-gyro slope that gives H&D's 0.27 %
   (x5.32; x5.63 on the gimbal shape) is solved for; it is a calibration and is labelled so.
2. That this calibration breaks another of H&D's statements: with S5 at 0.27 % the
   baseline interaction coefficient of S5 is -1.17, far beyond H&D's "all ... 0.03 or
   less": the invented shapes cannot carry both numbers through either input, so the
   0.27 % is not a missing tuning but missing data.
3. The 21 % and 20 % on the nominal model: structural gain x4 (mode shapes scaled, i.e.
   generalised masses divided by 16) wrecks the invented model (|IC| 2.8 already at x3),
   and the structural frequencies scaled until S7 meets F1 give 0.17 at the exchange when
   all are scaled (H&D's procedure), 0.05 when S7 alone is; all are printed beside H&D's
   as "not comparable".

References
----------
Hopkins, A. S. & Davis, W. F., "Interaction of the Space Shuttle control system with
pogo", NASA (1972): eq. 25-27; section "Sensitivity" (figs. 19, 21, 22); "Baseline"
(interaction coefficients "0.03 or less").
"""

from __future__ import annotations

import sys
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np
from scipy.optimize import brentq

sys.path.insert(0, str(Path(__file__).resolve().parent))  # studies/_basis.py
import _basis as B  # noqa: E402

from lvctl.pogo import interaction_table, representative_model, sweep
from lvctl.pogo.coupled import CoupledModel

#: H&D section "Sensitivity": S5 "normally only 0.27 percent damped due to control coupling"
HD_S5_ZETA = 0.0027
#: H&D "Baseline": "all interaction coefficients were 0.03 or less"
HD_BASELINE_IC = 0.03
#: H&D fig. 21 text: 21 % at four times the nominal structural gain (S6, F1)
HD_IC_STRUCT_GAIN = 0.21
#: H&D fig. 22 text: 20 % in S7 and F1 in the transition region
HD_IC_TRANSITION = 0.20


def scale_mode(model: CoupledModel, name: str, **factors: float) -> CoupledModel:
    """A copy with fields of mode ``name`` multiplied by the given factors."""
    return replace(model, modes=tuple(
        replace(m, **{k: getattr(m, k) * f for k, f in factors.items()}) if m.name == name
        else m for m in model.modes))


def structural_gain(model: CoupledModel, gain: float) -> CoupledModel:
    """Every mode shape scaled by ``gain`` (H&D fig. 21, "scaling the mode shapes").

    With the modal coordinate rescaled this is the same system with each generalised
    mass (and the aerodynamic stiffness of the rigid mode) divided by ``gain**2``.
    """
    return replace(model, modes=tuple(
        replace(m, generalized_mass_kg=m.generalized_mass_kg / gain**2,
                aero_stiffness=m.aero_stiffness / gain**2) for m in model.modes))


@dataclass(frozen=True)
class HopkinsMissingResult:
    """What the study found (see module docstring)."""

    s5_zeta_c: float
    s5_zeta_pc: float
    s5_control_shift: float
    sensitivity: dict
    gyro_factor: float
    gimbal_factor: float
    calibrated_ic_s5: float
    calibrated_max_abs_ic: float
    calibrated_half_damping_s5: float
    gain4_ic: dict
    gain3_max_abs_ic: float
    transition_factor: np.ndarray
    transition_ic_s7: np.ndarray
    transition_ic_f1: np.ndarray
    transition_max_abs_ic: float
    transition_all_max_abs_ic: float


def main() -> HopkinsMissingResult:
    model = representative_model()
    base = interaction_table(model).row("S5")
    print(B.calibrations_line("HD"))
    shift = base["zeta_c"] - base["zeta_0"]
    b1 = B.record("H&D: S5 damping, both loops [%]", f"{100 * base['zeta_pc']:.2f}", "0.27",
                  B.compare(100 * base["zeta_pc"], 0.27, 0.005, after="HD"))
    print(f"S5 (second flexible mode) damping: control only {100 * base['zeta_c']:.3f} %, both "
          f"loops {100 * base['zeta_pc']:.3f} %; H&D 0.27 % (deviation "
          f"{100 * base['zeta_pc'] - 0.27:+.2f} points); control shifts it by "
          f"{100 * shift:+.3f} points, H&D by about {100 * (HD_S5_ZETA - 0.01):+.2f}; "
          f"basis: {b1}")

    # 1. sensitivity of S5's control-only damping to each invented S5 input (x2)
    print("\nSensitivity of S5's control-only damping shift to its invented inputs (x2 each):")
    sens = {}
    for field in ("rot_rate_gyro", "lateral_gimbal", "rot_attitude", "generalized_mass_kg",
                  "axial_gimbal", "axial_tank", "lateral_feedline"):
        r = interaction_table(scale_mode(model, "S5", **{field: 2.0})).row("S5")
        sens[field] = (r["zeta_c"] - r["zeta_0"]) / shift
        print(f"  {field:20s} x2: control shift x{sens[field]:6.3f}")
    print("  (the shift follows the rate-gyro slope times the gimbal shape over the mass; "
          "attitude and axial shapes move it by 20 % or less)")

    def solve(field: str) -> float:
        return brentq(lambda k: interaction_table(scale_mode(model, "S5", **{field: k}))
                      .row("S5")["zeta_pc"] - HD_S5_ZETA, 1.0, 10.0, xtol=1e-10)

    kg, kz = solve("rot_rate_gyro"), solve("lateral_gimbal")
    cal_model = scale_mode(model, "S5", rot_rate_gyro=kg)
    cal = interaction_table(cal_model)
    cs5 = cal.row("S5")
    cal_max = float(np.max(np.abs(cal.ic)))
    half = interaction_table(replace(cal_model, modes=tuple(
        replace(m, damping=m.damping / 2) if m.freq_hz > 0 else m
        for m in cal_model.modes))).row("S5")["zeta_pc"]
    lab = "calibrated: S5 rate-gyro slope tuned to H&D's 0.27 % (this study, on [HD])"
    B.record("H&D: S5 at 0.27 %: S5 rate-gyro slope factor needed", f"x{kg:.3f}",
             "(their shapes absent)", lab)
    print(f"\nS5 reaches 0.27 % with its rate-gyro slope x{kg:.3f} (or its gimbal shape "
          f"x{kz:.3f}): {100 * cs5['zeta_pc']:.3f} %; basis: {lab}")
    bc = B.record("H&D: baseline |IC| of S5 with S5 at 0.27 %", f"{abs(cs5['ic']):.3f}",
                  "<= 0.03", B.statement(abs(cs5["ic"]) <= HD_BASELINE_IC, after="HD")
                  + " (after the S5 calibration)")
    print(f"with that calibration the baseline IC of S5 is {cs5['ic']:+.3f} (control only "
          f"{100 * cs5['zeta_c']:.3f} %, pogo only {100 * cs5['zeta_p']:.3f} %, linear "
          f"{100 * cs5['zeta_linear']:.3f} %, both {100 * cs5['zeta_pc']:.3f} %), max |IC| "
          f"{cal_max:.3f}; H&D 'all 0.03 or less': basis: {bc}")
    print("  -> the invented shapes cannot give S5 0.27 % and the baseline superposition at "
          "once; H&D's mode shapes (absent from the seed) are what fixes both")
    bh = B.record("H&D: S5 unstable at half structural damping (after calibration)",
                  f"{100 * half:+.3f} %", "'control instability'",
                  lab + ("; unstable, as H&D say, by superposition: 0.27 - 0.5 < 0" if half < 0
                             else "; stable, unlike H&D"))
    print(f"calibrated model, structural damping halved: S5 {100 * half:+.3f} % (H&D: "
          f"'reducing structural damping produces a control instability with' S5); "
          f"basis: {bh}")

    # 3. the 21 % and 20 % on the nominal invented model
    nc = B.not_comparable("invented model, H&D's modal data absent", after="HD")
    t4 = interaction_table(structural_gain(model, 4.0))
    g4 = {n: float(t4.row(n)["ic"]) for n in ("S6", "F1")}
    g3 = float(np.max(np.abs(interaction_table(structural_gain(model, 3.0)).ic)))
    B.record("H&D: IC at structural gain x4 (S6 / F1)",
             f"{g4['S6']:+.2f} / {g4['F1']:+.2f}", "0.21", nc)
    print(f"\nstructural gain x4 (all shapes x4): IC S6 {g4['S6']:+.3f}, F1 {g4['F1']:+.3f}; "
          f"H&D 21 % there and nothing significant below; ours max |IC| already "
          f"{g3:.2f} at x3; basis: {nc}")
    fac = np.linspace(0.28, 0.40, 25)
    sweeps = {"all": sweep(model, "structure_freq", fac),
              "S7 only": sweep(model, "structure_freq", fac, mode="S7")}
    tmax = {}
    for key, sw in sweeps.items():
        i7, i1 = sw.names.index("S7"), sw.names.index("F1")
        # the exchange: the grid points either side of the sign change of f_S7 - f_F1
        k = int(np.flatnonzero(np.diff(np.sign(sw.freq_hz[:, i7] - sw.freq_hz[:, i1])))[0])
        at = np.abs(sw.ic[k:k + 2][:, [i7, i1]])
        tmax[key] = float(at.max())
        edge = float(np.max(np.abs(sw.ic[:, [i7, i1]])))
        what = ("all structural frequencies scaled (H&D's procedure)" if key == "all"
                else "S7 alone scaled (F1 meets S7 without S4-S6 moving)")
        B.record(f"H&D: IC where S7 and F1 exchange character, {what}",
                 f"|IC| {tmax[key]:.3f} at the exchange", "0.20", nc)
        print(f"{what}, x{fac[0]:.2f}..x{fac[-1]:.2f}: coupled S7 {sw.freq_hz[0, i7]:.2f}-"
              f"{sw.freq_hz[-1, i7]:.2f} Hz, F1 {sw.freq_hz[0, i1]:.2f}-{sw.freq_hz[-1, i1]:.2f} "
              f"Hz; exchange between x{fac[k]:.3f} and x{fac[k + 1]:.3f}: |IC| S7 "
              f"{at[0, 0]:.3f} -> {at[1, 0]:.3f}, F1 {at[0, 1]:.3f} -> {at[1, 1]:.3f} (largest "
              f"{tmax[key]:.3f}; {edge:.3f} anywhere on the sweep); H&D 0.20; basis: {nc}")
    print("  (on H&D's procedure the size is of their order, in both modes, which shows the "
          "kind of effect, not their number: the model is invented, and H&D give no sweep "
          "points; away from the exchange the IC depends on where the sweep ends)")
    sw = sweeps["S7 only"]
    i7, i1 = sw.names.index("S7"), sw.names.index("F1")
    ic7, ic1 = sw.ic[:, i7], sw.ic[:, i1]
    return HopkinsMissingResult(
        s5_zeta_c=base["zeta_c"], s5_zeta_pc=base["zeta_pc"], s5_control_shift=shift,
        sensitivity=sens, gyro_factor=kg, gimbal_factor=kz, calibrated_ic_s5=cs5["ic"],
        calibrated_max_abs_ic=cal_max, calibrated_half_damping_s5=half, gain4_ic=g4,
        gain3_max_abs_ic=g3, transition_factor=fac, transition_ic_s7=ic7,
        transition_ic_f1=ic1, transition_max_abs_ic=tmax["S7 only"],
        transition_all_max_abs_ic=tmax["all"])


if __name__ == "__main__":
    main()
