"""3D runs against physics: the 1-D answer at full width, mirror symmetry, pole and
offset behaviour (J211 signs), momentum and energy, the deformable face's law, the tyre
law, the swap of two vehicles, dents that stay, and the fidelity of the model and its
records."""

from __future__ import annotations

import math
from dataclasses import replace

import mujoco
import mujoco.batch
import numpy as np
import pytest

from mjcrash import laws, scenes
from mjcrash.engine import (
    BuiltModel3D,
    SimulationError,
    build,
    record,
    run,
    simulate,
    vehicle_kinematics,
)
from mjcrash.metrics import metrics
from mjcrash.metrics.planar import Metrics3D
from mjcrash.model import (
    BarrierImpact3D,
    BumperBeam,
    DeformableBarrier,
    OffsetBarrier,
    Pole,
    PoleMissWarning,
    RigidWall,
    Vehicle3D,
)
from mjcrash.result import Result

G0 = 9.80665
ONE_D = scenes.load("frontal_56kph")  # the 1-D demo car (bumper, rails, engine, cabin, occupant)
CAR = scenes.load("wall_3d_56kph").vehicle  # the built-in 3D car


def impact(barrier=RigidWall(), vehicle: Vehicle3D = CAR, speed: float = 32 / 3.6,  # noqa: B008
           duration: float = 0.15, **kw) -> BarrierImpact3D:
    return BarrierImpact3D(vehicle=vehicle, barrier=barrier, speed=speed, duration=duration, **kw)


@pytest.fixture(scope="module")
def wall_runs():
    """(1-D result, 3D result) of the demo car at 56 km/h, full-width rigid wall."""
    sc3 = BarrierImpact3D(vehicle=Vehicle3D(vehicle=ONE_D.vehicle), speed=ONE_D.speed,
                          duration=ONE_D.duration)
    return simulate(ONE_D), simulate(sc3)


def test_full_width_wall_gives_zero_yaw_and_the_1d_answer(wall_runs) -> None:
    one, three = wall_runs
    assert np.abs(three["car/body/yaw"]).max() < 1e-12, "no yaw"
    assert np.abs(three["car/body/y"]).max() < 1e-12, "no sideways motion"
    m1, m3 = metrics(one).vehicles[0], metrics(three).vehicles[0]
    for field in ("peak_deceleration", "dynamic_crush", "delta_v", "rebound_velocity"):
        a, b = getattr(m1, field), getattr(m3, field)
        assert b == pytest.approx(a, rel=1e-2), f"{field}: 3D {b:.6g} vs 1-D {a:.6g}"
    assert m3.dynamic_crush_time == pytest.approx(m1.dynamic_crush_time, abs=1e-3)
    assert m3.peak_deceleration_time == pytest.approx(m1.peak_deceleration_time, abs=1e-3)
    # the light front cells stop at the wall (their kinetic energy goes to the contact)
    taken = three["energy/absorbed"][-1] + three["energy/contact"][-1]
    assert taken == pytest.approx(one["energy/absorbed"][-1], rel=1e-2)
    crush = np.stack([three[f"car/{c.name}/crush"] for c in three.scenario.vehicle.row("front")])
    assert np.abs(crush - crush[0]).max() < 1e-4 * crush.max(), "the front cells crush alike"
    assert np.abs(three["car/body/delta_v_x"][-1] + m3.delta_v) < 1e-3 * m3.delta_v, \
        "J211: the velocity change along x is negative in a frontal impact"


def test_builtin_3d_car_gives_the_1d_answer_at_full_width() -> None:
    from mjcrash.model import BarrierImpact

    sc = scenes.load("wall_3d_56kph")
    one = metrics(simulate(BarrierImpact(vehicle=CAR.vehicle, speed=sc.speed,
                                         duration=sc.duration))).vehicles[0]
    three = metrics(simulate(sc)).vehicles[0]
    for field in ("peak_deceleration", "dynamic_crush", "delta_v"):
        assert getattr(three, field) == pytest.approx(getattr(one, field), rel=1e-2), field
    assert three.residual_crush_profile[0] > 0.5 * three.crush_profile[0], "the dent stays"


@pytest.mark.parametrize("left,right,tol", [
    (OffsetBarrier(overlap=0.25, side="left"), OffsetBarrier(overlap=0.25, side="right"), 1e-6),
    (DeformableBarrier(side="left"), DeformableBarrier(side="right"), 1e-6),
    # MuJoCo's capsule-cylinder collision is not bit-symmetric under mirroring
    (Pole(offset=0.45), Pole(offset=-0.45), 5e-3),
    # sliding along the oblique wall amplifies the solver's rounding, which is not
    # bit-symmetric under mirroring either: the mirror cells' crush differs by 9.3e-6 m
    # (deepest 0.82 m) with the model's eigenvalues taken on one BLAS thread, by 1e-9 m
    # with them on two (build_planar.model_rates): the luck of the last bits of solref
    (RigidWall(angle=0.4), RigidWall(angle=-0.4), 1e-4),
], ids=["offset_rigid", "offset_deformable", "pole", "oblique_wall"])
def test_mirrored_overlaps_give_mirrored_yaw(left, right, tol: float) -> None:
    rl = simulate(impact(left, speed=56 / 3.6, duration=0.12))
    rr = simulate(impact(right, speed=56 / 3.6, duration=0.12))
    yaw_l, yaw_r = rl["car/body/yaw"], rr["car/body/yaw"]
    assert abs(yaw_l[-1]) > 0.05, "an offset impact yaws the car"
    mirrored = lambda a, b: np.abs(a - b).max() <= tol * np.abs(a).max() + 1e-9
    assert mirrored(yaw_l, -yaw_r), "yaw mirrored"
    assert mirrored(rl["car/body/y"], -rr["car/body/y"]), "lateral motion mirrored"
    assert mirrored(rl["car/body/x"], rr["car/body/x"])
    cells = CAR.cells
    deepest = max(rl[f"car/{c.name}/crush"].max() for c in cells)
    for c in cells:  # the mirror cell: same row, mirrored index (the sides swap)
        row = {"left": "right", "right": "left"}.get(c.row, c.row)
        n = len(CAR.row(row))
        j = c.index if c.row in ("left", "right") else n - 1 - c.index
        assert np.abs(rl[f"car/{c.name}/crush"] - rr[f"car/{row}{j}/crush"]).max() <= \
            tol * deepest + 1e-6, f"{c.name} mirrors {row}{j}"


def test_centred_pole_gives_zero_yaw_and_a_narrower_deeper_crush_than_the_wall() -> None:
    pole = metrics(simulate(impact(Pole()))).vehicles[0]
    wall = metrics(simulate(impact(RigidWall()))).vehicles[0]
    # (zero but for MuJoCo's capsule-cylinder collision, which is not bit-symmetric)
    assert abs(pole.yaw_end) < 1e-4 and abs(pole.peak_yaw_rate) < 1e-2, "centred: no yaw"
    assert max(pole.crush_profile) > 1.3 * max(wall.crush_profile), "deeper"
    assert max(wall.crush_profile) - min(wall.crush_profile) < 1e-4 * max(wall.crush_profile), \
        "the wall: flat"
    # the pole's notch: the cells that crushed more than 5 % of the deepest lie within
    # the pole's diameter plus a cell either side
    front = CAR.row("front")
    deep = [c for c, crush in zip(front, pole.crush_profile, strict=False)
            if crush > 0.05 * max(pole.crush_profile)]
    span = max(c.station + 0.5 * c.width for c in deep) - min(c.station - 0.5 * c.width
                                                              for c in deep)
    assert span <= 0.254 + 2 * front[0].width + 1e-9, f"notch {span * 1e3:.0f} mm wide"


@pytest.mark.parametrize("offset,sign", [(0.45, 1.0), (-0.45, -1.0)])
def test_offset_pole_yaws_toward_the_struck_side(offset: float, sign: float) -> None:
    m = metrics(simulate(impact(Pole(offset=offset)))).vehicles[0]
    # struck on the left (+y in the scene) the car turns left: J211 yaw (clockwise seen
    # from above, z down) negative
    assert -sign * m.yaw_end > math.radians(2.0), f"yaw {math.degrees(m.yaw_end):.2f} deg"
    assert -sign * m.peak_yaw_rate > 0.3
    # the pole's side of the front crushes, the other stays
    front = CAR.row("front")
    struck = [
        crush for c, crush in zip(front, m.crush_profile, strict=False) if sign * c.centre[1] > 0.1
    ]
    other = [
        crush for c, crush in zip(front, m.crush_profile, strict=False) if sign * c.centre[1] < -0.1
    ]
    assert min(max(struck), 1.0) > 20 * max(other)
    # J211 PDOF: from the front, a little from the struck side (left: negative)
    assert m.pdof is not None and abs(m.pdof) < math.radians(30) and sign * m.pdof <= 0


# The momentum channels evaluate each body at the sample's position with its centred
# velocity: exact but for O(h) in cells that ring fast (h omega near 1 on their
# unloading branch). The oblique scene's cells crush a metre and ring: its momentum
# wobbles by 2e-5 (halving h halves it) and does not drift
@pytest.mark.parametrize("scene,drift", [("car_to_car_offset_50kph", 1e-6),
                                         ("oblique_low_overlap_56kph", 3e-5),
                                         ("car_into_side_50kph", 1e-6)])
def test_vehicle_to_vehicle_conserves_momentum_and_closes_the_ledger(scene: str,
                                                                     drift: float) -> None:
    sc = replace(scenes.load(scene), ground_friction=0.0)
    r = simulate(sc)
    ma, mb = (v.total_mass for v in sc.vehicles3d)
    pb = np.array(sc.velocity_b)
    p0 = ma * np.array(sc.velocity_a) + mb * pb
    scale = ma * sc.speed_a + mb * sc.speed_b
    for k, p in (("momentum/p_x", p0[0]), ("momentum/p_y", p0[1])):
        assert np.abs(r[k] - p).max() < drift * scale, f"{k} drifts"
    x_b, y_b = sc.b_position()
    l0 = mb * (x_b * pb[1] - y_b * pb[0])
    lz = r["momentum/l_z"]
    assert np.abs(lz - lz[0]).max() < 1e-5 * scale * 5.0, "angular momentum drifts"
    assert lz[0] == pytest.approx(l0, rel=1e-3, abs=1e-6 * scale)
    assert r.energy_error < 5e-3
    e = r["energy/kinetic"] + r["energy/elastic"] + r["energy/absorbed"] - r["energy/external"]
    assert np.allclose(e + r["energy/balance"], e[0], rtol=1e-9, atol=1e-6), "ledger identity"
    assert np.allclose(r["energy/external"], -(r["energy/contact"] + r["energy/tyres"]))
    assert np.abs(r["energy/tyres"]).max() == 0.0


def test_tyres_take_momentum_by_their_forces() -> None:
    sc = scenes.load("car_into_side_50kph")  # tyre friction 0.7: the struck car slides
    r = simulate(sc)
    fx = np.zeros(len(r.time))
    fy = np.zeros(len(r.time))
    for v in sc.vehicles3d:  # J211 vehicle axes (y right) into the scene frame (y left)
        psi = r[f"{v.name}/body/heading"]
        tx, ty = r[f"{v.name}/tyres/f_x"], r[f"{v.name}/tyres/f_y"]
        fx += np.cos(psi) * tx + np.sin(psi) * ty
        fy += np.sin(psi) * tx - np.cos(psi) * ty
    dt = np.diff(r.time)
    cum = lambda f: np.concatenate([[0.0], np.cumsum(0.5 * dt * (f[1:] + f[:-1]))])
    impulse = np.stack([cum(fx), cum(fy)], axis=1)
    drift = np.stack([r["momentum/p_x"] - r["momentum/p_x"][0],
                      r["momentum/p_y"] - r["momentum/p_y"][0]], axis=1)
    size = np.abs(impulse).max()
    assert size > 100.0, "the tyres act"
    assert np.allclose(drift, impulse, atol=1e-2 * size), "momentum changes by the tyres' impulse"


def test_swapping_the_two_vehicles_swaps_the_answers() -> None:
    sc = scenes.load("car_into_side_50kph")
    a, b = metrics(simulate(sc)).vehicles
    b2, a2 = metrics(simulate(sc.swapped())).vehicles
    for mine, theirs in ((a, a2), (b, b2)):
        assert mine.vehicle == theirs.vehicle
        for field in ("delta_v_x", "delta_v_y", "yaw_end", "peak_yaw_rate",
                      "peak_deceleration", "max_cell_crush", "delta_v_resultant", "pdof"):
            x, y = getattr(mine, field), getattr(theirs, field)
            # the same physics; MuJoCo meets the geoms in the other order (a's cells are
            # the first contact group), which moves the answers in their fourth digit
            assert y == pytest.approx(x, rel=2e-3, abs=2e-3), f"{mine.vehicle}.{field}"
        assert theirs.crush_profile == pytest.approx(mine.crush_profile, rel=2e-3, abs=1e-3)


def test_deformable_barrier_face_absorbs_by_its_law() -> None:
    sc = scenes.load("moderate_overlap_64kph")
    r = simulate(sc)
    odb = sc.barrier
    total = 0.0
    for j in range(odb.segments):
        base = f"barrier/face{j}"
        x, f, absorbed = r[f"{base}/deflection"], r[f"{base}/force"], r[f"{base}/absorbed"]
        p = laws.pack(odb.segment_law(j))
        # samples inside a monotonic loading stretch (new maxima on both sides)
        rising = np.diff(x, prepend=-1.0) > 0
        loading = rising & np.roll(rising, -1) & (x >= np.maximum.accumulate(x)) & (x > 0)
        if x.max() < 1e-3:  # the outboard strip beside the car
            assert absorbed[-1] == pytest.approx(0.0, abs=1.0)
            continue
        assert loading.sum() > 100
        law = laws.crush_loading(p, x[loading])
        exact = np.isclose(f[loading], law, rtol=1e-9)
        # on the loading curve at the samples (the light strip rings a little near the
        # end of loading, between samples: there it may be just below the curve)
        assert exact.mean() > 0.9, f"strip {j} loads along its share of the face law"
        assert np.all(f[loading] <= law * (1 + 1e-9)) and np.allclose(f[loading], law, rtol=1e-2)
        # absorbed = area under the loading curve to the largest crush, less the
        # linear unloading triangle F_m^2 / (2 k_u)
        dm = x.max()
        grid = np.linspace(0.0, dm, 20001)
        fm = float(laws.crush_loading(p, np.array([dm]))[0])
        expected = np.trapezoid(laws.crush_loading(p, grid), grid) - 0.5 * fm ** 2 / p[1]
        assert absorbed[-1] == pytest.approx(expected, rel=1e-2), f"strip {j} absorbs its law"
        total += absorbed[-1]
    assert r["barrier/face/absorbed"][-1] == pytest.approx(total, rel=1e-9, abs=1.0)
    m = metrics(r)
    assert isinstance(m, Metrics3D) and m.barrier_absorbed == pytest.approx(total, abs=1.0)
    assert 0.2 < total / r["energy/kinetic"][0] < 0.8, "the face takes a good share"


def test_a_pole_that_misses_warns_and_the_run_shows_it() -> None:
    with pytest.warns(PoleMissWarning, match="misses the vehicle"):
        sc = impact(Pole(offset=1.5), duration=0.05)
    r = simulate(sc)
    assert np.abs(r["car/contact/force"]).max() == 0.0, "no contact"
    assert max(r[f"car/{c.name}/crush"].max() for c in CAR.cells) == 0.0
    assert np.allclose(r["car/body/v_x"], sc.speed, rtol=1e-12), "free-rolling: no slowing"
    m = metrics(r).vehicles[0]
    assert m.separation_time is None and m.delta_v_x == pytest.approx(0.0, abs=1e-12)


def test_braked_tyres_slow_the_car_at_mu_g() -> None:
    with pytest.warns(PoleMissWarning):
        sc = impact(Pole(offset=1.5), vehicle=replace(CAR, braked=True), duration=0.2,
                    ground_friction=0.7)
    r = simulate(sc)
    assert r["car/body/delta_v_x"][-1] == pytest.approx(-0.7 * G0 * 0.2, rel=1e-3)
    assert r["energy/tyres"][-1] == pytest.approx(
        r["energy/kinetic"][0] - r["energy/kinetic"][-1], rel=1e-3)
    assert r.energy_error < 1e-4


def test_contact_is_a_near_rigid_barrier(wall_runs) -> None:
    _, r = wall_runs
    # a front cell's face passes the wall plane (x = 0 at the start, the body moving in)
    # by the body's travel less its crush
    front = np.max([r["car/body/x"] - r[f"car/{c.name}/crush"]
                    for c in r.scenario.vehicle.row("front")], axis=0)
    # the light cell's first touch at 15.6 m/s: about v tau / e; then under the crush load
    assert 1e-5 < front.max() < 5e-3, f"penetration {front.max() * 1e3:.3f} mm at impact"
    later = front[r.time > 0.01]
    assert later.max() < 1e-3, f"penetration {later.max() * 1e3:.3f} mm under load"
    # the cells' own kinetic energy (1.2 % of the car's mass) is what the contact takes
    assert r["energy/contact"][-1] < 0.015 * r["energy/kinetic"][0]
    assert r.energy_error < 1e-3


def test_kinematics_and_records_match_mujoco() -> None:
    built = build(scenes.load("moderate_overlap_64kph"))
    assert isinstance(built, BuiltModel3D)
    steps = record(built)
    m = built.model
    d = mujoco.MjData(m)
    for k in (0, 900, 2700):
        d.qpos[:] = steps.qpos[k]
        d.qvel[:] = steps.qvel[k]
        mujoco.mj_forward(m, d)
        mass = np.zeros((m.nv, m.nv))
        mujoco.mj_fullM(m, d, mass)
        ke = 0.5 * d.qvel @ mass @ d.qvel
        (vs,) = built.vehicles
        kin = vehicle_kinematics(vs, steps.qpos[k:k + 1], steps.qvel[k:k + 1])
        faces = sum(0.5 * f.mass * d.qvel[f.dof] ** 2 for f in built.faces)
        assert kin.kinetic[0] + faces == pytest.approx(ke, rel=1e-12), f"kinetic energy, step {k}"
        jac = np.zeros((3, m.nv))
        p = np.zeros(3)
        for body in range(1, m.nbody):
            mujoco.mj_jacBodyCom(m, d, jac, None, body)
            p += m.body_mass[body] * (jac @ d.qvel)
        p_mine = kin.momentum[0] + np.array([sum(f.mass * d.qvel[f.dof] for f in built.faces), 0])
        assert p_mine == pytest.approx(p[:2], rel=1e-12, abs=1e-9), f"momentum, step {k}"
        assert np.allclose(kin.pos[0, 0], d.xipos[vs.body][:2], atol=1e-12)


def test_halving_the_timestep_changes_little() -> None:
    """The timestep rule (loading at h omega <= 0.1, unloading at <= 1) resolves the run:
    half the step changes the crush and the delta-V by less than 1 %; the sideways
    delta-V and the yaw, which friction at the barrier's face and edge decide, by less
    than 3 %."""
    sc = impact(OffsetBarrier(overlap=0.4), speed=56 / 3.6, duration=0.12)
    built = build(sc)
    coarse = metrics(run(built)).vehicles[0]
    fine = metrics(simulate(replace(sc, timestep=0.5 * built.timestep))).vehicles[0]
    for field, tol in (("max_cell_crush", 1e-2), ("delta_v_resultant", 1e-2),
                       ("delta_v_x", 1e-2), ("delta_v_y", 3e-2), ("yaw_end", 3e-2)):
        a, b = getattr(coarse, field), getattr(fine, field)
        assert b == pytest.approx(a, rel=tol), f"{field}: {a:.6g} vs half step {b:.6g}"


def test_model_xml_runs_the_same_bit_for_bit() -> None:
    built = build(scenes.load("oblique_low_overlap_56kph"))
    again = mujoco.MjModel.from_xml_string(built.to_xml())
    for field in ("body_pos", "body_quat", "body_mass", "body_ipos", "body_inertia", "jnt_axis",
                  "jnt_range", "geom_size", "geom_pos", "geom_solref", "geom_solimp",
                  "geom_friction", "geom_contype", "geom_conaffinity", "actuator_biasprm",
                  "actuator_forcerange", "site_pos", "tendon_springyield", "numeric_data",
                  "key_qvel"):
        assert np.array_equal(getattr(again, field), getattr(built.model, field)), field
    out = []
    for model in (built.model, again):
        batch = mujoco.batch.Batch(model, nsim=1, nthread=1)
        batch.reset(keyframe=[0])
        out.append(batch.rollout(600, record=("qpos", "qvel"))["qpos"])
    assert np.array_equal(out[0], out[1]), "model.xml reproduces the run"


def test_result_round_trip_3d(tmp_path) -> None:
    r = simulate(impact(DeformableBarrier(), duration=0.02))
    back = Result.load(r.save(tmp_path / "r.parquet"))
    assert back.scenario == r.scenario
    assert set(back.channels) == set(r.channels)
    for name, values in r.channels.items():
        assert np.array_equal(back.channels[name], values), name


def test_channels_of_a_3d_run() -> None:
    car = replace(CAR, beam=BumperBeam(k=2e5, yield_force=2e3))
    r = simulate(impact(OffsetBarrier(overlap=0.4), vehicle=car, duration=0.03))
    for name in ("car/body/x", "car/body/y", "car/body/px", "car/body/py", "car/body/heading",
                 "car/body/yaw", "car/body/yaw_rate", "car/body/a_x", "car/body/a_y",
                 "car/body/v_x", "car/body/v_y", "car/body/delta_v_x", "car/cabin/x",
                 "car/cabin/v", "car/cabin/a", "car/engine/x", "car/front0/crush",
                 "car/front0/crush_rate", "car/left3/crush", "car/rear18/crush",
                 "car/front18/front_structure/force", "car/left3/structure/force",
                 "car/left/structure/absorbed", "car/front_structure/force",
                 "car/front_structure/absorbed", "car/front/intrusion",
                 "car/left/intrusion_velocity", "car/beam2/force", "car/contact/force",
                 "car/tyres/f_y", "energy/contact", "energy/tyres", "momentum/l_z"):
        assert name in r.channels, name
        assert np.isfinite(r[name]).all(), name
    front = car.row("front")
    total = sum(r[f"car/{c.name}/front_structure/force"] for c in front)
    assert np.allclose(r["car/front_structure/force"], total)
    assert np.array_equal(r["car/cabin/x"], r["car/body/x"]), "the body mass is the body"
    crush = np.stack([r[f"car/{c.name}/crush"] for c in front], axis=1)
    assert np.array_equal(r["car/front/intrusion"], crush.max(axis=1))
    # J211: struck on the left front the car is pushed to its right and turned left
    k = int(np.argmax(r["car/contact/force"]))
    assert r["car/contact/f_x"][k] < 0, "the barrier pushes the car back (-x)"


def test_energy_error_raises_naming_the_terms() -> None:
    built = build(impact(Pole(offset=0.3), duration=0.03))
    with pytest.raises(SimulationError, match=r"energy balance error .* contact .* tyres"):
        run(built, energy_tolerance=0.0)
