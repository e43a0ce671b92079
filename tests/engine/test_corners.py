"""Rounded outline corners (``Outline.corner_radius``, :mod:`mjcrash.engine.vehicle3d`):
the footprint, the capsules along the arc, and a small-overlap impact that the rounded
corners turn into a sideswipe."""

from __future__ import annotations

import math
from dataclasses import replace

import mujoco
import numpy as np
import pytest

from mjcrash import scenes
from mjcrash.engine import build, simulate
from mjcrash.model import BarrierImpact3D, Outline, RigidWall, VehicleImpact3D
from mjcrash.model.outline import CAPSULE_RADIUS, corner_setback

from .rest_pose import at_rest

CAR = scenes.load("wall_3d_56kph").vehicle
RADIUS = 0.3


def rounded(vehicle, radius: float = RADIUS, **outline):
    return replace(vehicle, outline=replace(vehicle.outline, corner_radius=radius, **outline))


def test_corner_setback_is_the_arc() -> None:
    for u in np.linspace(0.0, RADIUS, 31):
        s = corner_setback(float(u), RADIUS)
        # the point (u, s) from the corner lies on the circle about (R, R)
        assert math.hypot(RADIUS - u, RADIUS - s) == pytest.approx(RADIUS, abs=1e-12)
    assert corner_setback(RADIUS + 0.01, RADIUS) == 0.0
    assert corner_setback(0.05, 0.0) == 0.0, "square"


def test_footprint_is_the_rounded_rectangle() -> None:
    veh = rounded(CAR)
    poly = np.array(veh.outline_polygon())
    x, y = poly[:, 0], poly[:, 1]
    area = 0.5 * abs(np.dot(x, np.roll(y, 1)) - np.dot(y, np.roll(x, 1)))
    # each quarter circle drawn with 8 chords (a fan of 8 triangles of angle pi/16 about
    # the corner's centre) falls short of the sector pi R^2/4 by the chords' segments
    chord = RADIUS ** 2 * (math.pi / 4 - 4 * math.sin(math.pi / 16))
    exact = veh.v.length * veh.v.width - (4 - math.pi) * RADIUS ** 2
    assert area == pytest.approx(exact - 4 * chord, rel=1e-9), "area of the rounded outline"
    assert x.max() == pytest.approx(veh.cg_front) and y.max() == pytest.approx(0.5 * veh.v.width)
    square = np.array(CAR.outline_polygon())
    assert len(square) == 4, "radius 0: the rectangle as before"


def test_capsules_follow_the_arc_and_the_rows_meet_at_45_degrees() -> None:
    veh = rounded(CAR)
    pose = at_rest(veh)
    m, d = pose.built.model, pose.data
    slot = pose.built.vehicles[0]
    r = CAPSULE_RADIUS
    a, h, b = veh.cg_front, 0.5 * veh.v.width, veh.cg_front - veh.v.length
    centres = [(a - RADIUS, -h + RADIUS), (a - RADIUS, h - RADIUS),
               (b + RADIUS, h - RADIUS), (b + RADIUS, -h + RADIUS)]
    ends = []
    for s in slot.cells:
        g = s.geom
        c = pose.local(d.geom_xpos[g])
        if m.geom_type[g] == mujoco.mjtGeom.mjGEOM_CAPSULE:
            axis = pose.geom_axis(g)
            pts = [c + k * m.geom_size[g][1] * axis for k in (-1.0, 1.0)]
        else:
            pts = [c]
        for p in pts:
            ends.append(p[:2])
            near = [q for q in centres if abs(p[0] - q[0]) <= RADIUS + 1e-9 and
                    abs(p[1] - q[1]) <= RADIUS + 1e-9 and
                    (p[0] - q[0]) * (q[0] - 0.5 * (a + b)) >= 0 and (p[1] - q[1]) * q[1] >= 0]
            if near:  # in a corner's square: on the arc of radius R - r
                q = near[0]
                dist = math.hypot(p[0] - q[0], p[1] - q[1])
                assert dist == pytest.approx(RADIUS - r, abs=1e-9), \
                    f"{s.cell.name}: {dist:.6f} m from the corner's centre"
            else:  # on the straight axis, r inside the outline
                inside = min(a - p[0], p[0] - b, h - abs(p[1]))
                assert inside == pytest.approx(r, abs=1e-9), f"{s.cell.name}: {inside:.6f}"
    meet = (RADIUS - r) / math.sqrt(2.0)
    for q in centres:  # both rows' capsules end on the 45 degree point of each corner
        point = np.array([q[0] + math.copysign(meet, q[0] - 0.5 * (a + b)),
                          q[1] + math.copysign(meet, q[1])])
        hits = [e for e in ends if np.hypot(*(e - point)) < 1e-9]
        assert len(hits) >= 2, f"corner at {q}: {len(hits)} capsule ends at the 45 deg point"


@pytest.mark.parametrize("radius,rule", [
    (0.05, "must be 0 \\(square\\) or at least 0.1 m"),
    (-0.2, "must be >= 0"),
])
def test_bad_corner_radius_is_refused_by_name(radius: float, rule: str) -> None:
    with pytest.raises(ValueError, match=rf"Outline\.corner_radius = .*{rule}"):
        Outline(corner_radius=radius)


def test_a_corner_radius_wider_than_the_car_is_refused_at_build() -> None:
    with pytest.raises(ValueError, match=r"Outline\.corner_radius = 1\.2: must be at most "
                                         r"half the width"):
        build(BarrierImpact3D(vehicle=rounded(CAR, 1.2), speed=10.0, barrier=RigidWall()))


def engagement(radius: float) -> float:
    """Head-on, 5 % overlap, 56 km/h each: the share of the closing speed removed."""
    base = scenes.load("car_to_car_offset_50kph")
    a = rounded(base.vehicle_a, radius, flank_slope=0.25)
    b = rounded(base.vehicle_b, radius, flank_slope=0.25)
    v = 56 / 3.6
    r = simulate(VehicleImpact3D(vehicle_a=a, vehicle_b=b, speed_a=v, speed_b=v,
                                 impact_angle=0.0, overlap=0.05, duration=0.12,
                                 ground_friction=0.7, contact_friction=0.3))

    def closing(k: int) -> float:
        out = 0.0
        for name, sign in (("car", 1.0), ("other", -1.0)):
            vx, vy = r[f"{name}/body/v_x"][k], r[f"{name}/body/v_y"][k]
            psi = r[f"{name}/body/heading"][k]
            out += sign * (vx * math.cos(psi) + vy * math.sin(psi))
        return out
    return 1.0 - closing(-1) / closing(0)


def test_rounded_corners_turn_a_5_percent_head_on_impact_into_a_sideswipe() -> None:
    """At 5 % overlap (92 mm) two square corners meet head-on and lock: the cars lose
    most of their closing speed. Rounded corners (R = 0.3 m) meet on their arcs, whose
    contact normal leans sideways, and push the cars apart: a sideswipe."""
    square, round_ = engagement(0.0), engagement(RADIUS)
    assert square > 0.5, f"square corners: engagement {square:.3f}"
    assert round_ < 0.1, f"rounded corners: engagement {round_:.3f}"


def test_impact_variants_of_a_rounded_car_equal_a_fresh_build() -> None:
    """The reparameteriser lays a case out with the rounded footprint, as the builder."""
    from mjcrash.engine import Reparameteriser3D

    from .test_reparam import assert_same_build

    base = scenes.load("oblique_low_overlap_56kph")
    base = replace(base, vehicle_a=rounded(base.vehicle_a), vehicle_b=rounded(base.vehicle_b))
    rep = Reparameteriser3D.of(build(base))
    assert rep is not None
    for values in ({"impact_angle": -0.2, "overlap": 0.3}, {"speed_a": 13.0, "overlap": 0.12}):
        sc = replace(base, **values)
        derived = rep.derive(sc)
        assert derived is not None, f"{values}: not derived"
        assert_same_build(build(sc), derived, f"rounded {values}")
