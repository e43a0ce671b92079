"""The crushable outline of a 3D vehicle: rows of cells all round (SI units, no MuJoCo).

A 3D vehicle's plan-view outline (length x width) is four rows of cells:

* **front**: ``ceil(width / cell_width)`` equal cells across the front face. Each carries
  a share of the vehicle's 1-D front elements (those that end on ``barrier``), shared
  out by the load-path layout of :class:`~mjcrash.model.planar.Vehicle3D` (its ``paths``,
  ``path_edges`` and ``path_shares``: a path's share is spread evenly over its width and
  a cell takes what lies across it). Travel: the vehicle's crush zone.
* **left** and **right** sides: cells along the whole length (doors, pillars and sill in
  plan view, and the fenders and rear quarters in the crush zones). Each cell's law is
  CRASH3's line (below) over its width, stiffer where the pillars are and softer
  (``fender_factor``) in the crush zones. A side cell in the front (rear) crush zone
  rides on the front (rear) row's corner cell of its side: it moves back with the
  crushing front, and crushes sideways itself.
* **rear**: cells across the rear face, CRASH3's line with the rear coefficients.

**CRASH3 cell law.** CRASH3 takes the crush force per unit width to rise linearly with
the residual crush C, F/w = A + B C, and the crush energy per width to be
A C + B C^2/2 + G with G = A^2/(2B): the line extended back to zero force at
C = -A/B. A cell follows that line from its first contact: F/w = B d over its crush d
(a Crush law whose loading table is the line through the origin), and unloads with a
stiffness ``unloading`` times its loading slope (CRASH3 counts no restitution). Its
absorbed energy is then w B d^2/2 = w (A C + B C^2/2 + G) with C = d - A/B, within
B/k_u = 1/unloading (0.5 % at the default 200). So a cell's geometric dent (its
permanent set) is CRASH3's residual crush plus A/B (65 mm at the mid-size class
medians): the first A/B of crush is CRASH3's no-residual-crush zone, whose energy is G.
:func:`crash3_residual` converts.

**Pillars.** Along the cabin the A-, B- and C-pillars are up to ``pillar_factor`` times
stiffer than the doors (smooth bumps ``pillar_width`` wide at half height, averaged over
each cell); the factors are normalised to a mean of 1 over the cabin's stretch, so that
a uniform crush of it absorbs CRASH3's energy with the side's A and B. The fenders and
rear quarters (the side in the crush zones) are ``fender_factor`` of that, and as light.

**Masses.** The cells are light bodies on slides; ``front_mass``, ``side_mass`` and
``rear_mass`` are the fractions of the vehicle's mass in each row (taken from the rigid
body's mass). Front cells share their row's mass by their share of the front elements
(at least a tenth of an even share), side cells by width times stiffness factor: so
their stiffness-to-mass ratios, and with them the timestep, stay alike.

Frames: the vehicle frame of the model (x forward, y left, z up, origin the centre of
mass); :class:`Cell` also gives each cell's station in SAE J211 axes (x forward,
y right), the frame of every 3D output.

Class defaults of A, B come from :mod:`mjcrash.closedform.crash3` (NHTSA class medians:
front and side); for the rear, which that table does not have, the front medians of the
class are used.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field, fields, replace
from typing import ClassVar, Literal

from ..closedform.crash3 import CLASS_STIFFNESS, Crash3Stiffness, class_stiffness
from .elements import AnyElement, Belt, Crush, Damper, Kelvin, Maxwell, Spring, StandardSolid
from .meta import TEXT, quantity

__all__ = [
    "CAPSULE_RADIUS",
    "Cell",
    "CellCrush",
    "along_row",
    "HOLD",
    "held",
    "Outline",
    "ROWS",
    "RowName",
    "cell_law",
    "corner_setback",
    "crash3_residual",
    "rests_on_elastic_stop",
    "row_cells",
    "scaled_element",
    "STOP_DAMPING_RATIO",
    "stop_damping",
]

RowName = Literal["front", "left", "right", "rear"]
#: the rows of an outline, in the order of the model's cell bodies
ROWS: tuple[RowName, ...] = ("front", "left", "right", "rear")
#: m, radius of a cell's capsule (its rounded edge; the capsule lies inside the outline)
CAPSULE_RADIUS = 0.03
#: m, the smallest non-zero corner radius (Outline.corner_radius)
MIN_CORNER_RADIUS = 0.1
#: m, how far a CRASH3 cell's loading table reaches (its last point; beyond: the line)
CRASH3_TABLE_END = 1.0


@dataclass(frozen=True, kw_only=True)
class Outline:
    """The cells of a 3D vehicle's outline (see the module docstring).

    Attributes:
        cell_width: m, the largest cell width; each row has as many equal cells as it
            needs (ceil(row length / cell_width)).
        front_mass, side_mass, rear_mass: fractions of the vehicle's mass in the front
            row, in each side row and in the rear row (> 0).
        side_depth: m, how far a side cell crushes on CRASH3's line before it meets the
            cabin's cross structure (seat cross members, floor, tunnel), beyond which
            it is ``cabin_factor`` times as stiff.
        cabin_factor: the side cells' stiffness beyond ``side_depth`` over their CRASH3
            slope (>= 1; 1: CRASH3's line to the stop). CRASH3's side coefficients come
            from wide barriers, which stop before the cabin's cross structure; a pole
            or a deep side impact reaches it. The default 4 is an estimate (no shared
            test measures it); it keeps the side cells' loading frequency below the
            front cells', so the timestep is unchanged.
        side_travel: m, where a side cell meets its hard stop (None: 0.45 times the
            vehicle's width; more than ``side_depth``, two sides' less than the width).
            Before, the stop sat at ``side_depth``: a pole that crushed the side that
            far stopped on the cells' joint limits, whose soft constraint then took up
            to 15 % of the energy, more the narrower the cells (side_pole_32kph).
        rear_depth: m, depth of the rear crush zone (None: 0.15 x length).
        vehicle_class: the CRASH3 class of the defaults
            (:data:`mjcrash.closedform.crash3.CLASS_STIFFNESS`).
        side_a, side_b: CRASH3 side coefficients (N/m, N/m^2); None: class medians.
        rear_a, rear_b: CRASH3 rear coefficients; None: the class's front medians.
        unloading: a CRASH3 cell's unloading stiffness over its loading slope (>= 10).
        pillar_factor: the pillar cells' stiffness over the door cells' (>= 1).
        pillar_width: m, width of each pillar band.
        b_pillar: m, the B-pillar's centre behind the front face (None: the middle of
            the cabin's stretch of the side).
        fender_factor: stiffness factor of the side cells in the crush zones (fenders,
            rear quarters) against the cabin's mean.
        flank_slope: the lean (run over depth, 0 to 1) of the groove flanks that the
            front and rear cells carry at the ends they share with a neighbour
            (:mod:`mjcrash.engine.vehicle3d`); 0 (the default): none. A corner that has
            crushed a groove then ploughs on along the row, crushing the next cells,
            where without flanks it meets the next cell's end as a wall.
        flank_depth: m, how deep below the outline the flanks reach.
        corner_radius: m, the plan-view radius of the outline's four corners (0, the
            default: square; else at least MIN_CORNER_RADIUS and at most half the
            width and the crush zones' depths). The cells' capsules near a corner lie
            along the arc (:func:`corner_setback`), each cell still crushing along its
            row's normal: a partner that meets a rounded corner is pushed sideways by
            the contact's normal, which a square corner meets head-on.
    """

    cell_width: float = field(default=0.1, metadata=quantity("length"))
    front_mass: float = field(default=0.0105, metadata=quantity("dimensionless"))
    side_mass: float = field(default=0.01, metadata=quantity("dimensionless"))
    rear_mass: float = field(default=0.005, metadata=quantity("dimensionless"))
    side_depth: float = field(default=0.5, metadata=quantity("length"))
    cabin_factor: float = field(default=4.0, metadata=quantity("dimensionless"))
    side_travel: float | None = field(default=None, metadata=quantity("length"))
    rear_depth: float | None = field(default=None, metadata=quantity("length"))
    vehicle_class: str = field(default="midsize_sedan", metadata=TEXT)
    side_a: float | None = field(default=None, metadata=quantity("stiffness"))
    side_b: float | None = field(default=None, metadata=quantity("dimensionless"))
    rear_a: float | None = field(default=None, metadata=quantity("stiffness"))
    rear_b: float | None = field(default=None, metadata=quantity("dimensionless"))
    unloading: float = field(default=200.0, metadata=quantity("dimensionless"))
    pillar_factor: float = field(default=2.0, metadata=quantity("dimensionless"))
    pillar_width: float = field(default=0.2, metadata=quantity("length"))
    b_pillar: float | None = field(default=None, metadata=quantity("length"))
    fender_factor: float = field(default=0.2, metadata=quantity("dimensionless"))
    flank_slope: float = field(default=0.0, metadata=quantity("dimensionless"))
    flank_depth: float = field(default=0.3, metadata=quantity("length"))
    corner_radius: float = field(default=0.0, metadata=quantity("length"))

    def __post_init__(self) -> None:
        o = "Outline"
        object.__setattr__(self, "cell_width", _positive(o, "cell_width", self.cell_width))
        for attr in ("front_mass", "side_mass", "rear_mass"):
            v = _positive(o, attr, getattr(self, attr))
            if v >= 0.2:
                _fail(o, attr, v, "must be < 0.2 (a fraction of the vehicle's mass)")
            object.__setattr__(self, attr, v)
        object.__setattr__(self, "side_depth", _positive(o, "side_depth", self.side_depth))
        c = _finite(o, "cabin_factor", self.cabin_factor)
        if c < 1.0:
            _fail(o, "cabin_factor", c, "must be >= 1 (the cabin is no softer than the door)")
        object.__setattr__(self, "cabin_factor", c)
        if self.side_travel is not None:
            t = _positive(o, "side_travel", self.side_travel)
            if t <= self.side_depth:
                _fail(o, "side_travel", t, f"must be more than side_depth = {self.side_depth:g} m")
            object.__setattr__(self, "side_travel", t)
        for attr in ("rear_depth", "b_pillar"):
            if getattr(self, attr) is not None:
                object.__setattr__(self, attr, _positive(o, attr, getattr(self, attr)))
        table = CLASS_STIFFNESS["front"]
        if self.vehicle_class not in table:
            _fail(o, "vehicle_class", self.vehicle_class,
                  f"must be one of {', '.join(sorted(table))}")
        for a, b in (("side_a", "side_b"), ("rear_a", "rear_b")):
            if getattr(self, a) is not None:
                object.__setattr__(self, a, _nonnegative(o, a, getattr(self, a)))
            if getattr(self, b) is not None:
                object.__setattr__(self, b, _positive(o, b, getattr(self, b)))
        u = _finite(o, "unloading", self.unloading)
        if u < 10.0:
            _fail(o, "unloading", u, "must be >= 10 (CRASH3 counts no restitution)")
        object.__setattr__(self, "unloading", u)
        f = _finite(o, "pillar_factor", self.pillar_factor)
        if f < 1.0:
            _fail(o, "pillar_factor", f, "must be >= 1 (pillars are the stiff parts)")
        object.__setattr__(self, "pillar_factor", f)
        object.__setattr__(self, "pillar_width",
                           _positive(o, "pillar_width", self.pillar_width))
        object.__setattr__(self, "fender_factor",
                           _positive(o, "fender_factor", self.fender_factor))
        slope = _nonnegative(o, "flank_slope", self.flank_slope)
        if slope > 1.0:
            _fail(o, "flank_slope", slope, "must be <= 1 (a flank leans at most 45 deg)")
        object.__setattr__(self, "flank_slope", slope)
        object.__setattr__(self, "flank_depth", _positive(o, "flank_depth", self.flank_depth))
        radius = _nonnegative(o, "corner_radius", self.corner_radius)
        if 0.0 < radius < MIN_CORNER_RADIUS:
            _fail(o, "corner_radius", radius,
                  f"must be 0 (square) or at least {MIN_CORNER_RADIUS:g} m (a few capsule "
                  "radii)")
        object.__setattr__(self, "corner_radius", radius)

    def side_stiffness(self) -> Crash3Stiffness:
        """CRASH3 A, B of the sides (given, or the class medians)."""
        d = class_stiffness(self.vehicle_class, "side")
        return Crash3Stiffness(a=d.a if self.side_a is None else self.side_a,
                               b=d.b if self.side_b is None else self.side_b)

    def rear_stiffness(self) -> Crash3Stiffness:
        """CRASH3 A, B of the rear (given, or the class's front medians)."""
        d = class_stiffness(self.vehicle_class, "front")
        return Crash3Stiffness(a=d.a if self.rear_a is None else self.rear_a,
                               b=d.b if self.rear_b is None else self.rear_b)


@dataclass(frozen=True, kw_only=True)
class Cell:
    """One cell of an outline, undeformed, in the model's vehicle frame (m).

    row, index: its row and place in the row (front and rear: from the vehicle's left
    to its right; sides: from the rear to the front, i.e. along increasing J211 y or x).
    centre: (x, y) of the middle of its outer face (x forward, y left). normal: the
    outward unit normal of its row; it crushes along -normal. width: m along the row.
    depth: m, its travel before the hard stop. station: its centre's coordinate along
    the row in SAE J211 vehicle axes (front, rear: y, + right; sides: x, + forward).
    factor: its stiffness factor (pillars); share: its share of the front elements
    (front cells, else 0); mass: kg. carrier: the name of the cell it rides on ("" for
    none): a side cell within the front (rear) crush zone rides on the front (rear)
    row's corner cell of its side, so it moves back with the crushing front and its own
    crush is sideways; its dent is then at centre - crush normal - carrier crush
    carrier normal.
    """

    row: RowName
    index: int
    centre: tuple[float, float]
    normal: tuple[float, float]
    width: float
    depth: float
    station: float
    factor: float
    share: float
    mass: float
    carrier: str = ""

    @property
    def name(self) -> str:
        """Its channel prefix within the vehicle: ``front3``, ``left12``, ..."""
        return f"{self.row}{self.index}"

    @property
    def tangent(self) -> tuple[float, float]:
        """Unit vector along the row (the normal turned 90 deg counter-clockwise)."""
        return (-self.normal[1], self.normal[0])


#: the pull a held cell law can give below its set, as a fraction of its peak force
HOLD = 0.01
#: damping ratio of a held cell law's rest stop on its cell's mass (:func:`stop_damping`).
#: The plugin applies it explicitly, at the step's start: with the stop's stiffness
#: the unloading stiffness, which the timestep rule holds to h omega <= 1, semi-implicit
#: Euler stays stable at 0.5 up to h omega = 1.24 (at a ratio of 1 only up to 0.83)
STOP_DAMPING_RATIO = 0.5


def stop_damping(unloading_stiffness: float, mass: float) -> float:
    """N s/m, the rest stop's damper of a held law of ``unloading_stiffness`` (N/m) on a
    cell of ``mass`` (kg): STOP_DAMPING_RATIO of critical, so that an idle cell set
    ringing on its stop by the impact settles in a few cycles."""
    return 2.0 * STOP_DAMPING_RATIO * math.sqrt(unloading_stiffness * mass)


@dataclass(frozen=True)
class CellCrush(Crush):
    """A Crush law that holds its permanent set (plugin law ``held_crush``): below the
    set it pulls back with the unloading stiffness, F = max(k_u (d - d_p), -hold F_m),
    instead of falling to zero, so that a dented cell stays dented against small loads
    (its own inertia) rather than drifting back out with no force on it, while a pull
    beyond ``hold`` F_m (an engine springing forward into a dented front) draws it out.
    Out past its undeformed place (d < 0) it also pushes back in, F += k_u d + c_s v
    (:func:`mjcrash.laws.held_stop`): the cell's elastic rest stop, as stiff pulled out
    as unloading, in place of a rigid joint limit, whose constraint row every idle cell
    pressed outward by its inertia added to each step's solve (where the builder uses
    it, see :mod:`mjcrash.engine.vehicle3d`). Loading, unloading and reloading are
    Crush's. The laws between an outline cell and its vehicle's body are of this kind.

    hold: the largest pull below the set as a fraction of the peak force F_m (> 0).
    stop_damping: c_s (N s/m, >= 0), the rest stop's damper (:func:`stop_damping`).
    """

    hold: float = HOLD
    stop_damping: float = field(default=0.0, metadata=quantity("damping"))
    kind: ClassVar[str] = "held_crush"
    holds_set: ClassVar[bool] = True

    def __post_init__(self) -> None:
        super().__post_init__()
        if isinstance(self.hold, bool) or not isinstance(self.hold, (int, float)) or \
                not 0.0 < self.hold <= 1.0:
            _fail(self.owner, "hold", self.hold, "must be in (0, 1] (a fraction of F_m)")
        object.__setattr__(self, "hold", float(self.hold))
        c = self.stop_damping
        if isinstance(c, bool) or not isinstance(c, (int, float)) or not math.isfinite(c) \
                or c < 0.0:
            _fail(self.owner, "stop_damping", c, "must be a finite number >= 0 (N s/m)")
        object.__setattr__(self, "stop_damping", float(c))


def rests_on_elastic_stop(cell: Cell, row_length: int, laws: Sequence[AnyElement]) -> bool:
    """Whether a cell rests on its laws' elastic stop (:func:`mjcrash.laws.held_stop`)
    rather than a rigid joint limit: when all its laws hold their set (side and rear
    cells; a front cell's laws run to the riders too) and it is not one of the
    ``row_length`` cells' ends (a corner's friction pushes along an end cell's slide).
    Why: :mod:`mjcrash.engine.vehicle3d`, "Rest stops"."""
    row_end = cell.index in (0, row_length - 1)
    return not row_end and bool(laws) and all(isinstance(e, CellCrush) for e in laws)


def held(e: Crush, mass: float) -> CellCrush:
    """The same law as ``e``, holding its permanent set (see :class:`CellCrush`), its
    rest stop damped on its cell's ``mass`` (kg) by :func:`stop_damping`."""
    values = {f.name: getattr(e, f.name) for f in fields(e)}
    values["stop_damping"] = stop_damping(e.unloading_stiffness, mass)
    return CellCrush(**values)


def crash3_residual(crush: float, stiffness: Crash3Stiffness) -> float:
    """CRASH3's residual crush C (m) of a CRASH3 cell whose permanent set is ``crush``
    (m): C = max(0, crush - A/B) (see the module docstring)."""
    return max(0.0, crush - stiffness.a / stiffness.b)


def cell_law(name: str, stiffness: Crash3Stiffness, width: float, factor: float,
             unloading: float, knee: float | None = None, knee_factor: float = 1.0
             ) -> CellCrush:
    """The Crush law of a CRASH3 cell of ``width`` (m) and stiffness ``factor``: loading
    F = factor w B d (the line through the origin, see the module docstring) and
    unloading at ``unloading`` times that slope, holding its set (:class:`CellCrush`).
    With ``knee`` (m): beyond that crush the slope is ``knee_factor`` times as steep (a
    side cell meeting the cabin's cross structure, :class:`Outline` ``cabin_factor``).
    Its ends are the cell (front, the partner's side) and the vehicle body (rear)."""
    slope = factor * width * stiffness.b
    if knee is None or knee_factor == 1.0:
        table = ((0.0, 0.0), (CRASH3_TABLE_END, slope * CRASH3_TABLE_END))
    else:
        f_knee = slope * knee
        table = ((0.0, 0.0), (knee, f_knee),
                 (knee + CRASH3_TABLE_END, f_knee + knee_factor * slope * CRASH3_TABLE_END))
    return CellCrush(name=name, front="cell", rear="body", loading=table,
                     unloading_stiffness=unloading * slope)


def _fail(owner: str, name: str, value: object, rule: str) -> None:
    raise ValueError(f"{owner}.{name} = {value!r}: {rule}")


def _finite(owner: str, name: str, value: object) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        _fail(owner, name, value, "must be a finite number")
    return float(value)  # type: ignore[arg-type]


def _positive(owner: str, name: str, value: object) -> float:
    v = _finite(owner, name, value)
    if v <= 0.0:
        _fail(owner, name, value, "must be > 0")
    return v


def _nonnegative(owner: str, name: str, value: object) -> float:
    v = _finite(owner, name, value)
    if v < 0.0:
        _fail(owner, name, value, "must be >= 0")
    return v


def along_row(cell: Cell, row: Sequence[Cell]) -> tuple[float, float, float]:
    """m, (the cell's centre, its row's two ends) as coordinates along the cell's
    tangent: the frame in which :func:`corner_setback` measures from a row's end."""
    tx, ty = cell.tangent
    along = [(c.centre[0] * tx + c.centre[1] * ty, c.width) for c in row]
    return (cell.centre[0] * tx + cell.centre[1] * ty,
            min(a - 0.5 * w for a, w in along), max(a + 0.5 * w for a, w in along))


def corner_setback(along: float, radius: float) -> float:
    """m, how far a rounded corner of ``radius`` (m) sets the outline back (inward,
    along the row's normal) at ``along`` m from the row's end: radius -
    sqrt(radius^2 - (radius - along)^2) within the arc (along < radius), 0 beyond it.
    A square corner (radius 0) sets nothing back."""
    if radius <= 0.0 or along >= radius:
        return 0.0
    u = max(along, 0.0)
    return radius - math.sqrt(max(radius * radius - (radius - u) ** 2, 0.0))


def _split(length: float, cell_width: float) -> int:
    return max(1, math.ceil(length / cell_width * (1.0 - 1e-12)))


def _bump(u: float) -> float:
    """Integral from -inf to u of a raised-cosine bump of unit area on [-1, 1]."""
    if u <= -1.0:
        return 0.0
    if u >= 1.0:
        return 1.0
    return 0.5 * (u + 1.0) + math.sin(math.pi * u) / (2.0 * math.pi)


def _pillar_factors(xs: list[float], half: float, bands: list[float], outline: Outline
                    ) -> list[float]:
    """Stiffness factors of cells centred at xs (body frame, half width ``half`` each):
    1 plus (``pillar_factor`` - 1) times a raised-cosine bump at each pillar, of peak 1
    and ``pillar_width`` at half height (2 pillar_width wide at its foot), averaged over
    the cell (a smooth field: the cells' factors converge as the cells shrink); then
    scaled to a mean of 1 by width."""
    w = outline.pillar_width
    raw = []
    for x in xs:
        mean = sum(w * (_bump((x + half - b) / w) - _bump((x - half - b) / w))
                   for b in bands) / (2.0 * half)
        raw.append(1.0 + (outline.pillar_factor - 1.0) * mean)
    scale = sum(raw) / len(raw)
    return [r / scale for r in raw]


def row_cells(outline: Outline, *, length: float, width: float, cg_front: float,
              front_depth: float, total_mass: float, front_share: list[tuple[float, float, float]]
              ) -> tuple[Cell, ...]:
    """The cells of an outline (front row, left side, right side, rear row).

    length, width: m, the vehicle's plan outline; cg_front: m, centre of mass to the
    front face; front_depth: m, the front crush zone; total_mass: kg;
    front_share: the front load paths as (y_right, y_left, share) in the model frame
    (y left), their shares adding up to 1. Raises ValueError if the crush zones leave
    no room for the sides.
    """
    o = outline
    rear_depth = o.rear_depth if o.rear_depth is not None else 0.15 * length
    side_len = length - front_depth - rear_depth
    limit = min(0.5 * width, front_depth, rear_depth)
    if o.corner_radius > limit:
        _fail("Outline", "corner_radius", o.corner_radius,
              f"must be at most half the width and the crush zones' depths ({limit:g} m)")
    if side_len < o.cell_width:
        _fail("Outline", "rear_depth", rear_depth,
              f"the crush zones (front {front_depth:g} m, rear {rear_depth:g} m) leave "
              f"{side_len:g} m of the {length:g} m vehicle for the cabin; need at least one "
              f"cell ({o.cell_width:g} m)")
    if 2.0 * o.side_depth >= width:
        _fail("Outline", "side_depth", o.side_depth,
              f"two sides' travel must be less than the width {width:g} m")
    travel = o.side_travel if o.side_travel is not None else 0.45 * width
    if o.side_travel is None and travel <= o.side_depth:
        travel = o.side_depth  # a narrow vehicle: the stop stays at side_depth
    if 2.0 * travel >= width:
        _fail("Outline", "side_travel", travel,
              f"two sides' travel must be less than the width {width:g} m")
    half_w = 0.5 * width
    cells: list[Cell] = []
    # front: left (+y) to right, J211 y increasing
    nf = _split(width, o.cell_width)
    wf = width / nf
    shares = []
    for j in range(nf):
        y_hi = half_w - j * wf
        y_lo = y_hi - wf
        s = 0.0
        for lo, hi, share in front_share:
            s += share * max(0.0, min(hi, y_hi) - max(lo, y_lo)) / (hi - lo)
        shares.append(s)
    total_share = sum(shares)
    shares = [s / total_share for s in shares]
    mf = o.front_mass * total_mass
    floor = 0.1 / nf  # a cell that carries (almost) nothing still has some mass
    weights = [max(sh, floor) for sh in shares]
    for j in range(nf):
        y = half_w - (j + 0.5) * wf
        cells.append(Cell(row="front", index=j, centre=(cg_front, y), normal=(1.0, 0.0),
                          width=wf, depth=front_depth, station=-y, factor=1.0,
                          share=shares[j], mass=mf * weights[j] / sum(weights)))
    # sides: rear to front, in three stretches (the rear zone, the cabin, the front
    # zone); the zones' cells ride on the corner cells of the front and rear rows
    x_back = cg_front - length
    x_cabin = x_back + rear_depth
    stretches = [(x_back, rear_depth, "rear"), (x_cabin, side_len, ""),
                 (cg_front - front_depth, front_depth, "front")]
    xs, ws, zone = [], [], []
    for x0, span, z in stretches:
        n = _split(span, o.cell_width)
        xs += [x0 + (k + 0.5) * span / n for k in range(n)]
        ws += [span / n] * n
        zone += [z] * n
    b_pillar = (cg_front - o.b_pillar) if o.b_pillar is not None else x_cabin + 0.5 * side_len
    bands = [cg_front - front_depth - 0.5 * o.pillar_width, b_pillar,
             x_cabin + 0.5 * o.pillar_width]
    cabin = [k for k, z in enumerate(zone) if not z]
    cabin_factors = _pillar_factors([xs[k] for k in cabin], 0.5 * ws[cabin[0]], bands, o)
    factors = [o.fender_factor] * len(xs)
    for k, f in zip(cabin, cabin_factors, strict=False):
        factors[k] = f
    nf, nr = _split(width, o.cell_width), _split(width, o.cell_width)
    carriers = {("left", "front"): "front0", ("right", "front"): f"front{nf - 1}",
                ("left", "rear"): "rear0", ("right", "rear"): f"rear{nr - 1}"}
    # mass by width and stiffness factor, so that the cells' stiffness over mass (and
    # with it the timestep) is the same all along
    weight = sum(w * f for w, f in zip(ws, factors, strict=False))
    for row, sign in (("left", 1.0), ("right", -1.0)):
        for k, x in enumerate(xs):
            cells.append(Cell(row=row, index=k, centre=(x, sign * half_w), normal=(0.0, sign),
                              width=ws[k], depth=travel, station=x, factor=factors[k],
                              share=0.0,
                              mass=o.side_mass * total_mass * ws[k] * factors[k] / weight,
                              carrier=carriers.get((row, zone[k]), "")))
    # rear: left to right
    wr = width / nr
    mr = o.rear_mass * total_mass / nr
    for j in range(nr):
        y = half_w - (j + 0.5) * wr
        cells.append(Cell(row="rear", index=j, centre=(x_back, y), normal=(-1.0, 0.0),
                          width=wr, depth=rear_depth, station=-y, factor=1.0, share=0.0,
                          mass=mr))
    return tuple(cells)


def scaled_element(e: AnyElement, share: float) -> AnyElement:
    """A copy of element ``e`` whose forces are ``share`` times its own (same
    deflections: tables, gaps, slack and free play unchanged)."""
    if isinstance(e, Crush):
        return replace(e, loading=tuple((d, f * share) for d, f in e.loading),
                       unloading_stiffness=e.unloading_stiffness * share,
                       loading_damping=e.loading_damping * share)
    if isinstance(e, Spring):
        return replace(e, k=e.k * share)
    if isinstance(e, Damper):
        return replace(e, c=e.c * share)
    if isinstance(e, (Kelvin, Maxwell)):
        return replace(e, k=e.k * share, c=e.c * share)
    if isinstance(e, StandardSolid):
        return replace(e, k1=e.k1 * share, k2=e.k2 * share, c=e.c * share)
    if isinstance(e, Belt):
        limit = None if e.load_limit is None else e.load_limit * share
        return replace(e, k=e.k * share, load_limit=limit)
    raise ValueError(f"{e.owner}: cannot be shared out across the front cells")
