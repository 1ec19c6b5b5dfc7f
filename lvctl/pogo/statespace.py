"""First-order state-space form of the lumped POGO loop (``control.StateSpace``).

States: per mode ``u_i, u_i'``; per line ``Q_s, p_s, Q_d`` and, with an
accumulator, its volume ``V_a`` and flow ``V_a'``; the chamber pressure ``p_c``.
The open loop runs from the chamber pressure that drives the structure
(input ``pc_in``) to the chamber pressure the feed system produces (output
``pc``); the POGO loop is its *positive* unit feedback. Requires ``L_p + L_d > 0``,
``tau_c > 0`` and, with an accumulator, ``L_a > 0`` (otherwise those variables
are algebraic: use :func:`lvctl.pogo.descriptor.pogo_pencil`).

References
----------
.. [1] Mori, H., Control Engineering Practice 7 (1999), eq. 28 and 31-36 (lumped line).
"""

from __future__ import annotations

from collections.abc import Sequence

import control
import numpy as np

from lvctl.errors import InputError
from lvctl.pogo.model import Engine, FeedLine, ModalState

__all__ = ["pogo_statespace", "closed_loop_statespace"]


def pogo_statespace(
    modes: Sequence[ModalState],
    lines: Sequence[FeedLine],
    engine: Engine,
    *,
    propulsion_gain: float = 1.0,
) -> control.StateSpace:
    """Open POGO loop ``pc_in -> pc`` as a ``control.StateSpace`` (lumped feedline).

    Parameters
    ----------
    modes : sequence of ModalState
        Axial modes at one flight time.
    lines : sequence of FeedLine
        Active lines.
    engine : Engine
        Engine (``combustion_lag_s > 0``).
    propulsion_gain : float
        Factor on the thrust gains.

    Returns
    -------
    control.StateSpace
        Frequency response equal to :func:`lvctl.pogo.transfer.loop_gain` with
        ``lumped=True``.

    Raises
    ------
    InputError
        When a required inertance or lag is zero.

    References
    ----------
    Mori (1999), eq. 28, 31-36.
    """
    if not engine.combustion_lag_s > 0:
        raise InputError("pogo_statespace: engine.combustion_lag_s must be > 0 (use the pencil)")
    names = []
    for m in modes:
        names += [f"u:{m.name}", f"du:{m.name}"]
    for ln in lines:
        if not ln.discharge_inertance_kg_m4 > 0:
            raise InputError(f"pogo_statespace: line {ln.name!r}: discharge_inertance_kg_m4 "
                             "must be > 0 (use the pencil)")
        names += [f"Qs:{ln.name}", f"ps:{ln.name}", f"Qd:{ln.name}"]
        if ln.accumulator is not None:
            if not ln.accumulator.inertance_kg_m4 > 0:
                raise InputError(f"pogo_statespace: line {ln.name!r}: accumulator "
                                 "inertance_kg_m4 must be > 0 (use the pencil)")
            names += [f"Va:{ln.name}", f"Wa:{ln.name}"]
    names.append("pc")
    ix = {n: i for i, n in enumerate(names)}
    n = len(names)
    A, B = np.zeros((n, n)), np.zeros((n, 1))
    # modal acceleration a_i = acc[i] @ x + bacc[i] * pc_in
    acc, bacc = np.zeros((len(modes), n)), np.zeros(len(modes))
    for i, m in enumerate(modes):
        w, z = m.omega_rad_s, m.damping
        iu, iv = ix[f"u:{m.name}"], ix[f"du:{m.name}"]
        acc[i, iu], acc[i, iv] = -(w**2), -2 * z * w
        bacc[i] = propulsion_gain * m.thrust_gain(engine)
        A[iu, iv] = 1.0
        A[iv] = acc[i]
        B[iv, 0] = bacc[i]
    ipc = ix["pc"]
    for ln in lines:
        qs, ps, qd = ix[f"Qs:{ln.name}"], ix[f"ps:{ln.name}"], ix[f"Qd:{ln.name}"]
        rho_h = ln.density_kg_m3 * ln.tank_height_m
        for i, m in enumerate(modes):  # eq. 31-32 lumped: L_l Q_s' = p_t - p_s
            A[qs] += rho_h * m.shape_tank[ln.name] * acc[i] / ln.inertance_kg_m4
            B[qs, 0] += rho_h * m.shape_tank[ln.name] * bacc[i] / ln.inertance_kg_m4
            A[ps, ix[f"du:{m.name}"]] += ln.area_m2 * m.shape_pump[ln.name] / (
                ln.cavitation_compliance_m3_Pa)
        A[qs, ps] -= 1.0 / ln.inertance_kg_m4
        cb = ln.cavitation_compliance_m3_Pa  # eq. 33-34: C_b p_s' = Q_s - V_a' - Q_d + A_l U_p u'
        A[ps, qs], A[ps, qd] = 1.0 / cb, -1.0 / cb
        if ln.accumulator is not None:
            va, wa, ac = ix[f"Va:{ln.name}"], ix[f"Wa:{ln.name}"], ln.accumulator
            A[ps, wa] = -1.0 / cb
            A[va, wa] = 1.0
            A[wa, ps] = 1.0 / ac.inertance_kg_m4
            A[wa, wa] = -ac.resistance_Pa_s_m3 / ac.inertance_kg_m4
            A[wa, va] = -ac.stiffness_Pa_m3 / ac.inertance_kg_m4
        ld = ln.discharge_inertance_kg_m4  # eq. 35
        A[qd, ps], A[qd, ipc] = ln.pump_gain / ld, -1.0 / ld
        A[qd, qd] = -ln.discharge_resistance_Pa_s_m3 / ld
        A[ipc, qd] = engine.combustion_gain(ln) / engine.combustion_lag_s  # eq. 36
    A[ipc, ipc] = -1.0 / engine.combustion_lag_s
    C = np.zeros((1, n))
    C[0, ipc] = 1.0
    return control.ss(A, B, C, np.zeros((1, 1)), inputs=["pc_in"], outputs=["pc"],
                      states=names, name="pogo_open_loop")


def closed_loop_statespace(sys: control.StateSpace) -> control.StateSpace:
    """Close the POGO loop (positive unit feedback ``pc_in = pc``).

    Parameters
    ----------
    sys : control.StateSpace
        The open POGO loop (:func:`pogo_statespace`), input ``pc_in``, output ``pc``.
    """
    return control.feedback(sys, 1, sign=+1)
