"""Build an assembled network straight from parameter files (the library's front door)."""

from __future__ import annotations

from pathlib import Path

from hydromount.mounts import mount_from_spec
from hydromount.network import Network, assemble
from hydromount.params import load_mount, load_vehicle


def load_network(
    vehicle_file: Path | str, mount_file: Path | str, nominal_amplitude_pp_m: float | None = None
) -> Network:
    """Validate both files and plug the mount into the vehicle's mount slot.

    Parameters
    ----------
    vehicle_file, mount_file : str or Path
        Parameter files (:func:`hydromount.load_vehicle`, :func:`hydromount.load_mount`).
    nominal_amplitude_pp_m : float, optional
        For an approximate mount: see :func:`hydromount.mount_from_spec` [m, p-p]. This layer sits
        below the rig's solvers, so an approximate mount in the paper's reading (its constants from
        the fluid model's quasi-linear estimate) is built here only at X = None (the small-amplitude
        limit); at X > 0 use ``hydromount.assemble(vehicle, hydromount.mount_from_spec(spec, X))``.

    Returns
    -------
    Network
        The assembled model (:func:`hydromount.assemble`).

    Examples
    --------
    >>> from hydromount import load_network
    >>> network = load_network("params/vehicle_half.yaml", "params/mount_quasilinear_D.yaml")
    >>> network.n_dof, network.dof_names[-1]
    (7, 'inertia_track')
    """
    vehicle = load_vehicle(vehicle_file)
    mount = mount_from_spec(load_mount(mount_file), nominal_amplitude_pp_m)
    return assemble(vehicle, mount)
