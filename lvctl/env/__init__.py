"""Flight environment: atmosphere (and, from issue 9, winds).

Public API::

    us76(h_m, *, extrapolate=False) -> AtmosphereState      # exact, numpy
    atmosphere_casadi(h_m) -> AtmosphereState               # C2-smooth CasADi expressions
    atmosphere_function() -> casadi.Function                # h_m -> T_K, p_Pa, rho_kg_m3, a_m_s
"""

from lvctl._lazy import lazy_exports

_EXPORTS = {
    "SMOOTH_MAX_DEVIATION_PCT": "atmosphere",
    "AtmosphereState": "atmosphere",
    "atmosphere_casadi": "atmosphere",
    "atmosphere_function": "atmosphere",
    "us76": "atmosphere",
}
__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)

__all__ = [
    "AtmosphereState",
    "us76",
    "atmosphere_casadi",
    "atmosphere_function",
    "SMOOTH_MAX_DEVIATION_PCT",
]
