"""The door model: validation (field, value, rule), its plane and its contacts."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from mjcrash.io.occupant_scene import occupant_sled_from_dict, occupant_sled_to_dict
from mjcrash.model import HalfSinePulse
from mjcrash.model.occupant import hybrid_iii_50th
from mjcrash.model.occupant_door import (
    DOOR_CLEARANCE,
    Door,
    DoorContact,
    contact_positions,
    door_plane,
    hybrid_iii_door_contacts,
)
from mjcrash.model.occupant_sled import OccupantSled, driver_interior

T = (0.0, 0.01, 0.02, 0.03)
U = (0.0, 0.01, 0.03, 0.04)


def test_bad_input_names_field_value_and_rule() -> None:
    with pytest.raises(ValueError, match=r"Door.clearance = -0.02: must be >= 0"):
        Door(side="left", time=T, intrusion=U, clearance=-0.02)
    with pytest.raises(ValueError, match=r"Door.side = 'top': must be one of \('left', 'right'\)"):
        Door(side="top", time=T, intrusion=U)
    with pytest.raises(ValueError, match=r"Door.intrusion\[0\] = 0.01: must be 0"):
        Door(side="left", time=T, intrusion=(0.01, 0.02, 0.03, 0.04))
    with pytest.raises(ValueError, match=r"Door.time\[2\] = 0.01: must increase"):
        Door(side="left", time=(0.0, 0.01, 0.01, 0.03), intrusion=U)
    with pytest.raises(ValueError, match=r"Door.time\[0\] = 0.005: must be 0"):
        Door(side="left", time=(0.005, 0.01, 0.02, 0.03), intrusion=U)
    with pytest.raises(ValueError, match=r"Door.contacts\[0\].pos = .*must lie on the door's side"):
        Door(side="right", time=T, intrusion=U, contacts=hybrid_iii_door_contacts("left"))
    with pytest.raises(ValueError, match=r"DoorContact 'hip'.radius = 0.0: must be > 0"):
        DoorContact(name="hip", segment="pelvis", pos=(0.0, 0.1, 0.0), radius=0.0)
    with pytest.raises(ValueError, match="side = 'up'"):
        hybrid_iii_door_contacts("up")


def test_sled_refuses_a_contact_on_no_segment() -> None:
    bad = (DoorContact(name="hip", segment="hips", pos=(0.0, 0.1, 0.0), radius=0.05),)
    door = Door(side="left", time=T, intrusion=U, contacts=bad)
    with pytest.raises(ValueError, match=r"door.contacts\['hip'\].segment = 'hips': names no"):
        OccupantSled(interior=driver_interior(), pulse=HalfSinePulse(peak=100.0, duration=0.05),
                     door=door)


def test_contacts_reach_the_hybrid_iii_breadths_and_the_plane_is_the_clearance_out() -> None:
    occ = hybrid_iii_50th()
    for side, s in (("left", 1.0), ("right", -1.0)):
        door = Door(side=side, time=T, intrusion=U, contacts=hybrid_iii_door_contacts(side))
        pos = contact_positions(occ, door)
        outer = {c.name: s * float(pos[c.name][1]) + c.radius for c in door.contacts}
        # hip breadth 373 mm, shoulder breadth 429 mm (the occupant's y = 0 midline)
        assert outer["pelvis"] == pytest.approx(0.373 / 2, abs=1e-3)
        assert outer["shoulder"] == pytest.approx(0.429 / 2, abs=1e-3)
        assert s * door_plane(occ, door) == pytest.approx(max(outer.values()) + DOOR_CLEARANCE)
        assert door.normal == (0.0, -s, 0.0)
    assert [c.name for c in hybrid_iii_door_contacts("left", head=True)][-1] == "head"


def test_a_sled_with_a_door_round_trips_as_plain_data() -> None:
    door = Door(side="left", time=T, intrusion=U, clearance=0.08, station=-0.06,
                cells=("left24",))
    sc = OccupantSled(interior=driver_interior(), pulse=HalfSinePulse(peak=100.0, duration=0.05),
                      door=door)
    back = occupant_sled_from_dict(occupant_sled_to_dict(sc))
    assert back == sc and back.door.peak_intrusion == pytest.approx(0.04)
    assert dataclasses.replace(sc, door=None).door is None
    assert np.all(np.diff(door.time) > 0)
