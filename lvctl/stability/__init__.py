"""Stability analysis: loops, margins, sampled data, multirate loops, pencils."""

from lvctl._lazy import lazy_exports

_EXPORTS = {
    "PencilModes": "pencil",
    "quadratic_eigen": "pencil",
    "Margins": "margins",
    "loop_response": "margins",
    "margins": "margins",
    "MultirateResult": "multirate",
    "multirate_closed_loop": "multirate",
    "aliased_response": "sampled",
    "sampled_loop": "sampled",
    "zoh_approximation": "sampled",
    "zoh_discretise": "sampled",
    "freqresp_batch": "freqresp",
    "freqresp_systems": "freqresp",
}
__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)

__all__ = list(_EXPORTS)
