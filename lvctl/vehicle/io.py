"""Reading and writing vehicle files (TOML, SI units)."""

from __future__ import annotations

import os
from collections.abc import Mapping
from pathlib import Path

import tomli_w

from lvctl.data import vehicle_path
from lvctl.core.toml import read_toml
from lvctl.errors import VehicleError
from lvctl.io.atomic import atomic_write
from lvctl.vehicle._reader import Problems, read_dataclass, to_mapping
from lvctl.vehicle.vehicle import Vehicle

__all__ = ["load_vehicle", "vehicle_from_mapping", "dump_vehicle", "vehicle_to_toml"]


def vehicle_from_mapping(data: Mapping, *, source: str | None = None) -> Vehicle:
    """Build and validate a :class:`Vehicle` from parsed TOML data.

    Parameters
    ----------
    data : Mapping
        Parsed TOML data of a vehicle file.
    source : str, optional
        File name used in error messages.

    Raises
    ------
    VehicleError
        With every problem found, each naming the field path and the value.
    """
    problems = Problems()
    vehicle = read_dataclass(Vehicle, data, "", problems)
    if problems or vehicle is None:
        raise VehicleError(list(problems) or ["invalid vehicle"], path=source)
    return vehicle


def load_vehicle(path: str | os.PathLike) -> Vehicle:
    """Load a vehicle file, or a bundled example by name.

    Parameters
    ----------
    path : path-like or str
        A TOML file, or the name of a bundled vehicle (see
        :func:`lvctl.examples.names`).

    Returns
    -------
    Vehicle

    Raises
    ------
    VehicleError
        The file is missing, is not valid TOML (the message gives the line), or
        describes an invalid vehicle (every problem is listed).
    """
    if not str(path).strip():
        raise VehicleError("an empty vehicle name or path was given")
    p = Path(path)
    if not p.exists() and vehicle_path(str(path)) is not None:
        p = vehicle_path(str(path))
    if not p.exists():
        raise VehicleError("no such file or bundled vehicle", path=str(path))
    data, problems = read_toml(p, what="vehicle file")
    if problems:
        raise VehicleError(problems, path=str(p))
    return vehicle_from_mapping(data, source=str(p))


def vehicle_to_toml(vehicle: Vehicle) -> str:
    """Serialise a vehicle to TOML text that loads back equal.

    Parameters
    ----------
    vehicle : Vehicle
        The vehicle to serialise.
    """
    return tomli_w.dumps(to_mapping(vehicle))


def dump_vehicle(vehicle: Vehicle, path: str | os.PathLike) -> Path:
    """Write a vehicle to a TOML file atomically; returns the path.

    Parameters
    ----------
    vehicle : Vehicle
        The vehicle to write.
    path : str or os.PathLike
        Destination TOML file (written atomically).
    """
    with atomic_write(path) as fh:
        fh.write(vehicle_to_toml(vehicle))
    return Path(path)
