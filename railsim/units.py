"""Quantity parsing: strings with units ("40 L", "3.806 bar") to SI floats.

The one units parser of railsim (pint underneath). Must not import other railsim modules.
"""

from __future__ import annotations

import math
import re
from functools import cache

import pint

_REGISTRY: pint.UnitRegistry = pint.UnitRegistry(autoconvert_offset_to_baseunit=True)


class UnitError(ValueError):
    """A value that is not a quantity of the expected dimension."""


MAX_QUANTITY_CHARS = 200  # a quantity string longer than this is not one someone wrote
MAX_EXPONENT = 100  # '**' and '^' take plain numbers up to this size: '10**10**10' would never finish

# a plain number (YAML 1.2 / Python float syntax): the SI value itself, e.g. "32e3"
NUMBER = re.compile(r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?")
# an exponent: '**' or '^', then a plain number, optionally in parentheses, not followed by another power
_EXPONENT = re.compile(r"(?:\*\*|\^)\s*(\(\s*)?([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)(?![\d.eE])(?(1)\s*\))"
                       r"(?!\s*(?:\*\*|\^))")


def _shown(value, limit: int = 40) -> str:
    text = str(value).replace("\n", " ")
    return text if len(text) <= limit else text[: limit - 3] + "..."


def _check_exponents(text: str) -> None:
    """Powers are what make a short string expensive to evaluate: allow plain, small exponents only."""
    for match in _EXPONENT.finditer(text):
        if abs(float(match.group(2))) > MAX_EXPONENT:
            raise UnitError(f"exponent {match.group(2)} in '{_shown(text)}' is beyond the limit of {MAX_EXPONENT}")
    if "**" in _EXPONENT.sub("", text) or "^" in _EXPONENT.sub("", text):
        raise UnitError(f"in '{_shown(text)}' an exponent must be a plain number (like m**2 or (s/m)**1.8)")


# Names used in messages for the dimensions railsim reads.
_DIMENSION_NAMES = {
    "m": "a length",
    "m**2": "an area",
    "m**3": "a volume",
    "kg": "a mass",
    "kg/m**3": "a density",
    "Pa": "a pressure",
    "N": "a force",
    "N/m": "a stiffness",
    "N*s/m": "a damping coefficient",
    "N*m/rad": "a rotational stiffness",
    "N/rad": "a force per radian",
    "m/s": "a velocity",
    "Hz": "a frequency",
    "s": "a time",
    "K": "a temperature",
    "": "a dimensionless number",
}


@cache
def _unit(si_unit: str) -> pint.Unit:
    return _REGISTRY.Unit(si_unit) if si_unit else _REGISTRY.dimensionless


def describe(si_unit: str) -> str:
    """Human name of the quantity kind whose SI unit is ``si_unit``."""
    return _DIMENSION_NAMES.get(si_unit, f"a quantity in {si_unit}")


def to_si(value, si_unit: str) -> float:
    """Convert ``value`` to a float in ``si_unit``.

    ``value`` is a bare number (taken as already SI) or a string with a number
    and a unit, e.g. ``"40 L"`` or ``"11.508 kN*(s/m)**1.8"``. Raises
    :class:`UnitError` with a one-line message when the string is not a
    quantity or has the wrong dimension.
    """
    if isinstance(value, bool):
        raise UnitError(f"expected {describe(si_unit)}, got a boolean")
    if isinstance(value, (int, float)):
        try:
            result = float(value)
        except OverflowError:
            raise UnitError(f"expected {describe(si_unit)}, got a number too large for a float") from None
    elif isinstance(value, str):
        text = value.strip()
        if len(text) > MAX_QUANTITY_CHARS:
            raise UnitError(f"expected {describe(si_unit)}, got a text of {len(text)} characters "
                            f"(the limit is {MAX_QUANTITY_CHARS})")
        if NUMBER.fullmatch(text):  # a bare number is SI, also when YAML or the shell kept it as text
            result = float(text)
        else:
            result = _parse_quantity(text, si_unit)
    else:
        raise UnitError(f"expected {describe(si_unit)}, got {type(value).__name__} {_shown(repr(value))}")
    if not math.isfinite(result):
        raise UnitError(f"expected a finite value, got {_shown(repr(value))}")
    return result


def written_unit(value) -> str:
    """The unit written after the number of a quantity string ("80 km/h" -> "km/h"); "" for a bare number.

    Raises :class:`UnitError` when the text after the number is not a unit.
    """
    if not isinstance(value, str):
        return ""
    text = value.strip()
    match = NUMBER.match(text)
    if match is None:
        raise UnitError(f"expected a number with a unit such as '80 km/h', got '{_shown(text)}'")
    unit_text = text[match.end():].strip()
    if unit_text:
        _check_exponents(unit_text)
        try:
            _REGISTRY.Unit(unit_text)
        except Exception:  # pint raises assorted parser errors on garbage
            raise UnitError(f"'{_shown(unit_text)}' in '{_shown(text)}' is not a unit") from None
    return unit_text


def _parse_quantity(text: str, si_unit: str) -> float:
    _check_exponents(text)
    try:
        quantity: pint.Quantity = _REGISTRY.Quantity(text)
    except (pint.errors.UndefinedUnitError, pint.errors.DefinitionSyntaxError) as error:
        raise UnitError(f"expected {describe(si_unit)}, got '{_shown(text)}' ({_shown(error, 80)})") from None
    except Exception:  # pint raises assorted parser errors on garbage
        raise UnitError(f"expected {describe(si_unit)} like '1.5 {si_unit or '1'}', got '{_shown(text)}'") from None
    try:
        if not isinstance(quantity, pint.Quantity):
            quantity = _REGISTRY.Quantity(float(quantity))
        return float(quantity.to(_unit(si_unit)).magnitude)
    except OverflowError:
        raise UnitError(f"expected {describe(si_unit)}, got '{_shown(text)}': a number too large for a float") from None
    except pint.errors.DimensionalityError:
        raise UnitError(
            f"expected {describe(si_unit)} (convertible to {si_unit or 'a pure number'}), "
            f"got '{_shown(text)}' which is {quantity.dimensionality}"
        ) from None
