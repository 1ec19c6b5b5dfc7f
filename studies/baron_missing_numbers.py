"""Baron's theta-control +20 % and his Fig. 5 station effect (issue 20, item 3).

``studies/baron_shear_reversal.py`` gives, on ``uniform_beam`` at T/W 1.5 and its own
frequency ratio (first bending over rigid pitch frequency, ``omega_1 / omega_p`` = 4.75):
theta-control frozen/varying +0.5 % at x = 0.5 against Baron's "about 20 percent higher"
(Fig. 3 text), and alpha-control +20.4 % at x = 0.5 but +9.5 % at x = 0.3, Fig. 5's
station ("reaching almost 20 percent" at low T/W). This study runs the same model over
Baron's own parameter values to find what moves those numbers:

* the frequency ratios 3 and 7 that Baron uses for his other T/W figure (Fig. 11; Fig. 5
  "at two frequency ratios", not legible), and T/W 1.2 / 1.5 / 2.5 / 5 (his range:
  Fig. 11 up to 5, Fig. 5 "low" to "high");
* for theta-control, the share of the aerodynamic load: Baron says it "produces negligible
  inertia loads" and shows "small response in the elastic modes", i.e. a quasi-static
  load ``~ q alpha``, with ``alpha`` close to ``alpha_w = w / V``. Frozen and varying runs
  then see the same ``q / V`` at the wind peak; a 20 % difference needs the peak where
  ``rho V`` (the quasi-static load per unit wind) is 17 % lower, and the study prints how
  far from 35,000 ft that is on the trajectory.

What it finds: lvctl's theta-control deviation stays within 6 % over every case (its load
is quasi-static, elastic share at most 0.17), so Baron's 20 % is not a parameter choice
lvctl missed. A quasi-static load sees the same ``q / V`` at the wind apex frozen or varying;
with drift relief (``alpha = (w - z') / V``) the apex load goes as ``tau / T_rise``, so the
frozen/varying ratio is bounded by ``k``, the varying over the frozen crossing time of the
reversal's rising half: k = 1.05 on every vertical rise here (T/W 1.2-5; k = 1.20 would
need V growing as h^2.35 between 30,000 and 35,000 ft, an acceleration there 3.7 times
the trajectory's; at T/W 5 the trajectory's q at 35,000 ft is Baron's own "approximately
5,000 lb per sq ft", Fig. 8 text, so its speed is his), and a drift-only
model confirms ratios of 0.95-1.02 (the lowest where the drift is so fast that the peak
leaves the apex). Baron's 1.20 is therefore inconsistent with his own description of
theta-control under the frozen construction he states, unless his lost data (Table II, the
vehicle's numerical data, is empty in the OCR; Fig. 3's T/W is not legible) or an
undescribed difference in his frozen model supply it: unexplained, with that bound.

The alpha-control deviation is a phasing effect (Baron's own explanation, text to Fig. 3)
whose sign and size change with T/W and frequency ratio, at both stations; the +20.4 % /
+9.5 % pair belongs to the default frequency ratio 4.75, not one of Baron's.

References
----------
Baron, S. (1961): text to Figs. 2, 3 and 5; list of figures (captions of Figs. 3-5);
Table II (numerical data, empty in the seed).
"""

from __future__ import annotations

import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))  # studies/
import _basis as B  # noqa: E402
import baron_shear_reversal as BSR  # noqa: E402

FT = 0.3048
#: Baron's frequency ratios omega_1 / omega_p for his T/W figure 11 (its text: 3 and 7)
RATIOS = (3.0, 7.0)
TWS = (1.2, 1.5, 2.5, 5.0)


def run_case(*, thrust_to_weight: float, freq_ratio: float | None,
             max_speed_ft_s: float = 80.0, wavelength_ft: float = 10_000.0,
             dt_s: float = 0.01) -> dict:
    """Peak M(x = 0.3, 0.5), elastic shares and alpha for both laws, frozen and varying.

    The same set-up as ``baron_shear_reversal.run_case`` (its gains, wind and frozen
    construction) with the first bending frequency set to ``freq_ratio`` times Baron's
    rigid pitch frequency (``None``: the vehicle file's).
    """
    from lvctl import examples
    from lvctl.env.wind import shear_reversal
    from lvctl.loads import load_model, simulate_batch, time_at_altitude, vertical_rise

    f1 = None if freq_ratio is None else freq_ratio * np.sqrt(BSR.OMEGA_P2) / (2 * np.pi)
    v = examples.uniform_beam(thrust_to_weight=thrust_to_weight, bending_freq_hz=f1)
    traj = vertical_rise(v, dt_s=0.25)
    h_pk, lam = 35_000 * FT, wavelength_ft * FT
    t35 = time_at_altitude(traj, h_pk)
    t_lo, t_hi = time_at_altitude(traj, h_pk - lam / 2), time_at_altitude(traj, h_pk + lam / 2)
    v35 = float(np.interp(t35, traj.t_s, traj.speed_m_s))
    t0 = np.floor(t_lo) - 2.0
    n = int(np.ceil((t_hi + 6.0 - t0) / dt_s))
    span = (t0, t0 + n * dt_s)
    prof = shear_reversal(np.linspace(0.0, 20_000.0, 8001), peak_altitude_m=h_pk,
                          wavelength_m=lam, max_speed_m_s=max_speed_ft_s * FT)
    # rising half of the reversal: varying crossing time over the frozen one (Lambda/2 / V35)
    acc = np.gradient(np.asarray(traj.speed_m_s), np.asarray(traj.t_s))
    out = {"V35_m_s": v35, "t35_s": t35, "rise_time_ratio": (t35 - t_lo) / (lam / 2 / v35),
           "q35_psf": float(np.interp(t35, traj.t_s, traj.q_Pa)) / 47.880259,
           "a35_m_s2": float(np.interp(t35, traj.t_s, acc)),
           "V_lo_over_V35": float(np.interp(t_lo, traj.t_s, traj.speed_m_s) / v35)}
    for law in ("theta", "alpha"):
        g = BSR._gains(v, traj, t35, law)
        if law == "theta":
            from lvctl.autopilot import rigid_coefficients

            out["theta_Z_alpha35"] = float(rigid_coefficients(v, traj, t_s=[t35]).Z_alpha[0])
        mv = load_model(v, gains=g, t_span=span, dt_s=dt_s, trajectory=traj, slosh=False,
                        ideal_sensors=True)
        mf = load_model(v, gains=g, t_span=span, dt_s=dt_s, trajectory=traj, slosh=False,
                        frozen_at_s=t35, ideal_sensors=True)
        aw_v = mv.alpha_w(prof)
        aw_f = prof(h_pk + v35 * (mf.t_s - t35), extrapolate=True)[None, :] / v35
        rv, rf = simulate_batch(mv, aw_v), simulate_batch(mf, aw_f)
        for st in ("x03", "x05"):
            out[f"{law}_{st}_dev"] = float(rf.peak_of(f"M_{st}")[0] / rv.peak_of(f"M_{st}")[0] - 1)
            out[f"{law}_{st}_elastic"] = float(rv.peak_of(f"M_{st}_elastic")[0]
                                               / rv.peak_of(f"M_{st}")[0])
        out[f"{law}_alpha_over_alpha_w"] = float(rv.peak_of("alpha")[0] / np.max(np.abs(aw_v)))
    # quasi-static load per unit wind ~ q / V = rho V / 2: its logarithmic gradient
    h = np.asarray(traj.altitude_m)
    rho_v = 2 * np.asarray(traj.q_Pa) / np.asarray(traj.speed_m_s)
    k = np.searchsorted(h, h_pk)
    out["dln_rhoV_dh_per_km"] = float(1e3 * (np.log(rho_v[k + 1]) - np.log(rho_v[k - 1]))
                                      / (h[k + 1] - h[k - 1]))
    return out


def drift_lag_ratio(thrust_to_weight: float, z_alpha35: float, *, dt_s: float = 2e-3,
                    max_speed_ft_s: float = 80.0, wavelength_ft: float = 10_000.0) -> float:
    """Frozen/varying peak ``q |alpha|`` of the quasi-static theta-control load with drift.

    Attitude held, the engine cancelling the aerodynamic moment: the only state is the
    drift velocity ``u``, ``u' = Z_alpha alpha``, ``alpha = (w - u) / V``, with
    ``Z_alpha = z_alpha35 q / q35`` along the trajectory (varying) or held (frozen, wind a
    function of time at ``V35``). Explicit Euler; the check of the bound by ``k``.
    """
    from lvctl import examples
    from lvctl.loads import time_at_altitude, vertical_rise

    tr = vertical_rise(examples.uniform_beam(thrust_to_weight=thrust_to_weight), dt_s=0.25)
    h35, lam = 35_000 * FT, wavelength_ft * FT
    t35 = time_at_altitude(tr, h35)
    t = np.arange(time_at_altitude(tr, h35 - lam / 2) - 1.0,
                  time_at_altitude(tr, h35 + lam / 2) + 3.0, dt_s)
    h, vel = np.interp(t, tr.t_s, tr.altitude_m), np.interp(t, tr.t_s, tr.speed_m_s)
    q = np.interp(t, tr.t_s, tr.q_Pa)
    v35, q35 = float(np.interp(t35, tr.t_s, tr.speed_m_s)), float(np.interp(t35, tr.t_s, tr.q_Pa))
    wmax = max_speed_ft_s * FT

    def wind(x):
        return np.clip(wmax * (1 - np.abs(x - h35) / (lam / 2)), 0.0, None)

    def peak(w, v, qq, z):
        u, m = 0.0, 0.0
        for wi, vi, qi, zi in zip(w, v, qq, z, strict=True):
            a = (wi - u) / vi
            m = max(m, qi * abs(a))
            u += zi * a * dt_s
        return m

    varying = peak(wind(h), vel, q, z_alpha35 * q / q35)
    n = t.size
    frozen = peak(wind(h35 + v35 * (t - t35)), np.full(n, v35), np.full(n, q35),
                  np.full(n, z_alpha35))
    return frozen / varying


def rise_time_ratio_power_law(p: float, h_lo_ft: float = 30_000.0,
                              h_pk_ft: float = 35_000.0) -> float:
    """``k`` for a speed law ``V = V35 (h / h35)^p``: ``int (h35 / h)^p dh / (h35 - h_lo)``."""
    if abs(p - 1.0) < 1e-12:
        return h_pk_ft * np.log(h_pk_ft / h_lo_ft) / (h_pk_ft - h_lo_ft)
    return (h_pk_ft**p * (h_pk_ft ** (1 - p) - h_lo_ft ** (1 - p)) / (1 - p)
            / (h_pk_ft - h_lo_ft))


@dataclass(frozen=True)
class BaronMissingResult:
    """What the study found (see module docstring)."""

    default: dict
    grid: dict
    theta_max_abs_dev: float
    theta_max_elastic: float
    theta_alpha_ratio_min: float
    shift_for_20pct_km: float
    alpha_x03_range: tuple
    alpha_x05_range: tuple
    alpha_sign_changes: bool
    rise_time_ratio_max: float
    drift_lag: dict
    power_for_20pct: float
    accel_needed: dict


def main() -> BaronMissingResult:
    default = run_case(thrust_to_weight=1.5, freq_ratio=None)
    grid = {(r, tw): run_case(thrust_to_weight=tw, freq_ratio=r) for r in RATIOS for tw in TWS}
    print("Baron (1961) frozen/varying peak bending moment, 80 ft/s, Lambda 10,000 ft, "
          "uniform_beam (Baron's Table II lost: the vehicle is reconstructed)")
    print(f"{'w1/wp':>6} {'T/W':>5} {'theta x0.3':>11} {'theta x0.5':>11} {'el. share':>10} "
          f"{'alpha/aw':>9} {'alpha x0.3':>11} {'alpha x0.5':>11}")
    rows = [("4.75 (file)", 1.5, default)] + [(f"{r:g}", tw, grid[(r, tw)]) for r, tw in grid]
    for name, tw, c in rows:
        print(f"{name:>6} {tw:5.1f} {100 * c['theta_x03_dev']:+10.1f}% "
              f"{100 * c['theta_x05_dev']:+10.1f}% {c['theta_x05_elastic']:10.2f} "
              f"{c['theta_alpha_over_alpha_w']:9.3f} {100 * c['alpha_x03_dev']:+10.1f}% "
              f"{100 * c['alpha_x05_dev']:+10.1f}%")
    cases = [c for *_, c in rows]
    th = max(abs(c[f"theta_{s}_dev"]) for c in cases for s in ("x03", "x05"))
    el = max(c["theta_x05_elastic"] for c in cases)
    aa = min(c["theta_alpha_over_alpha_w"] for c in cases)
    grad = default["dln_rhoV_dh_per_km"]
    shift = float(np.log(1 / 1.20) / grad)
    bt = B.record("Baron Fig. 3: theta-control frozen/varying, any T/W 1.2-5, w1/wp 3, 4.75, 7",
                  f"max |dev| {100 * th:.1f} %", "about +20 %",
                  B.statement(abs(th - 0.20) <= 0.05) + " (Table II lost; Fig. 3's T/W not "
                  "legible)")
    print(f"\ntheta-control: largest |frozen/varying - 1| over all cases {100 * th:.1f} % "
          f"(Baron 'about 20 percent'); basis: {bt}")
    print(f"  its load is quasi-static: elastic share <= {el:.2f}, peak alpha >= {aa:.3f} of "
          f"peak alpha_w (drift relief small), as Baron describes theta-control")
    print(f"  rho V falls {-grad * 100:.1f} % per km at 35,000 ft (T/W 1.5): a 20 % lower "
          f"varying load needs its peak {abs(shift):.2f} km from the wind peak, beyond the "
          f"reversal's half-width {5_000 * FT / 1e3:.2f} km: a quasi-static load cannot do it")
    ks = [c["rise_time_ratio"] for c in cases]
    vl = [c["V_lo_over_V35"] for c in cases]
    print(f"  with drift relief the quasi-static apex alpha goes as tau / T_rise (tau = V / Z_alpha"
          f"), so frozen/varying is at most the ratio k of the rising half's crossing times: k "
          f"{min(ks):.3f}-{max(ks):.3f} here (V at 30,000 ft {min(vl):.3f}-{max(vl):.3f} of V at "
          f"35,000 ft); Baron's 1.20 needs k >= 1.20, a vertical rise does not give it")
    from scipy.optimize import brentq

    p20 = float(brentq(lambda p: rise_time_ratio_power_law(p) - 1.20, 0.5, 10.0, xtol=1e-12))
    h35 = 35_000 * FT
    c5 = grid[(7.0, 5.0)]
    bq = B.record("Baron Fig. 8 text: q at 35,000 ft, T/W 5 [psf]", f"{c5['q35_psf']:.0f}",
                  "approximately 5,000", B.compare(c5["q35_psf"], 5000.0, 500.0)
                  + " ('approximately', one figure; uniform_beam's Isp, CA, mass are [R])")
    need = {tw: p20 * c["V35_m_s"] ** 2 / h35 for tw, c in ((1.5, default), (5.0, c5))}
    print(f"  closed form: V ~ h^p gives k {rise_time_ratio_power_law(0.5):.4f} for p = 1/2 "
          f"(constant acceleration from rest); k = 1.20 needs p = {p20:.4f} (V at 30,000 ft "
          f"{(30 / 35) ** p20:.3f} of V at 35,000 ft), i.e. an acceleration p V^2 / h at "
          f"35,000 ft of {need[1.5]:.1f} m/s^2 at T/W 1.5 (the trajectory has "
          f"{default['a35_m_s2']:.1f}) and {need[5.0]:.0f} m/s^2 at T/W 5 (has "
          f"{c5['a35_m_s2']:.0f})")
    print(f"  the T/W 5 trajectory's q at 35,000 ft, {c5['q35_psf']:.0f} psf, is Baron's "
          f"'approximately 5,000 lb per sq ft' (Fig. 8 text); basis: {bq}")
    lag = {z: drift_lag_ratio(1.5, z) for z in (1.0, 10.0, 100.0, 1000.0)}
    print("  check (drift-only model, T/W 1.5): frozen/varying "
          + ", ".join(f"{r_:.4f} at V/Z_alpha {default['V35_m_s'] / z:.2g} s"
                      for z, r_ in lag.items())
          + f"; lvctl's uniform_beam has V/Z_alpha about "
          f"{default['V35_m_s'] / default['theta_Z_alpha35']:.0f} s")
    a3 = [c["alpha_x03_dev"] for c in grid.values()]
    a5 = [c["alpha_x05_dev"] for c in grid.values()]
    sign = bool(min(a3) < 0 < max(a3) and min(a5) < 0 < max(a5))
    lo = [grid[(r, TWS[0])]["alpha_x03_dev"] for r in RATIOS]
    hi = [grid[(r, TWS[-1])]["alpha_x03_dev"] for r in RATIOS]
    trend = all(abs(a - 0.20) <= 0.05 for a in lo) and all(abs(b) < abs(a)
                                                            for a, b in zip(lo, hi, strict=True))
    ba = B.record("Baron Fig. 5 (x = 0.3): alpha-control 'almost 20 %' at low T/W, small at "
                  "high, at w1/wp 3 and 7", " / ".join(f"{100 * a:+.1f} % -> {100 * b:+.1f} %"
                                                      for a, b in zip(lo, hi, strict=True)),
                  "almost 20 % -> insignificant", B.statement(trend)
                  + " (Fig. 5's law not legible)")
    print(f"\nalpha-control at Baron's frequency ratios: x = 0.3 from {100 * min(a3):+.1f} % to "
          f"{100 * max(a3):+.1f} %, x = 0.5 from {100 * min(a5):+.1f} % to {100 * max(a5):+.1f} %"
          f"; sign changes at both stations: {sign}")
    print(f"  T/W {TWS[0]} -> {TWS[-1]} at x = 0.3 (w1/wp 3, 7): "
          + ", ".join(f"{100 * a:+.1f} % -> {100 * b:+.1f} %" for a, b in zip(lo, hi, strict=True))
          + f"; Baron: almost 20 % -> insignificant; basis: {ba}")
    d25 = [grid[(r, 2.5)]["alpha_x03_dev"] for r in RATIOS]
    same = abs(d25[0] - d25[1]) <= 0.05
    b25 = B.record("Baron Fig. 5: same percent deviation at both frequency ratios, T/W 2.5",
                   " / ".join(f"{100 * d:+.1f} %" for d in d25), "'about the same'",
                   B.statement(same) + " (alpha-control; Fig. 5's law not legible)")
    print(f"  at T/W 2.5, x = 0.3: {100 * d25[0]:+.1f} % (w1/wp 3) and {100 * d25[1]:+.1f} % "
          f"(w1/wp 7); Baron: 'about the same percent of the total for both'; basis: {b25}")
    print("  the deviation is the phasing Baron describes (speed, wave length, elastic "
          "frequencies): its sign and size follow the frequency ratio and T/W, so the "
          "default vehicle's +20.4 % (x = 0.5) / +9.5 % (x = 0.3) at w1/wp 4.75 is one point "
          "of a curve, not a station effect")
    return BaronMissingResult(
        default=default, grid=grid, theta_max_abs_dev=th, theta_max_elastic=el,
        theta_alpha_ratio_min=aa, shift_for_20pct_km=abs(shift),
        alpha_x03_range=(min(a3), max(a3)), alpha_x05_range=(min(a5), max(a5)),
        alpha_sign_changes=sign, rise_time_ratio_max=max(ks), drift_lag=lag,
        power_for_20pct=p20, accel_needed=need)


if __name__ == "__main__":
    main()
