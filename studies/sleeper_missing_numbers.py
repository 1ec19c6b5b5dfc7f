"""Sleeper's rigid-loop damping, bending generalised mass and slosh frequency (issue 20, item 3).

Three of Sleeper's (1966) numbers that saturn_v_class misses, each traced to the input
that moves it:

1. **Rigid control loop.** "A rigid-body control frequency of approximately 0.12 cps
   with 0.35 critical damping resulted" (p. 20-21), with his gains
   ``a0 = 0.501 - 0.002014 t``, ``a1 = 1.039 - 0.00449 t`` (p. 20), the 0.239 Hz lag filter
   in the forward loop (p. 21) and his third-order engine (0.05 s lag, 8.14 Hz, 0.02;
   p. 17). Sleeper states no flight time. The characteristic equation of the attitude
   loop, ``s^2 - mu_a + mu_b E(s) F(s) (a1 s + a0) = 0``, is solved on lvctl's rigid
   coefficients; the drift and the full plant (three bending modes, two slosh masses) are
   shown beside it. The damping at max q is set by ``mu_alpha`` (reconstructed
   aerodynamics and pitch inertia: Sleeper's aerodynamic coefficients and inertia are
   figures the seed does not hold); the pair (mu_alpha, mu_beta) that gives Sleeper's
   0.12 Hz / 0.35 is solved for.
2. **Bending generalised mass** (appendix B: ``108,200 - 416 t`` slug, mode normalised to
   unity at the gimbal). lvctl uses the same normalisation (``phi(0) = 1``). The uniform EI
   scale (the ``[EI]`` calibration) does not move it (the shape is unchanged); the ratio of
   the S-IC's stiffness to the upper stack's does, and so does the change of the shape as
   the S-IC empties. Sleeper's law implies that the burnt propellant moved with a mean
   ``phi^2`` of 416 / 884.4 = 0.470 (first order, fixed shape); lvctl's first mode has its
   aft node inside the S-IC tank region. Sleeper's mode shapes (fig. 6) are absent.
3. **Slosh frequencies** ("the coupled sloshing frequencies were near 0.4 cps from both
   tanks during much of the flight", p. 17). lvctl's uncoupled frequencies follow the
   first-mode cylinder formula with the axial acceleration; coupling with the rigid body
   raises one of the pair. Sleeper's frequency law ("assumed to be ...", p. 11) is garbled
   in the OCR.

References
----------
Sleeper, R. K. (1966), NASA TN D-3472: p. 11 (equations of motion), p. 17 (structure,
slosh, engine), p. 20-21 (control gains, filter, rigid-body frequency), appendix B.
"""

from __future__ import annotations

import dataclasses
import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from scipy.optimize import brentq, fsolve

sys.path.insert(0, str(Path(__file__).resolve().parent))  # studies/_basis.py
import _basis as B  # noqa: E402

SLUG = 14.5939029
FT = 0.3048
#: Sleeper p. 17: engine lag rate, frequency, damping
K_R, F_E, Z_E = 20.0, 8.14, 0.02
#: Sleeper p. 21: lag filter break frequency in the forward loop
F_FILTER = 0.239
#: Sleeper p. 21: rigid-body control frequency and damping
F_RIGID, Z_RIGID = 0.12, 0.35
#: Sleeper appendix B: first-stage mass rate and bending generalized-mass rate (slug/s)
MDOT, GMDOT = 884.4, 416.0


def sleeper_gains(t: float) -> tuple[float, float]:
    """Sleeper p. 20: attitude and attitude-rate gains."""
    return 0.501 - 0.002014 * t, 1.039 - 0.00449 * t


def attitude_loop_root(t: float, mu_alpha: float, mu_beta: float, *, engine: bool = True,
                       lag_filter: bool = True) -> complex:
    """The rigid pair of ``s^2 - mu_a + mu_b E(s) F(s) (a1 s + a0) = 0`` (upper half plane).

    ``E(s) = K_r w_e^2 / ((s + K_r)(s^2 + 2 z_e w_e s + w_e^2))`` (Sleeper's third-order
    engine), ``F(s) = 1 / (1 + s / w_f)`` (his lag filter). Returns the oscillatory root
    of least modulus (nan if the pair is real).
    """
    a0, a1 = sleeper_gains(t)
    we, wf = 2 * np.pi * F_E, 2 * np.pi * F_FILTER
    num, den = np.array([1.0]), np.array([1.0])
    if engine:
        num = num * K_R * we**2
        den = np.polymul(den, np.polymul([1.0, K_R], [1.0, 2 * Z_E * we, we**2]))
    if lag_filter:
        den = np.polymul(den, [1.0 / wf, 1.0])
    ch = np.polyadd(np.polymul([1.0, 0.0, -mu_alpha], den), mu_beta * np.polymul(num, [a1, a0]))
    r = np.roots(ch)
    r = r[(r.imag > 1e-9) & (np.abs(r) < 5.0)]
    return complex(r[np.argmin(np.abs(r))]) if r.size else complex(np.nan, np.nan)


def freq_damping(s: complex) -> tuple[float, float]:
    return abs(s) / (2 * np.pi), -s.real / abs(s)


def _plant_pair(v, t: float, *, n_modes: int, slosh: bool) -> tuple[float, float]:
    """Rigid pair of lvctl's linearised plant closed with Sleeper's gains and filter."""
    import control

    from lvctl.models import linearize

    p = linearize(v, t, n_modes=n_modes, slosh=slosh, loads=False)
    ins, outs = list(p.input_labels), list(p.output_labels)
    pb = p[[outs.index("theta_gyro"), outs.index("q_gyro")], [ins.index("beta_cmd")]]
    a0, a1 = sleeper_gains(t)
    wf = 2 * np.pi * F_FILTER
    k = control.ss([[-wf]], [[wf * a0, wf * a1]], [[1.0]], [[0.0, 0.0]])
    ev = np.linalg.eigvals(control.feedback(pb, k, sign=-1).A)
    ev = ev[(ev.imag > 1e-6) & (np.abs(ev) < 2.0)]  # below the slosh (> 2.3 rad/s)
    return freq_damping(complex(ev[np.argmin(np.abs(ev))]))


@dataclass(frozen=True)
class SleeperMissingResult:
    """What the study found (see module docstring)."""

    t_q: float
    rigid_75: tuple
    rigid_tq: tuple
    rigid_plant_75: tuple
    rigid_full_75: tuple
    rigid_liftoff: tuple
    rigid_no_aero_75: tuple
    rigid_sens: dict
    needed_mu: tuple
    lvctl_mu_75: tuple
    rigid_scan_both: int
    rigid_scan_min_damping: float
    cp_arm_m: float
    cp_arm_needed_m: float
    gm_times: np.ndarray
    gm_ours: np.ndarray
    gm_sleeper: np.ndarray
    gm_fixed_shape: np.ndarray
    gm_ei_scale_change: float
    gm_sic_ratio_x2: float
    gm_ratio_fit_75: float
    gm_ratio_fit_dev: np.ndarray
    burnt_phi2: float
    node_m: float
    cb1: float
    cb3: float
    gm_fwd_share: float
    gm_aft_needed_factor: float
    slosh_times: np.ndarray
    slosh_uncoupled: np.ndarray
    slosh_coupled: np.ndarray
    slosh_formula_max_dev: float
    slosh_half_mass_tq: np.ndarray
    slosh_free_body_tq: np.ndarray
    slosh_scale_needed: float


def _rigid(v) -> dict:
    from lvctl.autopilot import rigid_coefficients

    nom = v.nominal
    t_q = float(nom.t_s[int(np.argmax(nom.q_Pa))])
    c = rigid_coefficients(v, t_s=[1.0, t_q, 75.0])  # 1 s: the trajectory's first point
    ma, mb = float(c.mu_alpha[2]), float(c.mu_beta[2])
    r75 = freq_damping(attitude_loop_root(75.0, ma, mb))
    rq = freq_damping(attitude_loop_root(t_q, float(c.mu_alpha[1]), float(c.mu_beta[1])))
    r0 = freq_damping(attitude_loop_root(1.0, float(c.mu_alpha[0]), float(c.mu_beta[0])))
    plant = _plant_pair(v, 75.0, n_modes=0, slosh=False)
    full = _plant_pair(v, 75.0, n_modes=3, slosh=True)
    print("1. Rigid control loop, Sleeper's gains + 0.239 Hz lag filter + third-order engine "
          "on saturn_v_class's mu_alpha, mu_beta")
    print(B.calibrations_line("EI", "tanks", "kick"))
    print(f"   at 75 s: mu_alpha {ma:.4f} 1/s^2, mu_beta {mb:.4f} 1/s^2, a0 "
          f"{sleeper_gains(75.0)[0]:.4f}, a1 {sleeper_gains(75.0)[1]:.4f} s")
    bf = B.record("Sleeper: rigid control frequency at 75 s [Hz]", f"{r75[0]:.3f}", "0.12",
                  B.compare(r75[0], F_RIGID, 0.005, after=("tanks", "kick"))
                  + " ('approximately 0.12'; no flight time stated)")
    bz = B.record("Sleeper: rigid control damping at 75 s", f"{r75[1]:.3f}", "0.35",
                  B.compare(r75[1], Z_RIGID, 0.005, after=("tanks", "kick"))
                  + " (no flight time stated)")
    print(f"   attitude loop (closed form): {r75[0]:.4f} Hz (deviation "
          f"{100 * (r75[0] / F_RIGID - 1):+.1f} %), damping {r75[1]:.4f} (deviation "
          f"{100 * (r75[1] / Z_RIGID - 1):+.1f} %); Sleeper 0.12 Hz, 0.35; basis: {bf}; {bz}")
    print(f"   at max q ({t_q:.1f} s): {rq[0]:.4f} Hz, {rq[1]:.4f}; lvctl's linearised rigid "
          f"plant (drift, engine inertia) at 75 s: {plant[0]:.4f} Hz, {plant[1]:.4f}; with "
          f"three bending modes and both slosh masses: {full[0]:.4f} Hz, {full[1]:.4f}")
    sens = {}
    print("   sensitivity at 75 s (closed form): factor -> frequency [Hz], damping")
    for label, kw in (("mu_alpha x0", dict(mu_alpha=0.0)),
                      ("mu_alpha x0.5", dict(mu_alpha=0.5 * ma)),
                      ("mu_alpha x1.5", dict(mu_alpha=1.5 * ma)),
                      ("mu_beta x0.8", dict(mu_beta=0.8 * mb)),
                      ("mu_beta x1.25", dict(mu_beta=1.25 * mb)),
                      ("no lag filter", dict(lag_filter=False)),
                      ("no engine dynamics", dict(engine=False))):
        args = dict(mu_alpha=ma, mu_beta=mb) | kw
        sens[label] = freq_damping(attitude_loop_root(75.0, **args))
        print(f"     {label:20s} {sens[label][0]:.4f} Hz  {sens[label][1]:.4f}")
    sol = fsolve(lambda p: np.array(freq_damping(attitude_loop_root(75.0, p[0], p[1])))
                 - [F_RIGID, Z_RIGID], [0.05, 1.0], xtol=1e-12)
    print(f"   Sleeper's 0.12 Hz / 0.35 at 75 s need mu_alpha {sol[0]:.4f} (lvctl x"
          f"{sol[0] / ma:.3f}) and mu_beta {sol[1]:.4f} (lvctl x{sol[1] / mb:.3f}): an "
          f"aerodynamic instability a tenth of the reconstruction's")
    print(f"   at 1 s after lift-off (mu_alpha {float(c.mu_alpha[0]):.4f}): {r0[0]:.4f} Hz "
          f"(deviation "
          f"{100 * (r0[0] / F_RIGID - 1):+.1f} %), damping {r0[1]:.4f} (Sleeper's to his digits, "
          f"but not as a pair; not recorded: Sleeper names no time)")
    st = v.stages[0]
    inertia = float(np.interp(75.0, st.mass.t_s, st.mass.pitch_inertia_kg_m2))
    qs = float(c.q_Pa[2]) * v.geometry.reference_area_m2
    cna = float(c.Z_alpha[2]) * float(np.interp(75.0, st.mass.t_s, st.mass.mass_kg)) / qs
    arm = ma * inertia / (qs * cna)
    print(f"   mu_alpha = q S CN_alpha (x_cp - x_cg) / I at 75 s: q S {qs:.4g} N, CN_alpha "
          f"{cna:.3f} /rad, x_cp - x_cg {arm:.2f} m, I {inertia:.4g} kg m^2 (CN_alpha, x_cp, I "
          f"reconstructed); "
          f"Sleeper's mu_alpha needs x_cp - x_cg = {arm * sol[0] / ma:.2f} m with the same "
          f"CN_alpha and I, or I x{ma / sol[0]:.1f}")
    ts = np.arange(1.0, 150.0, 1.0)
    cs = rigid_coefficients(v, t_s=ts)
    scan = np.array([freq_damping(attitude_loop_root(t, a, b_))
                     for t, a, b_ in zip(ts, cs.mu_alpha, cs.mu_beta, strict=True)])
    both = (np.abs(scan[:, 0] - F_RIGID) <= 0.005) & (np.abs(scan[:, 1] - Z_RIGID) <= 0.005)
    bp = B.record("Sleeper: 0.12 Hz and 0.35 together, any time 1-149 s",
                  f"{int(both.sum())} of {ts.size} s", "one pair",
                  B.statement(bool(both.any()), after=("tanks", "kick")))
    print(f"   scanned 1-149 s: damping {scan[:, 1].min():.3f}-{np.nanmax(scan[:, 1]):.3f}, "
          f"frequency "
          f"{scan[:, 0].min():.3f}-{scan[:, 0].max():.3f} Hz; times with both within 0.005 of "
          f"Sleeper's pair: {int(both.sum())}; basis: {bp}")
    print("   -> lvctl's 0.55 at max q is the aerodynamic instability (mu_alpha, from the "
          "reconstructed normal-force slopes, centre of pressure and pitch inertia) acting "
          f"on gains that do not rise at max q; with mu_alpha = 0 the 75-s loop has "
          f"{sens['mu_alpha x0'][1]:.3f}, near Sleeper's 0.35")
    return dict(t_q=t_q, rigid_75=r75, rigid_tq=rq, rigid_plant_75=plant, rigid_full_75=full,
                rigid_liftoff=r0, rigid_no_aero_75=sens["mu_alpha x0"], rigid_sens=sens,
                needed_mu=(float(sol[0]), float(sol[1])), lvctl_mu_75=(ma, mb),
                rigid_scan_both=int(both.sum()), rigid_scan_min_damping=float(scan[:, 1].min()),
                cp_arm_m=float(arm), cp_arm_needed_m=float(arm * sol[0] / ma))


def _gen_mass(v) -> dict:
    from lvctl.models import structural_modes_at
    from lvctl.models.slices import beam_running_mass
    from lvctl.modes import beam_modes

    b = v.structure.beam
    xb, ei = np.asarray(b.x_m), np.asarray(b.EI_Nm2)
    x = np.linspace(0.0, xb[-1], 4001)
    n_el = max(len(xb) - 1, 24)
    times = np.array([0.0, 30.0, 75.0, 110.0, 144.45])
    sl = (108200.0 - GMDOT * times) * SLUG
    run = {t: beam_running_mass(v, float(t)) for t in times}
    ours = np.array([structural_modes_at(v, float(t)).gen_mass[0] for t in times])
    m75 = structural_modes_at(v, 75.0)
    phi75 = m75.shape(x)[0]
    assert abs(phi75[0] - 1.0) < 1e-9  # lvctl normalises at the gimbal, as Sleeper
    fixed = np.array([np.trapezoid(np.interp(x, xb, run[t]) * phi75**2, x) for t in times])
    gm = lambda t, e: beam_modes(xb, e, run[t], n_modes=1, n_elements=n_el).generalized_mass_kg[0]  # noqa: E731
    sic = xb < 42.0  # the S-IC (EI steps at 36 and 58 m; the S-IC/S-II joint near 42 m)
    ei_scale = gm(75.0, ei / 0.6575) / gm(75.0, ei) - 1
    x2 = gm(75.0, ei * np.where(sic, 2.0, 1.0)) / gm(75.0, ei) - 1
    i75 = int(np.flatnonzero(times == 75.0)[0])
    r_fit = brentq(lambda r: gm(75.0, ei * np.where(sic, r, 1.0)) - sl[i75], 1.0, 3.0,
                   xtol=1e-6)
    fit_dev = np.array([gm(t, ei * np.where(sic, r_fit, 1.0)) for t in times]) / sl - 1
    dm = np.interp(x, xb, run[0.0]) - np.interp(x, xb, run[144.45])
    burnt = float(np.trapezoid(dm * phi75**2, x) / np.trapezoid(dm, x))
    k = np.flatnonzero(np.diff(np.sign(phi75)) != 0)
    node = float(x[k[0]])
    print("\n2. Bending generalized mass (mode normalised to 1 at the gimbal, as Sleeper's)")
    print(B.calibrations_line("EI", "tanks"))
    print(f"   {'t [s]':>7} {'ours [kg]':>11} {'Sleeper [kg]':>12} {'dev %':>7} "
          f"{'fixed 75-s shape dev %':>23} {'S-IC EI x' + format(r_fit, '.3f') + ' dev %':>20}")
    for i, t in enumerate(times):
        basis = B.record(f"Sleeper: bending generalized mass at {t:g} s [kg]",
                         f"{ours[i]:.4g}", f"{sl[i]:.4g}",
                         B.compare(ours[i], sl[i], 0.005 * sl[i], after=("EI", "tanks"))
                         + " (Sleeper's shape, fig. 6, absent)")
        print(f"   {t:7.2f} {ours[i]:11.4g} {sl[i]:12.4g} {100 * (ours[i] / sl[i] - 1):7.1f} "
              f"{100 * (fixed[i] / sl[i] - 1):23.1f} {100 * fit_dev[i]:20.1f}  {basis}")
    print(f"   the [EI] scale x1/0.6575 changes it by {ei_scale:+.1e} (uniform EI keeps the "
          f"shape); the S-IC stiffness (x < 42 m) x2 changes it by {100 * x2:+.1f} % at 75 s")
    lab = "calibrated: S-IC/upper-stack EI ratio tuned to Sleeper's 75-s value (this study)"
    B.record("Sleeper: S-IC EI ratio that gives his generalized mass at 75 s",
             f"x{r_fit:.3f}", "(shape absent)", lab)
    print(f"   an S-IC EI ratio x{r_fit:.3f} gives Sleeper's 75-s value ({lab}) and leaves "
          f"{100 * fit_dev[0]:+.0f} % at lift-off, {100 * fit_dev[-1]:+.0f} % at 144.45 s: no "
          f"single stiffness ratio fits his linear law")
    print(f"   Sleeper's law: d(gen. mass)/d(mass) = {GMDOT}/{MDOT} = {GMDOT / MDOT:.3f}, the mean "
          f"phi^2 of the burnt propellant; lvctl (shape at 75 s): {burnt:.3f}; its first mode's "
          f"aft node is at {node:.1f} m, inside the S-IC tanks")
    # appendix B gradients at station 120 ft, shape fixed at max q (Sleeper p. 13):
    # C_b1 = -int m (x - x_b), C_b3 = -int m phi (x - x_b) over the mass forward of x_b
    xbm = 120 * FT
    fwd = x >= xbm
    m75 = np.interp(x, xb, run[75.0])
    arm = (x[fwd] - xbm) * m75[fwd]
    cb1 = -np.trapezoid(arm, x[fwd]) / (SLUG * FT)
    cb3 = -np.trapezoid(arm * phi75[fwd], x[fwd]) / (SLUG * FT)
    ratio_cb = cb3 / cb1
    share_fwd = float(np.trapezoid(m75[fwd] * phi75[fwd] ** 2, x[fwd]) / ours[i75])
    b1 = B.record("Sleeper: C_b,1 at station 120 ft [slug ft]", f"{cb1:.4g}", "-2.24e6",
                  B.compare(cb1, -2.24e6, 0.005e6, after="tanks"))
    b3 = B.record("Sleeper: C_b,3 at station 120 ft, 75-s shape [slug ft]", f"{cb3:.4g}",
                  "-1.387e6", B.compare(cb3, -1.387e6, 0.0005e6, after=("EI", "tanks")))
    aft_ours = (1 - share_fwd) * ours[i75]
    aft_needed = sl[i75] - share_fwd * ours[i75] / (ratio_cb / (1.387 / 2.24)) ** 2
    print(f"   appendix B gradients at station 120 ft (mass forward of it; shape at 75 s): "
          f"C_b,1 {cb1:.4g} slug ft (Sleeper -2.24e6, {100 * (cb1 / -2.24e6 - 1):+.1f} %; {b1}), "
          f"C_b,3 {cb3:.4g} (Sleeper -1.387e6, {100 * (cb3 / -1.387e6 - 1):+.1f} %; {b3})")
    print(f"   C_b,3 / C_b,1 is the moment-weighted mean phi forward of 120 ft: ours "
          f"{ratio_cb:.3f}, Sleeper's {1.387 / 2.24:.3f}: lvctl's forward shape is "
          f"{100 * (ratio_cb / (1.387 / 2.24) - 1):+.0f} % larger, and that part carries "
          f"{100 * share_fwd:.0f} % of its generalized mass; scaled to Sleeper's, the rest "
          f"(aft of 120 ft, the S-IC) would have to carry {aft_needed:.3g} kg against lvctl's "
          f"{aft_ours:.3g} kg (x{aft_needed / aft_ours:.2f})")
    print("   late in the burn the shape change as the S-IC empties adds the rest: with the "
          "75-s shape held (as Sleeper held it for the aerodynamics and the bending moment) "
          "the 144.45-s deviation turns positive")
    return dict(gm_times=times, gm_ours=ours, gm_sleeper=sl, gm_fixed_shape=fixed,
                gm_ei_scale_change=float(ei_scale), gm_sic_ratio_x2=float(x2),
                gm_ratio_fit_75=float(r_fit), gm_ratio_fit_dev=fit_dev, burnt_phi2=burnt,
                node_m=node, cb1=float(cb1), cb3=float(cb3), gm_fwd_share=share_fwd,
                gm_aft_needed_factor=float(aft_needed / aft_ours))


def _slosh_pair(v, t: float) -> np.ndarray:
    from lvctl.models import linearize

    ev = np.linalg.eigvals(linearize(v, t, loads=False).A)
    f = np.abs(ev[ev.imag > 1e-6]) / (2 * np.pi)
    return np.sort(f[(f > 0.25) & (f < 0.75)])


def free_body_slosh_hz(v, t: float, *, freq_scale: float = 1.0) -> np.ndarray:
    """Coupled slosh frequencies of a free rigid body carrying the two spring-masses.

    Coordinates: lateral translation and rotation of the body without the slosh masses
    (the mass table includes them), and each mass's motion relative to it; springs
    ``m_i w_i^2``. No aerodynamics, thrust or control: the closed form of the coupling.
    """
    import scipy.linalg

    st = v.stages[0]
    m_tot = float(np.interp(t, st.mass.t_s, st.mass.mass_kg))
    inertia = float(np.interp(t, st.mass.t_s, st.mass.pitch_inertia_kg_m2))
    x_cg = float(np.interp(t, st.mass.t_s, st.mass.x_cg_m))
    ms = [float(np.interp(t, sl.t_s, sl.mass_kg)) for sl in v.slosh]
    xs = [float(np.interp(t, sl.t_s, sl.station_m)) for sl in v.slosh]
    ws = [freq_scale * 2 * np.pi * float(np.interp(t, sl.t_s, sl.freq_hz)) for sl in v.slosh]
    m_r = m_tot - sum(ms)
    x_r = (m_tot * x_cg - sum(m * x for m, x in zip(ms, xs, strict=True))) / m_r
    i_r = (inertia - sum(m * (x - x_cg) ** 2 for m, x in zip(ms, xs, strict=True))
           - m_r * (x_r - x_cg) ** 2)
    n = 2 + len(ms)
    mm, kk = np.diag([m_r, i_r] + [0.0] * len(ms)), np.zeros((n, n))
    for i, (m, x, w) in enumerate(zip(ms, xs, ws, strict=True)):
        e = np.zeros(n)
        e[:2], e[2 + i] = (1.0, x - x_r), 1.0
        mm += m * np.outer(e, e)
        kk[2 + i, 2 + i] = m * w**2
    ev = scipy.linalg.eigh(kk, mm, eigvals_only=True)
    return np.sort(np.sqrt(np.clip(ev, 0.0, None)))[2:] / (2 * np.pi)


def _slosh(v, t_q: float) -> dict:
    from lvctl.autopilot import rigid_coefficients

    times = np.array([15.0, 30.0, 45.0, 60.0, t_q, 90.0, 105.0, 120.0])
    unc = np.array([[float(np.interp(t, s.t_s, s.freq_hz)) for s in v.slosh] for t in times])
    cpl = np.array([_slosh_pair(v, float(t)) for t in times])
    # first-mode cylinder formula on the axial acceleration (Z_theta), R = D/2, deep fill
    c = rigid_coefficients(v, t_s=times)
    r_tank = v.geometry.diameter_m / 2
    f_formula = np.sqrt(1.8412 * c.Z_theta / r_tank) / (2 * np.pi)
    formula_dev = float(np.max(np.abs(unc[:4, 0] / f_formula[:4] - 1)))
    half = dataclasses.replace(v, slosh=tuple(
        dataclasses.replace(s, mass_kg=[0.5 * m for m in s.mass_kg]) for s in v.slosh))
    hm = _slosh_pair(half, t_q)
    print("\n3. Slosh frequencies (Sleeper: coupled, 'near 0.4 cps ... during much of the "
          "flight')")
    print(B.calibrations_line("tanks", "kick"))
    print(f"   {'t [s]':>7} {'uncoupled fwd/aft [Hz]':>24} {'coupled [Hz]':>16} "
          f"{'sqrt(1.841 a/R)/2pi':>20}")
    for i, t in enumerate(times):
        print(f"   {t:7.2f} {unc[i, 0]:11.3f} {unc[i, 1]:11.3f} {cpl[i, 0]:8.3f} {cpl[i, 1]:7.3f} "
              f"{f_formula[i]:20.3f}")
    inside = np.all(np.abs(cpl - 0.4) <= 0.05, axis=1)
    i_q = int(np.flatnonzero(times == t_q)[0])
    bs = B.record("Sleeper: coupled slosh 'near 0.4' (both within 0.05 Hz)",
                  f"{int(inside.sum())} of {times.size} times ({times[inside].min():.0f}-"
                  f"{times[inside].max():.0f} s)", "'much of the flight'",
                  B.statement(bool(inside.sum() >= times.size / 2), after=("tanks", "kick")))
    print(f"   both coupled frequencies within 0.4 +/- 0.05 Hz at {times[inside]} s; basis: {bs}")
    print(f"   at max q: uncoupled {unc[i_q, 0]:.3f} / {unc[i_q, 1]:.3f} Hz "
          f"({100 * (unc[i_q].max() / 0.4 - 1):+.0f} %: the axial acceleration "
          f"{c.Z_theta[i_q]:.1f} m/s^2 in the cylinder formula; 0.4 Hz needs "
          f"{(2 * np.pi * 0.4) ** 2 * r_tank / 1.8412:.1f} m/s^2), coupled {cpl[i_q, 0]:.3f} / "
          f"{cpl[i_q, 1]:.3f} Hz (the upper raised {100 * (cpl[i_q, 1] / unc[i_q].max() - 1):+.0f} "
          f"% by the slosh masses' coupling with the rigid body; with both masses halved "
          f"{hm[1]:.3f} Hz)")
    print(f"   the uncoupled tables follow the formula within {100 * formula_dev:.1f} % to 60 s "
          f"(later the shallow fill and bowl bottom lower them)")
    fb = free_body_slosh_hz(v, t_q)
    need = 0.45 / fb[1]  # frequencies scale with both uncoupled ones
    print(f"   closed form (free rigid body + the two spring-masses, no aerodynamics): "
          f"{fb[0]:.3f} / {fb[1]:.3f} Hz at max q: of the two tanks' nearly equal uncoupled "
          f"frequencies one pair stays, the other is raised by the body's coupling with the "
          f"masses Sleeper gives; for the upper to be 0.45 Hz (0.4 + 0.05) both "
          f"uncoupled frequencies must be x{need:.3f}, {need * unc[i_q, 0]:.3f} Hz: Sleeper's "
          f"frequency law ('assumed to be ...', p. 11) is garbled in the seed")
    return dict(slosh_times=times, slosh_uncoupled=unc, slosh_coupled=cpl,
                slosh_formula_max_dev=formula_dev, slosh_half_mass_tq=hm,
                slosh_free_body_tq=fb, slosh_scale_needed=float(need))


def main() -> SleeperMissingResult:
    from lvctl import examples

    v = examples.load("saturn_v_class")
    r = _rigid(v)
    g = _gen_mass(v)
    s = _slosh(v, r["t_q"])
    return SleeperMissingResult(**r, **g, **s)


if __name__ == "__main__":
    main()
