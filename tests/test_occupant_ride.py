"""The occupant riding on a vehicle run's cabin, against physics written down.

* One mass on a linear compression spring into a rigid barrier: its cabin pulse is the
  half-sine V w sin(w t) over pi / w (w = sqrt(k / m)), then zero (the spring lets go
  at 2 V rebound): the TablePulse equals it within the sampling error, and integrates
  to the delta-V 2 V.
* The occupant locked rigid on that pulse: its chest follows the cabin (every point of
  a rigid body on the sled has the sled's acceleration).
* A 3D oblique wall: the load direction is opposite the run's delta-V (J211 y right ->
  vehicle y left), the pulse integrates to |delta-V|, and a sideways load is refused.
* FMVSS 214 (the MDB into the struck car's left side): the driver gets a door driven
  by the left side's crush at the seat, meets it, and the ledger closes; the passenger
  (far side), a frontal 3D run and a 1-D run get no door and run exactly as without.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from mjcrash import scenes
from mjcrash.engine import build, run, simulate
from mjcrash.engine.occupant_reduce import ENERGY_TOLERANCE
from mjcrash.model import BarrierImpact, Mass, Spring, Vehicle
from mjcrash.model.occupant_sled import OccupantSled, driver_interior
from mjcrash.model.restraint import Retractor
from mjcrash.occupant_ride import cabin_pulse, door_from_run, occupant_in_vehicle

G0 = 9.80665
M, V, T = 1000.0, 8.0, 0.06  # kg, m/s, s: the half-sine's duration pi / w
W = math.pi / T
K = M * W * W


@pytest.fixture(scope="module")
def spring_run():
    car = Vehicle(name="car", masses=(Mass(name="cabin", mass=M, x=0.0),),
                  elements=(Spring(name="front", front="barrier", rear="cabin", k=K,
                                   one_sided="compression"),))
    return simulate(BarrierImpact(vehicle=car, speed=V, duration=0.08))


@pytest.fixture(scope="module")
def side_run():
    return simulate(scenes.load("fmvss214_side_54kph"))


@pytest.fixture(scope="module")
def oblique_run():
    return simulate(dataclasses.replace(scenes.load("oblique_wall_50kph"), duration=0.05))


def test_spring_mass_cabin_pulse_is_the_half_sine(spring_run) -> None:
    """Peak V w = 418.9 m/s^2 (42.7 g) over 60 ms; the Result samples at 10 kHz, so a
    sample's slope is V w^2 dt = 0.52 % of the peak: the bound of the sampling error."""
    r = spring_run
    ride = cabin_pulse(r)
    assert (ride.vehicle, ride.mass) == ("car", "cabin")
    assert ride.load_direction == (1.0, 0.0, 0.0) and ride.speed == pytest.approx(V)
    t = np.array(ride.pulse.time)
    a = np.array(ride.pulse.accel)
    np.testing.assert_allclose(t, r.time)
    want = np.where(t <= T, V * W * np.sin(W * np.minimum(t, T)), 0.0)
    dt = 1.0 / r.scenario.output_rate
    err = np.max(np.abs(a - want))
    assert err < V * W * W * dt, (f"cabin pulse departs from the half-sine by {err:.4g} m/s^2 "
                                  f"(> one sample's slope {V * W * W * dt:.4g})")
    assert np.max(a) == pytest.approx(V * W, rel=0.001)
    assert ride.perpendicular_ratio == 0.0 and ride.notes == ()


def test_pulse_integrates_to_the_delta_v(spring_run) -> None:
    """The trapezoid of the pulse is the cabin's delta-V: the run's own (v(end) - v(0))
    and the closed form's 2 V (elastic rebound)."""
    r = spring_run
    ride = cabin_pulse(r)
    integral = np.trapezoid(ride.pulse.accel, ride.pulse.time)
    v = r["car/cabin/v"]
    # trapezoid error (T / 12) dt^2 max|a''| = 2e-7 m/s, plus the centred velocity's
    # half-step offset against accelerations at the step's start
    assert integral == pytest.approx(v[0] - v[-1], rel=2e-3)
    assert integral == pytest.approx(2 * V, rel=2e-3)
    assert ride.delta_v[0] == pytest.approx(-integral) and ride.delta_v[1] == 0.0


def test_locked_occupant_follows_the_cabin_pulse(spring_run) -> None:
    """Locks of 4000 rad/s, zeta 0.7, belts stiff and without retractor (as the sled's
    own locked check): at the peak (30 ms) the start transient (a'(0)/w = 1.3 % of the
    peak) has decayed (e^(-zeta w t)) and a''/w^2 is 0.02 %: within 0.5 %."""
    interior = driver_interior()
    for b in interior.belts:
        interior = interior.with_belt(b.name, stiffness=1e6, retractor=Retractor())
    sled = occupant_in_vehicle(spring_run, interior=interior, duration=0.05)
    assert isinstance(sled, OccupantSled) and sled.speed == pytest.approx(V)
    ro = simulate(dataclasses.replace(sled, lock_omega=4000.0, lock_zeta=0.7))
    i = int(np.argmin(np.abs(ro.time - T / 2)))
    cabin = np.interp(ro.time, spring_run.time, spring_run["car/cabin/a"])
    assert cabin[i] == pytest.approx(-V * W, rel=2e-3)
    assert ro["sled/a"][i] == pytest.approx(cabin[i], rel=1e-6)
    chest = ro["occupant/torso/com_ax"][i]
    assert chest == pytest.approx(cabin[i], rel=0.005), (
        f"locked chest {chest / G0:.4g} g against the cabin's {cabin[i] / G0:.4g} g")
    assert ro["occupant/chest/a_r"][i] == pytest.approx(V * W, rel=0.005)
    assert np.max(ro["occupant/chest/a_r"]) == pytest.approx(np.max(sled.pulse.accel), rel=0.005)


def test_oblique_load_direction_is_opposite_the_delta_v(oblique_run) -> None:
    r = oblique_run
    ride = cabin_pulse(r)
    # the run's delta-V, J211 (y right) -> vehicle frame (y left), from the accelerations
    dv = np.array([np.trapezoid(r["car/body/a_x"], r.time),
                   -np.trapezoid(r["car/body/a_y"], r.time)])
    want = -dv / np.hypot(*dv)
    np.testing.assert_allclose(ride.load_direction[:2], want, atol=2e-3)
    assert ride.load_direction[2] == 0.0
    # the left front corner meets the wall first: the wall pushes the car back and to its
    # right, the occupant is loaded forward and to the left
    assert ride.load_direction[0] > 0.9 and ride.load_direction[1] > 0.1
    # the trapezoid of the sampled pulse against the run's delta-V (the left-rectangle sum
    # of the semi-implicit Euler steps): they differ by half a sample times the end
    # pulse (the run stops mid-crash), telescoped; the rest is rounding
    dt = float(r.time[1] - r.time[0])
    integral = np.trapezoid(ride.pulse.accel, ride.pulse.time)
    ends = 0.5 * dt * abs(ride.pulse.accel[-1] - ride.pulse.accel[0])
    assert abs(integral - np.hypot(*ride.delta_v)) <= ends + 1e-6 * np.hypot(*ride.delta_v), \
        f"pulse integral {integral:.6g} vs delta-V {np.hypot(*ride.delta_v):.6g} m/s"
    assert 0.0 <= ride.perpendicular_ratio < 0.05 and not ride.lateral
    assert any("neglected" in n for n in ride.notes)
    sled = occupant_in_vehicle(r, interior="passenger")
    assert sled.load_direction == pytest.approx(ride.load_direction)
    assert sled.speed == pytest.approx(50 / 3.6 * ride.load_direction[0], rel=1e-3)
    assert "neglected" in sled.title and sled.duration == r.scenario.duration


def test_side_load_is_refused_unless_allowed(oblique_run) -> None:
    """The same run with its x and y accelerations swapped: loaded sideways."""
    r = oblique_run
    ch = dict(r.channels)
    for a, b in (("a_x", "a_y"), ("delta_v_x", "delta_v_y"), ("v_x", "v_y")):
        ch[f"car/body/{a}"], ch[f"car/body/{b}"] = r[f"car/body/{b}"], r[f"car/body/{a}"]
    side = dataclasses.replace(r, channels=ch)
    ride = cabin_pulse(side)
    assert ride.lateral and any("intrusion" in n for n in ride.notes)
    with pytest.raises(ValueError, match="intrusion.*allow_lateral=True"):
        occupant_in_vehicle(side)
    assert occupant_in_vehicle(side, allow_lateral=True).load_direction[1] < -0.9


def test_refuses_a_sled_run_and_a_missing_vehicle(spring_run) -> None:
    with pytest.raises(ValueError, match="no such vehicle"):
        cabin_pulse(spring_run, vehicle="truck")
    sled = occupant_in_vehicle(spring_run, duration=0.01)
    fake = dataclasses.replace(spring_run, scenario=sled)
    with pytest.raises(ValueError, match="'occupant_sled' scene.*OccupantSled"):
        cabin_pulse(fake)
    with pytest.raises(ValueError, match="interior = 'rear'"):
        occupant_in_vehicle(spring_run, interior="rear")


def test_fmvss214_driver_meets_the_intruding_door(side_run) -> None:
    """The struck car's left side (the driver's near side) crushes at the seat: the
    door's history is the overlap-weighted mean of the cells over the contacts' span,
    the door follows it as run, the pelvis and shoulder load it, and the occupant's
    ledger, the door's work counted as external, closes within its tolerance."""
    r = side_run
    car = r.scenario.vehicles3d[1]
    door = door_from_run(r, side="left", vehicle="car")
    assert door is not None and door.station == pytest.approx(car.station("occupant"))
    assert door.cells and all(c.startswith("left") for c in door.cells)
    crush = np.stack([r[f"car/{c}/crush"] for c in door.cells])
    assert crush.min(axis=0).max() - 1e-9 <= door.peak_intrusion <= crush.max() + 1e-9
    assert door.peak_intrusion > 0.02
    sled = occupant_in_vehicle(r, vehicle="car", interior="driver", allow_lateral=True)
    assert sled.door == door and "left door" in sled.title
    ro = run(build(sled))
    assert ro.energy_error < ENERGY_TOLERANCE
    assert np.abs(ro["energy/balance"]).max() < ENERGY_TOLERANCE * (
        ro["energy/kinetic"][0] + np.abs(ro["energy/external"]).max())
    follow = np.abs(ro["door/displacement"] - ro["door/intrusion"]).max()
    assert follow < 2e-4, follow  # the occupant's push on the 1e6 kg door
    assert ro["door/intrusion"].max() == pytest.approx(door.peak_intrusion, rel=1e-6)
    for body in ("pelvis", "shoulder", "thorax"):
        assert ro[f"contact/door/{body}/force"].max() > 1000.0, body
    assert ro["door/force"].max() == pytest.approx(ro["contact/door/force"].max())
    assert np.abs(ro["occupant/pelvis/a_y"]).max() > 10 * G0  # pushed right by the door
    assert ro["occupant/pelvis/a_y"][np.argmax(ro["contact/door/pelvis/force"])] < 0


def test_far_side_frontal_and_1d_get_no_door_and_run_as_without(side_run, oblique_run,
                                                                spring_run) -> None:
    assert door_from_run(side_run, side="right", vehicle="car") is None  # far side
    far = occupant_in_vehicle(side_run, vehicle="car", interior="passenger",
                              allow_lateral=True)
    assert far.door is None
    assert far == occupant_in_vehicle(side_run, vehicle="car", interior="passenger",
                                      allow_lateral=True, door=False)
    a = run(build(far))
    b = run(build(occupant_in_vehicle(side_run, vehicle="car", interior="passenger",
                                      allow_lateral=True, door=False)))
    assert sorted(a.channels) == sorted(b.channels) and not any("door" in c for c in a.channels)
    for name in a.channels:
        assert np.array_equal(a[name], b[name]), name
    pole = simulate(scenes.load("side_pole_32kph"))  # its right side lags under 1 mm
    assert door_from_run(pole, side="left") is not None
    assert door_from_run(pole, side="right") is None
    assert door_from_run(pole, side="right", threshold=1e-4) is not None, \
        "a threshold below the far side's lag puts a door there"
    for run_ in (oblique_run, spring_run):  # frontal 3D, 1-D
        for seat in ("driver", "passenger"):
            sled = occupant_in_vehicle(run_, interior=seat)
            assert sled.door is None
            assert sled == occupant_in_vehicle(run_, interior=seat, door=False)


def test_door_bad_input_names_field_value_and_rule(side_run) -> None:
    with pytest.raises(ValueError, match=r"door side = 'top': must be one of \('left', 'right'\)"):
        door_from_run(side_run, side="top", vehicle="car")
    with pytest.raises(ValueError, match=r"door clearance = -0.05: must be a finite length >= 0"):
        door_from_run(side_run, side="left", vehicle="car", clearance=-0.05)
    with pytest.raises(ValueError, match=r"door clearance = -0.05"):
        occupant_in_vehicle(side_run, vehicle="car", allow_lateral=True, door_clearance=-0.05)
    with pytest.raises(ValueError, match=r"door_side = 'up': must be one of"):
        occupant_in_vehicle(side_run, vehicle="car", allow_lateral=True, door_side="up")
    with pytest.raises(ValueError, match=r"station = None: vehicle 'mdb' has no mass named "
                                         r"'occupant'"):
        door_from_run(side_run, side="left", vehicle="mdb")
    with pytest.raises(ValueError, match=r"vehicle = 'bus': the run holds no such vehicle"):
        door_from_run(side_run, side="left", vehicle="bus")
    with pytest.raises(ValueError, match=r"door = 'yes': must be True, False or a Door"):
        occupant_in_vehicle(side_run, vehicle="car", door="yes")
