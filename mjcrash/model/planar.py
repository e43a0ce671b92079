"""3D (planar) impacts as frozen, validated, keyword-only dataclasses (SI units, rad).

A vehicle in a 3D scene (:class:`Vehicle3D`) wraps a 1-D :class:`~mjcrash.model.Vehicle`:

* one of its masses (``body``, default the reference mass) becomes a rigid body with
  planar freedom (x, y, yaw) about the vehicle's centre of mass, with the vehicle's
  yaw inertia (given, or from its outline box through trimesh);
* its other masses (engine, occupant, ...) ride on the body's axis on slide joints,
  as in 1-D, joined by the same elements;
* its plan outline is crushable all round: rows of cells across the front, along both
  sides and across the rear (:mod:`mjcrash.model.outline`), each a light body on a slide
  along its row's inward normal with its own crush law. Every element that ends on
  ``barrier`` in 1-D is shared out across the front cells by the load-path layout
  (``paths``, ``path_edges``, ``path_shares``: a path's share spread over its width);
  the sides and the rear carry CRASH3 laws. The cells meet the partner through MuJoCo
  contact with friction, so geometry decides which of them engage and glancing
  contacts slide;
* optionally (``wheel``) a stiff lump per front wheel behind the front cells, driven
  back into the hinge pillar and sill once the front ahead of it has crushed
  (:mod:`mjcrash.model.wheel`).

Inputs are in the model's frame: x forward, y to the left, z up, angles
counter-clockwise (the outputs of a run are in SAE J211 axes, see
:mod:`mjcrash.engine.reduce_planar`). A cell's *crush* is its inward displacement
relative to the body (m, >= 0). Partners (:class:`RigidWall`, :class:`OffsetBarrier`,
:class:`DeformableBarrier`, :class:`Pole`, or a second vehicle in
:class:`VehicleImpact3D`) are placed so that the first contact is at t = 0;
:func:`mjcrash.model.layout.layout` gives that initial geometry.

This module imports no MuJoCo; trimesh is imported only to compute a yaw inertia
from an outline.
"""

from __future__ import annotations

import functools
import math
import warnings
from dataclasses import dataclass, field, replace
from typing import ClassVar

from . import geometry2d
from .barriers import (
    BARRIER_TYPES,
    EDGE_TOL,
    AnyBarrier,
    DeformableBarrier,
    OffsetBarrier,
    Pole,
    RigidWall,
    Side,
    side_name,
)
from .beam import BumperBeam
from .checks import fail as _fail
from .checks import finite as _finite
from .checks import nonnegative as _nonnegative
from .checks import positive as _positive
from .checks import valid_name as _name
from .elements import BARRIER, SLED, AnyElement, Crush
from .meta import COUNT, FLAG, INERTIA, TEXT, quantity, series
from .outline import (
    ROWS,
    Cell,
    Outline,
    cell_law,
    held,
    row_cells,
    scaled_element,
    stop_damping,
)
from .scenario import Scenario
from .vehicle import Vehicle
from .wheel import Wheel, WheelLump, wheel_law

__all__ = [
    "BARRIER_TYPES", "SCENARIO_TYPES_3D", "AnyBarrier", "BarrierImpact3D", "BumperBeam",
    "DeformableBarrier", "OffsetBarrier", "Pole", "PoleMissWarning", "RigidWall", "Side",
    "Vehicle3D", "VehicleImpact3D", "scaled_element", "yaw_inertia_of_box",
]

G0 = 9.80665
#: names a 3D vehicle reserves for its channels (besides <row><i>, beam<i>, face<i>)
RESERVED = ("body", "tyres", "contact")
#: a vehicle's beam links' channel prefixes (<veh>/<prefix><j>), by the row they join
BEAM_PREFIXES = ("beam", "beam_rear", "beam_left", "beam_right")
#: m, z band of the cells' capsules (the bumper height)
CELL_Z = 0.5
#: m, lower edge of the deformable barrier's face above the ground
FACE_Z0 = 0.2
#: m, how far two outlines may overlap at t = 0 (rounding of placed positions)
OVERLAP_TOL = 1e-6
#: chords per rounded corner of :meth:`Vehicle3D.outline_polygon`
CORNER_SEGMENTS = 8


class PoleMissWarning(UserWarning):
    """The pole lies beside the vehicle's path: the run shows the vehicle passing it."""


def _count(owner: str, name: str, value: object, lo: int, hi: int) -> int:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or value != int(value):
        _fail(owner, name, value, "must be a whole number")
    v = int(value)  # type: ignore[arg-type]
    if not lo <= v <= hi:
        _fail(owner, name, value, f"must be between {lo} and {hi}")
    return v


def _reserved(name: str) -> bool:
    if name in RESERVED:
        return True
    for prefix in ROWS + BEAM_PREFIXES + ("face", "wheel"):
        if name.startswith(prefix) and name[len(prefix):].isdigit():
            return True
    return False


# ---------------------------------------------------------------------------------
# The vehicle


@dataclass(frozen=True, kw_only=True)
class Vehicle3D:
    """A vehicle with planar freedom and a crushable outline (see the module doc).

    Attributes:
        vehicle: the 1-D description (masses, elements, outline size).
        paths: number of load paths across the front (1..32): how the front elements
            are shared out across the width (the cells are finer, see ``outline``).
        path_edges: m, the paths' lateral boundaries from right to left (paths + 1
            values, increasing, from -width/2 to +width/2); None: equal widths.
        path_shares: fraction of the front elements each path carries (sum 1); None:
            the two outer paths (the rails) twice as much as each inner one.
        beam: the bumper beam between neighbouring front cells
            (:class:`~mjcrash.model.beam.BumperBeam`; off by default, as the built-in
            scenes have it: no test here sets its stiffness).
        rear_beam: the same between neighbouring rear cells (off by default).
        side_beam: the same along each side's cells (sill, door beams; off by default).
        body: the mass that is the rigid body; None: the vehicle's reference mass.
        yaw_inertia: kg m^2, of the whole vehicle about its centre of mass; None:
            from the outline box (length x width x height) through trimesh.
        cg_to_front: m, distance from the centre of mass to the front face; None:
            the mass-weighted mean of the masses' ``x`` (half the length if all are 0).
        crush_zone: m, depth of the crushable front (the front cells' travel); None:
            0.2 x length.
        wheelbase, track: m; None: 0.6 x length and 0.85 x width (axles centred on
            the length).
        braked: tyres locked (friction also along the vehicle axis), else free rolling
            (friction across it only).
        outline: the cells all round (:class:`~mjcrash.model.outline.Outline`).
        wheel: the front wheels as stiff lumps behind the front cells
            (:class:`~mjcrash.model.wheel.Wheel`); None (the default) or mass 0: none,
            the model without them. Off by default because its values are estimates
            fitted to no test and it matters only where the front crush reaches the
            wheels (small and low overlaps); the built-in small-overlap scene turns it on.
    """

    vehicle: Vehicle
    paths: int = field(default=4, metadata=COUNT)
    path_edges: tuple[float, ...] | None = field(default=None, metadata=series("length"))
    path_shares: tuple[float, ...] | None = field(default=None, metadata=series("dimensionless"))
    beam: BumperBeam = field(default_factory=BumperBeam)
    rear_beam: BumperBeam = field(default_factory=BumperBeam)
    side_beam: BumperBeam = field(default_factory=BumperBeam)
    body: str | None = field(default=None, metadata=TEXT)
    yaw_inertia: float | None = field(default=None, metadata=INERTIA)
    cg_to_front: float | None = field(default=None, metadata=quantity("length"))
    crush_zone: float | None = field(default=None, metadata=quantity("length"))
    wheelbase: float | None = field(default=None, metadata=quantity("length"))
    track: float | None = field(default=None, metadata=quantity("length"))
    braked: bool = field(default=False, metadata=FLAG)
    outline: Outline = field(default_factory=Outline)
    wheel: Wheel | None = None

    def __post_init__(self) -> None:
        v = self.vehicle
        if not isinstance(v, Vehicle):
            _fail("Vehicle3D", "vehicle", v, "must be a Vehicle")
        o = f"Vehicle3D({v.name!r})"
        n = _count(o, "paths", self.paths, 1, 32)
        object.__setattr__(self, "paths", n)
        half = 0.5 * v.width
        if self.path_edges is not None:
            edges = tuple(_finite(o, "path_edges", e) for e in self.path_edges)
            if len(edges) != n + 1:
                _fail(o, "path_edges", self.path_edges,
                      f"needs paths + 1 = {n + 1} lateral boundaries (right to left)")
            for i in range(n):
                if not edges[i + 1] > edges[i]:
                    _fail(o, f"path_edges[{i + 1}]", edges[i + 1],
                          f"must be greater than the previous edge {edges[i]!r}")
            if edges[0] > -half + EDGE_TOL or edges[-1] < half - EDGE_TOL:
                _fail(o, "path_edges", self.path_edges,
                      f"the vehicle (width {v.width:g} m, sides at -{half:g} and {half:g} m) "
                      f"is wider than its load paths (from {edges[0]:g} to {edges[-1]:g} m): "
                      "the paths must cover the whole front")
            if edges[0] < -half - EDGE_TOL or edges[-1] > half + EDGE_TOL:
                _fail(o, "path_edges", self.path_edges,
                      f"the load paths (from {edges[0]:g} to {edges[-1]:g} m) stick out of "
                      f"the vehicle (width {v.width:g} m): the outer edges must be its sides")
            object.__setattr__(self, "path_edges", edges)
        if self.path_shares is not None:
            shares = tuple(_nonnegative(o, "path_shares", s) for s in self.path_shares)
            if len(shares) != n:
                _fail(o, "path_shares", self.path_shares, f"needs one share per path ({n})")
            if abs(sum(shares) - 1.0) > 1e-9:
                _fail(o, "path_shares", self.path_shares,
                      f"must add up to 1 (they add up to {sum(shares):.12g})")
            object.__setattr__(self, "path_shares", shares)
        for attr in ("beam", "rear_beam", "side_beam"):
            if not isinstance(getattr(self, attr), BumperBeam):
                _fail(o, attr, getattr(self, attr), "must be a BumperBeam")
        if not isinstance(self.outline, Outline):
            _fail(o, "outline", self.outline, "must be an Outline")
        if self.wheel is not None and not isinstance(self.wheel, Wheel):
            _fail(o, "wheel", self.wheel, "must be a Wheel or None")
        if not isinstance(self.braked, bool):
            _fail(o, "braked", self.braked, "must be true or false")
        for attr in ("yaw_inertia", "cg_to_front", "crush_zone", "wheelbase", "track"):
            if getattr(self, attr) is not None:
                object.__setattr__(self, attr, _positive(o, attr, getattr(self, attr)))
        if self.body is not None:
            _name(o, "body", self.body)
            names = [m.name for m in v.masses]
            if self.body not in names:
                _fail(o, "body", self.body, f"names no mass of the vehicle (known: "
                      f"{', '.join(names)})")
        # the 1-D description must fit a 3D front
        if not v.ends(BARRIER):
            _fail(o, "vehicle", v.name, "no element has an end on 'barrier': the front "
                  "cells would carry nothing")
        if v.ends(SLED):
            _fail(o, "vehicle", v.name, f"elements end on 'sled' ({v.ends(SLED)[0].name}); "
                  "a 3D vehicle's front ends on 'barrier'")
        words = "body, tyres, contact, front<i>, left<i>, right<i>, rear<i>, beam<i>, " \
                "beam_rear<i>, beam_left<i>, beam_right<i>, face<i>, wheel<i>"
        for m in v.masses:
            if _reserved(m.name) and m.name != self.body_mass:
                _fail(o, "vehicle", m.name, f"mass name {m.name!r} is reserved in 3D scenes "
                      f"({words})")
        for e in v.elements:
            if _reserved(e.name):
                _fail(o, "vehicle", e.name, f"element name {e.name!r} is reserved in 3D "
                      f"scenes ({words})")
        if self.crush_zone is not None and self.crush_zone >= v.length:
            _fail(o, "crush_zone", self.crush_zone,
                  f"must be shorter than the vehicle (length {v.length:g} m)")
        if self.cg_to_front is not None and self.cg_to_front >= v.length:
            _fail(o, "cg_to_front", self.cg_to_front,
                  f"must lie inside the vehicle (length {v.length:g} m)")
        if self.wheelbase is not None and self.wheelbase >= v.length:
            _fail(o, "wheelbase", self.wheelbase, f"must be shorter than the vehicle "
                  f"(length {v.length:g} m)")
        if self.track is not None and self.track > v.width:
            _fail(o, "track", self.track, f"must not exceed the width {v.width:g} m")
        try:
            cells = self.cells
        except ValueError as exc:
            raise ValueError(f"{o}.outline: {exc}") from None
        if self.body_share <= 0.0:
            _fail(o, "outline", self.outline,
                  f"the cells ({sum(c.mass for c in cells):g} kg) and wheels "
                  f"({sum(w.mass for w in self.wheels):g} kg) would take all of the body "
                  f"mass {v.mass(self.body_mass).mass:g} kg")
        a = self.cg_front
        front_axle = 0.5 * (v.length - self.wheelbase_m)
        if not front_axle < a < front_axle + self.wheelbase_m:
            _fail(o, "cg_to_front", a, f"the centre of mass must lie between the axles "
                  f"({front_axle:g} and {front_axle + self.wheelbase_m:g} m behind the front)")
        w = self.wheel
        if w is not None and w.enabled:
            if w.radius >= front_axle:
                _fail(o, "wheel.radius", w.radius, f"the tyre must lie behind the front face "
                      f"(the front axle is {front_axle:g} m behind it)")
            if 0.5 * (self.track_m + w.width) > 0.5 * v.width:
                _fail(o, "wheel.width", w.width, f"the tyre must lie inside the outline: half "
                      f"the track ({0.5 * self.track_m:g} m) plus half the tyre's width is "
                      f"more than half the vehicle's width {0.5 * v.width:g} m")

    # -- derived layout (SI) --------------------------------------------------------
    @property
    def name(self) -> str:
        return self.vehicle.name

    @property
    def v(self) -> Vehicle:
        return self.vehicle

    @property
    def body_mass(self) -> str:
        """Name of the 1-D mass that is the rigid body."""
        return self.body if self.body is not None else self.v.reference

    @property
    def riders(self) -> tuple[str, ...]:
        """The masses that ride on the body's axis (all but the body)."""
        return tuple(m.name for m in self.v.masses if m.name != self.body_mass)

    @property
    def total_mass(self) -> float:
        """kg, the vehicle's mass (the cells are part of it)."""
        return self.v.total_mass

    @property
    def body_share(self) -> float:
        """kg, the rigid body's own mass (its 1-D mass less the cells' masses)."""
        return self.v.mass(self.body_mass).mass - sum(c.mass for c in self.cells) - \
            sum(w.mass for w in self.wheels)

    @property
    def edges(self) -> tuple[float, ...]:
        """m, lateral boundaries of the load paths, right to left (model frame, y left)."""
        if self.path_edges is not None:
            return self.path_edges
        w = self.v.width
        return tuple(-0.5 * w + w * i / self.paths for i in range(self.paths + 1))

    @property
    def shares(self) -> tuple[float, ...]:
        """Fraction of the front elements each load path carries."""
        if self.path_shares is not None:
            return self.path_shares
        n = self.paths
        if n <= 2:
            return tuple(1.0 / n for _ in range(n))
        w = [2.0] + [1.0] * (n - 2) + [2.0]
        return tuple(x / sum(w) for x in w)

    @property
    def crush_depth(self) -> float:
        """m, depth of the crushable front (the front cells' travel)."""
        return self.crush_zone if self.crush_zone is not None else 0.2 * self.v.length

    @property
    def wheelbase_m(self) -> float:
        return self.wheelbase if self.wheelbase is not None else 0.6 * self.v.length

    @property
    def track_m(self) -> float:
        return self.track if self.track is not None else 0.85 * self.v.width

    @property
    def cg_front(self) -> float:
        """m, distance from the centre of mass to the front face."""
        if self.cg_to_front is not None:
            return self.cg_to_front
        v = self.v
        if all(m.x == 0.0 for m in v.masses):
            return 0.5 * v.length
        return sum(m.mass * m.x for m in v.masses) / v.total_mass

    def station(self, mass: str) -> float:
        """m, fore-aft position of a mass in the vehicle frame (origin: centre of mass);
        masses without stations (all x = 0) sit at the centre of mass."""
        v = self.v
        if all(m.x == 0.0 for m in v.masses):
            return 0.0
        return self.cg_front - v.mass(mass).x

    @property
    def yaw_inertia_total(self) -> float:
        """kg m^2, the whole vehicle's yaw inertia about its centre of mass."""
        if self.yaw_inertia is not None:
            return self.yaw_inertia
        v = self.v
        return yaw_inertia_of_box(v.total_mass, v.length, v.width, v.height)

    @property
    def tyres(self) -> tuple[tuple[float, float, float], ...]:
        """(x, y, static normal load N) of the four tyres in the vehicle frame:
        front right, front left, rear right, rear left."""
        v = self.v
        a = self.cg_front
        xf = a - 0.5 * (v.length - self.wheelbase_m)  # front axle ahead of the CG
        xr = xf - self.wheelbase_m
        w = v.total_mass * G0
        nf = w * (-xr) / self.wheelbase_m
        nr = w * xf / self.wheelbase_m
        t = 0.5 * self.track_m
        return ((xf, -t, 0.5 * nf), (xf, t, 0.5 * nf), (xr, -t, 0.5 * nr), (xr, t, 0.5 * nr))

    @property
    def wheels(self) -> tuple[WheelLump, ...]:
        """The front wheel lumps, left then right (none without an enabled ``wheel``):
        at the front axle, half the track to each side (:mod:`mjcrash.model.wheel`)."""
        w = self.wheel
        if w is None or not w.enabled:
            return ()
        x = self.tyres[0][0]
        t = 0.5 * self.track_m
        return tuple(WheelLump(index=j, centre=(x, y), mass=w.mass, radius=w.radius,
                               width=w.width, travel=w.travel)
                     for j, y in enumerate((t, -t)))

    def wheel_elements(self, lump: WheelLump) -> tuple[AnyElement, ...]:
        """The law of a wheel lump: ``stop`` between it and the body mass
        (:func:`~mjcrash.model.wheel.wheel_law`)."""
        assert self.wheel is not None
        return (wheel_law(self.wheel, lump.name, self.body_mass),)

    def front_elements(self) -> tuple[AnyElement, ...]:
        """The 1-D elements that end on ``barrier`` (shared out across the front cells)."""
        return self.v.ends(BARRIER)

    @functools.cached_property
    def cells(self) -> tuple[Cell, ...]:
        """The outline's cells: front (left to right), left and right sides (rear to
        front), rear (left to right); see :func:`mjcrash.model.outline.row_cells`."""
        e = self.edges
        paths = [(e[i], e[i + 1], s) for i, s in enumerate(self.shares)]
        return row_cells(self.outline, length=self.v.length, width=self.v.width,
                         cg_front=self.cg_front, front_depth=self.crush_depth,
                         total_mass=self.total_mass, front_share=paths)

    def cell(self, name: str) -> Cell:
        """The cell called ``name`` (``front3``, ...); KeyError if none."""
        for c in self.cells:
            if c.name == name:
                return c
        raise KeyError(f"Vehicle3D({self.name!r}) has no cell {name!r}")

    def row(self, name: str) -> tuple[Cell, ...]:
        """The cells of one row ("front", "left", "right" or "rear"), in order."""
        return tuple(c for c in self.cells if c.row == name)

    def beams(self) -> tuple[tuple[str, BumperBeam, str], ...]:
        """(row, its beam, its links' channel prefix) of each row: ``beam`` across the
        front, ``rear_beam`` across the rear, ``side_beam`` along both sides."""
        return tuple(zip(("front", "rear", "left", "right"),
                         (self.beam, self.rear_beam, self.side_beam, self.side_beam),
                         BEAM_PREFIXES, strict=True))

    @functools.cached_property
    def _cell_laws(self) -> dict[str, tuple[Cell, tuple[AnyElement, ...]]]:
        """Cell name -> (the cell, its laws), made once: the laws are validated
        dataclasses, and the builder, the reduction and the warnings each ask for every
        cell's (a 3D case's metrics asked 400 times, 55 ms)."""
        return {c.name: (c, self._make_cell_elements(c)) for c in self.cells}

    def cell_elements(self, cell: Cell) -> tuple[AnyElement, ...]:
        """The laws of one cell. Front: its copies of the front elements scaled by its
        share, the end that was ``barrier`` now the cell; other rows: its CRASH3 law
        (``front`` = the cell, ``rear`` = the body mass). A crush law between the cell
        and the body without a gap holds its permanent set
        (:class:`~mjcrash.model.outline.CellCrush`), so the dent stays."""
        known = self._cell_laws.get(cell.name)
        if known is not None and (known[0] is cell or known[0] == cell):
            return known[1]
        return self._make_cell_elements(cell)

    def _make_cell_elements(self, cell: Cell) -> tuple[AnyElement, ...]:
        if cell.row == "front":
            if cell.share == 0.0:
                return ()
            out = []
            for e in self.front_elements():
                c = scaled_element(e, cell.share)
                front = cell.name if e.front == BARRIER else e.front
                rear = cell.name if e.rear == BARRIER else e.rear
                c = replace(c, front=front, rear=rear)
                if isinstance(c, Crush) and c.gap == 0.0 and front == cell.name and \
                        rear == self.body_mass:
                    c = held(c, cell.mass)
                out.append(c)
            return tuple(out)
        stiffness = (self.outline.rear_stiffness() if cell.row == "rear"
                     else self.outline.side_stiffness())
        side = cell.row != "rear"
        law = cell_law("crush", stiffness, cell.width, cell.factor, self.outline.unloading,
                       knee=self.outline.side_depth if side else None,
                       knee_factor=self.outline.cabin_factor if side else 1.0)
        return (replace(law, front=cell.name, rear=self.body_mass,
                        stop_damping=stop_damping(law.unloading_stiffness, cell.mass)),)

    def outline_polygon(self) -> tuple[tuple[float, float], ...]:
        """The footprint in the vehicle frame (m), counterclockwise: the rectangle, its
        corners rounded by ``outline.corner_radius`` (CORNER_SEGMENTS chords each)."""
        v = self.v
        a = self.cg_front
        h = 0.5 * v.width
        radius = self.outline.corner_radius
        if radius <= 0.0:
            return ((a, -h), (a, h), (a - v.length, h), (a - v.length, -h))
        b = a - v.length
        centres = ((a - radius, -h + radius), (a - radius, h - radius),
                   (b + radius, h - radius), (b + radius, -h + radius))
        points = []
        for k, (cx, cy) in enumerate(centres):
            for j in range(CORNER_SEGMENTS + 1):
                phi = 0.5 * math.pi * (k - 1 + j / CORNER_SEGMENTS)
                points.append((cx + radius * math.cos(phi), cy + radius * math.sin(phi)))
        return tuple(points)


def yaw_inertia_of_box(mass: float, length: float, width: float, height: float) -> float:
    """kg m^2, yaw inertia of a solid box outline of uniform density (through trimesh)."""
    import trimesh

    box = trimesh.creation.box(extents=(length, width, height))
    box.density = mass / box.volume
    return float(box.moment_inertia[2, 2])


# ---------------------------------------------------------------------------------
# Scenarios


def _friction(o: str, name: str, value: object) -> float:
    v = _nonnegative(o, name, value)  # type: ignore[arg-type]
    if v > 3.0:
        _fail(o, name, value, "must be at most 3 (a friction coefficient)")
    return v


def _angle(o: str, name: str, value: object) -> float:
    v = _finite(o, name, value)  # type: ignore[arg-type]
    if abs(v) > 2.0 * math.pi:
        _fail(o, name, value, "must be within +-2 pi rad (+-360 deg)")
    return v


@dataclass(frozen=True, kw_only=True)
class BarrierImpact3D(Scenario):
    """A 3D vehicle at ``speed`` (m/s) into a barrier or pole, first contact at t = 0.

    The vehicle travels along +x (the world frame of the barrier); ``heading`` (rad,
    counter-clockwise) turns its axis away from its direction of travel: the oblique
    side-pole test (the vehicle moves 75 deg to its axis, toward its left) is
    ``heading = -75 deg``. Offset barriers need heading 0.

    ground_friction: tyre-road friction coefficient (planar tyre law, see the builder). = field(metadata=quantity("dimensionless"))
    contact_friction: friction coefficient between the vehicle and the barrier. = field(metadata=quantity("dimensionless"))
    """

    vehicle: Vehicle3D
    barrier: AnyBarrier = field(default_factory=RigidWall)
    speed: float = field(default=0.0, metadata=quantity("velocity"))
    heading: float = field(default=0.0, metadata=quantity("dimensionless"))
    ground_friction: float = field(default=0.7, metadata=quantity("dimensionless"))
    contact_friction: float = field(default=0.3, metadata=quantity("dimensionless"))
    kind: ClassVar[str] = "barrier_3d"

    def __post_init__(self) -> None:
        super().__post_init__()
        o = "BarrierImpact3D"
        if not isinstance(self.vehicle, Vehicle3D):
            _fail(o, "vehicle", self.vehicle, "must be a Vehicle3D")
        if not isinstance(self.barrier, tuple(BARRIER_TYPES.values())):
            _fail(o, "barrier", self.barrier, f"must be one of the barrier types "
                  f"{', '.join(BARRIER_TYPES)}")
        object.__setattr__(self, "speed", _positive(o, "speed", self.speed))
        object.__setattr__(self, "heading", _angle(o, "heading", self.heading))
        object.__setattr__(self, "ground_friction",
                           _friction(o, "ground_friction", self.ground_friction))
        object.__setattr__(self, "contact_friction",
                           _friction(o, "contact_friction", self.contact_friction))
        b = self.barrier
        w = self.vehicle.v.width
        if isinstance(b, (OffsetBarrier, DeformableBarrier)) and self.heading != 0.0:
            _fail(o, "heading", self.heading, f"an {b.kind} barrier needs heading 0 (its "
                  "overlap is a share of the vehicle's width across its path)")
        if isinstance(b, Pole):
            poly = geometry2d.rotate(self.vehicle.outline_polygon(), self.heading)
            if geometry2d.circle_first_contact(poly, 0.5 * b.diameter, b.offset) is None:
                lo, hi = geometry2d.y_extent(poly)
                warnings.warn(
                    f"BarrierImpact3D.barrier: the pole (diameter {b.diameter:g} m at lateral "
                    f"offset {b.offset:g} m) misses the vehicle (its outline spans "
                    f"{lo:g} to {hi:g} m across its path): the run shows it driving past",
                    PoleMissWarning, stacklevel=3)
        if isinstance(b, DeformableBarrier) and b.width < b.overlap * w - EDGE_TOL:
            _fail(o, "barrier", b.width, f"the deformable face ({b.width:g} m wide) is "
                  f"narrower than the overlap ({b.overlap:g} x {w:g} m)")

    @property
    def vehicles(self) -> tuple[Vehicle, ...]:
        return (self.vehicle.v,)

    @property
    def vehicles3d(self) -> tuple[Vehicle3D, ...]:
        return (self.vehicle,)


@dataclass(frozen=True, kw_only=True)
class VehicleImpact3D(Scenario):
    """Two 3D vehicles, in contact at t = 0 (geometry in a's frame: x forward, y left).

    Vehicle a starts at the origin heading +x. Vehicle b's centre of mass starts at
    lateral position ``offset`` (m, + left of a's centreline) and at ``longitudinal``
    (m, along a's axis; None: ahead of a, where the outlines just touch), heading
    ``heading`` (rad, counter-clockwise from a's heading: pi is head-on, pi/2 crosses
    from a's right to its left, 0 a rear-end impact from behind... of b ahead of a).

    Engineers' inputs instead of heading and offset:

    * ``impact_angle`` (rad): b's axis off head-on, counter-clockwise
      (heading = pi + impact_angle); give it or ``heading``;
    * ``overlap`` (fraction of a's width) or ``overlap_width`` (m): how much of a's
      width b's outline covers across a's axis, on a's ``overlap_side``
      ("left" = +y); give one of them or ``offset``.

    Speeds are along each vehicle's own velocity direction, which is its heading turned
    by ``crab_a`` / ``crab_b`` (rad, counter-clockwise; a moving barrier with crabbed
    wheels); b may stand still. :meth:`swapped` gives the same event seen from b.
    """

    vehicle_a: Vehicle3D
    vehicle_b: Vehicle3D
    speed_a: float = field(default=0.0, metadata=quantity("velocity"))
    speed_b: float = field(default=0.0, metadata=quantity("velocity"))
    heading: float = field(default=math.pi, metadata=quantity("dimensionless"))
    offset: float = field(default=0.0, metadata=quantity("length"))
    longitudinal: float | None = field(default=None, metadata=quantity("length"))
    ground_friction: float = field(default=0.7, metadata=quantity("dimensionless"))
    contact_friction: float = field(default=0.3, metadata=quantity("dimensionless"))
    impact_angle: float | None = field(default=None, metadata=quantity("dimensionless"))
    overlap: float | None = field(default=None, metadata=quantity("dimensionless"))
    overlap_width: float | None = field(default=None, metadata=quantity("length"))
    overlap_side: Side = field(default="left", metadata=TEXT)
    crab_a: float = field(default=0.0, metadata=quantity("dimensionless"))
    crab_b: float = field(default=0.0, metadata=quantity("dimensionless"))
    kind: ClassVar[str] = "vehicle_to_vehicle_3d"

    def __post_init__(self) -> None:
        super().__post_init__()
        o = "VehicleImpact3D"
        for attr in ("vehicle_a", "vehicle_b"):
            if not isinstance(getattr(self, attr), Vehicle3D):
                _fail(o, attr, getattr(self, attr), "must be a Vehicle3D")
        if self.vehicle_a.name == self.vehicle_b.name:
            _fail(o, "vehicle_b", self.vehicle_b.name, "the two vehicles need different names")
        for attr in ("speed_a", "speed_b", "heading", "offset"):
            object.__setattr__(self, attr, _finite(o, attr, getattr(self, attr)))
        for attr in ("crab_a", "crab_b"):
            v = _finite(o, attr, getattr(self, attr))
            if abs(v) >= 0.5 * math.pi:
                _fail(o, attr, v, "must be within +-90 deg (the velocity's angle to the axis)")
            object.__setattr__(self, attr, v)
        if self.longitudinal is not None:
            object.__setattr__(self, "longitudinal", _finite(o, "longitudinal", self.longitudinal))
        object.__setattr__(self, "ground_friction",
                           _friction(o, "ground_friction", self.ground_friction))
        object.__setattr__(self, "contact_friction",
                           _friction(o, "contact_friction", self.contact_friction))
        if self.impact_angle is not None:
            object.__setattr__(self, "impact_angle",
                               _angle(o, "impact_angle", self.impact_angle))
            if self.heading != math.pi:
                _fail(o, "impact_angle", self.impact_angle,
                      f"give impact_angle or heading ({self.heading!r}), not both")
        side_name(o, self.overlap_side)
        if self.overlap is not None:
            ov = _finite(o, "overlap", self.overlap)
            if not 0.0 < ov <= 1.0:
                _fail(o, "overlap", ov, "must be in (0, 1] (a fraction of a's width)")
            object.__setattr__(self, "overlap", ov)
        if self.overlap_width is not None:
            ow = _positive(o, "overlap_width", self.overlap_width)
            if ow > self.vehicle_a.v.width + EDGE_TOL:
                _fail(o, "overlap_width", ow, f"must not exceed a's width "
                      f"{self.vehicle_a.v.width:g} m")
            object.__setattr__(self, "overlap_width", ow)
        given = [n for n in ("offset", "overlap", "overlap_width")
                 if getattr(self, n) not in (None, 0.0)]
        if len(given) > 1:
            _fail(o, given[1], getattr(self, given[1]),
                  f"give one of offset, overlap, overlap_width (also given: {given[0]})")
        if given and given[0] != "offset":
            ov = self.overlap_length
            lo, hi = geometry2d.y_extent(geometry2d.rotate(self.vehicle_b.outline_polygon(),
                                                           self.b_heading))
            if ov > hi - lo + EDGE_TOL:
                _fail(o, given[0], getattr(self, given[0]),
                      f"b's outline spans {hi - lo:.6g} m across a's axis, less than the "
                      f"overlap {ov:.6g} m")
        x, y = self.b_position()  # raises when b is beside a's path
        (vax, vay), (vbx, vby) = self.velocity_a, self.velocity_b
        # b is placed by sliding it in along a's axis (or given by longitudinal): the
        # vehicles must close along that direction (or the line between them)
        if self.longitudinal is None:
            closing, along = vax - vbx, "a's axis"
        else:
            closing, along = ((vax - vbx) * x + (vay - vby) * y) / math.hypot(x, y), \
                "the line from a to b"
        if closing <= 0.0:
            _fail(o, "speed_b", self.speed_b,
                  f"the vehicles must close: a's velocity relative to b along {along} is "
                  f"{closing:.6g} m/s, must be > 0")

    @property
    def vehicles(self) -> tuple[Vehicle, ...]:
        return (self.vehicle_a.v, self.vehicle_b.v)

    @property
    def vehicles3d(self) -> tuple[Vehicle3D, ...]:
        return (self.vehicle_a, self.vehicle_b)

    @property
    def b_heading(self) -> float:
        """rad, b's heading in a's frame (counter-clockwise)."""
        return self.heading if self.impact_angle is None else math.pi + self.impact_angle

    @property
    def velocity_a(self) -> tuple[float, float]:
        """(vx, vy) of a in a's initial frame (m/s)."""
        return (self.speed_a * math.cos(self.crab_a), self.speed_a * math.sin(self.crab_a))

    @property
    def velocity_b(self) -> tuple[float, float]:
        """(vx, vy) of b in a's initial frame (m/s)."""
        d = self.b_heading + self.crab_b
        return (self.speed_b * math.cos(d), self.speed_b * math.sin(d))

    @property
    def overlap_length(self) -> float:
        """m, the overlap asked for (0 when the geometry is given by ``offset``)."""
        if self.overlap is not None:
            return self.overlap * self.vehicle_a.v.width
        return self.overlap_width if self.overlap_width is not None else 0.0

    @property
    def b_offset(self) -> float:
        """m, b's lateral position in a's frame: ``offset``, or the one that gives the
        overlap asked for (b's outline then covers that much of a's width)."""
        wa = self.vehicle_a.v.width
        ov = self.overlap_length
        if ov == 0.0:
            return self.offset
        lo, hi = geometry2d.y_extent(geometry2d.rotate(self.vehicle_b.outline_polygon(),
                                                       self.b_heading))
        if self.overlap_side == "left":  # b's lowest y at a's left side less the overlap
            return 0.5 * wa - ov - lo
        return -0.5 * wa + ov - hi

    def b_position(self) -> tuple[float, float]:
        """(x, y) of b's centre of mass in a's frame at t = 0 (m)."""
        pa = self.vehicle_a.outline_polygon()
        y = self.b_offset
        pb = geometry2d.rotate(self.vehicle_b.outline_polygon(), self.b_heading, 0.0, y)
        if self.longitudinal is not None:
            x = self.longitudinal
            depth = geometry2d.overlap_depth([(px + x, py) for px, py in pb], pa)
            if depth > OVERLAP_TOL:
                _fail("VehicleImpact3D", "longitudinal", x,
                      f"the outlines of the two vehicles overlap by {depth:.6g} m at t = 0")
            return (x, y)
        x = geometry2d.first_contact(pa, pb)
        if x is None:
            _fail("VehicleImpact3D", "offset", y,
                  f"vehicle b (heading {math.degrees(self.b_heading):g} deg) lies beside "
                  "vehicle a's path: the two never meet")
        assert x is not None
        return (x, y)

    def swapped(self) -> VehicleImpact3D:
        """The same event with the vehicles' roles swapped (b becomes a)."""
        x, y = self.b_position()
        h = self.b_heading
        c, s = math.cos(h), math.sin(h)
        # a's centre of mass in b's frame: R(-heading) (-(x, y))
        return replace(self, vehicle_a=self.vehicle_b, vehicle_b=self.vehicle_a,
                       speed_a=self.speed_b, speed_b=self.speed_a, heading=-h,
                       offset=s * x - c * y, longitudinal=-c * x - s * y,
                       impact_angle=None, overlap=None, overlap_width=None,
                       crab_a=self.crab_b, crab_b=self.crab_a)


SCENARIO_TYPES_3D: dict[str, type[Scenario]] = {
    c.kind: c for c in (BarrierImpact3D, VehicleImpact3D)
}
