import math

import pytest

from hydromount.units import UnitError, to_si


@pytest.mark.parametrize(
    ("text", "dimension", "expected"),
    [
        ("22 N/mm", "stiffness", 22_000.0),
        ("2,000 N/mm", "stiffness", 2_000_000.0),  # Table 2 prints thousands with a comma
        ("200 N-s/m", "damping", 200.0),  # the paper's hyphen means a product
        ("0.2 N*s/mm", "damping", 200.0),
        ("125 kg", "mass", 125.0),
        ("37.6 kg", "mass", 37.6),
        ("2 mm", "length", 0.002),
        ("1e3 N", "force", 1000.0),
        ("-0.5 m", "length", -0.5),
    ],
)
def test_paper_units_convert_to_si(text, dimension, expected):
    assert math.isclose(to_si(text, dimension), expected, rel_tol=1e-12)


@pytest.mark.parametrize(
    ("text", "dimension", "fragment"),
    [
        ("142 Nm/s", "damping", "not a unit of damping"),  # the text's typo: N m/s is a power
        ("300 N/mm", "mass", "not a unit of mass"),
        ("300", "stiffness", "missing unit"),
        (300, "stiffness", "missing unit"),
        ("nan N/mm", "stiffness", "not a finite number"),
        ("inf kg", "mass", "not a finite number"),
        ("300 furlongs/fortnight/bogus", "stiffness", "unknown unit"),
        ("three hundred N/mm", "stiffness", "cannot read"),
        (None, "mass", "expected a quantity"),
        (True, "mass", "expected a quantity"),
        ([1, 2], "mass", "expected a quantity"),
    ],
)
def test_bad_quantities_are_rejected_with_a_reason(text, dimension, fragment):
    with pytest.raises(UnitError, match=fragment):
        to_si(text, dimension)


def test_the_cached_unit_registry_is_pint_s_own(tmp_path, monkeypatch):
    """The registry read from the cache `make install` writes converts every unit the parameter
    files use exactly as a registry parsed afresh; a cache folder that does not exist is not used."""
    import pint

    from hydromount.units import SI_UNIT_OF_DIMENSION, _registry, registry_cache_folder

    assert registry_cache_folder().is_dir()  # written by `make install`
    cached, fresh = _registry(), pint.UnitRegistry()
    pairs = {
        "N/mm": "N/m", "N*s/mm": "N*s/m", "g": "kg", "mm": "m", "cm**2": "m**2", "kPa": "Pa", "MPa": "Pa",
        "mm**5/N": "m**5/N", "kg/cm**4": "kg/m**4", "kPa*s/cm**3": "Pa*s/m**3", "Pa*s**2/cm**6": "Pa*s**2/m**6",
    }  # fmt: skip
    assert set(pairs.values()) <= set(SI_UNIT_OF_DIMENSION.values())
    for unit, si in pairs.items():
        assert cached.Quantity(1.0, unit).to(si).magnitude == fresh.Quantity(1.0, unit).to(si).magnitude, unit
    # Without the folder (no `make install`), pint parses afresh and nothing is written anywhere.
    import hydromount.units as units_module

    missing = tmp_path / "no_cache"
    monkeypatch.setattr(units_module, "registry_cache_folder", lambda: missing)
    _registry.cache_clear()
    try:
        assert units_module.to_si("22 N/mm", "stiffness") == 22000.0 and not missing.exists()
        # A cache whose entries cannot be read (half-written, or from another pint) costs only time.
        import shutil

        broken = tmp_path / "broken"
        shutil.copytree(registry_cache_folder(), broken)
        for entry in broken.glob("*.pickle"):
            entry.write_bytes(entry.read_bytes()[:100])
        monkeypatch.setattr(units_module, "registry_cache_folder", lambda: broken)
        _registry.cache_clear()
        assert units_module.to_si("3 kPa", "pressure") == 3000.0
    finally:
        _registry.cache_clear()
