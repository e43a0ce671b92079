"""The 3D model against closed forms: two stiff vehicles against planar impact theory
(sticking, sliding, frictionless), CRASH3's energy of the outline's cells (uniform and
arbitrary profiles), and the move from full engagement to sideswipe over overlap and
angle."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from mjcrash import scenes
from mjcrash.closedform.crash3 import CrushProfile, resample_profile
from mjcrash.closedform.planar_impact import PlanarBody, planar_impact
from mjcrash.engine import simulate
from mjcrash.metrics import metrics
from mjcrash.metrics.planar import residual_crush, row_stiffness
from mjcrash.model import (
    BarrierImpact3D,
    Crush,
    Mass,
    RigidWall,
    Vehicle,
    Vehicle3D,
    VehicleImpact3D,
)
from mjcrash.model.outline import CAPSULE_RADIUS, Outline, crash3_residual

#: N/m, the whole front of a stiff vehicle (its sides and rear alike per width): the
#: impact lasts about 1.3 ms, over which the bodies barely turn
STIFF = 5e10
#: unloading over loading stiffness of every cell: restitution e = 1 / sqrt(U)
UNLOAD = 10.0


def stiff_car(name: str, mass: float, izz: float, length: float = 4.5,
              width: float = 1.8) -> Vehicle3D:
    """A one-mass vehicle whose cells are all linear springs of one ratio U of unloading
    to loading stiffness: two of them meet with restitution 1/sqrt(U) (energetic)."""
    v = Vehicle(name=name, masses=(Mass(name="body", mass=mass),),
                elements=(Crush(name="structure_front", front="barrier", rear="body",
                                loading=((0.0, 0.0), (1.0, STIFF)),
                                unloading_stiffness=UNLOAD * STIFF),),
                length=length, width=width, height=1.4)
    per_width = STIFF / width
    outline = Outline(side_a=0.0, side_b=per_width, rear_a=0.0, rear_b=per_width,
                      unloading=UNLOAD, pillar_factor=1.0)
    return Vehicle3D(vehicle=v, paths=1, yaw_inertia=izz, crush_zone=0.5, outline=outline,
                     wheelbase=2.7)


def world_velocity(r, name: str, k: int) -> tuple[np.ndarray, float]:
    """(velocity in the scene frame, yaw rate counter-clockwise) of a vehicle at sample k,
    from its J211 channels."""
    vx, vy, psi = r[f"{name}/body/v_x"][k], r[f"{name}/body/v_y"][k], r[f"{name}/body/heading"][k]
    c, s = math.cos(psi), math.sin(psi)
    return np.array([vx * c + vy * s, vx * s - vy * c]), -float(r[f"{name}/body/yaw_rate"][k])


@pytest.mark.parametrize("mu,regime", [(0.0, "sliding"), (0.05, "sliding"), (1.0, "sticking")],
                         ids=["frictionless", "sliding", "sticking"])
def test_stiff_vehicles_follow_planar_impact_theory(mu: float, regime: str) -> None:
    """a's front-left corner strikes b's side, 5 deg off square, while b drives along:
    both vehicles' delta-V (within 2 % of its magnitude) and change of yaw rate (within
    2 %) are planar impact theory's, with the restitution of the cells' law and
    Stronge's energetic rule (the slip stops during the sticking impact)."""
    ma, ia, mb, ib = 1500.0, 2500.0, 1200.0, 1900.0
    a, b = stiff_car("a", ma, ia), stiff_car("b", mb, ib)
    heading = math.pi / 2 + math.radians(5.0)
    va, vb = 12.0, 6.0
    base = VehicleImpact3D(vehicle_a=a, vehicle_b=b, speed_a=va, speed_b=vb, heading=heading,
                           offset=0.5, duration=0.0025, output_rate=200_000.0,
                           ground_friction=0.0, contact_friction=mu)
    x, y = base.b_position()
    # b's struck side: normal from a into b; a's corner capsule's end touches it
    n = (math.sin(heading), -math.cos(heading))
    corner = max(a.outline_polygon(), key=lambda p: p[0] * n[0] + p[1] * n[1])
    r_cap = CAPSULE_RADIUS
    centre = (corner[0] - r_cap, corner[1] - math.copysign(r_cap, corner[1]))
    point = (centre[0] + r_cap * n[0], centre[1] + r_cap * n[1])
    # the rounded corner stands off b's side by the gap: the bodies fly free until it
    # closes (no tyres), then meet
    gap = (corner[0] - point[0]) * n[0] + (corner[1] - point[1]) * n[1]
    sc = base
    (vax, vay), (vbx, vby) = sc.velocity_a, sc.velocity_b
    t0 = gap / ((vax - vbx) * n[0] + (vay - vby) * n[1])
    r = simulate(sc)
    theory = planar_impact(PlanarBody(mass=ma, yaw_inertia=ia, position=(vax * t0, vay * t0),
                                      velocity=sc.velocity_a),
                           PlanarBody(mass=mb, yaw_inertia=ib,
                                      position=(x + vbx * t0, y + vby * t0),
                                      velocity=sc.velocity_b),
                           contact_point=(point[0] + vax * t0, point[1] + vay * t0), normal=n,
                           restitution=1.0 / math.sqrt(UNLOAD), friction=mu,
                           restitution_kind="energetic")
    assert theory.regime == regime
    assert np.abs(r["a/contact/force"][-20:]).max() == 0.0, "the impact is over"
    for name, dv, dw in (("a", theory.delta_v1, theory.delta_yaw_rate1),
                         ("b", theory.delta_v2, theory.delta_yaw_rate2)):
        (v0, w0), (v1, w1) = world_velocity(r, name, 0), world_velocity(r, name, -1)
        err = np.abs((v1 - v0) - np.array(dv)) / np.linalg.norm(dv)
        assert err.max() < 0.02, f"{name}: delta-V {v1 - v0} vs theory {dv}"
        assert w1 - w0 == pytest.approx(dw, rel=0.02), f"{name}: change of yaw rate"
    p = r["momentum/p_x"], r["momentum/p_y"]
    assert max(np.abs(q - q[0]).max() for q in p) < 1e-6 * (ma * va + mb * vb), "momentum"


def rear_impact(barrier: RigidWall, speed: float = 30 / 3.6) -> BarrierImpact3D:
    """The built-in car backing into a rigid wall: its rear row, on CRASH3's law, crushes."""
    car = scenes.load("wall_3d_56kph").vehicle
    return BarrierImpact3D(vehicle=car, barrier=barrier, speed=speed, heading=math.pi,
                           duration=0.12, contact_friction=0.0, ground_friction=0.0)


def test_uniform_crush_absorbs_campbells_energy() -> None:
    """A square rear impact crushes the rear row uniformly; the row absorbs Campbell's
    E = w (A C + B C^2/2 + A^2/2B) of its residual crush C within 1 %."""
    sc = rear_impact(RigidWall())
    r = simulate(sc)
    car = sc.vehicle
    rear = car.row("rear")
    stiffness, _ = row_stiffness(car, "rear")
    residual = residual_crush(r, car, rear)  # the cells' permanent sets
    assert residual.min() > 0.1 and np.ptp(residual) < 5e-3 * residual.max(), "uniform"
    width = sum(c.width for c in rear)
    c3 = crash3_residual(float(residual.mean()), stiffness)
    campbell = stiffness.uniform_energy(c3, width)
    absorbed = sum(r[f"car/{c.name}/structure/absorbed"][-1] for c in rear)
    assert absorbed == pytest.approx(campbell, rel=1e-2), "Campbell's energy"
    assert r["car/rear/structure/absorbed"][-1] == pytest.approx(absorbed, rel=1e-12)
    (damage,) = [d for d in metrics(r).vehicles[0].damage if d.row == "rear"]
    assert damage.crash3_energy == pytest.approx(campbell, rel=1e-3), "the metric's CRASH3 energy"
    assert damage.width == pytest.approx(width)


@pytest.mark.parametrize("angle", [15.0, 30.0])
def test_crash3_energy_of_an_arbitrary_profile_is_the_cells_energy(angle: float) -> None:
    """An oblique rear impact leaves a sloping profile; the N-point CRASH3 energy of its
    residual crush (C = set - A/B of the cells' law, N points equally spaced over the
    damage width) is the energy the row absorbed, within 1 % (N = 4 x the cells)."""
    r = simulate(rear_impact(RigidWall(angle=math.radians(angle))))
    m = metrics(r).vehicles[0]
    (damage,) = [d for d in m.damage if d.row == "rear"]
    assert damage.max_residual > 0.15 and damage.profile[0] < 0.5 * damage.profile[-1], \
        "a sloping profile"
    car = r.scenario.vehicle
    rear = car.row("rear")
    stiffness, _ = row_stiffness(car, "rear")
    c = np.maximum(residual_crush(r, car, rear) - stiffness.a / stiffness.b, 0.0)
    half = 0.5 * rear[0].width
    ys = [rear[0].station - half] + [x.station for x in rear] + [rear[-1].station + half]
    cs = [c[0], *c, c[-1]]
    first = next(i for i, x in enumerate(cs) if x > 0.0)  # where C rises above 0
    start = ys[first - 1] + (ys[first] - ys[first - 1]) * (0.0 - cs[first - 1]) / (
        cs[first] - cs[first - 1]) if first else ys[0]
    points = resample_profile(ys, cs, 4 * len(rear), start=start, end=ys[-1])
    energy = CrushProfile(width=points.width, crush=points.crush).energy(stiffness)
    assert energy == pytest.approx(damage.absorbed, rel=1e-2), "N-point energy, N = 4 cells"
    # the NHTSA six points sample the profile's kinks (where C rises from 0, the row's end)
    # coarsely: within 3 % here
    assert damage.crash3_energy == pytest.approx(damage.absorbed, rel=3e-2)


def engagement(overlap: float, angle_deg: float) -> float:
    """Share of the closing speed along a's axis that the impact removes (1: the fronts
    lock and stop, above 1 with rebound; near 0: a sideswipe) for two of the built-in
    cars head-on at 56 km/h each, b overlapping that much of a's width on its left and
    turned by the angle so that its path leaves a's (b's heading pi - angle)."""
    base = scenes.load("car_to_car_offset_50kph")
    sc = VehicleImpact3D(vehicle_a=base.vehicle_a, vehicle_b=base.vehicle_b,
                         speed_a=56 / 3.6, speed_b=56 / 3.6,
                         impact_angle=-math.radians(angle_deg), overlap=overlap,
                         duration=0.12, ground_friction=0.7, contact_friction=0.3)
    r = simulate(sc)
    (va0, _), (va1, _) = world_velocity(r, "car", 0), world_velocity(r, "car", -1)
    (vb0, _), (vb1, _) = world_velocity(r, "other", 0), world_velocity(r, "other", -1)
    return float(1.0 - (va1[0] - vb1[0]) / (va0[0] - vb0[0]))


def test_glancing_moves_from_full_engagement_to_sideswipe() -> None:
    """Over overlap and angle the impact goes from the fronts locking (half the width,
    square) to the cars sliding past each other (5 %, 30 deg): engagement falls with
    the overlap and with the angle (analysis/glancing_map.py plots the map)."""
    full = engagement(0.5, 0.0)
    assert full > 0.95, f"50 %, square: the fronts lock ({full:.3f})"
    half = engagement(0.2, 15.0)
    swipe = engagement(0.05, 30.0)
    assert swipe < 0.5, f"5 %, 30 deg: a sideswipe ({swipe:.3f})"
    assert full > half > swipe, (full, half, swipe)


def halved(sc):
    """The scene with every vehicle's cells half as wide."""
    def half(v: Vehicle3D) -> Vehicle3D:
        return replace(v, outline=replace(v.outline, cell_width=0.5 * v.outline.cell_width))
    if isinstance(sc, VehicleImpact3D):
        return replace(sc, vehicle_a=half(sc.vehicle_a), vehicle_b=half(sc.vehicle_b))
    return replace(sc, vehicle=half(sc.vehicle))


@pytest.mark.parametrize("name,crush", [("wall_3d_56kph", "max_cell_crush"),
                                        ("car_to_car_offset_50kph", "dynamic_crush")])
def test_halving_the_cells_changes_delta_v_and_crush_below_one_percent(name: str,
                                                                       crush: str) -> None:
    """Flat partners: half as wide cells change each vehicle's delta-V and crush by less
    than 1 % (analysis/cell_convergence.py tabulates every built-in 3D scene; where a
    partner covers cells in part or meets a pillar band's edge the change is larger)."""
    sc = scenes.load(name)
    coarse, fine = metrics(simulate(sc)), metrics(simulate(halved(sc)))
    for a, b in zip(coarse.vehicles, fine.vehicles, strict=False):
        assert b.delta_v_resultant == pytest.approx(a.delta_v_resultant, rel=1e-2), \
            f"{a.vehicle}: delta-V {a.delta_v_resultant:.4g} vs {b.delta_v_resultant:.4g}"
        assert getattr(b, crush) == pytest.approx(getattr(a, crush), rel=1e-2), \
            f"{a.vehicle}: {crush} {getattr(a, crush):.4g} vs {getattr(b, crush):.4g}"


def test_side_pole_crushes_on_the_laws_not_on_the_stops() -> None:
    """side_pole_32kph crushes the struck side past side_depth into the cabin's stiffer
    structure, and no cell reaches its hard stop (a stopped cell's soft joint limit
    took up to 15 % of the energy, more the narrower the cells, when the stop sat at
    side_depth)."""
    sc = scenes.load("side_pole_32kph")
    r = simulate(sc)
    car = sc.vehicle
    deepest = max(float(r[f"car/{c.name}/crush"].max()) for c in car.row("left"))
    assert deepest > car.outline.side_depth, f"deepest {deepest:.3f} m: the cabin not reached"
    for c in car.row("left"):
        crush = float(r[f"car/{c.name}/crush"].max())
        assert crush < c.depth - 1e-3, f"{c.name}: {crush:.3f} m on its stop at {c.depth:.3f} m"
