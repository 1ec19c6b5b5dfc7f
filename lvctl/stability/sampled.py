"""Sampled-data loops: zero-order hold, computation delay and exact aliasing.

A continuous plant driven through a zero-order hold at period ``T`` and sampled
at the same instants is exactly a discrete system (the plant is discretised,
not approximated by ``P(s) ZOH(s)``). A computation delay ``tau = d T + eps``
(``d`` whole samples, ``0 <= eps < T``) splits each hold interval in two and is
handled exactly by augmenting the state with past inputs (the modified
z-transform in state-space form).

References
----------
.. [1] Mori, H., "Control system design of flexible-body launch vehicles",
   Control Engineering Practice 7 (1999), section 5 and eq. (26): digital
   flight computer at ``T = 25 ms``, zero-order holds.
.. [2] Franklin, G. F., Powell, J. D., Workman, M., "Digital Control of Dynamic
   Systems", 3rd ed., 1998, section 4.3.4 (fractional input delay) and eq. (4.53)
   ff. (frequency response of a sampled signal: sum over images).
"""

from __future__ import annotations

import control
import numpy as np
import scipy.linalg

from lvctl.errors import InputError

__all__ = [
    "zoh_discretise",
    "sampled_loop",
    "aliased_response",
    "zoh_approximation",
    "select_outputs",
]


def _continuous_ss(plant, who: str) -> control.StateSpace:
    if isinstance(plant, control.TransferFunction):
        plant = control.ss(plant)
    if not isinstance(plant, control.StateSpace):
        raise InputError(f"{who}: plant must be a control.StateSpace, got {type(plant).__name__}")
    if plant.dt not in (0, None) and plant.dt is not False:
        raise InputError(f"{who}: plant must be continuous (dt=0), got dt={plant.dt!r}")
    return plant


def _check_period(sample_time_s, who):
    if not (np.isfinite(sample_time_s) and sample_time_s > 0):
        raise InputError(f"{who}: sampling period sample_time_s={sample_time_s!r} must be "
                         "finite and > 0")
    return float(sample_time_s)


def _phi_gamma(A, B, h):
    """``exp(A h)`` and ``int_0^h exp(A s) ds B`` from one block matrix exponential."""
    n, m = B.shape
    M = np.zeros((n + m, n + m))
    M[:n, :n], M[:n, n:] = A * h, B * h
    E = scipy.linalg.expm(M)
    return E[:n, :n], E[:n, n:]


def zoh_discretise(plant, sample_time_s: float, *, delay_s: float = 0.0) -> control.StateSpace:
    """Exact zero-order-hold discretisation with an input (computation) delay.

    Parameters
    ----------
    plant : control.StateSpace
        Continuous plant; its signal names are kept.
    sample_time_s : float
        Hold / sampling period, s.
    delay_s : float
        Delay between the sampling instant and the application of the new
        input (computation delay), any value >= 0, fractional or whole samples.

    Returns
    -------
    control.StateSpace
        Discrete system at ``dt = sample_time_s`` from the held input sequence ``u[k]``
        to the samples ``y[k] = y(k sample_time_s)``; extra states ``<input>[k-j]`` hold
        past inputs.

    Notes
    -----
    With ``tau = d T + eps``, over ``[kT, (k+1)T)`` the plant sees ``u[k-d-1]``
    until ``kT + eps`` and ``u[k-d]`` after, so
    ``x[k+1] = Phi(T) x[k] + Phi(T - eps) Gamma(eps) u[k-d-1] + Gamma(T - eps) u[k-d]``
    with ``Phi(h) = exp(A h)``, ``Gamma(h) = int_0^h exp(A s) ds B``.

    References
    ----------
    Franklin, Powell & Workman (1998), section 4.3.4; Mori (1999), section 5.
    """
    plant = _continuous_ss(plant, "zoh_discretise")
    T = _check_period(sample_time_s, "zoh_discretise")
    if not (np.isfinite(delay_s) and delay_s >= 0):
        raise InputError(f"zoh_discretise: delay_s={delay_s!r} must be finite and >= 0")
    A, B, C, D = (np.asarray(x, dtype=float) for x in (plant.A, plant.B, plant.C, plant.D))
    n, m = B.shape
    d = int(np.floor(delay_s / T + 1e-12))
    eps = delay_s - d * T
    if eps < 1e-12 * T:
        eps = 0.0
    Phi, G_full = _phi_gamma(A, B, T)
    if eps == 0.0:
        G0, G1 = G_full, np.zeros_like(B)
    else:
        Phi_rest, G0 = _phi_gamma(A, B, T - eps)
        _, G_eps = _phi_gamma(A, B, eps)
        G1 = Phi_rest @ G_eps
    q = d + (1 if eps > 0 else 0)  # stored past inputs u[k-1] ... u[k-q]
    N = n + q * m
    Ad, Bd = np.zeros((N, N)), np.zeros((N, m))
    Cd, Dd = np.zeros((C.shape[0], N)), np.zeros((C.shape[0], m))
    Ad[:n, :n] = Phi

    def put(j, Gx, Dx):  # add Gx * u[k-j] to x[k+1] and Dx * u[k-j] to y[k]
        if j == 0:
            Bd[:n] += Gx
            Dd[:] += Dx
        else:
            cols = slice(n + (j - 1) * m, n + j * m)
            Ad[:n, cols] += Gx
            Cd[:, cols] += Dx

    put(d, G0, D if eps == 0.0 else np.zeros_like(D))
    if eps > 0:
        put(d + 1, G1, D)
    Cd[:, :n] = C
    if q:
        Bd[n : n + m] = np.eye(m)
        for j in range(1, q):
            Ad[n + j * m : n + (j + 1) * m, n + (j - 1) * m : n + j * m] = np.eye(m)
    states = list(plant.state_labels) + [
        f"{u}[k-{j}]" for j in range(1, q + 1) for u in plant.input_labels
    ]
    return control.ss(
        Ad, Bd, Cd, Dd, T,
        inputs=list(plant.input_labels), outputs=list(plant.output_labels), states=states,
    )


def select_outputs(sys: control.StateSpace, names, *, who: str = "select_outputs"):
    """Rows of ``sys`` for the named outputs, in the given order.

    Parameters
    ----------
    sys : control.StateSpace
        System with named outputs.
    names : sequence of str
        Output names wanted.
    who : str
        Caller's name for error messages.

    Returns
    -------
    control.StateSpace
        Same states and inputs, outputs ``names``.
    """
    labels = list(sys.output_labels)
    missing = [nm for nm in names if nm not in labels]
    if missing:
        raise InputError(f"{who}: plant has no output named {missing} (outputs: {labels})")
    idx = [labels.index(nm) for nm in names]
    return control.ss(
        sys.A, sys.B, np.asarray(sys.C)[idx], np.asarray(sys.D)[idx], sys.dt,
        inputs=list(sys.input_labels), outputs=list(names), states=list(sys.state_labels),
    )


def sampled_loop(plant, controller, *, delay_s: float = 0.0) -> control.StateSpace:
    """Discrete open loop of a continuous plant and a digital controller, broken at ``u``.

    Parameters
    ----------
    plant : control.StateSpace
        Continuous plant with one input (the command ``u``) and named outputs.
    controller : control.StateSpace or control.TransferFunction
        Discrete control law as implemented, ``u[k] = K(z) y[k]`` (its minus
        signs included), inputs named as plant outputs, one output; its ``dt``
        is the control period ``T_c``.
    delay_s : float
        Computation delay from sampling to the new hold value.

    Returns
    -------
    control.StateSpace
        ``L(z) = -K(z) P_d(z)`` at ``dt = T_c``, for :func:`margins` (closed
        loop ``L / (1 + L)``).

    References
    ----------
    Mori (1999), section 5 (sampled-data stability of the control loop).
    """
    plant = _continuous_ss(plant, "sampled_loop")
    if isinstance(controller, control.TransferFunction):
        controller = control.ss(controller)
    if not isinstance(controller, control.StateSpace) or not controller.dt or controller.dt is True:
        raise InputError("sampled_loop: controller must be a discrete StateSpace with dt > 0")
    if plant.ninputs != 1 or controller.noutputs != 1:
        raise InputError(
            f"sampled_loop: plant inputs={plant.ninputs}, controller outputs="
            f"{controller.noutputs}; the loop is broken at a single command"
        )
    Pd = zoh_discretise(plant, float(controller.dt), delay_s=delay_s)
    Pm = select_outputs(Pd, list(controller.input_labels), who="sampled_loop")
    L = -control.series(Pm, controller)
    return control.ss(L.A, L.B, L.C, L.D, L.dt, inputs=["u_in"], outputs=["u_out"])


def _response(plant, s):
    A, B, C, D = (np.asarray(x, dtype=float) for x in (plant.A, plant.B, plant.C, plant.D))
    n = A.shape[0]
    flat = s.ravel()
    out = np.empty((flat.size, C.shape[0], B.shape[1]), dtype=complex)
    for k in range(0, flat.size, 4096):
        ss_ = flat[k : k + 4096]
        rhs = np.broadcast_to(B, (ss_.size, n, B.shape[1]))
        X = np.linalg.solve(ss_[:, None, None] * np.eye(n) - A, rhs)
        out[k : k + 4096] = C @ X + D
    return out.reshape(s.shape + out.shape[1:])


def _zoh(s, T):
    with np.errstate(invalid="ignore", divide="ignore"):
        h = (1 - np.exp(-s * T)) / s
    return np.where(np.abs(s) * T < 1e-8, T, h)


def aliased_response(
    plant, sample_time_s: float, freq_hz, *, delay_s: float = 0.0, n_images: int = 500
) -> np.ndarray:
    """Frequency response of the sampled loop as the sum over aliased images.

    ``(1 / T) sum_{k=-n..n} P(j w_k) ZOH(j w_k) exp(-j w_k tau)``,
    ``w_k = w + 2 pi k / T`` (Poisson summation; exact as ``n -> inf`` for a
    strictly proper plant). An independent check of :func:`zoh_discretise`.

    Parameters
    ----------
    plant : control.StateSpace
        Continuous plant.
    sample_time_s : float
        Sampling period, s.
    freq_hz : array_like
        Frequencies, Hz.
    delay_s : float
        Input delay.
    n_images : int
        Images ``k = -n..n`` kept.

    Returns
    -------
    ndarray of complex, shape (n_outputs, n_inputs, n_freq)
        python-control's layout.

    References
    ----------
    Franklin, Powell & Workman (1998), section 4.4 (sampling theorem, images).
    """
    plant = _continuous_ss(plant, "aliased_response")
    T = _check_period(sample_time_s, "aliased_response")
    w = 2 * np.pi * np.asarray(freq_hz, dtype=float).ravel()
    k = np.arange(-int(n_images), int(n_images) + 1)
    s = 1j * (w[:, None] + 2 * np.pi * k[None, :] / T)
    G = _response(plant, s) * (_zoh(s, T) * np.exp(-s * delay_s))[..., None, None]
    return np.moveaxis(G.sum(axis=1) / T, 0, -1)


def zoh_approximation(plant, sample_time_s: float, freq_hz, *, delay_s: float = 0.0) -> np.ndarray:
    """Evaluate the ``P(s) ZOH(s) / T`` approximation (the ``k = 0`` image only).

    Parameters
    ----------
    plant : control.StateSpace
        Continuous plant.
    sample_time_s : float
        Sampling period, s.
    freq_hz : array_like
        Frequencies, Hz.
    delay_s : float
        Input delay.

    Returns
    -------
    ndarray of complex, shape (n_outputs, n_inputs, n_freq)
        Wrong near the Nyquist frequency, where images fold back.
    """
    return aliased_response(plant, sample_time_s, freq_hz, delay_s=delay_s, n_images=0)
