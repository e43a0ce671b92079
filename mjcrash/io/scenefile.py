"""TOML scene files that map one to one onto the model dataclasses.

A scene file describes one :class:`~mjcrash.model.Scenario`::

    [scenario]                    # the scenario dataclass's own fields
    type = "rigid_barrier"        # SCENARIO_TYPES key: rigid_barrier | vehicle_to_vehicle | sled
    speed = "56 km/h"
    duration = "150 ms"

    [[vehicle]]                   # Vehicle; rigid_barrier: one, vehicle_to_vehicle: two
    name = "car"                  # (vehicle_a then vehicle_b), sled: one (the occupant)
    length = "4.8 m"
    reference_mass = "cabin"

    [[vehicle.mass]]              # Vehicle.masses, in order
    name = "cabin"
    mass = "1500 kg"
    x = "2.5 m"

    [[vehicle.element]]           # Vehicle.elements, in order
    type = "crush"                # ELEMENT_TYPES key
    name = "rails"
    front = "barrier"
    rear = "cabin"
    loading = [[0, 0], ["100 mm", "150 kN"], ["400 mm", "250 kN"]]
    unloading_stiffness = "5 MN/m"

    [pulse]                       # SledTest.pulse; sled only
    type = "tesw"                 # PULSE_TYPES key
    e = "15 g"
    j = "0.05 g/ms"
    duration = "100 ms"

Keys are the dataclass field names; ``type`` is the class's ``kind``. A quantity is a
number (SI) or a string with units (see :mod:`mjcrash.units`); each field's dimension is
declared on the dataclass (field metadata, :mod:`mjcrash.model.meta`) and collected in
:data:`FIELDS`. A field left out takes the dataclass default (TOML has no null: an
optional field that is None is left out). ``Crush.loading`` is a list of
``[deflection, force]`` pairs (numbers in SI or unit strings) or a table
``{deflection = [...], force = [...]}`` with optional ``deflection_unit`` and
``force_unit`` for its bare numbers; ``TablePulse.time``/``accel`` are arrays with
optional ``time_unit``/``accel_unit`` the same way.

The dicts of :func:`to_dict`/:func:`from_dict` have the file's structure (SI numbers
from :func:`to_dict`; :func:`from_dict` also reads unit strings): they are what a
result stores as metadata and what sweeps modify. ``loads(dumps(s)) == s``.

3D scenes (:mod:`mjcrash.model.planar`: ``type = "barrier_3d"`` or ``"vehicle_to_vehicle_3d"``)
use the same [[vehicle]] tables (a 1-D vehicle description as it is) plus an optional
``[vehicle.planar]`` table (the :class:`~mjcrash.model.Vehicle3D` fields: paths,
path_edges, path_shares, yaw_inertia, ...) with optional ``[vehicle.planar.beam]`` and
``[vehicle.planar.rear_beam]``, ``[vehicle.planar.side_beam]``
(:class:`~mjcrash.model.BumperBeam`) and
``[vehicle.planar.outline]``
(:class:`~mjcrash.model.Outline`: cell width, CRASH3 side and rear coefficients
``side_a = "62 kN/m"``, ``side_b = 0.95e6`` in N/m^2, ...) and ``[vehicle.planar.wheel]``
(:class:`~mjcrash.model.Wheel`: the front wheel lumps; the table turns them on with
its defaults, ``mass = 0`` off), and, for barrier_3d, a
``[barrier]`` table
(``type`` = rigid_wall | offset_rigid | offset_deformable | pole)::

    [scenario]
    type = "barrier_3d"
    speed = "64 km/h"
    ground_friction = 0.7

    [barrier]
    type = "offset_rigid"
    overlap = "25 %"
    side = "left"

    [[vehicle]]
    name = "car"
    ...
    [vehicle.planar]
    paths = 4
    yaw_inertia = "2900 kg*m^2"
    [vehicle.planar.outline]
    cell_width = "100 mm"
    side_a = "62 kN/m"

Angles are plain numbers in rad or strings in degrees (``"30 deg"``); fractions may be
given in percent (``"25 %"``); a yaw inertia is a number (kg m^2) or a string with
units of mass times length squared.

Every error is a :class:`ValueError` naming the source, the TOML path of the field
(``car.toml: vehicle[0].element[2].unloading_stiffness``), the value and the rule.
"""

from __future__ import annotations

import dataclasses
import difflib
import os
import sys
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from types import MappingProxyType
from typing import Any, TypeVar

import tomli_w

if sys.version_info >= (3, 11):
    import tomllib
else:  # Python 3.10: the same parser as the tomli package
    import tomli as tomllib

from .. import units
from ..model import (
    BARRIER_TYPES,
    ELEMENT_TYPES,
    PULSE_TYPES,
    SCENARIO_TYPES,
    SCENARIO_TYPES_3D,
    BarrierImpact,
    BarrierImpact3D,
    BumperBeam,
    Mass,
    Outline,
    Scenario,
    SledTest,
    Vehicle,
    Vehicle3D,
    VehicleImpact,
    VehicleImpact3D,
    Wheel,
)
from ..model.meta import Kind
from .atomic import write_text

__all__ = ["FIELDS", "Field", "dump", "dumps", "from_dict", "load", "loads", "to_dict"]

_T = TypeVar("_T")


@dataclass(frozen=True)
class Field:
    """How one dataclass field is written in a scene file.

    kind: "quantity" (a number of ``dimension``), "text" (a string, passed through),
        "flag" (true/false), "size" (three lengths), "curve" (the (deflection, force)
        table of :class:`~mjcrash.model.Crush`), "series" (an array of ``dimension``
        with an optional ``<name>_unit`` key beside it), "count" (a whole number) or
        "inertia" (kg m^2: a number, or a string in mass times length squared).
    dimension: a :data:`mjcrash.units.DIMENSIONS` name, for quantity, series and size.
    required: the file must give it (the dataclass field has no default).

    Derived from the dataclass field's metadata (:mod:`mjcrash.model.meta`).
    """

    kind: Kind
    dimension: str = "dimensionless"
    required: bool = False


def _fields_of(cls: type) -> Mapping[str, Field]:
    """How ``cls``'s fields are written: from their metadata (:mod:`mjcrash.model.meta`);
    a field without a default is required."""
    out = {}
    for f in dataclasses.fields(cls):
        if "kind" not in f.metadata:
            continue  # structural
        required = f.default is dataclasses.MISSING and f.default_factory is dataclasses.MISSING
        out[f.name] = Field(f.metadata["kind"], f.metadata["dimension"], required)
    return MappingProxyType(out)


#: For each dataclass, how its fields are written, derived from the field metadata
#: (fields not listed are structural: Vehicle.masses/elements are
#: [[vehicle.mass]]/[[vehicle.element]], a scenario's vehicles are [[vehicle]],
#: SledTest.pulse is [pulse], BarrierImpact3D.barrier is [barrier], Vehicle3D.vehicle is
#: the [[vehicle]] itself, Vehicle3D.beam, .rear_beam, .side_beam, .outline and .wheel
#: are [vehicle.planar.beam], [vehicle.planar.rear_beam], [vehicle.planar.side_beam],
#: [vehicle.planar.outline] and [vehicle.planar.wheel]).
FIELDS: Mapping[type, Mapping[str, Field]] = MappingProxyType({
    cls: _fields_of(cls)
    for cls in (Mass, Vehicle, *ELEMENT_TYPES.values(), *PULSE_TYPES.values(),
                *SCENARIO_TYPES.values(), BumperBeam, Vehicle3D, Outline, Wheel,
                *BARRIER_TYPES.values(),
                *SCENARIO_TYPES_3D.values())
})

#: scenario class -> its Vehicle fields, filled from [[vehicle]] in this order
VEHICLE_FIELDS: Mapping[type, tuple[str, ...]] = MappingProxyType({
    BarrierImpact: ("vehicle",),
    VehicleImpact: ("vehicle_a", "vehicle_b"),
    SledTest: ("occupant",),
    BarrierImpact3D: ("vehicle",),
    VehicleImpact3D: ("vehicle_a", "vehicle_b"),
})
#: scenario class -> its barrier field, filled from [barrier]
BARRIER_FIELDS: Mapping[type, str] = MappingProxyType({BarrierImpact3D: "barrier"})
#: every scenario type a scene file may name
ALL_SCENARIO_TYPES: Mapping[str, type[Scenario]] = MappingProxyType({**SCENARIO_TYPES,
                                                           **SCENARIO_TYPES_3D})
#: the [vehicle.planar] table of a 3D scene's vehicle, its [vehicle.planar.beam],
#: [vehicle.planar.rear_beam], [vehicle.planar.side_beam], [vehicle.planar.outline] and
#: [vehicle.planar.wheel]
PLANAR = "planar"
BEAM = "beam"
REAR_BEAM = "rear_beam"
SIDE_BEAM = "side_beam"
OUTLINE = "outline"
WHEEL = "wheel"
#: scenario class -> its pulse field, filled from [pulse]
PULSE_FIELDS: Mapping[type, str] = MappingProxyType({SledTest: "pulse"})
#: Vehicle field -> its array-of-tables key in a vehicle
VEHICLE_CHILDREN: Mapping[str, str] = MappingProxyType({"masses": "mass", "elements": "element"})

_TOP = ("scenario", "vehicle", "pulse", "barrier")
#: the scenario type of the multibody occupant sled (its own scene form)
OCCUPANT_SLED = "occupant_sled"
_CURVE = ("deflection", "force")
_CURVE_KEYS = ("deflection", "force", "deflection_unit", "force_unit")
_COUNT = {
    1: "exactly one [[vehicle]]",
    2: "exactly two [[vehicle]] tables (vehicle_a, then vehicle_b)",
}


# ---------------------------------------------------------------------------------
# messages


def _show(value: object) -> str:
    text = repr(value)
    return text if len(text) <= 80 else text[:77] + "..."


def _error(source: str, path: str, value: object, rule: str) -> ValueError:
    return ValueError(f"{source}: {path} = {_show(value)}: {rule}")


def _hint(word: str, options: Sequence[str]) -> str:
    close = difflib.get_close_matches(word, list(options), n=1)
    if close:
        return f" (did you mean {close[0]!r}?)"
    return f" (valid: {', '.join(options)})"


def _join(path: str, key: str) -> str:
    return f"{path}.{key}" if path else key


# ---------------------------------------------------------------------------------
# reading


def _table(value: object, source: str, path: str, what: str) -> Mapping[str, Any]:
    if not isinstance(value, Mapping):
        raise _error(source, path, value, f"must be a table ({what})")
    for key in value:
        if not isinstance(key, str):
            raise _error(source, path, key, "keys must be strings")
    return value


def _tables(value: object, source: str, path: str, header: str) -> list[Mapping[str, Any]]:
    if isinstance(value, Mapping):
        raise _error(source, path, value,
                     f"must be an array of tables: write [[{header}]], not [{header}]")
    if not isinstance(value, (list, tuple)):
        raise _error(source, path, value, f"must be an array of tables [[{header}]]")
    return [_table(v, source, f"{path}[{i}]", f"a [[{header}]] entry") for i, v in enumerate(value)]


def _kind(table: Mapping[str, Any], registry: Mapping[str, _T], source: str, path: str,
          what: str) -> _T:
    where = _join(path, "type")
    if "type" not in table:
        raise ValueError(f"{source}: {where}: missing (the {what} type, one of "
                         f"{', '.join(registry)})")
    name = table["type"]
    if not isinstance(name, str) or name not in registry:
        hint = _hint(name, list(registry)) if isinstance(name, str) else ""
        raise _error(source, where, name,
                     f"unknown {what} type{hint}; valid types: {', '.join(registry)}")
    return registry[name]


def _check_keys(table: Mapping[str, Any], allowed: Sequence[str], source: str, path: str,
                what: str) -> None:
    for key, value in table.items():
        if key not in allowed:
            raise _error(source, _join(path, key), value,
                         f"unknown key for {what}{_hint(key, list(allowed))}")


def _series(values: object, dimension: str, unit: object, source: str, path: str,
            unit_path: str) -> tuple[float, ...]:
    """An array of quantities; bare numbers are in ``unit`` (SI when None)."""
    if not isinstance(values, (list, tuple)):
        raise _error(source, path, values, f"must be an array of {dimension} values")
    factor = 1.0
    if unit is not None:
        where = f"{source}: {unit_path}"
        factor = units.unit_factor(unit, dimension, where)  # type: ignore[arg-type]
    out = []
    for i, v in enumerate(values):
        where = f"{source}: {path}[{i}]"
        if isinstance(v, str):
            out.append(units.parse(v, dimension, where))
        else:
            out.append(units.parse(v, dimension, where) * factor)
    return tuple(out)


def _curve(value: object, source: str, path: str) -> tuple[tuple[float, float], ...]:
    """Crush.loading: [[d, F], ...] or {deflection = [...], force = [...], *_unit}."""
    if isinstance(value, Mapping):
        _check_keys(value, _CURVE_KEYS, source, path, "a loading table")
        for key in _CURVE:
            if key not in value:
                raise ValueError(f"{source}: {path}.{key}: missing (the loading table needs "
                                 f"deflection = [...] and force = [...])")
        d = _series(value["deflection"], "length", value.get("deflection_unit"), source,
                    f"{path}.deflection", f"{path}.deflection_unit")
        f = _series(value["force"], "force", value.get("force_unit"), source,
                    f"{path}.force", f"{path}.force_unit")
        if len(d) != len(f):
            raise _error(source, f"{path}.force", value["force"],
                         f"needs as many points as deflection ({len(d)}), got {len(f)}")
        return tuple(zip(d, f, strict=True))
    if not isinstance(value, (list, tuple)):
        raise _error(source, path, value, "must be a list of [deflection, force] pairs or a "
                     "table {deflection = [...], force = [...]}")
    pairs = []
    for i, pair in enumerate(value):
        if not isinstance(pair, (list, tuple)) or len(pair) != 2:
            raise _error(source, f"{path}[{i}]", pair, "must be a [deflection, force] pair")
        pairs.append((
            units.parse(pair[0], "length", f"{source}: {path}[{i}][0]"),
            units.parse(pair[1], "force", f"{source}: {path}[{i}][1]"),
        ))
    return tuple(pairs)


def _defaults(cls: type) -> dict[str, object]:
    return {
        f.name: f.default for f in dataclasses.fields(cls)
        if f.default is not dataclasses.MISSING
    }


def _read_fields(cls: type, table: Mapping[str, Any], source: str, path: str, what: str,
                 extra: Sequence[str] = ()) -> dict[str, object]:
    """Check ``table`` against ``FIELDS[cls]`` and read its values (SI)."""
    spec = FIELDS[cls] if cls in FIELDS else _fields_of(cls)
    series_units = [f"{k}_unit" for k, f in spec.items() if f.kind == "series"]
    allowed = list(spec) + series_units + list(extra)
    _check_keys(table, allowed, source, path, what)
    defaults = _defaults(cls)
    out: dict[str, object] = {}
    for key, f in spec.items():
        where = _join(path, key)
        value = table.get(key)
        if value is None:
            if f.required:
                raise ValueError(f"{source}: {where}: missing (required for {what})")
            if key in table and defaults.get(key, 0.0) is not None:
                raise _error(source, where, None, "may not be empty (leave it out for the "
                             f"default {defaults.get(key)!r})")
            continue
        out[key] = _read_value(f, value, table, source, where, key)
    return out


def _read_value(f: Field, value: object, table: Mapping[str, Any], source: str, where: str,
                key: str) -> object:
    if f.kind == "quantity":
        return units.parse(value, f.dimension, f"{source}: {where}")
    if f.kind == "text":
        if not isinstance(value, str):
            raise _error(source, where, value, "must be a string")
        return value
    if f.kind == "flag":
        if not isinstance(value, bool):
            raise _error(source, where, value, "must be true or false")
        return value
    if f.kind == "size":
        if not isinstance(value, (list, tuple)) or len(value) != 3:
            raise _error(source, where, value, "must be three lengths [length, width, height]")
        return tuple(
            units.parse(v, f.dimension, f"{source}: {where}[{i}]") for i, v in enumerate(value)
        )
    if f.kind == "curve":
        return _curve(value, source, where)
    if f.kind == "series":
        unit_key = f"{key}_unit"
        return _series(value, f.dimension, table.get(unit_key), source, where,
                       where[: -len(key)] + unit_key)
    if f.kind == "count":
        if isinstance(value, bool) or not isinstance(value, int):
            raise _error(source, where, value, "must be a whole number")
        return value
    if f.kind == "inertia":
        return _inertia(value, source, where)
    raise AssertionError(f.kind)  # pragma: no cover


def _inertia(value: object, source: str, where: str) -> float:
    """A moment of inertia: a number (kg m^2) or a string such as ``"2900 kg*m^2"``."""
    if isinstance(value, str):
        try:
            return units.parse(value, "inertia", f"{source}: {where}")
        except ValueError as e:
            if "expected a moment of inertia" in str(e):
                raise _error(source, where, value,
                             "must be a moment of inertia (mass times length squared, e.g. "
                             "'2900 kg*m^2')") from None
            raise
    return units.parse(value, "dimensionless", f"{source}: {where}")


def _construct(cls: type, kwargs: dict[str, object], source: str, path: str) -> Any:
    try:
        return cls(**kwargs)
    except ValueError as e:
        raise ValueError(f"{source}: {path}: {e}") from e


def _read_vehicle(table: Mapping[str, Any], source: str, path: str) -> Vehicle:
    kwargs = _read_fields(Vehicle, table, source, path, "a vehicle",
                          extra=tuple(VEHICLE_CHILDREN.values()))
    mpath, epath = _join(path, "mass"), _join(path, "element")
    if "mass" not in table:
        raise ValueError(f"{source}: {mpath}: missing (a vehicle needs at least one "
                         f"[[vehicle.mass]])")
    masses = []
    for j, m in enumerate(_tables(table["mass"], source, mpath, "vehicle.mass")):
        p = f"{mpath}[{j}]"
        masses.append(_construct(Mass, _read_fields(Mass, m, source, p, "a mass"), source, p))
    elements = []
    for j, e in enumerate(_tables(table.get("element", []), source, epath, "vehicle.element")):
        p = f"{epath}[{j}]"
        cls = _kind(e, ELEMENT_TYPES, source, p, "element")
        kw = _read_fields(cls, e, source, p, f"a {cls.kind} element", extra=("type",))
        elements.append(_construct(cls, kw, source, p))
    kwargs["masses"] = tuple(masses)
    kwargs["elements"] = tuple(elements)
    return _construct(Vehicle, kwargs, source, path)


def _read_vehicle3d(table: Mapping[str, Any], source: str, path: str) -> Vehicle3D:
    """A 3D scene's [[vehicle]]: the 1-D vehicle plus its [vehicle.planar] table."""
    own = {k: v for k, v in table.items() if k != PLANAR}
    vehicle = _read_vehicle(own, source, path)
    ppath = _join(path, PLANAR)
    planar = _table(table.get(PLANAR, {}), source, ppath, "[vehicle.planar]")
    kwargs = _read_fields(Vehicle3D, planar, source, ppath, "[vehicle.planar]",
                          extra=(BEAM, REAR_BEAM, SIDE_BEAM, OUTLINE, WHEEL))
    for key in (BEAM, REAR_BEAM, SIDE_BEAM):
        if key in planar:
            bpath = _join(ppath, key)
            beam = _table(planar[key], source, bpath, f"[vehicle.planar.{key}]")
            kwargs[key] = _construct(BumperBeam, _read_fields(
                BumperBeam, beam, source, bpath, "a bumper beam"), source, bpath)
    if OUTLINE in planar:
        opath = _join(ppath, OUTLINE)
        outline = _table(planar[OUTLINE], source, opath, "[vehicle.planar.outline]")
        kwargs[OUTLINE] = _construct(Outline, _read_fields(Outline, outline, source, opath,
                                                           "an outline"), source, opath)
    if WHEEL in planar:
        wpath = _join(ppath, WHEEL)
        wheel = _table(planar[WHEEL], source, wpath, "[vehicle.planar.wheel]")
        kwargs[WHEEL] = _construct(Wheel, _read_fields(Wheel, wheel, source, wpath,
                                                       "a wheel"), source, wpath)
    kwargs["vehicle"] = vehicle
    return _construct(Vehicle3D, kwargs, source, path)


def from_dict(d: Mapping[str, Any], source: str = "<dict>") -> Scenario:
    """Build a scenario from the scene-file structure (SI numbers or unit strings).

    ``source`` names the origin in messages (a file name). Does not modify ``d``.
    """
    if isinstance(d, Mapping) and str(d.get("format", "")).startswith("mjcrash-occupant"):
        from .occupant_scene import occupant_sled_from_dict

        return occupant_sled_from_dict(dict(d))
    top = _table(d, source, "<top>", "a scene")
    first = top.get("scenario")
    if isinstance(first, Mapping) and first.get("type") == OCCUPANT_SLED:
        return _read_occupant_sled(top, first, source)
    _check_keys(top, _TOP, source, "", "a scene file")
    if "scenario" not in top:
        raise ValueError(f"{source}: scenario: missing (a [scenario] table with type = one of "
                         f"{', '.join(ALL_SCENARIO_TYPES)})")
    sc = _table(top["scenario"], source, "scenario", "[scenario]")
    cls = _kind(sc, ALL_SCENARIO_TYPES, source, "scenario", "scenario")
    what = f"a {cls.kind} scenario"
    kwargs = _read_fields(cls, sc, source, "scenario", what, extra=("type",))

    slots = VEHICLE_FIELDS[cls]
    vehicles = _tables(top.get("vehicle", []), source, "vehicle", "vehicle")
    if len(vehicles) != len(slots):
        raise ValueError(f"{source}: vehicle: {what} needs {_COUNT[len(slots)]}, "
                         f"got {len(vehicles)}")
    is3d = cls in SCENARIO_TYPES_3D.values()
    for i, (slot, v) in enumerate(zip(slots, vehicles, strict=True)):
        if is3d:
            kwargs[slot] = _read_vehicle3d(v, source, f"vehicle[{i}]")
        else:
            if PLANAR in v:
                raise _error(source, f"vehicle[{i}].{PLANAR}", v[PLANAR],
                             f"only a 3D scene's vehicle has a [vehicle.planar]; this is {what}")
            kwargs[slot] = _read_vehicle(v, source, f"vehicle[{i}]")

    barrier_slot = BARRIER_FIELDS.get(cls)
    if barrier_slot is None:
        if "barrier" in top:
            raise _error(source, "barrier", top["barrier"],
                         f"only a barrier_3d scenario has a [barrier]; this is {what}")
    elif "barrier" in top:
        bt = _table(top["barrier"], source, "barrier", "[barrier]")
        bcls = _kind(bt, BARRIER_TYPES, source, "barrier", "barrier")
        kw = _read_fields(bcls, bt, source, "barrier", f"a {bt['type']} barrier",
                          extra=("type",))
        kwargs[barrier_slot] = _construct(bcls, kw, source, "barrier")

    pulse_slot = PULSE_FIELDS.get(cls)
    if pulse_slot is None:
        if "pulse" in top:
            raise _error(source, "pulse", top["pulse"],
                         f"only a sled scenario has a [pulse]; this is {what}")
    else:
        kwargs[pulse_slot] = _read_pulse(top, source, "a sled scenario")
    return _construct(cls, kwargs, source, "scenario")


def _read_pulse(top: Mapping[str, Any], source: str, what: str) -> Any:
    """The scene's ``[pulse]`` table as a pulse (``what`` names the scenario that needs
    it, for the error when it is missing)."""
    if "pulse" not in top:
        raise ValueError(f"{source}: pulse: missing ({what} needs a [pulse] table with "
                         f"type = one of {', '.join(PULSE_TYPES)})")
    pt = _table(top["pulse"], source, "pulse", "[pulse]")
    pcls = _kind(pt, PULSE_TYPES, source, "pulse", "pulse")
    kw = _read_fields(pcls, pt, source, "pulse", f"a {pt['type']} pulse", extra=("type",))
    return _construct(pcls, kw, source, "pulse")


def _read_occupant_sled(top: Mapping[str, Any], sc: Mapping[str, Any], source: str
                        ) -> Scenario:
    """The short scene form of the multibody occupant sled: ``[scenario]`` (type, the run
    settings, speed, gravity), ``[occupant] model = ...`` (a named model), ``[interior]
    preset = "driver" | "passenger"`` with the options of ``frontal_interior`` and a
    ``[pulse]``. (The full plain-data form, every segment and belt point written out, is
    the one :func:`to_dict` writes; both read back to an OccupantSled.)"""
    from ..model import occupant_sled as osl

    cls = osl.OccupantSled
    _check_keys(top, ("scenario", "occupant", "interior", "pulse"), source, "",
                "an occupant_sled scene")
    kwargs = _read_fields(cls, sc, source, "scenario", "an occupant_sled scenario",
                          extra=("type",))
    occ = _table(top.get("occupant", {}), source, "occupant", "[occupant]")
    _check_keys(occ, ("model",), source, "occupant", "[occupant]")
    model = occ.get("model", "hybrid_iii_50th")
    if model not in osl.OCCUPANT_MODELS:
        raise _error(source, "occupant.model", model,
                     f"must be one of {', '.join(osl.OCCUPANT_MODELS)}")
    occupant = osl.OCCUPANT_MODELS[model]()
    it = _table(top.get("interior", {}), source, "interior", "[interior]")
    _check_keys(it, ("preset", *osl.INTERIOR_OPTIONS), source, "interior", "[interior]")
    preset = it.get("preset", "driver")
    if preset not in osl.INTERIORS:
        raise _error(source, "interior.preset", preset,
                     f"must be one of {', '.join(osl.INTERIORS)}")
    options = {k: units.parse(v, osl.INTERIOR_OPTIONS[k], f"{source}: interior.{k}")
               for k, v in it.items() if k != "preset"}
    try:
        interior = osl.INTERIORS[preset](occupant, **options)
    except ValueError as e:
        raise ValueError(f"{source}: interior: {e}") from e
    kwargs.update(occupant=occupant, interior=interior,
                  pulse=_read_pulse(top, source, "an occupant_sled scene"))
    return _construct(cls, kwargs, source, "scenario")


def loads(text: str, source: str = "<string>") -> Scenario:
    """Read a scenario from TOML text; ``source`` names it in messages."""
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as e:
        raise ValueError(f"{source}: TOML syntax error: {e}") from e
    return from_dict(data, source)


def load(path: str | os.PathLike[str]) -> Scenario:
    """Read a scenario from a TOML scene file (UTF-8)."""
    source = os.fspath(path)
    with open(source, encoding="utf-8") as fh:
        text = fh.read()
    return loads(text, source)


# ---------------------------------------------------------------------------------
# writing


def _write_fields(obj: object, kind: str | None = None) -> dict[str, Any]:
    out: dict[str, Any] = {} if kind is None else {"type": kind}
    for key, f in FIELDS[type(obj)].items():
        value = getattr(obj, key)
        if value is None:
            continue  # TOML has no null: left out, read back as the default None
        if f.kind in ("quantity", "inertia"):
            out[key] = float(value)
        elif f.kind == "count":
            out[key] = int(value)
        elif f.kind in ("size", "series"):
            out[key] = [float(v) for v in value]
        elif f.kind == "curve":
            out[key] = [[float(d), float(F)] for d, F in value]
        else:
            out[key] = value
    return out


def _write_vehicle(v: Vehicle) -> dict[str, Any]:
    out = _write_fields(v)
    out["mass"] = [_write_fields(m) for m in v.masses]
    if v.elements:
        out["element"] = [_write_fields(e, e.kind) for e in v.elements]
    return out


def _write_vehicle3d(v: Vehicle3D) -> dict[str, Any]:
    out = _write_vehicle(v.vehicle)
    planar = _write_fields(v)
    planar[BEAM] = _write_fields(v.beam)
    planar[REAR_BEAM] = _write_fields(v.rear_beam)
    planar[SIDE_BEAM] = _write_fields(v.side_beam)
    planar[OUTLINE] = _write_fields(v.outline)
    if v.wheel is not None:  # TOML has no null: no table, no wheel
        planar[WHEEL] = _write_fields(v.wheel)
    out[PLANAR] = planar
    return out


def to_dict(scenario: Scenario) -> dict[str, Any]:
    """The scene-file structure of ``scenario``: plain dicts, lists, str, bool and SI
    floats (JSON and TOML friendly). ``from_dict(to_dict(s)) == s``."""
    cls = type(scenario)
    if cls.__name__ == "OccupantSled":  # the multibody occupant: its own plain-data form
        from .occupant_scene import occupant_sled_to_dict

        return occupant_sled_to_dict(scenario)
    if cls not in VEHICLE_FIELDS:
        raise ValueError(f"to_dict: {scenario!r} is not one of the scenario types "
                         f"{', '.join(ALL_SCENARIO_TYPES)}")
    out: dict[str, Any] = {"scenario": _write_fields(scenario, cls.kind)}
    if cls in SCENARIO_TYPES_3D.values():
        out["vehicle"] = [_write_vehicle3d(getattr(scenario, s)) for s in VEHICLE_FIELDS[cls]]
    else:
        out["vehicle"] = [_write_vehicle(getattr(scenario, s)) for s in VEHICLE_FIELDS[cls]]
    barrier_slot = BARRIER_FIELDS.get(cls)
    if barrier_slot is not None:
        barrier = getattr(scenario, barrier_slot)
        out["barrier"] = _write_fields(barrier, barrier.kind)
    pulse_slot = PULSE_FIELDS.get(cls)
    if pulse_slot is not None:
        pulse = getattr(scenario, pulse_slot)
        out["pulse"] = _write_fields(pulse, pulse.kind)
    return out


def _array(values: list[Any], indent: str = "") -> str:
    """A TOML array of floats (or of arrays of floats), compact but wrapped."""
    if values and isinstance(values[0], list):
        inner = [_array(v) for v in values]
    else:
        inner = [str(float(v)) for v in values]  # as tomli_w writes floats
    one_line = f"[{', '.join(inner)}]"
    if len(one_line) <= 80 and not (values and isinstance(values[0], list) and len(values) > 2):
        return one_line
    per_line = 1 if values and isinstance(values[0], list) else 8
    rows = [", ".join(inner[i : i + per_line]) for i in range(0, len(inner), per_line)]
    return "[\n" + "".join(f"    {r},\n" for r in rows) + "]"


def _chunk(header: str, table: Mapping[str, Any]) -> str:
    lines = [header]
    for key, value in table.items():
        if isinstance(value, list):
            lines.append(f"{key} = {_array(value)}")
        else:
            lines.append(tomli_w.dumps({key: value}).rstrip("\n"))
    return "\n".join(lines) + "\n"


def dumps(scenario: Scenario) -> str:
    """TOML text of ``scenario`` in SI numbers (kg, m, s, N, ...); ``loads(dumps(s)) == s``.

    The layout is the scene-file layout ([scenario], [barrier], [[vehicle]],
    [vehicle.planar], [vehicle.planar.beam], [vehicle.planar.rear_beam],
    [vehicle.planar.side_beam], [vehicle.planar.outline], [vehicle.planar.wheel],
    [[vehicle.mass]], [[vehicle.element]], [pulse]); values are written with tomli_w
    (angles in rad).
    """
    d = to_dict(scenario)
    chunks = ["# mjcrash scene; numbers in SI units (kg, m, s, N, N/m, N s/m, rad)\n",
              _chunk("[scenario]", d["scenario"])]
    if "barrier" in d:
        chunks.append(_chunk("[barrier]", d["barrier"]))
    for v in d["vehicle"]:
        own = {k: x for k, x in v.items()
               if k not in VEHICLE_CHILDREN.values() and k != PLANAR}
        chunks.append(_chunk("[[vehicle]]", own))
        if PLANAR in v:
            subs = (BEAM, REAR_BEAM, SIDE_BEAM, OUTLINE, WHEEL)
            planar = {k: x for k, x in v[PLANAR].items() if k not in subs}
            chunks.append(_chunk(f"[vehicle.{PLANAR}]", planar))
            for sub in subs:
                if sub in v[PLANAR]:
                    chunks.append(_chunk(f"[vehicle.{PLANAR}.{sub}]", v[PLANAR][sub]))
        chunks.extend(_chunk("[[vehicle.mass]]", m) for m in v["mass"])
        chunks.extend(_chunk("[[vehicle.element]]", e) for e in v.get("element", []))
    if "pulse" in d:
        chunks.append(_chunk("[pulse]", d["pulse"]))
    return "\n".join(chunks)


def dump(scenario: Scenario, path: str | os.PathLike[str]) -> None:
    """Write ``scenario`` as a TOML scene file (UTF-8), atomically: a temporary file
    beside it, renamed into place once complete (:mod:`mjcrash.io.atomic`)."""
    write_text(path, dumps(scenario))
