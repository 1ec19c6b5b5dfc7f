"""Vehicle descriptions: the TOML schema, loading, validation and interpolation."""

from lvctl.vehicle.io import dump_vehicle, load_vehicle, vehicle_from_mapping, vehicle_to_toml
from lvctl.vehicle.modal_csv import read_modal_csv, write_modal_csv
from lvctl.vehicle.build import (
    AeroTable,
    BuildOptions,
    BuiltVehicle,
    Engines,
    MassItem,
    Outline,
    ShellSegment,
    StageSpec,
    Tank,
    VehicleSpec,
    build_vehicle,
)
from lvctl.vehicle.mission import Mission, NominalTrajectory, Target
from lvctl.vehicle.nominal_file import (
    check_nominal_target,
    check_same_vehicle,
    edit_nominal,
    write_nominal,
)
from lvctl.vehicle.equipment import Actuator, LoadStation, RateBlend, Sensors, Slosh
from lvctl.vehicle.schema import (
    Aero,
    Beam,
    BeamMass,
    DistributedAero,
    Geometry,
    MassTable,
    ModeTable,
    Stage,
    Structure,
    Throttle,
)
from lvctl.vehicle.slosh import with_slosh_damping
from lvctl.vehicle.vehicle import SloshState, Vehicle, VehicleState

__all__ = [
    "build_vehicle",
    "BuildOptions",
    "BuiltVehicle",
    "VehicleSpec",
    "StageSpec",
    "Engines",
    "Tank",
    "MassItem",
    "ShellSegment",
    "Outline",
    "AeroTable",
    "load_vehicle",
    "dump_vehicle",
    "vehicle_from_mapping",
    "vehicle_to_toml",
    "write_nominal",
    "edit_nominal",
    "check_nominal_target",
    "check_same_vehicle",
    "read_modal_csv",
    "write_modal_csv",
    "with_slosh_damping",
    "Vehicle",
    "VehicleState",
    "SloshState",
    "Geometry",
    "Stage",
    "MassTable",
    "Throttle",
    "Aero",
    "DistributedAero",
    "Structure",
    "Beam",
    "BeamMass",
    "ModeTable",
    "Slosh",
    "Actuator",
    "Sensors",
    "RateBlend",
    "LoadStation",
    "NominalTrajectory",
    "Mission",
    "Target",
]
