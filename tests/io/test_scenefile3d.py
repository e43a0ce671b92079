"""3D scene files: [barrier], [vehicle.planar], [vehicle.planar.beam] and
[vehicle.planar.outline] round trips, units in files (deg, %, kg*m^2), the FIELDS table
of the 3D dataclasses and clear errors."""

from __future__ import annotations

import dataclasses
import json
import math
from pathlib import Path

import pytest
import tomllib

from mjcrash import scenes
from mjcrash.io import scenefile
from mjcrash.model import (
    BARRIER_TYPES,
    SCENARIO_TYPES_3D,
    BarrierImpact3D,
    BumperBeam,
    DeformableBarrier,
    OffsetBarrier,
    Pole,
    RigidWall,
    Vehicle3D,
    VehicleImpact3D,
    Wheel,
)
from mjcrash.model.outline import Outline

BASE = scenes.load("frontal_56kph").vehicle
OTHER = scenes.load("truck_into_car").vehicle_a


def v3(vehicle=BASE, **kw) -> Vehicle3D:
    return Vehicle3D(vehicle=vehicle, **kw)


OUTLINE = Outline(cell_width=0.08, front_mass=0.01, side_mass=0.012, rear_mass=0.004,
                  side_depth=0.35, rear_depth=0.6, vehicle_class="compact_suv", side_a=7e4,
                  side_b=1.2e6, rear_a=5e4, rear_b=8e5, unloading=150.0, pillar_factor=2.5,
                  pillar_width=0.15, b_pillar=2.3, fender_factor=0.7)
FULL = v3(paths=3, path_edges=(-0.92, -0.3, 0.4, 0.92), path_shares=(0.4, 0.25, 0.35),
          beam=BumperBeam(k=4e5, yield_force=2.5e4, c=50.0),
          rear_beam=BumperBeam(shear_stiffness=8e4), side_beam=BumperBeam(
              shear_stiffness=6e4, yield_force=4e4, c=20.0), body="cabin",
          yaw_inertia=2900.0, cg_to_front=2.1, crush_zone=1.2, wheelbase=2.7, track=1.5,
          braked=True, outline=OUTLINE)
SCENARIOS = [
    BarrierImpact3D(vehicle=v3(), speed=15.0),
    BarrierImpact3D(vehicle=FULL, speed=15.0, barrier=RigidWall(angle=-0.4), duration=0.1,
                    output_rate=5000.0, timestep=2e-5, title="oblique", ground_friction=0.0,
                    contact_friction=0.5),
    BarrierImpact3D(vehicle=v3(), speed=17.0, barrier=OffsetBarrier(overlap=0.25, side="right")),
    BarrierImpact3D(vehicle=v3(), speed=17.0, barrier=DeformableBarrier(
        overlap=0.45, side="right", width=1.2, depth=0.6, height=0.7, mass=30.0, segments=3,
        loading=((0.0, 0.0), (0.05, 2e5), (0.6, 3e5)), unloading_stiffness=2e7,
        unloading_exponent=2.0, loading_damping=1e3)),
    BarrierImpact3D(vehicle=v3(), speed=9.0, barrier=Pole(diameter=0.3, offset=-0.4),
                    heading=-1.3),
    VehicleImpact3D(vehicle_a=FULL, vehicle_b=v3(OTHER), speed_a=15.0, speed_b=5.0,
                    heading=2.5, offset=0.7),
    VehicleImpact3D(vehicle_a=v3(OTHER), vehicle_b=v3(), speed_a=10.0, heading=math.pi / 2,
                    offset=-0.2, longitudinal=3.5, crab_a=0.47),
    VehicleImpact3D(vehicle_a=v3(), vehicle_b=v3(OTHER), speed_a=15.0, speed_b=15.0,
                    impact_angle=0.2, overlap=0.35, overlap_side="right", crab_b=-0.1),
    VehicleImpact3D(vehicle_a=v3(), vehicle_b=v3(OTHER), speed_a=15.0, overlap_width=0.6),
]
IDS = ["wall_defaults", "wall_all_fields", "offset", "deformable", "pole", "v2v", "v2v_x",
       "v2v_overlap", "v2v_overlap_m"]


def test_fixtures_cover_every_3d_type() -> None:
    assert {s.kind for s in SCENARIOS} == set(SCENARIO_TYPES_3D)
    kinds = {s.barrier.kind for s in SCENARIOS if isinstance(s, BarrierImpact3D)}
    assert kinds == set(BARRIER_TYPES)


@pytest.mark.parametrize("scenario", SCENARIOS, ids=IDS)
def test_round_trip(scenario: object, tmp_path: Path) -> None:
    text = scenefile.dumps(scenario)  # type: ignore[arg-type]
    assert scenefile.loads(text) == scenario, "loads(dumps(s)) != s"
    d = scenefile.to_dict(scenario)  # type: ignore[arg-type]
    assert tomllib.loads(text) == d, "dumps does not write to_dict"
    assert scenefile.from_dict(json.loads(json.dumps(d))) == scenario, "JSON metadata"
    path = tmp_path / "scene.toml"
    scenefile.dump(scenario, path)  # type: ignore[arg-type]
    assert scenefile.load(path) == scenario


def test_layout_of_a_3d_file() -> None:
    text = scenefile.dumps(SCENARIOS[3])
    for header in ("[scenario]", "[barrier]", "[[vehicle]]", "[vehicle.planar]",
                   "[vehicle.planar.beam]", "[vehicle.planar.outline]", "[[vehicle.mass]]",
                   "[[vehicle.element]]"):
        assert f"\n{header}\n" in text, header
    assert text.index("[barrier]") < text.index("[[vehicle]]") < text.index("[vehicle.planar]")
    d = scenefile.to_dict(SCENARIOS[0])
    assert d["barrier"] == {"type": "rigid_wall", "angle": 0.0}
    assert d["vehicle"][0]["planar"]["paths"] == 4 and isinstance(
        d["vehicle"][0]["planar"]["paths"], int)
    assert "path_edges" not in d["vehicle"][0]["planar"], "None fields are left out"
    assert d["vehicle"][0]["planar"]["outline"]["cell_width"] == 0.1
    assert "side_a" not in d["vehicle"][0]["planar"]["outline"], "class defaults: left out"


def test_fields_table_covers_every_3d_dataclass_field() -> None:
    structural = {
        Vehicle3D: {"vehicle", "beam", "rear_beam", "side_beam", "outline", "wheel"},
        BarrierImpact3D: {"vehicle", "barrier"},
        VehicleImpact3D: {"vehicle_a", "vehicle_b"},
    }
    for cls in [Vehicle3D, BumperBeam, Outline, Wheel, *BARRIER_TYPES.values(),
                *SCENARIO_TYPES_3D.values()]:
        names = {f.name for f in dataclasses.fields(cls)}
        assert names == set(scenefile.FIELDS[cls]) | structural.get(cls, set()), cls.__name__
        for key, f in scenefile.FIELDS[cls].items():
            default = next(x.default for x in dataclasses.fields(cls) if x.name == key)
            if f.kind == "quantity" and not f.required and default is not dataclasses.MISSING:
                assert default is None or isinstance(default, float), (cls, key)


SCENE = """
[scenario]
type = "barrier_3d"
speed = "40 mph"
duration = "120 ms"
ground_friction = "80 %"
[barrier]
type = "rigid_wall"
angle = "-30 deg"
[[vehicle]]
name = "car"
width = "72 in"
[vehicle.planar]
paths = 2
path_edges = [-914.4, 100, 914.4]
path_edges_unit = "mm"
path_shares = ["60 %", "40 %"]
yaw_inertia = "2000 lb*ft^2"
crush_zone = "50 in"
[vehicle.planar.beam]
k = "2 kN/mm"
yield_force = "5 kip"
[vehicle.planar.rear_beam]
shear_stiffness = "90 kN"
[vehicle.planar.side_beam]
shear_stiffness = "20 klbf"
yield_force = "40 kN"
[vehicle.planar.outline]
cell_width = "3 in"
side_depth = "300 mm"
side_a = "60 kN/m"
side_b = 1.1e6
pillar_factor = 3
[[vehicle.mass]]
name = "body"
mass = "3.3 klb"
x = "2 m"
[[vehicle.element]]
type = "crush"
name = "rails"
front = "barrier"
rear = "body"
loading = [[0, 0], ["100 mm", "30 klb"], ["0.5 m", "60 kip"]]
unloading_stiffness = "10 klb/in"
"""


def test_units_in_3d_files() -> None:
    s = scenefile.loads(SCENE, "car.toml")
    assert isinstance(s, BarrierImpact3D)
    assert s.speed == pytest.approx(40 * 0.44704) and s.ground_friction == pytest.approx(0.8)
    assert s.barrier.angle == pytest.approx(-math.pi / 6)
    v = s.vehicle
    assert v.path_edges == pytest.approx((-0.9144, 0.1, 0.9144))
    assert v.path_shares == pytest.approx((0.6, 0.4))
    assert v.yaw_inertia == pytest.approx(2000 * 0.45359237 * 0.3048**2)
    assert v.crush_zone == pytest.approx(50 * 0.0254)
    assert v.beam.k == pytest.approx(2e6) and v.beam.yield_force == pytest.approx(
        5000 * 4.4482216152605
    )
    assert v.beam.c == 0.0, "defaults for what the file leaves out"
    assert v.rear_beam.shear_stiffness == pytest.approx(9e4) and v.rear_beam.k == 0.0
    assert v.side_beam.shear_stiffness == pytest.approx(2e4 * 4.4482216152605)
    assert v.side_beam.yield_force == pytest.approx(4e4)
    o = v.outline
    assert o.cell_width == pytest.approx(0.0762) and o.side_depth == pytest.approx(0.3)
    assert (o.side_a, o.side_b, o.pillar_factor) == (pytest.approx(6e4), 1.1e6, 3.0)
    assert o.side_stiffness().a == pytest.approx(6e4) and o.rear_a is None
    assert all(c.width <= 0.0762 + 1e-12 for c in v.cells)


def edit(old: str, new: str) -> str:
    assert old in SCENE, old
    return SCENE.replace(old, new)


@pytest.mark.parametrize(
    "text,pattern",
    [
        (
            edit('type = "rigid_wall"', 'type = "rigid wall"'),
            r"car\.toml: barrier\.type = 'rigid wall': unknown barrier type \(did you mean 'rigid_wall'",  # noqa: E501
        ),
        (
            edit('angle = "-30 deg"', 'angel = "-30 deg"'),
            r"barrier\.angel = .*unknown key for a rigid_wall barrier \(did you mean 'angle'",
        ),
        (
            edit('angle = "-30 deg"', 'angle = "-85 deg"'),
            r"car\.toml: barrier: RigidWall\.angle = -1\.48.*within \+-80 deg",
        ),
        (
            edit(
                '[barrier]\ntype = "rigid_wall"\nangle = "-30 deg"',
                '[barrier]\ntype = "offset_rigid"\noverlap = "125 %"',
            ),
            r"barrier: OffsetBarrier\.overlap = 1\.25: must be in \(0, 1\]",
        ),
        (
            edit("paths = 2", "paths = 2.5"),
            r"vehicle\[0\]\.planar\.paths = 2\.5: must be a whole number",
        ),
        (edit("paths = 2", "pathz = 2"), r"vehicle\[0\]\.planar\.pathz .*did you mean 'paths'"),
        (
            edit('yaw_inertia = "2000 lb*ft^2"', 'yaw_inertia = "2000 kg*m"'),
            r"yaw_inertia = '2000 kg\*m': must be a moment of inertia",
        ),
        (
            edit('yaw_inertia = "2000 lb*ft^2"', 'yaw_inertia = "2000 blobs"'),
            r"yaw_inertia = '2000 blobs': (not a readable quantity|must be a moment of inertia)",
        ),
        (
            edit("path_edges = [-914.4, 100, 914.4]", "path_edges = [-800, 100, 914.4]"),
            r"vehicle\[0\]: Vehicle3D\('car'\)\.path_edges = .*is wider than its load paths",
        ),
        (
            edit('yield_force = "5 kip"', 'yeld = "5 kip"'),
            r"vehicle\[0\]\.planar\.beam\.yeld .*unknown key for a bumper beam .*yield_force",
        ),
        (
            edit('yield_force = "5 kip"', 'yield_force = "5 m"'),
            r"vehicle\[0\]\.planar\.beam\.yield_force = '5 m'",
        ),
        (
            edit('shear_stiffness = "90 kN"', 'shear_stiffness = "90 kN/m"'),
            r"vehicle\[0\]\.planar\.rear_beam\.shear_stiffness = '90 kN/m'",
        ),
        (
            edit('shear_stiffness = "90 kN"', 'shear_stiffness = "90 kN"\nk = "1 MN/m"'),
            r"vehicle\[0\]\.planar\.rear_beam: BumperBeam\.shear_stiffness = 90000\.0: give k "
            r"\(per link, 1e\+06 N/m\) or shear_stiffness",
        ),
        (
            edit('side_a = "60 kN/m"', 'side_a = "60 kN"'),
            r"vehicle\[0\]\.planar\.outline\.side_a = '60 kN'",
        ),
        (
            edit("pillar_factor = 3", "pilar_factor = 3"),
            r"vehicle\[0\]\.planar\.outline\.pilar_factor .*unknown key for an outline .*pillar_factor",  # noqa: E501
        ),
        (
            edit("pillar_factor = 3", "pillar_factor = 0.5"),
            r"vehicle\[0\]\.planar\.outline: Outline\.pillar_factor = 0\.5: must be >= 1",
        ),
        (
            edit('type = "barrier_3d"', 'type = "vehicle_to_vehicle_3d"'),
            r"scenario\.speed .*unknown key for a vehicle_to_vehicle_3d scenario .*'speed_b'",
        ),
        (
            edit('type = "barrier_3d"', 'type = "rigid_barrier"'),
            r"scenario\.ground_friction .*unknown key for a rigid_barrier scenario",
        ),
    ],
)
def test_errors_name_file_path_value_and_rule(text: str, pattern: str) -> None:
    with pytest.raises(ValueError, match=pattern):
        scenefile.loads(text, "car.toml")


def test_3d_tables_in_the_wrong_scene() -> None:
    one_d = scenefile.to_dict(scenes.load("sedan_barrier_14mph"))
    bad = json.loads(json.dumps(one_d))
    bad["vehicle"][0]["planar"] = {"paths": 2}
    with pytest.raises(ValueError, match=r"vehicle\[0\]\.planar = .*only a 3D scene's vehicle"):
        scenefile.from_dict(bad, "s.toml")
    bad = json.loads(json.dumps(one_d))
    bad["barrier"] = {"type": "pole"}
    with pytest.raises(
        ValueError, match=r"barrier = .*only a barrier_3d scenario has a \[barrier\]"
    ):
        scenefile.from_dict(bad, "s.toml")
    v2v = scenefile.to_dict(SCENARIOS[5])
    v2v["barrier"] = {"type": "pole"}
    with pytest.raises(ValueError, match=r"only a barrier_3d scenario"):
        scenefile.from_dict(v2v, "s.toml")


def test_builtin_3d_scenes_read_back_from_their_files() -> None:
    names = [n for n in scenes.names() if scenes.load(n).kind in SCENARIO_TYPES_3D]
    assert {"wall_3d_56kph", "oblique_wall_50kph", "small_overlap_64kph",
            "moderate_overlap_64kph", "odb_r94_56kph", "pole_32kph", "pole_offset_32kph",
            "car_to_car_offset_50kph", "car_into_side_50kph",
            "oblique_low_overlap_56kph"} <= set(names)
    for n in names:
        sc = scenes.load(n)
        assert scenefile.loads(scenefile.dumps(sc)) == sc, n
