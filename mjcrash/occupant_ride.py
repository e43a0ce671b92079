"""The multibody occupant riding on a vehicle run's cabin (one-way coupling).

:func:`cabin_pulse` reads a vehicle run's :class:`~mjcrash.result.Result` and gives the
sled pulse of one vehicle's cabin (its reference mass in 1-D, its rigid body in 3D);
:func:`occupant_in_vehicle` turns it into an
:class:`~mjcrash.model.occupant_sled.OccupantSled` with the driver's or the passenger's
interior, ready for :func:`mjcrash.engine.simulate`.

**One-way coupling.** The occupant rides on the cabin's recorded motion; its reaction
(belt, airbag and knee loads) does not feed back into the vehicle. This is the standard
practice of sled-based restraint simulation and holds while the occupant is a small
fraction of the vehicle's mass (a 78 kg dummy in a 1500 kg car: about 5 %, and the
restraint loads come late, after most of the structure's crush).

**Channels read.** 1-D: ``<veh>/<mass>/a`` (m/s^2, forward positive, a deceleration
negative) and ``/v`` of the reference mass. 3D: ``<veh>/body/a_x``, ``/a_y`` (m/s^2,
the body's centre-of-mass acceleration in its own SAE J211 axes: x forward, y right),
``/delta_v_x``, ``/delta_v_y``, ``/v_x``, ``/v_y`` and ``/yaw``
(:mod:`mjcrash.engine.reduce_planar`). The occupant's vehicle frame has y to the left,
so J211 y changes sign.

**The one direction of a sled (3D).** A sled pulse acts along one fixed direction. The
cabin's acceleration is a vector in the vehicle frame (x, y), so the load direction is
taken opposite the cabin's delta-V at the end of the run (the inertial load on the
occupant points away from the principal direction of force, PDOF: (1, 0, 0) in a
frontal impact, where delta-V points backward) and the pulse is the acceleration's
projection on it. Neglected: the component perpendicular to that direction (reported as
``perpendicular_ratio``: the largest perpendicular delta-V over the run, which the
choice of direction makes zero at the end, over the total delta-V), the cabin's yaw
(rotation of the axes, centripetal and yaw-acceleration terms at the seat's offset from
the centre of mass; ``yaw`` reports the body's yaw at the end) and the vehicle's pitch
and heave (not modelled in 3D runs either).

**Side and rear impacts.** The interiors are frontal: a seat, belts, knee bolster and
airbag, with no side airbag or head restraint, and the Hybrid III is a frontal dummy.
A lateral load direction (|y| > |x|) is refused unless ``allow_lateral=True``; a
rear-loaded occupant (load toward the seat back) runs with a note that no head restraint
is modelled.

**The struck side's door** (:func:`door_from_run`, on by default in
:func:`occupant_in_vehicle`). In a 3D run whose near side (the driver's left, the
passenger's right) crushes at the occupant's station, a
:class:`~mjcrash.model.occupant_door.Door` beside the occupant moves inward with that
side's crush (the outline cells' ``<veh>/<side><j>/crush``, relative to the body) and
the occupant's pelvis, thorax and shoulder meet it through the door trim's law. The
station is the seat's: the vehicle mass named ``occupant`` (its fore-aft position in
the vehicle frame, taken as the H-point's), or ``station``; the history is the
overlap-weighted mean crush of the side's cells over the fore-aft span of the door
contacts (pelvis to shoulder, about 0.3 m). The planar model has no height, so the
pelvis, thorax and shoulder all see that one history: a real door intrudes most at the
sill and armrest, less at the window line. A side that crushes less than
:data:`DOOR_THRESHOLD` there (frontal impacts, the far side, 1-D runs) gives no door:
the occupant's run is then exactly the one without.
"""

from __future__ import annotations

import logging
import math
from dataclasses import dataclass, field

import numpy as np

from .model import (
    BarrierImpact,
    BarrierImpact3D,
    Scenario,
    TablePulse,
    VehicleImpact,
    VehicleImpact3D,
)
from .model.occupant import Occupant, hybrid_iii_50th
from .model.occupant_door import (
    DOOR_CLEARANCE,
    DOOR_SIDES,
    DOOR_TRIM,
    Door,
    contact_positions,
    door_contact_scale,
    hybrid_iii_door_contacts,
)
from .model.occupant_sled import INTERIORS, OccupantSled
from .model.restraint import ForceDeflection, Interior
from .result import Result

__all__ = ["CabinPulse", "DOOR_THRESHOLD", "SEAT_SIDES", "VEHICLE_RUNS", "cabin_pulse",
           "door_from_run", "is_vehicle_run", "occupant_in_vehicle"]

log = logging.getLogger(__name__)

#: the scenarios with a cabin an occupant can ride on
VEHICLE_RUNS = (BarrierImpact, VehicleImpact, BarrierImpact3D, VehicleImpact3D)
#: the largest |y| / |x| of the load direction run without ``allow_lateral``
LATERAL_LIMIT = 1.0
#: m, the least peak intrusion at the occupant's station that puts a door beside it:
#: below it the crush is the far side's cells lagging the struck body (their own light
#: masses: 0.8 mm on the right side in side_pole_32kph, 5 mm when its struck side still
#: bottomed out on the cells' hard stops), not an intrusion
DOOR_THRESHOLD = 0.01
#: the near (outboard) side of each preset seat (left-hand drive)
SEAT_SIDES = {"driver": "left", "passenger": "right"}
#: the vehicle mass whose station is the seat's
SEAT_MASS = "occupant"


@dataclass(frozen=True, kw_only=True)
class CabinPulse:
    """The sled pulse of one vehicle's cabin, read from a vehicle run.

    vehicle, mass: the vehicle and the mass (1-D: its reference mass; 3D: its rigid
    body's mass) whose motion is read. pulse: the cabin's deceleration along
    ``load_direction`` (m/s^2, positive while it slows; TablePulse at the run's sample
    times). load_direction: unit (x, y, z) in the vehicle frame (x forward, y left, z
    up): the direction of the inertial load on the occupant, opposite the delta-V.
    speed: m/s, the cabin's initial velocity along ``load_direction`` (0 when it moves
    the other way). delta_v: (x, y) m/s, the cabin's delta-V at the end of the run,
    vehicle frame. perpendicular_ratio: largest |delta-V perpendicular to the load
    direction| over the run / |delta_v| (0 in 1-D): the neglected part. yaw: rad, the
    body's yaw at the end (0 in 1-D), neglected. notes: what the sled does not model.
    """

    vehicle: str
    mass: str
    pulse: TablePulse
    load_direction: tuple[float, float, float]
    speed: float
    delta_v: tuple[float, float]
    perpendicular_ratio: float = 0.0
    yaw: float = 0.0
    notes: tuple[str, ...] = field(default=())

    @property
    def lateral(self) -> bool:
        """True when the load direction is more lateral than longitudinal."""
        x, y, _ = self.load_direction
        return abs(y) > LATERAL_LIMIT * abs(x)


def _vehicle_names(sc: Scenario) -> list[str]:
    three = getattr(sc, "vehicles3d", None)
    if three:
        return [v.name for v in three]
    return [v.name for v in sc.vehicles]


def _reference_mass(sc: Scenario, name: str) -> str:
    for v in getattr(sc, "vehicles3d", ()) or ():
        if v.name == name:
            return v.body_mass
    for v in sc.vehicles:
        if v.name == name:
            return v.reference
    raise KeyError(name)


def cabin_pulse(result: Result, *, vehicle: str | None = None) -> CabinPulse:
    """The sled pulse of ``vehicle``'s cabin in ``result`` (None: the scenario's first
    vehicle, vehicle a of a vehicle-to-vehicle run). See the module docstring for the
    channels read and what is neglected.

    Raises ValueError for a run that is not a vehicle run (a sled or occupant sled: give
    its pulse to OccupantSled(pulse=...) directly), a vehicle the run does not hold, or a
    cabin with no delta-V.
    """
    sc = result.scenario
    if not is_vehicle_run(sc):
        raise ValueError(f"result of a {sc.kind!r} scene: the occupant rides on a vehicle "
                         "run's cabin (a barrier or vehicle-to-vehicle impact, 1-D or 3D); a "
                         "sled's pulse goes to OccupantSled(pulse=...) directly")
    names = _vehicle_names(sc)
    name = names[0] if vehicle is None else vehicle
    if name not in names:
        raise ValueError(f"vehicle = {name!r}: the run holds no such vehicle (have {names})")
    mass = _reference_mass(sc, name)
    t = np.asarray(result.time, dtype=float)
    three_d = f"{name}/body/a_x" in result.channels
    if three_d:
        # J211 (y right) -> vehicle frame (y left)
        a = np.stack([result[f"{name}/body/a_x"], -result[f"{name}/body/a_y"]], axis=1)
        dv_t = np.stack([result[f"{name}/body/delta_v_x"],
                         -result[f"{name}/body/delta_v_y"]], axis=1)
        v0 = np.array([result[f"{name}/body/v_x"][0], -result[f"{name}/body/v_y"][0]])
        yaw = float(result[f"{name}/body/yaw"][-1])
    else:
        ax = np.asarray(result[f"{name}/{mass}/a"], dtype=float)
        a = np.stack([ax, np.zeros_like(ax)], axis=1)
        dv = np.concatenate([[0.0], np.cumsum(0.5 * (ax[1:] + ax[:-1]) * np.diff(t))])
        dv_t = np.stack([dv, np.zeros_like(dv)], axis=1)
        v0 = np.array([float(result[f"{name}/{mass}/v"][0]), 0.0])
        yaw = 0.0
    dv_end = dv_t[-1]
    total = float(np.hypot(*dv_end))
    if not total > 0.0:
        raise ValueError(f"vehicle {name!r}: its cabin ({mass}) has no delta-V in this run; "
                         "there is no pulse to ride on")
    d = -dv_end / total
    perp = np.array([-d[1], d[0]])
    ratio = float(np.max(np.abs(dv_t @ perp))) / total if three_d else 0.0
    pulse = TablePulse(time=tuple(t), accel=tuple(-(a @ d)))
    speed = max(float(v0 @ d), 0.0)
    direction = (float(d[0]) + 0.0, float(d[1]) + 0.0, 0.0)  # no -0.0
    notes = []
    if abs(direction[1]) > LATERAL_LIMIT * abs(direction[0]):
        notes.append(
            f"lateral load (direction {direction[0]:.3f}, {direction[1]:.3f}): the struck "
            "side's intrusion is modelled only as a door panel beside a near-side occupant "
            "(no side airbag), and the frontal interior and the Hybrid III are not made "
            "for it")
    if direction[0] < -abs(direction[1]):
        notes.append("rear-loaded occupant (toward the seat back): no head restraint is "
                     "modelled")
    if v0 @ d < 0.0:
        notes.append(f"the cabin starts moving against the load direction "
                     f"({float(v0 @ d):.3g} m/s); the sled's speed is set to 0 (it affects "
                     "only the ground-frame velocities)")
    if ratio > 0.0:
        notes.append(f"one load direction: the perpendicular delta-V (at most "
                     f"{100 * ratio:.1f} % of the total) and the yaw "
                     f"({math.degrees(yaw):.1f} deg) are neglected")
    log.info("cabin pulse of %s/%s: delta-V %.3g m/s along (%.3f, %.3f), perpendicular "
             "%.3g, yaw %.3g rad", name, mass, total, d[0], d[1], ratio, yaw)
    return CabinPulse(vehicle=name, mass=mass, pulse=pulse, load_direction=direction,
                      speed=speed, delta_v=(float(dv_end[0]), float(dv_end[1])),
                      perpendicular_ratio=ratio, yaw=yaw, notes=tuple(notes))


def _vehicle3d(sc: Scenario, name: str):
    for v in getattr(sc, "vehicles3d", ()) or ():
        if v.name == name:
            return v
    return None


def door_from_run(result: Result, *, side: str, vehicle: str | None = None,
                  occupant: Occupant | None = None, clearance: float = DOOR_CLEARANCE,
                  law: ForceDeflection = DOOR_TRIM, station: float | None = None,
                  head: bool = False, threshold: float = DOOR_THRESHOLD) -> Door | None:
    """The door on ``side`` ("left" or "right") of ``vehicle``'s occupant in the 3D run
    ``result`` (None: the first vehicle), driven by that side's crush at the occupant's
    station (see the module docstring); None where the side's peak intrusion there is
    below ``threshold`` (m), and for a 1-D run.

    occupant: whose posture places the contacts (default Hybrid III 50th, contacts
    :func:`~mjcrash.model.occupant_door.hybrid_iii_door_contacts` with ``head``).
    clearance: m (>= 0), nearest contact to the door's face. law: the trim's. station: m,
    the H-point's fore-aft position in the vehicle frame (J211 x from the centre of
    mass); None: the station of the vehicle's mass named ``occupant``. Raises ValueError
    naming the field, its value and the rule.
    """
    if side not in DOOR_SIDES:
        raise ValueError(f"door side = {side!r}: must be one of {DOOR_SIDES}")
    if isinstance(clearance, bool) or not isinstance(clearance, (int, float)) or not (
            math.isfinite(clearance) and clearance >= 0.0):
        raise ValueError(f"door clearance = {clearance!r}: must be a finite length >= 0 (m), "
                         "the gap from the nearest contact sphere to the door's face")
    if not (isinstance(threshold, (int, float)) and threshold > 0.0):
        raise ValueError(f"door threshold = {threshold!r}: must be > 0 (m)")
    sc = result.scenario
    names = _vehicle_names(sc)
    name = names[0] if vehicle is None else vehicle
    if name not in names:
        raise ValueError(f"vehicle = {name!r}: the run holds no such vehicle (have {names})")
    v3 = _vehicle3d(sc, name)
    if v3 is None:  # a 1-D run: no side structure
        return None
    if station is None:
        if SEAT_MASS not in [m.name for m in v3.v.masses]:
            raise ValueError(f"station = None: vehicle {name!r} has no mass named "
                             f"{SEAT_MASS!r} to place the seat; give the H-point's station "
                             "(m, forward of the centre of mass)")
        station = v3.station(SEAT_MASS)
    elif not (isinstance(station, (int, float)) and math.isfinite(station)):
        raise ValueError(f"station = {station!r}: must be a finite length (m)")
    occ = occupant if occupant is not None else hybrid_iii_50th()
    contacts = hybrid_iii_door_contacts(side, head=head, scale=door_contact_scale(occ))
    probe = Door(side=side, time=(0.0, 1.0, 2.0), intrusion=(0.0, 0.0, 0.0),
                 clearance=clearance, law=law, contacts=contacts)
    h_x = float(occ.posture.h_point[0])
    pos = contact_positions(occ, probe)
    lo = station + min(float(pos[c.name][0]) - c.radius for c in contacts) - h_x
    hi = station + max(float(pos[c.name][0]) + c.radius for c in contacts) - h_x
    weights, crush, cells = [], [], []
    for cell in v3.cells:
        if cell.row != side:
            continue
        w = min(hi, cell.station + 0.5 * cell.width) - max(lo, cell.station - 0.5 * cell.width)
        key = f"{name}/{cell.name}/crush"
        if w > 0.0 and key in result.channels:
            weights.append(w)
            crush.append(np.asarray(result[key], dtype=float))
            cells.append(cell.name)
    if not cells:
        raise ValueError(f"station = {station:.4g} m: no {side} cell of vehicle {name!r} "
                         f"spans the occupant ({lo:.3g} to {hi:.3g} m)")
    u = np.average(np.stack(crush), axis=0, weights=weights)
    u = u - u[0]
    if not float(u.max()) >= threshold:
        log.info("no door: %s side of %s intrudes at most %.3g m at station %.3g m",
                 side, name, float(u.max()), station)
        return None
    t = np.asarray(result.time, dtype=float)
    return Door(side=side, time=tuple(t - t[0]), intrusion=tuple(float(x) for x in u),
                clearance=clearance, law=law, contacts=contacts, station=float(station),
                cells=tuple(cells))


def occupant_in_vehicle(result: Result, *, vehicle: str | None = None,
                        interior: str | Interior = "driver", occupant: Occupant | None = None,
                        duration: float | None = None,
                        allow_lateral: bool = False, door: bool | Door = True,
                        door_clearance: float = DOOR_CLEARANCE,
                        door_side: str | None = None) -> OccupantSled:
    """The occupant sled of ``occupant`` (default Hybrid III 50th) riding on the cabin of
    ``vehicle`` in the vehicle run ``result`` (:func:`cabin_pulse`; one-way coupling).

    interior: ``"driver"`` or ``"passenger"`` (the presets of
    :mod:`mjcrash.model.occupant_sled`, built around ``occupant``) or an Interior.
    duration: s, the occupant run's (None: the vehicle run's). allow_lateral: run a
    load direction with |y| > |x| (side impact) anyway; it is refused by default (no
    side airbag, a frontal dummy). door: True: the near side's door where it intrudes
    (:func:`door_from_run` at ``door_clearance``, m, on ``door_side``: None for the
    seat's near side, :data:`SEAT_SIDES`; an Interior with no ``door_side`` gets no
    door); a Door: that one; False: none. The sled's title names the vehicle run, the
    neglected perpendicular share and the door; :func:`cabin_pulse` gives the notes.
    """
    if door_side is not None and door_side not in DOOR_SIDES:
        raise ValueError(f"door_side = {door_side!r}: must be one of {DOOR_SIDES} or None")
    if not isinstance(door, (bool, Door)):
        raise ValueError(f"door = {door!r}: must be True, False or a Door")
    ride = cabin_pulse(result, vehicle=vehicle)
    if ride.lateral and not allow_lateral:
        x, y, _ = ride.load_direction
        raise ValueError(
            f"vehicle {ride.vehicle!r}: its cabin is loaded sideways (load direction "
            f"{x:.3f}, {y:.3f}: |y| > |x|); the occupant sled models the struck side's "
            "intrusion only as a door panel beside a near-side occupant (no side airbag) "
            "and its interior and dummy are frontal, so a side impact is refused; to run "
            "the belted occupant on the pulse anyway pass allow_lateral=True (command "
            "line: --occupant-lateral)")
    occ = occupant if occupant is not None else hybrid_iii_50th()
    if isinstance(interior, str):
        if interior not in INTERIORS:
            raise ValueError(f"interior = {interior!r}: must be one of {sorted(INTERIORS)} "
                             "or an Interior")
        room = INTERIORS[interior](occ)
    else:
        room = interior
    side = door_side if door_side is not None else (
        SEAT_SIDES.get(interior) if isinstance(interior, str) else None)
    the_door = door if isinstance(door, Door) else None
    if door is True and side is not None:
        the_door = door_from_run(result, side=side, vehicle=ride.vehicle, occupant=occ,
                                 clearance=door_clearance)
    sc = result.scenario
    title = (f"occupant ({interior if isinstance(interior, str) else 'interior'}) on "
             f"{ride.vehicle}/{ride.mass} of: {sc.title or sc.kind}")
    if ride.perpendicular_ratio > 0.0:
        title += f" (perpendicular delta-V {100 * ride.perpendicular_ratio:.1f} % neglected)"
    if the_door is not None:
        title += (f"; {the_door.side} door, clearance {1000 * the_door.clearance:.0f} mm, "
                  f"peak intrusion {1000 * the_door.peak_intrusion:.0f} mm")
    return OccupantSled(occupant=occ, interior=room, pulse=ride.pulse, speed=ride.speed,
                        load_direction=ride.load_direction, title=title, door=the_door,
                        duration=sc.duration if duration is None else duration)


def is_vehicle_run(sc: Scenario) -> bool:
    """True when an occupant can ride on ``sc``'s run: a barrier or vehicle-to-vehicle
    impact, 1-D or 3D (:data:`VEHICLE_RUNS`)."""
    return isinstance(sc, VEHICLE_RUNS)
