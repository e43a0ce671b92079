"""The door in the occupant engine: closed form, prescribed motion, field, ledger."""

from __future__ import annotations

import math

import numpy as np
import pytest

from mjcrash.engine.occupant_build import build_occupant_sled
from mjcrash.engine.occupant_door import drive_pulse
from mjcrash.engine.occupant_reduce import run_occupant_sled
from mjcrash.model import HalfSinePulse, TablePulse
from mjcrash.model.occupant import Occupant, Segment, Site
from mjcrash.model.occupant_door import Door, DoorContact
from mjcrash.model.occupant_sled import OccupantSled
from mjcrash.model.restraint import ForceDeflection, Interior

M, K, V = 20.0, 2.0e5, 5.0  # kg, N/m, m/s
RAMP = 0.004  # s, the door's constant acceleration up to V
ZERO = TablePulse(time=(0.0, 1.0), accel=(0.0, 0.0))


def one_body(dofs: tuple[str, ...] = ("y",)) -> Occupant:
    seg = Segment(name="pelvis", parent=None, mass=M, inertia=(0.3, 0.3, 0.3),
                  com=(0.0, 0.0, 0.0), sites=(Site(name="pelvis_cg", pos=(0.0, 0.0, 0.0)),))
    return Occupant(name="body", segments=(seg,), root_dofs=dofs,
                    instruments=(("pelvis", "pelvis_cg"),))


def ramp_door(clearance: float, law: ForceDeflection, *, speed: float = V,
              dt: float = 1e-4, end: float = 0.06) -> Door:
    """A door accelerated to ``speed`` over RAMP, then at constant speed."""
    t = np.arange(0.0, end + 0.5 * dt, dt)
    a = speed / RAMP
    u = np.where(t < RAMP, 0.5 * a * t ** 2, 0.5 * speed * RAMP + speed * (t - RAMP))
    return Door(side="left", time=tuple(t), intrusion=tuple(u), clearance=clearance, law=law,
                contacts=(DoorContact(name="pelvis", segment="pelvis", pos=(0.0, 0.1, 0.0),
                                      radius=0.05),))


def linear(k: float, c: float = 0.0) -> ForceDeflection:
    return ForceDeflection(loading=((0.0, 0.0), (1.0, k)), unloading_stiffness=k, damping=c)


def sled(door: Door, **kw) -> OccupantSled:
    kw.setdefault("pulse", ZERO)
    return OccupantSled(occupant=kw.pop("occupant", one_body()), interior=Interior(),
                        door=door, duration=kw.pop("duration", 0.05), **kw)


def test_door_at_constant_speed_into_a_spring_mass() -> None:
    """Door at V meets a free mass m through a linear elastic contact F = k x: the
    relative motion is an oscillator from xdot(0) = V, so F_max = V sqrt(k m).
    Tolerance: the output sampling (omega h / 2)^2 / 2, the timestep's (omega h)^2 and
    the door's finite mass m / M, all below 1e-4 here; 1e-3 kept. (The damped solution
    is not checked: a contact's loading damping acts only while its length is at its
    largest so far, and on a site transmission the state's largest length is the
    plugin's first-order estimate, which the next step's length matches only to
    rounding, so the damping acts on about half of the loading steps.)"""
    w = math.sqrt(K / M)
    r = run_occupant_sled(sled(ramp_door(0.02, linear(K))))
    assert r.timestep * w < 0.02
    f = r["contact/door/pelvis/force"]
    assert f.max() == pytest.approx(V * math.sqrt(K * M), rel=1e-3)
    # the mass leaves at twice the door's speed (elastic, door of infinite mass)
    vy = np.gradient(r["occupant/pelvis/py"], r.time)
    assert -vy[-1] == pytest.approx(2 * V, rel=2e-3)
    assert r.energy_error < 1e-4
    # the door's work is what the mass took: 1/2 m (2 V)^2
    assert r["energy/door"][-1] == pytest.approx(0.5 * M * (2 * V) ** 2, rel=2e-3)


def test_door_follows_its_history_at_every_step() -> None:
    """Out of reach (clearance 1 m) the door's travel is the history, linearly
    interpolated, to rounding, whatever the sled's pulse (its field is cancelled on the
    door) and with a lock on the occupant (the door is not locked)."""
    t = np.linspace(0.0, 0.05, 51)
    u = 0.25 * (1.0 - np.cos(np.pi * t / 0.05)) / 2 + 0.01 * np.sin(400 * t)
    u[0] = 0.0
    door = Door(side="left", time=tuple(t), intrusion=tuple(u), clearance=1.0, law=linear(K))
    door = Door(side="left", time=door.time, intrusion=door.intrusion, clearance=1.0,
                law=linear(K), contacts=ramp_door(1.0, linear(K)).contacts)
    pulse = HalfSinePulse(peak=300.0, duration=0.04)
    for kw in ({}, {"pulse": pulse, "load_direction": (0.3, 0.954, 0.0)},
               {"pulse": pulse, "lock_omega": 300.0, "load_direction": (0.0, 1.0, 0.0)}):
        r = run_occupant_sled(sled(door, duration=0.06, **kw))
        expected = np.interp(r.time, t, u)
        assert np.abs(r["door/displacement"] - expected).max() < 1e-9
        assert np.allclose(r["door/intrusion"], expected)
        assert r["door/force"].max() == 0.0 and r.energy_error < 1e-3


def test_the_occupant_pushes_the_door_off_its_history_by_m_f_over_m() -> None:
    r = run_occupant_sled(sled(ramp_door(0.02, linear(K))))
    error = np.abs(r["door/displacement"] - r["door/intrusion"]).max()
    impulse = np.sum(r["door/force"]) / r.scenario.output_rate  # N s
    bound = impulse / r.scenario.door.mass * r.scenario.duration
    assert 0.0 < error < bound


def test_drive_pulse_is_the_second_difference_at_the_steps() -> None:
    door = ramp_door(0.02, linear(K))
    p = drive_pulse(door, 1e-5, 1000)
    assert len(p.time) == 1001 and p.time[0] == 0.0
    # from rest to the history's first slope in one step: u(h) / h^2
    assert p.accel[0] == pytest.approx(door.intrusion[1] / door.time[1] / 1e-5, rel=1e-9)
    # integrating it as MuJoCo does (semi-implicit Euler) lands on the history
    v = np.cumsum(np.asarray(p.accel) * 1e-5)
    x = np.concatenate([[0.0], np.cumsum(v * 1e-5)])[:-1]
    assert np.allclose(x, np.interp(p.time, door.time, door.intrusion), atol=1e-12)


def test_no_door_builds_the_model_as_before() -> None:
    door = ramp_door(0.02, linear(K))
    with_door = build_occupant_sled(sled(door, lock_omega=50.0))
    without = build_occupant_sled(OccupantSled(occupant=one_body(), interior=Interior(),
                                               pulse=ZERO, duration=0.05, lock_omega=50.0))
    assert len(with_door.locks) == len(without.locks) == 1  # the door is not locked
    assert with_door.locks[0].coef[with_door.door_dof] == 0.0
    assert with_door.door_dof == 1 and without.door_dof == -1
    assert with_door.model.nv == without.model.nv + 1
    assert [s.name for s in with_door.laws][:len(without.laws)] == \
        [s.name for s in without.laws]
