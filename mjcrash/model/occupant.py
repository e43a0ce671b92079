"""The articulated occupant: segments, joints, contact spheres and sites (frozen, SI).

An :class:`Occupant` is a tree of rigid :class:`Segment` s. Each segment is described
in its own *upright* frame (x forward, y left, z up, as in an erect, standing dummy);
its origin is the joint that joins it to its parent, given in the parent's frame.
:class:`Posture` places the tree in the vehicle frame (x forward, y left, z up): the
root's origin (the H-point) and the pitch of every segment (rotation about +y; a
positive pitch tips the segment's +z toward +x). Every joint angle is zero in the
posture, which is also where the joint springs rest.

A segment with no joints is welded to its parent: the femur load cells cut each upper
leg into a proximal and a distal part this way, so that the force across the cut is
the femur force.

:func:`hybrid_iii_50th` is the Hybrid III 50th percentile male. Sources:

* Segment masses: the Hybrid III 50th segment weight table (NHTSA, "Hybrid III 50th
  Percentile Male", and the Humanetics/FTSS user manual; total 172.3 lb = 78.2 kg):
  head 10.0 lb, neck 3.4 lb, upper torso 37.9 lb, lower torso 50.8 lb, upper arms
  (both) 8.8 lb, lower arms and hands (both) 9.8 lb, upper legs (both) 26.4 lb, lower
  legs and feet (both) 25.2 lb.
* Dimensions: the Hybrid III 50th external dimensions (same sources; seated): hip
  pivot 99 mm above the seat and 137 mm ahead of the backline, shoulder pivot 513 mm
  above the seat, shoulder breadth 429 mm, hip breadth 373 mm, knee pivot 505 mm ahead
  of the backline and 498 mm above the floor, buttock-knee length 592 mm, head depth
  196 mm and breadth 155 mm, chest depth 236 mm.
* Joints: neck flexion from the 49 CFR 572.33 pendulum corridor (peak moment 88-108
  N m at 64-78 deg of head rotation: about 80 N m/rad over the two neck hinges in
  series); hip flexion from 572.35(c) (at most 95 N m at 30 deg, 203 N m reached
  between 40 and 50 deg: a soft joint and a stop at 35 deg); thorax from 572.34 (see
  :class:`Chest`).
* Inertias are those of uniform solids (boxes, cylinders, an ellipsoid for the head)
  of the segment's mass and the dimensions above; they are estimates, not the
  measured values of the dummy drawings.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from typing import Literal

import numpy as np

from .occupant_checks import Vec3
from .occupant_checks import fail as _fail
from .occupant_checks import name as _name
from .occupant_checks import number as _number
from .occupant_checks import vec as _vec

LB = 0.45359237  # kg per pound-mass (the segment table is in lb)

ROOT_DOFS = ("x", "y", "z", "ry", "rx", "rz")


@dataclass(frozen=True, kw_only=True)
class Joint:
    """One rotational (hinge) or translational (slide) degree of freedom.

    axis: the segment-frame axis it turns about or slides along.
    stiffness: N m/rad (hinge) or N/m (slide), linear about the posture (angle 0);
    damping: N m s/rad or N s/m. lower/upper: the stops (rad or m; lower < 0 < upper),
    beyond which a linear, elastic stop of ``stop_stiffness`` (N m/rad or N/m) acts;
    None: no stop.
    """

    name: str
    axis: Literal["x", "y", "z"]
    kind: Literal["hinge", "slide"] = "hinge"
    stiffness: float = 0.0
    damping: float = 0.0
    lower: float | None = None
    upper: float | None = None
    stop_stiffness: float = 0.0

    def __post_init__(self) -> None:
        o = f"Joint {self.name!r}"
        _name(o, "name", self.name)
        if self.axis not in ("x", "y", "z"):
            _fail(o, "axis", self.axis, "must be 'x', 'y' or 'z'")
        if self.kind not in ("hinge", "slide"):
            _fail(o, "kind", self.kind, "must be 'hinge' or 'slide'")
        for attr in ("stiffness", "damping", "stop_stiffness"):
            object.__setattr__(self, attr, _number(o, attr, getattr(self, attr),
                                                   nonnegative=True))
        if self.lower is not None:
            object.__setattr__(self, "lower", _number(o, "lower", self.lower))
            if not self.lower < 0:
                _fail(o, "lower", self.lower, "must be < 0 (the posture is angle 0)")
        if self.upper is not None:
            object.__setattr__(self, "upper", _number(o, "upper", self.upper))
            if not self.upper > 0:
                _fail(o, "upper", self.upper, "must be > 0 (the posture is angle 0)")
        if (self.lower is not None or self.upper is not None) and self.stop_stiffness <= 0:
            _fail(o, "stop_stiffness", self.stop_stiffness, "must be > 0 when a stop is set")


@dataclass(frozen=True, kw_only=True)
class Site:
    """A named point of a segment (m, segment frame): instruments and belt routing."""

    name: str
    pos: Vec3

    def __post_init__(self) -> None:
        _name("Site", "name", self.name)
        object.__setattr__(self, "pos", _vec(f"Site {self.name!r}", "pos", self.pos))


@dataclass(frozen=True, kw_only=True)
class Sphere:
    """A contact sphere of a segment: centre (m, segment frame) and radius (m).

    Interior surfaces push on it along their normal by their force-deflection law,
    the deflection being the sphere's penetration into the surface's plane."""

    name: str
    pos: Vec3
    radius: float

    def __post_init__(self) -> None:
        o = f"Sphere {self.name!r}"
        _name(o, "name", self.name)
        object.__setattr__(self, "pos", _vec(o, "pos", self.pos))
        object.__setattr__(self, "radius", _number(o, "radius", self.radius, positive=True))


@dataclass(frozen=True, kw_only=True)
class Segment:
    """A rigid segment of the occupant.

    mass: kg. inertia: principal moments (kg m^2) about the centre of mass ``com`` (m),
    along the segment axes. origin: the joint location in the parent's frame (m); the
    root's origin is the posture's H-point instead. joints: in the order MuJoCo applies
    them; () welds the segment to its parent. size: half extents (m) of the box drawn
    for it (picture only).
    """

    name: str
    parent: str | None
    mass: float
    inertia: Vec3
    com: Vec3
    origin: Vec3 = (0.0, 0.0, 0.0)
    joints: tuple[Joint, ...] = ()
    sites: tuple[Site, ...] = ()
    spheres: tuple[Sphere, ...] = ()
    size: Vec3 = (0.05, 0.05, 0.05)

    def __post_init__(self) -> None:
        o = f"Segment {self.name!r}"
        _name(o, "name", self.name)
        if self.parent is not None:
            _name(o, "parent", self.parent)
        object.__setattr__(self, "mass", _number(o, "mass", self.mass, positive=True))
        for attr in ("inertia", "com", "origin", "size"):
            object.__setattr__(self, attr, _vec(o, attr, getattr(self, attr)))
        a, b, c = self.inertia
        if min(a, b, c) <= 0 or a + b < c or b + c < a or a + c < b:
            _fail(o, "inertia", self.inertia,
                  "principal moments must be > 0 and obey the triangle inequality")
        for attr, cls in (("joints", Joint), ("sites", Site), ("spheres", Sphere)):
            items = tuple(getattr(self, attr))
            for item in items:
                if not isinstance(item, cls):
                    _fail(o, attr, item, f"must hold {cls.__name__} objects")
            object.__setattr__(self, attr, items)


@dataclass(frozen=True, kw_only=True)
class Chest:
    """The thorax: a sternum body on a slide joint along the torso's x axis.

    The sternum (mass ``sternum_mass`` kg, taken from the upper torso's mass: the
    sternum and the front halves of the ribs that move with it) sits at ``origin`` (m,
    torso frame); chest deflection is the sternum's travel toward the spine. It is held
    by a linear spring ``stiffness`` (N/m) and damper ``damping`` (N s/m) to the spine,
    and bottoms out on a stop at ``max_deflection`` (m) of stiffness ``stop_stiffness``
    (N/m). Against the 49 CFR 572.34 thorax pendulum corridor (23.36 kg at 6.71 m/s:
    5.16-5.89 kN at 63.5-72.6 mm of sternum deflection, hysteresis 69-85 %) the 3-mass
    estimate of ``analysis/occupant_10146.py`` puts the defaults at the corridor's edge:
    5.10 kN, 67.5 mm, 86 %.
    """

    origin: Vec3 = (0.12, 0.0, 0.14)
    sternum_mass: float = 2.0
    stiffness: float = 50_000.0
    damping: float = 600.0
    max_deflection: float = 0.09
    stop_stiffness: float = 2.0e5
    sphere_radius: float = 0.08

    def __post_init__(self) -> None:
        o = "Chest"
        object.__setattr__(self, "origin", _vec(o, "origin", self.origin))
        for attr in ("sternum_mass", "stiffness", "max_deflection", "stop_stiffness",
                     "sphere_radius"):
            object.__setattr__(self, attr, _number(o, attr, getattr(self, attr),
                                                   positive=True))
        object.__setattr__(self, "damping", _number(o, "damping", self.damping,
                                                    nonnegative=True))


@dataclass(frozen=True, kw_only=True)
class Posture:
    """The seated posture in the vehicle frame.

    h_point: m, the root segment's origin. pitch: (segment, angle in rad) pairs, the
    rotation of each segment about +y (+ tips its +z toward +x); a segment not listed
    takes its parent's pitch.
    """

    h_point: Vec3 = (0.0, 0.0, 0.55)
    pitch: tuple[tuple[str, float], ...] = ()

    def __post_init__(self) -> None:
        object.__setattr__(self, "h_point", _vec("Posture", "h_point", self.h_point))
        pairs = []
        for item in self.pitch:
            if not (isinstance(item, tuple) and len(item) == 2):
                _fail("Posture", "pitch", item, "must be (segment name, angle rad) pairs")
            name, angle = item
            pairs.append((_name("Posture", "pitch", name),
                          _number("Posture", f"pitch[{name!r}]", angle)))
        object.__setattr__(self, "pitch", tuple(pairs))

    def angle(self, segment: str) -> float | None:
        for name, a in self.pitch:
            if name == segment:
                return a
        return None


@dataclass(frozen=True, kw_only=True)
class Occupant:
    """An articulated occupant: segments (root first), chest, posture.

    root_dofs: the root segment's freedom relative to the cabin, a subset of
    ``("x", "y", "z", "ry", "rx", "rz")`` (slides along and turns about the vehicle
    axes; rotations applied pitch, roll, yaw). instruments: (role, site name) pairs
    for the head, chest and pelvis accelerometers; knees: sites whose excursion is
    reported; femurs: the welded distal femur segments (their cut carries the femur
    force); chest: the thorax, on ``chest_segment`` (None: no sternum).
    """

    name: str
    segments: tuple[Segment, ...]
    posture: Posture = field(default_factory=Posture)
    root_dofs: tuple[str, ...] = ROOT_DOFS
    chest: Chest | None = None
    chest_segment: str = "torso"
    instruments: tuple[tuple[str, str], ...] = ()
    knees: tuple[str, ...] = ()
    femurs: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        o = f"Occupant {self.name!r}"
        _name(o, "name", self.name)
        segs = tuple(self.segments)
        if not segs:
            _fail(o, "segments", segs, "needs at least one segment")
        object.__setattr__(self, "segments", segs)
        names: set[str] = set()
        for i, s in enumerate(segs):
            if not isinstance(s, Segment):
                _fail(o, f"segments[{i}]", s, "must be a Segment")
            if s.name in names:
                _fail(o, f"segments[{i}].name", s.name, "is used twice")
            if i == 0 and s.parent is not None:
                _fail(o, "segments[0].parent", s.parent, "the root (first) has no parent")
            if i > 0 and s.parent not in names:
                _fail(o, f"segments[{i}].parent", s.parent,
                      "must name a segment listed before it")
            names.add(s.name)
        for name, _ in self.posture.pitch:
            if name not in names:
                _fail(o, "posture.pitch", name, f"names no segment (have {sorted(names)})")
        dofs = tuple(self.root_dofs)
        for d in dofs:
            if d not in ROOT_DOFS or dofs.count(d) > 1:
                _fail(o, "root_dofs", dofs, f"must be distinct items of {ROOT_DOFS}")
        object.__setattr__(self, "root_dofs", dofs)
        sites = {st.name for s in segs for st in s.sites}
        spheres = [sp.name for s in segs for sp in s.spheres]
        joints = [j.name for s in segs for j in s.joints]
        for what, items in (("sphere", spheres), ("joint", joints)):
            dup = {n for n in items if items.count(n) > 1}
            if dup:
                _fail(o, "segments", sorted(dup), f"{what} names must be unique")
        if len(sites) != sum(len(s.sites) for s in segs):
            _fail(o, "segments", "sites", "site names must be unique")
        for role, site in self.instruments:
            if site not in sites:
                _fail(o, "instruments", (role, site), "names no site")
        for site in self.knees:
            if site not in sites:
                _fail(o, "knees", site, "names no site")
        for seg in self.femurs:
            s = self.segment(seg) if seg in names else None
            if s is None or s.joints:
                _fail(o, "femurs", seg, "must name a welded segment (no joints)")
        if self.chest is not None and self.chest_segment not in names:
            _fail(o, "chest_segment", self.chest_segment, "names no segment")

    def segment(self, name: str) -> Segment:
        for s in self.segments:
            if s.name == name:
                return s
        raise KeyError(f"occupant {self.name!r}: no segment {name!r}")

    @property
    def mass(self) -> float:
        """Total mass (kg), sternum included."""
        return sum(s.mass for s in self.segments) + (self.chest.sternum_mass
                                                     if self.chest else 0.0)

    def site_names(self) -> tuple[str, ...]:
        return tuple(st.name for s in self.segments for st in s.sites)

    def sphere_names(self) -> tuple[str, ...]:
        names = [sp.name for s in self.segments for sp in s.spheres]
        if self.chest is not None:
            names.append("chest")
        return tuple(names)


# ---------------------------------------------------------------------------------
# Hybrid III 50th percentile male


def _box(m: float, a: float, b: float, c: float) -> Vec3:
    """Principal inertia (kg m^2) of a uniform box of full extents a, b, c (m)."""
    return (m * (b * b + c * c) / 12, m * (a * a + c * c) / 12, m * (a * a + b * b) / 12)


def _rod(m: float, r: float, length: float) -> Vec3:
    """Principal inertia of a uniform cylinder of radius r along z (kg m^2)."""
    t = m * (3 * r * r + length * length) / 12
    return (t, t, 0.5 * m * r * r)


def _ellipsoid(m: float, a: float, b: float, c: float) -> Vec3:
    """Principal inertia of a uniform ellipsoid of semi-axes a, b, c (kg m^2)."""
    return (m * (b * b + c * c) / 5, m * (a * a + c * c) / 5, m * (a * a + b * b) / 5)


#: kg, each foot with its shoe: the part of "lower legs and feet" below the ankle
#: (an estimate: the segment table gives the lower leg and foot together)
FOOT_MASS = 1.25

#: Hybrid III 50th segment weights (lb), NHTSA / Humanetics table; per side for limbs.
H3_WEIGHT_LB = {
    "head": 10.0, "neck": 3.4, "upper_torso": 37.9, "lower_torso": 50.8,
    "upper_arm": 8.8 / 2, "lower_arm_hand": 9.8 / 2, "upper_leg": 26.4 / 2,
    "lower_leg_foot": 25.2 / 2,
}

#: The seated driver posture (rad): pelvis and torso reclined (25 deg seat back),
#: thighs rising 10 deg, lower legs 40 deg from vertical, arms toward the wheel.
DRIVER_PITCH: tuple[tuple[str, float], ...] = (
    ("pelvis", -0.20), ("torso", -0.40), ("neck", -0.15), ("head", 0.0),
    ("upper_arm_l", -0.80), ("upper_arm_r", -0.80), ("lower_arm_l", -1.50),
    ("lower_arm_r", -1.50), ("thigh_l", -1.75), ("thigh_r", -1.75),
    ("lower_leg_l", -0.70), ("lower_leg_r", -0.70),
)


def _sides(make: object) -> tuple[Segment, ...]:
    out = []
    for side, sign in (("l", 1.0), ("r", -1.0)):
        out.extend(make(side, sign))  # type: ignore[operator]
    return tuple(out)


def hybrid_iii_50th(*, posture: Posture | None = None, chest: Chest | None = None,
                    arms: bool = True, name: str = "hybrid3_50m") -> Occupant:
    """The Hybrid III 50th male (see the module docstring for the sources).

    Segments: pelvis (lower torso: pelvis, lumbar spine, abdomen; the root, origin at
    the H-point), torso (upper torso, origin at the top of the lumbar spine), neck,
    head, upper and lower arms (``arms``), thighs cut at the femur load cell into
    thigh_<side> (hip joint) and femur_<side> (welded), lower legs and feet (ankle
    hinge). The sternum (``chest``) is a slide body on the torso.
    """
    return _hybrid_iii(H3_WEIGHT_LB, trunk=1.0, limb=1.0, head=H3_HEAD_AXES,
                       foot_mass=FOOT_MASS, chest=chest if chest is not None else Chest(),
                       posture=posture, arms=arms, name=name)


#: Hybrid III 5th female segment weights (lb; NHTSA, "Hybrid III 5th Percentile
#: Female", segment and assembly weights, total 108.03 lb = 49.0 kg); per side for limbs
H3_5F_WEIGHT_LB = {
    "head": 8.23, "neck": 2.0, "upper_torso": 26.5, "lower_torso": 29.2,
    "upper_arm": 5.2 / 2, "lower_arm_hand": 5.2 / 2, "upper_leg": 13.8 / 2,
    "lower_leg_foot": 17.9 / 2,
}
#: m, the heads' semi-axes (depth, breadth, height): the 50th's 196 x 155 mm; the 5th
#: female's head depth 7.2 in and width 5.6 in (same source), its height by the trunk scale
H3_HEAD_AXES: Vec3 = (0.098, 0.0775, 0.11)
#: the 5th female's length scales against the 50th (same source): trunk, neck and head
#: by the erect sitting height 31.0 / 34.8 in, limbs by the stature 59.1 / 69.0 in
H3_5F_TRUNK = 31.0 / 34.8
#: m, the 50th male's clavicles above the top of its lumbar spine (torso frame); a
#: smaller Hybrid III's over it is its trunk's length scale
CLAVICLE_HEIGHT_50TH = 0.27
H3_5F_LIMB = 59.1 / 69.0


def hybrid_iii_5th(*, posture: Posture | None = None, chest: Chest | None = None,
                   arms: bool = True, name: str = "hybrid3_05f") -> Occupant:
    """The Hybrid III 5th percentile female (49 CFR 572 Subpart O), the NCAP front
    passenger since 2011: :func:`hybrid_iii_50th`'s segments with the 5th female's
    segment weights (:data:`H3_5F_WEIGHT_LB`) and head, its lengths scaled by
    :data:`H3_5F_TRUNK` (trunk, neck, head) and :data:`H3_5F_LIMB` (arms, legs), and
    the stiffnesses scaled as Mertz et al. scaled the Hybrid III family (SAE 890756,
    "Size, weight and biomechanical impact response requirements for adult size small
    female and large male dummies": the same materials, so a force-deflection
    stiffness goes as the length scale L, a joint's moment stiffness as L^3, damping
    as L^2 and L^4, times as L). The chest: stiffness x L, damping x L^2, travel and
    geometry x L, sternum mass by the upper torsos' weights. These scalings are the
    model's estimate of the dummy, not its calibration data: the thorax is not
    checked against the 5th female's own pendulum corridor (49 CFR 572.134) here.
    """
    t = H3_5F_TRUNK
    if chest is None:
        c = Chest()
        chest = Chest(origin=tuple(t * x for x in c.origin),  # type: ignore[arg-type]
                      sternum_mass=c.sternum_mass * H3_5F_WEIGHT_LB["upper_torso"]
                      / H3_WEIGHT_LB["upper_torso"],
                      stiffness=c.stiffness * t, damping=c.damping * t * t,
                      max_deflection=c.max_deflection * t, stop_stiffness=c.stop_stiffness * t,
                      sphere_radius=c.sphere_radius * t)
    head = (0.5 * 7.2 * 0.0254, 0.5 * 5.6 * 0.0254, H3_HEAD_AXES[2] * t)
    return _hybrid_iii(H3_5F_WEIGHT_LB, trunk=t, limb=H3_5F_LIMB, head=head,
                       foot_mass=FOOT_MASS * H3_5F_LIMB ** 3, chest=chest, posture=posture,
                       arms=arms, name=name)


def _hybrid_iii(weights_lb: dict[str, float], *, trunk: float, limb: float, head: Vec3,
                foot_mass: float, chest: Chest, posture: Posture | None, arms: bool,
                name: str) -> Occupant:
    """The Hybrid III segments of the 50th male's layout, lengths scaled by ``trunk``
    (pelvis, torso, neck) and ``limb`` (arms, legs), ``head`` the head's semi-axes
    (m); joint stiffnesses scale with the cube of their segment's length scale,
    joint damping with its fourth power (see :func:`hybrid_iii_5th`)."""
    ch = chest
    m = {k: v * LB for k, v in weights_lb.items()}

    def T(*v: float) -> Vec3:  # noqa: N802 - a trunk length
        return tuple(trunk * x for x in v)  # type: ignore[return-value]

    def L(*v: float) -> Vec3:  # noqa: N802 - a limb length
        return tuple(limb * x for x in v)  # type: ignore[return-value]

    def joint(scale: float, **kw: object) -> Joint:
        for key in ("stiffness", "stop_stiffness"):
            if key in kw:
                kw[key] = float(kw[key]) * scale ** 3  # type: ignore[arg-type]
        if "damping" in kw:
            kw["damping"] = float(kw["damping"]) * scale ** 4  # type: ignore[arg-type]
        return Joint(**kw)  # type: ignore[arg-type]

    t, lm = trunk, limb
    sites_pelvis = (Site(name="pelvis_cg", pos=T(-0.03, 0.0, 0.06)),
                    Site(name="asis_l", pos=T(0.07, 0.12, 0.09)),
                    Site(name="asis_r", pos=T(0.07, -0.12, 0.09)))
    pelvis = Segment(
        name="pelvis", parent=None, mass=m["lower_torso"],
        inertia=_box(m["lower_torso"], *T(0.22, 0.36, 0.28)), com=T(-0.03, 0.0, 0.06),
        sites=sites_pelvis, size=T(0.11, 0.18, 0.12),
        spheres=(Sphere(name="buttock_l", pos=T(-0.04, 0.07, -0.04), radius=0.06 * t),
                 Sphere(name="buttock_r", pos=T(-0.04, -0.07, -0.04), radius=0.06 * t),
                 Sphere(name="pelvis_back", pos=T(-0.09, 0.0, 0.08), radius=0.05 * t)))
    m_torso = m["upper_torso"] - ch.sternum_mass
    torso = Segment(
        name="torso", parent="pelvis", mass=m_torso,
        inertia=_box(m_torso, *T(0.24, 0.40, 0.36)),
        com=T(0.02, 0.0, 0.15), origin=T(-0.04, 0.0, 0.18), size=T(0.11, 0.18, 0.17),
        joints=(joint(t, name="lumbar_flexion", axis="y", stiffness=1000.0, damping=10.0,
                      lower=-0.35, upper=0.35, stop_stiffness=5000.0),
                joint(t, name="lumbar_lateral", axis="x", stiffness=600.0, damping=10.0),
                joint(t, name="lumbar_torsion", axis="z", stiffness=400.0, damping=10.0)),
        sites=(Site(name="chest_accel", pos=T(0.0, 0.0, 0.14)),
               Site(name="clavicle_l", pos=T(0.07, 0.10, CLAVICLE_HEIGHT_50TH)),
               Site(name="clavicle_r", pos=T(0.07, -0.10, CLAVICLE_HEIGHT_50TH)),
               Site(name="rib_l", pos=T(0.13, 0.11, 0.04)),
               Site(name="rib_r", pos=T(0.13, -0.11, 0.04))),
        spheres=(Sphere(name="back_upper", pos=T(-0.05, 0.0, 0.22), radius=0.06 * t),
                 Sphere(name="back_lower", pos=T(-0.05, 0.0, 0.05), radius=0.06 * t)))
    neck = Segment(
        name="neck", parent="torso", mass=m["neck"],
        inertia=_rod(m["neck"], 0.045 * t, 0.12 * t),
        com=T(0.0, 0.0, 0.06), origin=T(0.0, 0.0, 0.28), size=T(0.04, 0.04, 0.06),
        joints=(joint(t, name="lower_neck_flexion", axis="y", stiffness=160.0, damping=1.5,
                      lower=-1.0, upper=0.8, stop_stiffness=600.0),
                joint(t, name="lower_neck_lateral", axis="x", stiffness=160.0, damping=1.5)))
    head_seg = Segment(
        name="head", parent="neck", mass=m["head"],
        inertia=_ellipsoid(m["head"], *head), com=T(0.02, 0.0, 0.05),
        origin=T(0.0, 0.0, 0.12), size=head,
        joints=(joint(t, name="upper_neck_flexion", axis="y", stiffness=160.0, damping=1.5,
                      lower=-1.0, upper=0.8, stop_stiffness=600.0),),
        sites=(Site(name="head_cg", pos=T(0.02, 0.0, 0.05)),),
        spheres=(Sphere(name="head", pos=T(0.02, 0.0, 0.05), radius=0.09 * t),))
    segments = [pelvis, torso, neck, head_seg]

    def arm(side: str, sign: float) -> list[Segment]:
        upper = Segment(
            name=f"upper_arm_{side}", parent="torso", mass=m["upper_arm"],
            inertia=_rod(m["upper_arm"], 0.045 * lm, 0.29 * lm), com=L(0.0, 0.0, -0.13),
            origin=T(0.0, sign * 0.17, 0.23), size=L(0.045, 0.045, 0.145),
            joints=(joint(lm, name=f"shoulder_flexion_{side}", axis="y", stiffness=10.0,
                          damping=2.0),
                    joint(lm, name=f"shoulder_abduction_{side}", axis="x", stiffness=10.0,
                          damping=2.0)))
        lower = Segment(
            name=f"lower_arm_{side}", parent=f"upper_arm_{side}", mass=m["lower_arm_hand"],
            inertia=_rod(m["lower_arm_hand"], 0.035 * lm, 0.40 * lm), com=L(0.0, 0.0, -0.16),
            origin=L(0.0, 0.0, -0.29), size=L(0.035, 0.035, 0.2),
            joints=(joint(lm, name=f"elbow_{side}", axis="y", stiffness=5.0, damping=1.0,
                          lower=-1.2, upper=1.2, stop_stiffness=300.0),))
        return [upper, lower]

    def leg(side: str, sign: float) -> list[Segment]:
        half = m["upper_leg"] / 2
        thigh = Segment(
            name=f"thigh_{side}", parent="pelvis", mass=half,
            inertia=_rod(half, 0.07 * lm, 0.19 * lm),
            com=L(0.0, 0.0, -0.10), origin=T(0.0, sign * 0.085, 0.0), size=L(0.07, 0.07, 0.095),
            joints=(joint(lm, name=f"hip_flexion_{side}", axis="y", stiffness=100.0, damping=5.0,
                          lower=-0.61, upper=0.61, stop_stiffness=2000.0),
                    joint(lm, name=f"hip_abduction_{side}", axis="x", stiffness=200.0,
                          damping=5.0)),
            spheres=(Sphere(name=f"thigh_{side}", pos=L(-0.04, 0.0, -0.12), radius=0.06 * lm),))
        femur = Segment(
            name=f"femur_{side}", parent=f"thigh_{side}", mass=half,
            inertia=_rod(half, 0.07 * lm, 0.19 * lm), com=L(0.0, 0.0, -0.10),
            origin=L(0.0, 0.0, -0.19), size=L(0.07, 0.07, 0.095),
            sites=(Site(name=f"knee_{side}", pos=L(0.0, 0.0, -0.19)),),
            spheres=(Sphere(name=f"knee_{side}", pos=L(0.0, 0.0, -0.22), radius=0.06 * lm),))
        m_shank = m["lower_leg_foot"] - foot_mass
        lower = Segment(
            name=f"lower_leg_{side}", parent=f"femur_{side}", mass=m_shank,
            inertia=_rod(m_shank, 0.05 * lm, 0.42 * lm), com=L(0.0, 0.0, -0.20),
            origin=L(0.0, 0.0, -0.19), size=L(0.05, 0.05, 0.21),
            joints=(joint(lm, name=f"knee_{side}", axis="y", stiffness=20.0, damping=2.0,
                          lower=-1.0, upper=1.0, stop_stiffness=1000.0),))
        foot = Segment(
            name=f"foot_{side}", parent=f"lower_leg_{side}", mass=foot_mass,
            inertia=_box(foot_mass, *L(0.26, 0.10, 0.08)), com=L(0.05, 0.0, -0.04),
            origin=L(0.0, 0.0, -0.42), size=L(0.13, 0.05, 0.04),
            joints=(joint(lm, name=f"ankle_{side}", axis="y", stiffness=50.0, damping=1.0,
                          lower=-0.5, upper=0.5, stop_stiffness=500.0),),
            spheres=(Sphere(name=f"heel_{side}", pos=L(-0.04, 0.0, -0.045), radius=0.035 * lm),
                     Sphere(name=f"toe_{side}", pos=L(0.15, 0.0, -0.055), radius=0.025 * lm)))
        return [thigh, femur, lower, foot]

    if arms:
        segments += _sides(arm)
    segments += _sides(leg)
    pitch = DRIVER_PITCH if arms else tuple(p for p in DRIVER_PITCH if "arm" not in p[0])
    return Occupant(
        name=name, segments=tuple(segments),
        posture=posture if posture is not None else Posture(pitch=pitch), chest=ch,
        instruments=(("head", "head_cg"), ("chest", "chest_accel"), ("pelvis", "pelvis_cg")),
        knees=("knee_l", "knee_r"), femurs=("femur_l", "femur_r"))


def pelvis_only(mass: float, *, name: str = "pelvis_only") -> Occupant:
    """One rigid body of ``mass`` (kg) sliding along x only: the book's occupant
    spring-mass (Huang 4.6) as a multibody model, for the closed-form check. Site
    ``belt`` (0.1 m ahead of the H-point) takes a lap belt laid along x."""
    seg = Segment(name="pelvis", parent=None, mass=mass, inertia=_box(mass, 0.3, 0.4, 0.3),
                  com=(0.0, 0.0, 0.0), size=(0.15, 0.2, 0.15),
                  sites=(Site(name="pelvis_cg", pos=(0.0, 0.0, 0.0)),
                         Site(name="belt", pos=(0.1, 0.0, 0.0))))
    return Occupant(name=name, segments=(seg,), root_dofs=("x",),
                    instruments=(("pelvis", "pelvis_cg"),))


def with_chest(occupant: Occupant, **changes: float) -> Occupant:
    """The occupant with its chest parameters changed (see :class:`Chest`)."""
    if occupant.chest is None:
        raise ValueError(f"occupant {occupant.name!r} has no chest to change")
    return replace(occupant, chest=replace(occupant.chest, **changes))


# ---------------------------------------------------------------------------------
# the posture's kinematics (pure numpy; the engine's model must agree with it)


def pitch_matrix(angle: float) -> np.ndarray:
    """[3, 3] rotation about +y by ``angle`` (rad): +z tips toward +x."""
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def segment_pitches(occupant: Occupant) -> dict[str, float]:
    """Pitch (rad) of every segment in the posture (inherited where not listed)."""
    out: dict[str, float] = {}
    for s in occupant.segments:
        a = occupant.posture.angle(s.name)
        out[s.name] = a if a is not None else (out[s.parent] if s.parent else 0.0)
    return out


def segment_frames(occupant: Occupant) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """(R [3, 3], origin [3]) of every segment's frame in the vehicle frame (m) in
    the posture; the chest's sternum as segment ``"sternum"`` when there is one."""
    pitch = segment_pitches(occupant)
    frames: dict[str, tuple[np.ndarray, np.ndarray]] = {}
    for s in occupant.segments:
        r = pitch_matrix(pitch[s.name])
        if s.parent is None:
            frames[s.name] = (r, np.array(occupant.posture.h_point))
        else:
            rp, pp = frames[s.parent]
            frames[s.name] = (r, pp + rp @ np.array(s.origin))
    if occupant.chest is not None:
        rt, pt = frames[occupant.chest_segment]
        frames["sternum"] = (rt, pt + rt @ np.array(occupant.chest.origin))
    return frames


#: the sternum's own points (sternum frame, m): the belt site on the chest's skin and
#: the contact sphere (its front 20 mm ahead of the sternum origin)
STERNUM_SITE = (0.02, 0.0, 0.0)


def sternum_sphere(chest: Chest) -> Vec3:
    return (0.02 - chest.sphere_radius, 0.0, 0.0)


def site_positions(occupant: Occupant) -> dict[str, np.ndarray]:
    """Vehicle-frame position (m) of every site in the posture ("sternum": the chest's
    belt site)."""
    frames = segment_frames(occupant)
    out = {}
    for s in occupant.segments:
        r, p = frames[s.name]
        for st in s.sites:
            out[st.name] = p + r @ np.array(st.pos)
    if occupant.chest is not None:
        r, p = frames["sternum"]
        out["sternum"] = p + r @ np.array(STERNUM_SITE)
    return out


def sphere_positions(occupant: Occupant) -> dict[str, tuple[np.ndarray, float]]:
    """Vehicle-frame centre (m) and radius (m) of every contact sphere in the posture."""
    frames = segment_frames(occupant)
    out = {}
    for s in occupant.segments:
        r, p = frames[s.name]
        for sp in s.spheres:
            out[sp.name] = (p + r @ np.array(sp.pos), sp.radius)
    if occupant.chest is not None:
        r, p = frames["sternum"]
        out["chest"] = (p + r @ np.array(sternum_sphere(occupant.chest)),
                        occupant.chest.sphere_radius)
    return out
