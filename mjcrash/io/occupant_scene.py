"""An OccupantSled as plain data (dicts, lists, str, bool, SI floats) and back.

``occupant_sled_from_dict(occupant_sled_to_dict(s)) == s``, also through JSON (floats
keep their shortest round-trip repr). Every dataclass is written as a dict with its
fields and a ``"type"`` key (the class name); only the occupant, restraint and pulse
classes below are read back, and every field is validated again by its class.
"""

from __future__ import annotations

import dataclasses
from typing import Any

from ..model import HalfSinePulse, SinePulse, TablePulse, TeswPulse
from ..model.occupant import Chest, Joint, Occupant, Posture, Segment, Site, Sphere
from ..model.occupant_door import Door, DoorContact
from ..model.occupant_sled import OccupantSled
from ..model.restraint import (
    BeltPoint,
    ForceDeflection,
    Interior,
    LoadLimiter,
    Pretensioner,
    Retractor,
    SeatBelt,
    Surface,
)

CLASSES: dict[str, type] = {c.__name__: c for c in (
    OccupantSled, Occupant, Segment, Joint, Site, Sphere, Chest, Posture, Interior, Surface,
    ForceDeflection, SeatBelt, BeltPoint, Retractor, Pretensioner, LoadLimiter, TeswPulse,
    HalfSinePulse, SinePulse, TablePulse, Door, DoorContact)}
FORMAT = "mjcrash-occupant-sled-1"


def _encode(value: Any) -> Any:
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        out: dict[str, Any] = {"type": type(value).__name__}
        for f in dataclasses.fields(value):
            out[f.name] = _encode(getattr(value, f.name))
        return out
    if isinstance(value, (tuple, list)):
        return [_encode(v) for v in value]
    if isinstance(value, (bool, str)) or value is None:
        return value
    if isinstance(value, (int, float)):
        return float(value)
    raise ValueError(f"occupant_sled_to_dict: cannot write {value!r}")


def _decode(value: Any, where: str) -> Any:
    if isinstance(value, dict):
        name = value.get("type")
        cls = CLASSES.get(name)  # type: ignore[arg-type]
        if cls is None:
            raise ValueError(f"{where}: unknown type {name!r} (known: {sorted(CLASSES)})")
        known = {f.name for f in dataclasses.fields(cls) if f.init}
        extra = set(value) - known - {"type"}
        if extra:
            raise ValueError(f"{where}: {name} has no fields {sorted(extra)}")
        kwargs = {k: _decode(v, f"{where}.{k}") for k, v in value.items() if k != "type"}
        return cls(**kwargs)
    if isinstance(value, list):
        return tuple(_decode(v, f"{where}[{i}]") for i, v in enumerate(value))
    return value


def occupant_sled_to_dict(scenario: OccupantSled) -> dict[str, Any]:
    """The scenario as plain data (see the module docstring)."""
    if not isinstance(scenario, OccupantSled):
        raise TypeError(f"occupant_sled_to_dict: needs an OccupantSled, got "
                         f"{type(scenario).__name__}")
    return {"format": FORMAT, "scenario": _encode(scenario)}


def occupant_sled_from_dict(data: dict[str, Any]) -> OccupantSled:
    """The scenario written by :func:`occupant_sled_to_dict`."""
    if not isinstance(data, dict) or data.get("format") != FORMAT:
        raise ValueError(f"occupant_sled_from_dict: not an occupant sled (format = "
                         f"{data.get('format') if isinstance(data, dict) else data!r}, "
                         f"expected {FORMAT!r})")
    sc = _decode(data["scenario"], "scenario")
    if not isinstance(sc, OccupantSled):
        raise TypeError(f"scenario: type {type(sc).__name__}, expected OccupantSled")
    return sc


__all__ = ["occupant_sled_from_dict", "occupant_sled_to_dict"]
