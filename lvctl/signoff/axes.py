"""Sign-off per axis (pitch, yaw, roll) and together: the multi-loop check at each slice.

Each axis is signed off as the pitch plane is (:func:`lvctl.signoff.vehicle_signoff`):
the yaw plane on the yaw-plane vehicle (:func:`lvctl.models.yaw_plane`) with the yaw
gains, the roll axis on the roll model (:func:`lvctl.models.roll_linear_models`) with
the roll gains and the forward-path filter on its command (no torsion modes are
modelled, so no per-measurement filter). Each single-axis plant is per unit of the
*realised* equivalent deflection. Together, the
three sampled loops broken at the three equivalent commands form the 3 x 3 loop
``L(z) = diag(L_pitch, L_yaw, L_roll) R`` with ``R = B P`` the deflections the engine
mixing realises per command (:mod:`lvctl.models.mixing`; the identity when every axis
can be produced, coupling when it cannot, e.g. after an engine out). At every slice:

* loop-at-a-time margins with the other loops closed (each channel broken in turn,
  the others closed), judged by the same requirements as the single loops;
* the multivariable (multi-loop) balanced disk margin: ``1 / mu(S - I/2)`` for a
  diagonal complex perturbation at the three inputs (:mod:`lvctl.stability.disk`: the
  D-scaled bound, exact for three loops), with its disk-based gain and phase margins,
  against the smallest single-loop disk margin: the cross-check of the SISO margins
  against MIMO ones that the SLS flight control system's sign-off makes. A disk margin
  means nothing for a loop that is unstable closed: it is reported as 0 there.

References
----------
.. [1] Seiler, Packard & Gahinet (2020), "An introduction to disk margins", IEEE Control
   Systems Magazine 40(5): loop-at-a-time and multi-loop disk margins.
.. [2] Mori (1999), section 5: the single loops at time slices.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import control
import numpy as np

from lvctl.core.options import resolve_options
from lvctl.errors import InputError
from lvctl.models import roll_linear_models, yaw_plane
from lvctl.models.mixing import AXES, engine_mixer
from lvctl.signoff.loops import sampled_loops
from lvctl.signoff.options import SignoffOptions
from lvctl.signoff.rules import closed_loop, roots_s
from lvctl.signoff.run import VehicleSignoff, summary_text, vehicle_signoff
from lvctl.signoff.slices import SignoffSpec, slice_margins
from lvctl.stability.disk import disk_gain_phase, multiloop_disk_margins
from lvctl.stability.freqresp import freqresp_batch

__all__ = ["AxesSignoff", "MultiloopResult", "axes_signoff", "roll_signoff",
           "multiloop_check", "axes_summary_text", "AXES"]


@dataclass(frozen=True, eq=False)
class MultiloopResult:
    """The three loops together at every slice.

    Attributes
    ----------
    t_s : ndarray
    loop_at_a_time : dict of str to SignoffResult
        Per axis: the loop broken at that axis with the other two closed.
    disk_margin, disk_gain_margin_db, disk_phase_margin_deg : ndarray, shape (n,)
        Multi-loop balanced disk margin ``alpha`` and its gain (dB) and phase (deg)
        margins.
    single_disk_margin : dict of str to ndarray
        Each loop's own balanced disk margin (the others open).
    stable : ndarray of bool
        The three loops closed together are stable.
    realised : ndarray, shape (3, 3)
        ``R``, the mixing's realised deflections per command (of the first slice).
    spec : SignoffSpec
    """

    t_s: np.ndarray
    loop_at_a_time: dict
    disk_margin: np.ndarray
    disk_gain_margin_db: np.ndarray
    disk_phase_margin_deg: np.ndarray
    single_disk_margin: dict
    stable: np.ndarray
    realised: np.ndarray
    spec: SignoffSpec

    @property
    def meets(self) -> bool:
        """Stable together, loop-at-a-time margins met, multi-loop disk margin met."""
        need = self.spec.requirements.min_disk_margin
        return (bool(np.all(self.stable)) and all(r.meets for r in self.loop_at_a_time.values())
                and bool(np.all(self.disk_margin >= need)))


@dataclass(frozen=True, eq=False)
class AxesSignoff:
    """Sign-off of each axis asked for and, with all three, the multi-loop check.

    Attributes
    ----------
    axes : dict of str to VehicleSignoff
    multiloop : MultiloopResult or None
    """

    axes: dict
    multiloop: MultiloopResult | None = None

    @property
    def meets(self) -> bool:
        """Every axis and the multi-loop check meet the requirements."""
        return all(a.meets for a in self.axes.values()) and (
            self.multiloop is None or self.multiloop.meets)


def roll_signoff(vehicle, gains, t_s, *, trajectory=None, mixer=None, spec=None, filter=None,
                 sample_time_s: float = 0.025, delay_s: float = 0.0,
                 prewarp_hz: float | None = None) -> VehicleSignoff:
    """Sign off the roll loop (attitude plus rate) at slices.

    Parameters
    ----------
    vehicle : lvctl.Vehicle
    gains : GainSchedule
        A schedule with roll gains (``a0_roll``, ``a1_roll_s``).
    t_s : array_like
        Slice times.
    trajectory : optional
    mixer : EngineMixer, optional
    spec : SignoffSpec, optional
    filter : control.TransferFunction, optional
        Forward-path filter on the roll command (the flight computer's, as on pitch).
    sample_time_s, delay_s : float
        Control period and computation delay.
    prewarp_hz : float, optional
        Prewarp frequency of the digital filter.

    Returns
    -------
    VehicleSignoff
        The nominal case (no dispersions, no guidance loop).
    """
    lm = roll_linear_models(vehicle, t_s, trajectory=trajectory, mixer=mixer)
    loops = sampled_loops(lm, gains.for_axis("roll"), filter=filter,
                          sample_time_s=sample_time_s, delay_s=delay_s, prewarp_hz=prewarp_hz)
    spec = SignoffSpec() if spec is None else spec
    # no drift root is accepted in roll (that rule is the drift-minimum law's, in the planes):
    # an uncontrolled roll axis has its roots at s = 0
    strict = dataclasses.replace(spec, requirements=dataclasses.replace(
        spec.requirements, drift_tolerance_rad_s=0.0))
    return VehicleSignoff(control={"nominal": slice_margins(loops, spec=strict, label="roll")},
                          guidance=(), spec=spec, guidance_law=None)


def multiloop_check(loops: dict, *, mixer=None, spec: SignoffSpec | None = None,
                    n_freq: int = 600) -> MultiloopResult:
    """The multi-loop check of three single-axis sampled loops at the same slices.

    Parameters
    ----------
    loops : dict of str to SampledLoops
        ``"pitch"``, ``"yaw"``, ``"roll"``, the same slices and control period.
    mixer : EngineMixer or sequence of EngineMixer, optional
        Its ``realised`` matrix couples the loops (default: the identity); one per slice
        when the slices span stages.
    spec : SignoffSpec, optional
    n_freq : int
        Log-spaced frequencies of the disk-margin search, 1e-3 Hz to Nyquist (plus each
        loop's mode frequencies).

    Returns
    -------
    MultiloopResult

    References
    ----------
    Seiler, Packard & Gahinet (2020), sections "Multiloop disk margins".
    """
    spec = SignoffSpec() if spec is None else spec
    L3 = [loops[a] for a in AXES]
    dt = L3[0].dt
    n = len(L3[0])
    if any(abs(x.dt - dt) > 1e-15 or len(x) != n for x in L3):
        raise InputError("multiloop_check: the three loops need the same slices and period")
    if mixer is None:
        Rs = [np.eye(3)] * n
    elif isinstance(mixer, (list, tuple)):
        if len(mixer) != n:
            raise InputError(f"multiloop_check: {len(mixer)} mixers for {n} slices")
        Rs = [np.asarray(m.realised, dtype=float) for m in mixer]
    else:
        Rs = [np.asarray(mixer.realised, dtype=float)] * n
    R = Rs[0]
    nyq = 0.5 / dt
    modes = np.concatenate([x.mode_freq_hz.ravel() for x in L3])
    f = np.unique(np.concatenate([np.geomspace(1e-3, 0.999 * nyq, n_freq),
                                  modes[(modes > 0) & (modes < 0.999 * nyq)]]))
    mats = {a: [] for a in AXES}
    stable = np.empty(n, dtype=bool)
    big = []
    coupled = not all(np.allclose(r, np.diag(np.diag(r)), rtol=0, atol=1e-12) for r in Rs)
    for k in range(n):
        L = control.append(*(x.statespace(k) for x in L3)) * control.ss([], [], [], Rs[k], dt)
        big.append((L.A, L.B, L.C, L.D))
        cl = control.feedback(L, np.eye(3), sign=-1)
        stable[k] = closed_loop(roots_s(np.linalg.eigvals(cl.A), dt),
                                spec.requirements).stable[0]
        for i, a in enumerate(AXES if coupled else ()):
            others = np.diag([0.0 if j == i else 1.0 for j in range(3)])
            li = control.feedback(L, others, sign=-1)[i, i]
            mats[a].append((li.A, li.B, li.C, li.D))
    A, B, C, D = (np.stack(m) for m in zip(*big, strict=True))
    alpha_f, _ = multiloop_disk_margins(freqresp_batch(A, B, C, D, f, sample_time_s=dt))
    dm = np.where(stable, alpha_f.min(axis=1), 0.0)
    dgm, dpm = disk_gain_phase(dm)
    single = {}
    for x, a in zip(L3, AXES, strict=True):
        h = freqresp_batch(x.A, x.B, x.C, x.D, f, sample_time_s=dt)[:, :, 0, 0]
        single[a] = 1.0 / np.max(np.abs(1.0 / (1.0 + h) - 0.5), axis=1)
        alone = closed_loop(roots_s(np.linalg.eigvals(x.A - x.B @ x.C / (1 + x.D)), dt),
                            spec.requirements).stable
        single[a] = np.where(alone, single[a], 0.0)  # no disk margin for an unstable loop
    lat = {}
    for i, a in enumerate(AXES):
        if not coupled:  # nothing joins two channels: the loop with the others closed is L_i R_ii
            gain = np.array([r[i, i] for r in Rs])[:, None, None]
            one = np.all(gain == 1.0)
            lat[a] = slice_margins(L3[i] if one else dataclasses.replace(L3[i], B=L3[i].B * gain,
                                                                         D=L3[i].D * gain),
                                   spec=spec, label=f"{a} (others closed)")
            continue
        A, B, C, D = (np.stack(m) for m in zip(*mats[a], strict=True))
        lat[a] = slice_margins(dataclasses.replace(L3[i], A=A, B=B, C=C, D=D), spec=spec,
                               label=f"{a} (others closed)")
    return MultiloopResult(t_s=L3[0].t_s, loop_at_a_time=lat, disk_margin=dm,
                           disk_gain_margin_db=dgm, disk_phase_margin_deg=dpm,
                           single_disk_margin=single, stable=stable, realised=R,
                           spec=spec)


def axes_signoff(vehicle, gains, t_s, *, axes=("pitch",), filter=None,
                 channel_filters: dict | None = None, trajectory=None, mixer=None,
                 roll_filter="forward", options=None, **changes) -> AxesSignoff:
    """Sign off the axes asked for; with all three, the multi-loop check too.

    Parameters
    ----------
    vehicle : lvctl.Vehicle
    gains : GainSchedule
        With yaw and roll gains for those axes (``lvctl schedule --axes all``).
    t_s : array_like
        Slice times.
    axes : sequence of {"pitch", "yaw", "roll"}
    filter, channel_filters :
        The forward-path filter (on every axis's command, roll included) and the
        per-measurement filters of the pitch and yaw loops (the same filters: an
        axisymmetric vehicle's yaw-plane modes are its pitch-plane ones; the roll gyros
        see no bending).
    trajectory : optional
    mixer : EngineMixer, optional
        Engine mixing of the roll loop and the multi-loop check (default: the flying
        stage's at each slice, every engine; only needed with roll).
    roll_filter : "forward", None or control.TransferFunction
        The roll command's filter: the forward-path filter of pitch and yaw (default),
        none, or one of its own.
    options : SignoffOptions, optional
        As for :func:`vehicle_signoff` (the roll loop uses its period, delay and spec).
    **changes
        Fields of :class:`SignoffOptions`.

    Returns
    -------
    AxesSignoff

    References
    ----------
    Mori (1999), section 5; Seiler, Packard & Gahinet (2020).
    """
    o = resolve_options(SignoffOptions, options, changes, where="axes_signoff")
    if isinstance(roll_filter, str) and roll_filter != "forward":
        raise InputError(f"axes_signoff: roll_filter {roll_filter!r} is not 'forward', None "
                         "or a transfer function")
    axes = tuple(axes)
    bad = [a for a in axes if a not in AXES]
    if bad or not axes:
        raise InputError(f"axes {list(axes)!r}: each must be one of {list(AXES)}")
    for a in axes:
        gains.for_axis(a)  # every axis's gains are there before any work starts
    t = np.atleast_1d(np.asarray(t_s, dtype=float))
    mixers = mixer
    if "roll" in axes and mixer is None:  # each slice's flying stage
        by_stage = {}
        mixers = []
        for tk in t:
            i = vehicle.stage_index(float(tk))
            if i not in by_stage:
                by_stage[i] = engine_mixer(vehicle, i)
            mixers.append(by_stage[i])
        mixer = mixers[0] if len(by_stage) == 1 else None
    if set(axes) != set(AXES):
        for m in mixers if isinstance(mixers, list) else [mixer]:
            if m is not None:
                m.require_uncoupled(axes)
    out = {}
    for a in axes:
        if a == "roll":
            rf = filter if isinstance(roll_filter, str) else roll_filter
            out[a] = roll_signoff(vehicle, gains, t_s, trajectory=trajectory, mixer=mixer,
                                  spec=o.spec, filter=rf, sample_time_s=o.sample_time_s,
                                  delay_s=o.delay_s, prewarp_hz=o.prewarp_hz)
        else:
            out[a] = vehicle_signoff(yaw_plane(vehicle) if a == "yaw" else vehicle,
                                     gains.for_axis(a), t_s, filter=filter,
                                     channel_filters=channel_filters, trajectory=trajectory,
                                     options=o)
    ml = None
    if set(axes) == set(AXES):
        ml = multiloop_check({a: out[a].nominal.loops for a in AXES},
                             mixer=mixer if mixer is not None else mixers, spec=o.spec)
    return AxesSignoff(axes=out, multiloop=ml)


def axes_summary_text(so: AxesSignoff) -> str:
    """Summary per axis and of the multi-loop check.

    Parameters
    ----------
    so : AxesSignoff
    """
    parts = []
    for a, s in so.axes.items():
        parts.append(f"== {a} ==\n" + summary_text(s))
    ml = so.multiloop
    if ml is not None:
        lines = ["== multi-loop (pitch, yaw, roll together) =="]
        lines.append(f"  closed together: stable at {int(ml.stable.sum())} of {ml.stable.size} "
                     f"slices{'' if ml.stable.all() else ' (UNSTABLE at the others)'}; mixing "
                     "realises "
                     f"R = B P {'= I' if np.allclose(ml.realised, np.eye(3)) else 'with coupling'}")
        for a, r in ml.loop_at_a_time.items():
            S = r.slices
            lines.append(f"  {a} with the others closed: worst |GM| "
                         f"{min(s.min_abs_gm_db for s in S):.2f} dB, worst |PM| "
                         f"{min(s.min_pm_deg for s in S):.1f} deg, {sum(s.meets for s in S)} "
                         f"of {len(S)} slices meet")
            for t, msg in r.failures()[:5]:
                lines.append(f"    FAIL t = {t:7.2f} s: {msg}")
        k = int(np.argmin(ml.disk_margin))
        lo = min(float(np.min(v)) for v in ml.single_disk_margin.values())
        lines.append(f"  multi-loop disk margin min {ml.disk_margin[k]:.3f} at {ml.t_s[k]:.1f} s "
                     f"(+/-{ml.disk_gain_margin_db[k]:.2f} dB, +/-{ml.disk_phase_margin_deg[k]:.1f}"
                     f" deg); smallest single-loop disk margin {lo:.3f}")
        lines.append("MULTI-LOOP MET" if ml.meets else "MULTI-LOOP NOT MET")
        parts.append("\n".join(lines) + "\n")
    parts.append("ALL AXES MET\n" if so.meets else "NOT MET\n")
    return "".join(parts)
