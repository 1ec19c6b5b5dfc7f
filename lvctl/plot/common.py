"""Shared plotting helpers."""

from __future__ import annotations

import io
import os
from pathlib import Path

from matplotlib.figure import Figure

from lvctl.errors import InputError
from lvctl.io.atomic import atomic_write

__all__ = ["save_figure", "new_figure"]


def new_figure(nrows: int = 1, ncols: int = 1, *, size_in: tuple[float, float] = (8.0, 6.0),
               sharex: bool = False) -> tuple[Figure, object]:
    """A figure and its axes, without pyplot."""
    fig = Figure(figsize=size_in, layout="constrained")
    axes = fig.subplots(nrows, ncols, sharex=sharex, squeeze=False)
    return fig, axes


def save_figure(fig: Figure, path: str | os.PathLike, *, dpi: int = 120) -> Path:
    """Save a figure atomically (PNG unless the suffix says otherwise).

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        The figure.
    path : str or os.PathLike
        Destination; the suffix selects the format (PNG without one).
    dpi : int
        Resolution of raster formats.
    """
    p = Path(path)
    fmt = p.suffix.lstrip(".").lower() or "png"
    supported = fig.canvas.get_supported_filetypes()
    if fmt not in supported:
        raise InputError(f"{p}: figure format {fmt!r} is not one of {sorted(supported)}")
    buf = io.BytesIO()
    fig.savefig(buf, format=fmt, dpi=dpi)
    with atomic_write(p, mode="wb") as fh:
        fh.write(buf.getvalue())
    return p
