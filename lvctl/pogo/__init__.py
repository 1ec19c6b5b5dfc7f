"""POGO: longitudinal stability with feed-system dynamics, and coupled pogo-control.

References
----------
.. [1] Mori, H., Control Engineering Practice 7 (1999), section 6, eq. 28-40.
.. [2] Hopkins, A. S. & Davis, W. F., "Interaction of the Space Shuttle control
   system with pogo", NASA (1972).
"""

from lvctl._lazy import lazy_exports

_EXPORTS = {
    "ModeSurvey": "survey",
    "PogoSurvey": "survey",
    "pogo_survey": "survey",
    "FeedError": "config",
    "load_feed": "config",
    "parse_feed": "config",
    "CONFIGURATIONS": "coupled",
    "ControlSystem": "coupled",
    "CoupledEngine": "coupled",
    "CoupledFeedline": "coupled",
    "CoupledModel": "coupled",
    "SloshMode": "coupled",
    "StructuralMode": "coupled",
    "assemble_coupled": "coupled",
    "ModeDamping": "descriptor",
    "PogoPencil": "descriptor",
    "mode_damping": "descriptor",
    "pencil_feed_response": "descriptor",
    "pogo_modes": "descriptor",
    "pogo_pencil": "descriptor",
    "unstable_root_count": "descriptor",
    "InteractionTable": "interaction",
    "interaction_coefficient": "interaction",
    "interaction_table": "interaction",
    "StabilityMap": "maps",
    "critical_bubble_frequency": "maps",
    "stability_map": "maps",
    "ModalRoot": "modal_root",
    "modal_root": "modal_root",
    "unstable_roots_in_band": "modal_root",
    "Accumulator": "model",
    "AxialMode": "model",
    "Engine": "model",
    "FeedLine": "model",
    "FeedSystem": "model",
    "ModalState": "model",
    "VehicleModeSpec": "model",
    "NyquistResult": "nyquist",
    "frequency_grid": "nyquist",
    "pogo_nyquist": "nyquist",
    "closed_loop_statespace": "statespace",
    "pogo_statespace": "statespace",
    "SWEEP_PARAMETERS": "sweeps",
    "SweepResult": "sweeps",
    "representative_model": "sweeps",
    "sweep": "sweeps",
    "bubble_frequency_hz": "transfer",
    "feed_response": "transfer",
    "loop_gain": "transfer",
    "mori_open_loop": "transfer",
    "resonant_bubble_frequency": "transfer",
    "bundled_feed_path": "vehicle_modes",
    "default_mode_times": "vehicle_modes",
    "feed_with_vehicle_modes": "vehicle_modes",
    "vehicle_pogo_modes": "vehicle_modes",
}
__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)

__all__ = [
    "pogo_survey",
    "PogoSurvey",
    "ModeSurvey",
    "Accumulator", "AxialMode", "Engine", "FeedLine", "FeedSystem", "ModalState",
    "bubble_frequency_hz", "resonant_bubble_frequency", "feed_response", "mori_open_loop",
    "loop_gain", "NyquistResult", "frequency_grid", "pogo_nyquist",
    "PogoPencil", "pogo_pencil", "pencil_feed_response", "pogo_modes", "ModeDamping",
    "mode_damping", "unstable_root_count",
    "StructuralMode", "CoupledFeedline", "CoupledEngine", "ControlSystem", "CoupledModel",
    "assemble_coupled", "CONFIGURATIONS", "InteractionTable", "interaction_table",
    "interaction_coefficient", "SweepResult", "sweep", "representative_model",
    "SWEEP_PARAMETERS", "FeedError", "load_feed", "parse_feed", "StabilityMap",
    "stability_map", "critical_bubble_frequency", "pogo_statespace", "closed_loop_statespace",
    "ModalRoot", "modal_root", "unstable_roots_in_band", "SloshMode",
    "VehicleModeSpec", "vehicle_pogo_modes", "feed_with_vehicle_modes", "default_mode_times",
    "bundled_feed_path",
]
