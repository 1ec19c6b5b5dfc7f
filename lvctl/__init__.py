"""lvctl: flight-control design for flexible launch vehicles in atmospheric ascent.

The public namespace is curated: one function per pipeline stage here, the rest from
each layer's package (``lvctl.vehicle``, ``lvctl.modes``, ``lvctl.env``,
``lvctl.models``, ``lvctl.trajectory``, ``lvctl.autopilot``, ``lvctl.filters``,
``lvctl.stability``, ``lvctl.signoff``, ``lvctl.design``, ``lvctl.loads``,
``lvctl.pogo``, ``lvctl.io``, ``lvctl.plot``; the order is docs/develop.md's).

Pipeline: :func:`load_vehicle` -> :func:`optimise_ascent` (pitch program) ->
:func:`design_schedule` (gain schedule) -> :func:`design_bending_filter` or
:func:`codesign` (filter, or schedule and filter together) -> :func:`vehicle_signoff`
(stability sign-off) -> :func:`simulate_ensemble` (wind loads) -> :func:`stability_map`
(POGO). The stages take options objects (:class:`AscentOptions`,
:class:`FilterDesignOptions`, :class:`CodesignOptions`, :class:`SignoffOptions`) and one
requirement model, :class:`Requirements`.
"""

from lvctl._lazy import lazy_exports
from lvctl.errors import InputError, LvctlError, SolveError, VehicleError
from lvctl.vehicle import Vehicle, VehicleState, dump_vehicle, load_vehicle

from lvctl import examples  # noqa: E402  (bundled vehicles: lvctl.examples.names())

__version__ = "0.1.0"

_EXPORTS = {
    "optimise_ascent": "lvctl.trajectory.optimise",
    "design_schedule": "lvctl.autopilot.schedule",
    "design_bending_filter": "lvctl.design.templates",
    "codesign": "lvctl.design.codesign",
    "vehicle_signoff": "lvctl.signoff.run",
    "simulate_ensemble": "lvctl.loads.distributed",
    "stability_map": "lvctl.pogo.maps",
    "AscentOptions": "lvctl.trajectory.options",
    "FilterDesignOptions": "lvctl.design.options",
    "CodesignOptions": "lvctl.design.options",
    "Requirements": "lvctl.signoff.requirements",
    "SignoffOptions": "lvctl.signoff.options",
}
__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)

__all__ = [
    "__version__",
    "load_vehicle",
    "dump_vehicle",
    "Vehicle",
    "VehicleState",
    "examples",
    *_EXPORTS,
    "LvctlError",
    "VehicleError",
    "InputError",
    "SolveError",
]
