"""Stability sign-off of a flexible launch vehicle over flight time.

For every time slice: the sampled-data loop broken at ``beta_cmd``
(:func:`lvctl.signoff.loops.sampled_loops`), its exact margins
(:func:`lvctl.stability.margins`: every gain and phase crossover, delay and disk
margins), the loop gain and phase at each bending and slosh peak (frequencies
from the coupled plant's eigenvalues, peak located on a fine grid), and the
requirement checks:

* the closed loop is stable (eigenvalues);
* every phase crossover has ``|GM| >= gain_margin_db`` (the low-frequency one of
  the aerodynamically unstable vehicle is a gain-reduction margin) and every gain
  crossover ``|PM| >= phase_margin_deg`` (``PM = 180 + arg L`` wrapped to
  (-180, 180]: the angular distance of the crossing from -1 on either side; the
  crossings of a phase-stabilised mode circle lie on both sides) -- these include
  the rigid body and any crossover a mode or a filter makes;
* each bending mode is gain stabilised (peak ``<= mode_gain_db``) or phase
  stabilised (loop phase at the peak inside ``phase_window_deg``), per ``policy``;
* optionally a minimum delay margin and disk margin.

The limits are :class:`lvctl.signoff.Requirements` (issue 7 defaults: 6 dB, 30 deg,
-6 dB, (-60, 60) deg). The rigid-body low- and high-frequency gain margins and the
rigid phase margin are reported from the crossovers below ``rigid_fraction`` times
the lowest bending frequency of the slice.

References
----------
.. [1] Mori, H., "Control system design of flexible-body launch vehicles",
   Control Engineering Practice 7 (1999), section 5 (time slices, gain and phase
   stabilisation, digital implementation at 25 ms).
.. [2] Jang, J.-W. et al., Ares-I bending filter design (requirements: rigid GM
   6 dB, PM 30 deg, bending modes gain or phase stabilised).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from lvctl.stability.freqresp import freqresp_batch
from lvctl.stability.margins import loop_response, margins
from lvctl.signoff.checks import SignoffSpec, SliceMargins, check_slice
from lvctl.signoff.loops import SampledLoops
from lvctl.io import write_table

__all__ = ["SignoffSpec", "SliceMargins", "SignoffResult", "slice_margins", "check_slice"]



def _grid_hz(loop, dt: float, n_per_decade: int = 400) -> np.ndarray:
    """Search grid for :func:`margins` stopping short of Nyquist.

    A Tustin low-pass puts a zero of ``L`` exactly at ``z = -1``; the automatic grid of
    :func:`margins` ends there and its phase-crossover refinement meets ``0/0``. This
    grid is the same log grid (refined around lightly damped poles) ending at 0.9999
    of Nyquist; the Nyquist point itself is still checked by ``margins``.
    """
    nyq = 0.5 / dt
    z = np.linalg.eigvals(np.asarray(loop.A, dtype=float))
    z = z[np.abs(z) > 1e-12]
    s = np.log(z.astype(complex)) / dt
    mags = np.abs(s[np.abs(s) > 1e-9]) / (2 * np.pi)
    lo = min(1e-4 * nyq, 0.01 * mags.min()) if mags.size else 1e-4 * nyq
    hi = 0.9999 * nyq
    parts = [np.geomspace(lo, hi, int(np.log10(hi / lo) * n_per_decade) + 1)]
    t = np.concatenate([-np.logspace(2, -3, 30), [0.0], np.logspace(-3, 2, 30)])
    for r in s[s.imag > 0]:
        sigma = max(abs(r.real), 1e-9 * abs(r))
        parts.append((r.imag + sigma * t) / (2 * np.pi))
    f = np.concatenate(parts)
    return np.unique(f[(f > 0) & (f <= hi)])


def _peak(loop, f0, zeta, dt, n=81):
    """Frequency of the largest ``|L|`` within +/- 4 half-power widths of a mode (or 3 %)."""
    half = max(4.0 * max(zeta, 1e-4) * f0, 0.005 * f0)
    half = min(half, 0.03 * f0)
    f = np.linspace(f0 - half, f0 + half, n)
    f = f[(f > 0) & (f < 0.5 / dt)] if dt else f[f > 0]
    if f.size == 0:
        return f0
    return float(f[int(np.argmax(np.abs(loop_response(loop, f))))])

@dataclass(frozen=True, eq=False)
class SignoffResult:
    """Per-slice margins of a design over flight time.

    Attributes
    ----------
    slices : tuple of SliceMargins
    loops : SampledLoops
    spec : SignoffSpec
    freq_hz : ndarray
        Grid of ``response``.
    response : ndarray, shape (n_slices, n_freq), complex
        Loop responses (batched), for the plots.
    label : str
        Dispersion or case label.
    """

    slices: tuple[SliceMargins, ...]
    loops: SampledLoops
    spec: SignoffSpec
    freq_hz: np.ndarray
    response: np.ndarray
    label: str = "nominal"

    @property
    def meets(self) -> bool:
        """Every slice meets every requirement."""
        return all(s.meets for s in self.slices)

    @property
    def t_s(self) -> np.ndarray:
        """Slice times."""
        return np.array([s.t_s for s in self.slices])

    def table(self) -> dict[str, np.ndarray]:
        """Columns (names with units) of the per-slice margin table."""
        S = self.slices
        cols = {"time_s": [s.t_s for s in S], "stable": [float(s.stable) for s in S],
                "meets": [float(s.meets) for s in S]}
        for k in ("gm_low_db", "gm_low_hz", "gm_high_db", "gm_high_hz", "pm_deg", "pm_hz",
                  "min_abs_gm_db", "min_pm_deg", "delay_margin_s", "disk_margin",
                  "disk_gain_margin_db", "disk_phase_margin_deg", "drift_root_rad_s"):
            cols[k] = [getattr(s, k) for s in S]
        code = {"none": 0.0, "gain": 1.0, "phase": 2.0}
        for j, name in enumerate(S[0].mode_names if S else ()):
            cols[f"{name}_hz"] = [s.mode_freq_hz[j] for s in S]
            cols[f"{name}_gain_db"] = [s.mode_gain_db[j] for s in S]
            cols[f"{name}_phase_deg"] = [s.mode_phase_deg[j] for s in S]
            cols[f"{name}_stabilised"] = [code[s.mode_status[j]] for s in S]
        cols["n_failures"] = [float(len(s.failures)) for s in S]
        return {k: np.asarray(v, dtype=float) for k, v in cols.items()}

    def to_csv(self, path, *, meta: dict | None = None):
        """Write the margin table (units in the header) with :func:`lvctl.io.write_table`.

        Every cell is finite so that :func:`lvctl.io.read_table` reads it back: a
        margin with no crossover in its band (``inf`` / ``-inf`` in :meth:`table`) is
        written as ``999`` / ``-999``, the frequency of a missing crossover as ``-1``,
        a missing drift root as ``999``. Column ``<mode>_stabilised``: 0 none, 1 gain,
        2 phase.

        Parameters
        ----------
        path : path-like
        meta : dict, optional
            Extra ``# key: value`` lines.

        Returns
        -------
        pathlib.Path
        """
        req = self.spec.requirements
        info = {"case": self.label, "sample_time_s": self.loops.dt,
                "delay_s": self.loops.delay_s,
                "requirements": f"|GM|>={req.gain_margin_db:g} dB; PM>={req.phase_margin_deg:g} "
                                f"deg; bending {req.bending_policy}: gain<="
                                f"{req.mode_gain_db:g} dB or phase in {req.phase_window_deg}",
                "stabilised_code": "0 none, 1 gain, 2 phase", **(meta or {})}
        cols = {}
        for k, v in self.table().items():
            v = np.where(np.isposinf(v), 999.0, np.where(np.isneginf(v), -999.0, v))
            cols[k] = np.where(np.isnan(v), -1.0 if k.endswith("_hz") else 999.0, v)
        info["missing"] = "margin 999/-999 (no crossover in band), frequency -1, drift root 999"
        return write_table(path, cols, meta=info, comment="lvctl stability sign-off")

    def failures(self) -> list[tuple[float, str]]:
        """Every failed requirement as ``(t_s, message)``."""
        return [(s.t_s, f) for s in self.slices for f in s.failures]


def slice_margins(
    loops: SampledLoops,
    *,
    spec: SignoffSpec | None = None,
    freq_hz: np.ndarray | None = None,
    label: str = "nominal",
) -> SignoffResult:
    """Margins, mode peaks and requirement checks at every slice.

    Parameters
    ----------
    loops : SampledLoops
        From :func:`~lvctl.signoff.loops.sampled_loops`.
    spec : SignoffSpec, optional
        Requirements (defaults of issue 7).
    freq_hz : ndarray, optional
        Grid of the batched response kept for plots (default: 1500 log points 1e-3 Hz
        to Nyquist plus 33 across each mode's resonance, +/- 4 damping ratios).
    label : str
        Case label written to the table.

    Returns
    -------
    SignoffResult

    References
    ----------
    Mori (1999), section 5; Jang et al. (Ares-I requirements).
    """
    spec = SignoffSpec() if spec is None else spec
    dt = loops.dt
    nyq = 0.5 / dt
    if freq_hz is None:  # log grid + points across every mode's resonance (plots)
        fm, zm = loops.mode_freq_hz.ravel(), np.maximum(loops.mode_damping.ravel(), 1e-4)
        u = np.linspace(-4.0, 4.0, 33)
        parts = [np.geomspace(1e-3, 0.999 * nyq, 1500), (fm[:, None] * (1 + zm[:, None] * u))]
        f = np.unique(np.concatenate([x.ravel() for x in parts]))
        f = f[(f > 0) & (f < 0.9995 * nyq)]
    else:
        f = np.asarray(freq_hz, dtype=float)
    resp = freqresp_batch(loops.A, loops.B, loops.C, loops.D, f, sample_time_s=dt)[:, :, 0, 0]
    bend = loops.bending
    out = []
    for k in range(len(loops)):
        L = loops.statespace(k)
        fk = [_peak(L, f0, z0, dt) if f0 < nyq else nyq * 0.999
              for f0, z0 in zip(loops.mode_freq_hz[k], loops.mode_damping[k], strict=True)]
        m = margins(L, peaks_hz=fk, freq_hz=_grid_hz(L, dt))
        fb = loops.mode_freq_hz[k][bend]
        rigid_hi = spec.rigid_fraction * (float(fb.min()) if fb.size else nyq)
        out.append(check_slice(m, t_s=loops.t_s[k], mode_names=loops.mode_names,
                               mode_freq_hz=fk, bending_mask=bend, rigid_hi_hz=rigid_hi,
                               spec=spec, grid_response=resp[k], grid_hz=f))
    return SignoffResult(slices=tuple(out), loops=loops, spec=spec, freq_hz=f, response=resp,
                         label=label)
