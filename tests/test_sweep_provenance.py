"""Stale data (issue 15): every chunk records what it was computed from, and `sweep gather` refuses
a chunk computed before the sweep file or a parameter file changed, naming it; the gathered table
records the provenance; one sweep's table is not silently replaced by another sweep's."""

from __future__ import annotations

import re

import pandas as pd
import pytest
import yaml
from conftest import PARAMS

from hydromount.cli import EXIT_BAD_INPUT, main
from hydromount.sweeps.chunks import IncompleteSweep, gather, run_chunk
from hydromount.sweeps.provenance import PROVENANCE_COLUMN, sweep_provenance
from hydromount.sweeps.spec import load_sweep


def _sweep_file(directory, name="rubber", k_r=("300 N/mm", "450 N/mm"), mount=None, chunk_size=2):
    """A sweep of the rubber mount's k_r (linear: a chunk takes milliseconds)."""
    mount = mount or directory / "rubber.yaml"
    if not mount.exists():
        mount.write_text((PARAMS / "mount_rubber.yaml").read_text())
    spec = {
        "name": name,
        "vehicle": str(PARAMS / "vehicle_half.yaml"),
        "mounts": {"rubber": str(mount)},
        "parameters": {"mount.k_r": {"values": list(k_r)}},
        "chunk_size": chunk_size,
        "outputs": {"dynamic_stiffness": {"amplitudes_pp_mm": [1.0], "freqs_hz": [5.0, 15.0]}},
    }
    path = directory / f"sweep_{name}.yaml"
    path.write_text(yaml.safe_dump(spec, sort_keys=False))
    return path


def _chunk(path, directory):
    out = directory / "chunks" / "0000.csv"
    run_chunk(load_sweep(path), 0, out, log=lambda line: None)
    return out


def test_a_fresh_chunk_is_gathered_and_the_table_records_its_provenance(tmp_path):
    path = _sweep_file(tmp_path)
    sweep = load_sweep(path)
    table = gather(sweep, [_chunk(path, tmp_path)])
    assert set(table[PROVENANCE_COLUMN]) == {sweep_provenance(sweep)}
    assert sweep_provenance(sweep).startswith("rubber@") and len(sweep_provenance(sweep)) == len("rubber@") + 16


def test_the_provenance_follows_contents_not_paths_or_chunk_sizes(tmp_path):
    a, b = tmp_path / "a", tmp_path / "b"
    a.mkdir(), b.mkdir()
    first = sweep_provenance(load_sweep(_sweep_file(a, chunk_size=1)))
    assert first == sweep_provenance(load_sweep(_sweep_file(b, chunk_size=2)))
    assert first != sweep_provenance(load_sweep(_sweep_file(b, k_r=("300 N/mm", "451 N/mm"))))


def test_gather_refuses_chunks_computed_before_the_sweep_file_changed(tmp_path, capsys):
    path = _sweep_file(tmp_path, k_r=("300 N/mm", "450 N/mm"))
    chunk = _chunk(path, tmp_path)
    _sweep_file(tmp_path, k_r=("100 N/mm", "150 N/mm"))  # the same point ids, new values
    with pytest.raises(IncompleteSweep, match=r"chunk 0 is stale: computed from rubber@"):
        gather(load_sweep(path), [chunk])
    out = tmp_path / "table.csv"
    assert main(["sweep", "gather", str(path), "--chunks", str(chunk), "--out", str(out)]) == EXIT_BAD_INPUT
    err = capsys.readouterr().err
    assert f"error: {chunk}: chunk 0 is stale" in err and "Traceback" not in err and not out.exists()


def test_gather_refuses_chunks_computed_before_a_parameter_file_changed(tmp_path):
    path = _sweep_file(tmp_path)
    chunk = _chunk(path, tmp_path)
    mount = tmp_path / "rubber.yaml"
    edited, count = re.subn(r"^b_r: 150 N-s/m$", "b_r: 151 N-s/m", mount.read_text(), flags=re.MULTILINE)
    assert count == 1
    mount.write_text(edited)
    assert load_sweep(path)  # still valid
    with pytest.raises(IncompleteSweep, match="is stale"):
        gather(load_sweep(path), [chunk])


def test_a_chunk_without_provenance_is_refused(tmp_path):
    path = _sweep_file(tmp_path)
    chunk = _chunk(path, tmp_path)
    pd.read_csv(chunk).drop(columns=[PROVENANCE_COLUMN]).to_csv(chunk, index=False)
    with pytest.raises(IncompleteSweep, match=f"missing columns {PROVENANCE_COLUMN}"):
        gather(load_sweep(path), [chunk])


def test_another_sweeps_table_is_not_replaced(tmp_path, capsys):
    first, second = _sweep_file(tmp_path, name="first"), _sweep_file(tmp_path, name="second")
    out = tmp_path / "table.csv"
    assert main(["sweep", "run", str(first), "--out", str(out)]) == 0
    before = out.read_bytes()
    assert main(["sweep", "run", str(second), "--out", str(out)]) == EXIT_BAD_INPUT
    err = capsys.readouterr().err
    assert f"--out {out}: holds sweep 'first'" in err and out.read_bytes() == before
    assert main(["sweep", "run", str(first), "--out", str(out)]) == 0  # its own table is replaced
