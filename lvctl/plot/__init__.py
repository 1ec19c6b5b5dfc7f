"""Plots, one module per concern.

Functions return a matplotlib Figure and optionally save it atomically; no pyplot
state is used.
"""

from lvctl._lazy import lazy_exports

_EXPORTS = {
    "save_figure": "common",
    "plot_vehicle": "vehicle",
}
__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)

__all__ = ["save_figure", "plot_vehicle"]
