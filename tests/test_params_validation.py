"""Every malformed parameter file gives a clear error naming the file and the key, exits non-zero
and writes nothing. Explicit cases first, then property-based ones (hypothesis) that generate
malformed files from the valid ones."""

from __future__ import annotations

import copy
import math

import pytest
import yaml
from conftest import QUASI_LINEAR_FILE, RUBBER_FILE, VEHICLE_FILE
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from hydromount.cli import EXIT_BAD_INPUT, main
from hydromount.params import load_mount, load_vehicle

VALID = {
    "vehicle": yaml.safe_load(VEHICLE_FILE.read_text()),
    "rubber": yaml.safe_load(RUBBER_FILE.read_text()),
    "quasi_linear": yaml.safe_load(QUASI_LINEAR_FILE.read_text()),
}
WRONG_UNIT = {"mass": "N/mm", "stiffness": "kg", "damping": "Nm/s", "length": "kg"}


def _run_modal(tmp_path, vehicle_file, mount_file, capsys):
    out_dir = tmp_path / "out"
    out_dir.mkdir(exist_ok=True)
    out = out_dir / "modes.csv"
    shapes = out_dir / "shapes.csv"
    code = main(
        [
            "modal",
            "--vehicle",
            str(vehicle_file),
            "--mount",
            str(mount_file),
            "--out",
            str(out),
            "--shapes",
            str(shapes),
        ]
    )
    stderr = capsys.readouterr().err
    return code, stderr, sorted(p.name for p in out_dir.iterdir())


def _write(tmp_path, name, data) -> object:
    path = tmp_path / name
    path.write_text(data if isinstance(data, str) else yaml.safe_dump(data, sort_keys=False))
    return path


def _files(tmp_path, target, data):
    """Write ``data`` as the ``target`` file (vehicle or mount), the other one valid."""
    if target == "vehicle":
        return _write(tmp_path, "bad_vehicle.yaml", data), RUBBER_FILE
    return VEHICLE_FILE, _write(tmp_path, "bad_mount.yaml", data)


def _assert_clear_failure(tmp_path, target, data, key, capsys, fragment=None):
    vehicle_file, mount_file = _files(tmp_path, target, data)
    bad_file = vehicle_file if target == "vehicle" else mount_file
    code, stderr, written = _run_modal(tmp_path, vehicle_file, mount_file, capsys)
    assert code == EXIT_BAD_INPUT
    assert str(bad_file) in stderr
    if key:
        assert f": {key}: " in stderr, stderr
    if fragment:
        assert fragment in stderr, stderr
    assert "Traceback" not in stderr
    assert written == [], f"output written despite the error: {written}"


def test_valid_files_load_and_run(tmp_path, capsys):
    code, stderr, written = _run_modal(tmp_path, VEHICLE_FILE, RUBBER_FILE, capsys)
    assert code == 0, stderr
    assert written == ["modes.csv", "shapes.csv"]


def _with(data: dict, dotted: str, value):
    data = copy.deepcopy(data)
    *parents, last = dotted.split(".")
    node = data
    for part in parents:
        node = node[part]
    if value is _DELETE:
        del node[last]
    else:
        node[last] = value
    return data


_DELETE = object()

EXPLICIT_CASES = [
    # (target, key changed, new value, key the message must name, text it must contain)
    ("vehicle", "masses.engine.mass", _DELETE, "masses.engine.mass", "missing key"),
    ("vehicle", "mount_slot", _DELETE, "mount_slot", "missing key"),
    ("rubber", "b_r", _DELETE, "b_r", "missing key"),
    ("vehicle", "masses.engine.mas", "125 kg", "masses.engine.mas", "did you mean 'mass'"),
    ("rubber", "k_rr", "300 N/mm", "k_rr", "unknown key"),
    ("vehicle", "masses.engine.mass", "125 N/mm", "masses.engine.mass", "not a unit of mass"),
    ("quasi_linear", "b_ie", "2300 Nm/s", "b_ie", "not a unit of damping"),
    ("vehicle", "connections.front_tire.stiffness", "200", "connections.front_tire.stiffness", "missing unit"),
    ("vehicle", "masses.rear_body.mass", "0 kg", "masses.rear_body.mass", "must be positive"),
    ("vehicle", "masses.rear_body.mass", "-240 kg", "masses.rear_body.mass", "must be positive"),
    ("quasi_linear", "k_1", "0 N/mm", "k_1", "must be positive"),
    (
        "vehicle",
        "connections.rear_flexure.damping",
        "-75 N-s/m",
        "connections.rear_flexure.damping",
        "must not be negative",
    ),
    ("rubber", "b_r", "nan N-s/m", "b_r", "not a finite number"),
    ("vehicle", "masses.engine.mass", float("nan"), "masses.engine.mass", "missing unit"),
    (
        "vehicle",
        "connections.front_tire.between",
        ["front_wheel", "front_whel"],
        "connections.front_tire.between",
        "unknown mass 'front_whel'",
    ),
    (
        "vehicle",
        "connections.front_tire.between",
        ["ground", "chassis"],
        "connections.front_tire.between",
        "unknown mass 'chassis'",
    ),
    ("vehicle", "mount_slot.body", "body", "mount_slot.body", "unknown mass 'body'"),
    ("vehicle", "masses.engine.role", "gearbox", "masses.engine.role", "engine"),
    ("rubber", "type", "hydraulic", "type", "unknown mount type"),
    ("rubber", "type", _DELETE, "type", "missing key"),
    ("rubber", "type", ["rubber"], "type", "must be a string"),
    ("vehicle", "masses.engine.role", "body", "mount_slot.engine", "expected 'engine'"),
    ("vehicle", "mount_slot.body", "front_wheel", "mount_slot.body", "expected 'body'"),
    ("vehicle", "masses.rear_wheel.role", "engine", "masses", "more than one mass has role 'engine'"),
    (
        "vehicle",
        "masses.spare_wheel",
        {"label": "x", "role": "wheel", "mass": "20 kg", "position": "3 m"},
        "connections",
        "spare_wheel not connected to 'ground'",
    ),
    (
        "vehicle",
        "masses.inertia_track",
        {"label": "x", "role": "body", "mass": "1 kg", "position": "0 m"},
        "masses.inertia_track",
        "a mount's internal DOF",
    ),
]


@pytest.mark.parametrize(("target", "dotted", "value", "key", "fragment"), EXPLICIT_CASES)
def test_explicit_malformed_cases(tmp_path, capsys, target, dotted, value, key, fragment):
    data = _with(VALID[target], dotted, value)
    _assert_clear_failure(tmp_path, "vehicle" if target == "vehicle" else "mount", data, key, capsys, fragment)


@pytest.mark.parametrize(
    "text", ["masses: {engine: [", "a: 1\n b: 2\n", "masses:\n\t- x", "- just\n- a list\n", "", "name: a\nname: b\n"]
)
def test_malformed_yaml(tmp_path, capsys, text):
    _assert_clear_failure(tmp_path, "vehicle", text, None, capsys)


def test_missing_file(tmp_path, capsys):
    code, stderr, written = _run_modal(tmp_path, tmp_path / "nope.yaml", RUBBER_FILE, capsys)
    assert code == EXIT_BAD_INPUT and "nope.yaml" in stderr and "cannot read" in stderr and written == []


def test_loaded_values_are_si_and_frozen():
    vehicle = load_vehicle(VEHICLE_FILE)
    assert vehicle.connections["front_flexure"].stiffness == 2.0e6  # "2,000 N/mm"
    assert vehicle.connections["front_suspension"].damping == 200.0
    mount = load_mount(QUASI_LINEAR_FILE)
    assert (mount.k_1, mount.k_r, mount.b_ie, mount.m_ie, mount.excitation_pp) == (344e3, 379e3, 2300.0, 37.6, 0.002)
    with pytest.raises(Exception):  # noqa: B017 - pydantic's frozen-instance error
        mount.k_1 = 1.0


# ---- property-based: generated malformed files ----------------------------------------------------


def _quantity_leaves(target: str) -> list[tuple[str, str]]:
    """(dotted key, dimension) of every quantity in a valid file."""
    data = VALID[target]
    if target == "vehicle":
        leaves = [(f"masses.{m}.mass", "mass") for m in data["masses"]]
        leaves += [(f"masses.{m}.position", "length") for m in data["masses"]]
        for c in data["connections"]:
            leaves += [(f"connections.{c}.stiffness", "stiffness"), (f"connections.{c}.damping", "damping")]
        return leaves
    dims = {
        "k_r": "stiffness",
        "k_1": "stiffness",
        "b_r": "damping",
        "b_ie": "damping",
        "m_ie": "mass",
        "excitation_pp": "length",
    }
    return [(k, d) for k, d in dims.items() if k in data]


def _required_keys(target: str) -> list[str]:
    data = VALID[target]
    if target != "vehicle":
        return [k for k in data if k not in ("source",)]
    keys = ["name", "masses", "connections", "mount_slot", "mount_slot.engine", "mount_slot.body"]
    keys += [f"masses.{m}.{f}" for m in data["masses"] for f in ("label", "role", "mass", "position")]
    keys += [f"connections.{c}.{f}" for c in data["connections"] for f in ("symbol", "between", "stiffness", "damping")]
    return keys


def _mappings(data: dict, prefix: str = "") -> list[str]:
    """Dotted paths of every mapping that has a fixed set of keys (not the masses/connections maps)."""
    found = [prefix] if prefix not in ("masses", "connections") else []
    for key, value in data.items():
        if isinstance(value, dict):
            found += _mappings(value, f"{prefix}.{key}" if prefix else key)
    return found


targets = st.sampled_from(["vehicle", "rubber", "quasi_linear"])
magnitudes = st.floats(min_value=1e-3, max_value=1e6, allow_nan=False)


@st.composite
def malformed(draw):
    """A (target, data, key that the error must name) triple with exactly one defect."""
    target = draw(targets)
    data = VALID[target]
    kind = draw(
        st.sampled_from(
            ["missing", "unknown", "wrong_unit", "no_unit", "non_positive", "negative_damping", "nan", "dangling"]
        )
    )
    if kind == "dangling" and target != "vehicle":
        kind = "missing"
    if kind == "missing":
        key = draw(st.sampled_from(_required_keys(target)))
        return target, _with(data, key, _DELETE), key
    if kind == "unknown":
        where = draw(st.sampled_from(_mappings(data)))
        name = draw(st.text(alphabet="abcdefghijklmnopqrstuvwxyz_", min_size=2, max_size=12))
        owner = data
        for part in [p for p in where.split(".") if p]:
            owner = owner[part]
        if name in owner:
            name += "_typo"
        key = f"{where}.{name}" if where else name
        return target, _with(data, key, "1 kg"), key
    leaves = _quantity_leaves(target)
    if kind == "wrong_unit":
        key, dim = draw(st.sampled_from(leaves))
        return target, _with(data, key, f"{draw(magnitudes):g} {WRONG_UNIT[dim]}"), key
    if kind == "no_unit":
        key, _ = draw(st.sampled_from([leaf for leaf in leaves]))
        value = draw(magnitudes)
        return target, _with(data, key, draw(st.sampled_from([value, f"{value:g}"]))), key
    if kind == "non_positive":
        key, dim = draw(st.sampled_from([leaf for leaf in leaves if leaf[1] in ("mass", "stiffness")]))
        value = -draw(st.one_of(st.just(0.0), magnitudes))
        unit = {"mass": "kg", "stiffness": "N/mm"}[dim]
        return target, _with(data, key, f"{value:g} {unit}"), key
    if kind == "negative_damping":
        key, _ = draw(st.sampled_from([leaf for leaf in leaves if leaf[1] == "damping"]))
        return target, _with(data, key, f"{-draw(magnitudes):g} N-s/m"), key
    if kind == "nan":
        key, dim = draw(st.sampled_from(leaves))
        unit = {"mass": "kg", "stiffness": "N/mm", "damping": "N-s/m", "length": "mm"}[dim]
        return target, _with(data, key, draw(st.sampled_from([f"nan {unit}", f"NaN {unit}", f"inf {unit}"]))), key
    connection = draw(st.sampled_from(sorted(data["connections"])))
    ghost = draw(st.text(alphabet="abcdefghijklmnopqrstuvwxyz_", min_size=1, max_size=10))
    if ghost in data["masses"] or ghost == "ground":
        ghost += "_ghost"
    end = draw(st.integers(0, 1))
    between = list(data["connections"][connection]["between"])
    between[end] = ghost
    key = f"connections.{connection}.between"
    return target, _with(data, key, between), key


@settings(suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(case=malformed())
def test_generated_malformed_files_fail_clearly(tmp_path_factory, capsys, case):
    target, data, key = case
    tmp_path = tmp_path_factory.mktemp("malformed")
    _assert_clear_failure(tmp_path, "vehicle" if target == "vehicle" else "mount", data, key, capsys)


BREAKING_LINES = [
    "{unclosed: [",
    "\tindented: with a tab",
    "key: [1, 2",
    "- a list item among keys",
    "'unterminated",
    "bad: : colon",
    "&anchor *alias: x",
]


@settings(suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(line=st.integers(min_value=0, max_value=60), junk=st.sampled_from(BREAKING_LINES))
def test_generated_malformed_yaml_fails_clearly(tmp_path_factory, capsys, line, junk):
    lines = VEHICLE_FILE.read_text().splitlines()
    line = line % (len(lines) + 1)
    corrupted = "\n".join([*lines[:line], junk, *lines[line:]]) + "\n"
    try:
        yaml.safe_load(corrupted)
        well_formed = True
    except yaml.YAMLError:
        well_formed = False
    assume(not well_formed)  # a junk line inside a comment block can leave the YAML valid
    tmp_path = tmp_path_factory.mktemp("yaml")
    _assert_clear_failure(tmp_path, "vehicle", corrupted, None, capsys, "malformed YAML")


def test_nan_float_is_not_a_finite_number_for_dimensionless():
    from hydromount.units import UnitError, to_si

    with pytest.raises(UnitError, match="finite"):
        to_si(math.nan, "dimensionless")
