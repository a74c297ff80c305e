"""The paper's printed results (``data/paper_results.yaml``), the one source the tests, the
replication table and the report read them from."""

from __future__ import annotations

from functools import lru_cache
from pathlib import Path

from hydromount.errors import ParameterError, ParameterErrors
from hydromount.yaml_files import read_yaml_mapping

PAPER_RESULTS_FILE = Path(__file__).resolve().parents[2] / "data" / "paper_results.yaml"
REPLICATION_NOTES_FILE = PAPER_RESULTS_FILE.with_name("replication_notes.yaml")


@lru_cache(maxsize=4)
def _load(path: str) -> dict:
    return read_yaml_mapping(path)


def paper_results(path: Path | str = PAPER_RESULTS_FILE) -> dict:
    """All printed results, keyed by study (``table3_modes_rubber``, ...)."""
    return _load(str(path))


def paper_study(study: str, path: Path | str = PAPER_RESULTS_FILE) -> dict:
    """The printed results of one study; a clear ParameterErrors if the file has no such study."""
    results = paper_results(path)
    if study not in results:
        raise ParameterErrors([ParameterError(path, study, f"no such study; studies are: {', '.join(results)}")])
    return results[study]
