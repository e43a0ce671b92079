"""Metrics on runs with known answers."""

from __future__ import annotations

import math

import pytest

from mjcrash import scenes
from mjcrash.engine import simulate
from mjcrash.metrics import metrics
from mjcrash.model import BarrierImpact, Crush, Mass, Vehicle


def test_crush_barrier_metrics_closed_form() -> None:
    m, v, k, ku = 1500.0, 15.0, 1.2e6, 9.0e6
    car = Vehicle(name="car", masses=(Mass(name="body", mass=m),),
                  elements=(Crush(name="front", front="barrier", rear="body",
                                  loading=((0, 0), (1, k)), unloading_stiffness=ku),))
    r = simulate(BarrierImpact(vehicle=car, speed=v, duration=0.2))
    vm = metrics(r).vehicles[0]
    w, wu = math.sqrt(k / m), math.sqrt(ku / m)
    dt = r.time[1] - r.time[0]
    assert vm.dynamic_crush == pytest.approx(v / w, rel=5e-3), "C = V / omega"
    assert abs(vm.dynamic_crush_time - math.pi / (2 * w)) <= dt, "t_m = pi / (2 omega)"
    assert vm.peak_deceleration == pytest.approx(v * w, rel=5e-3), "A = V omega"
    # a 4.5 Hz pulse passes CFC 60 (corner 100 Hz) unchanged to well under 1 %
    assert vm.peak_deceleration_cfc60 == pytest.approx(vm.peak_deceleration, rel=5e-3), \
        "CFC 60 peak of a smooth pulse"
    # the pulse has a kink at its peak (the stiffer unloading starts there), which the
    # 100 Hz filter rounds off, moving the peak by a fraction of its 1.6 ms rise time
    assert abs(vm.peak_deceleration_cfc60_time - vm.peak_deceleration_time) <= 1e-3
    e = math.sqrt(k / ku)
    assert vm.restitution == pytest.approx(e, rel=5e-3), "e = sqrt(k / k_u)"
    assert vm.rebound_velocity == pytest.approx(e * v, rel=5e-3)
    assert vm.delta_v == pytest.approx(v * (1 + e), rel=5e-3), "delta-V = V (1 + e)"
    assert vm.esw == pytest.approx(v**2 / (2 * v / w), rel=5e-3), "ESW = V^2 / (2 C)"
    t_sep = math.pi / (2 * w) + math.pi / (2 * wu)
    assert vm.separation_time == pytest.approx(t_sep, abs=dt), "separation after unloading"
    assert vm.absorbed_energy["front"] == pytest.approx(0.5 * m * v**2 * (1 - e**2), rel=5e-3)


def test_vehicle_to_vehicle_metrics() -> None:
    r = simulate(scenes.load("truck_into_car"))
    mt = metrics(r)
    assert mt.closing_speed == pytest.approx(58 * 0.44704)
    # the scene's unloading was set for e = 0.17 (e^2 = k / k_u of each front)
    assert mt.relative_restitution == pytest.approx(0.17, rel=2e-2)
    truck, car = mt.vehicles
    # momentum: m_t dV_t = m_c dV_c, up to what the two light front interfaces (0.5 %
    # of the car's mass each) carry at the end
    assert truck.delta_v * 4920 == pytest.approx(car.delta_v * 3000, rel=5e-3)
    assert car.restitution is None, "no restitution for a vehicle struck at rest"


def test_sled_metrics_tesw_closed_form() -> None:
    """Spring-mass occupant, no slack, TESW a = E + j t: relative motion
    x'' + w^2 x = E + j t from rest gives x = E/w^2 (1 - cos wt) + j/w^2 (t - sin(wt)/w),
    occupant deceleration w^2 x; the maximum in [0, T] found on a fine grid."""
    import numpy as np

    sc = scenes.load("tesw_sled_rear")
    r = simulate(sc)
    mt = metrics(r)
    occ = sc.occupant
    w = math.sqrt(occ.elements[0].k / occ.masses[0].mass)
    e, j = sc.pulse.e, sc.pulse.j
    t = np.linspace(0, sc.pulse.duration, 200001)
    a = e * (1 - np.cos(w * t)) + j * (t - np.sin(w * t) / w)
    i = int(np.argmax(a))
    assert mt.occupant_peak_deceleration == pytest.approx(a[i], rel=5e-3)
    assert abs(mt.occupant_peak_time - t[i]) <= 1e-4
    # the book's Table 4.4: 33.7 g at 75 ms
    assert mt.occupant_peak_deceleration / 9.80665 == pytest.approx(33.7, abs=0.05)


def test_olc_of_a_constant_deceleration_pulse() -> None:
    """A vehicle stopping at a constant A: the virtual occupant flies 65 mm free (t1 =
    sqrt(0.13 / A)), then needs D - A = (A t1)^2 / (2 * 0.235) to stop relative to the
    vehicle within 235 mm, so OLC = A (1 + 0.13 / 0.47) while the vehicle still brakes."""
    m, v, a = 1200.0, 27.0, 20 * 9.80665
    force = m * a
    table = ((0.0, 0.0), (1e-4, force), (3.0, force))  # a flat crush force after 0.1 mm
    car = Vehicle(name="car", masses=(Mass(name="body", mass=m),),
                  elements=(Crush(name="front", front="barrier", rear="body", loading=table,
                                  unloading_stiffness=1e10),))
    r = simulate(BarrierImpact(vehicle=car, speed=v, duration=0.16, timestep=1e-5))
    vm = metrics(r).vehicles[0]
    t1 = math.sqrt(0.13 / a)
    assert t1 * (1 + a / (a * 0.13 / 0.47)) < v / a, "the vehicle still brakes at t2"
    assert vm.olc == pytest.approx(a * (1 + 0.13 / 0.47), rel=5e-3), "OLC = 1.277 A"


def test_metrics_many_equal_the_metrics_of_each_result() -> None:
    # the reference: metrics() of each Result alone; metrics_many filters the CFC 60
    # decelerations of the 1-D Results together (12 or more of one length)
    from dataclasses import replace

    import numpy as np

    from mjcrash.metrics import metrics_many

    base = scenes.load("frontal_56kph")
    results = [simulate(replace(base, speed=base.speed * (0.8 + 0.03 * i))) for i in range(12)]
    results += [simulate(scenes.load("truck_into_car")), simulate(scenes.load("tesw_sled_front"))]
    many = metrics_many(results)
    assert len(many) == len(results)
    for k, (r, m) in enumerate(zip(results, many, strict=True)):
        one = metrics(r).to_dict()
        got = m.to_dict()
        assert one.keys() == got.keys()
        for key in one:
            assert one[key] == got[key], f"result {k} ({r.scenario.kind}): {key}"
    assert many[0].vehicles[0].peak_deceleration_cfc60 is not None
    assert np.isfinite(many[0].vehicles[0].peak_deceleration_cfc60)
