"""Loops of the flexible vehicle with its autopilot, at time slices.

The plant is the linear flexible model (:func:`lvctl.models.linearize`); the
controller is the autopilot law ``beta_c = -F(s)[a0 T_theta theta_err + a1 T_q q +
g2 T_a a_acc + b0 T_alpha alpha]`` with the gains of each slice (a
:class:`~lvctl.autopilot.GainSchedule` or :class:`~lvctl.autopilot.Gains`) and
shaping filters common to all slices. The loop is broken at the actuator command
``beta_cmd`` (default) or at one of the measurements; the open loop ``L`` is returned
with the sign convention of :func:`lvctl.stability.margins`: the closed loop is
``L/(1+L)`` (negative feedback), so a stable design has positive gain margins.
Everything is stacked over slices (slice axis first) for the batched frequency
response.

References
----------
.. [1] Mori (1999), section 5 and Fig. 5: stability in time slices, the loop.
"""

from __future__ import annotations

from dataclasses import dataclass

import control
import numpy as np

from lvctl.errors import InputError
from lvctl.autopilot import GainSchedule, Gains
from lvctl.signoff.loops import measurement_indices

__all__ = ["LoopSet", "FilterSet", "controller_matrices", "open_loops", "closed_loops"]

_MEAS = ("theta_gyro", "q_gyro", "a_acc", "alpha")
_FILTERS = ("attitude", "rate", "accel", "alpha", "forward")


@dataclass(frozen=True)
class FilterSet:
    """Continuous shaping filters of the control law (``None``: unity).

    Attributes
    ----------
    attitude, rate, accel, alpha : SISO LTI or None
        Filters on each measurement.
    forward : SISO LTI or None
        Filter on the summed command (bending filter, lag filter).
    """

    attitude: object | None = None
    rate: object | None = None
    accel: object | None = None
    alpha: object | None = None
    forward: object | None = None


def _ss(sys, name):
    if sys is None:
        return np.zeros((0, 0)), np.zeros((0, 1)), np.zeros((1, 0)), np.ones((1, 1))
    s = control.ss(sys)
    if s.ninputs != 1 or s.noutputs != 1 or s.isdtime(strict=True):
        raise InputError(f"filter {name!r} must be a continuous SISO system")
    return (np.asarray(s.A, float), np.asarray(s.B, float), np.asarray(s.C, float),
            np.asarray(s.D, float))


def controller_matrices(gains: np.ndarray, filters: FilterSet | None = None):
    """Stacked controller state space from the four measurements to ``beta_c``.

    Parameters
    ----------
    gains : ndarray, shape (n, 4)
        ``a0, a1_s, g2_s2_per_m, b0`` per slice.
    filters : FilterSet, optional

    Returns
    -------
    Ak, Bk, Ck, Dk : ndarray
        Shapes ``(n, nk, nk)``, ``(n, nk, 4)``, ``(n, 1, nk)``, ``(n, 1, 4)``.
    """
    f = filters or FilterSet()
    meas = [_ss(getattr(f, k), k) for k in _FILTERS[:4]]
    Af, Bf, Cf, Df = _ss(f.forward, "forward")
    sizes = [m[0].shape[0] for m in meas]
    nt = sum(sizes)
    AT = np.zeros((nt, nt))
    BT = np.zeros((nt, 4))
    CT = np.zeros((4, nt))
    DT = np.zeros((4, 4))
    o = 0
    for i, (A, B, C, D) in enumerate(meas):
        s = sizes[i]
        AT[o:o + s, o:o + s] = A
        BT[o:o + s, i:i + 1] = B
        CT[i:i + 1, o:o + s] = C
        DT[i, i] = D[0, 0]
        o += s
    g = -np.asarray(gains, dtype=float)  # (n, 4): the summing row with the law's minus sign
    n = g.shape[0]
    nf = Af.shape[0]
    nk = nt + nf
    Ak = np.zeros((n, nk, nk))
    Bk = np.zeros((n, nk, 4))
    Ck = np.zeros((n, 1, nk))
    Dk = np.zeros((n, 1, 4))
    Ak[:, :nt, :nt] = AT
    Bk[:, :nt, :] = BT
    gC = g @ CT  # (n, nt): row gain times filter outputs
    gD = g @ DT  # (n, 4)
    Ak[:, nt:, :nt] = Bf[None, :, :] * gC[:, None, :]
    Ak[:, nt:, nt:] = Af
    Bk[:, nt:, :] = Bf[None, :, :] * gD[:, None, :]
    Ck[:, 0, :nt] = Df[0, 0] * gC
    Ck[:, 0, nt:] = Cf[0]
    Dk[:, 0, :] = Df[0, 0] * gD
    return Ak, Bk, Ck, Dk


@dataclass(frozen=True, eq=False)
class LoopSet:
    """Stacked linear systems over slices (continuous), slice axis first."""

    t_s: np.ndarray
    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    input_names: tuple[str, ...]
    output_names: tuple[str, ...]
    state_names: tuple[str, ...]

    def __len__(self) -> int:
        """Number of slices."""
        return int(self.t_s.size)

    def statespace(self, k: int) -> control.StateSpace:
        """Slice ``k`` as a named ``control.StateSpace``."""
        return control.ss(self.A[k], self.B[k], self.C[k], self.D[k],
                          inputs=list(self.input_names), outputs=list(self.output_names),
                          states=list(self.state_names))


def _gain_matrix(gains, t_s: np.ndarray) -> np.ndarray:

    if isinstance(gains, GainSchedule):
        g = gains.at(t_s)
    else:
        g = gains
    if isinstance(g, Gains):
        arr = np.stack([g.a0, g.a1_s, g.g2_s2_per_m, g.b0], axis=1)
        if arr.shape[0] == 1 and t_s.size > 1:
            arr = np.repeat(arr, t_s.size, axis=0)
        if arr.shape[0] != t_s.size:
            raise InputError(f"gains have {arr.shape[0]} slices, the plant {t_s.size}")
        return arr
    arr = np.atleast_2d(np.asarray(g, dtype=float))
    if arr.shape != (t_s.size, 4):
        raise InputError(f"gains must be (n_slices, 4) [a0, a1_s, g2, b0]; got {arr.shape}")
    return arr


def _plant_parts(plant):

    im, ib = measurement_indices(plant)
    if np.abs(plant.D[:, im, ib]).max() > 0:
        raise InputError("plant measurements must not depend directly on beta_cmd")
    return im, ib


def open_loops(plant, gains, *, filters: FilterSet | None = None,
               break_at: str = "beta_cmd") -> LoopSet:
    """Open loops ``L`` at every slice, broken at ``beta_cmd`` or at a measurement.

    Parameters
    ----------
    plant : lvctl.models.LinearModels
        Stacked flexible models (``linearize(vehicle, t_s)``).
    gains : GainSchedule, Gains or ndarray (n, 4)
        The autopilot gains (a schedule is read at the plant's slice times).
    filters : FilterSet, optional
        Shaping filters.
    break_at : str
        ``"beta_cmd"`` or one of ``theta_gyro``, ``q_gyro``, ``a_acc``, ``alpha``.

    Returns
    -------
    LoopSet
        SISO loops (input ``v``, output ``L``) with ``L/(1+L)`` the closed loop.
    """
    im, ib = _plant_parts(plant)
    t = plant.t_s
    Ak, Bk, Ck, Dk = controller_matrices(_gain_matrix(gains, t), filters)
    Ap, Bp, Cp = plant.A, plant.B[:, :, ib:ib + 1], plant.C[:, im, :]
    n, nx = Ap.shape[0], Ap.shape[1]
    nk = Ak.shape[1]
    A = np.zeros((n, nx + nk, nx + nk))
    if break_at == "beta_cmd":
        # v -> plant -> measurements -> controller -> beta_c; L = -beta_c / v
        A[:, :nx, :nx] = Ap
        A[:, nx:, :nx] = Bk @ Cp
        A[:, nx:, nx:] = Ak
        B = np.concatenate([Bp, np.zeros((n, nk, 1))], axis=1)
        C = -np.concatenate([Dk @ Cp, Ck], axis=2)
        D = np.zeros((n, 1, 1))
    elif break_at in _MEAS:
        j = _MEAS.index(break_at)
        keep = [i for i in range(4) if i != j]
        # measurement j replaced by v; the other three closed: beta_cmd = Ck xk + Dk[keep] y
        A[:, :nx, :nx] = Ap + Bp @ Dk[:, :, keep] @ Cp[:, keep, :]
        A[:, :nx, nx:] = Bp @ Ck
        A[:, nx:, :nx] = Bk[:, :, keep] @ Cp[:, keep, :]
        A[:, nx:, nx:] = Ak
        B = np.concatenate([Bp @ Dk[:, :, j:j + 1], Bk[:, :, j:j + 1]], axis=1)
        C = -np.concatenate([Cp[:, j:j + 1, :], np.zeros((n, 1, nk))], axis=2)
        D = np.zeros((n, 1, 1))
    else:
        raise InputError(f"break_at must be 'beta_cmd' or one of {list(_MEAS)}, got {break_at!r}")
    states = tuple(plant.state_names) + tuple(f"ctl{i}" for i in range(nk))
    return LoopSet(t_s=t, A=A, B=B, C=C, D=D, input_names=("v",), output_names=("L",),
                   state_names=states)


def closed_loops(plant, gains, *, filters: FilterSet | None = None) -> LoopSet:
    """Closed loops at every slice: input ``alpha_w``, outputs every plant output and ``beta_cmd``.

    Parameters
    ----------
    plant : lvctl.models.LinearModels
    gains : GainSchedule, Gains or ndarray (n, 4)
    filters : FilterSet, optional

    Returns
    -------
    LoopSet
    """
    im, ib = _plant_parts(plant)
    t = plant.t_s
    Ak, Bk, Ck, Dk = controller_matrices(_gain_matrix(gains, t), filters)
    iw = list(plant.input_names).index("alpha_w")
    Ap, Bb, Bw = plant.A, plant.B[:, :, ib:ib + 1], plant.B[:, :, iw:iw + 1]
    Cm, Dmw = plant.C[:, im, :], plant.D[:, im, iw:iw + 1]
    n, nx = Ap.shape[0], Ap.shape[1]
    nk = Ak.shape[1]
    A = np.zeros((n, nx + nk, nx + nk))
    A[:, :nx, :nx] = Ap + Bb @ Dk @ Cm
    A[:, :nx, nx:] = Bb @ Ck
    A[:, nx:, :nx] = Bk @ Cm
    A[:, nx:, nx:] = Ak
    B = np.concatenate([Bw + Bb @ Dk @ Dmw, Bk @ Dmw], axis=1)
    ny = plant.C.shape[1]
    C = np.zeros((n, ny + 1, nx + nk))
    C[:, :ny, :nx] = plant.C + plant.D[:, :, ib:ib + 1] @ Dk @ Cm
    C[:, :ny, nx:] = plant.D[:, :, ib:ib + 1] @ Ck
    C[:, ny, :nx] = (Dk @ Cm)[:, 0, :]
    C[:, ny, nx:] = Ck[:, 0, :]
    D = np.zeros((n, ny + 1, 1))
    D[:, :ny] = plant.D[:, :, iw:iw + 1] + plant.D[:, :, ib:ib + 1] @ Dk @ Dmw
    D[:, ny] = (Dk @ Dmw)[:, 0]
    states = tuple(plant.state_names) + tuple(f"ctl{i}" for i in range(nk))
    return LoopSet(t_s=t, A=A, B=B, C=C, D=D, input_names=("alpha_w",),
                   output_names=tuple(plant.output_names) + ("beta_cmd",), state_names=states)
