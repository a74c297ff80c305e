"""Parse the paper's unit strings ("22 N/mm", "200 N-s/m", "2,000 N/mm") into SI floats.

Parameter files are written in the units the paper prints; this module is the one place where they
are converted to SI (kg, m, s, N, Pa). Everything downstream of :mod:`hydromount.params` is SI.
"""

from __future__ import annotations

import math
import re
import sys
from functools import lru_cache
from pathlib import Path

# The physical dimensions a parameter may have, each with its SI unit (the unit the float returned
# by :func:`to_si` is in).
SI_UNIT_OF_DIMENSION = {
    "mass": "kg",
    "stiffness": "N/m",
    "damping": "N*s/m",
    "length": "m",
    "frequency": "Hz",
    "time": "s",
    "force": "N",
    "area": "m**2",
    "pressure": "Pa",
    "volume": "m**3",
    # Fluid-model quantities (Eqs. 1-6): compliance C [m^5/N], inertance I [kg/m^4], laminar
    # resistance R [Pa s/m^3] and the coefficient of a turbulent resistance R1 |q| [Pa s^2/m^6].
    "compliance": "m**5/N",
    "inertance": "kg/m**4",
    "resistance": "Pa*s/m**3",
    "turbulent_resistance": "Pa*s**2/m**6",
    "dimensionless": "",
}

# A number as people type it: optional sign, digits with optional thousands commas (Table 2 prints
# "2,000"), optional decimals and exponent. NaN and infinity are recognised so that they can be
# rejected with a message of their own rather than a parse error.
_NUMBER = r"[-+]?(?:\d{1,3}(?:,\d{3})+|\d+)(?:\.\d*)?(?:[eE][-+]?\d+)?|[-+]?\.\d+(?:[eE][-+]?\d+)?"
_QUANTITY = re.compile(rf"^\s*(?P<number>{_NUMBER}|[-+]?(?:nan|inf|infinity))\s*(?P<unit>.*?)\s*$", re.IGNORECASE)
# The paper writes products of units with a hyphen ("N-s/m"); pint would read it as a minus sign.
_HYPHEN_PRODUCT = re.compile(r"(?<=[A-Za-z])-(?=[A-Za-z])")


class UnitError(ValueError):
    """A quantity string that cannot be read, or that has the wrong physical dimension."""


def registry_cache_folder() -> Path:
    """Where pint keeps its parsed unit definitions for this environment (inside it, so that it
    goes with it): ``<sys.prefix>/var/cache/hydromount/pint``."""
    return Path(sys.prefix) / "var" / "cache" / "hydromount" / "pint"


@lru_cache(maxsize=1)
def _registry():
    # pint is imported lazily: it costs ~0.1 s, and only parameter loading needs it. Parsing its
    # definitions costs another 0.25 s in every process; its cache (written once by `make install`,
    # :func:`warm_registry_cache`) cuts that to 0.03 s. The cache is used only where that folder
    # exists, and the folder appears complete or not at all, so parallel jobs do not race to write
    # it. Should an entry still be stale or unreadable (pint upgraded without `make install`), pint
    # parses afresh: the cache only ever saves time.
    import pint

    folder = registry_cache_folder()
    if not folder.is_dir():
        return pint.UnitRegistry()
    try:
        return pint.UnitRegistry(cache_folder=folder)
    except Exception:  # noqa: BLE001 - a cache entry that cannot be read is only a lost speed-up
        return pint.UnitRegistry()


def warm_registry_cache() -> Path:
    """Fill :func:`registry_cache_folder` (run once at installation): built in a folder of its own
    beside it and renamed into place, so no process ever sees it half-written."""
    import shutil
    import tempfile

    import pint

    folder = registry_cache_folder()
    folder.parent.mkdir(parents=True, exist_ok=True)
    staging = Path(tempfile.mkdtemp(dir=folder.parent, prefix=".pint-"))
    try:
        pint.UnitRegistry(cache_folder=staging)
        if folder.exists():
            shutil.rmtree(folder)
        staging.rename(folder)
    finally:
        shutil.rmtree(staging, ignore_errors=True)
    return folder


def to_si(text: object, dimension: str) -> float:
    """Return the SI value of a quantity string such as ``"22 N/mm"`` (-> 22000.0 N/m).

    ``dimension`` is a key of :data:`SI_UNIT_OF_DIMENSION`. Raises :class:`UnitError` with a
    message that says what is wrong (not a string, no unit, unknown unit, wrong dimension, not
    finite). A dimensionless quantity may be a bare number.
    """
    if dimension not in SI_UNIT_OF_DIMENSION:
        raise KeyError(f"unknown dimension {dimension!r}")
    si_unit = SI_UNIT_OF_DIMENSION[dimension]
    if isinstance(text, bool) or text is None:
        raise UnitError(f"expected a quantity like '1 {si_unit or '-'}', got {text!r}")
    if isinstance(text, (int, float)):
        if dimension != "dimensionless":
            raise UnitError(f"missing unit: write the value with its unit, e.g. '{text} {si_unit}'")
        value = float(text)
        if not math.isfinite(value):
            raise UnitError(f"is not a finite number: {text!r}")
        return value
    if not isinstance(text, str):
        raise UnitError(f"expected a quantity string like '1 {si_unit}', got {type(text).__name__}")
    match = _QUANTITY.match(text)
    if match is None:
        raise UnitError(f"cannot read {text!r} as '<number> <unit>'")
    value = float(match["number"].replace(",", ""))
    if not math.isfinite(value):
        raise UnitError(f"is not a finite number: {text!r}")
    unit_text = _HYPHEN_PRODUCT.sub("*", match["unit"])
    if not unit_text:
        if dimension == "dimensionless":
            return value
        raise UnitError(f"missing unit in {text!r}: expected a unit of {dimension} such as '{si_unit}'")
    ureg = _registry()
    try:
        unit = ureg.Unit(unit_text)
    except Exception as exc:  # pint raises several types for an unreadable unit
        raise UnitError(f"unknown unit {match['unit']!r} in {text!r}") from exc
    target = ureg.Unit(si_unit) if si_unit else ureg.dimensionless
    if unit.dimensionality != target.dimensionality:
        raise UnitError(
            f"wrong unit in {text!r}: {match['unit']!r} is not a unit of {dimension} (expected e.g. '{si_unit}')"
        )
    try:
        si_value = float(ureg.Quantity(value, unit).to(target).magnitude)
    except (OverflowError, ArithmeticError):
        si_value = math.inf
    # A finite number can overflow in the conversion (1e308 kN/mm is inf N/m): checked again here.
    if not math.isfinite(si_value):
        raise UnitError(f"is not a finite number in SI: {text!r} is {si_value!r} {si_unit}")
    return si_value


def split_quantity(text: str) -> tuple[float, str]:
    """Split ``"0.4 mm"`` into ``(0.4, "mm")`` without converting (the unit is checked to be one
    pint reads; its dimension is checked later, where the value is used). A bare number has unit ""."""
    match = _QUANTITY.match(text) if isinstance(text, str) else None
    if match is None:
        raise UnitError(f"cannot read {text!r} as '<number> <unit>'")
    unit = match["unit"]
    if unit:
        try:
            _registry().Unit(_HYPHEN_PRODUCT.sub("*", unit))
        except Exception as exc:  # pint raises several types for an unreadable unit
            raise UnitError(f"unknown unit {unit!r} in {text!r}") from exc
    return float(match["number"].replace(",", "")), unit


if __name__ == "__main__":  # `make install`: parse pint's definitions once, for every later process
    print(f"pint's unit definitions cached in {warm_registry_cache()}")
