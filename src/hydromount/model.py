"""Build an assembled network straight from parameter files (the library's front door)."""

from __future__ import annotations

from pathlib import Path

from hydromount.mounts import mount_from_spec
from hydromount.network import Network, assemble
from hydromount.params import load_mount, load_vehicle


def load_network(
    vehicle_file: Path | str, mount_file: Path | str, nominal_amplitude_pp_m: float | None = None
) -> Network:
    """Validate both files and plug the mount into the vehicle's mount slot (``nominal_amplitude_pp_m``:
    see :func:`hydromount.mounts.mount_from_spec`)."""
    vehicle = load_vehicle(vehicle_file)
    mount = mount_from_spec(load_mount(mount_file), nominal_amplitude_pp_m)
    return assemble(vehicle, mount)
