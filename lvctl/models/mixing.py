"""Engine mixing: pitch, yaw and roll commands to the gimbal angles of N engines.

The autopilot commands three *equivalent* deflections: ``beta_pitch`` and ``beta_yaw``
(the side force ``T_c beta`` of the whole gimballed thrust ``T_c`` in each plane, the
``beta_cmd`` of the single-plane models) and ``beta_roll`` (the roll torque
``T_c r_bar beta_roll``, ``r_bar`` the thrust-weighted radius of the gimballed engines).
Engine ``i`` at ``(y_i, z_i)`` with thrust share ``s_i = T_i / T_c`` deflects
``d_z,i`` in the pitch plane and ``d_y,i`` in the yaw plane; its side force is
``-T_i d`` (docs/conventions.md), its roll torque ``-T_i (y_i d_z,i - z_i d_y,i)``. So
the effectiveness ``B`` (3 x 2N, columns ``d_z,1..N`` then ``d_y,1..N``) is::

    beta_pitch = sum s_i d_z,i
    beta_yaw   = sum s_i d_y,i
    beta_roll  = sum s_i (z_i d_y,i - y_i d_z,i) / r_bar

and the allocation is its minimum-norm right inverse ``P = B^T (B B^T)^+`` (the
Moore-Penrose pseudo-inverse): every engine shares the work, none more than needed.
When a command would drive an engine past its position limit the whole vector of
deflections is scaled down to the limit (the commanded direction is kept). After an
engine out its columns go, the shares are those of the remaining gimballed thrust,
and ``P`` is recomputed (the re-allocation); if the remaining engines cannot produce
every axis, ``B P`` is no longer the identity and the axes couple (the multi-loop
sign-off sees it).

References
----------
.. [1] Durham, W. C. (1993), "Constrained control allocation", J. Guidance, Control,
   and Dynamics 16(4): the pseudo-inverse and direction-preserving scaling.
.. [2] Sleeper (1966), p. 17: four gimballed F-1 engines of five.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from lvctl.errors import InputError
from lvctl.models.slices import slice_data

__all__ = ["EngineMixer", "engine_mixer", "with_engines_out", "thrust_offset_trim", "trim_travel",
           "AXES"]

#: The three control axes, in the order of the mixer's rows.
AXES = ("pitch", "yaw", "roll")


@dataclass(frozen=True, eq=False)
class EngineMixer:
    """The engine mixing of one stage (with any engines out).

    Attributes
    ----------
    names : tuple of str
        The gimballed engines that still fly.
    y_m, z_m : ndarray
        Their gimbal positions.
    share : ndarray
        Their shares of the gimballed thrust that still flies (adding up to 1).
    roll_arm_m : float
        ``r_bar = sum s_i r_i``: the roll torque is ``T_c r_bar beta_roll``.
    effectiveness : ndarray, shape (3, 2N)
        ``B``: equivalent (pitch, yaw, roll) deflections per engine deflection.
    allocation : ndarray, shape (2N, 3)
        ``P``: engine deflections per equivalent command.
    position_limit_rad : float
        Each engine's gimbal limit in each plane.
    engines_out : tuple of str
        Engines lost.
    thrust_left : float
        Share of the stage's gimballed thrust that still flies (1 with every engine).
    """

    names: tuple[str, ...]
    y_m: np.ndarray
    z_m: np.ndarray
    share: np.ndarray
    roll_arm_m: float
    effectiveness: np.ndarray
    allocation: np.ndarray
    position_limit_rad: float
    engines_out: tuple[str, ...] = ()
    thrust_left: float = 1.0

    @property
    def realised(self) -> np.ndarray:
        """``B P`` (3 x 3), the deflections realised per command: I when every axis is."""
        R = self.effectiveness @ self.allocation
        return np.where(np.abs(R) < 1e-12, 0.0, R)

    def deflections(self, command: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Engine deflections for equivalent commands, scaled into the position limits.

        Parameters
        ----------
        command : array_like, shape (..., 3)
            ``beta_pitch, beta_yaw, beta_roll`` (rad).

        Returns
        -------
        d_z, d_y : ndarray, shape (..., N)
            Pitch-plane and yaw-plane deflection of each engine (rad), the whole vector
            scaled by the same factor where an engine would pass its limit.
        """
        c = np.asarray(command, dtype=float)
        d = c @ self.allocation.T
        worst = np.max(np.abs(d), axis=-1, keepdims=True) / self.position_limit_rad
        d = d / np.maximum(worst, 1.0)
        n = self.y_m.size
        return d[..., :n], d[..., n:]

    def authority_rad(self) -> np.ndarray:
        """Largest equivalent command of each axis alone within the position limits (rad).

        When the engines cannot produce every axis (``realised`` not the identity) a
        command is not realised as given; the value then bounds the engines' travel, not
        the realised deflection.
        """
        col = np.max(np.abs(self.allocation), axis=0)
        with np.errstate(divide="ignore"):
            return np.where(col > 0, self.position_limit_rad / col, 0.0)

    def require_uncoupled(self, axes=("pitch", "yaw", "roll")) -> None:
        """Raise :class:`InputError` when the engines cannot produce the axes apart.

        A single-axis analysis then ignores what its command does to the other axes; only
        the three axes together (the multi-loop check) sign such a vehicle off. An axis
        the engines cannot move at all (roll, every gimballed engine on the roll axis)
        couples nothing: the other axes are signed off alone; ``axes`` (those signed off)
        must each be produced whole.
        """
        R = np.asarray(self.realised, dtype=float)
        if not np.allclose(R - np.diag(np.diag(R)), 0.0, atol=1e-9):
            raise InputError(f"the engines left ({', '.join(self.names)}) cannot produce "
                             "pitch, yaw and roll apart (the mixing's B P is not the "
                             "identity: the axes couple); sign off all three together "
                             "(--axis all)")
        lost = [a for i, a in enumerate(("pitch", "yaw", "roll"))
                if a in axes and abs(R[i, i] - 1.0) > 1e-9]
        if lost:
            raise InputError(f"the engines left ({', '.join(self.names)}) cannot produce "
                             f"{' or '.join(lost)} (every gimballed engine on the roll axis: "
                             f"no {' or '.join(lost)} control)")

    def engine_out(self, name: str) -> EngineMixer:
        """The mixing re-allocated over the engines left when ``name`` is lost."""
        if name not in self.names:
            raise InputError(f"engine out: {name!r} is not a gimballed engine that flies "
                             f"(engines: {', '.join(self.names)})")
        keep = [i for i, n in enumerate(self.names) if n != name]
        if not keep:
            raise InputError(f"engine out: {name!r} is the last gimballed engine")
        return _mixer(tuple(self.names[i] for i in keep), self.y_m[keep], self.z_m[keep],
                      self.share[keep], self.position_limit_rad,
                      self.engines_out + (name,),
                      self.thrust_left * float(np.sum(self.share[keep])))


def _mixer(names, y, z, share, limit, out, left=1.0) -> EngineMixer:
    share = np.asarray(share, dtype=float) / float(np.sum(share))
    y, z = np.asarray(y, dtype=float), np.asarray(z, dtype=float)
    r_bar = float(np.sum(share * np.hypot(y, z)))
    n = y.size
    B = np.zeros((3, 2 * n))
    B[0, :n] = share
    B[1, n:] = share
    if r_bar > 0:
        B[2, :n] = -share * y / r_bar
        B[2, n:] = share * z / r_bar
    P = np.linalg.pinv(B, rcond=1e-10)
    return EngineMixer(names=tuple(names), y_m=y, z_m=z, share=share, roll_arm_m=r_bar,
                       effectiveness=B, allocation=P, position_limit_rad=float(limit),
                       engines_out=tuple(out), thrust_left=float(left))


def engine_mixer(vehicle, stage: int = 0, *, engines_out: tuple[str, ...] = ()) -> EngineMixer:
    """The engine mixing of a stage from its ``[[stages.engines]]``.

    Parameters
    ----------
    vehicle : lvctl.Vehicle
    stage : int
        Stage index.
    engines_out : tuple of str
        Engines lost (by name, or by number ``"1"``, ``"2"``, ... when unnamed).

    Returns
    -------
    EngineMixer

    Raises
    ------
    InputError
        The stage lists no engines (a stage without positions has no roll control).
    """
    st = vehicle.stages[stage]
    gim = [(e.name or str(i + 1), e) for i, e in enumerate(st.engines) if e.gimballed]
    if not gim:
        raise InputError(f"vehicle {vehicle.name!r}: stages[{stage}] ({st.name}) lists no "
                         "gimballed [[stages.engines]] with their positions: roll control "
                         "by differential gimballing and the engine mixing need them")
    names = tuple(n for n, _ in gim)
    mix = _mixer(names, [e.y_m for _, e in gim], [e.z_m for _, e in gim],
                 [e.thrust_fraction for _, e in gim], vehicle.actuator.position_limit_rad, ())
    for name in engines_out:
        mix = mix.engine_out(str(name))
    return mix


def with_engines_out(vehicle, names, *, stage: int = 0):
    """The vehicle with engines of a stage lost (for frozen-time analyses).

    The stage's thrust (vacuum and sea level) falls by the lost engines' share, its
    gimballed share, gimballed engine mass and inertia follow the engines left, and the
    engine table keeps the engines left (shares renormalised). Specific impulse is kept;
    the mass tables are not changed (a slice analysis at the nominal mass: the propellant
    an engine out would leave in the tanks is not modelled).

    Parameters
    ----------
    vehicle : lvctl.Vehicle
    names : sequence of str
        Engines lost (names, or numbers ``"1"``, ``"2"``, ... of unnamed engines).
    stage : int
        Stage index.

    Returns
    -------
    lvctl.Vehicle

    Raises
    ------
    InputError
        An engine not in the stage's table, or no thrust left.
    """
    st = vehicle.stages[stage]
    label = [e.name or str(i + 1) for i, e in enumerate(st.engines)]
    names = [str(n) for n in names]
    bad = [n for n in names if n not in label]
    if bad or not st.engines:
        raise InputError(f"engine out {', '.join(bad) or ', '.join(names)}: stages[{stage}] "
                         f"({st.name}) has engines {', '.join(label) or '(none listed)'}")
    kept = [(e, n) for e, n in zip(st.engines, label, strict=True) if n not in names]
    keep = [e for e, _ in kept]
    left = sum(e.thrust_fraction for e in keep)
    g_left = sum(e.thrust_fraction for e in keep if e.gimballed)
    if left <= 0 or g_left <= 0:
        raise InputError(f"engine out {', '.join(names)}: no gimballed thrust left on "
                         f"stages[{stage}] ({st.name})")
    g0 = st.gimballed_fraction
    eng = tuple(dataclasses.replace(e, thrust_fraction=e.thrust_fraction / left, name=n)
                for e, n in kept)
    new = dataclasses.replace(
        st, thrust_vac_N=st.thrust_vac_N * left,
        thrust_sl_N=None if st.thrust_sl_N is None else st.thrust_sl_N * left,
        gimballed_fraction=g_left / left, engines=eng,
        engine_mass_kg=st.engine_mass_kg * g_left / g0,
        engine_inertia_kg_m2=st.engine_inertia_kg_m2 * g_left / g0)
    stages = tuple(new if i == stage else s for i, s in enumerate(vehicle.stages))
    return dataclasses.replace(vehicle, stages=stages)


def thrust_offset_trim(vehicle, t_s, *, trajectory=None, stage: int = 0) -> np.ndarray:
    """Pitch and yaw deflections that trim the thrust's offset from the roll axis.

    With an engine out the thrust line ``(y_T, z_T) = sum s_i (y_i, z_i)`` leaves the roll
    axis; its moment about the centre of mass is held by ``beta_pitch = T z_T / (T_c
    (x_cg - x_g))`` and ``beta_yaw = T y_T / (T_c (x_cg - x_g))`` (docs/conventions.md
    signs: a thrust line at ``+z`` turns the nose toward ``-z``).

    Parameters
    ----------
    vehicle : lvctl.Vehicle
        With its engine table (e.g. from :func:`with_engines_out`).
    t_s : array_like
        Slice times.
    trajectory : optional
        As for :func:`lvctl.models.slice_data`.
    stage : int

    Returns
    -------
    ndarray, shape (n, 2)
        ``beta_pitch, beta_yaw`` (rad) per slice.
    """
    st = vehicle.stages[stage]
    if not st.engines:
        raise InputError(f"vehicle {vehicle.name!r}: stages[{stage}] lists no engines")
    y_T = sum(e.thrust_fraction * e.y_m for e in st.engines)
    z_T = sum(e.thrust_fraction * e.z_m for e in st.engines)
    sd = slice_data(vehicle, t_s, trajectory=trajectory, n_modes=0, slosh=False, loads=False)
    arm = sd.control_thrust_N * (sd.x_cg_m - sd.x_gimbal_m)
    return np.column_stack([sd.thrust_N * z_T / arm, sd.thrust_N * y_T / arm])


def trim_travel(vehicle, t_s, *, trajectory=None, stage: int = 0) -> np.ndarray:
    """Share of the engines' gimbal travel the thrust line's trim takes, per slice.

    The trim deflections of :func:`thrust_offset_trim`, allocated over the gimballed
    engines by :func:`engine_mixer`: ``max_i |d_i| / limit`` (above 1 the engines cannot
    hold the trim: the vehicle is not controllable with that engine out).

    Parameters
    ----------
    vehicle : lvctl.Vehicle
    t_s : array_like
    trajectory : optional
    stage : int

    Returns
    -------
    ndarray, shape (n,)
    """
    trim = thrust_offset_trim(vehicle, t_s, trajectory=trajectory, stage=stage)
    mix = engine_mixer(vehicle, stage)
    c = np.column_stack([trim, np.zeros(trim.shape[0])])
    d = c @ mix.allocation.T
    return np.max(np.abs(d), axis=1) / mix.position_limit_rad
