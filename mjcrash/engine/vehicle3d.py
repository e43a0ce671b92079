"""One 3D vehicle into an MjSpec: the planar root body, its riders, its outline cells,
its tyres and its laws (used by :mod:`mjcrash.engine.build_planar`).

Bodies and joints (names prefixed ``<veh>/``):

* ``body``: the root, slides ``x``, ``y`` along the world axes and hinge ``yaw``
  through the centre of mass (the body frame origin, its initial heading the body's
  orientation, so qpos = 0 is the impact configuration);
* ``<mass>``: each rider (a 1-D mass other than the body) on a slide along the body's
  x axis, at its station;
* ``<row><j>`` (``front3``, ``left12``, ...): each outline cell
  (:mod:`mjcrash.model.outline`), a light body (a child of the root, or, for the side cells
  in the crush zones, of the corner cell they ride on) on a slide along its row's
  *inward* normal
  (qpos = the cell's crush, 0 its undeformed place, up to its travel, the hard stop;
  see "Rest stops" below), carrying a capsule that lies along the row just inside the
  outline, so
  the capsule's surface is the (dented) outline; neighbouring capsules meet with
  rounded ends, so a partner sliding along the outline rides over a step instead of
  catching on a square edge;
* ``wheel<j>`` (``wheel0`` left, ``wheel1`` right; only with an enabled
  :class:`~mjcrash.model.wheel.Wheel`): each front wheel lump, a child of the root at
  the front axle on a slide along the body's -x (qpos = its rearward travel, range
  [0, travel]), carrying a capsule along x (the tyre in plan view: its diameter long,
  its width across) in the cells' plane, colliding as the cells do.

A cell crushes along its row's normal only (one dof): an oblique contact crushes it by
its normal component and the cell carries the rest rigidly into the body, like the
structure behind a skin. Chosen over a second, shear dof per cell: that doubles the
cells' dofs (the step cost grows with them); the rounded capsules let a partner slide
over a shallow step. Known limit: a corner that has crushed a groove deeper than the
capsules meets the next cell's capsule end as a wall across the groove, and pushes on
it along that cell's row, which no law resists: the outlines interlock (in
``oblique_low_overlap_56kph`` without flanks single contacts carry 8 to 49 kN that way
for 35 ms and 358 kN at once), and whether a glancing impact catches or slides off then
depends on where the grooves' ends fall, i.e. on the cell width. Beams on the rows
(:mod:`mjcrash.model.beam`, off by default) drag a groove's neighbours in with it, so
its ends are ramps rather than walls: with them the glancing map's engagement changes
smoothly over overlap and angle (``analysis/report/glancing_map.md``, its fourth
variant).

Rest stops: what keeps a cell from moving out past its undeformed place. A cell whose
laws all hold their set (side and rear cells: one CRASH3 law to the body) is held there
by its law's elastic stop (:func:`mjcrash.laws.held_stop`: the unloading stiffness,
damped at :data:`~mjcrash.model.outline.STOP_DAMPING_RATIO` on the cell's mass), its
joint's lower limit only a backstop at -STOP_BACKSTOP. The others keep a rigid limit at
0: the front cells, whose laws to the riders (the engine stack) push them out with
forces the body must carry rigidly (an elastic stop let them out by up to 10 mm in
``small_overlap_64kph``), and each row's end cells, which a contact on the next row's
corner pushes along their slide with its friction (an elastic stop there is a tangential
spring: the sticking case of tests/test_impact3d.py then misses planar impact theory's
change of yaw rate by 2.4 %, against 1.3 % with the rigid stop). Why not rigid
everywhere: an idle cell pressed outward by the car's deceleration or yaw rests on its
limit, and each such limit is a row of the constraint solve every step
(``car_to_car_offset_50kph``: 163 rows a step, 112 of them limits, with rigid stops
everywhere; the rows per step of each scene are in ``analysis/bench_3d.py``). The
elastic stop lets an idle cell stand off its place by its inertial load over k_u: at
most 0.1 mm in the built-in scenes.

Groove flanks (``Outline.flank_slope`` > 0; off by default): each front and rear cell
carries, at each end it shares with a neighbour, a capsule (``<row><j>/flank_lo``,
``flank_hi``) from one radius below its capsule's axis end inward by ``flank_depth``,
leaning ``flank_slope`` (run over depth) into the neighbour's column. A corner in the
neighbour's groove then meets a face that leans back over it, and its push along the row
crushes this cell (by ``flank_slope`` of its travel along the row) instead of meeting a
wall: it ploughs on, and the row's crush laws, not a rigid catch, set the force along
the row. A flank meets the partner's cells and a deformable barrier's face strips, never
the partner's flanks (contype bits 4 and 8). Why only the front and rear rows: a side
cell's flanks would reach inward across the front and rear crush zones, where the front
and rear cells crush lengthwise and would meet them. Flanks never meet a pole
(:data:`~mjcrash.engine.build_planar.POLE_BIT`): a flank it reached would drag the
neighbour into its notch (the centred 254 mm pole of tests/test_simulate3d.py at 97 mm
cells: 484 mm wide at slope 0.25 when they met it, 291 mm without flanks, where the
issue's check allows the diameter plus two cells, 448 mm). They do meet a rigid block's
corner, which catches in a groove like a partner's (``small_overlap_64kph`` with flanks:
deepest cell 837 / 839 / 846 mm at 100 / 50 / 25 mm cells, without 859 / 845 / 869 mm,
``analysis/report/cell_convergence_flanks.md``), and a deformable barrier's face strips,
which are stepped like a dented outline (on in the two deformable-barrier scenes, whose
rebound caught on a strip's corner without them: their TOML says by how much). Why off
by default: they cost time and change little where no corner slides along a groove
(``car_to_car_offset_50kph``: a run of 0.513 s with them against 0.476 s without,
delta-V 16.799 against 16.765 m/s, yaw at the end -10.7 against -11.7 deg, each the same
to 0.1 deg at 90 mm cells; the rear-end, side, pole and wall scenes unchanged). Their
cost: more geoms (425 against 281 in ``oblique_low_overlap_56kph``), yet that scene runs
faster with them than without, its contacts fewer and lighter once nothing catches
(``analysis/bench_3d.py``).

Rounded corners (``Outline.corner_radius`` R > 0; square by default): the capsules
near a corner lie along the arc of radius R - r (r the capsule radius) about the
corner's centre, so the outline's surface is the rounded footprint of
:meth:`~mjcrash.model.planar.Vehicle3D.outline_polygon`, which the layout places; the
rows' capsules end where the arc meets its 45 degree line. Each cell still crushes along
its row's normal. A partner's corner that meets the arc is pushed sideways by the
contact normal: in a head-on car-to-car impact at 5 % overlap, two cars with R = 0.3 m
and flanks remove 3 % of the closing speed where square ones lock and remove 96 %
(``analysis/glancing_map.py``). Known limit: two dented side rows sliding past each
other in a long sideswipe can still lock capsule end on capsule end (the flanks serve
a corner in a groove, not two grooved rows): ``oblique_low_overlap_56kph`` with R =
0.3 m glances at 100 and 50 mm cells (striker delta-V 0.75 and 0.85 m/s) and locks at
25 mm (5.5 m/s), where the capsules are 12.5 mm thin; so that scene keeps square
corners.

Laws (fixed tendons, deflection = coef . qpos): front cells carry their shares of the
vehicle's front elements (``<veh>/<row><j>/<element>``, the end that was ``barrier`` the
cell), side and rear cells their CRASH3 law (``<veh>/<row><j>/structure``), riders the
vehicle's other elements as in 1-D, neighbouring front cells the bumper beam
(``<veh>/beam<j>``), neighbouring rear and side cells the rear and side ones
(``<veh>/beam_rear<j>``, ``beam_left<j>``, ``beam_right<j>``; a side cell's slide is
along its row's normal whether or not it rides on a corner cell, so a link on the two
cells' own slides is their relative crush), each link ``BumperBeam.link_stiffness`` of
the cells' pitch (:mod:`mjcrash.model.beam`), wheels their stop (``<veh>/wheel<j>/stop``).

Tyres (chosen: a planar friction law, not ground contact under gravity; gravity stays
off): each of the four tyres is a site on the body at its axle and track position and
carries a general actuator along the vehicle's lateral axis (and, if ``braked``, along
its longitudinal axis) with force ``F = -clip(mu N v / v_slip, -mu N, mu N)``: Coulomb
friction ``mu N`` regularised below ``v_slip`` = 0.1 m/s, N the tyre's static load
from the weight distribution between the axles (no load transfer).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import mujoco
import numpy as np

from ..model import CELL_Z, AnyElement, Belt, Vehicle3D
from ..model.layout import VehiclePose
from ..model.outline import (
    CAPSULE_RADIUS,
    Cell,
    along_row,
    corner_setback,
    rests_on_elastic_stop,
)
from ..model.wheel import WheelLump
from .spec import PendingElement, block_size, box_inertia

__all__ = ["CellSlot", "TYRE_SLIP", "VehicleParts", "WheelSlot", "add_vehicle", "cell_joint",
           "yaw_quat"]

#: m/s, sliding speed below which the tyre friction force is proportional to it
TYRE_SLIP = 0.1
#: a cell capsule's axis stops this many radii short of the cell's edges
INSET = 0.5
#: m, how far out past its undeformed place a cell whose law holds its set may go
#: before a rigid backstop: its law's elastic rest stop (:func:`mjcrash.laws.held_stop`)
#: holds it in place, so the joint's lower limit is only a backstop, and an idle cell
#: adds no limit row to the constraint solve
STOP_BACKSTOP = 0.05
#: the rows whose cells carry groove flanks (see the module docstring)
FLANK_ROWS = ("front", "rear")


@dataclass(frozen=True, kw_only=True)
class CellSlot:
    """An outline cell in the compiled model.

    cell: its description. body, dof, geom: model indices. anchor: (x, y) m, its
    body's origin at rest in the vehicle frame (the capsule's axis centre). axis:
    (x, y), the unit direction of its slide in the vehicle frame (inward). mass: kg;
    izz: kg m^2 about its own centre. carrier_dof, carrier_axis: the slide of the cell
    it rides on (-1 and (0, 0) for none).
    """

    cell: Cell
    body: int
    dof: int
    geom: int
    anchor: tuple[float, float]
    axis: tuple[float, float]
    mass: float
    izz: float
    carrier_dof: int = -1
    carrier_axis: tuple[float, float] = (0.0, 0.0)


@dataclass(frozen=True, kw_only=True)
class WheelSlot:
    """A front wheel lump in the compiled model.

    wheel: its description. body, dof, geom: model indices. anchor: (x, y) m, its body's
    origin at rest in the vehicle frame (the wheel's centre). axis: (-1, 0), its slide
    (rearward) in the vehicle frame. mass: kg; izz: kg m^2 about its own centre.
    """

    wheel: WheelLump
    body: int
    dof: int
    geom: int
    anchor: tuple[float, float]
    axis: tuple[float, float]
    mass: float
    izz: float


@dataclass(kw_only=True)
class VehicleParts:
    """What :func:`add_vehicle` put into the spec (names and numbers, before compiling)."""

    name: str
    vehicle: Vehicle3D
    pose: VehiclePose
    body_mass: float
    body_com: tuple[float, float]
    body_izz: float
    riders: list[dict]
    cells: list[dict]
    tyres: list[dict]
    wheels: list[dict]


def cell_joint(vehicle: str, cell: Cell) -> str:
    """The joint (and body) name of a cell."""
    return f"{vehicle}/{cell.name}"


def yaw_quat(yaw: float) -> list[float]:
    """The unit quaternion (w, x, y, z) of a rotation by ``yaw`` (rad) about z."""
    return [math.cos(0.5 * yaw), 0.0, 0.0, math.sin(0.5 * yaw)]


def _rigid_body(body: mujoco.MjsBody, mass: float, size: tuple[float, float, float],
                ipos: tuple[float, float, float] = (0.0, 0.0, 0.0)) -> list[float]:
    body.explicitinertial = True
    body.mass = mass
    body.ipos = list(ipos)
    body.iquat = [1.0, 0.0, 0.0, 0.0]
    inertia = box_inertia(mass, size)
    body.inertia = inertia
    return inertia


def add_vehicle(spec: mujoco.MjSpec, veh: Vehicle3D, pose: VehiclePose, *, group: int,
                ground_friction: float, pending: list[PendingElement]) -> VehicleParts:
    """Add one vehicle's bodies, joints, cell capsules (contype/conaffinity of
    ``group``: 1 or 2), tyre actuators and pending laws; return its parts."""
    v = veh.v
    name = veh.name
    heading = pose.heading
    root = spec.worldbody.add_body(name=f"{name}/body", pos=[pose.x, pose.y, 0.0],
                                   quat=yaw_quat(heading))
    c, s = math.cos(heading), math.sin(heading)
    root.add_joint(name=f"{name}/x", type=mujoco.mjtJoint.mjJNT_SLIDE,
                   axis=[c, -s, 0.0])  # world x in the body frame (R^T e_x)
    root.add_joint(name=f"{name}/y", type=mujoco.mjtJoint.mjJNT_SLIDE, axis=[s, c, 0.0])
    root.add_joint(name=f"{name}/yaw", type=mujoco.mjtJoint.mjJNT_HINGE, axis=[0.0, 0.0, 1.0])
    moment = np.zeros(2)
    izz_parts = 0.0
    riders = []
    for mname in veh.riders:
        m = v.mass(mname)
        size = m.size or block_size(m.mass)
        st = veh.station(mname)
        body = root.add_body(name=f"{name}/{mname}", pos=[st, 0.0, 0.5])
        inertia = _rigid_body(body, m.mass, size)
        body.add_joint(name=f"{name}/{mname}", type=mujoco.mjtJoint.mjJNT_SLIDE,
                       axis=[1.0, 0.0, 0.0])
        body.add_geom(name=f"{name}/{mname}", type=mujoco.mjtGeom.mjGEOM_BOX,
                      size=[x / 2 for x in size], material="mass")
        riders.append(dict(name=mname, mass=m.mass, station=st, izz=inertia[2]))
        moment += m.mass * np.array([st, 0.0])
        izz_parts += inertia[2] + m.mass * st * st
    cells = []
    other = 3 - group
    bodies: dict[str, tuple[mujoco.MjsBody, tuple[float, float]]] = {}
    cell_laws = {cell.name: veh.cell_elements(cell) for cell in veh.cells}
    # the cells that ride on another one come after it
    for cell in sorted(veh.cells, key=lambda c: bool(c.carrier)):
        r = min(CAPSULE_RADIUS, 0.5 * cell.width)
        nx, ny = cell.normal
        anchor = (cell.centre[0] - r * nx, cell.centre[1] - r * ny)
        jname = cell_joint(name, cell)
        parent, base = (root, (0.0, 0.0)) if not cell.carrier else bodies[cell.carrier]
        body = parent.add_body(name=jname, pos=[anchor[0] - base[0], anchor[1] - base[1],
                                                CELL_Z if not cell.carrier else 0.0])
        bodies[cell.name] = (body, anchor)
        inertia = _rigid_body(body, cell.mass, (2 * r + 1e-3, cell.width, 2 * r + 1e-3))
        elastic = rests_on_elastic_stop(cell, len(veh.row(cell.row)), cell_laws[cell.name])
        body.add_joint(name=jname, type=mujoco.mjtJoint.mjJNT_SLIDE, axis=[-nx, -ny, 0.0],
                       range=[-STOP_BACKSTOP if elastic else 0.0, cell.depth])
        tx, ty = cell.tangent
        # the capsule's axis stops INSET r short of the cell's edges (r at the row's
        # ends, so the rounded end stays inside the outline)
        row = veh.row(cell.row)
        ahead = 1.0  # +1: the row's cell numbers grow along the tangent
        if len(row) > 1:
            step = (row[1].centre[0] - row[0].centre[0], row[1].centre[1] - row[0].centre[1])
            ahead = 1.0 if step[0] * tx + step[1] * ty > 0.0 else -1.0
        first, last = cell.index == 0, cell.index == len(row) - 1
        lo_end, hi_end = (first, last) if ahead > 0 else (last, first)
        lo = -0.5 * cell.width + (r if lo_end else INSET * r)
        hi = 0.5 * cell.width - (r if hi_end else INSET * r)
        ends = _axis_ends(veh, cell, row, lo, hi, r)
        kw = dict(name=jname, material="interface", group=0, contype=group,
                  conaffinity=other | 4 * other)
        (x0, y0), (x1, y1) = ends
        if math.hypot(x1 - x0, y1 - y0) > 1e-9:
            body.add_geom(type=mujoco.mjtGeom.mjGEOM_CAPSULE, size=[r, 0.0, 0.0],
                          fromto=[x0, y0, 0.0, x1, y1, 0.0], **kw)
        else:
            body.add_geom(type=mujoco.mjtGeom.mjGEOM_SPHERE, size=[r, 0.0, 0.0],
                          pos=[0.5 * (x0 + x1), 0.5 * (y0 + y1), 0.0], **kw)
        flanks = _flanks(body, veh, cell, row, ends, (lo_end, hi_end), r, group, other)
        cells.append(dict(cell=cell, joint=jname, anchor=anchor, axis=(-nx, -ny), flanks=flanks,
                          carrier=cell_joint(name, veh.cell(cell.carrier)) if cell.carrier
                          else "", mass=cell.mass, izz=inertia[2]))
        moment += cell.mass * np.array(anchor)
        izz_parts += inertia[2] + cell.mass * (anchor[0] ** 2 + anchor[1] ** 2)
    order = {c.name: i for i, c in enumerate(veh.cells)}
    cells.sort(key=lambda c: order[c["cell"].name])
    wheels = []
    for w in veh.wheels:
        jname = f"{name}/{w.name}"
        body = root.add_body(name=jname, pos=[w.centre[0], w.centre[1], CELL_Z])
        inertia = _rigid_body(body, w.mass, (2.0 * w.radius, w.width, 2.0 * w.radius))
        body.add_joint(name=jname, type=mujoco.mjtJoint.mjJNT_SLIDE, axis=[-1.0, 0.0, 0.0],
                       range=[0.0, w.travel])
        r, half = 0.5 * w.width, w.radius - 0.5 * w.width
        body.add_geom(name=jname, type=mujoco.mjtGeom.mjGEOM_CAPSULE, size=[r, 0.0, 0.0],
                      fromto=[-half, 0.0, 0.0, half, 0.0, 0.0], material="rigid", group=0,
                      contype=group, conaffinity=other | 4 * other)
        wheels.append(dict(wheel=w, joint=jname, anchor=w.centre, axis=(-1.0, 0.0),
                           mass=w.mass, izz=inertia[2]))
        moment += w.mass * np.array(w.centre)
        izz_parts += inertia[2] + w.mass * (w.centre[0] ** 2 + w.centre[1] ** 2)
    # the root body's own mass, centre and yaw inertia: the composite centre of mass at
    # the origin, the composite yaw inertia the vehicle's
    mb = veh.body_share
    com = -moment / mb
    izz = veh.yaw_inertia_total - izz_parts - mb * float(com @ com)
    if izz <= 0.0:
        raise ValueError(
            f"Vehicle3D({name!r}).yaw_inertia = {veh.yaw_inertia_total:.6g} kg m^2: too "
            f"small for the layout of its riders and cells (they alone make "
            f"{izz_parts + mb * float(com @ com):.6g} kg m^2 about the centre of mass)")
    root.explicitinertial = True
    root.mass = mb
    root.ipos = [com[0], com[1], 0.5]
    root.iquat = [1.0, 0.0, 0.0, 0.0]
    root.inertia = [izz, izz, izz]
    tyres = _tyres(spec, root, veh, ground_friction)
    _laws(veh, cell_laws, pending)
    return VehicleParts(name=name, vehicle=veh, pose=pose, body_mass=mb,
                        body_com=(float(com[0]), float(com[1])), body_izz=izz,
                        riders=riders, cells=cells, tyres=tyres, wheels=wheels)


def _axis_ends(veh: Vehicle3D, cell: Cell, row: list[Cell], lo: float, hi: float,
               r: float) -> tuple[tuple[float, float], tuple[float, float]]:
    """The (x, y) ends of a cell's capsule axis in its body's frame (whose origin lies
    on the straight axis, r inside the outline), from its along-row extent [lo, hi]
    about the cell's centre. Square corners: the straight axis. Rounded ones
    (``Outline.corner_radius`` R): the axis follows the arc of radius R - r, set back
    inward by :func:`~mjcrash.model.outline.corner_setback`, and a row's capsules end
    where the arc meets its 45 degree line, R - (R - r)/sqrt(2) from the row's end,
    where the neighbouring row's capsules end too (a cell that lies wholly beyond that
    line keeps a sphere there)."""
    tx, ty = cell.tangent
    nx, ny = cell.normal
    radius = veh.outline.corner_radius
    if radius <= 0.0:
        return (lo * tx, lo * ty), (hi * tx, hi * ty)
    here, row_lo, row_hi = along_row(cell, row)
    meet = radius - (radius - r) / math.sqrt(2.0)
    first, last = row_lo + meet - here, row_hi - meet - here
    lo, hi = min(max(lo, first), last), max(min(hi, last), first)
    if hi < lo:
        lo = hi = first if abs(first) < abs(last) else last

    def point(at: float) -> tuple[float, float]:
        u = min(here + at - row_lo, row_hi - here - at) - r
        back = corner_setback(u, radius - r)
        return (at * tx - back * nx, at * ty - back * ny)
    return point(lo), point(hi)


def _flanks(body: mujoco.MjsBody, veh: Vehicle3D, cell: Cell, row: list[Cell],
            axis_ends: tuple[tuple[float, float], tuple[float, float]],
            row_ends: tuple[bool, bool], r: float, group: int, other: int) -> list[str]:
    """Add a cell's groove flanks (capsules from one radius below its capsule's axis
    ends, inward by the outline's ``flank_depth`` and leaning ``flank_slope`` into the
    neighbour's column, shortened to stay two radii inside the row's straight part);
    return their geom names. Only at ends shared with a neighbour, only in FLANK_ROWS."""
    slope, reach = veh.outline.flank_slope, veh.outline.flank_depth
    if slope <= 0.0 or cell.row not in FLANK_ROWS:
        return []
    nx, ny = cell.normal
    tx, ty = cell.tangent
    here, row_lo, row_hi = along_row(cell, row)
    row_lo += veh.outline.corner_radius
    row_hi -= veh.outline.corner_radius
    names = []
    for end, (ax, ay), lean, row_end in (("lo", axis_ends[0], -1.0, row_ends[0]),
                                         ("hi", axis_ends[1], 1.0, row_ends[1])):
        if row_end:
            continue
        at = ax * tx + ay * ty
        room = here + at - row_lo if lean < 0.0 else row_hi - here - at
        depth = min(reach, (room - 2.0 * r) / slope)
        if depth <= r:
            continue
        x0, y0 = ax - r * nx, ay - r * ny
        x1 = x0 - depth * nx + lean * slope * depth * tx
        y1 = y0 - depth * ny + lean * slope * depth * ty
        name = f"{body.name}/flank_{end}"
        # a flank meets the partner's cells, shapes (but a pole) and face strips, never
        # the partner's flanks (bits 4 and 8: the flanks of groups 1 and 2)
        body.add_geom(name=name, type=mujoco.mjtGeom.mjGEOM_CAPSULE, size=[r, 0.0, 0.0],
                      fromto=[x0, y0, 0.0, x1, y1, 0.0], material="interface", group=0,
                      contype=4 * group, conaffinity=other)
        names.append(name)
    return names


def _tyres(spec: mujoco.MjSpec, root: mujoco.MjsBody, veh: Vehicle3D, mu: float) -> list[dict]:
    name = veh.name
    tyres = []
    for j, (tx, ty, normal) in enumerate(veh.tyres):
        root.add_site(name=f"{name}/tyre{j}", pos=[tx, ty, 0.0])
        t = dict(x=tx, y=ty, normal=normal, limit_lat=mu * normal,
                 limit_long=mu * normal if veh.braked else 0.0, act_long="", act_lat="")
        if mu > 0.0:
            for direction, gear, limit in (("lat", [0, 1, 0, 0, 0, 0], t["limit_lat"]),
                                           ("long", [1, 0, 0, 0, 0, 0], t["limit_long"])):
                if limit <= 0.0:
                    continue
                act = spec.add_actuator(name=f"{name}/tyre{j}/{direction}",
                                        trntype=mujoco.mjtTrn.mjTRN_SITE,
                                        target=f"{name}/tyre{j}")
                act.gear = gear
                act.gaintype = mujoco.mjtGain.mjGAIN_FIXED
                act.gainprm = [0.0] * 10
                act.biastype = mujoco.mjtBias.mjBIAS_AFFINE
                act.biasprm = [0.0, 0.0, -limit / TYRE_SLIP] + [0.0] * 7
                act.forcelimited = True
                act.forcerange = [-limit, limit]
                act.ctrllimited = False
                t[f"act_{direction}"] = f"{name}/tyre{j}/{direction}"
        tyres.append(t)
    return tyres


def _laws(veh: Vehicle3D, cell_laws: dict[str, tuple[AnyElement, ...]],
          pending: list[PendingElement]) -> None:
    """The pending laws of a vehicle: rider elements, cell laws (``cell_laws``: each
    cell's :meth:`~mjcrash.model.planar.Vehicle3D.cell_elements`), bumper beams."""
    name = veh.name
    body_mass = veh.body_mass
    # the ends whose coordinate is an inward (rearward) displacement
    cell_names = {c.name for c in veh.cells} | {w.name for w in veh.wheels}

    def coefs_of(e: AnyElement) -> dict[str, float]:
        # deflection = u_rear - u_front (belts: the opposite); a rider's coordinate is
        # its forward displacement u, a cell's is its crush = -u along its normal
        sgn_front, sgn_rear = (1.0, -1.0) if isinstance(e, Belt) else (-1.0, 1.0)
        out: dict[str, float] = {}
        for end, sgn in ((e.front, sgn_front), (e.rear, sgn_rear)):
            if end == body_mass:
                continue
            coef = -sgn if end in cell_names else sgn
            out[f"{name}/{end}"] = out.get(f"{name}/{end}", 0.0) + coef
        return out

    front = {e.name for e in veh.front_elements()}
    for e in veh.v.elements:
        if e.name not in front:
            pending.append(PendingElement(name=f"{name}/{e.name}", vehicle=name, element=e,
                                          coefs=coefs_of(e), channel=f"{name}/{e.name}"))
    for cell in veh.cells:
        for e in cell_laws[cell.name]:
            source = e.name if cell.row == "front" else f"{cell.row}/structure"
            law_name = e.name if cell.row == "front" else "structure"
            pending.append(PendingElement(
                name=f"{name}/{cell.name}/{law_name}", vehicle=name, element=e,
                coefs=coefs_of(e), channel=f"{name}/{cell.name}/{law_name}", source=source,
                path=cell.index, share=cell.share if cell.row == "front" else 1.0))
    for row, beam, prefix in veh.beams():
        if not beam.enabled:
            continue
        cells = veh.row(row)
        for j in range(len(cells) - 1):
            pitch = abs(cells[j + 1].station - cells[j].station)
            link = replace(beam, k=beam.link_stiffness(pitch), shear_stiffness=0.0)
            pending.append(PendingElement(
                name=f"{name}/{prefix}{j}", vehicle=name, element=None,
                coefs={cell_joint(name, cells[j]): -1.0,
                       cell_joint(name, cells[j + 1]): 1.0},
                channel=f"{name}/{prefix}{j}", path=j, beam=link))
    for w in veh.wheels:
        for e in veh.wheel_elements(w):
            pending.append(PendingElement(
                name=f"{name}/{w.name}/{e.name}", vehicle=name, element=e, coefs=coefs_of(e),
                channel=f"{name}/{w.name}/{e.name}"))
