"""The struck side's door as an intruding surface of the occupant sled (frozen, SI).

A :class:`Door` is a plane beside the occupant, parallel to the vehicle's x-z plane, on
its ``side`` (``"left"``: +y, a left-hand-drive driver's near side; ``"right"``: -y).
Its inner face starts ``clearance`` (m) outboard of the nearest of its contact spheres
in the seated posture and moves inward, relative to the cabin, by the prescribed
``intrusion`` history (m, at ``time``, s): the struck side's crush at the occupant's
station (:func:`mjcrash.occupant_ride.door_from_run` reads it from a 3D run). The
occupant's :class:`DoorContact` spheres (pelvis, thorax, shoulder, optionally head)
press on it through the force-deflection ``law`` of the door trim; no friction.

The engine (:mod:`mjcrash.engine.occupant_door`) makes it a massive body
(``mass``, kg) on a lateral slide, driven by the sled's pulse machinery: a table pulse
of its acceleration at the engine's steps (the history's second difference) times its
mass, plus a pulse that cancels the inertial field on it; its position then follows
the history (linearly interpolated) at every step, to within the occupant's reaction
on that mass (about m F / M).

Defaults and their sources (stated values, not one car's measurements):

* :data:`DOOR_CLEARANCE` = 0.10 m, the gap from the nearest sphere (the shoulder) to
  the trim: SAE J1100 interior widths of a mid-size sedan (shoulder room W3 about
  1.45 m, hip room W5 about 1.40 m, front seat centreline W20 about 0.37 m from the car's
  centreline) leave about 0.14 m between a Hybrid III 50th's shoulder (429 mm breadth)
  or hips (373 mm) and the trim; less about 40 mm for the armrest.
* :data:`DOOR_TRIM`, per contact sphere: a foam-backed trim panel that crushes at about
  2-4 kN over its first 40 mm (a 0.1 MPa-class polyethylene or PU foam on about
  0.02-0.03 m^2 of pelvis or thorax contact) and then bottoms on the door's inner steel
  panel (10 kN more over 20 mm). The thicknesses follow the padding Pipkorn tested in
  BIOSID sled runs (50 mm polyethylene at the thorax, 75 mm at the pelvis; "A
  mathematical model of the BIOSID dummy", Chalmers) and the trim-padding studies of
  King, Huang and Cavanaugh ("Protection of occupants against side impact", ESV 1993,
  pp. 516-523) and Segal (NHTSA DOT HS-806 669, 1983): stiffer padding raised the
  thorax force. The curve itself is a stated estimate; give a measured one as ``law``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Literal

import numpy as np

from .occupant import CLAVICLE_HEIGHT_50TH, Occupant, segment_frames
from .occupant_checks import Vec3, fail, name, number, vec
from .restraint import ForceDeflection

__all__ = ["DOOR_CLEARANCE", "DOOR_MASS", "DOOR_SIDES", "DOOR_TRIM", "Door", "DoorContact",
           "contact_positions", "door_contact_scale", "door_plane",
           "hybrid_iii_door_contacts"]

#: m, default gap from the nearest door contact sphere to the door's inner face
DOOR_CLEARANCE = 0.10
#: kg, the door panel's mass: the occupant's push on it (an impulse of about 600 N s:
#: 78 kg brought to 8 m/s) slows it by 0.6 mm/s, 0.06 mm off its history in 100 ms
DOOR_MASS = 1.0e6
#: the sides a door may be on (occupant frame: left +y, right -y)
DOOR_SIDES = ("left", "right")
#: door trim padding per contact sphere (see the module docstring for the source)
DOOR_TRIM = ForceDeflection(loading=((0.0, 0.0), (0.005, 1500.0), (0.02, 2500.0),
                                     (0.04, 4000.0), (0.06, 14000.0)),
                            unloading_stiffness=4.0e5, unloading_exponent=2.0, damping=200.0)


@dataclass(frozen=True, kw_only=True)
class DoorContact:
    """A contact sphere of the occupant against the door: ``name`` (its channels'
    key), the ``segment`` it is fixed to, centre ``pos`` (m, segment frame) and
    ``radius`` (m)."""

    name: str
    segment: str
    pos: Vec3
    radius: float

    def __post_init__(self) -> None:
        o = f"DoorContact {self.name!r}"
        name(o, "name", self.name)
        name(o, "segment", self.segment)
        object.__setattr__(self, "pos", vec(o, "pos", self.pos))
        object.__setattr__(self, "radius", number(o, "radius", self.radius, positive=True))


def _contacts_default() -> tuple[DoorContact, ...]:
    return hybrid_iii_door_contacts("left")


@dataclass(frozen=True, kw_only=True)
class Door:
    """The struck side's door beside the occupant (see the module docstring).

    side: ``"left"`` or ``"right"`` (occupant frame). time: s, increasing from 0;
    intrusion: m, the door's inward displacement relative to the cabin at those times
    (starting at 0; the door starts at rest). clearance: m (>= 0), gap from the nearest
    contact sphere to the door's inner face in the posture. law: the trim's
    force-deflection per contact. contacts: the occupant's spheres it touches (their
    y must lie on ``side``). mass: kg, the driven panel's (see :data:`DOOR_MASS`).
    station: m, the vehicle-frame x (J211, from the centre of mass) of the occupant the
    history was read at, and cells: the outline cells it averages (for the record).
    """

    side: Literal["left", "right"]
    time: tuple[float, ...]
    intrusion: tuple[float, ...]
    clearance: float = DOOR_CLEARANCE
    law: ForceDeflection = DOOR_TRIM
    contacts: tuple[DoorContact, ...] = field(default_factory=_contacts_default)
    mass: float = DOOR_MASS
    station: float | None = None
    cells: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        o = "Door"
        if self.side not in DOOR_SIDES:
            fail(o, "side", self.side, f"must be one of {DOOR_SIDES}")
        t = tuple(number(o, "time", v) for v in self.time)
        u = tuple(number(o, "intrusion", v) for v in self.intrusion)
        if len(t) < 3 or len(t) != len(u):
            fail(o, "time", len(t), f"needs >= 3 points and as many as intrusion ({len(u)})")
        if t[0] != 0.0:
            fail(o, "time[0]", t[0], "must be 0 (the door moves from the run's start)")
        for i in range(1, len(t)):
            if not t[i] > t[i - 1]:
                fail(o, f"time[{i}]", t[i], "must increase")
        if u[0] != 0.0:
            fail(o, "intrusion[0]", u[0], "must be 0 (the intrusion is counted from the "
                 "door's position in the posture)")
        object.__setattr__(self, "time", t)
        object.__setattr__(self, "intrusion", u)
        object.__setattr__(self, "clearance", number(o, "clearance", self.clearance,
                                                     nonnegative=True))
        if not isinstance(self.law, ForceDeflection):
            fail(o, "law", self.law, "must be a ForceDeflection")
        contacts = tuple(self.contacts)
        if not contacts:
            fail(o, "contacts", contacts, "needs at least one DoorContact")
        seen: set[str] = set()
        sign = 1.0 if self.side == "left" else -1.0
        for i, c in enumerate(contacts):
            if not isinstance(c, DoorContact):
                fail(o, f"contacts[{i}]", c, "must be a DoorContact")
            if c.name in seen:
                fail(o, f"contacts[{i}].name", c.name, "is used twice")
            if sign * c.pos[1] <= 0.0:
                fail(o, f"contacts[{i}].pos", c.pos, f"must lie on the door's side "
                     f"({self.side}: y {'>' if sign > 0 else '<'} 0)")
            seen.add(c.name)
        object.__setattr__(self, "contacts", contacts)
        object.__setattr__(self, "mass", number(o, "mass", self.mass, positive=True))
        if self.station is not None:
            object.__setattr__(self, "station", number(o, "station", self.station))
        object.__setattr__(self, "cells", tuple(self.cells))

    @property
    def normal(self) -> Vec3:
        """The door face's unit normal toward the occupant (its direction of travel)."""
        return (0.0, -1.0 if self.side == "left" else 1.0, 0.0)

    @property
    def peak_intrusion(self) -> float:
        """m, the largest intrusion of the history."""
        return max(self.intrusion)


def hybrid_iii_door_contacts(side: str, *, head: bool = False,
                             scale: float = 1.0) -> tuple[DoorContact, ...]:
    """The door contacts of the Hybrid III 50th (:func:`mjcrash.model.occupant
    .hybrid_iii_50th`) on ``side``: pelvis (hip breadth 373 mm: its outer face 0.1865
    m from the midline, at the hip joints' height), thorax (the ribcage at the chest
    accelerometer's height, about 340 mm broad), shoulder (breadth 429 mm, at the
    shoulder joint) and with ``head`` the head (breadth 155 mm; off by default: above
    the belt line the head meets the window, pillar or a curtain airbag, not the door
    trim). The upper arm, which a real door meets first at the shoulder, is not a
    contact: the arm is posed forward toward the wheel. ``scale``: every position and
    radius times it, for a Hybrid III of another size (:func:`door_contact_scale`)."""
    if side not in DOOR_SIDES:
        raise ValueError(f"side = {side!r}: must be one of {DOOR_SIDES}")
    if not (isinstance(scale, (int, float)) and math.isfinite(scale) and scale > 0):
        raise ValueError(f"scale = {scale!r}: must be a finite number > 0")
    s = 1.0 if side == "left" else -1.0
    k = float(scale)

    def at(x: float, y: float, z: float) -> tuple[float, float, float]:
        return (k * x, k * s * y, k * z)

    out = [DoorContact(name="pelvis", segment="pelvis", pos=at(-0.02, 0.1215, 0.02),
                       radius=0.065 * k),
           DoorContact(name="thorax", segment="torso", pos=at(0.0, 0.10, 0.12),
                       radius=0.07 * k),
           DoorContact(name="shoulder", segment="torso", pos=at(0.0, 0.165, 0.24),
                       radius=0.05 * k)]
    if head:
        out.append(DoorContact(name="head", segment="head", pos=at(0.02, 0.0275, 0.05),
                               radius=0.05 * k))
    return tuple(out)




def door_contact_scale(occupant: Occupant) -> float:
    """The length scale of a Hybrid III ``occupant`` against the 50th male: its
    clavicle's height on the torso over the 50th's (1 for the 50th, the sitting-height
    ratio for the 5th female, :func:`mjcrash.model.occupant.hybrid_iii_5th`)."""
    sites = {s.name: s.pos for s in occupant.segment("torso").sites}
    if "clavicle_l" not in sites:
        raise ValueError(f"occupant {occupant.name!r}: no torso site 'clavicle_l' to scale "
                         "the Hybrid III door contacts by; give the contacts")
    return float(sites["clavicle_l"][2]) / CLAVICLE_HEIGHT_50TH


def contact_positions(occupant: Occupant, door: Door) -> dict[str, np.ndarray]:
    """Vehicle-frame centre (m, [3]) of every door contact sphere in the posture."""
    frames = segment_frames(occupant)
    out = {}
    for c in door.contacts:
        r, p = frames[c.segment]
        out[c.name] = p + r @ np.array(c.pos)
    return out


def door_plane(occupant: Occupant, door: Door) -> float:
    """The y (m, vehicle frame) of the door's inner face in the posture: ``clearance``
    outboard of the nearest contact sphere."""
    pos = contact_positions(occupant, door)
    s = 1.0 if door.side == "left" else -1.0
    outer = max(s * pos[c.name][1] + c.radius for c in door.contacts)
    return s * (outer + door.clearance)
