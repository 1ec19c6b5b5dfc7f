"""Sampled-data loops of the flexible vehicle with its digital autopilot, at time slices.

The flight computer samples the gyros, the accelerometer (and an angle-of-attack
sensor if its gain is used) every ``T_c``, computes

    beta_cmd[k] = -F_d(z) [a0 theta_gyro + a1 q_gyro + g2 a_acc + b0 alpha][k]

with the bending filter ``F`` implemented digitally by the bilinear transform
(Mori eq. 26), and holds ``beta_cmd`` over one period (zero-order hold), after an
optional computation delay. The plant is discretised exactly (one matrix
exponential per slice, :func:`lvctl.stability.zoh_discretise`), so aliasing of the
bending modes is exact, not the ``P(s) ZOH(s)`` approximation. The loop is broken
at ``beta_cmd``: ``L(z) = F_d(z) g^T P_d(z)`` with the closed loop ``L / (1 + L)``
(the convention of :func:`lvctl.stability.margins`).

References
----------
.. [1] Mori, H., "Control system design of flexible-body launch vehicles",
   Control Engineering Practice 7 (1999), section 5, eq. 26 (bilinear digital
   filter, ``T = 25 ms``) and Fig. 5 (the loop).
.. [2] Franklin, Powell & Workman (1998), Digital Control of Dynamic Systems,
   section 4.3 (exact ZOH discretisation, fractional delays).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import control
import numpy as np

from lvctl.errors import InputError
from lvctl.stability.sampled import zoh_discretise
from lvctl.autopilot import GainSchedule, Gains
from lvctl.filters import bilinear, realise

__all__ = ["MEASUREMENTS", "SampledLoops", "gain_matrix", "plant_modes", "digital_filter",
           "measurement_indices", "discrete_plants", "close_law", "controller",
           "sampled_loops"]

#: Measurements of the control law, in the order of the gains ``a0, a1, g2, b0``.
MEASUREMENTS = ("theta_gyro", "q_gyro", "a_acc", "alpha")


@dataclass(frozen=True, eq=False)
class SampledLoops:
    """Discrete open loops at ``n`` slices, broken at ``beta_cmd`` (slice axis first).

    Attributes
    ----------
    t_s : ndarray, shape (n,)
        Flight times.
    A, B, C, D : ndarray
        Stacked discrete loop ``L(z)`` (SISO), shapes ``(n, nx, nx)``, ``(n, nx, 1)``,
        ``(n, 1, nx)``, ``(n, 1, 1)``.
    dt : float
        Control period ``T_c``, s.
    delay_s : float
        Computation delay included in the plant discretisation.
    gains : ndarray, shape (n, 4)
        ``a0, a1_s, g2_s2_per_m, b0`` of each slice.
    mode_names : tuple of str
        ``bending_1 ...`` then ``slosh_<tank>``.
    mode_freq_hz, mode_damping : ndarray, shape (n, n_modes)
        Frequency (imaginary part of the plant eigenvalue, Hz) and damping ratio of
        each flexible mode of the coupled plant.
    filter : control.TransferFunction or None
        Continuous bending filter; ``digital`` its bilinear version at ``dt``.
    digital : control.TransferFunction or None
    channel_filters : dict
        Continuous per-measurement filters (also implemented by ``bilinear``).
    """

    t_s: np.ndarray
    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    dt: float
    delay_s: float
    gains: np.ndarray
    mode_names: tuple[str, ...]
    mode_freq_hz: np.ndarray
    mode_damping: np.ndarray
    filter: object = None
    digital: object = None
    channel_filters: dict = field(default_factory=dict)

    def __len__(self) -> int:
        """Number of slices."""
        return int(self.t_s.size)

    @property
    def bending(self) -> np.ndarray:
        """Boolean mask of the bending modes in ``mode_names``."""
        return np.array([m.startswith("bending") for m in self.mode_names], dtype=bool)

    def statespace(self, k: int) -> control.StateSpace:
        """Slice ``k`` as a discrete ``control.StateSpace`` (input ``v``, output ``L``)."""
        return control.ss(self.A[k], self.B[k], self.C[k], self.D[k], self.dt,
                          inputs=["v"], outputs=["L"])


def gain_matrix(gains, t_s: np.ndarray) -> np.ndarray:
    """Gains ``(n, 4)`` = ``a0, a1_s, g2_s2_per_m, b0`` at the slice times.

    Parameters
    ----------
    gains : GainSchedule, Gains or array_like (n, 4) or (4,)
        A schedule is interpolated at ``t_s``; one set of gains is repeated.
    t_s : ndarray
        Slice times.

    Returns
    -------
    ndarray, shape (n, 4)
    """
    t = np.atleast_1d(np.asarray(t_s, dtype=float))
    g = gains.at(t) if isinstance(gains, GainSchedule) else gains
    if isinstance(g, Gains):
        arr = np.column_stack([np.broadcast_to(np.asarray(x, dtype=float), t.shape)
                               for x in (g.a0, g.a1_s, g.g2_s2_per_m, g.b0)])
    else:
        arr = np.asarray(g, dtype=float)
        if arr.shape == (4,):
            arr = np.tile(arr, (t.size, 1))
    if arr.shape != (t.size, 4) or not np.all(np.isfinite(arr)):
        raise InputError(f"gains must be finite [a0, a1_s, g2_s2_per_m, b0] for {t.size} slices,"
                         f" got shape {arr.shape}")
    return arr


def plant_modes(plant) -> tuple[tuple[str, ...], np.ndarray, np.ndarray]:
    """Bending and slosh modes of the coupled plant: names, frequencies (Hz), damping.

    Each mode's nominal frequency (from the slice data) is matched, greedily in order,
    to the nearest unassigned plant eigenvalue in the upper half plane; the frequency
    reported is that eigenvalue's imaginary part (where the loop peaks).

    Parameters
    ----------
    plant : lvctl.models.LinearModels

    Returns
    -------
    names : tuple of str
    freq_hz, damping : ndarray, shape (n, n_modes)
    """
    sd = plant.slices
    names = tuple(f"bending_{i + 1}" for i in range(sd.n_modes)) + tuple(
        f"slosh_{s}" for s in sd.slosh_names)
    w0 = np.concatenate([sd.mode_omega_rad_s, sd.slosh_omega_rad_s], axis=1)
    n, nm = w0.shape
    f = np.empty((n, nm))
    z = np.empty((n, nm))
    for k in range(n):
        lam = np.linalg.eigvals(plant.A[k])
        lam = lam[lam.imag > 1e-9]
        used = np.zeros(lam.size, dtype=bool)
        for j in range(nm):
            d = np.where(used, np.inf, np.abs(np.abs(lam) - w0[k, j]) / w0[k, j])
            i = int(np.argmin(d))
            used[i] = True
            f[k, j] = lam[i].imag / (2 * np.pi)
            z[k, j] = -lam[i].real / abs(lam[i])
    return names, f, z


def digital_filter(filt, sample_time_s: float, *, prewarp_hz: float | None = None):
    """Bilinear digital filter and its state-space matrices (identity when ``filt`` is None).

    Parameters
    ----------
    filt : control.TransferFunction or None
        Continuous SISO filter.
    sample_time_s : float
        Control period.
    prewarp_hz : float, optional

    Returns
    -------
    digital : control.TransferFunction or None
    Af, Bf, Cf, Df : ndarray

    References
    ----------
    Mori (1999), eq. 26.
    """
    if filt is None:
        return None, np.zeros((0, 0)), np.zeros((0, 1)), np.zeros((1, 0)), np.ones((1, 1))

    if not isinstance(filt, (control.TransferFunction, control.StateSpace)) or not filt.issiso():
        raise InputError(f"bending filter must be a SISO control.TransferFunction, got {filt!r}")
    if filt.isdtime(strict=True):
        raise InputError("bending filter must be continuous (it is discretised by bilinear)")
    dig = bilinear(control.tf(filt), sample_time_s, prewarp_hz=prewarp_hz)
    ss = realise(dig)
    return dig, *(np.asarray(m, dtype=float) for m in (ss.A, ss.B, ss.C, ss.D))


def controller(g: np.ndarray, channels: dict, fwd) -> tuple[np.ndarray, ...]:
    """Stacked digital law ``u = F_d (-sum_i g_i H_i y_i)`` from the four measurements.

    Parameters
    ----------
    g : ndarray, shape (n, 4)
        Gains per slice (:func:`gain_matrix`).
    channels : dict of str to tuple
        ``(Af, Bf, Cf, Df)`` of each filtered measurement (:func:`digital_filter`).
    fwd : tuple
        ``(Af, Bf, Cf, Df)`` of the forward filter.

    Returns
    -------
    Ak, Bk, Ck, Dk : ndarray
        Stacks of shapes ``(n, nk, nk)``, ``(n, nk, 4)``, ``(n, 1, nk)``, ``(n, 1, 4)``.
    """
    n = g.shape[0]
    blocks = [channels.get(m) for m in MEASUREMENTS]
    sizes = [0 if b is None else b[0].shape[0] for b in blocks]
    nh, nf = sum(sizes), fwd[0].shape[0]
    Ch, Dh = np.zeros((4, nh)), np.eye(4)
    Ah, Bh = np.zeros((nh, nh)), np.zeros((nh, 4))
    o = 0
    for i, b in enumerate(blocks):
        if b is None:
            continue
        Ai, Bi, Ci, Di = b
        s = slice(o, o + sizes[i])
        Ah[s, s], Bh[s, i:i + 1], Ch[i:i + 1, s], Dh[i, i] = Ai, Bi, Ci, Di[0, 0]
        o += sizes[i]
    Af, Bf, Cf, Df = fwd
    eC, eD = -g @ Ch, -g @ Dh  # (n, nh), (n, 4): summed, with the law's minus sign
    nk = nh + nf
    Ak, Bk = np.zeros((n, nk, nk)), np.zeros((n, nk, 4))
    Ck, Dk = np.zeros((n, 1, nk)), np.zeros((n, 1, 4))
    Ak[:, :nh, :nh], Bk[:, :nh] = Ah, Bh
    Ak[:, nh:, :nh] = Bf[None] * eC[:, None, :]
    Ak[:, nh:, nh:] = Af
    Bk[:, nh:] = Bf[None] * eD[:, None, :]
    Ck[:, 0, :nh], Ck[:, 0, nh:] = Df[0, 0] * eC, Cf[0]
    Dk[:, 0] = Df[0, 0] * eD
    return Ak, Bk, Ck, Dk


def measurement_indices(plant) -> tuple[list[int], int]:
    """Output indices of :data:`MEASUREMENTS` and the input index of ``beta_cmd``.

    Parameters
    ----------
    plant : lvctl.models.LinearModels

    Returns
    -------
    im : list of int
    ib : int

    Raises
    ------
    InputError
        A measurement output is missing.
    """
    names = list(plant.output_names)
    missing = [m for m in MEASUREMENTS if m not in names]
    if missing:
        raise InputError(f"plant lacks measurement outputs {missing}")
    return [names.index(m) for m in MEASUREMENTS], list(plant.input_names).index("beta_cmd")


def discrete_plants(plant, sample_time_s: float, *, delay_s: float = 0.0):
    """Exact ZOH plants from ``beta_cmd`` to :data:`MEASUREMENTS` at every slice.

    States nothing depends on (the drift ``z``: an integrator the law does not see)
    are unobservable poles at ``s = 0`` of every loop and are left out.

    Parameters
    ----------
    plant : lvctl.models.LinearModels
    sample_time_s : float
    delay_s : float
        Computation delay (fractional allowed).

    Returns
    -------
    Ad, Bd, Cd, Dd : ndarray
        Stacks of shapes ``(n, nx, nx)``, ``(n, nx, 1)``, ``(n, 4, nx)``, ``(n, 4, 1)``.

    References
    ----------
    Franklin, Powell & Workman (1998), 4.3.
    """
    im, ib = measurement_indices(plant)
    keep = np.flatnonzero(np.any(plant.A != 0, axis=(0, 1)) | np.any(plant.C[:, im] != 0,
                                                                        axis=(0, 1)))
    mats = []
    for k in range(plant.A.shape[0]):
        pk = control.ss(plant.A[k][np.ix_(keep, keep)], plant.B[k][keep, ib:ib + 1],
                        plant.C[k][np.ix_(im, keep)], plant.D[k][im, ib:ib + 1])
        pd = zoh_discretise(pk, float(sample_time_s), delay_s=delay_s)
        mats.append(tuple(np.asarray(m, dtype=float) for m in (pd.A, pd.B, pd.C, pd.D)))
    return tuple(np.stack([m[i] for m in mats]) for i in range(4))


def close_law(Ad, Bd, Cd, Dd, Ak, Bk, Ck, Dk):
    """Open loop broken at ``beta_cmd``: plant ``v -> y``, law ``y -> u``, ``L = -u / v``.

    Parameters
    ----------
    Ad, Bd, Cd, Dd : ndarray
        Discrete plants (:func:`discrete_plants`).
    Ak, Bk, Ck, Dk : ndarray
        Stacked digital law from the four measurements to ``u``.

    Returns
    -------
    A, B, C, D : ndarray
        Stacked SISO loop.
    """
    n, nxd, nk = Ad.shape[0], Ad.shape[1], Ak.shape[1]
    A = np.zeros((n, nxd + nk, nxd + nk))
    A[:, :nxd, :nxd] = Ad
    A[:, nxd:, :nxd] = Bk @ Cd
    A[:, nxd:, nxd:] = Ak
    B = np.concatenate([Bd, Bk @ Dd], axis=1)
    C = -np.concatenate([Dk @ Cd, Ck], axis=2)
    D = -(Dk @ Dd)
    return A, B, C, D


def sampled_loops(
    plant,
    gains,
    *,
    filter=None,
    channel_filters: dict | None = None,
    sample_time_s: float = 0.025,
    delay_s: float = 0.0,
    prewarp_hz: float | None = None,
) -> SampledLoops:
    """Sampled-data open loops at every slice of ``plant``, broken at ``beta_cmd``.

    Parameters
    ----------
    plant : lvctl.models.LinearModels
        Stacked flexible models (``linearize(vehicle, t_s)``).
    gains : GainSchedule, Gains or array_like (n, 4)
        Autopilot gains (a schedule is read at the plant's slice times).
    filter : control.TransferFunction, optional
        Continuous forward-path bending filter, implemented by :func:`bilinear`.
    channel_filters : dict of str to control.TransferFunction, optional
        Continuous filter per measurement (``theta_gyro``, ``q_gyro``, ``a_acc``,
        ``alpha``), also implemented by :func:`bilinear`.
    sample_time_s : float
        Control period ``T_c`` (Mori's H-I flight computer: 25 ms).
    delay_s : float
        Computation delay from sampling to the new hold value (fractional allowed).
    prewarp_hz : float, optional
        Prewarp frequency of the digital filters.

    Returns
    -------
    SampledLoops

    References
    ----------
    Mori (1999), section 5 and eq. 26; Franklin, Powell & Workman (1998), 4.3.
    """
    T = float(sample_time_s)
    if not (np.isfinite(T) and T > 0):
        raise InputError(f"sample_time_s={sample_time_s!r} must be finite and > 0")
    t = np.asarray(plant.t_s, dtype=float)
    g = gain_matrix(gains, t)
    dig, *fwd = digital_filter(filter, T, prewarp_hz=prewarp_hz)
    chan = {}
    for m, h in (channel_filters or {}).items():
        if m not in MEASUREMENTS:
            raise InputError(f"channel_filters: {m!r} is not one of {list(MEASUREMENTS)}")
        if h is not None:
            chan[m] = digital_filter(h, T, prewarp_hz=prewarp_hz)[1:]
    Ak, Bk, Ck, Dk = controller(g, chan, fwd)
    Ad, Bd, Cd, Dd = discrete_plants(plant, T, delay_s=delay_s)
    A, B, C, D = close_law(Ad, Bd, Cd, Dd, Ak, Bk, Ck, Dk)
    mnames, mf, mz = plant_modes(plant)
    return SampledLoops(t_s=t, A=A, B=B, C=C, D=D, dt=T, delay_s=float(delay_s), gains=g,
                        mode_names=mnames, mode_freq_hz=mf, mode_damping=mz,
                        filter=filter, digital=dig, channel_filters=dict(channel_filters or {}))
