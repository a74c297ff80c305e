"""What the pipeline needs of a sweep file to build its DAG, read with PyYAML alone: its name, its
chunk count and the files its points read. Snakemake evaluates this when it parses the Snakefile, so
it must import nothing that a plain Snakemake install lacks (no numpy, no pydantic models of
:mod:`.spec`); `hydromount sweep plan` validates the file fully, and tests/test_sweep_dag.py checks
that this view agrees with :func:`hydromount.sweeps.spec.load_sweep`."""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

from hydromount.yaml_files import read_yaml_mapping


@dataclass(frozen=True)
class SweepDag:
    """A sweep file as the DAG sees it."""

    path: Path
    name: str
    vehicle_file: Path
    mount_files: dict[str, Path]
    chunk_count: int
    claims_files: tuple[Path, ...] = ()
    """The files of a ``claims`` output (target, paper results, rubber mount, approximate models and
    their fluid models)."""

    def input_files(self) -> list[str]:
        """The sweep file and every parameter file its points read (an approximate mount's fluid
        model included), so that a change to one reruns the sweep."""
        files = [str(self.path), str(self.vehicle_file)]
        for path in self.mount_files.values():
            files.append(str(path))
            fluid_model = read_yaml_mapping(path).get("fluid_model")
            if isinstance(fluid_model, str):
                files.append(str((path.parent / fluid_model).resolve()))
        return files + [str(p) for p in self.claims_files]


def _error(path: Path, key: str, problem: str) -> ValueError:
    return ValueError(f"{path}: {key}: {problem} (hydromount sweep plan {path} says more)")


def _count(path: Path, key: str, value) -> int:
    if not isinstance(value, int) or isinstance(value, bool) or value < 1:
        raise _error(path, key, f"must be a whole number of at least 1, got {value!r}")
    return value


def claims_files(path: Path, claims: dict) -> tuple[Path, ...]:
    """The files a ``claims`` output reads (paths relative to the sweep file ``path``), from its raw mapping."""
    files = []
    entries = [claims.get("target"), claims.get("paper_results"), claims.get("rubber")]
    approximate = claims.get("approximate_models")
    entries += list(approximate.values()) if isinstance(approximate, dict) else []
    for entry in entries:
        if not isinstance(entry, str):
            continue
        file = (path.parent / entry).resolve()
        files.append(file)
        try:
            fluid_model = read_yaml_mapping(file).get("fluid_model") if file.suffix in (".yaml", ".yml") else None
        except ValueError:
            fluid_model = None
        if isinstance(fluid_model, str):
            files.append((file.parent / fluid_model).resolve())
    return tuple(files)


def read_sweep_dag(path: Path | str) -> SweepDag:
    """The DAG's view of a sweep file: points = (grid size or random samples) x mounts, in chunks
    of ``chunk_size``. Raises a ValueError naming the file and the key for what it cannot read."""
    path = Path(path)
    data = read_yaml_mapping(path)
    for key in ("name", "vehicle", "mounts", "parameters", "chunk_size"):
        if key not in data:
            raise _error(path, key, "missing key")
    mounts, parameters = data["mounts"], data["parameters"]
    if not isinstance(mounts, dict) or not mounts:
        raise _error(path, "mounts", "must map at least one label to a mount file")
    if not isinstance(parameters, dict) or not parameters:
        raise _error(path, "parameters", "must map at least one parameter to its values")
    sampling = data.get("sampling", "grid")
    if isinstance(sampling, dict):
        combinations = _count(path, "sampling.samples", sampling.get("samples"))
    elif sampling == "grid":
        combinations = 1
        for name, axis in parameters.items():
            if not isinstance(axis, dict):
                raise _error(path, f"parameters.{name}", "must be a mapping (values, choices, or start, stop and num)")
            if "values" in axis or "choices" in axis:
                form = "values" if "values" in axis else "choices"
                if not isinstance(axis[form], list) or not axis[form]:
                    raise _error(path, f"parameters.{name}.{form}", "must list at least one value")
                combinations *= len(axis[form])
            else:
                combinations *= _count(path, f"parameters.{name}.num", axis.get("num"))
    else:
        raise _error(path, "sampling", f"'grid' or a mapping with samples and seed, got {sampling!r}")
    chunk_size = _count(path, "chunk_size", data["chunk_size"])
    outputs = data.get("outputs")
    claims = outputs.get("claims") if isinstance(outputs, dict) else None
    return SweepDag(
        claims_files=claims_files(path, claims) if isinstance(claims, dict) else (),
        path=path,
        name=str(data["name"]),
        vehicle_file=(path.parent / str(data["vehicle"])).resolve(),
        mount_files={str(label): (path.parent / str(file)).resolve() for label, file in mounts.items()},
        chunk_count=math.ceil(combinations * len(mounts) / chunk_size),
    )
