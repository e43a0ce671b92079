"""The occupant sled scenario and the default driver and passenger interiors.

:class:`OccupantSled` is a :class:`~mjcrash.model.Scenario`: an articulated
:class:`~mjcrash.model.occupant.Occupant` in an :class:`~mjcrash.model.restraint.Interior`
on a sled that follows a prescribed pulse (TESW, half-sine, sine or table: the sled's
deceleration, positive while it slows down). It is solved in the sled's frame: every
segment feels the inertial load m a(t) along ``load_direction``.

:func:`driver_interior` and :func:`passenger_interior` give a frontal seating position
of a mid-size car around the occupant's posture: seat cushion, seat back, floor and toe
pan touching the occupant, a knee bolster and an airbag at stated clearances, and a
3-point belt (shoulder belt with retractor, pretensioner and load limiter; lap belt
with its own pretensioner), outboard on the left (driver) or right (passenger). The
numbers are typical of the class, stated in the functions; they are what
:mod:`mjcrash.calibrate.occupant_multibody` calibrates (``mjcrash fit --occupant
--multibody``, ``analysis/occupant_10146.py``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import ClassVar

import numpy as np

from .meta import FLAG, quantity
from .occupant import Occupant, hybrid_iii_5th, hybrid_iii_50th, site_positions, sphere_positions
from .occupant_checks import Vec3, fail, number, vec
from .occupant_door import Door
from .pulses import PULSE_TYPES, Pulse
from .restraint import (
    BeltPoint,
    ForceDeflection,
    Interior,
    LoadLimiter,
    Pretensioner,
    Retractor,
    SeatBelt,
    Surface,
)
from .scenario import Scenario


@dataclass(frozen=True, kw_only=True)
class OccupantSled(Scenario):
    """An articulated occupant on a sled following ``pulse``.

    speed: m/s, the sled's speed at t = 0 (for ground-frame velocities).
    load_direction: unit vector (vehicle frame) of the inertial load on the occupant,
    (1, 0, 0) in a frontal impact. gravity: apply g = 9.80665 m/s^2 along -z (the
    occupant then starts out of equilibrium on its seat; off by default).
    lock_omega: rad/s; when set, the occupant is held in its posture (every joint, the
    root's freedom included) by springs and dampers that give every mode that natural
    frequency and the damping ratio ``lock_zeta`` (the rigid, locked limit of the
    closed-form checks; the door, if any, is not locked).
    door: the struck side's door, an intruding surface the occupant meets
    (:class:`~mjcrash.model.occupant_door.Door`; None: no door, the sled as before).
    """

    occupant: Occupant = field(default_factory=hybrid_iii_50th)
    interior: Interior = field(default_factory=Interior)
    pulse: Pulse | None = None
    speed: float = field(default=0.0, metadata=quantity("velocity"))
    load_direction: Vec3 = (1.0, 0.0, 0.0)
    gravity: bool = field(default=False, metadata=FLAG)
    lock_omega: float | None = None
    lock_zeta: float = 0.7
    door: Door | None = None
    kind: ClassVar[str] = "occupant_sled"

    def __post_init__(self) -> None:
        super().__post_init__()
        o = "OccupantSled"
        if not isinstance(self.occupant, Occupant):
            fail(o, "occupant", self.occupant, "must be an Occupant")
        if not isinstance(self.interior, Interior):
            fail(o, "interior", self.interior, "must be an Interior")
        if not isinstance(self.pulse, tuple(PULSE_TYPES.values())):
            fail(o, "pulse", self.pulse, f"must be one of {', '.join(PULSE_TYPES)} pulses")
        object.__setattr__(self, "speed", number(o, "speed", self.speed, nonnegative=True))
        d = vec(o, "load_direction", self.load_direction)
        n = math.sqrt(sum(c * c for c in d))
        if not 0.999 < n < 1.001:
            fail(o, "load_direction", self.load_direction, "must be a unit vector")
        object.__setattr__(self, "load_direction", tuple(c / n for c in d))
        if not isinstance(self.gravity, bool):
            fail(o, "gravity", self.gravity, "must be True or False")
        if self.lock_omega is not None:
            object.__setattr__(self, "lock_omega", number(o, "lock_omega", self.lock_omega,
                                                          positive=True))
        object.__setattr__(self, "lock_zeta", number(o, "lock_zeta", self.lock_zeta,
                                                     nonnegative=True))
        spheres = set(self.occupant.sphere_names())
        for s in self.interior.surfaces:
            for sp in s.spheres:
                if sp not in spheres:
                    fail(o, f"interior.surfaces[{s.name!r}].spheres", sp,
                         f"names no contact sphere of the occupant (have {sorted(spheres)})")
        sites = set(self.occupant.site_names()) | (
            {"sternum"} if self.occupant.chest is not None else set())
        for b in self.interior.belts:
            for p in b.route:
                if p.site is not None and p.site not in sites:
                    fail(o, f"interior.belts[{b.name!r}].route", p.site,
                         f"names no occupant site (have {sorted(sites)})")
        if self.door is not None:
            if not isinstance(self.door, Door):
                fail(o, "door", self.door, "must be a Door or None")
            segments = {s.name for s in self.occupant.segments}
            for c in self.door.contacts:
                if c.segment not in segments:
                    fail(o, f"door.contacts[{c.name!r}].segment", c.segment,
                         f"names no occupant segment (have {sorted(segments)})")

    @property
    def vehicles(self) -> tuple:  # type: ignore[override]
        return ()


# ---------------------------------------------------------------------------------
# default interiors


def _unit(*v: float) -> Vec3:
    a = np.array(v, dtype=float)
    return tuple(float(c) for c in a / np.linalg.norm(a))  # type: ignore[return-value]


def plane_point(occupant: Occupant, normal: Vec3, spheres: tuple[str, ...],
                clearance: float = 0.0) -> Vec3:
    """A point (m, vehicle frame) of the plane of unit ``normal`` that lies
    ``clearance`` (m) short of the nearest of ``spheres`` in the posture (0: it
    touches that sphere)."""
    pos = sphere_positions(occupant)
    n = np.array(normal)
    h = min(float(n @ pos[s][0]) - pos[s][1] for s in spheres) - clearance
    return tuple(float(c) for c in h * n)  # type: ignore[return-value]


#: seat foam, per contact sphere (Hybrid III buttock or thigh on a production cushion)
SEAT_FOAM = ForceDeflection(loading=((0.0, 0.0), (0.02, 300.0), (0.05, 1200.0),
                                     (0.08, 4000.0), (0.10, 12000.0)),
                            unloading_stiffness=6.0e5, unloading_exponent=2.0, damping=300.0)
#: floor and toe pan under a shoe (carpet on steel)
FLOOR = ForceDeflection(loading=((0.0, 0.0), (0.01, 400.0), (0.03, 2500.0)),
                        unloading_stiffness=2.0e5, damping=50.0)
#: knee bolster, per knee
KNEE_BOLSTER = ForceDeflection(loading=((0.0, 0.0), (0.02, 1500.0), (0.05, 4000.0),
                                        (0.08, 6000.0)),
                               unloading_stiffness=5.0e5, damping=300.0)
#: frontal airbag against the chest sphere (vented: most energy absorbed)
AIRBAG = ForceDeflection(loading=((0.0, 0.0), (0.05, 300.0), (0.10, 1200.0),
                                  (0.15, 3000.0), (0.20, 6000.0)),
                         unloading_stiffness=1.5e5, unloading_exponent=2.0, damping=150.0)
#: the bag's upper part against the head sphere: a smaller contact area, force rising
#: about linearly with penetration (the vented bag at about constant pressure)
HEAD_AIRBAG = ForceDeflection(loading=((0.0, 0.0), (0.05, 250.0), (0.10, 700.0),
                                       (0.15, 1300.0), (0.25, 3000.0)),
                              unloading_stiffness=6.0e4, unloading_exponent=2.0, damping=50.0)


def frontal_interior(occupant: Occupant | None = None, *, outboard: str = "left",
                     airbag_clearance: float = 0.15, knee_clearance: float = 0.05,
                     airbag: ForceDeflection = AIRBAG,
                     knee_bolster: ForceDeflection = KNEE_BOLSTER,
                     shoulder_stiffness: float = 80_000.0, lap_stiffness: float = 80_000.0,
                     belt_damping: float = 1000.0, head_airbag: ForceDeflection = HEAD_AIRBAG,
                     head_airbag_clearance: float = 0.08,
                     retractor: Retractor | None = None,
                     lap_retractor: Retractor | None = None,
                     load_limit: float | None = None, fire_time: float | None = None,
                     airbag_scale: float = 1.0, knee_bolster_scale: float = 1.0,
                     head_airbag_scale: float = 1.0) -> Interior:
    """A frontal seating position around ``occupant`` (default Hybrid III 50th).

    Seat cushion (12 deg, front up) under the buttocks and thighs, seat back parallel to
    the torso, floor under the heels and a 45 deg toe pan under the toes: all touching
    the occupant in its posture. Knee bolster facing back along the thighs at
    ``knee_clearance`` (m) ahead of the knees, airbag face (vertical) at
    ``airbag_clearance`` (m) ahead of the chest; the head meets the bag's upper part
    ``head_airbag_clearance`` (m) ahead of it (surface ``airbag_head``, law
    ``head_airbag``). Belt webbing damping ``belt_damping`` (N s/m). Belt
    (outboard ``"left"``: driver, ``"right"``: passenger): shoulder belt retractor ->
    D-ring -> outboard clavicle -> sternum -> inboard lower rib -> buckle, lap belt
    outboard anchor -> both iliac spines -> buckle. Default shoulder retractor: 10 mm
    slack, pretensioner fired at 12 ms pulling up to 60 mm in 6 ms at most 2.5 kN,
    load limiter 4.5 kN; lap: 5 mm slack, pretensioner at 12 ms, 40 mm, 1.5 kN.
    ``load_limit`` (N) and ``fire_time`` (s) change those defaults: the shoulder load
    limiter's force, and the firing time of both pretensioners (ValueError with an
    explicit ``retractor``, or ``fire_time`` with an explicit ``lap_retractor``).
    ``airbag_scale``, ``knee_bolster_scale`` and ``head_airbag_scale`` (dimensionless,
    > 0) multiply the forces of the ``airbag``, ``knee_bolster`` and ``head_airbag``
    laws (:meth:`ForceDeflection.scaled`; 1: the law as given). These are the
    parameters :mod:`mjcrash.calibrate.occupant_multibody` fits.
    """
    occ = occupant if occupant is not None else hybrid_iii_50th()
    if outboard not in ("left", "right"):
        raise ValueError(f"outboard = {outboard!r}: must be 'left' or 'right'")
    if retractor is not None and (load_limit is not None or fire_time is not None):
        raise ValueError("retractor: give either a shoulder retractor or load_limit / "
                         "fire_time (which change the default one), not both")
    if lap_retractor is not None and fire_time is not None:
        raise ValueError("lap_retractor: give either a lap retractor or fire_time (which "
                         "changes the default one), not both")
    fire = 0.012 if fire_time is None else fire_time
    airbag = airbag.scaled(force=airbag_scale)
    knee_bolster = knee_bolster.scaled(force=knee_bolster_scale)
    head_airbag = head_airbag.scaled(force=head_airbag_scale)
    s = 1.0 if outboard == "left" else -1.0
    out, inb = ("l", "r") if outboard == "left" else ("r", "l")
    cushion_n = _unit(-math.sin(math.radians(12.0)), 0.0, math.cos(math.radians(12.0)))
    torso_pitch = dict(occ.posture.pitch).get("torso", -0.40)
    back_n = _unit(math.cos(torso_pitch), 0.0, -math.sin(torso_pitch))
    pan_n = _unit(-1.0, 0.0, 1.0)
    thigh = dict(occ.posture.pitch).get("thigh_l", -1.75)
    knee_n = _unit(math.sin(thigh), 0.0, math.cos(thigh))  # -(thigh axis)
    bag_n = (-1.0, 0.0, 0.0)

    def surface(name: str, normal: Vec3, spheres: tuple[str, ...], law: ForceDeflection,
                clearance: float = 0.0, friction: float = 0.0,
                friction_speed: float = 0.3) -> Surface:
        return Surface(name=name, point=plane_point(occ, normal, spheres, clearance),
                       normal=normal, law=law, spheres=spheres, friction=friction,
                       friction_speed=friction_speed)

    surfaces = (
        surface("seat_cushion", cushion_n, ("buttock_l", "buttock_r", "thigh_l", "thigh_r"),
                SEAT_FOAM, friction=0.3),
        surface("seat_back", back_n, ("back_upper", "back_lower", "pelvis_back"), SEAT_FOAM),
        surface("floor", (0.0, 0.0, 1.0), ("heel_l", "heel_r"), FLOOR, friction=0.5,
                friction_speed=0.8),
        surface("toe_pan", pan_n, ("toe_l", "toe_r"), FLOOR, friction=0.5,
                friction_speed=0.8),
        surface("knee_bolster", knee_n, ("knee_l", "knee_r"), knee_bolster, knee_clearance),
        surface("airbag", bag_n, ("chest",), airbag, airbag_clearance),
    )
    # the head meets the bag's upper part, over a smaller area
    surfaces += (surface("airbag_head", bag_n, ("head",), head_airbag, head_airbag_clearance),)
    sites = site_positions(occ)
    h = np.array(occ.posture.h_point)
    clav = sites[f"clavicle_{out}"]
    d_ring = (float(clav[0]) - 0.13, s * 0.28 + float(h[1]), float(clav[2]) + 0.17)
    anchor = lambda x, y, z: (float(h[0]) + x, float(h[1]) + s * y, float(h[2]) + z)
    shoulder = SeatBelt(
        name="shoulder", stiffness=shoulder_stiffness, damping=belt_damping,
        route=(BeltPoint(name="retractor", pos=anchor(-0.30, 0.33, -0.05)),
               BeltPoint(name="d_ring", pos=d_ring),
               BeltPoint(name="clavicle", site=f"clavicle_{out}"),
               BeltPoint(name="sternum", site="sternum"),
               BeltPoint(name="rib", site=f"rib_{inb}"),
               BeltPoint(name="buckle", pos=anchor(-0.05, -0.21, -0.02))),
        retractor=retractor if retractor is not None else Retractor(
            slack=0.01, pretensioner=Pretensioner(fire_time=fire, stroke=0.06,
                                                  duration=0.006, force=2500.0),
            load_limiter=LoadLimiter(force=4500.0 if load_limit is None else load_limit)))
    lap = SeatBelt(
        name="lap", stiffness=lap_stiffness, damping=belt_damping,
        route=(BeltPoint(name="anchor", pos=anchor(-0.12, 0.24, -0.12)),
               BeltPoint(name="asis_out", site=f"asis_{out}"),
               BeltPoint(name="asis_in", site=f"asis_{inb}"),
               BeltPoint(name="buckle", pos=anchor(-0.05, -0.21, -0.02))),
        retractor=lap_retractor if lap_retractor is not None else Retractor(
            slack=0.005, pretensioner=Pretensioner(fire_time=fire, stroke=0.04,
                                                   duration=0.006, force=1500.0)))
    return Interior(surfaces=surfaces, belts=(shoulder, lap))


def driver_interior(occupant: Occupant | None = None, **options: object) -> Interior:
    """:func:`frontal_interior` with the belt outboard on the left (a left-hand-drive
    driver)."""
    return frontal_interior(occupant, outboard="left", **options)  # type: ignore[arg-type]


def passenger_interior(occupant: Occupant | None = None, **options: object) -> Interior:
    """:func:`frontal_interior` with the belt outboard on the right (front passenger)."""
    return frontal_interior(occupant, outboard="right", **options)  # type: ignore[arg-type]


#: the occupant models a scene file names (``[occupant] model = ...``)
OCCUPANT_MODELS = {"hybrid_iii_50th": hybrid_iii_50th, "hybrid_iii_5th": hybrid_iii_5th}
#: the interiors a scene file names (``[interior] preset = ...``)
INTERIORS = {"driver": driver_interior, "passenger": passenger_interior}
#: the options of :func:`frontal_interior` a scene file may set in ``[interior]``, with
#: their dimensions
INTERIOR_OPTIONS = {
    "airbag_clearance": "length", "knee_clearance": "length",
    "head_airbag_clearance": "length", "shoulder_stiffness": "stiffness",
    "lap_stiffness": "stiffness", "belt_damping": "damping",
    "load_limit": "force", "fire_time": "time", "airbag_scale": "dimensionless",
    "knee_bolster_scale": "dimensionless", "head_airbag_scale": "dimensionless",
}
