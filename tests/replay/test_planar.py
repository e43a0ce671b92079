"""mjcrash.replay.planar: the 3D scenes' replay (pole, small overlap, ODB), read back."""

from __future__ import annotations

import numpy as np
from rerun.chunk import RrdReader

from mjcrash import replay, scenes
from mjcrash.engine import simulate
from mjcrash.replay.crush import front_y

from .readback import (
    blueprint_views,
    body_translation,
    components,
    entity_paths,
    front_vertices,
    scalars,
    temporal,
)


def test_planar_front_follows_each_load_path(planar_runs):
    """A pole crushes the middle of the front: each front vertex moves back by the load
    paths' crush at its lateral position."""
    result, path = planar_runs["pole_32kph"]
    (v3,) = result.scenario.vehicles3d
    x, y, rest_x = front_vertices(path, result)
    idx = replay.frame_indices(result)
    crush = np.stack(
        [result[f"car/front{i}/crush"][idx] for i in range(len(v3.row("front")))], axis=1
    )
    expected = -np.stack(
        [
            np.interp(y, np.sort(front_y(v3)), np.maximum(c, 0.0)[np.argsort(front_y(v3))])
            for c in crush
        ]
    )
    np.testing.assert_allclose(x - rest_x[None, :], expected, atol=1e-3)
    middle, side = np.abs(y) < 0.1, np.abs(y) > 0.7  # the nose face is 1.51 m wide
    assert np.max(-(x - rest_x)[:, middle]) > 0.4  # the pole's dent ...
    assert np.max(-(x - rest_x)[:, side]) < 0.05  # ... between intact corners
    assert "/world/barrier/pole" in entity_paths(path)
    static = components(path, static=True)
    assert "Cylinders3D:radii" in static["/world/barrier/pole"]


def test_planar_body_frame_follows_the_pose(planar_runs):
    """The small overlap turns the car: the body frame's rotation is its heading and
    its origin the front centre, cg_to_front ahead of the centre of mass."""
    result, path = planar_runs["small_overlap_64kph"]
    (v3,) = result.scenario.vehicles3d
    idx = replay.frame_indices(result)
    heading = result["car/body/heading"][idx]
    assert abs(heading[-1]) > np.radians(5)
    _t, q = temporal(path, "/world/vehicles/car", "Transform3D:quaternion")
    q = np.array([row[0] for row in q])
    np.testing.assert_allclose(2 * np.arctan2(q[:, 2], q[:, 3]), heading, atol=1e-6)
    t = body_translation(path)
    np.testing.assert_allclose(t[:, 0], result["car/body/px"][idx] + v3.cg_front * np.cos(heading),
                               atol=1e-6)
    np.testing.assert_allclose(t[:, 1], result["car/body/py"][idx] + v3.cg_front * np.sin(heading),
                               atol=1e-6)
    # the left (+y) front is crushed, the right is not
    x, y, rest_x = front_vertices(path, result)
    assert np.max(-(x - rest_x)[:, y > 0.7]) > 0.6
    assert np.max(-(x - rest_x)[:, y < -0.7]) < 0.05
    _t, crush = scalars(path, "/plots/crush/car/front3")
    np.testing.assert_allclose(crush, np.maximum(result["car/front3/crush"], 0) * 1e3, rtol=1e-12)


def test_planar_deformable_barrier_face_crushes(planar_runs):
    result, path = planar_runs["odb_r94_56kph"]
    idx = replay.frame_indices(result)
    _t, halves = temporal(path, "/world/barrier/face", "Boxes3D:half_sizes")
    depth = np.array([[h[0] for h in row] for row in halves])  # [F, strips] half depths
    faces = [f"face{j}" for j in range(depth.shape[1])]
    crush = np.stack([result[f"barrier/{f}/deflection"][idx] for f in faces], axis=1)
    np.testing.assert_allclose(depth, 0.27 - 0.5 * np.clip(crush, 0.0, 0.53), atol=1e-6)
    assert crush.max() > 0.1


def test_3d_replay_has_the_crush_profile_bar_chart(tmp_path):

    result = simulate(scenes.load("pole_offset_32kph"))
    path = replay.write_rrd(result, tmp_path / "pole.rrd")
    assert "/plots/crush_profile/car" in entity_paths(path)
    views = blueprint_views(path)
    assert any(
        kind == "BarChart" and origin == "/plots/crush_profile" for kind, origin, _ in views
    ), views
    batches = [c.to_record_batch() for c in RrdReader(path).store().stream().filter(
        content="/plots/crush_profile/car", has_timeline=replay.TIMELINE)]
    rows = sum(b.num_rows for b in batches)
    assert rows == len(replay.frame_indices(result)), "one crush profile per 3D frame"


def test_crush_profile_bars_are_the_paths_by_number(planar_runs):
    """The bar chart's x is each load path's number, 0 (right) to P - 1 (left), as the
    crush plots name them (the viewer labels each; lateral positions read "0, 1" in
    metres and "0, 1000" in mm), and its bars the paths' crush in mm at the 3D frames."""
    result, path = planar_runs["small_overlap_64kph"]
    (v3,) = result.scenario.vehicles3d
    batches = [c.to_record_batch() for c in RrdReader(path).store().stream().filter(
        content="/plots/crush_profile/car", has_timeline=replay.TIMELINE)]
    abscissa = [row[0]["buffer"] for b in batches
                for row in b.column("BarChart:abscissa").to_pylist()]
    values = np.array([row[0]["buffer"] for b in batches
                       for row in b.column("BarChart:values").to_pylist()])
    assert np.all(np.diff(front_y(v3)) != 0), "front cells are not in a row"
    # each bar starts half its width left of its path number (rerun draws it from there)
    from mjcrash.replay.record import BAR_WIDTH

    np.testing.assert_allclose(
        np.array(abscissa) + 0.5 * BAR_WIDTH,
        np.tile(np.arange(len(v3.row("front")), dtype=float), (len(abscissa), 1)),
        atol=1e-12,
        err_msg="crush profile bars (path numbers)",
    )
    idx = replay.frame_indices(result)
    crush = np.stack([np.maximum(result[f"car/front{i}/crush"][idx], 0.0)
                      for i in range(len(v3.row("front")))], axis=1) * 1e3
    np.testing.assert_allclose(values, crush, rtol=1e-12, atol=1e-12,
                               err_msg="crush profile heights (mm)")
    (name,) = [n for kind, _o, n in blueprint_views(path) if kind == "BarChart"]
    assert "load path 0 (right)" in name and name.startswith("Crush (mm)"), name


def test_dented_outline_is_logged_and_follows_the_cells(planar_runs):
    """The pole dents the front: the logged outline ring (``outline/dented``, one segment
    per cell) starts on the undeformed footprint and its front points move back by
    their cells' crush; the side and rear points stay."""
    from mjcrash.replay.planar import outline_points

    result, path = planar_runs["pole_32kph"]
    (v3,) = result.scenario.vehicles3d
    entity = "/world/vehicles/car/outline/dented"
    assert entity in entity_paths(path)
    _t, strips = temporal(path, entity, "LineStrips3D:strips")
    idx = replay.frame_indices(result)
    assert len(strips) == len(idx) and len(strips[-1]) == len(v3.cells), "a ring per frame"
    rest, moved = outline_points(result, v3, idx)
    half_w, length = 0.5 * v3.v.width, v3.v.length
    on_edge = np.minimum.reduce([np.abs(rest[:, 0]), np.abs(rest[:, 0] + length),
                                 np.abs(np.abs(rest[:, 1]) - half_w)])
    np.testing.assert_allclose(on_edge, 0.0, atol=1e-9, err_msg="rest ring on the footprint")
    logged = np.array([seg[0] for seg in strips[-1]])[:, :2]
    np.testing.assert_allclose(logged, rest + moved[-1], atol=1e-6, err_msg="last ring")
    front = np.abs(rest[:, 0]) < 1e-9
    by_y = {round(float(c.centre[1]), 9): c for c in v3.row("front")}
    for (x0, y0), (dx, dy) in zip(rest[front], moved[-1][front], strict=True):
        crush = result[f"car/{by_y[round(float(y0), 9)].name}/crush"][idx[-1]]
        assert abs(dx + crush) < 1e-12, (x0, y0)
        assert dy == 0.0
    assert np.max(-moved[-1][front, 0]) > 0.4, "the pole's dent"
    assert np.abs(moved[-1][~front]).max() < 0.05, "sides and rear nearly intact"
