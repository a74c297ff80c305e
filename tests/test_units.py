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
