"""Structural modes of a flexible launch vehicle: lateral bending and longitudinal.

Public API::

    beam_modes(x_m, EI_Nm2, m_kg_per_m, *, n_modes, point_masses=None, n_elements=None)
        -> ModeSet
    beam_modes_series(t_s, x_m, EI_Nm2, m_kg_per_m, *, n_modes, ...) -> ModeSeries
    axial_modes(x_m, EA_N, m_kg_per_m, *, n_modes, point_masses=None, n_elements=None)
        -> AxialModeSet
    inertia_moment_partials(modes, x_m) -> MomentPartials        # M_i(x), rigid partials
    rigid_load_partials(modes, x_m, *, x_aero_m, dCN_dx_per_rad_m, q_S_N,
                        thrust_control_N, x_gimbal_m=0.0) -> RigidLoadPartials
    distributed_load_moment, point_force_moment, modal_load_integrals,
    axial_force_partials

Conventions (docs/develop.md): ``x`` from the gimbal, forward positive; ``phi_i(0) = +1``;
bending moment positive bending the nose toward ``+z``.
"""

from lvctl._lazy import lazy_exports

_EXPORTS = {
    "AxialModeSet": "axial",
    "axial_force_partials": "axial",
    "axial_modes": "axial",
    "ModeSet": "beam",
    "beam_modes": "beam",
    "PointMass": "fem",
    "ModeSeries": "series",
    "beam_modes_series": "series",
    "MomentPartials": "loads",
    "RigidLoadPartials": "loads",
    "distributed_load_moment": "loads",
    "inertia_moment_partials": "loads",
    "modal_load_integrals": "loads",
    "point_force_moment": "loads",
    "rigid_load_partials": "loads",
}
__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)

__all__ = [
    "PointMass",
    "ModeSet",
    "beam_modes",
    "ModeSeries",
    "beam_modes_series",
    "AxialModeSet",
    "axial_modes",
    "axial_force_partials",
    "MomentPartials",
    "RigidLoadPartials",
    "inertia_moment_partials",
    "rigid_load_partials",
    "distributed_load_moment",
    "point_force_moment",
    "modal_load_integrals",
]
