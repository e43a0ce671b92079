"""mjcrash.model.planar, mjcrash.model.outline, mjcrash.layout3d: the 3D dataclasses' rules (each
names the field, the value and the rule), the outline's cells, the derived layout of a
vehicle and the initial geometry of a scenario."""

from __future__ import annotations

import math
import warnings
from dataclasses import replace

import numpy as np
import pytest

from mjcrash import laws
from mjcrash.closedform.crash3 import class_stiffness
from mjcrash.model import (
    BarrierImpact3D,
    Belt,
    BumperBeam,
    Crush,
    DeformableBarrier,
    Kelvin,
    Mass,
    OffsetBarrier,
    Pole,
    PoleMissWarning,
    RigidWall,
    Spring,
    StandardSolid,
    Vehicle,
    Vehicle3D,
    VehicleImpact3D,
    geometry2d,
    scaled_element,
    yaw_inertia_of_box,
)
from mjcrash.model.layout import layout
from mjcrash.model.outline import CellCrush, Outline, cell_law, crash3_residual

LOAD = ((0.0, 0.0), (0.1, 1e5), (0.4, 2e5))


def car(name: str = "car", width: float = 1.8, **kw) -> Vehicle3D:
    v = Vehicle(name=name, masses=(Mass(name="body", mass=1500.0, x=2.2),
                                   Mass(name="engine", mass=200.0, x=0.8)),
                elements=(Crush(name="rails", front="barrier", rear="body", loading=LOAD,
                                unloading_stiffness=5e6),
                          Kelvin(name="mounts", front="engine", rear="body", k=1e6, c=5e3)),
                length=4.6, width=width)
    return Vehicle3D(vehicle=v, **kw)


def pair(**kw) -> VehicleImpact3D:
    return VehicleImpact3D(vehicle_a=car(), vehicle_b=car("b", width=1.7), **kw)


@pytest.mark.parametrize(
    "make,pattern",
    [
        (lambda: OffsetBarrier(overlap=0.0), r"OffsetBarrier\.overlap = 0\.0: must be in \(0, 1\]"),
        (lambda: OffsetBarrier(overlap=1.2), r"OffsetBarrier\.overlap = 1\.2: must be in \(0, 1\]"),
        (lambda: DeformableBarrier(overlap=1.5), r"DeformableBarrier\.overlap = 1\.5"),
        (lambda: OffsetBarrier(side="middle"), r"side = 'middle': must be 'left' or 'right'"),
        (lambda: RigidWall(angle=math.radians(85)), r"RigidWall\.angle = 1\.48.*within \+-80 deg"),
        (lambda: Pole(diameter=0.0), r"Pole\.diameter = 0\.0: must be > 0"),
        (lambda: DeformableBarrier(segments=0), r"segments = 0: must be between 1 and 40"),
        (lambda: DeformableBarrier(segments=2.5), r"segments = 2\.5: must be a whole number"),
        (
            lambda: DeformableBarrier(unloading_stiffness=1e6),
            r"DeformableBarrier: face law: .*unloading_stiffness = 1000000\.0: must be >=",
        ),
        (lambda: BumperBeam(k=-1.0), r"BumperBeam\.k = -1\.0: must be >= 0"),
        (lambda: BumperBeam(yield_force=0.0), r"BumperBeam\.yield_force = 0\.0: must be > 0"),
        (lambda: BumperBeam(shear_stiffness=-1.0), r"BumperBeam\.shear_stiffness = -1\.0: must be "
                                                   r">= 0"),
        (lambda: BumperBeam(k=1e6, shear_stiffness=9e4),
         r"BumperBeam\.shear_stiffness = 90000\.0: give k \(per link, 1e\+06 N/m\) or "
         r"shear_stiffness \(per unit slope, N\), not both"),
        (lambda: Outline(cell_width=0.0), r"Outline\.cell_width = 0\.0: must be > 0"),
        (lambda: Outline(front_mass=0.3), r"Outline\.front_mass = 0\.3: must be < 0\.2"),
        (lambda: Outline(vehicle_class="tank"), r"Outline\.vehicle_class = 'tank': must be one of"),
        (lambda: Outline(side_b=0.0), r"Outline\.side_b = 0\.0: must be > 0"),
        (lambda: Outline(rear_a=-1.0), r"Outline\.rear_a = -1\.0: must be >= 0"),
        (lambda: Outline(unloading=5.0), r"Outline\.unloading = 5\.0: must be >= 10"),
        (lambda: Outline(pillar_factor=0.5), r"Outline\.pillar_factor = 0\.5: must be >= 1"),
        (lambda: car(outline=Outline(side_depth=1.0)), r"side_depth = 1\.0: two sides' travel"),
        (lambda: Outline(cabin_factor=0.5), r"Outline\.cabin_factor = 0\.5: must be >= 1"),
        (lambda: Outline(side_travel=0.4),
         r"Outline\.side_travel = 0\.4: must be more than side_depth = 0\.5 m"),
        (lambda: car(outline=Outline(side_travel=0.95)),
         r"side_travel = 0\.95: two sides' travel must be less than the width"),
        (
            lambda: car(outline=Outline(rear_depth=3.65)),
            r"outline: Outline\.rear_depth = 3\.65: the crush zones",
        ),
        (lambda: Outline(fender_factor=0.0), r"Outline\.fender_factor = 0\.0: must be > 0"),
        (
            lambda: Vehicle3D(
                vehicle=replace(
                    car().vehicle,
                    masses=(
                        Mass(name="body", mass=900.0, x=2.2),
                        Mass(name="engine", mass=800.0, x=0.8),
                    ),
                ),
                outline=Outline(front_mass=0.19, side_mass=0.19, rear_mass=0.19),
            ),
            r"Vehicle3D\('car'\)\.outline = .*the cells .* would take all of the body mass",
        ),
        (lambda: car(paths=0), r"Vehicle3D\('car'\)\.paths = 0: must be between 1 and 32"),
        (
            lambda: car(path_edges=(-0.8, 0.0, 0.9)),
            r"path_edges = \(-0\.8, 0\.0, 0\.9\): needs paths \+ 1 = 5 lateral boundaries",
        ),
        (
            lambda: car(paths=2, path_edges=(-0.8, 0.0, 0.9)),
            r"is wider than its load paths \(from -0\.8 to 0\.9 m\)",
        ),
        (lambda: car(paths=2, path_edges=(-1.0, 0.0, 1.0)), r"stick out of the vehicle"),
        (
            lambda: car(paths=2, path_shares=(0.5, 0.6)),
            r"path_shares = \(0\.5, 0\.6\): must add up to 1",
        ),
        (lambda: car(body="cabin"), r"body = 'cabin': names no mass of the vehicle"),
        (lambda: car(yaw_inertia=-5.0), r"yaw_inertia = -5\.0: must be > 0"),
        (lambda: car(crush_zone=5.0), r"crush_zone = 5\.0: must be shorter than the vehicle"),
        (lambda: car(cg_to_front=0.2), r"cg_to_front = 0\.2: the centre of mass must lie between"),
        (lambda: car(track=2.0), r"track = 2\.0: must not exceed the width"),
        (lambda: car(braked="yes"), r"braked = 'yes': must be true or false"),
        (lambda: Vehicle3D(vehicle=None), r"Vehicle3D\.vehicle = None: must be a Vehicle"),
        (
            lambda: Vehicle3D(
                vehicle=Vehicle(
                    name="v",
                    masses=(Mass(name="body", mass=1e3),),
                    elements=(Spring(name="s", front="sled", rear="body", k=1.0),),
                )
            ),
            r"no element has an end on 'barrier'",
        ),
        (
            lambda: Vehicle3D(
                vehicle=Vehicle(
                    name="v",
                    masses=(Mass(name="body", mass=1e3), Mass(name="left3", mass=10.0)),
                    elements=(
                        Spring(name="s", front="barrier", rear="body", k=1.0),
                        Spring(name="t", front="left3", rear="body", k=1.0),
                    ),
                )
            ),
            r"mass name 'left3' is reserved",
        ),
        (
            lambda: Vehicle3D(
                vehicle=Vehicle(
                    name="v",
                    masses=(Mass(name="body", mass=1e3),),
                    elements=(Spring(name="front2", front="barrier", rear="body", k=1.0),),
                )
            ),
            r"element name 'front2' is reserved",
        ),
        (
            lambda: BarrierImpact3D(vehicle=car(), speed=0.0),
            r"BarrierImpact3D\.speed = 0\.0: must be > 0",
        ),
        (
            lambda: BarrierImpact3D(vehicle=car().vehicle, speed=10.0),
            r"BarrierImpact3D\.vehicle = Vehicle\(.*must be a Vehicle3D",
        ),
        (
            lambda: BarrierImpact3D(vehicle=car(), speed=10.0, barrier="wall"),
            r"barrier = 'wall': must be one of the barrier types rigid_wall, offset_rigid",
        ),
        (
            lambda: BarrierImpact3D(vehicle=car(), speed=10.0, ground_friction=-0.1),
            r"ground_friction = -0\.1: must be >= 0",
        ),
        (
            lambda: BarrierImpact3D(
                vehicle=car(), speed=10.0, heading=0.3, barrier=OffsetBarrier()
            ),
            r"heading = 0\.3: an offset_rigid barrier needs heading 0",
        ),
        (
            lambda: BarrierImpact3D(
                vehicle=car(width=2.6), speed=10.0, barrier=DeformableBarrier(overlap=0.5)
            ),
            r"the deformable face \(1 m wide\) is narrower than the overlap",
        ),
        (
            lambda: VehicleImpact3D(vehicle_a=car(), vehicle_b=car(), speed_a=10.0),
            r"vehicle_b = 'car': the two vehicles need different names",
        ),
        (lambda: pair(speed_a=0.0, speed_b=0.0), r"speed_b = 0\.0: the vehicles must close"),
        (lambda: pair(speed_a=10.0, speed_b=12.0, heading=0.0), r"must close: .* is -2 m/s"),
        (
            lambda: pair(speed_a=10.0, offset=3.0),
            r"offset = 3\.0: vehicle b .* lies beside vehicle a's path: the two never meet",
        ),
        (
            lambda: pair(speed_a=10.0, longitudinal=3.0),
            r"longitudinal = 3\.0: the outlines .* overlap",
        ),
        (lambda: pair(speed_a=10.0, overlap=0.0), r"overlap = 0\.0: must be in \(0, 1\]"),
        (lambda: pair(speed_a=10.0, overlap_width=2.5), r"overlap_width = 2\.5: must not exceed"),
        (lambda: pair(speed_a=10.0, overlap=0.4, offset=0.5), r"give one of offset, overlap"),
        (
            lambda: pair(speed_a=10.0, overlap=1.0),
            r"overlap = 1\.0: b's outline spans 1\.7 m across a's axis, less than the overlap 1\.8 m",  # noqa: E501
        ),
        (lambda: pair(speed_a=10.0, overlap=0.4, overlap_side="up"), r"side = 'up': must be"),
        (
            lambda: pair(speed_a=10.0, impact_angle=0.2, heading=3.0),
            r"give impact_angle or heading",
        ),
        (lambda: pair(speed_a=10.0, crab_b=2.0), r"crab_b = 2\.0: must be within \+-90 deg"),
    ],
)
def test_bad_values_are_refused_with_field_value_and_rule(make, pattern) -> None:
    with pytest.raises(ValueError, match=pattern):
        make()


def test_a_pole_that_misses_warns() -> None:
    with pytest.warns(
        PoleMissWarning, match=r"misses the vehicle \(its outline spans -0\.9 to 0\.9"
    ):
        BarrierImpact3D(vehicle=car(), speed=10.0, barrier=Pole(offset=1.2))
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        BarrierImpact3D(vehicle=car(), speed=10.0, barrier=Pole(offset=0.95))  # grazes


def test_layout_defaults() -> None:
    v = car()
    assert v.paths == 4 and v.body_mass == "body" and v.riders == ("engine",)
    assert v.edges == pytest.approx((-0.9, -0.45, 0.0, 0.45, 0.9))
    assert v.shares == pytest.approx((1 / 3, 1 / 6, 1 / 6, 1 / 3)), "rails twice the inner parts"
    assert car(paths=2).shares == (0.5, 0.5) and car(paths=1).shares == (1.0,)
    assert v.cg_front == pytest.approx((1500 * 2.2 + 200 * 0.8) / 1700)
    assert v.station("engine") == pytest.approx(v.cg_front - 0.8)
    assert v.crush_depth == pytest.approx(0.2 * 4.6)
    tyres = v.tyres
    assert sum(n for _, _, n in tyres) == pytest.approx(1700 * 9.80665)
    assert sum(x * n for x, _, n in tyres) == pytest.approx(0.0, abs=1e-6)
    assert yaw_inertia_of_box(1700.0, 4.6, 1.8, 1.45) == pytest.approx(
        1700 * (4.6**2 + 1.8**2) / 12
    )


def test_cells_cover_the_outline_all_round() -> None:
    v = car()
    o = v.outline
    a, w, length = v.cg_front, 1.8, 4.6
    rows = {r: v.row(r) for r in ("front", "left", "right", "rear")}
    rear_depth = 0.15 * length
    cabin = length - v.crush_depth - rear_depth
    assert len(rows["front"]) == len(rows["rear"]) == math.ceil(w / 0.1)
    assert len(rows["left"]) == len(rows["right"]) == math.ceil(cabin / 0.1) + \
        math.ceil(v.crush_depth / 0.1) + math.ceil(rear_depth / 0.1)
    for name, cells in rows.items():
        assert all(c.width <= o.cell_width + 1e-12 for c in cells), (
            f"{name}: a cell wider than 100 mm"
        )
        assert sum(c.width for c in cells) == pytest.approx(
            w if name in ("front", "rear") else length
        )
        stations = [c.station for c in cells]
        assert stations == sorted(stations), f"{name}: cells along increasing J211 station"
    f = rows["front"]
    assert f[0].centre[1] > 0 and f[0].station < 0, "front row from the left (J211 y < 0)"
    assert f[0].centre[0] == pytest.approx(a) and rows["rear"][0].centre[0] == pytest.approx(
        a - length
    )
    assert rows["left"][-1].centre[0] + 0.5 * rows["left"][-1].width == pytest.approx(a)
    assert rows["left"][0].centre[0] - 0.5 * rows["left"][0].width == pytest.approx(a - length)
    # the side cells in the crush zones ride on the rows' corner cells
    for side, front_corner, rear_corner in (("left", "front0", "rear0"),
                                            ("right", f"front{len(f) - 1}",
                                             f"rear{len(rows['rear']) - 1}")):
        for c in rows[side]:
            zone = ("front" if c.centre[0] > a - v.crush_depth else
                    "rear" if c.centre[0] < a - length + rear_depth else "")
            want = {"front": front_corner, "rear": rear_corner, "": ""}[zone]
            assert c.carrier == want, f"{c.name} rides on {c.carrier!r}, not {want!r}"
            assert c.factor == pytest.approx(o.fender_factor) if zone else c.factor > 0
    assert v.cell("front0").centre[1] > 0.8 and v.cell(f"front{len(f) - 1}").centre[1] < -0.8
    assert [c.normal for c in (f[0], rows["left"][0], rows["right"][0], rows["rear"][0])] == \
        [(1.0, 0.0), (0.0, 1.0), (0.0, -1.0), (-1.0, 0.0)]
    masses = {r: sum(c.mass for c in cells) for r, cells in rows.items()}
    with pytest.raises(KeyError, match="no cell 'front99'"):
        v.cell("front99")
    assert masses["front"] == pytest.approx(o.front_mass * 1700)
    assert masses["left"] == pytest.approx(o.side_mass * 1700)
    assert masses["rear"] == pytest.approx(o.rear_mass * 1700)
    assert v.body_share == pytest.approx(1500 - sum(masses.values()))
    # the front shares: the paths' shares spread over their widths, adding up to 1
    assert sum(c.share for c in f) == pytest.approx(1.0)
    rail = [c.share / c.width for c in f if c.centre[1] - 0.5 * c.width > 0.45]
    inner = [c.share / c.width for c in f if abs(c.centre[1]) + 0.5 * c.width < 0.45]
    assert rail == pytest.approx([(1 / 3) / 0.45] * len(rail)), "a rail path's third per width"
    assert inner == pytest.approx([(1 / 6) / 0.45] * len(inner)), "an inner path's sixth"
    factors = [c.factor for c in rows["left"] if not c.carrier]
    assert np.mean(factors) == pytest.approx(1.0) and max(factors) > 1.5 * min(factors), \
        "pillar cells stiffer, the cabin stretch's mean factor 1"


def test_cell_laws() -> None:
    v = car()
    f3 = v.row("front")[3]
    (law,) = v.cell_elements(f3)
    assert isinstance(law, CellCrush) and (law.front, law.rear) == ("front3", "body")
    assert laws.pack(law)[0] == laws.HELD_CRUSH, "cell-to-body crush holds its dent"
    assert [f for _, f in law.loading] == pytest.approx([f * f3.share for _, f in LOAD])
    assert law.unloading_stiffness == pytest.approx(5e6 * f3.share)
    gapped = Vehicle3D(vehicle=replace(car().vehicle, elements=(
        Crush(name="rails", front="barrier", rear="body", loading=LOAD, unloading_stiffness=5e6,
              gap=0.1),
        Kelvin(name="mounts", front="engine", rear="body", k=1e6, c=5e3))))
    (g,) = gapped.cell_elements(gapped.row("front")[0])
    assert not isinstance(g, CellCrush), "a gapped law, or one to a rider, stays a plain crush"
    left = v.row("left")[4]
    (side,) = v.cell_elements(left)
    s = class_stiffness("midsize_sedan", "side")
    assert (side.front, side.rear) == ("left4", "body")
    slope = left.factor * left.width * s.b
    o = v.outline
    assert side.loading[1] == pytest.approx((o.side_depth, slope * o.side_depth)), \
        "CRASH3's line up to side_depth"
    (d1, f1), (d2, f2) = side.loading[1], side.loading[2]
    assert (f2 - f1) / (d2 - d1) == pytest.approx(o.cabin_factor * slope), \
        "cabin_factor times as steep beyond it (the cabin's cross structure)"
    assert left.depth == pytest.approx(0.45 * v.v.width), "the hard stop: 0.45 x the width"
    assert side.unloading_stiffness == pytest.approx(200 * slope)
    (rear,) = v.cell_elements(v.row("rear")[0])
    assert len(rear.loading) == 2, "the rear keeps CRASH3's line"
    flat = car(outline=Outline(cabin_factor=1.0, side_travel=0.6))
    (lin,) = flat.cell_elements(flat.row("left")[4])
    assert len(lin.loading) == 2 and flat.row("left")[4].depth == 0.6
    s2 = scaled_element(StandardSolid(name="h", front="barrier", rear="body", k1=1.0, k2=2.0,
                                      c=3.0), 0.5)
    assert (s2.k1, s2.k2, s2.c) == (0.5, 1.0, 1.5)
    b = scaled_element(Belt(name="b", front="barrier", rear="body", k=10.0, slack=0.1,
                            load_limit=4.0), 0.25)
    assert (b.k, b.slack, b.load_limit) == (2.5, 0.1, 1.0)
    zero = car(path_shares=(0.5, 0.5, 0.0, 0.0))
    assert zero.cell_elements(zero.row("front")[0]) == (), "share 0: no copy"


def test_crash3_cell_law_absorbs_campbells_energy_per_width() -> None:
    """The CRASH3 cell law: F/w = B d through the origin; after unloading, its absorbed
    energy over its width is w (A C + B C^2/2 + G) with C = set - A/B, times
    U/(U - 1) exactly (U = k_u over the loading slope: 0.5 % at the default 200)."""
    s = class_stiffness("midsize_sedan", "side")
    w, unloading = 0.1, 200.0
    law = cell_law("c", s, w, 1.0, unloading)
    p = laws.pack(law)
    for dm in (0.1, 0.3, 0.5):
        f = float(laws.crush_loading(p, dm))
        work = 0.5 * f * dm
        elastic = float(laws.elastic_energy(p, np.array([dm]), np.array([dm]))[0])
        absorbed = work - elastic
        dp = dm - f / law.unloading_stiffness
        c = crash3_residual(dp, s)
        campbell = w * (s.a * c + 0.5 * s.b * c * c + s.g)
        assert absorbed == pytest.approx(campbell * unloading / (unloading - 1.0), rel=1e-12), \
            f"crush {dm}"
    assert crash3_residual(0.01, s) == 0.0


def test_held_crush_pulls_back_below_its_set() -> None:
    """Below its set a held crush pulls with k_u, up to hold F_m; the plugin alike."""
    law = CellCrush(name="c", front="cell", rear="body", loading=LOAD, unloading_stiffness=5e6,
                    hold=0.1)
    p = laws.pack(law)
    assert len(p) == 6 + 2 * len(LOAD) + 2 and p[-2] == 0.1 and p[-1] == 0.0
    dm = 0.3
    fm = float(laws.crush_loading(p, dm))
    dp = dm - fm / 5e6
    small = 0.5 * 0.1 * fm / 5e6  # within the elastic pull
    assert laws.force(p, dp - small, 0.0, [dm, 0.0]) == pytest.approx(-5e6 * small)
    assert laws.force(p, dp - 0.2, 0.0, [dm, 0.0]) == pytest.approx(-0.1 * fm), "capped"
    assert laws.force(p, dp + 0.5 * (dm - dp), 0.0, [dm, 0.0]) > 0.0
    plain = laws.pack(Crush(name="c", front="cell", rear="body", loading=LOAD,
                            unloading_stiffness=5e6))
    assert laws.force(plain, dp - small, 0.0, [dm, 0.0]) == 0.0
    xs = np.linspace(dp - 0.2, dp, 200001)
    work = np.trapezoid([-laws.force(p, x, 0.0, [dm, 0.0]) for x in xs], xs)
    e = laws.elastic_energy(p, np.array([dp - 0.2]), np.array([dm]))
    assert e[0] == pytest.approx(work, rel=1e-6), "elastic energy: the work of the pull"
    with pytest.raises(ValueError, match=r"hold = 0\.0: must be in \(0, 1\]"):
        CellCrush(name="c", front="a", rear="b", loading=LOAD, unloading_stiffness=5e6, hold=0.0)


def test_held_crush_stop_pushes_back_in_past_the_undeformed_place() -> None:
    """Out past x = 0 a held crush pushes back in with k_u x + c_s v (undamaged: only
    that; dented: on top of the capped pull); its elastic energy is the work of the
    stiffness part; a bad stop damping is refused by name."""
    ku, cs = 5e6, 300.0
    law = CellCrush(name="c", front="cell", rear="body", loading=LOAD, unloading_stiffness=ku,
                    hold=0.1, stop_damping=cs)
    p = laws.pack(law)
    assert p[-1] == cs
    assert laws.force(p, -1e-4, 0.0, [0.0, 0.0]) == pytest.approx(-ku * 1e-4)
    assert laws.force(p, -1e-4, -0.2, [0.0, 0.0]) == pytest.approx(-ku * 1e-4 - cs * 0.2)
    assert laws.force(p, 1e-4, -0.2, [0.0, 0.0]) >= 0.0, "no stop inside the outline"
    dm = 0.3
    fm = float(laws.crush_loading(p, dm))
    assert laws.force(p, -1e-3, 0.0, [dm, 0.0]) == pytest.approx(-0.1 * fm - ku * 1e-3), \
        "a dented cell pulled out past its place: the capped pull and the stop"
    xs = np.linspace(-2e-3, 0.0, 200001)
    work = np.trapezoid([-laws.force(p, x, 0.0, [0.0, 0.0]) for x in xs], xs)
    e = laws.elastic_energy(p, np.array([-2e-3]), np.array([0.0]))
    assert e[0] == pytest.approx(0.5 * ku * 4e-6, rel=1e-12) == pytest.approx(work, rel=1e-6)
    with pytest.raises(ValueError, match=r"stop_damping = -1\.0: must be a finite number >= 0"):
        CellCrush(name="c", front="a", rear="b", loading=LOAD, unloading_stiffness=ku,
                  stop_damping=-1.0)


def test_barrier_layouts_touch_the_vehicle_at_t0() -> None:
    v = car()
    a = v.cg_front
    wall = layout(BarrierImpact3D(vehicle=v, speed=10.0))
    (pose,) = wall.vehicles
    assert (pose.x, pose.heading, pose.vx) == (pytest.approx(-a), 0.0, 10.0)
    _name, kind, (cx, _cy), _yaw, size = wall.shapes[0]
    assert kind == "box" and cx - size[0] == pytest.approx(0.0), "wall face at the front"
    for angle, heading in ((0.5, 0.0), (0.0, -0.4), (0.3, 0.2)):
        sc = BarrierImpact3D(vehicle=v, speed=10.0, barrier=RigidWall(angle=angle), heading=heading)
        lay = layout(sc)
        _, _, (cx, cy), yaw, size = lay.shapes[0]
        d = (math.cos(yaw), math.sin(yaw))
        face = (cx - size[0] * d[0], cy - size[0] * d[1])
        poly = geometry2d.rotate(v.outline_polygon(), heading, lay.vehicles[0].x, 0.0)
        depth = [(px - face[0]) * d[0] + (py - face[1]) * d[1] for px, py in poly]
        assert max(depth) == pytest.approx(0.0, abs=1e-12), f"{angle, heading}: touching"
    off = layout(BarrierImpact3D(vehicle=v, speed=10.0, barrier=OffsetBarrier(overlap=0.25,
                                                                              side="right")))
    _, _, (cx, cy), _, size = off.shapes[0]
    assert cy + size[1] == pytest.approx(-0.9 + 0.25 * 1.8), "inner edge at the overlap line"
    odb = layout(BarrierImpact3D(vehicle=v, speed=10.0, barrier=DeformableBarrier()))
    assert len(odb.faces) == 10 and odb.faces[0][2][0] - odb.faces[0][4][0] == pytest.approx(0.0)
    assert odb.faces[0][2][1] - odb.faces[0][4][1] == pytest.approx(0.9 - 0.4 * 1.8)
    pole = layout(BarrierImpact3D(vehicle=v, speed=10.0, barrier=Pole(diameter=0.3, offset=1.0)))
    _, kind, (cx, cy), _, (r, _h) = pole.shapes[0]
    x0 = pole.vehicles[0].x
    assert math.hypot(cx - (x0 + a), cy - 0.9) == pytest.approx(r, abs=1e-9), \
        "grazing pole touches the corner"
    side = BarrierImpact3D(vehicle=v, speed=8.9, heading=math.radians(-75.0),
                           barrier=Pole(offset=0.3))
    lay = layout(side)
    _, _, (cx, cy), _, (r, _h) = lay.shapes[0]
    poly = geometry2d.rotate(v.outline_polygon(), side.heading, lay.vehicles[0].x, 0.0)
    assert geometry2d.point_distance(poly, (cx, cy)) == pytest.approx(r, abs=1e-9)


@pytest.mark.parametrize("heading,offset", [(math.pi, 0.0), (math.pi, 0.9), (2.6, 1.4),
                                            (math.pi / 2, 0.3), (-2.0, -0.5)])
def test_vehicle_placement_just_touches_and_swaps(heading: float, offset: float) -> None:
    sc = pair(speed_a=15.0, speed_b=5.0, heading=heading, offset=offset)
    x, y = sc.b_position()
    pb = geometry2d.rotate(sc.vehicle_b.outline_polygon(), heading, x, y)
    assert geometry2d.overlap_depth(sc.vehicle_a.outline_polygon(), pb) == \
        pytest.approx(0.0, abs=1e-9), "touching"
    sw = sc.swapped()
    assert (sw.vehicle_a, sw.vehicle_b) == (sc.vehicle_b, sc.vehicle_a)
    assert (sw.speed_a, sw.speed_b, sw.heading) == (5.0, 15.0, -heading)
    assert sw.swapped().b_position() == pytest.approx((x, y), abs=1e-12)
    poses = layout(sw).vehicles
    assert math.hypot(poses[1].x, poses[1].y) == pytest.approx(math.hypot(x, y))


@pytest.mark.parametrize("overlap,side,angle", [(0.4, "left", 0.0), (0.25, "right", 0.0),
                                                (0.3, "left", math.radians(15.0)),
                                                (0.9, "left", 0.0)])
def test_overlap_and_impact_angle_inputs(overlap: float, side: str, angle: float) -> None:
    """overlap: b's outline covers that fraction of a's width across a's axis, on the
    side asked; impact_angle: b's axis off head-on (heading = pi + angle)."""
    sc = pair(speed_a=15.0, speed_b=5.0, overlap=overlap, overlap_side=side,
              impact_angle=angle)
    assert sc.b_heading == pytest.approx(math.pi + angle)
    x, y = sc.b_position()
    lo, hi = geometry2d.y_extent(geometry2d.rotate(sc.vehicle_b.outline_polygon(),
                                                   sc.b_heading, x, y))
    covered = min(hi, 0.9) - max(lo, -0.9)
    assert covered == pytest.approx(overlap * 1.8), "the overlap asked for"
    assert (hi > 0.9 or lo > -0.9) if side == "left" else (lo < -0.9 or hi < 0.9)
    same = pair(speed_a=15.0, speed_b=5.0, overlap_width=overlap * 1.8, overlap_side=side,
                heading=math.pi + angle)
    assert same.b_position() == pytest.approx((x, y)), "overlap in m, heading: the same"


def test_crab_turns_the_velocity() -> None:
    sc = pair(speed_a=15.0, speed_b=0.0, heading=math.pi / 2, crab_a=math.radians(27.0))
    assert sc.velocity_a == pytest.approx((15 * math.cos(math.radians(27)),
                                           15 * math.sin(math.radians(27))))
    (pa, pb) = layout(sc).vehicles
    assert (pa.vx, pa.vy, pa.heading) == (*sc.velocity_a, 0.0)
    assert sc.swapped().crab_b == sc.crab_a


def test_geometry2d() -> None:
    square = [(1.0, -1.0), (1.0, 1.0), (-1.0, 1.0), (-1.0, -1.0)]
    assert geometry2d.point_distance(square, (0.0, 0.0)) == 0.0
    assert geometry2d.point_distance(square, (3.0, 2.0)) == pytest.approx(math.hypot(2, 1))
    x = geometry2d.circle_first_contact(square, 0.5, 1.2)  # grazes the corner (1, 1)
    assert math.hypot(x - 1.0, 1.2 - 1.0) == pytest.approx(0.5, abs=1e-9)
    assert geometry2d.circle_first_contact(square, 0.5, 0.0) == pytest.approx(1.5)
    assert geometry2d.circle_first_contact(square, 0.5, 1.6) is None


def test_dataclasses_are_frozen_and_hashable() -> None:
    v = car()
    with pytest.raises(AttributeError):
        v.paths = 3  # type: ignore[misc]
    with pytest.raises(TypeError):
        Vehicle3D(v.vehicle, 4)  # type: ignore[misc]  # keyword-only
    sc = BarrierImpact3D(vehicle=v, speed=10.0, barrier=DeformableBarrier())
    assert hash(sc) == hash(replace(sc)) and sc == replace(sc)
    assert isinstance(sc.barrier.loading[1][1], float) and sc.vehicle.paths == 4
