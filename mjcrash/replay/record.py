"""Logging a replay to a rerun recording: entity paths, 3D frames and plot columns.

Asks the Result's scene drawer (:func:`mjcrash.replay.drawers.drawer_for`) for the
pieces and logs them the same way for every scenario family. Needs rerun and trimesh
(the ``viz`` extra). Scalars are logged with ``send_columns`` at the Result's full
rate, the 3D frames at :data:`~mjcrash.replay.scene.FRAME_RATE`.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import replace
from typing import Any, Literal

import numpy as np
import rerun as rr

from ..model import Vehicle
from ..result import Result
from ..units import to_display
from .charts import hysteresis_chart
from .drawers import check_result, drawer_for, events
from .eventlog import Event, time_digits
from .geometry import Solids, car_body, smoothstep, vertex_normals
from .panels import CfcFilter, Series, marker_path, resolve_cfc
from .record_occupant import log_occupant_replay
from .scene import (
    TIMELINE,
    Arrows,
    Hysteresis,
    Lines,
    MovingBoxes,
    Profile,
    Scene,
    mass_colors,
)
from .style import (
    ARROW,
    AXES,
    CURVE,
    GROUND,
    MARKER,
    OTHER_PAINT,
    PAINT,
    PALETTE,
    TYRE,
    force_colors,
    fraction_of_peak,
    lighter,
    rgba,
)

#: m, a crush-zone shape is logged only once it differs this much from the last one
MESH_TOLERANCE = 2e-4
#: the car bodies' opacity (0-255): the masses and elements show through
BODY_ALPHA = 185


class Rooted:
    """A recording stream that logs every entity under ``/<root>`` (two runs in one
    recording); times and everything else pass through."""

    def __init__(self, rec: rr.RecordingStream, root: str) -> None:
        if not root or "/" in root:
            raise ValueError(f"Rooted root = {root!r}: must be one non-empty path part")
        self.rec, self.root = rec, root

    def log(self, path: str, *args: Any, **kwargs: Any) -> None:
        self.rec.log(f"{self.root}/{path}", *args, **kwargs)

    def send_columns(self, path: str, *args: Any, **kwargs: Any) -> None:
        self.rec.send_columns(f"{self.root}/{path}", *args, **kwargs)

    def set_time(self, *args: Any, **kwargs: Any) -> None:
        self.rec.set_time(*args, **kwargs)

    def reset_time(self) -> None:
        self.rec.reset_time()


def time_column(seconds: np.ndarray) -> rr.TimeColumn:
    """The ``sim_time`` column of ``seconds``, as integer nanoseconds rounded."""
    ns = np.round(np.asarray(seconds, float) * 1e9).astype(np.int64)
    return rr.TimeColumn(TIMELINE, duration=ns.astype("timedelta64[ns]"))


def _log_solids(rec: rr.RecordingStream, solids: Solids) -> None:
    if solids.kind == "cylinder":
        rec.log(solids.path, rr.Cylinders3D(
            centers=list(solids.centers), lengths=[2.0 * s[1] for s in solids.sizes],
            radii=[s[0] for s in solids.sizes], colors=list(solids.colors), fill_mode="solid",
            labels=list(solids.labels), show_labels=False), static=True)
        return
    turned = {} if solids.yaws is None else {"rotation_axis_angles": [
        rr.RotationAxisAngle(axis=[0.0, 0.0, 1.0], radians=y) for y in solids.yaws]}
    rec.log(solids.path, rr.Boxes3D(
        centers=list(solids.centers), half_sizes=list(solids.sizes), colors=list(solids.colors),
        fill_mode="solid", labels=list(solids.labels), show_labels=False, **turned),
        static=True)


def _log_static_world(rec: rr.RecordingStream, scene: Scene) -> None:
    """The ground and the partner's solids (barrier, pole, sled) that never move."""
    sc = scene.result.scenario
    rec.log("world", rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)
    # ground: around everything the vehicles sweep, with room for three lengths each way
    # (a wide, low view, such as the stacked views of two runs, sees that far)
    xs = [b.x for b in scene.bodies.values()] + [np.zeros(1)]
    ys = [b.y for b in scene.bodies.values()] + [np.zeros(1)]
    reach = 3.0 * max(v.length for v in sc.vehicles) + 2.5
    x0, x1 = float(min(np.min(x) for x in xs)) - reach, float(max(np.max(x) for x in xs)) + reach
    y0, y1 = float(min(np.min(y) for y in ys)) - 6.0, float(max(np.max(y) for y in ys)) + 6.0
    rec.log("world/ground", rr.Boxes3D(
        centers=[[0.5 * (x0 + x1), 0.5 * (y0 + y1), -0.01]],
        half_sizes=[[0.5 * (x1 - x0), 0.5 * (y1 - y0), 0.01]],
        colors=[GROUND], fill_mode="solid"), static=True)
    for solids in scene.drawer.solids(scene):
        _log_solids(rec, solids)


def _log_moving_boxes(rec: rr.RecordingStream, scene: Scene, boxes: MovingBoxes) -> None:
    n, k = boxes.centers.shape[:2]
    rec.log(boxes.path, rr.Boxes3D.from_fields(colors=[boxes.color], fill_mode="solid"),
            static=True)
    rec.send_columns(boxes.path, indexes=[time_column(scene.times)], columns=rr.Boxes3D.columns(
        centers=boxes.centers.reshape(-1, 3), half_sizes=boxes.half_sizes.reshape(-1, 3)
    ).partition([k] * n))


def _log_body(rec: rr.RecordingStream, scene: Scene, vehicle: Vehicle,
              paint: tuple[int, int, int, int], alpha: int) -> None:
    """The car body: rigid rear (static), crush zone (per frame), wheels."""
    result = scene.result
    idx = scene.frames
    times = time_column(scene.times)
    root = f"world/vehicles/{vehicle.name}"
    body = car_body(vehicle.length, vehicle.width, vehicle.height)
    zone_end = scene.drawer.crush_zone_end(result, vehicle)
    shift_of = scene.drawer.crush_shift(result, vehicle, idx, zone_end)
    colors = body.colors.copy()
    if paint != PAINT:
        colors[np.all(colors == np.array(PAINT, np.uint8), axis=1)] = paint
    vertices = np.asarray(body.mesh.vertices)
    faces = np.asarray(body.mesh.faces)
    # faces touching the crush zone deform (their vertices behind it have no shift)
    in_zone = body.vertex_stations < zone_end - 1e-9
    zone_face = np.any(in_zone[faces], axis=1)

    def submesh(keep: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        ids = np.unique(faces[keep])
        lookup = np.full(len(vertices), -1)
        lookup[ids] = np.arange(len(ids))
        return ids, lookup[faces[keep]].astype(np.uint32)

    rear_ids, rigid_faces = submesh(~zone_face)
    rigid_vertices = vertices[rear_ids]
    rec.log(f"{root}/body/rigid", rr.Mesh3D(
        vertex_positions=rigid_vertices, triangle_indices=rigid_faces,
        vertex_normals=vertex_normals(rigid_vertices[None], rigid_faces.astype(np.int64))[0],
        vertex_colors=colors[rear_ids], albedo_factor=(255, 255, 255, alpha)), static=True)

    front_ids, zone_faces = submesh(zone_face)
    zone_rest = vertices[front_ids]
    s, y = -zone_rest[:, 0], zone_rest[:, 1]
    deformed = np.broadcast_to(zone_rest, (len(idx),) + zone_rest.shape).copy()
    deformed[:, :, 0] += shift_of(s, y)
    # crumpling where the structure is compressed (cosmetic; x stays exact): the
    # panels fold up and out with a ~0.22 m pitch and darken with the local shortening
    ds = 0.02
    lo = np.maximum(s - ds, 0.0)
    # local shortening per length: the front moves back more than the stations behind
    strain = np.clip((shift_of(s + ds, y) - shift_of(lo, y)) / (s + ds - lo), 0.0, 0.9)
    fade = smoothstep((zone_end - s) / 0.1)  # none at the seam with the rigid part
    pitch = 0.22
    phase = np.sin(np.pi * s / pitch) ** 2
    # a fold of one pitch shortened by the strain rises like a tent
    bulge = 0.5 * pitch * np.sqrt(1.0 - (1.0 - strain) ** 2) * phase * fade  # m
    z_mid = 0.5 * (zone_rest[:, 2].max() + zone_rest[:, 2].min())
    deformed[:, :, 2] += bulge * np.where(zone_rest[:, 2] > z_mid, 1.0, -0.3)
    deformed[:, :, 1] += 0.6 * bulge * np.sign(zone_rest[:, 1])
    deformed = deformed.astype(np.float32)
    normals = vertex_normals(deformed, zone_faces.astype(np.int64))
    nz = len(front_ids)
    darken = 1.0 - 0.55 * np.clip(strain * fade / 0.4, 0.0, 1.0) * (0.6 + 0.4 * phase)
    zone_colors = np.repeat(colors[front_ids][None], len(idx), axis=0)
    zone_colors[:, :, :3] = np.round(zone_colors[:, :, :3] * darken[:, :, None])
    # frames where the shape has not moved by MESH_TOLERANCE since the last one logged
    # are left out: the viewer shows the latest shape (after separation, the set one)
    keep = [0]
    for f in range(1, len(idx)):
        if np.max(np.abs(deformed[f] - deformed[keep[-1]])) > MESH_TOLERANCE:
            keep.append(f)
    rec.log(f"{root}/body/crush_zone", rr.Mesh3D.from_fields(
        triangle_indices=zone_faces, albedo_factor=(255, 255, 255, alpha)), static=True)
    rec.send_columns(
        f"{root}/body/crush_zone", indexes=[time_column(result.time[idx[keep]])],
        columns=rr.Mesh3D.columns(
            vertex_positions=deformed[keep].reshape(-1, 3),
            vertex_normals=normals[keep].reshape(-1, 3),
            vertex_colors=zone_colors[keep].reshape(-1, 4)).partition([nz] * len(keep)))

    # wheels: cylinders about y, the front pair moving with the crush zone
    half_track = 0.5 * body.wheel_track
    quarter = rr.RotationAxisAngle(axis=[1.0, 0.0, 0.0], degrees=90.0)
    rec.log(f"{root}/wheels/rear", rr.Cylinders3D(
        centers=[[-body.rear_axle, -half_track, body.wheel_radius],
                 [-body.rear_axle, half_track, body.wheel_radius]],
        lengths=[body.wheel_width] * 2, radii=[body.wheel_radius] * 2,
        rotation_axis_angles=[quarter] * 2, colors=[TYRE], fill_mode="solid"), static=True)
    rec.log(f"{root}/wheels/front", rr.Cylinders3D.from_fields(
        lengths=[body.wheel_width] * 2, radii=[body.wheel_radius] * 2,
        rotation_axis_angles=[quarter] * 2, colors=[TYRE], fill_mode="solid"), static=True)
    axle = np.full(2, body.front_axle)
    centers = np.zeros((len(idx), 2, 3))
    centers[:, :, 0] = -body.front_axle + shift_of(axle, np.array([-half_track, half_track]))
    centers[:, 0, 1], centers[:, 1, 1] = -half_track, half_track
    centers[:, :, 2] = body.wheel_radius
    rec.send_columns(f"{root}/wheels/front", indexes=[times], columns=rr.Cylinders3D.columns(
        centers=centers.reshape(-1, 3)).partition([2] * len(idx)))


def mass_radius(mass: float) -> float:
    """m, radius of the sphere that draws a lumped mass of ``mass`` kg."""
    return float(np.clip(0.055 * (mass / 25.0) ** (1.0 / 3.0), 0.04, 0.18))


def _log_lines(rec: rr.RecordingStream, root: str, scene: Scene, lines: Lines) -> None:
    """Element lines: points [F, S, K, 3] (S strips of K points), force [F, S] (N)."""
    path = f"{root}/{lines.group}/{lines.name}"
    n, count = lines.points.shape[0], lines.points.shape[1]
    rec.log(path, rr.LineStrips3D.from_fields(
        radii=[0.012], labels=[lines.label], show_labels=False), static=True)
    rec.send_columns(path, indexes=[time_column(scene.times)], columns=rr.LineStrips3D.columns(
        strips=list(lines.points.reshape(n * count, lines.points.shape[2], 3)),
        colors=force_colors(fraction_of_peak(lines.force)).reshape(-1, 4),
    ).partition([count] * n))


def _log_model(rec: rr.RecordingStream, scene: Scene, vehicle: Vehicle,
               colors: dict[str, tuple[int, int, int]]) -> None:
    """Masses as spheres and elements as lines between their ends, coloured by force,
    all in the vehicle's body frame."""
    root = f"world/vehicles/{vehicle.name}"
    n = len(scene.frames)
    times = time_column(scene.times)
    for m in vehicle.masses:
        r = mass_radius(m.mass)
        path = f"{root}/masses/{m.name}"
        rec.log(path, rr.Ellipsoids3D.from_fields(
            half_sizes=[[r, r, r]], colors=[rgba(colors[m.name])], fill_mode="solid",
            labels=[m.name], show_labels=False), static=True)
        centers = np.zeros((n, 3))
        centers[:, 0] = scene.mass_x(vehicle, m.name)
        centers[:, 2] = scene.model_height
        rec.send_columns(path, indexes=[times], columns=rr.Ellipsoids3D.columns(centers=centers))
    for lines in scene.drawer.element_lines(scene, vehicle):
        _log_lines(rec, root, scene, lines)


def _log_contacts(rec: rr.RecordingStream, scene: Scene, arrows: list[Arrows]) -> None:
    """Arrows of the partner's forces, scaled so that the largest is a quarter of the
    first vehicle's length (at least 0.4 m)."""
    if not arrows:
        return
    peak = max(float(np.max(np.linalg.norm(a.vectors, axis=1))) for a in arrows) or 1.0
    longest = max(0.25 * scene.result.scenario.vehicles[0].length, 0.4)  # m, the peak's arrow
    times = time_column(scene.times)
    for a in arrows:
        path = f"world/vehicles/{a.vehicle}/contact/{a.name}"
        rec.log(path, rr.Arrows3D.from_fields(radii=[0.025], colors=[ARROW]), static=True)
        rec.send_columns(path, indexes=[times], columns=rr.Arrows3D.columns(
            origins=a.origins, vectors=a.vectors * (longest / peak)))


def _log_series(rec: rr.RecordingStream, times: rr.TimeColumn, series: Series) -> None:
    rec.log(series.path, rr.SeriesLines(names=[series.label], colors=[rgba(series.color)],
                                        widths=[series.width]), static=True)
    rec.send_columns(series.path, indexes=[times],
                     columns=rr.Scalars.columns(scalars=series.display))


#: the crush profile's bar width, in path numbers
BAR_WIDTH = 0.9


def _log_profile(rec: rr.RecordingStream, result: Result, scene: Scene,
                 profile: Profile) -> None:
    """The crush across the front (one bar per load path, at its number 0 (right) to
    P - 1 (left), as the crush plots name them ``path<i>``; heights in mm) at every 3D
    frame, for the bar-chart view. Numbers, not lateral positions: the viewer labels
    the x axis at powers of ten only, where they lie well apart, so a car's width in
    metres reads "0, 1" and in mm "0, 1000", while the paths' numbers are each labelled."""
    # rerun 0.41 draws a bar from its abscissa to abscissa + width: start each bar
    # BAR_WIDTH / 2 left of its path number, so that the number's label sits below it
    position = np.arange(len(profile.positions), dtype=float) - 0.5 * BAR_WIDTH
    widths = np.full(len(position), BAR_WIDTH, dtype=np.float32)
    crush = to_display(profile.crush, "length")
    for k in scene.frames:
        ns = int(np.round(float(result.time[k]) * 1e9))
        rec.set_time(TIMELINE, duration=np.timedelta64(ns, "ns"))
        rec.log(f"plots/crush_profile/{profile.vehicle}",
                rr.BarChart(np.asarray(crush[k], float), abscissa=position, widths=widths))
    rec.reset_time()


def _log_markers(rec: rr.RecordingStream, result: Result, series: Sequence[Series],
                 evs: Sequence[Event], name: str = "") -> None:
    """Each event as a marker on the plotted lines it names (:attr:`Event.marks`), at
    the line's value at the event's sample; one entity per panel and vehicle."""
    lines = {(s.panel, s.name): s for s in series}
    points: dict[str, list[tuple[float, float]]] = {}
    for e in evs:
        for mark in e.marks:
            line = lines.get(mark)
            if line is None:
                continue
            i = int(np.argmin(np.abs(result.time - e.time)))
            points.setdefault(marker_path(*mark), []).append((float(result.time[i]),
                                                              float(line.display[i])))
    several = len(result.scenario.vehicles) > 1
    for path, rows in points.items():
        rows.sort()
        part = path.rsplit("/", 1)[1]
        label = f"{part} events" if several else "events"
        rec.log(path, rr.SeriesPoints(names=[f"{name}: {label}" if name else label],
                                      colors=[rgba(MARKER)], markers=["diamond"],
                                      marker_sizes=[5.0]), static=True)
        rec.send_columns(path, indexes=[time_column(np.array([t for t, _y in rows]))],
                         columns=rr.Scalars.columns(scalars=np.array([y for _t, y in rows])))


def _log_hysteresis(rec: rr.RecordingStream, scene: Scene, h: Hysteresis) -> None:
    """Axes, labelled ticks and the whole curve (static), and the element's state at
    each 3D frame as a point moving along it."""
    chart = hysteresis_chart(h)
    root = f"force_deflection/{h.vehicle}/{h.element}"
    rec.log(f"{root}/axes", rr.LineStrips2D(chart.axes(), radii=[0.15], colors=[AXES]),
            static=True)
    positions, texts = chart.labels()
    rec.log(f"{root}/ticks", rr.Points2D(positions, radii=[0.01], colors=[AXES],
                                         labels=texts, show_labels=True), static=True)
    curves = chart.to_chart(to_display(h.deflection, "length"), to_display(h.force, "force"))
    colors = [rgba(PALETTE[j % len(PALETTE)] if len(h.names) > 1 else CURVE)
              for j in range(len(h.names))]
    rec.log(f"{root}/curve", rr.LineStrips2D(
        [curves[:, j] for j in range(len(h.names))], radii=[0.3], colors=colors,
        labels=list(h.names), show_labels=len(h.names) > 1), static=True)
    now = curves[scene.frames]  # [F, k, 2]
    rec.log(f"{root}/now", rr.Points2D.from_fields(radii=[1.2], colors=[rgba(ARROW[:3])]),
            static=True)
    rec.send_columns(f"{root}/now", indexes=[time_column(scene.times)],
                     columns=rr.Points2D.columns(positions=now.reshape(-1, 2)).partition(
                         [len(h.names)] * len(scene.frames)))


def _log_events(rec: rr.RecordingStream, evs: Sequence[Event], digits: int) -> None:
    """The events as a text log, each line led by its time in ms to ``digits``."""
    if not evs:
        return
    rec.send_columns("events", indexes=[time_column(np.array([e.time for e in evs]))],
                     columns=rr.TextLog.columns(text=[e.line(digits) for e in evs],
                                                level=[e.level for e in evs]))


#: drawer.recording -> the logger of a replay with a scene of its own (the vehicle
#: scenes, "vehicles", are logged by :func:`log_replay` itself)
RECORDERS = {"occupant": log_occupant_replay}


def _named(series: Sequence[Series], name: str, line_tint: float) -> list[Series]:
    """The series with their labels led by ``name`` and their colours lightened."""
    out = list(series)
    if name:
        out = [replace(s, label=f"{name}: {s.label}") for s in out]
    if line_tint:
        out = [replace(s, color=lighter(s.color, line_tint)) for s in out]
    return out


def log_replay(rec: rr.RecordingStream, result: Result, *,
               cfc60: CfcFilter | None | Literal[False] = None,
               extra_series: Sequence[Series] = (), root: str = "", name: str = "",
               line_tint: float = 0.0) -> None:
    """Log the whole replay of ``result`` to ``rec`` (see :mod:`mjcrash.replay`).

    cfc60: filter ``f(signal, sample_rate_hz) -> filtered`` for the CFC 60 plots;
    None: :func:`~mjcrash.replay.panels.default_cfc60`; False: raw accelerations only.
    extra_series: further lines at the Result's sample times (a test's channels,
    :func:`~mjcrash.replay.overlay.overlay_series`). root: log every entity under
    ``/<root>``; name: prefix of the legends' labels (``"A: cabin"``); line_tint: how
    far (0-1) the plotted lines' colours move towards white (:func:`~mjcrash.replay.
    style.lighter`), so a second run reads apart from the first; all three for a
    recording of several runs.
    """
    check_result(result)
    if root:
        rec = Rooted(rec, root)  # type: ignore[assignment]
    cfc = resolve_cfc(cfc60)
    drawer = drawer_for(result.scenario)
    recorder = RECORDERS.get(drawer.recording)
    if recorder is not None:  # a scene of its own (the occupant sled's)
        series = _named([*drawer.series(result, cfc), *extra_series], name, line_tint)
        recorder(rec, result, series, events(result), name)
        return
    scene = Scene.of(result, drawer)
    _log_static_world(rec, scene)
    for boxes in drawer.moving_boxes(scene):
        _log_moving_boxes(rec, scene, boxes)
    colors = mass_colors(result)
    times = time_column(scene.times)
    for i, v in enumerate(result.scenario.vehicles):
        body = scene.bodies[v.name]
        translation = np.stack([body.x, body.y, np.zeros(len(scene.frames))], axis=1)
        rec.send_columns(f"world/vehicles/{v.name}", indexes=[times],
                         columns=rr.Transform3D.columns(translation=translation,
                                                        quaternion=body.quaternion))
        if drawer.draws_bodies:
            _log_body(rec, scene, v, PAINT if i == 0 else OTHER_PAINT, alpha=BODY_ALPHA)
        _log_model(rec, scene, v, colors[v.name])
    _log_contacts(rec, scene, drawer.contact_arrows(scene))
    all_times = time_column(result.time)
    series = _named(drawer.series(result, cfc, colors), name, line_tint)
    extra_series = _named(extra_series, name, line_tint)
    for line in [*series, *extra_series]:
        _log_series(rec, all_times, line)
    for profile in drawer.profiles(result):
        _log_profile(rec, result, scene, profile)
    for h in drawer.force_deflection(result):
        _log_hysteresis(rec, scene, h)
    evs = events(result)
    _log_events(rec, evs, time_digits(result.scenario.output_rate))
    _log_markers(rec, result, series, evs, name)
