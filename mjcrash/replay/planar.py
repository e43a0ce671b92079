"""Scene drawers of the 3D (planar) family of :mod:`mjcrash.model.planar`: walls, offset and
deformable barriers, poles, two vehicles.

Each vehicle is a rigid body with planar freedom; the body frame follows its position
and heading. Its front load paths crush one by one: the front at each lateral
position moves back by the paths' crush interpolated across the width, fading
linearly to the back of the crush zone.
"""

from __future__ import annotations

from abc import abstractmethod

import numpy as np

from ..model import (
    BARRIER,
    AnyElement,
    BarrierImpact3D,
    DeformableBarrier,
    OffsetBarrier,
    Pole,
    RigidWall,
    Scenario,
    Vehicle,
    Vehicle3D,
)
from ..model import layout as planar_layout
from ..model.outline import along_row, corner_setback
from ..result import Result
from .crush import front_names, front_y, parallel_groups, path_crush
from .eventlog import Event, planar_events
from .geometry import Solids
from .panels import Series
from .scene import (
    Arrows,
    BodyFrame,
    Camera,
    Hysteresis,
    Lines,
    MovingBoxes,
    Profile,
    Scene,
    SceneDrawer,
    ShiftField,
)
from .style import CONCRETE, CONTACT_LINE, HONEYCOMB, PATH_COLORS


def outline_points(result: Result, v3: Vehicle3D, idx: np.ndarray
                   ) -> tuple[np.ndarray, np.ndarray]:
    """(rest [C, 2], moved [F, C, 2]) m: every cell's surface point (body frame: x from
    the undeformed front's centre, y left), around the outline (by angle about its
    centre), undeformed (on the corner's arc where the corners are rounded) and how far
    it has moved in at the frames ``idx``: by its crush along its normal, and by its
    carrier's crush along the carrier's normal (a side cell in a crush zone rides on
    the corner cell)."""
    radius = v3.outline.corner_radius
    rest, moved = [], []
    for cell in v3.cells:
        nx, ny = cell.normal
        here, row_lo, row_hi = along_row(cell, v3.row(cell.row))
        back = corner_setback(min(here - row_lo, row_hi - here), radius)
        rest.append((cell.centre[0] - v3.cg_front - back * nx, cell.centre[1] - back * ny))
        move = -result[f"{v3.name}/{cell.name}/crush"][idx][:, None] * np.array([nx, ny])
        if cell.carrier:
            carrier = v3.cell(cell.carrier)
            move = move - result[f"{v3.name}/{carrier.name}/crush"][idx][:, None] * \
                np.array(carrier.normal)
        moved.append(move)
    rest_arr = np.array(rest)
    order = np.argsort(np.arctan2(rest_arr[:, 1], rest_arr[:, 0] + 0.5 * v3.v.length))
    return rest_arr[order], np.stack(moved, axis=1)[:, order]


def outline_lines(result: Result, v3: Vehicle3D, idx: np.ndarray, height: float) -> Lines:
    """The dented outline, ``.../outline/dented``: a closed ring of segments between the
    cells' surface points (:func:`outline_points`) at ``height``, each segment coloured
    by its ends' mean depth of dent (relative to the largest)."""
    rest, moved = outline_points(result, v3, idx)
    pts = rest[None] + moved  # [F, C, 2]
    seg = np.zeros((len(idx), pts.shape[1], 2, 3))
    seg[:, :, 0, :2], seg[:, :, 1, :2] = pts, np.roll(pts, -1, axis=1)
    seg[:, :, :, 2] = height
    depth = np.linalg.norm(moved, axis=2)
    return Lines("dented", seg, 0.5 * (depth + np.roll(depth, -1, axis=1)), "dented outline",
                 group="outline")


def vehicle3d(scenario: Scenario, vehicle: Vehicle) -> Vehicle3D:
    """The 3D description of one of a planar scenario's vehicles."""
    return next(v for v in scenario.vehicles3d  # type: ignore[attr-defined]
                if v.name == vehicle.name)


class Planar(SceneDrawer):
    """What the 3D scenes share; the partner (barrier or other vehicle) differs."""

    family = "3D"
    planar = True

    @abstractmethod
    def top_view(self, scenario: Scenario) -> Camera:
        """Straight down on the impact, x to the right and y (left) up on the screen."""

    def cameras(self, scenario: Scenario) -> list[Camera]:
        """A top view (the default: it shows how the front crushes across its width) and
        a side view, as tabs."""
        side = self.camera(scenario)
        return [self.top_view(scenario), Camera("Side view", side.eye, side.target, side.up)]

    def body_frame(self, result: Result, vehicle: Vehicle, idx: np.ndarray) -> BodyFrame:
        v3 = vehicle3d(result.scenario, vehicle)
        h = result[f"{vehicle.name}/body/heading"][idx]
        px, py = result[f"{vehicle.name}/body/px"][idx], result[f"{vehicle.name}/body/py"][idx]
        a = v3.cg_front
        return BodyFrame(x=px + a * np.cos(h), y=py + a * np.sin(h), heading=h,
                         carrier=result[f"{vehicle.name}/{v3.body_mass}/x"][idx])

    def rest_station(self, scenario: Scenario, vehicle: Vehicle, mass: str) -> float:
        """Its station on the 3D vehicle, measured from the front."""
        v3 = vehicle3d(scenario, vehicle)
        return v3.cg_front - v3.station(mass)

    def front_crush(self, result: Result, vehicle: Vehicle) -> np.ndarray:
        """The largest crush of the vehicle's load paths (``<vehicle>/path<i>/crush``)."""
        return np.max(path_crush(result, vehicle3d(result.scenario, vehicle)), axis=1)

    def crush_shift(self, result: Result, vehicle: Vehicle, frames: np.ndarray,
                    zone_end: float) -> ShiftField:
        """The front at y moves back by the load paths' crush interpolated across the
        width (between the paths' centres), fading linearly to zero at ``zone_end``."""
        v3 = vehicle3d(result.scenario, vehicle)
        crush = path_crush(result, v3)[frames]  # [F, P]
        centres = front_y(v3)
        order = np.argsort(centres)
        centres, crush = centres[order], crush[:, order]

        def shift(s: np.ndarray, y: np.ndarray) -> np.ndarray:
            s = np.asarray(s, float)
            y = np.broadcast_to(np.asarray(y, float), s.shape)
            front = np.stack([np.interp(y, centres, c) for c in crush])  # [F, N]
            return -front * np.clip(1.0 - np.maximum(s, 0.0) / zone_end, 0.0, 1.0)[None, :]

        return shift

    def element_line(self, scene: Scene, vehicle: Vehicle, element: AnyElement,
                     lane: float) -> Lines:
        """A front element is a line per load path, from the path's crushed front to its
        mass; the others as in 1-D."""
        if BARRIER not in (element.front, element.rear):
            return super().element_line(scene, vehicle, element, lane)
        result, idx = scene.result, scene.frames
        v3 = vehicle3d(result.scenario, vehicle)
        n = len(idx)
        mass = element.rear if element.front == BARRIER else element.front
        crush = path_crush(result, v3)[idx]  # [F, P]
        cells = front_names(v3)
        pts = np.zeros((n, len(cells), 2, 3))
        pts[:, :, :, 2] = scene.model_height
        pts[:, :, 0, 0] = -crush
        pts[:, :, 0, 1] = front_y(v3)[None, :]
        pts[:, :, 1, 0] = scene.mass_x(vehicle, mass)[:, None]
        pts[:, :, 1, 1] = lane
        force = np.stack([_channel(result, f"{vehicle.name}/{c}/{element.name}/force")[idx]
                          for c in cells], axis=1)
        return Lines(element.name, pts, force, element.name)

    def element_lines(self, scene: Scene, vehicle: Vehicle) -> list[Lines]:
        """The elements, the bumper beams joining the paths' fronts, and the dented
        outline (:func:`outline_lines`)."""
        out = super().element_lines(scene, vehicle)
        result, idx = scene.result, scene.frames
        v3 = vehicle3d(result.scenario, vehicle)
        out.append(outline_lines(result, v3, idx, scene.model_height))
        if f"{vehicle.name}/beam0/force" in result.channels:
            crush = path_crush(result, v3)[idx]
            ys = front_y(v3)
            pts = np.zeros((len(idx), len(ys) - 1, 2, 3))
            pts[:, :, :, 2] = scene.model_height
            pts[:, :, 0, 0], pts[:, :, 1, 0] = -crush[:, :-1], -crush[:, 1:]
            pts[:, :, 0, 1], pts[:, :, 1, 1] = ys[None, :-1], ys[None, 1:]
            force = np.stack([result[f"{vehicle.name}/beam{i}/force"][idx]
                              for i in range(len(ys) - 1)], axis=1)
            out.append(Lines("bumper_beam", pts, force, "bumper beam"))
        return out

    def contact_arrows(self, scene: Scene) -> list[Arrows]:
        """One arrow per vehicle: the contact force on it, at the loaded paths' front."""
        result, idx = scene.result, scene.frames
        z = scene.model_height + 0.35
        n = len(idx)
        out: list[Arrows] = []
        for v3 in result.scenario.vehicles3d:  # type: ignore[attr-defined]
            name = v3.name
            crush = path_crush(result, v3)[idx]
            load = np.stack([sum(np.abs(_channel(result, f"{name}/{c}/{e.name}/force")[idx])
                                 for e in v3.front_elements()) for c in front_names(v3)],
                            axis=1)  # [F, P]
            total = load.sum(axis=1)
            ys = front_y(v3)
            y = np.where(total > 0, (load * ys).sum(axis=1) / np.maximum(total, 1e-30), 0.0)
            x = -np.array([np.interp(y[f], ys, crush[f]) for f in range(n)])
            origins = np.stack([x, y, np.full(n, z)], axis=1)
            vectors = np.stack([result[f"{name}/contact/f_x"][idx],
                                result[f"{name}/contact/f_y"][idx], np.zeros(n)], axis=1)
            out.append(Arrows(name, "total", origins, vectors))
        return out

    def crush_groups(self, result: Result, vehicle: Vehicle) -> list[list[AnyElement]]:
        """The elements that end on the barrier are shown by the load paths' crush
        instead (their deflection is a mean over the paths)."""
        return parallel_groups(result, vehicle, [e for e in vehicle.elements
                                                 if BARRIER not in (e.front, e.rear)])

    def element_hysteresis(self, result: Result, vehicle: Vehicle,
                           element: AnyElement) -> Hysteresis:
        """A front element: one curve per load path (its share on that path)."""
        if BARRIER not in (element.front, element.rear):
            return super().element_hysteresis(result, vehicle, element)
        v3 = vehicle3d(result.scenario, vehicle)
        cells = [c for c in front_names(v3)
                 if f"{vehicle.name}/{c}/{element.name}/force" in result.channels]
        base = f"{vehicle.name}/{{}}/{element.name}"
        return Hysteresis(
            vehicle.name, element.name, tuple(cells),
            np.stack([result[base.format(c) + "/deflection"] for c in cells], axis=1),
            np.stack([result[base.format(c) + "/force"] for c in cells], axis=1))

    def path_series(self, result: Result, vehicle: Vehicle, several: bool) -> list[Series]:
        v3 = vehicle3d(result.scenario, vehicle)
        crush = path_crush(result, v3)
        names = front_names(v3)
        # the crushed cells only, the deepest MAX_CRUSH_LINES of them (a legend that fits)
        deepest = np.argsort(-crush.max(axis=0))[:MAX_CRUSH_LINES]
        shown = sorted(int(i) for i in deepest if crush[:, i].max() > CRUSHED)
        return [Series("crush", f"{v3.name}/{names[i]}", crush[:, i],
                       f"{v3.name}/{names[i]}" if several else names[i],
                       PATH_COLORS[k % len(PATH_COLORS)], 2.0) for k, i in enumerate(shown)]

    def contact_series(self, result: Result, vehicle: Vehicle, several: bool) -> list[Series]:
        return [Series("force", f"{vehicle.name}/contact",
                       result[f"{vehicle.name}/contact/force"],
                       f"{vehicle.name}/contact" if several else "contact", CONTACT_LINE, 2.0)]

    def profiles(self, result: Result) -> list[Profile]:
        return [Profile(v3.name, front_y(v3), path_crush(result, v3))
                for v3 in result.scenario.vehicles3d]  # type: ignore[attr-defined]

    def events(self, result: Result) -> list[Event]:
        return planar_events(result, result.scenario.vehicles3d)  # type: ignore[attr-defined]

    def required_channels(self, scenario: Scenario) -> list[str]:
        names = super().required_channels(scenario)
        for v3 in scenario.vehicles3d:  # type: ignore[attr-defined]
            v = v3.name
            names += [f"{v}/body/{q}" for q in ("px", "py", "heading", "yaw", "v_x", "v_y")]
            names += [f"{v}/contact/{q}" for q in ("f_x", "f_y", "force")]
            names += [f"{v}/{c}/crush" for c in front_names(v3)]
        return names


#: the crush plot shows at most this many front cells (the deepest), each crushed more
#: than CRUSHED (m)
MAX_CRUSH_LINES = 6
CRUSHED = 0.5e-3


def _channel(result: Result, name: str) -> np.ndarray:
    """A channel, or zeros where the cell carries no share of that element."""
    if name in result.channels:
        return result[name]
    return np.zeros(len(result.time))


def _top(x: float, y: float, height: float) -> Camera:
    """A camera ``height`` m straight above the ground point (x, y), +y up on screen."""
    return Camera("Top view", (x, y, height), (x, y, 0.0), (0.0, 1.0, 0.0))


def struck_side(scenario: BarrierImpact3D) -> float:
    """+1 where a 3D barrier strikes the vehicle's left (+y) front first, -1 right, 0."""
    b = scenario.barrier
    if isinstance(b, (OffsetBarrier, DeformableBarrier)):
        return 1.0 if b.side == "left" else -1.0
    if isinstance(b, RigidWall) and b.angle != 0.0:
        return float(np.sign(b.angle))
    if isinstance(b, Pole) and b.offset != 0.0:
        return float(np.sign(b.offset))
    return 0.0


class PlanarBarrierDrawer(Planar):
    """A 3D barrier impact: the wall, block or pole of :func:`mjcrash.model.planar.layout`,
    and a deformable barrier's strips shortening as they crush."""

    family = "3D barrier"

    def solids(self, scene: Scene) -> list[Solids]:
        out = []
        for name, kind, (cx, cy), yaw, size in planar_layout(scene.result.scenario).shapes:
            path = f"world/barrier/{name}"
            if kind == "cylinder":
                radius, half_height = size
                out.append(Solids(path, "cylinder", centers=((cx, cy, half_height),),
                                  sizes=((radius, half_height),), colors=(CONCRETE,),
                                  labels=(name,)))
            else:
                out.append(Solids(path, "box", centers=((cx, cy, size[2]),),
                                  sizes=(tuple(size),), colors=(CONCRETE,), labels=(name,),
                                  yaws=(yaw,)))
        return out

    def moving_boxes(self, scene: Scene) -> list[MovingBoxes]:
        faces = planar_layout(scene.result.scenario).faces
        if not faces:
            return []
        n = len(scene.frames)
        centers = np.zeros((n, len(faces), 3))
        halves = np.zeros((n, len(faces), 3))
        for j, (name, _kind, (cx, cy), _yaw, (hx, hy, hz)) in enumerate(faces):
            crush = np.clip(scene.result[f"barrier/{name}/deflection"][scene.frames], 0.0,
                            2.0 * hx - 0.01)
            centers[:, j] = np.stack([cx + 0.5 * crush, np.full(n, cy), np.full(n, hz)], axis=1)
            halves[:, j] = np.stack([hx - 0.5 * crush, np.full(n, hy), np.full(n, hz)], axis=1)
        return [MovingBoxes("world/barrier/face", centers, halves, HONEYCOMB)]

    def required_channels(self, scenario: Scenario) -> list[str]:
        return super().required_channels(scenario) + [
            f"barrier/{f[0]}/deflection" for f in planar_layout(scenario).faces]

    def top_view(self, scenario: Scenario) -> Camera:
        """The vehicle's length and the barrier in view: 1.1 lengths above a point
        0.4 lengths behind the barrier face."""
        v = scenario.vehicles[0]
        return _top(-0.4 * v.length, 0.0, 1.1 * v.length)

    def camera(self, scenario: Scenario) -> Camera:
        """From the side struck first (the right side when square)."""
        v = scenario.vehicles[0]
        side = struck_side(scenario) or -1.0  # type: ignore[arg-type]
        target = (-0.3 * v.length, 0.0, 0.35 * v.height)
        eye = (-0.5 * v.length, side * 1.02 * v.length, 1.4 * v.height)
        return Camera("Crash", eye, target)


class PlanarVehiclesDrawer(Planar):
    """A 3D vehicle-to-vehicle impact."""

    family = "3D vehicle-to-vehicle"

    @staticmethod
    def _target(scenario: Scenario) -> tuple[float, float, float]:
        """Between a's front and b's centre of mass, in a's initial frame (= world), and
        the larger vehicle's length (m)."""
        va, vb = scenario.vehicles3d  # type: ignore[attr-defined]
        bx, by = scenario.b_position()  # type: ignore[attr-defined]
        return 0.5 * (va.cg_front + bx), 0.5 * by, max(va.v.length, vb.v.length)

    def top_view(self, scenario: Scenario) -> Camera:
        """Both vehicles in view: 1.5 of the longer's lengths above the point between
        them."""
        x, y, size = self._target(scenario)
        return _top(x, y, 1.5 * size)

    def camera(self, scenario: Scenario) -> Camera:
        x, y, size = self._target(scenario)
        height = scenario.vehicles[0].height
        target = (x, y, 0.35 * height)
        return Camera("Crash", (x - 0.3 * size, y - 1.5 * size, 1.5 * height), target)
