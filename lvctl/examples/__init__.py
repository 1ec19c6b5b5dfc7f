"""Bundled vehicles.

``saturn_v_class`` (Sleeper 1966), ``uniform_beam`` (Baron 1961) and ``h1_class``
(Mori 1999). Each file says beside every number where it comes from; the
scripts ``studies/reconstruct_*.py`` regenerate them.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np

from lvctl.data import VEHICLES, vehicle_path
from lvctl.errors import InputError
from lvctl.vehicle import load_vehicle

__all__ = ["names", "path", "load", "uniform_beam"]

_NAMES = VEHICLES


def names() -> tuple[str, ...]:
    """Names of the bundled vehicles."""
    return _NAMES


def path(name: str) -> Path:
    """Path of a bundled vehicle file.

    Parameters
    ----------
    name : str
        A bundled vehicle's name (:func:`names`).

    Raises
    ------
    InputError
        For an unknown name (the message lists the known ones).
    """
    if name not in _NAMES:
        raise InputError(f"no bundled vehicle {name!r}; known: {', '.join(_NAMES)}")
    return vehicle_path(name)


def load(name: str):
    """Load a bundled vehicle by name (a :class:`lvctl.Vehicle`).

    Parameters
    ----------
    name : str
        A bundled vehicle's name (:func:`names`).
    """
    return load_vehicle(path(name))


def uniform_beam(*, thrust_to_weight: float = 1.5, bending_freq_hz: float | None = None):
    """Baron's uniform-beam vehicle with another thrust-to-weight or stiffness.

    Parameters
    ----------
    thrust_to_weight : float
        Lift-off thrust over weight. The propellant and specific impulse are
        kept, so the mass rate scales with thrust and the burn shortens.
    bending_freq_hz : float, optional
        First free-free bending frequency at lift-off; ``EI`` is scaled by the
        square of the frequency ratio (frequency goes as ``sqrt(EI)``).

    Returns
    -------
    lvctl.Vehicle

    References
    ----------
    Baron (1961): bending moments versus thrust-to-weight ratio (Fig. 5, 11) and
    bending-to-pitch frequency ratio (Fig. 3, 10).
    """
    if not thrust_to_weight > 0:
        raise InputError(f"uniform_beam: thrust_to_weight must be positive, got {thrust_to_weight}")
    v = load("uniform_beam")
    st = v.stages[0]
    m0 = st.mass.mass_kg[0]
    k = thrust_to_weight * m0 * 9.80665 / st.thrust_vac_N
    t_bo = st.t_burnout_s / k
    mt = st.mass
    mass = dataclasses.replace(mt, t_s=tuple(float(t) / k for t in mt.t_s))
    st = dataclasses.replace(st, thrust_vac_N=st.thrust_vac_N * k, t_burnout_s=t_bo, mass=mass)
    structure = v.structure
    if bending_freq_hz is not None:
        if not bending_freq_hz > 0:
            raise InputError(
                f"uniform_beam: bending_freq_hz must be positive, got {bending_freq_hz}"
            )
        beam = structure.beam
        m_lin = beam.mass[0].m_kg_per_m[0]
        L = v.geometry.length_m
        ei = m_lin * L**4 * (2 * np.pi * bending_freq_hz / 4.730040745**2) ** 2
        masses = tuple(dataclasses.replace(bm, t_s=bm.t_s / k) for bm in beam.mass)
        beam = dataclasses.replace(beam, EI_Nm2=(float(ei),) * len(beam.x_m), mass=masses)
        structure = dataclasses.replace(structure, beam=beam)
    else:
        beam = structure.beam
        masses = tuple(dataclasses.replace(bm, t_s=bm.t_s / k) for bm in beam.mass)
        structure = dataclasses.replace(structure, beam=dataclasses.replace(beam, mass=masses))
    return dataclasses.replace(v, stages=(st,), structure=structure)
