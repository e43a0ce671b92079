"""Groove flanks on the front and rear cells (``Outline.flank_slope``,
:mod:`mjcrash.engine.vehicle3d`): where they are, what they meet, and that a corner
ploughs along a flanked row instead of catching on it."""

from __future__ import annotations

import math
from dataclasses import replace

import mujoco
import numpy as np
import pytest

from mjcrash import scenes
from mjcrash.engine import build, simulate
from mjcrash.metrics import metrics
from mjcrash.model import BarrierImpact3D, Outline, Pole, RigidWall
from mjcrash.model.outline import CAPSULE_RADIUS

from .rest_pose import at_rest

CAR = scenes.load("wall_3d_56kph").vehicle
SLOPE = 0.25


def flanked(vehicle, slope: float = SLOPE, **outline):
    return replace(vehicle, outline=replace(vehicle.outline, flank_slope=slope, **outline))


def flank_geoms(model: mujoco.MjModel) -> list[int]:
    return [g for g in range(model.ngeom)
            if "/flank_" in (mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_GEOM, g) or "")]


def test_flanks_lean_over_the_neighbour_and_stay_inside_the_outline() -> None:
    veh = flanked(CAR)
    pose = at_rest(veh)
    built, m, d = pose.built, pose.built.model, pose.data
    slots = {s.cell.name: s for s in built.vehicles[0].cells}
    names = {mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_GEOM, g): g for g in flank_geoms(m)}
    interior = [(c, end) for c in veh.cells if c.row in ("front", "rear")
                for end in ("lo", "hi")]
    assert names, "flanks built"
    assert {n.split("/")[1] for n in names} <= {c.name for c, _ in interior}, \
        "flanks only on front and rear cells"
    ends = {(n.split("/")[1], n.rsplit("_", 1)[1]) for n in names}
    assert len(ends) == len(names)
    r = CAPSULE_RADIUS
    for name, g in names.items():
        cell = slots[name.split("/")[1]].cell
        centre = pose.local(d.geom_xpos[g])
        axis = pose.geom_axis(g)
        half = m.geom_size[g][1]
        ends = [centre + s * half * axis for s in (-1.0, 1.0)]
        nx, ny = cell.normal
        tx, ty = cell.tangent
        depth = [-(e[0] - cell.centre[0]) * nx - (e[1] - cell.centre[1]) * ny for e in ends]
        along = [(e[0] - cell.centre[0]) * tx + (e[1] - cell.centre[1]) * ty for e in ends]
        shallow, deep = (0, 1) if depth[0] < depth[1] else (1, 0)
        assert depth[shallow] == pytest.approx(2 * r, abs=1e-9), f"{name}: starts 2r deep"
        assert depth[deep] - depth[shallow] <= veh.outline.flank_depth + 1e-9, name
        lean = (along[deep] - along[shallow]) / (depth[deep] - depth[shallow])
        assert abs(lean) == pytest.approx(SLOPE, rel=1e-9), f"{name}: leans {lean:.4f}"
        assert (lean > 0) == (along[shallow] > 0), f"{name}: leans away from its own cell"
        # the deep end stays inside the row by the capsule's diameter, i.e. inside the
        # outline: no flank pokes out past a corner
        row = veh.row(cell.row)
        span = max(abs((c.centre[0] - cell.centre[0]) * tx + (c.centre[1] - cell.centre[1]) * ty)
                   + 0.5 * c.width for c in row)
        assert abs(along[deep]) <= span - 2 * r + 1e-9, f"{name}: reaches past the row's end"



def test_flanks_meet_the_partner_but_not_its_flanks_nor_their_own_vehicle() -> None:
    a = flanked(CAR)
    b = replace(a, vehicle=replace(a.vehicle, name="b"))
    sc = scenes.load("car_to_car_offset_50kph")
    built = build(replace(sc, vehicle_a=a, vehicle_b=b))
    m = built.model

    def collide(g1: int, g2: int) -> bool:
        return bool(m.geom_contype[g1] & m.geom_conaffinity[g2] or
                    m.geom_contype[g2] & m.geom_conaffinity[g1])

    va, vb = built.vehicles
    flanks = flank_geoms(m)
    fa = [g for g in flanks if m.geom_bodyid[g] in {s.body for s in va.cells}]
    fb = [g for g in flanks if g not in fa]
    ca, cb = [s.geom for s in va.cells], [s.geom for s in vb.cells]
    assert fa and fb
    assert all(collide(f, c) for f in fa for c in cb), "a's flanks meet b's cells"
    assert all(collide(f, c) for f in fb for c in ca), "b's flanks meet a's cells"
    assert not any(collide(f, g) for f in fa for g in fb), "flanks never meet flanks"
    assert not any(collide(f, g) for f in fa for g in ca + fa), "nor their own vehicle"
    assert (m.geom_condim[flanks] == m.geom_condim[ca[0]]).all()
    assert np.allclose(m.geom_friction[flanks], m.geom_friction[ca[0]])
    assert np.allclose(m.geom_solref[flanks], m.geom_solref[ca[0]])


def test_flanks_meet_a_block_and_a_face_but_never_a_pole() -> None:
    """The flanks meet a rigid block (its corner catches in a groove as a partner's
    does) and a deformable barrier's face strips (stepped like a dented outline), but
    never a pole: a centred pole's notch is the same with flanks as without (a flank it
    reached would drag the neighbour into the notch)."""
    def collide(m, g1: int, g2: int) -> bool:
        return bool(m.geom_contype[g1] & m.geom_conaffinity[g2] or
                    m.geom_contype[g2] & m.geom_conaffinity[g1])

    def geoms(sc, prefix: str) -> tuple[mujoco.MjModel, list[int], list[int], list[int]]:
        m = build(replace(sc, vehicle=flanked(sc.vehicle))).model
        names = {g: mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_GEOM, g) or ""
                 for g in range(m.ngeom)}
        shapes = [g for g, n in names.items() if n.startswith(prefix)]
        cells = [g for g, n in names.items() if n.startswith("car/") and "/flank_" not in n
                 and m.geom_contype[g]]
        return m, shapes, cells, flank_geoms(m)

    m, shapes, cells, flanks = geoms(scenes.load("odb_r94_56kph"), "barrier/")
    assert len(shapes) > 1 and flanks and cells, "face strips and the block"
    assert all(collide(m, f, g) for f in flanks for g in shapes), "flanks meet face and block"
    m, poles, cells, flanks = geoms(scenes.load("pole_32kph"), "barrier/pole")
    assert poles and flanks
    assert not any(collide(m, f, g) for f in flanks for g in poles), "never a pole"
    assert all(collide(m, c, g) for c in cells for g in poles), "the cells meet it"
    pole = BarrierImpact3D(vehicle=CAR, speed=8.0, barrier=Pole())
    plain = metrics(simulate(pole)).vehicles[0].crush_profile
    with_flanks = metrics(simulate(replace(pole, vehicle=flanked(CAR)))).vehicles[0]
    assert np.array_equal(plain, with_flanks.crush_profile), "the pole's notch: unchanged"


def test_a_flat_wall_never_touches_the_flanks() -> None:
    """A full-width wall crushes every front cell alike: the flanks, which lie two radii
    below their cells' faces and within the row, never meet it, so the run is the run
    without flanks."""
    plain = simulate(BarrierImpact3D(vehicle=CAR, speed=15.0, barrier=RigidWall()))
    with_flanks = simulate(BarrierImpact3D(vehicle=flanked(CAR), speed=15.0,
                                           barrier=RigidWall()))
    for name in ("car/body/x", "car/body/v_x", "car/front5/crush", "car/body/yaw"):
        a, b = plain[name], with_flanks[name]
        assert np.abs(a - b).max() <= 1e-9 * max(np.abs(a).max(), 1.0), name


@pytest.mark.parametrize("fraction", [1.0, 0.5])
def test_a_corner_ploughs_along_a_flanked_row_and_the_cars_glance(fraction: float) -> None:
    """oblique_low_overlap_56kph (equal cars, one standing): a full engagement would
    leave both at the common velocity, a delta-V of half the closing speed (momentum);
    a glance transmits a small part of it. With flanks the striker's corner ploughs
    along the struck car's front and scrapes past, at the default cells and at half of
    them; without flanks, at the default cells, they catch."""
    sc = scenes.load("oblique_low_overlap_56kph")
    assert sc.vehicle_a.outline.flank_slope == SLOPE

    def narrow(v):
        return replace(v, outline=replace(v.outline, cell_width=fraction * v.outline.cell_width))

    sc = replace(sc, vehicle_a=narrow(sc.vehicle_a), vehicle_b=narrow(sc.vehicle_b))
    engaged = 0.5 * sc.speed_a
    m = metrics(simulate(sc))
    for v in m.vehicles:
        assert v.delta_v_resultant < 0.3 * engaged, \
            f"{v.vehicle}: delta-V {v.delta_v_resultant:.2f} m/s, full engagement {engaged:.2f}"
    if fraction == 1.0:
        no = replace(sc, vehicle_a=flanked(sc.vehicle_a, 0.0),
                     vehicle_b=flanked(sc.vehicle_b, 0.0))
        caught = metrics(simulate(no)).vehicles[0].delta_v_resultant
        assert caught > 0.6 * engaged, f"without flanks: delta-V {caught:.2f} m/s"


@pytest.mark.parametrize("field,value,rule", [
    ("flank_slope", -0.1, "must be >= 0"),
    ("flank_slope", 1.5, "must be <= 1"),
    ("flank_slope", math.nan, "finite"),
    ("flank_depth", 0.0, "must be > 0"),
])
def test_bad_flank_fields_are_refused_by_name(field: str, value: float, rule: str) -> None:
    with pytest.raises(ValueError, match=rf"Outline\.{field} = .*{rule}"):
        Outline(**{field: value})


def test_the_deformable_barrier_rebound_does_not_catch_on_a_strip() -> None:
    """moderate_overlap_64kph (flanks on): the car's yaw at the end hardly depends on
    where the cells' edges fall (19, 20 and 21 front cells: within 1 deg), where without
    flanks a face strip's corner caught in the car's groove in the rebound and the yaw
    spread over more than 6 deg."""
    sc = scenes.load("moderate_overlap_64kph")
    assert sc.vehicle.outline.flank_slope > 0.0

    def yaws(slope: float) -> list[float]:
        out = []
        for width in (0.1, 0.096, 0.09):
            v = flanked(sc.vehicle, slope, cell_width=width)
            r = simulate(replace(sc, vehicle=v))
            out.append(math.degrees(float(r["car/body/yaw"][-1])))
        return out

    with_flanks, without = yaws(sc.vehicle.outline.flank_slope), yaws(0.0)
    assert max(with_flanks) - min(with_flanks) < 1.0, f"yaw at the end {with_flanks} deg"
    assert max(without) - min(without) > 3.0, f"the catch without flanks: {without} deg"
