"""Evaluation helpers for filtered loops: filter responses and exact closed-loop stability.

References
----------
Mori (1999), section 5 and eq. 26.
"""

from __future__ import annotations

import control
import numpy as np

from lvctl.errors import InputError
from lvctl.filters.digital import tustin_polynomials
from lvctl.stability.freqresp import eval_points

__all__ = ["filter_response", "closed_loop_stable", "loop_at_actuator"]


def filter_response(filt: control.TransferFunction, freq_hz, *, sample_time_s: float | None = None,
                    prewarp_hz: float | None = None) -> np.ndarray:
    """Response of a continuous filter, or of its bilinear digital version at ``sample_time_s``.

    Parameters
    ----------
    filt : control.TransferFunction
        Continuous SISO filter.
    freq_hz : array_like
        Frequencies, Hz.
    sample_time_s : float, optional
        Sampling period: evaluate ``bilinear(filt, sample_time_s)`` at ``exp(j w dt)``.
    prewarp_hz : float, optional
        Prewarp frequency of the digital filter.

    Returns
    -------
    ndarray, complex

    References
    ----------
    Mori (1999), eq. 26.
    """
    num, den = filt.num[0][0], filt.den[0][0]
    if sample_time_s is not None:
        num, den = tustin_polynomials(num, den, sample_time_s, prewarp_hz=prewarp_hz)
    x = eval_points(np.asarray(freq_hz, dtype=float), sample_time_s=sample_time_s)
    return np.polyval(num, x) / np.polyval(den, x)


def closed_loop_stable(loop: control.StateSpace, filt_ss: control.StateSpace) -> tuple[bool, float]:
    """Exact stability of ``1 + L F = 0`` from the closed-loop eigenvalues.

    Parameters
    ----------
    loop : control.StateSpace
        SISO loop ``L``.
    filt_ss : control.StateSpace
        SISO filter ``F`` on the same time base (in series before ``L``).

    Returns
    -------
    stable : bool
    worst : float
        Largest real part (continuous) or spectral radius (discrete).

    References
    ----------
    Mori (1999), section 5.
    """
    AL, BL, CL, DL = (np.asarray(m, dtype=float) for m in (loop.A, loop.B, loop.C, loop.D))
    AF, BF, CF, DF = (np.asarray(m, dtype=float) for m in (filt_ss.A, filt_ss.B, filt_ss.C,
                                                            filt_ss.D))
    nL, nF = AL.shape[0], AF.shape[0]
    A = np.block([[AL, BL @ CF], [np.zeros((nF, nL)), AF]])
    B = np.vstack([BL @ DF, BF])
    C = np.hstack([CL, DL @ CF])
    D = DL @ DF
    Acl = A - B @ np.linalg.solve(np.eye(1) + D, C)
    ev = np.linalg.eigvals(Acl)
    if loop.isdtime(strict=True):
        worst = float(np.max(np.abs(ev)))
        return worst < 1.0, worst
    worst = float(np.max(ev.real))
    return worst < 0.0, worst


def loop_at_actuator(
    plant: control.StateSpace,
    gains,
    *,
    actuator_input: str | None = None,
    channel_filters=None,
    name: str = "loop",
) -> control.StateSpace:
    """SISO loop broken at the actuator command from a plant with named sensor outputs.

    ``L = sum_i k_i F_i(s) y_i / u`` for the control law ``u = -sum_i k_i F_i y_i``
    (characteristic equation ``1 + L = 0``), e.g. ``gains = {"theta_m": a0, "rate_m": a1}``.

    Parameters
    ----------
    plant : control.StateSpace
        From the actuator command (and possibly other inputs) to the sensed signals.
    gains : mapping of str to float
        Gain per plant output name; outputs not named get zero gain.
    actuator_input : str, optional
        Name of the actuator-command input (default: the only input).
    channel_filters : mapping of str to control.TransferFunction or StateSpace, optional
        Fixed shaping filter per sensor channel (same time base as the plant).
    name : str
        System name of the loop.

    Returns
    -------
    control.StateSpace
        SISO, input the actuator command, output ``L``.

    References
    ----------
    Ryan & Scoggins (1966), eq. 2 (channel filters ``T_i(s)``); Mori (1999), Fig. 5.
    """
    if not isinstance(plant, control.StateSpace):
        raise InputError(f"loop_at_actuator: plant must be a control.StateSpace, got {plant!r}")
    outs = list(plant.output_labels)
    unknown = [k for k in gains if k not in outs]
    if unknown:
        raise InputError(f"loop_at_actuator: gains name unknown outputs {unknown}; plant outputs "
                         f"are {outs}")
    if actuator_input is None:
        if plant.ninputs != 1:
            raise InputError(f"loop_at_actuator: plant has inputs {plant.input_labels}; "
                             "name the actuator command with actuator_input=")
        j = 0
    elif actuator_input in plant.input_labels:
        j = plant.input_labels.index(actuator_input)
    else:
        raise InputError(f"loop_at_actuator: no input {actuator_input!r} in {plant.input_labels}")
    A, B = np.asarray(plant.A, float), np.asarray(plant.B, float)[:, j : j + 1]
    C, D = np.asarray(plant.C, float), np.asarray(plant.D, float)[:, j : j + 1]
    k = np.array([float(gains.get(o, 0.0)) for o in outs])
    n = A.shape[0]
    extra_B = []
    # each filtered channel appends the filter's states, driven by that plant output
    for i, o in enumerate(outs):
        filt = (channel_filters or {}).get(o)
        if filt is None or k[i] == 0.0:
            continue
        fs = control.ss(filt)
        if fs.dt != plant.dt or not fs.issiso():
            raise InputError(f"loop_at_actuator: filter of {o!r} must be SISO with dt={plant.dt}")
        extra_B.append((i, fs))
    nf = sum(fs.nstates for _, fs in extra_B)
    Abig = np.zeros((n + nf, n + nf))
    Abig[:n, :n] = A
    Bbig = np.zeros((n + nf, 1))
    Bbig[:n] = B
    Cbig = np.zeros((1, n + nf))
    Dbig = np.zeros((1, 1))
    for i, o in enumerate(outs):
        if (channel_filters or {}).get(o) is None or k[i] == 0.0:
            Cbig[0, :n] += k[i] * C[i]
            Dbig[0, 0] += k[i] * D[i, 0]
    off = n
    for i, fs in extra_B:
        m = fs.nstates
        Af, Bf, Cf, Df = (np.asarray(x, float) for x in (fs.A, fs.B, fs.C, fs.D))
        sl = slice(off, off + m)
        Abig[sl, sl] = Af
        Abig[sl, :n] = Bf @ C[i : i + 1]
        Bbig[sl] = Bf @ D[i : i + 1]
        Cbig[0, :n] += k[i] * Df[0, 0] * C[i]
        Cbig[0, sl] = k[i] * Cf[0]
        Dbig[0, 0] += k[i] * Df[0, 0] * D[i, 0]
        off += m
    return control.StateSpace(Abig, Bbig, Cbig, Dbig, plant.dt, inputs=[plant.input_labels[j]],
                              outputs=["L"], name=name)
