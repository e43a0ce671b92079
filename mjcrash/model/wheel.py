"""The front wheels of a 3D vehicle as stiff lumps behind the front cells (SI, no MuJoCo).

In a small-overlap impact (IIHS: 25 % of the width, rigid barrier, 64 km/h) the barrier
misses the rails, crushes the outer front structure to its end and then meets the front
wheel, which it drives back into the hinge (A-) pillar and the sill: "without such
measures [added load paths], crash forces generally go directly into the front wheel,
suspension system and firewall" (IIHS Status Report 49(11), 2014, "How vehicles are
changing for better small overlap protection"). That is a stiff load path that raises
the pulse, the yaw and the velocity change.

A :class:`Wheel` on a :class:`~mjcrash.model.planar.Vehicle3D` gives it one lump per
front corner (:class:`WheelLump`: ``wheel0`` the left, ``wheel1`` the right, numbered
left to right like the front cells): a light body at the front axle (its station from
the vehicle's ``wheelbase``, its lateral place from its ``track``) whose collidable
shape is the tyre in plan view, riding on a slide along the vehicle's x axis
(rearward; its coordinate, the wheel's *travel*, >= 0) and joined to the vehicle's
body by a held crush law (:func:`wheel_law`): ``free_force`` over ``free_travel`` (the
suspension's arms and mounts giving way), then a stop ``stop_stiffness`` steep (the
hinge pillar and the sill). Its mass is taken from the body's, as the cells' are, so
the vehicle's mass, centre of mass and yaw inertia stay what they were.

**Defaults.** Estimates for a mid-size car, not fitted to a test (no shared test
measures the wheel's load path; calibrate them where one does):

* ``mass`` 25 kg: the tyre (about 9 kg for a 215/55 R17), the rim (about 9 kg), the
  brake disc and hub (about 7 kg); the knuckle, caliper and arms stay with the body.
* ``radius`` 0.33 m and ``width`` 0.215 m: a 215/55 R17 tyre (diameter 0.432 + 2 x
  0.55 x 0.215 = 0.668 m).
* ``free_travel`` 0.15 m: the clearance between the tyre's rear and the hinge pillar /
  sill face, taken up once the suspension's mounts give way.
* ``free_force`` 20 kN: the force while they give way (control-arm bushings, tie rod
  and subframe mounts, a few tens of kN each), reached over the first
  :data:`FREE_RAMP` (20 mm).
* ``stop_stiffness`` 5 MN/m: the pillar and sill behind the wheel, stiff against the
  crush zone (250 kN after 50 mm on the stop, the order of a small-overlap pulse's
  peak barrier force); its loading frequency with 25 kg is 447 rad/s, below the built-in
  cars' front cells', so the timestep stays.
* ``unloading`` 5: the stop's unloading stiffness over its steepest loading slope
  (25 MN/m: the front structure's of the built-in cars).
* ``travel`` 0.4 m: the slide's hard end, well beyond the stop (the law's last slope
  goes on there: 20 kN + 5 MN/m x 0.25 m = 1.27 MN before the end is met).

Shape: a capsule along x of radius width/2 whose length is the tyre's diameter: the
tyre's plan view (its diameter along x, its width across), with rounded ends like the
cells' capsules, so a barrier edge or a partner sliding along it rides over instead of
catching on a corner; it lies in the cells' plane (their z), so it meets what they
meet. Chosen over a box: box-box contacts in MuJoCo jump between corner points.

A vehicle without a wheel (``Vehicle3D.wheel`` None, the default) or with ``mass = 0``
is the model as it was without wheels, bit for bit.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from .checks import fail as _fail
from .checks import finite as _finite
from .checks import nonnegative as _nonnegative
from .checks import positive as _positive
from .meta import quantity
from .outline import CellCrush

__all__ = ["FREE_RAMP", "Wheel", "WheelLump", "wheel_law"]

#: m, over how much travel the free force builds up from zero (the table starts at 0)
FREE_RAMP = 0.02
#: m, how far the wheel law's table reaches beyond the stop (beyond: its last slope)
STOP_TABLE = 0.1


@dataclass(frozen=True, kw_only=True)
class Wheel:
    """The front wheels of a 3D vehicle (see the module docstring for the defaults).

    Attributes:
        mass: kg, of one wheel lump (>= 0; 0: no wheels, the model without them).
        radius: m, the tyre's radius (its plan-view length is 2 radius).
        width: m, the tyre's width.
        free_travel: m, the wheel's rearward travel before it meets the stop.
        free_force: N, the force while it travels freely (> 0).
        stop_stiffness: N/m, the slope of the stop (the hinge pillar and sill).
        unloading: the law's unloading stiffness over its steepest loading slope (>= 1).
        travel: m, the slide's hard end (> free_travel + 20 mm).
    """

    mass: float = field(default=25.0, metadata=quantity("mass"))
    radius: float = field(default=0.33, metadata=quantity("length"))
    width: float = field(default=0.215, metadata=quantity("length"))
    free_travel: float = field(default=0.15, metadata=quantity("length"))
    free_force: float = field(default=20.0e3, metadata=quantity("force"))
    stop_stiffness: float = field(default=5.0e6, metadata=quantity("stiffness"))
    unloading: float = field(default=5.0, metadata=quantity("dimensionless"))
    travel: float = field(default=0.4, metadata=quantity("length"))

    def __post_init__(self) -> None:
        o = "Wheel"
        object.__setattr__(self, "mass", _nonnegative(o, "mass", self.mass))
        for attr in ("radius", "width", "free_travel", "free_force", "stop_stiffness",
                     "travel"):
            object.__setattr__(self, attr, _positive(o, attr, getattr(self, attr)))
        if self.width > 2.0 * self.radius:
            _fail(o, "width", self.width, f"must not exceed the tyre's diameter "
                  f"{2.0 * self.radius:g} m (the capsule's length)")
        if self.free_travel <= FREE_RAMP:
            _fail(o, "free_travel", self.free_travel,
                  f"must be more than the free force's ramp {FREE_RAMP:g} m")
        if self.travel <= self.free_travel + FREE_RAMP:
            _fail(o, "travel", self.travel, f"must be more than free_travel + "
                  f"{FREE_RAMP:g} m = {self.free_travel + FREE_RAMP:g} m (room on the stop)")
        u = _finite(o, "unloading", self.unloading)
        if u < 1.0:
            _fail(o, "unloading", u, "must be >= 1 (no steeper loading than unloading)")
        object.__setattr__(self, "unloading", u)

    @property
    def enabled(self) -> bool:
        """True when the wheels are lumps of their own (mass > 0)."""
        return self.mass > 0.0


@dataclass(frozen=True, kw_only=True)
class WheelLump:
    """One front wheel, at rest, in the model's vehicle frame (x forward, y left, m).

    index: 0 the left wheel, 1 the right one. centre: (x, y) of the wheel's centre (the
    axle's station, half the track to its side). mass: kg. radius, width, travel: m,
    from its :class:`Wheel`.
    """

    index: int
    centre: tuple[float, float]
    mass: float
    radius: float
    width: float
    travel: float

    @property
    def name(self) -> str:
        """Its channel prefix within the vehicle: ``wheel0`` (left), ``wheel1`` (right)."""
        return f"wheel{self.index}"


def wheel_law(wheel: Wheel, front: str, rear: str) -> CellCrush:
    """The law ``stop`` between a wheel lump (``front``: its travel is the crush) and
    the vehicle's body (``rear``): loading (0, 0), (FREE_RAMP, free_force),
    (free_travel, free_force), then the stop's slope (the table reaches STOP_TABLE
    beyond, its last slope goes on); unloading ``unloading`` times the steepest loading
    slope; holding its set (:class:`~mjcrash.model.outline.CellCrush`: a wheel driven
    back stays back)."""
    w = wheel
    table = ((0.0, 0.0), (FREE_RAMP, w.free_force), (w.free_travel, w.free_force),
             (w.free_travel + STOP_TABLE, w.free_force + w.stop_stiffness * STOP_TABLE))
    steepest = max(w.free_force / FREE_RAMP, w.stop_stiffness)
    return CellCrush(name="stop", front=front, rear=rear, loading=table,
                     unloading_stiffness=w.unloading * steepest)
