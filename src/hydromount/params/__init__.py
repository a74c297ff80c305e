"""Load and validate parameter files; convert units to SI once; return frozen objects.

A parameter file is YAML read with a safe loader (nothing in it is evaluated). Every quantity is a
string in the paper's own units ("22 N/mm", "200 N-s/m", "125 kg"); it is converted to SI here and
nowhere else. Every problem is reported as a :class:`ParameterError` naming the file, the dotted key
path and what is wrong, so that the command can print it and exit before writing anything.

Two kinds of file exist so far:

* a *vehicle* (Table 2): masses, Voigt connections between masses or to ``ground``, and the mount
  slot (which mass is the engine and which is the body the mount sits on);
* a *mount* sub-system, selected by its ``type`` key: ``rubber`` (Fig. 1b), ``quasi_linear``
  (Fig. 1c), ``dynamic_stiffness_table``, ``fluid`` (Fig. 1d), ``approximate`` (Fig. 1e) or
  ``hydraulic_bushing`` (a bushing with two flow passages, beyond the paper).

The models and their field types are in :mod:`.specs`, the reading, validation and error messages
in :mod:`.loaders`; everything is importable from here.
"""

from hydromount.errors import ParameterError, ParameterErrors
from hydromount.params.loaders import apply_overrides, load_mount, load_vehicle, read_stiffness_table
from hydromount.params.specs import (
    GROUND,
    MOUNT_NODE_NAMES,
    MOUNT_SPEC_BY_TYPE,
    STIFFNESS_TABLE_COLUMNS,
    ApproximateMountSpec,
    ConnectionSpec,
    FluidMountSpec,
    HydraulicBushingSpec,
    MassSpec,
    MountSlotSpec,
    MountSpec,
    QuasiLinearMountSpec,
    RubberMountSpec,
    StiffnessTable,
    StiffnessTableMountSpec,
    VehicleSpec,
    uses_nominal_amplitude,
)
from hydromount.yaml_files import read_yaml_mapping

__all__ = [
    "GROUND",
    "MOUNT_NODE_NAMES",
    "MOUNT_SPEC_BY_TYPE",
    "STIFFNESS_TABLE_COLUMNS",
    "ApproximateMountSpec",
    "ConnectionSpec",
    "FluidMountSpec",
    "HydraulicBushingSpec",
    "MassSpec",
    "MountSlotSpec",
    "MountSpec",
    "ParameterError",
    "ParameterErrors",
    "QuasiLinearMountSpec",
    "RubberMountSpec",
    "StiffnessTable",
    "StiffnessTableMountSpec",
    "VehicleSpec",
    "apply_overrides",
    "load_mount",
    "load_vehicle",
    "read_stiffness_table",
    "read_yaml_mapping",
    "uses_nominal_amplitude",
]
