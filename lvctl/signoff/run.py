"""Sign-off of a vehicle design: control loop at every slice, guidance loop after max q.

:func:`vehicle_signoff` linearises the vehicle at ``n`` slices, forms the sampled
loops with the schedule and filters, checks every slice
(:func:`lvctl.signoff.slices.slice_margins`) and, at the slices above the
atmosphere (dynamic pressure below ``guidance_q_Pa`` after max q), the multirate
guidance loop (:mod:`lvctl.signoff.guidance`). :func:`lvctl.report.signoff.write_report`
writes the margin tables and the Bode / Nyquist / Nichols plots coloured by
flight time.

References
----------
.. [1] Mori, H. (1999), section 5, eq. 26-27 and Fig. 13.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from lvctl.core.options import resolve_options
from lvctl.errors import InputError
from lvctl.signoff.options import SignoffOptions
from lvctl.signoff.slices import SignoffResult, SignoffSpec, slice_margins
from lvctl.signoff.guidance import DriftGuidance, guidance_signoff
from lvctl.models import linear_models, slice_data
from lvctl.signoff.dispersions import Dispersion
from lvctl.signoff.loops import gain_matrix, sampled_loops

__all__ = ["SignoffOptions", "VehicleSignoff", "vehicle_signoff", "guidance_failures",
           "summary_text"]


@dataclass(frozen=True, eq=False)
class VehicleSignoff:
    """Control-loop sign-off per dispersion and the guidance loop.

    Attributes
    ----------
    control : dict of str to SignoffResult
        Per dispersion case (``"nominal"`` first).
    guidance : tuple of GuidanceSlice
        Multirate results after max q (empty if not run).
    spec : SignoffSpec
    guidance_law : DriftGuidance or None
    """

    control: dict
    guidance: tuple
    spec: SignoffSpec
    guidance_law: DriftGuidance | None

    @property
    def meets(self) -> bool:
        """Every slice of every case and every guidance slice meets the requirements."""
        return all(r.meets for r in self.control.values()) and not guidance_failures(self)

    @property
    def slices_meeting(self) -> tuple[int, int]:
        """``(slices meeting every requirement, slices)`` over every case."""
        return (sum(int(sum(s.meets for s in r.slices)) for r in self.control.values()),
                sum(len(r.slices) for r in self.control.values()))

    @property
    def nominal(self) -> SignoffResult:
        """The first (nominal) case."""
        return next(iter(self.control.values()))


def guidance_failures(so: VehicleSignoff) -> list[tuple[float, str]]:
    """Guidance-loop requirement failures: unstable lifted loop, margins below the limits."""
    req = so.spec.requirements
    out = []
    for g in so.guidance:
        if not g.stable:
            out.append((g.t_s, f"guidance loop unstable: spectral radius {g.spectral_radius:.4f}"))
        if g.min_abs_gm_db < req.gain_margin_db:
            out.append((g.t_s, f"guidance |GM| {g.min_abs_gm_db:.2f} dB < {req.gain_margin_db:g}"))
        if g.min_pm_deg < req.phase_margin_deg:
            out.append((g.t_s, f"guidance |PM| {g.min_pm_deg:.1f} deg < "
                                f"{req.phase_margin_deg:g}"))
    return out


def vehicle_signoff(vehicle, gains, t_s, *, filter=None, channel_filters: dict | None = None,
                    trajectory=None, options: SignoffOptions | None = None,
                    **changes) -> VehicleSignoff:
    """Sign off a schedule + filters on a vehicle at slices ``t_s``.

    Parameters
    ----------
    vehicle : lvctl.Vehicle
    gains : GainSchedule, Gains or array
    t_s : array_like
        Slice times (within the trajectory).
    filter, channel_filters :
        As for :func:`~lvctl.signoff.loops.sampled_loops`.
    trajectory : optional
        Trajectory of the slices (default: the vehicle's nominal), e.g. an optimised one.
    options : SignoffOptions, optional
        Sample time, delay, prewarping, modes, slosh, dispersions, requirements
        (``spec``) and the guidance check.
    **changes
        Fields of :class:`SignoffOptions` overriding ``options``.

    Returns
    -------
    VehicleSignoff

    References
    ----------
    Mori (1999), section 5, eq. 26-27, Fig. 13.
    """
    o = resolve_options(SignoffOptions, options, changes, where="vehicle_signoff")
    spec, sample_time_s, delay_s, prewarp_hz = o.spec, o.sample_time_s, o.delay_s, o.prewarp_hz
    n_modes, slosh, dispersions, guidance = o.n_modes, o.slosh, o.dispersions, o.guidance
    guidance_q_Pa = o.guidance_q_Pa
    t = np.atleast_1d(np.asarray(t_s, dtype=float))
    if t.size < 1 or not np.all(np.isfinite(t)):
        raise InputError(f"vehicle_signoff: slice times {t_s!r} must be finite")
    sd = slice_data(vehicle, t, n_modes=n_modes, slosh=slosh, loads=False,
                    trajectory=trajectory)
    cases = [Dispersion("nominal")] + [d for d in (dispersions or ()) if d.name != "nominal"]
    control = {}
    for d in cases:
        lm = linear_models(d.apply(sd))
        loops = sampled_loops(lm, gains, filter=filter, channel_filters=channel_filters,
                              sample_time_s=sample_time_s, delay_s=delay_s,
                              prewarp_hz=prewarp_hz)
        control[d.name] = slice_margins(loops, spec=spec, label=d.name)
    g_res = ()
    if guidance is not None:
        q = np.asarray(sd.flight.q_Pa, dtype=float)
        imax = int(np.argmax(q))
        sel = np.flatnonzero((np.arange(t.size) > imax) & (q < guidance_q_Pa))
        if sel.size:
            sub = linear_models(_take(sd, sel))
            g_res = guidance_signoff(sub, _gains_at(gains, t[sel]), guidance=guidance,
                                     sample_time_s=sample_time_s, filter=filter,
                                     channel_filters=channel_filters, prewarp_hz=prewarp_hz,
                                     delay_s=delay_s)
    return VehicleSignoff(control=control, guidance=g_res, spec=spec, guidance_law=guidance)


def _gains_at(gains, t):
    return gain_matrix(gains, t)


def _take(sd, idx):
    """Slices ``idx`` of a SliceData (every array with a leading slice axis)."""
    import dataclasses

    n = sd.n
    kw = {}
    for f in dataclasses.fields(sd):
        v = getattr(sd, f.name)
        if isinstance(v, np.ndarray) and v.ndim >= 1 and v.shape[0] == n:
            kw[f.name] = v[idx]
        elif f.name == "flight":
            kw[f.name] = dataclasses.replace(v, **{
                g.name: getattr(v, g.name)[idx] for g in dataclasses.fields(v)
                if isinstance(getattr(v, g.name), np.ndarray)
                and getattr(v, g.name).shape[:1] == (n,)})
    return dataclasses.replace(sd, **kw)


def summary_text(so: VehicleSignoff) -> str:
    """Human-readable summary: worst margins per case, failures, guidance.

    Parameters
    ----------
    so : VehicleSignoff
        A sign-off (:func:`vehicle_signoff`).
    """
    lines = []
    for label, r in so.control.items():
        S = r.slices
        fails = r.failures()
        lines.append(f"case {label}: {len(S)} slices, {sum(s.meets for s in S)} meet all "
                     f"requirements")
        if S:
            lines.append(f"  worst |GM| {min(s.min_abs_gm_db for s in S):.2f} dB, worst |PM| "
                         f"{min(s.min_pm_deg for s in S):.1f} deg, smallest delay margin "
                         f"{1e3 * min(s.delay_margin_s for s in S):.1f} ms")
        for t, msg in fails[:20]:
            lines.append(f"  FAIL t = {t:7.2f} s: {msg}")
        if len(fails) > 20:
            lines.append(f"  ... {len(fails) - 20} more failures")
    if so.guidance:
        G = so.guidance
        lines.append(f"guidance loop (T_g = {G[0].result.T_g:g} s) at {len(G)} slices "
                     f"{G[0].t_s:.1f}-{G[-1].t_s:.1f} s: spectral radius max "
                     f"{max(g.spectral_radius for g in G):.4f}, |GM| min "
                     f"{min(g.min_abs_gm_db for g in G):.2f} dB, PM min "
                     f"{min(g.min_pm_deg for g in G):.1f} deg")
        for t, msg in guidance_failures(so):
            lines.append(f"  FAIL t = {t:7.2f} s: {msg}")
    lines.append("ALL REQUIREMENTS MET" if so.meets else "REQUIREMENTS NOT MET")
    return "\n".join(lines) + "\n"
