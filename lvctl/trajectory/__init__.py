"""Ascent trajectory optimisation: zero-lift-turn pitch programs (Mori 1999, section 3).

Public API::

    optimise_ascent(vehicle, *, wind=None, options=None, model=None) -> AscentSolution
    AscentOptions(...)                      # targets, limits, phases, grid, solver
    AscentSolution.to_csv(path, *, series="grid")
    PitchProgram, read_pitch_program(path)  # steps of pitch rate (Mori Fig. 4)
    simulate_ascent(vehicle, program, *, wind=None, ...) -> SimulatedAscent
    nominal_trajectory(solution) -> dict    # arrays for a vehicle's [nominal] table
    vehicle_segments(vehicle) -> tuple[Segment, ...]
"""

from lvctl._lazy import lazy_exports

_EXPORTS = {
    "optimise_ascent": "optimise",
    "AscentOptions": "options",
    "ResolvedTargets": "options",
    "PitchProgram": "program",
    "read_pitch_program": "program",
    "Segment": "segments",
    "vehicle_segments": "segments",
    "SimulatedAscent": "simulate",
    "simulate_ascent": "simulate",
    "AscentSolution": "solution",
    "nominal_trajectory": "solution",
}
__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)

__all__ = [
    "optimise_ascent",
    "AscentOptions",
    "ResolvedTargets",
    "AscentSolution",
    "PitchProgram",
    "read_pitch_program",
    "simulate_ascent",
    "SimulatedAscent",
    "nominal_trajectory",
    "Segment",
    "vehicle_segments",
]
