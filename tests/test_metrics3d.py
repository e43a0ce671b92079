"""mjcrash.metrics.planar and .extension: the 3D metrics from a run's channels (J211
delta-V along and across, PDOF, yaw, the damaged rows' C1..C6, damage width, EES,
intrusion, separation, end pose), the table-extension warnings, and their dataclasses."""

from __future__ import annotations

import json
import math
from dataclasses import replace

import numpy as np
import pytest

from mjcrash import scenes
from mjcrash.closedform.crash3 import energy_equivalent_speed
from mjcrash.engine import simulate
from mjcrash.metrics import Metrics, VehicleMetrics, metrics
from mjcrash.metrics.extension import table_warnings
from mjcrash.metrics.planar import (
    DAMAGE_THRESHOLD,
    Metrics3D,
    SideDamage,
    VehicleMetrics3D,
    _separation,
    metrics3d,
    residual_crush,
    row_stiffness,
)
from mjcrash.model import BarrierImpact, Crush
from mjcrash.result import Result


@pytest.fixture(scope="module")
def small_overlap() -> Result:
    return simulate(scenes.load("small_overlap_64kph"))


@pytest.fixture(scope="module")
def side_impact() -> Result:
    return simulate(scenes.load("car_into_side_50kph"))


def test_metrics_dispatch_and_dataclass(small_overlap: Result) -> None:
    m = metrics(small_overlap)
    assert isinstance(m, Metrics3D) and isinstance(m, Metrics)
    (v,) = m.vehicles
    assert isinstance(v, VehicleMetrics3D) and isinstance(v, VehicleMetrics)
    with pytest.raises(AttributeError):
        v.yaw_end = 0.0  # type: ignore[misc]
    d = json.loads(json.dumps(m.to_dict()))
    assert d["vehicles"][0]["crush_profile"] == pytest.approx(list(v.crush_profile))
    assert set(d["vehicles"][0]) >= {"delta_v_x", "delta_v_y", "yaw_end", "peak_yaw_rate",
                                     "crush_profile", "separation_time", "final_heading",
                                     "peak_deceleration", "absorbed_energy", "damage", "ees",
                                     "pdof"}
    assert d["vehicles"][0]["damage"][0]["row"] == "front"
    assert d["contact_energy"] > 0 and d["tyre_energy"] > 0 and d["barrier_absorbed"] is None
    assert isinstance(d["warnings"], list)
    assert v.to_dict()["vehicle"] == "car"


def test_values_come_from_the_channels(small_overlap: Result) -> None:
    r = small_overlap
    v = metrics3d(r).vehicles[0]
    car = r.scenario.vehicle
    front = car.row("front")
    assert v.front_y == tuple(c.station for c in front) and v.front_y[0] < 0, \
        "J211 stations, from the left"
    assert v.crush_profile == tuple(float(r[f"car/{c.name}/crush"].max()) for c in front)
    assert max(v.crush_profile[:4]) > 10 * max(v.crush_profile[-4:]), \
        "the struck (left) end crushes"
    assert v.residual_crush_profile[0] == float(r["car/front0/set"][-1])
    assert v.delta_v_x == float(r["car/body/delta_v_x"][-1]) < 0, "J211: slowed, negative"
    # struck at the left front: turned to the left, J211 yaw (clockwise) negative
    assert v.yaw_end == float(r["car/body/yaw"][-1]) < 0
    assert v.peak_yaw_rate == float(
        r["car/body/yaw_rate"][np.argmax(np.abs(r["car/body/yaw_rate"]))]
    )
    assert v.final_heading == pytest.approx(-v.yaw_end), "scene heading counter-clockwise"
    assert (v.final_px, v.final_py) == (float(r["car/body/px"][-1]), float(r["car/body/py"][-1]))
    ix = np.trapezoid(r["car/contact/f_x"], r.time)
    iy = np.trapezoid(r["car/contact/f_y"], r.time)
    assert v.pdof == pytest.approx(math.atan2(-iy, -ix))
    assert -math.radians(45) < v.pdof < 0, "from the front, a little from the left"
    assert 0 < v.separation_time < r.time[-1]
    vx, vy, psi = r["car/body/v_x"], r["car/body/v_y"], r["car/body/heading"]
    w1 = np.array([vx[-1] * math.cos(psi[-1]) + vy[-1] * math.sin(psi[-1]),
                   vx[-1] * math.sin(psi[-1]) - vy[-1] * math.cos(psi[-1])])
    assert v.delta_v_resultant == pytest.approx(np.hypot(*(w1 - [vx[0], 0.0])))
    assert v.ees == pytest.approx(energy_equivalent_speed(
        sum(d.absorbed for d in v.damage) + sum(
            r[f"car/{e.name}/absorbed"][-1] for e in car.v.elements
            if e.name not in {f.name for f in car.front_elements()}) + sum(
            r[f"car/{w.name}/stop/absorbed"][-1] for w in car.wheels), car.total_mass), rel=1e-2)


def test_damage_of_a_row(small_overlap: Result) -> None:
    r = small_overlap
    car = r.scenario.vehicle
    (front,) = [d for d in metrics3d(r).vehicles[0].damage if d.row == "front"]
    assert isinstance(front, SideDamage) and len(front.profile) == 6
    residual = residual_crush(r, car, car.row("front"))
    assert front.max_residual == pytest.approx(residual.max())
    assert front.start == pytest.approx(
        car.row("front")[0].station - 0.5 * car.row("front")[0].width
    ), "the damage starts at the struck corner"
    assert front.profile[0] == pytest.approx(residual[0]) and front.profile[-1] == pytest.approx(
        DAMAGE_THRESHOLD), "C6 at the damage's edge"
    dented = [c for c, x in zip(car.row("front"), residual, strict=False) if x >= DAMAGE_THRESHOLD]
    assert front.width == pytest.approx(sum(c.width for c in dented), abs=car.row("front")[0].width)
    absorbed = sum(r[f"car/{c.name}/{e.name}/absorbed"][-1] for c in car.row("front")
                   for e in car.cell_elements(c))
    assert front.absorbed == pytest.approx(absorbed)
    assert front.ees == pytest.approx(energy_equivalent_speed(absorbed, car.total_mass))
    assert front.intrusion == pytest.approx(r["car/front/intrusion"].max())
    assert front.intrusion_time == pytest.approx(r.time[np.argmax(r["car/front/intrusion"])])


def test_struck_side_intrusion_and_pdof(side_impact: Result) -> None:
    """b (heading +90 deg) is struck in its left side by a's front: b's left row is
    damaged, intrudes (depth and rate over time) and the impulse comes from the left."""
    r = side_impact
    sc = r.scenario
    m = metrics(r)
    a, b = m.vehicles
    assert (a.vehicle, b.vehicle) == ("car", "other")
    assert m.closing_speed == pytest.approx(sc.speed_a)
    assert b.impact_speed == 0.0 and b.restitution is None
    assert a.delta_v_x < -5.0 and abs(a.delta_v_y) < 0.05, "a is slowed along its axis"
    assert abs(b.delta_v_x) < 0.05 and b.delta_v_y > 4.0, "J211: b pushed to its right"
    assert b.pdof == pytest.approx(-math.pi / 2, abs=0.02), "J211: struck from the left"
    assert a.pdof == pytest.approx(0.0, abs=0.02), "a: a frontal impulse"
    rows = {d.row for d in b.damage}
    assert rows == {"left"}, rows
    (left,) = b.damage
    depth, rate = r["other/left/intrusion"], r["other/left/intrusion_velocity"]
    k = int(np.argmax(depth))
    assert left.intrusion == depth[k] > 0.05 and left.intrusion_time == r.time[k]
    assert left.intrusion_velocity == rate.max() > 3.0, "the side comes in at m/s"
    crush = np.stack([r[f"other/{c.name}/crush"] for c in sc.vehicle_b.row("left")], axis=1)
    assert np.array_equal(depth, crush.max(axis=1))
    stiffness, crash3 = row_stiffness(sc.vehicle_b, "left")
    assert crash3 and left.max_residual == pytest.approx(
        residual_crush(r, sc.vehicle_b, sc.vehicle_b.row("left")).max() - stiffness.a / stiffness.b)


def test_separation_is_the_first_lasting_release() -> None:
    sc = scenes.load("pole_32kph")
    t = np.arange(0, 0.1, 1e-4)
    f = np.zeros_like(t)
    f[10:300] = 1.0  # main impact: 1 ms to 30 ms
    f[305:310] = 1.0  # a chatter 0.5 ms later: not yet separated
    f[700:720] = 1.0  # a secondary touch at 70 ms: does not undo the separation
    r = Result(scenario=sc, time=t, channels={"car/contact/force": f}, timestep=1e-5,
               energy_error=0.0, omega_max=1.0, meta={})
    assert _separation(r, "car") == pytest.approx(t[310])
    f2 = np.zeros_like(t)
    f2[5:] = 1.0
    r2 = Result(scenario=sc, time=t, channels={"car/contact/force": f2}, timestep=1e-5,
                energy_error=0.0, omega_max=1.0, meta={})
    assert _separation(r2, "car") is None, "still in contact at the end"
    f3 = np.zeros_like(t)
    f3[:-3] = 1.0  # released 0.3 ms before the end: counts (to the end)
    r3 = Result(scenario=sc, time=t, channels={"car/contact/force": f3}, timestep=1e-5,
                energy_error=0.0, omega_max=1.0, meta={})
    assert _separation(r3, "car") == pytest.approx(t[-3])
    r4 = Result(scenario=sc, time=t, channels={"car/contact/force": 0 * t}, timestep=1e-5,
                energy_error=0.0, omega_max=1.0, meta={})
    assert _separation(r4, "car") is None, "never in contact"


def test_table_warnings_name_the_law_and_the_excess(small_overlap: Result) -> None:
    """A law driven past its table's last point is named once (its worst cell), with how
    far, when, and the slope that extends it; a law within its table is not."""
    r = small_overlap
    car = r.scenario.vehicle
    warnings = metrics3d(r).warnings
    assert warnings == table_warnings(r)
    (stack,) = [w for w in warnings if w.startswith("car/engine_stack:")]
    law = next(e for e in car.v.elements if e.name == "engine_stack")
    assert isinstance(law, Crush)
    worst = max(r[f"car/{c.name}/engine_stack/deflection"].max() for c in car.row("front"))
    excess = worst - law.gap - law.loading[-1][0]
    assert f"crushed {1e3 * excess:.1f} mm past" in stack
    assert f"({1e3 * law.loading[-1][0]:.0f} mm, {law.loading[-1][1] / 1e3:.4g} kN)" in stack
    assert f"last slope {law.last_slope / 1e6:.4g} MN/m" in stack
    assert not any(w.split(":")[0].endswith("/structure") for w in warnings), \
        "CRASH3 lines run to 1 m"
    # a 1-D run: the same warnings from its elements' own channels
    one = simulate(BarrierImpact(vehicle=car.vehicle, speed=30.0, duration=0.12))
    assert any(w.startswith("car/front_structure:") for w in table_warnings(one))
    slow = simulate(BarrierImpact(vehicle=car.vehicle, speed=5.0, duration=0.05))
    assert table_warnings(slow) == ()


def test_a_row_within_the_threshold_is_not_damaged(small_overlap: Result) -> None:
    m = metrics3d(small_overlap).vehicles[0]
    assert {d.row for d in m.damage} == {"front"}, \
        "sides and rear: their inertia dents them less than A/B, no residual crush"
    ok = replace(small_overlap.scenario, duration=0.02)
    assert ok.duration == 0.02
