"""Mount sub-systems that plug into the vehicle's mount slot (Table 1, Fig. 1(b)-(e))."""

from hydromount.mounts.base import MountSubsystem, mount_from_spec
from hydromount.mounts.quasi_linear import QuasiLinearMount
from hydromount.mounts.rubber import RubberMount
from hydromount.mounts.stiffness_table import StiffnessTableMount

__all__ = ["MountSubsystem", "QuasiLinearMount", "RubberMount", "StiffnessTableMount", "mount_from_spec"]
