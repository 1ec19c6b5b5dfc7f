"""Where the bundled files are: vehicles, designs, feed files, winds.

A locator that imports nothing of lvctl, so that every layer may ask it (the vehicle
reader resolves bundled names here; :mod:`lvctl.examples` builds on it).
"""

from __future__ import annotations

from pathlib import Path

__all__ = ["VEHICLES", "vehicle_path", "bundled_folder"]

_PKG = Path(__file__).resolve().parents[1]
#: names of the bundled vehicles (``lvctl/examples/<name>.toml``)
VEHICLES = ("saturn_v_class", "uniform_beam", "h1_class", "atlas_v_401_class")
_FOLDERS = {"vehicle": "examples", "design": "examples", "feed": "pogo/data",
            "wind": "env/data"}


def vehicle_path(name: str) -> Path | None:
    """Path of a bundled vehicle file, or None for a name that is not bundled."""
    return bundled_folder("vehicle") / f"{name}.toml" if name in VEHICLES else None


def bundled_folder(kind: str) -> Path:
    """Folder of the bundled files of ``kind`` (``vehicle``, ``design``, ``feed``, ``wind``).

    Parameters
    ----------
    kind : str
        One of the four kinds.

    Raises
    ------
    KeyError
        For an unknown kind.
    """
    return _PKG / _FOLDERS[kind]
