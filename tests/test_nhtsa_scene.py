"""mjcrash.nhtsa_scene: NHTSA test-header fields to 3D scenes, held to the statements of
its docstring (which side an impact angle strikes, where an offset or an impact point
puts the impactor, the crab's direction)."""

from __future__ import annotations

import math

import pytest
from shared_data import NHTSA_10146  # noqa: E402

from mjcrash import scenes
from mjcrash.io import read_nhtsa
from mjcrash.io.nhtsa_scene import header_of, scene_from_nhtsa, scene_from_test, wrap_deg
from mjcrash.model import BarrierImpact3D, Pole, RigidWall, VehicleImpact3D, geometry2d
from mjcrash.model.layout import layout

CAR = scenes.load("wall_3d_56kph").vehicle
MDB = scenes.load("fmvss214_side_54kph").vehicle_a


def test_wrap() -> None:
    assert [wrap_deg(a) for a in (0, 90, 180, 270, 285, 360, -190)] == \
        [0.0, 90.0, 180.0, -90.0, -75.0, 0.0, 170.0]


def test_frontal_barrier_and_oblique_wall() -> None:
    sc = scene_from_nhtsa({"TSTCFN": "VTB", "IMPANG": "0", "VEHSPD": "56.3", "BARSHP": "LCB"}, CAR)
    assert isinstance(sc, BarrierImpact3D) and sc.heading == 0.0
    assert sc.speed == pytest.approx(56.3 / 3.6) and sc.barrier == RigidWall()
    oblique = scene_from_nhtsa({"TSTCFN": "VTB", "IMPANG": 0, "VEHSPD": 90, "BARSHP": "FLB",
                                "BARANG": 30}, CAR)
    # a face turned clockwise meets the right front corner first
    assert oblique.barrier.angle == pytest.approx(-math.radians(30))
    with pytest.raises(ValueError, match=r"VEHSPD = None: a VTB test needs"):
        scene_from_nhtsa({"TSTCFN": "VTB"}, CAR)
    with pytest.raises(ValueError, match=r"BARSHP = 'XYZ'"):
        scene_from_nhtsa({"TSTCFN": "VTB", "VEHSPD": 30, "BARSHP": "XYZ"}, CAR)
    with pytest.raises(ValueError, match=r"IMPANG = 'abc': must be a number"):
        scene_from_nhtsa({"TSTCFN": "VTB", "VEHSPD": 30, "IMPANG": "abc"}, CAR)


def test_side_pole_strikes_the_left_side_at_the_impact_point() -> None:
    """IMPANG 285: the car moves 75 deg to its axis, to its left; the pole's line of
    travel crosses the left side at IMPPNT behind the front."""
    sc = scene_from_nhtsa({"TSTCFN": "VTB", "IMPANG": 285, "IMPPNT": 2300, "VEHSPD": 32,
                           "BARSHP": "POL", "BARDIA": 254}, CAR)
    assert sc.heading == pytest.approx(math.radians(-75.0))
    assert isinstance(sc.barrier, Pole) and sc.barrier.diameter == pytest.approx(0.254)
    # the direction of travel in the car's frame: 75 deg counter-clockwise (its left)
    travel = (math.cos(-sc.heading), math.sin(-sc.heading))
    assert travel[1] > 0.9 and travel[0] > 0.2
    # the point of the left side 2.3 m behind the front lies on the pole's line of travel
    point = (CAR.cg_front - 2.3, 0.5 * CAR.v.width)
    c, s = math.cos(sc.heading), math.sin(sc.heading)
    across = s * point[0] + c * point[1]
    assert across == pytest.approx(sc.barrier.offset)
    builtin = scenes.load("side_pole_32kph")
    assert builtin.heading == pytest.approx(sc.heading)
    assert builtin.barrier.offset == pytest.approx(sc.barrier.offset, abs=1e-4)
    lay = layout(sc)
    poly = geometry2d.rotate(CAR.outline_polygon(), sc.heading, lay.vehicles[0].x, 0.0)
    _, _, (cx, cy), _, (r, _h) = lay.shapes[0]
    assert geometry2d.point_distance(poly, (cx, cy)) == pytest.approx(r, abs=1e-9)


def test_side_impact_by_a_crabbed_moving_barrier() -> None:
    """IMPANG 270 (the left side), the MDB crabbed 27 deg toward the car's front, its
    centreline through the impact point: the built-in FMVSS 214 scene."""
    station = 0.94 - (0.5 * CAR.v.length - CAR.cg_front)  # m ahead of the CG
    impppnt = 1e3 * (CAR.cg_front - station)
    sc = scene_from_nhtsa({"TSTCFN": "ITV", "IMPANG": 270, "IMPPNT": impppnt, "VEHSPD": 0,
                           "OTHER_VEHSPD": 54, "CRBANG": 27}, CAR, other=MDB, duration=0.15)
    assert isinstance(sc, VehicleImpact3D) and sc.vehicle_a is MDB and sc.vehicle_b is CAR
    assert sc.b_heading == pytest.approx(math.pi / 2), "the car's left side faces the MDB"
    left = (math.cos(sc.b_heading + math.pi / 2), math.sin(sc.b_heading + math.pi / 2))
    assert left == pytest.approx((-1.0, 0.0), abs=1e-12)
    front = (math.cos(sc.b_heading), math.sin(sc.b_heading))
    assert sc.velocity_a[0] * front[0] + sc.velocity_a[1] * front[1] > 0, "crab toward the front"
    assert math.degrees(sc.crab_a) == pytest.approx(27.0)
    x, y = sc.b_position()
    assert y + station * front[1] == pytest.approx(0.0), "a's centreline through the point"
    builtin = scenes.load("fmvss214_side_54kph")
    assert (builtin.b_heading, builtin.crab_a, builtin.offset) == pytest.approx(
        (sc.b_heading, sc.crab_a, sc.b_offset), abs=1e-3)


def test_frontal_car_to_car_offset_to_the_right() -> None:
    """IMPANG 0 between two cars: head-on; a positive OFFSET puts the striker's
    centreline to the test vehicle's right."""
    sc = scene_from_nhtsa({"TSTCFN": "VTV", "IMPANG": 0, "OFFSET": 500, "VEHSPD": 50,
                           "OTHER_VEHSPD": 50}, CAR, other=MDB)
    assert sc.b_heading == pytest.approx(math.pi)
    x, y = sc.b_position()
    right = (math.sin(sc.b_heading), -math.cos(sc.b_heading))  # b's J211 +y in a's frame
    # from b's centre, a's centreline (y = 0) lies 0.5 m along b's right
    assert (0.0 - y) * right[1] == pytest.approx(0.5)
    rear = scene_from_nhtsa({"TSTCFN": "VTV", "IMPANG": 180, "VEHSPD": 0, "OTHER_VEHSPD": 50},
                            CAR, other=MDB)
    assert rear.b_heading == pytest.approx(0.0) and rear.b_position()[0] > 0, (
        "b ahead, its rear to a"
    )
    with pytest.raises(ValueError, match="needs the striking vehicle"):
        scene_from_nhtsa({"TSTCFN": "VTV", "OTHER_VEHSPD": 50}, CAR)
    with pytest.raises(ValueError, match="TSTCFN = 'XXX'"):
        scene_from_nhtsa({"TSTCFN": "XXX"}, CAR)


@pytest.mark.skipif(not NHTSA_10146.is_dir(), reason="NHTSA test 10146 not available")
def test_a_real_ncap_header_becomes_its_scene() -> None:
    """NHTSA 10146 (NCAP: a Camry into the load-cell barrier, square, 57.09 km/h): its
    EV5 header read by read_nhtsa maps to a full-width rigid wall at the test's speed."""
    test = read_nhtsa(NHTSA_10146)
    header = header_of(test)
    assert header["TSTCFN"] == "VTB" and header["BARSHP"] == "LCB"
    assert header["VEHSPD"] == "57.09" and "OTHER_VEHSPD" not in header
    sc = scene_from_test(test, CAR)
    assert isinstance(sc, BarrierImpact3D) and isinstance(sc.barrier, RigidWall)
    assert sc.speed == pytest.approx(57.09 / 3.6) and sc.heading == 0.0
    assert sc.barrier.angle == 0.0
    assert sc.title.startswith("NHTSA 10146: NCAP - 2018 TOYOTA CAMRY")
    with pytest.raises(ValueError, match=r"test_vehicle = 2: test 10146 has vehicles \[1\]"):
        header_of(test, test_vehicle=2)


def test_a_two_vehicle_header_takes_the_striker_from_the_other_record() -> None:
    """ITV: the test vehicle's record gives VEHSPD, the other's its speed (OTHER_VEHSPD)
    and crab (CRBANG): the FMVSS 214 geometry, as the header-dictionary test builds it."""
    from mjcrash.io.testdata import TestData, TestObject

    test = TestData(test_number="214", title="side", attributes={
        "TEST.TSTCFN": "ITV", "TEST.IMPANG": "270", "TEST.IMPPNT": "2000"},
        objects=(TestObject(number=1, name="car", attributes={"VEHSPD": "0"}),
                 TestObject(number=2, name="mdb", attributes={"VEHSPD": "54", "CRBANG": "27"})))
    assert header_of(test) == {"TSTCFN": "ITV", "IMPANG": "270", "IMPPNT": "2000",
                               "VEHSPD": "0", "OTHER_VEHSPD": "54", "CRBANG": "27"}
    sc = scene_from_test(test, CAR, other=MDB)
    same = scene_from_nhtsa({"TSTCFN": "ITV", "IMPANG": 270, "IMPPNT": 2000, "VEHSPD": 0,
                             "OTHER_VEHSPD": 54, "CRBANG": 27}, CAR, other=MDB)
    assert isinstance(sc, VehicleImpact3D)
    assert (sc.b_heading, sc.crab_a, sc.b_offset, sc.speed_a) == pytest.approx(
        (same.b_heading, same.crab_a, same.b_offset, same.speed_a))
