"""Schema validation of loaded YAML trees with pydantic, errors as one line each.

Quantity field types (`Annotated[Volume, Field(gt=0)]`) and `validate(model, tree)`.
Must not import the physics rooms.
"""

from __future__ import annotations

import difflib
from typing import Annotated, Any

import pydantic
from pydantic import BeforeValidator, Field

from railsim.config.yamlio import InputError, Mapping, Where, excerpt, where_of
from railsim.units import UnitError, to_si


def _quantity_parser(si_unit: str):
    def parse(value):
        try:
            return to_si(value, si_unit)
        except UnitError as error:
            raise ValueError(str(error)) from None

    return parse


def unit(si_unit: str) -> BeforeValidator:
    """The parser of a float field in ``si_unit``: a bare SI number or a string with units ("40 L")."""
    return BeforeValidator(_quantity_parser(si_unit))


# Quantity field types: a float in SI, read from a bare number or a string with units. Bounds go beside
# them, ``reservoir_volume: Annotated[Volume, Field(ge=0, le=10)]``, which is Annotated[float, unit("m**3"),
# Field(ge=0, le=10)] (nested Annotated flattens): the parser runs first, then the bounds, in SI.
Length = Annotated[float, unit("m")]
Area = Annotated[float, unit("m**2")]
Volume = Annotated[float, unit("m**3")]
Mass = Annotated[float, unit("kg")]
MassPerLength = Annotated[float, unit("kg/m")]
Density = Annotated[float, unit("kg/m**3")]
MomentOfInertia = Annotated[float, unit("kg*m**2")]
Pressure = Annotated[float, unit("Pa")]
Force = Annotated[float, unit("N")]
ForcePerRadian = Annotated[float, unit("N/rad")]
Stiffness = Annotated[float, unit("N/m")]
Damping = Annotated[float, unit("N*s/m")]
RotationalStiffness = Annotated[float, unit("N*m/rad")]
RotationalDamping = Annotated[float, unit("N*m*s/rad")]
SectionStiffness = Annotated[float, unit("N*m**2")]  # EI, GJ
Velocity = Annotated[float, unit("m/s")]
Frequency = Annotated[float, unit("Hz")]
Time = Annotated[float, unit("s")]
Temperature = Annotated[float, unit("K")]
Dimensionless = Annotated[float, unit("")]  # 0.02 or "2 %"


def Quantity(si_unit: str, **constraints):
    """The type ``Annotated[float, unit(si_unit), Field(**constraints)]``, e.g. ``Quantity("m**3", gt=0)``.

    For code that builds field types at run time (pydantic.create_model, TypeAdapter); a class's field
    annotations use the aliases above (Volume, ...), which type checkers read as float.
    """
    return Annotated[float, unit(si_unit), Field(**constraints)]


class Strict(pydantic.BaseModel):
    """Base of every schema model: unknown keys are errors."""

    # allow_inf_nan=False: every float of every schema is finite, whatever its other bounds
    model_config = pydantic.ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)


def _message(error: Any) -> str:
    kind = error["type"]
    if kind == "missing":
        return "required key is missing"
    if kind == "extra_forbidden":
        return "unknown key (check spelling; see the documentation for the allowed keys)"
    if kind in ("greater_than", "greater_than_equal", "less_than", "less_than_equal"):
        limit = next(iter(error.get("ctx", {}).values()), "")
        words = {"greater_than": "> ", "greater_than_equal": ">= ", "less_than": "< ", "less_than_equal": "<= "}
        return f"expected a value {words[kind]}{limit} (in SI units), got {excerpt(error.get('input'))}"
    message = error["msg"]
    for prefix in ("Value error, ", "Assertion failed, "):
        if message.startswith(prefix):
            message = message[len(prefix):]
    if kind in ("float_parsing", "float_type", "int_parsing", "int_type", "bool_parsing", "bool_type",
                "string_type", "literal_error", "model_type", "list_type", "dict_type"):
        message = f"{message[0].lower()}{message[1:]}, got {excerpt(error.get('input'))}"
    if kind == "finite_number":
        message = f"expected a finite number, got {excerpt(error.get('input'))}"
    return message


def validate(model: type[pydantic.BaseModel], tree: dict, prefix: tuple = ()):
    """Validate ``tree`` against ``model``; raise :class:`InputError` naming file, line and key."""
    try:
        return model.model_validate(tree)
    except pydantic.ValidationError as exc:
        errors = exc.errors()
        # a misspelt key also shows up as a missing one; report the spelling, it explains both
        errors.sort(key=lambda e: e["type"] != "extra_forbidden")
        error = errors[0]
        location = _clean(error["loc"])
        where = where_of(tree, location)
        key = ".".join(_short(part) for part in prefix + location) or "(top level)"
        message = _message(error)
        if error["type"] == "extra_forbidden":
            missing = [str(_clean(e["loc"])[-1]) for e in errors
                       if e["type"] == "missing" and _clean(e["loc"])[:-1] == location[:-1]]
            close = difflib.get_close_matches(str(location[-1]), missing, n=1)
            if close:
                message = f"unknown key; did you mean '{close[0]}'?"
        raise InputError(f"{where}: {key}: {message}") from None


def check_options(model: type[pydantic.BaseModel], options: dict, command: str = "") -> pydantic.BaseModel:
    """Command-line options through the schema's bounds: ``options`` maps field -> (option name, value).

    So an option and the YAML key it stands for accept exactly the same values; the error names
    the option, e.g. ``--gauge: expected a value > 1.0 (in SI units), got 0.5``.
    """
    tree = Mapping(where=Where(command or "command line"))
    for field, (option, value) in options.items():
        tree[field] = value
        tree.key_where[field] = Where(option)
    try:
        return model.model_validate(tree)
    except pydantic.ValidationError as exc:
        error = exc.errors()[0]
        location = _clean(error["loc"])
        if location and location[0] in options:
            raise InputError(f"{options[location[0]][0]}: {_message(error)}") from None
        names = " and ".join(option for option, _ in options.values())
        raise InputError(f"{names}: {_message(error)}") from None


def check_field(model: type[pydantic.BaseModel], field: str, option: str, value):
    """One command-line option through one schema field's parser and bounds (e.g. --wheel-radius)."""
    info = model.model_fields[field]
    adapter: pydantic.TypeAdapter[Any] = pydantic.TypeAdapter(Annotated[info.annotation, info],  # type: ignore[arg-type]
                                   config=pydantic.ConfigDict(allow_inf_nan=False))
    try:
        return adapter.validate_python(value)
    except pydantic.ValidationError as exc:
        raise InputError(f"{option}: {_message(exc.errors()[0])}") from None


def _short(part) -> str:
    text = str(part)
    return text if len(text) <= 60 else text[:57] + "..."


def _clean(location) -> tuple:
    """The error location without pydantic's internal steps (validator names, union members, the tags of
    a discriminated union: "tag-...")."""
    return tuple(part for part in location if not str(part).startswith(("function-", "tag-")))


__all__ = ["Area", "Damping", "Density", "Dimensionless", "Force", "ForcePerRadian", "Frequency", "Length", "Mass",
           "MassPerLength", "MomentOfInertia", "Pressure", "Quantity", "RotationalStiffness", "SectionStiffness",
           "Stiffness", "Strict", "Temperature", "Time", "Velocity", "check_field", "check_options", "unit",
           "validate"]
