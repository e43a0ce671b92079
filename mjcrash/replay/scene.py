"""What a scene drawer is: the pieces of a replay that depend on the scenario family.

A :class:`SceneDrawer` turns a Result into plain data (numpy arrays in SI, world or
body frame): the vehicles' body frames, the crush zone's deformation, the partner's
solids, element lines, contact arrows, plot series, crush profiles, events, the
channels it reads and the camera. :mod:`mjcrash.replay.record` logs that data to
rerun without asking which family it came from; :mod:`mjcrash.replay.drawers` holds
the table from scenario type to drawer. The families are in
:mod:`mjcrash.replay.oned` (1-D: barrier, vehicle-to-vehicle, sled) and
:mod:`mjcrash.replay.planar` (3D). Numpy only.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from ..model import BARRIER, AnyElement, Scenario, Vehicle
from ..result import Result
from .crush import CrushNodes, element_crush, ordered_nodes, parallel_groups, zone_end_for
from .eventlog import Event
from .geometry import Solids
from .panels import CfcFilter, Series, energy_terms
from .style import ENERGY_COLORS, PALETTE

#: the timeline every entity is logged on (s, duration)
TIMELINE = "sim_time"
#: Hz, rate of the 3D frames (scalars keep the Result's output rate)
FRAME_RATE = 1000.0

RGB = tuple[int, int, int]
Point = tuple[float, float, float]
#: ``shift(s, y)`` -> [F, len(s)] forward shift (m) of stations s (m) at lateral y (m)
ShiftField = Callable[[np.ndarray, np.ndarray], np.ndarray]


def frame_indices(result: Result, frame_rate: float = FRAME_RATE) -> np.ndarray:
    """Sample indices of the 3D frames: every k-th sample (~frame_rate Hz) and the last."""
    n = len(result.time)
    rate = result.scenario.output_rate
    stride = max(round(rate / frame_rate), 1)
    idx = np.arange(0, n, stride)
    if idx[-1] != n - 1:
        idx = np.append(idx, n - 1)
    return idx


def mass_colors(result: Result) -> dict[str, dict[str, RGB]]:
    """vehicle -> mass -> RGB: the palette in model order, shared by 3D view and plots."""
    out: dict[str, dict[str, RGB]] = {v.name: {} for v in result.scenario.vehicles}
    order = [(v.name, m.name) for v in result.scenario.vehicles for m in v.masses]
    for i, (vname, mname) in enumerate(order):
        out[vname][mname] = PALETTE[i % len(PALETTE)]
    return out


@dataclass(frozen=True)
class BodyFrame:
    """Pose of a vehicle's body frame at the 3D frames (world, m, rad).

    The body frame has its origin at the undeformed front's centre (x forward, y left,
    z up) and rides with the vehicle's body (1-D: its reference mass). carrier: [F]
    displacement (m) of that mass along the vehicle's axis, from which the other
    masses' slides are measured.
    """

    x: np.ndarray
    y: np.ndarray
    heading: np.ndarray
    carrier: np.ndarray

    @property
    def quaternion(self) -> np.ndarray:
        """[F, 4] rerun xyzw rotation about +z by the heading."""
        q = np.zeros((len(self.heading), 4))
        q[:, 2] = np.sin(0.5 * self.heading)
        q[:, 3] = np.cos(0.5 * self.heading)
        return q


@dataclass(frozen=True)
class Lines:
    """Lines in a vehicle's body frame: ``.../<group>/<name>`` (``elements``: element
    lines).

    points: [F, S, K, 3] m, S strips of K points per frame; force: [F, S] (N for
    elements; any measure that colours each strip, relative to the entity's own peak).
    """

    name: str
    points: np.ndarray
    force: np.ndarray
    label: str
    group: str = "elements"


@dataclass(frozen=True)
class Arrows:
    """The force a partner exerts on a vehicle, in its body frame: ``.../contact/<name>``.

    origins, vectors: [F, 3] m and N (scaled to a length when logged).
    """

    vehicle: str
    name: str
    origins: np.ndarray
    vectors: np.ndarray


@dataclass(frozen=True)
class MovingBoxes:
    """Solid boxes whose size changes per 3D frame (world): centers, half_sizes [F, k, 3]."""

    path: str
    centers: np.ndarray
    half_sizes: np.ndarray
    color: tuple[int, int, int, int]


@dataclass(frozen=True)
class Profile:
    """The crush across a vehicle's front: ``crush`` [n, P] m at lateral ``positions``
    [P] m (+ left, increasing: path 0 is the rightmost) of its load paths, at every
    sample."""

    vehicle: str
    positions: np.ndarray
    crush: np.ndarray


@dataclass(frozen=True)
class Hysteresis:
    """Force against deflection of one element of a vehicle: ``force`` [n, k] N against
    ``deflection`` [n, k] m, k curves named ``names`` (3D front elements: one per load
    path, else one)."""

    vehicle: str
    element: str
    names: tuple[str, ...]
    deflection: np.ndarray
    force: np.ndarray


@dataclass(frozen=True)
class Camera:
    """A named 3D view: eye position, look target (world, m) and the direction shown
    up on the screen (a unit vector not along the line of sight)."""

    name: str
    eye: Point
    target: Point
    up: Point = (0.0, 0.0, 1.0)


@dataclass
class Scene:
    """What the 3D logging shares: the Result, its drawer, the frames, the body frames."""

    result: Result
    drawer: SceneDrawer
    frames: np.ndarray  # sample indices of the 3D frames
    bodies: dict[str, BodyFrame]
    model_height: float = 0.55  # m, height of the masses and element lines

    @classmethod
    def of(cls, result: Result, drawer: SceneDrawer,
           frame_rate: float = FRAME_RATE) -> Scene:
        """The scene of ``result`` at its 3D frames (:func:`frame_indices`)."""
        frames = frame_indices(result, frame_rate)
        return cls(result=result, drawer=drawer, frames=frames,
                   bodies={v.name: drawer.body_frame(result, v, frames)
                           for v in result.scenario.vehicles})

    @property
    def times(self) -> np.ndarray:
        """[F] s, the times of the 3D frames."""
        return np.asarray(self.result.time[self.frames], float)

    def mass_x(self, vehicle: Vehicle, mass: str) -> np.ndarray:
        """[F] body-frame x (m) of a mass: its rest station plus its slide on the body."""
        u = self.result[f"{vehicle.name}/{mass}/x"][self.frames]
        return -self.drawer.rest_station(self.result.scenario, vehicle, mass) + u - \
            self.bodies[vehicle.name].carrier


class SceneDrawer(ABC):
    """The family-dependent pieces of a replay (see the module docstring).

    Subclasses implement the abstract methods and override the hooks whose default
    does not fit; one instance per scenario type sits in
    :data:`mjcrash.replay.drawers.DRAWERS`.
    """

    #: short name of the family, for messages
    family: str = ""
    #: whether vehicles are 3D (planar) bodies with load paths across the front
    planar: bool = False
    #: whether the vehicles are drawn as car bodies (a sled's occupant is not)
    draws_bodies: bool = True
    #: how the rerun modules log and lay out its replay: "vehicles" (the car, barrier
    #: and sled scenes) or "occupant" (:mod:`~mjcrash.replay.record_occupant`)
    recording: str = "vehicles"
    #: the channel suffixes of the plotted acceleration and velocity of a mass
    kinematics: tuple[str, str] = ("a", "v")

    # -- body frames and crush --------------------------------------------------------

    @abstractmethod
    def body_frame(self, result: Result, vehicle: Vehicle, idx: np.ndarray) -> BodyFrame:
        """The body frame of ``vehicle`` at the sample indices ``idx``."""

    @abstractmethod
    def rest_station(self, scenario: Scenario, vehicle: Vehicle, mass: str) -> float:
        """m behind the undeformed front where a mass is drawn at rest."""

    @abstractmethod
    def front_crush(self, result: Result, vehicle: Vehicle) -> np.ndarray:
        """[n] m the front end has moved back relative to the vehicle's body."""

    def crush_zone_end(self, result: Result, vehicle: Vehicle) -> float:
        """m behind the front: the back of the deforming zone (:func:`zone_end_for`)."""
        largest = float(np.max(self.front_crush(result, vehicle), initial=0.0))
        return zone_end_for(vehicle, largest)

    def inner_nodes(self, result: Result, vehicle: Vehicle, frames: np.ndarray,
                    zone_end: float) -> list[tuple[float, np.ndarray]]:
        """Crush-zone nodes between the front and ``zone_end``: (station m, shift [F] m)."""
        return []

    def crush_nodes(self, result: Result, vehicle: Vehicle, frames: np.ndarray,
                    zone_end: float) -> CrushNodes:
        """Stations and forward shifts of the crush zone's nodes at the sample indices
        frames: the front end (moved back by :meth:`front_crush`), :meth:`inner_nodes`
        and ``zone_end`` (see :func:`mjcrash.replay.crush.ordered_nodes`)."""
        front = -self.front_crush(result, vehicle)[frames]
        return ordered_nodes(front, self.inner_nodes(result, vehicle, frames, zone_end),
                             zone_end)

    def crush_shift(self, result: Result, vehicle: Vehicle, frames: np.ndarray,
                    zone_end: float) -> ShiftField:
        """The crush zone's deformation ``shift(s, y)``; by default the same for every y
        (:meth:`crush_nodes`)."""
        nodes = self.crush_nodes(result, vehicle, frames, zone_end)
        return lambda s, y: nodes.at(s)

    # -- what is drawn ----------------------------------------------------------------

    def solids(self, scene: Scene) -> list[Solids]:
        """The partner's solids that never move (barrier, pole, sled)."""
        return []

    def moving_boxes(self, scene: Scene) -> list[MovingBoxes]:
        """Partner solids that change per frame (a deformable barrier's strips)."""
        return []

    def end_x(self, scene: Scene, vehicle: Vehicle, end: str) -> np.ndarray:
        """[F] body-frame x (m) of an element's end: a mass or the barrier face."""
        if end == BARRIER:  # the barrier face, world x = 0
            return -scene.bodies[vehicle.name].carrier
        return scene.mass_x(vehicle, end)

    def element_line(self, scene: Scene, vehicle: Vehicle, element: AnyElement,
                     lane: float) -> Lines:
        """An element as a line between its ends at its own lateral lane (m), joined to
        the ends by short stubs."""
        n = len(scene.frames)
        ends = [self.end_x(scene, vehicle, end) for end in (element.front, element.rear)]
        pts = np.zeros((n, 1, 4, 3))
        pts[:, 0, :, 2] = scene.model_height
        pts[:, 0, 0, 0] = pts[:, 0, 1, 0] = ends[0]
        pts[:, 0, 2, 0] = pts[:, 0, 3, 0] = ends[1]
        pts[:, 0, 1, 1] = pts[:, 0, 2, 1] = lane
        force = scene.result[f"{vehicle.name}/{element.name}/force"][scene.frames]
        return Lines(element.name, pts, force[:, None], element.name)

    def element_lines(self, scene: Scene, vehicle: Vehicle) -> list[Lines]:
        """Every element of ``vehicle`` as lines (:meth:`element_line`)."""
        elements = list(vehicle.elements)
        lane_width = min(0.12, 0.7 * vehicle.width / max(len(elements), 1))
        return [self.element_line(scene, vehicle, e,
                                  (k - 0.5 * (len(elements) - 1)) * lane_width)
                for k, e in enumerate(elements)]

    @abstractmethod
    def contact_arrows(self, scene: Scene) -> list[Arrows]:
        """The forces the barrier, the other vehicle or the sled exerts on the vehicles."""

    # -- plots, events, checks --------------------------------------------------------

    def crush_groups(self, result: Result, vehicle: Vehicle) -> list[list[AnyElement]]:
        """The vehicle's elements with a crush plot, grouped by identical deflection
        (:func:`mjcrash.replay.crush.parallel_groups`)."""
        return parallel_groups(result, vehicle, list(vehicle.elements))

    def partner_series(self, result: Result, cfc: CfcFilter | None) -> list[Series]:
        """Series of the partner itself (a sled's pulse)."""
        return []

    def path_series(self, result: Result, vehicle: Vehicle, several: bool) -> list[Series]:
        """Crush series of a vehicle's load paths (3D)."""
        return []

    def contact_series(self, result: Result, vehicle: Vehicle, several: bool) -> list[Series]:
        """Force series of the contact on a vehicle (3D)."""
        return []

    def series(self, result: Result, cfc: CfcFilter | None,
               colors: dict[str, dict[str, RGB]] | None = None) -> list[Series]:
        """Every time-series line of the plots, in SI; colors: the masses' colours
        (default :func:`mass_colors`)."""
        colors = mass_colors(result) if colors is None else colors
        sc = result.scenario
        rate = sc.output_rate
        several = len(sc.vehicles) > 1
        acc, vel = self.kinematics
        out: list[Series] = []
        for v in sc.vehicles:
            for m in v.masses:
                base = f"{v.name}/{m.name}"
                a = result[f"{base}/{acc}"]
                color = colors[v.name][m.name]
                label = base if several else m.name
                out.append(Series("acceleration", base, a, label, color))
                if cfc is not None:
                    out.append(Series("acceleration_cfc60", base, cfc(np.asarray(a), rate),
                                      label, color, 2.0))
                out.append(Series("velocity", base, result[f"{base}/{vel}"], label, color))
        out += self.partner_series(result, cfc)
        element_colors = {(v.name, e.name): PALETTE[k % len(PALETTE)] for k, (v, e) in
                          enumerate((v, e) for v in sc.vehicles for e in v.elements)}
        for v in sc.vehicles:
            out += self.path_series(result, v, several)
            for group in self.crush_groups(result, v):
                e = group[0]
                names = " + ".join(x.name for x in group)
                out.append(Series("crush", f"{v.name}/{e.name}", element_crush(result, v, e),
                                  f"{v.name}/{names}" if several else names,
                                  element_colors[(v.name, e.name)]))
            for e in v.elements:
                base = f"{v.name}/{e.name}"
                out.append(Series("force", base, result[f"{base}/force"],
                                  base if several else e.name, element_colors[(v.name, e.name)]))
            out += self.contact_series(result, v, several)
        for term in energy_terms(result):
            out.append(Series("energy", term, result[f"energy/{term}"], term,
                              ENERGY_COLORS[term]))
        return out

    def element_hysteresis(self, result: Result, vehicle: Vehicle,
                           element: AnyElement) -> Hysteresis:
        """An element's force against its deflection (its own channels)."""
        base = f"{vehicle.name}/{element.name}"
        return Hysteresis(vehicle.name, element.name, (element.name,),
                          result[f"{base}/deflection"][:, None], result[f"{base}/force"][:, None])

    def force_deflection(self, result: Result) -> list[Hysteresis]:
        """Every element's force against deflection, vehicle by vehicle."""
        return [self.element_hysteresis(result, v, e) for v in result.scenario.vehicles
                for e in v.elements]

    def profiles(self, result: Result) -> list[Profile]:
        """Crush profiles across the vehicles' fronts (3D)."""
        return []

    def reference_pulses(self, result: Result) -> list[np.ndarray]:
        """[n] m/s^2 the pulses that set the acceleration panels' range: each vehicle's
        reference mass (and a sled's pulse)."""
        acc = self.kinematics[0]
        return [result[f"{v.name}/{v.reference}/{acc}"] for v in result.scenario.vehicles]

    @abstractmethod
    def events(self, result: Result) -> list[Event]:
        """The run's events for the text log (any order)."""

    def required_channels(self, scenario: Scenario) -> list[str]:
        """The Result channels a replay of ``scenario`` reads."""
        names = [f"energy/{t}" for t in ("kinetic", "elastic", "absorbed", "external",
                                         "balance")]
        for v in scenario.vehicles:
            names += [f"{v.name}/{m.name}/{q}" for m in v.masses for q in ("x", "v", "a")]
            names += [f"{v.name}/{e.name}/{q}" for e in v.elements
                      for q in ("deflection", "force")]
        return names

    @abstractmethod
    def camera(self, scenario: Scenario) -> Camera:
        """A side view aimed at the impact."""

    def cameras(self, scenario: Scenario) -> list[Camera]:
        """The 3D views of the blueprint, the default first: by default the side view."""
        return [self.camera(scenario)]
