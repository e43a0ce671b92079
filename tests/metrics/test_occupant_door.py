"""Door loads of an occupant run: the peaks of its door channels; None without a door."""

from __future__ import annotations

import math

import numpy as np
import pytest

from mjcrash.engine.occupant_reduce import run_occupant_sled
from mjcrash.metrics.occupant_door import door_loads
from mjcrash.model import TablePulse
from mjcrash.model.occupant import Occupant, Segment, Site
from mjcrash.model.occupant_door import Door, DoorContact
from mjcrash.model.occupant_sled import OccupantSled
from mjcrash.model.restraint import ForceDeflection, Interior

M, K, V = 20.0, 2.0e5, 5.0


def _run(door: bool):
    seg = Segment(name="pelvis", parent=None, mass=M, inertia=(0.3, 0.3, 0.3),
                  com=(0.0, 0.0, 0.0), sites=(Site(name="pelvis_cg", pos=(0.0, 0.0, 0.0)),))
    occ = Occupant(name="body", segments=(seg,), root_dofs=("y",),
                   instruments=(("pelvis", "pelvis_cg"),))
    t = np.arange(0.0, 0.0605, 1e-4)
    u = np.where(t < 0.004, 0.5 * V / 0.004 * t ** 2, 0.01 + V * (t - 0.004))
    law = ForceDeflection(loading=((0.0, 0.0), (1.0, K)), unloading_stiffness=K)
    d = Door(side="left", time=tuple(t), intrusion=tuple(u), clearance=0.02, law=law,
             contacts=(DoorContact(name="pelvis", segment="pelvis", pos=(0.0, 0.1, 0.0),
                                   radius=0.05),))
    return run_occupant_sled(OccupantSled(
        occupant=occ, interior=Interior(), pulse=TablePulse(time=(0.0, 1.0), accel=(0.0, 0.0)),
        door=d if door else None, lock_omega=None if door else 50.0, duration=0.05))


def test_door_loads_are_the_peaks_of_the_door_channels() -> None:
    r = _run(True)
    d = door_loads(r)
    assert d is not None and d.side == "left" and list(d.forces) == ["pelvis"]
    # CFC 600 on a 10 kN, 31 ms half-sine: within 1 %
    assert d.forces["pelvis"] == pytest.approx(V * math.sqrt(K * M), rel=0.01)
    assert d.total == pytest.approx(d.forces["pelvis"])
    t_peak = r.time[np.argmax(r["contact/door/pelvis/force"])]
    assert d.force_times["pelvis"] == pytest.approx(t_peak, abs=1e-3)
    assert d.intrusion == pytest.approx(r["door/displacement"].max())
    assert d.intrusion_velocity == pytest.approx(V, rel=1e-3)
    # the door pushes the body toward its right: a negative y acceleration, F / m
    assert d.pelvis_lateral == pytest.approx(-d.forces["pelvis"] / M, rel=0.02)
    assert d.thorax_lateral is None and set(d.to_dict()) >= {"forces", "pelvis_lateral"}


def test_no_door_no_loads() -> None:
    assert door_loads(_run(False)) is None
