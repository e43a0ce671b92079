"""What a sweep varies: parameters, how they apply to a scene, and the design of cases.

A :class:`Parameter` names a field of the scene (see :func:`apply`) and gives values: a
grid or a list (the cases are the Cartesian product), or a range to sample (random or
Latin hypercube). A :class:`Design` is the parameters plus the sampling; its
:meth:`Design.cases` are the cases, and its :meth:`Design.to_dict` is what the sweep
folder stores so that a ``--resume`` with another design is refused.
"""

from __future__ import annotations

import copy
import difflib
import itertools
import json
import math
import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any, Literal

import numpy as np

from .. import units
from ..io import scenefile
from ..model import BARRIER_TYPES, ELEMENT_TYPES, PULSE_TYPES, Mass, Scenario

#: units of bare numbers in --vary texts, by dimension (the units of the field)
CLI_UNITS: Mapping[str, str] = {
    "velocity": "km/h", "mass": "kg", "length": "mm", "time": "ms", "force": "kN",
    "stiffness": "kN/m", "damping": "kN*s/m", "acceleration": "g", "frequency": "Hz",
    "energy": "kJ", "dimensionless": "", "jerk": "g/ms", "angle": "deg",
}
Sampling = Literal["grid", "random", "lhs"]
SAMPLINGS: tuple[str, ...] = ("grid", "random", "lhs")


@dataclass(frozen=True)
class Parameter:
    """One swept scene field.

    name: what to vary (see :func:`apply`): ``speed``, ``cabin.mass``,
        ``front_rails.scale``, ``belt.load_limit``, ``car.engine.mass``, ``pulse.e``...
    values: the values (SI) of a grid or list, or None for a sampled range.
    low, high: the range (SI) sampled by random / Latin-hypercube designs.
    """

    name: str
    values: tuple[float, ...] | None = None
    low: float | None = None
    high: float | None = None

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not self.name:
            raise ValueError(f"Parameter.name = {self.name!r}: must be a non-empty string")
        if self.values is not None:
            vals = tuple(float(v) for v in self.values)
            if not vals or not all(math.isfinite(v) for v in vals):
                raise ValueError(f"Parameter({self.name!r}).values = {self.values!r}: "
                                 "must be one or more finite numbers")
            object.__setattr__(self, "values", vals)
        elif self.low is None or self.high is None:
            raise ValueError(f"Parameter({self.name!r}): give values, or low and high")
        elif not (math.isfinite(self.low) and math.isfinite(self.high) and self.low < self.high):
            raise ValueError(f"Parameter({self.name!r}).low, high = {self.low!r}, {self.high!r}:"
                             " must be finite with low < high")

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form (SI): ``{"name", "values"}`` or ``{"name", "low", "high"}``."""
        if self.values is not None:
            return {"name": self.name, "values": list(self.values)}
        return {"name": self.name, "low": self.low, "high": self.high}

    @classmethod
    def from_dict(cls, d: Mapping[str, Any]) -> Parameter:
        values = d.get("values")
        return cls(str(d["name"]), values=None if values is None else tuple(values),
                   low=d.get("low"), high=d.get("high"))

    def describe(self, dimension: str | None = None) -> str:
        """A short text of the values, for messages: in the display unit of
        ``dimension`` (the field's, :func:`dimension_of`) where it has one, else SI."""
        quantity = dimension if dimension in units.DISPLAY else None
        unit = f" {units.display_unit(quantity)}".rstrip() if quantity else ""

        def show(v: float | None) -> str:
            return f"{units.to_display(v, quantity) if quantity else v:.6g}"

        if self.values is not None:
            vals = ", ".join(show(v) for v in self.values[:6])
            more = f", ... ({len(self.values)} values)" if len(self.values) > 6 else ""
            return f"{self.name} = {vals}{more}{unit}"
        return f"{self.name} in {show(self.low)}..{show(self.high)}{unit}"


_NUM = r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?"
_WITH_UNIT = re.compile(rf"^(.*{_NUM})\s*([A-Za-z%][^,:]*?)?\s*$")
_RANGE = re.compile(r"^\s*([^:]+):([^:]+):([^:]+)\s*$")
_SPAN = re.compile(r"^\s*(.+?)\.\.(.+?)\s*$")


def parse_vary(text: str, base: Scenario) -> Parameter:
    """A parameter from ``NAME=VALUES``: ``speed=40:64:4`` (start:stop:step, stop
    included), ``overlap=0.25,0.4,0.6,1.0`` (a list) or ``speed=40..64`` (a range to
    sample). Bare numbers are in the field's usual unit (:data:`CLI_UNITS`: km/h, kg,
    mm, ms, kN, ...); a unit after the numbers overrides it (``speed=10:20:5 m/s``);
    exponents are numbers, not units (``scale=1,1e3``)."""
    if "=" not in text:
        raise ValueError(f"--vary {text!r}: expected NAME=VALUES, e.g. speed=40:64:4")
    name, spec = (s.strip() for s in text.split("=", 1))
    dimension = dimension_of(base, name)
    unit = CLI_UNITS.get(dimension, "")
    m = _WITH_UNIT.match(spec)
    if m and m.group(2):
        spec, unit = m.group(1), m.group(2).strip()
    factor = 1.0 if not unit else units.unit_factor(unit, dimension, where=f"--vary {name}")

    def num(s: str) -> float:
        try:
            value = float(s)
        except ValueError:
            raise ValueError(f"--vary {text!r}: {s.strip()!r} is not a number") from None
        if not math.isfinite(value):
            raise ValueError(f"--vary {text!r}: {s.strip()!r} is not a finite number")
        return value

    if (r := _RANGE.match(spec)) is not None:
        start, stop, step = (num(r.group(i)) for i in (1, 2, 3))
        if step <= 0 or stop < start:
            raise ValueError(f"--vary {text!r}: start:stop:step needs step > 0, stop >= start")
        n = int(math.floor((stop - start) / step + 1e-9)) + 1
        if n > 1_000_000:
            raise ValueError(f"--vary {text!r}: {n} values; at most 1000000 per parameter")
        return Parameter(name, values=tuple((start + i * step) * factor for i in range(n)))
    if (r := _SPAN.match(spec)) is not None:
        return Parameter(name, low=num(r.group(1)) * factor, high=num(r.group(2)) * factor)
    return Parameter(name, values=tuple(num(s) * factor for s in spec.split(",") if s.strip()))


# --------------------------------------------------------------------------------------
# applying a parameter to a scene


def _vehicles(d: Mapping[str, Any]) -> list[dict[str, Any]]:
    return list(d.get("vehicle", []))


def _targets(d: dict[str, Any], name: str) -> list[tuple[dict[str, Any], str, str]]:
    """(table, key, what) triples that ``name`` refers to in a scene dict."""
    parts = name.split(".")
    scenario = d["scenario"]
    if len(parts) == 1:
        key = parts[0]
        if key == "speed" and "speed" not in scenario and "speed_a" in scenario:
            key = "speed_a"
        if key in ("type", "title"):
            raise ValueError(f"parameter {name!r}: scenario.{key} is not a number")
        cls = scenefile.ALL_SCENARIO_TYPES[scenario["type"]]
        if key in scenefile.FIELDS[cls]:
            return [(scenario, key, "scenario")]
        options = [k for k in scenefile.FIELDS[cls] if k not in ("title",)]
        raise ValueError(f"parameter {name!r}: no scenario field of that name"
                         f"{hint(key, options)}")
    if parts[0] == "pulse" and len(parts) == 2 and "pulse" in d:
        return [(d["pulse"], parts[1], "pulse")]
    if parts[0] == "barrier" and len(parts) == 2 and isinstance(d.get("barrier"), dict):
        table, key = d["barrier"], parts[1]
        fields = scenefile.FIELDS[BARRIER_TYPES[table["type"]]]
        numeric = [k for k, f in fields.items() if f.kind == "quantity"]
        if key not in numeric:
            raise ValueError(f"parameter {name!r}: no numeric field {key!r} of the "
                             f"{table['type']} barrier{hint(key, numeric)}")
        return [(table, key, "barrier")]
    vehicles = _vehicles(d)
    if len(parts) == 3:
        vehicles = [v for v in vehicles if v["name"] == parts[0]]
        if not vehicles:
            raise ValueError(f"parameter {name!r}: no vehicle {parts[0]!r}"
                             f"{hint(parts[0], [v['name'] for v in _vehicles(d)])}")
        parts = parts[1:]
    if len(parts) != 2:
        raise ValueError(f"parameter {name!r}: expected FIELD, OBJECT.FIELD or "
                         "VEHICLE.OBJECT.FIELD")
    obj, key = parts
    found: list[tuple[dict[str, Any], str, str]] = []
    for v in vehicles:
        for table in v.get("mass", []) + v.get("element", []):
            if table["name"] == obj:
                found.append((table, key, f"{v['name']}.{obj}"))
    if not found:
        names = sorted({t["name"] for v in vehicles
                        for t in v.get("mass", []) + v.get("element", [])})
        raise ValueError(f"parameter {name!r}: no mass or element {obj!r}{hint(obj, names)}")
    if len(found) > 1 and len({w for _, _, w in found}) > 1:
        raise ValueError(f"parameter {name!r}: {obj!r} is in several vehicles; write "
                         f"VEHICLE.{obj}.{key} ({', '.join(w for _, _, w in found)})")
    return found


def hint(word: str, options: Sequence[str]) -> str:
    """Text " (did you mean X?)" naming the closest of ``options``, else the list."""
    close = difflib.get_close_matches(word, list(options), n=1)
    return f" (did you mean {close[0]!r}?)" if close else f" (known: {', '.join(options)})"


def _class_of(table: Mapping[str, Any], what: str) -> type:
    if what == "scenario":
        return scenefile.ALL_SCENARIO_TYPES[table["type"]]
    if what == "pulse":
        return PULSE_TYPES[table["type"]]
    if what == "barrier":
        return BARRIER_TYPES[table["type"]]
    if "type" in table:
        return ELEMENT_TYPES[table["type"]]
    return Mass


def dimension_of(base: Scenario, name: str) -> str:
    """The physical dimension of parameter ``name`` in scene ``base`` (``"velocity"``,
    ``"mass"``, ...; ``"dimensionless"`` for ``ELEMENT.scale``)."""
    d = scenefile.to_dict(base)
    table, key, what = _targets(d, name)[0]
    if key == "scale":
        return "dimensionless"
    cls = _class_of(table, what)
    fields = scenefile.FIELDS[cls]
    if key not in fields or fields[key].kind != "quantity":
        numeric = [k for k, f in fields.items() if f.kind == "quantity"]
        scalable = ["scale"] if cls in ELEMENT_TYPES.values() else []
        raise ValueError(f"parameter {name!r}: {cls.__name__}.{key} is not a swept quantity"
                         f"{hint(key, numeric + scalable)}")
    return fields[key].dimension


_SCALED = ("k", "c", "k1", "k2", "unloading_stiffness", "load_limit", "loading_damping")


def apply(scene: Mapping[str, Any], values: Mapping[str, float]) -> dict[str, Any]:
    """A copy of scene dict ``scene`` (:func:`mjcrash.scenefile.to_dict`) with the
    parameters set. Names: a scenario field (``speed``: ``speed_a`` for two vehicles);
    ``OBJECT.FIELD`` for a mass or element field (``VEHICLE.OBJECT.FIELD`` when the name
    is in several vehicles); ``pulse.FIELD``; ``barrier.FIELD`` (a 3D barrier's numeric
    field: ``barrier.overlap``, ``barrier.offset``, ``barrier.angle``, ...);
    ``ELEMENT.scale`` multiplies an element's forces: a crush loading table's forces (and
    its unloading stiffness, keeping the permanent set), or a linear element's stiffnesses
    and dampings."""
    d = copy.deepcopy(dict(scene))
    for name, value in values.items():
        for table, key, _what in _targets(d, name):
            if key != "scale":
                table[key] = float(value)
                continue
            if value <= 0:
                raise ValueError(f"parameter {name!r} = {value!r}: a scale must be > 0")
            if "loading" in table:
                table["loading"] = [[dp, fp * value] for dp, fp in table["loading"]]
            for k in _SCALED:
                if k in table and table[k] is not None:
                    table[k] = table[k] * value
    return d


# --------------------------------------------------------------------------------------
# designs


def design(parameters: Sequence[Parameter], *, samples: int | None = None,
           sampling: Sampling = "grid", seed: int = 0) -> list[dict[str, float]]:
    """The cases: parameter name -> value (SI), in a fixed order.

    grid: the Cartesian product of every parameter's values. random / lhs: ``samples``
    cases, parameters with a range drawn uniformly (lhs: one per stratum of each
    range), parameters with values drawn from them (lhs: cycled through them).
    """
    return Design(tuple(parameters), sampling=sampling, samples=samples, seed=seed).cases()


@dataclass(frozen=True)
class Design:
    """The parameters of a sweep and how its cases are drawn (see :func:`design`)."""

    parameters: tuple[Parameter, ...]
    sampling: Sampling = "grid"
    samples: int | None = None
    seed: int = 0

    def __post_init__(self) -> None:
        object.__setattr__(self, "parameters", tuple(self.parameters))
        names = [p.name for p in self.parameters]
        if not names:
            raise ValueError("Design.parameters = (): give at least one parameter")
        if len(set(names)) != len(names):
            raise ValueError(f"Design.parameters {names}: each name at most once")
        if self.sampling not in SAMPLINGS:
            raise ValueError(f"Design.sampling = {self.sampling!r}: must be one of {SAMPLINGS}")
        if self.sampling == "grid":
            missing = [p.name for p in self.parameters if p.values is None]
            if missing:
                raise ValueError(f"parameters {missing}: a range needs sampling 'random' or "
                                 "'lhs' and a number of samples")
            n = math.prod(len(p.values or ()) for p in self.parameters)
            if n > 10_000_000:
                raise ValueError(f"Design: the grid has {n} cases; at most 10000000")
        elif (not isinstance(self.samples, int) or isinstance(self.samples, bool)
              or not 1 <= self.samples <= 10_000_000):
            raise ValueError(f"Design.samples = {self.samples!r}: sampling {self.sampling!r} "
                             "needs 1 <= samples <= 10000000")

    @property
    def names(self) -> tuple[str, ...]:
        return tuple(p.name for p in self.parameters)

    def cases(self) -> list[dict[str, float]]:
        """The cases, parameter name -> value (SI), in a fixed order."""
        names = self.names
        if self.sampling == "grid":
            values = [p.values or () for p in self.parameters]
            return [dict(zip(names, combo, strict=True))
                    for combo in itertools.product(*values)]
        n = int(self.samples or 0)
        rng = np.random.default_rng(self.seed)
        cols: dict[str, np.ndarray] = {}
        for p in self.parameters:
            if self.sampling == "lhs":  # one sample in each of n strata
                u = (rng.permutation(n) + rng.random(n)) / n
            else:
                u = rng.random(n)
            if p.values is None:
                assert p.low is not None and p.high is not None
                cols[p.name] = p.low + u * (p.high - p.low)
            else:
                idx = np.minimum((u * len(p.values)).astype(int), len(p.values) - 1)
                cols[p.name] = np.asarray(p.values)[idx]
        return [{k: float(cols[k][i]) for k in names} for i in range(n)]

    def to_dict(self) -> dict[str, Any]:
        return {"parameters": [p.to_dict() for p in self.parameters], "sampling": self.sampling,
                "samples": self.samples, "seed": self.seed}

    @classmethod
    def from_dict(cls, d: Mapping[str, Any]) -> Design:
        return cls(tuple(Parameter.from_dict(p) for p in d["parameters"]),
                   sampling=d.get("sampling", "grid"), samples=d.get("samples"),
                   seed=int(d.get("seed", 0)))

    def difference(self, other: Design, dimensions: Mapping[str, str] | None = None) -> str:
        """What differs from ``other`` (the stored design), as text; "" if nothing.
        dimensions: parameter name -> field dimension, to show values in display units."""
        mine, theirs = set(self.names), set(other.names)
        if mine != theirs:
            parts = []
            if theirs - mine:
                parts.append(f"the table varies {', '.join(sorted(theirs - mine))} and this "
                             "run does not")
            if mine - theirs:
                parts.append(f"this run varies {', '.join(sorted(mine - theirs))} and the "
                             "table does not")
            return "; ".join(parts)
        by_name = {p.name: p for p in other.parameters}
        for p in self.parameters:
            q = by_name[p.name]
            if p != q:
                dim = (dimensions or {}).get(p.name)
                return (f"parameter {p.name}: table {q.describe(dim)}, "
                        f"this run {p.describe(dim)}")
        for attr in ("sampling", "samples", "seed"):
            if getattr(self, attr) != getattr(other, attr):
                return f"{attr}: table {getattr(other, attr)!r}, this run {getattr(self, attr)!r}"
        return ""


def case_key(values: Mapping[str, float]) -> str:
    """A stable key of a case's parameter values (for resume)."""
    return json.dumps({k: repr(float(v)) for k, v in sorted(values.items())})


def case_params(values: Mapping[str, float]) -> dict[str, Any]:
    """The ``case`` and ``param.NAME`` columns of a case's row."""
    return {"case": case_key(values), **{f"param.{k}": float(v) for k, v in values.items()}}


__all__ = ["CLI_UNITS", "Design", "Parameter", "apply", "case_key", "case_params", "design",
           "dimension_of", "hint", "parse_vary"]
