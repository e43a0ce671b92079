"""The front wheel lumps (mjcrash.model.wheel): off, they leave the model as it was; on,
they stay clear of a shallow full-width crush and engage in a small overlap, where their
law's work and their motion enter the ledger; mirror symmetry, the law's curve,
momentum and kinetic energy against MuJoCo, and the errors of bad input."""

from __future__ import annotations

import math
from dataclasses import replace

import mujoco
import numpy as np
import pytest

from mjcrash import laws, scenes
from mjcrash.engine import BuiltModel3D, build, record, simulate, vehicle_kinematics
from mjcrash.engine.ledger import ENERGY_TOLERANCE
from mjcrash.io import scenefile
from mjcrash.metrics import metrics
from mjcrash.model import (
    BarrierImpact3D,
    OffsetBarrier,
    RigidWall,
    Vehicle3D,
    VehicleImpact3D,
    Wheel,
)
from mjcrash.model.wheel import FREE_RAMP, wheel_law

SMALL = scenes.load("small_overlap_64kph")  # its car carries the default wheels
CAR = SMALL.vehicle
BARE = replace(CAR, wheel=None)
WALL_CAR = scenes.load("wall_3d_56kph").vehicle  # no wheels


@pytest.fixture(scope="module")
def small_runs():
    """(with wheels, without) results of the built-in small-overlap scene."""
    return simulate(SMALL), simulate(replace(SMALL, vehicle=BARE))


def test_the_builtin_small_overlap_car_has_the_default_wheels() -> None:
    assert CAR.wheel == Wheel(), "the scene's [vehicle.planar.wheel] gives the defaults"
    left, right = CAR.wheels
    assert (left.name, right.name) == ("wheel0", "wheel1")
    x_axle = CAR.tyres[0][0]
    assert left.centre == (x_axle, 0.5 * CAR.track_m)
    assert right.centre == (x_axle, -0.5 * CAR.track_m)
    # the body gives up the wheels' mass: the vehicle's mass is unchanged
    assert BARE.body_share - CAR.body_share == pytest.approx(2 * Wheel().mass, rel=1e-12)
    assert CAR.total_mass == BARE.total_mass


def test_mass_zero_is_the_model_without_wheels() -> None:
    """Wheel(mass=0) builds the very model of no wheel (the golden records hold it for
    every built-in scene but the small overlap, which turns the wheels on)."""
    off = build(replace(SMALL, vehicle=replace(CAR, wheel=Wheel(mass=0.0))))
    bare = build(replace(SMALL, vehicle=BARE))
    assert off.to_xml() == bare.to_xml(), "the same MJCF"
    assert off.timestep == bare.timestep and off.omega_max == bare.omega_max


def test_a_shallow_full_width_crush_never_touches_the_wheels() -> None:
    """20 km/h into a full-width wall: the front crushes 0.17 m, the tyres' fronts lie
    0.67 m behind the front face: no contact ever involves a wheel, and the run is the
    one without wheels but for the wheels' seat. A wheel sits on its slide's forward
    limit, a soft constraint (time constant tau = 1 / omega_max, 1 ms) that lags the body
    by about tau where the pulse changes: the wheels' 3.4 % of the mass (50 of 1490 kg)
    moves up to a pulse-time tau / T (1 ms in 100 ms) later, so the integral results
    (delta-V, crush, peak deceleration, absorbed energy) agree to 3.4 % x 1 % x a few,
    1e-3; the rebound velocity, a small difference of large ones, to 1e-3 of the delta-V."""
    sc0 = BarrierImpact3D(vehicle=WALL_CAR, barrier=RigidWall(), speed=20 / 3.6, duration=0.12)
    sc1 = replace(sc0, vehicle=replace(WALL_CAR, wheel=Wheel()))
    built = build(sc1)
    assert isinstance(built, BuiltModel3D)
    (vs,) = built.vehicles
    wheel_geoms = {w.geom for w in vs.wheels}
    assert len(wheel_geoms) == 2
    m = built.model
    d = mujoco.MjData(m)
    mujoco.mj_resetDataKeyframe(m, d, 0)
    touched = 0
    for _ in range(built.nsteps):
        mujoco.mj_step(m, d)
        touched += sum(1 for c in d.contact[:d.ncon] if {c.geom1, c.geom2} & wheel_geoms)
    assert touched == 0, f"{touched} contacts with a wheel"
    r0, r1 = simulate(sc0), simulate(sc1)
    assert r1.timestep == r0.timestep, "the wheels' stops do not set the timestep"
    m0, m1 = metrics(r0).vehicles[0], metrics(r1).vehicles[0]
    for name in ("delta_v", "dynamic_crush", "peak_deceleration"):
        a, b = getattr(m0, name), getattr(m1, name)
        assert b == pytest.approx(a, rel=1e-3), f"{name}: with wheels {b:.9g}, without {a:.9g}"
    assert abs(m1.rebound_velocity - m0.rebound_velocity) < 1e-3 * m0.delta_v, "rebound"
    a, b = r0["energy/absorbed"][-1], r1["energy/absorbed"][-1]
    assert b == pytest.approx(a, rel=1e-3), f"absorbed: with wheels {b:.9g} J, without {a:.9g} J"
    for j in (0, 1):  # the seat's lag: a fraction of a millimetre, a few % of the free force
        assert r1[f"car/wheel{j}/travel"].max() < 0.05 * FREE_RAMP, f"wheel{j} travel"
        assert r1[f"car/wheel{j}/stop/force"].max() < 0.05 * Wheel().free_force, f"wheel{j} force"


def test_the_small_overlap_engages_the_struck_wheel_and_the_ledger_closes(small_runs) -> None:
    r, bare = small_runs
    w = Wheel()
    travel, force = r["car/wheel0/travel"], r["car/wheel0/stop/force"]
    assert travel.max() > w.free_travel, f"the left wheel reaches its stop: {travel.max():.4g} m"
    assert force.max() > 5 * w.free_force, f"and loads it: {force.max():.4g} N"
    assert r["car/wheel1/travel"].max() < 0.2 * FREE_RAMP, "the right wheel stays (barely moves)"
    absorbed = r["car/wheel0/stop/absorbed"][-1]
    # the wheel's work and motion are terms of the ledger: the balance closes to far less
    # than the wheel's absorbed energy or its initial kinetic energy
    ke_wheel = 0.5 * w.mass * SMALL.speed ** 2
    worst = np.abs(r["energy/balance"]).max()
    assert r.energy_error < ENERGY_TOLERANCE, f"energy error {r.energy_error:.3g}"
    assert worst < 0.05 * min(absorbed, ke_wheel), \
        f"balance {worst:.4g} J vs wheel absorbed {absorbed:.4g} J, kinetic {ke_wheel:.4g} J"
    # the stiff path raises the pulse and the sideways velocity change
    dv = lambda res: math.hypot(res["car/body/delta_v_x"][-1], res["car/body/delta_v_y"][-1])  # noqa: E731
    assert -r["car/body/a_x"].min() > 1.1 * -bare["car/body/a_x"].min(), "peak pulse"
    assert abs(r["car/body/delta_v_y"][-1]) > abs(bare["car/body/delta_v_y"][-1]), "sideways"
    assert dv(r) == pytest.approx(dv(bare), rel=0.05), "the resultant delta-V moves little"


def test_the_wheel_law_follows_its_curve(small_runs) -> None:
    """Where the struck wheel loads (its travel at its largest so far) the law's force is
    its loading curve at that travel (the plugin's force at the step's start, from the
    same tendon length: to rounding)."""
    r, _ = small_runs
    d, f = r["car/wheel0/stop/deflection"], r["car/wheel0/stop/force"]
    law = wheel_law(Wheel(), "wheel0", "cabin")
    curve = laws.crush_loading(laws.pack(law), np.maximum(d, 0.0))
    loading = (d >= np.maximum.accumulate(d)) & (d > 0.0)
    assert loading.sum() > 100, "the wheel loads over many samples"
    err = np.abs(f[loading] - curve[loading]).max()
    assert err <= 1e-9 * curve.max(), f"force off the loading curve by {err:.3g} N"
    assert d[-1] == pytest.approx(r["car/wheel0/travel"][-1], abs=1e-12), "deflection = travel"
    assert r["car/wheel0/set"][-1] > Wheel().free_travel, "the wheel stays driven back"


def test_mirrored_small_overlaps_give_mirrored_wheels_and_yaw() -> None:
    """Left and right 25 % overlaps at 64 km/h: the wheels swap (wheel0 left, wheel1
    right) and the yaw changes sign, to the tolerance of the other mirror tests (1e-6
    of the largest value: the model is mirror-symmetric but for rounding)."""
    runs = [simulate(replace(SMALL, barrier=OffsetBarrier(overlap=0.25, side=side),
                             duration=0.12)) for side in ("left", "right")]
    rl, rr = runs
    tol = 1e-6
    mirrored = lambda a, b: np.abs(a - b).max() <= tol * np.abs(a).max() + 1e-9  # noqa: E731
    assert rl["car/wheel0/travel"].max() > Wheel().free_travel, "the struck wheel engages"
    assert mirrored(rl["car/wheel0/travel"], rr["car/wheel1/travel"]), "struck wheel"
    assert mirrored(rl["car/wheel1/travel"], rr["car/wheel0/travel"]), "far wheel"
    assert mirrored(rl["car/wheel0/stop/force"], rr["car/wheel1/stop/force"]), "wheel force"
    assert mirrored(rl["car/body/yaw"], -rr["car/body/yaw"]), "yaw"
    assert mirrored(rl["car/body/y"], -rr["car/body/y"]), "lateral motion"


def test_vehicle_to_vehicle_with_wheels_conserves_momentum() -> None:
    """Two small-overlap cars head on, 25 % overlap at 56 km/h each, no tyre friction:
    contact and laws are internal, so the momentum stays its initial value (to the
    momentum channels' O(h) evaluation, 1e-6 of the momentum scale, as in
    test_simulate3d), while the wheels engage."""
    other = replace(CAR, vehicle=replace(CAR.vehicle, name="other"))
    sc = VehicleImpact3D(vehicle_a=CAR, vehicle_b=other, speed_a=56 / 3.6, speed_b=56 / 3.6,
                         overlap=0.25, overlap_side="left", ground_friction=0.0,
                         duration=0.12)
    r = simulate(sc)
    engaged = max(r[f"{v}/wheel{j}/travel"].max() for v in ("car", "other") for j in (0, 1))
    assert engaged > Wheel().free_travel, f"a wheel reaches its stop ({engaged:.4g} m)"
    ma, mb = (v.total_mass for v in sc.vehicles3d)
    p0 = ma * np.array(sc.velocity_a) + mb * np.array(sc.velocity_b)
    scale = ma * sc.speed_a + mb * sc.speed_b
    for k, p in (("momentum/p_x", p0[0]), ("momentum/p_y", p0[1])):
        drift = np.abs(r[k] - p).max()
        assert drift < 1e-6 * scale, f"{k} drifts by {drift:.3g} kg m/s"
    lz = r["momentum/l_z"]
    assert np.abs(lz - lz[0]).max() < 5e-5 * scale, "angular momentum drifts"
    assert r.energy_error < ENERGY_TOLERANCE


def test_wheel_kinematics_match_mujoco() -> None:
    """The ledger's kinetic energy and momentum count the wheels as MuJoCo does: at steps
    where the struck wheel moves, against qvel' M qvel / 2 and the bodies' momenta."""
    built = build(SMALL)
    assert isinstance(built, BuiltModel3D)
    steps = record(built)
    m = built.model
    d = mujoco.MjData(m)
    (vs,) = built.vehicles
    wheel = vs.wheels[0]
    n = min(len(steps.qpos), len(steps.qvel))
    moving = np.flatnonzero(np.abs(steps.qvel[:n, wheel.dof]) > 1.0)
    assert len(moving), "the struck wheel moves relative to the body"
    for k in moving[[0, len(moving) // 2, -1]]:
        d.qpos[:] = steps.qpos[k]
        d.qvel[:] = steps.qvel[k]
        mujoco.mj_forward(m, d)
        mass = np.zeros((m.nv, m.nv))
        mujoco.mj_fullM(m, d, mass)
        kin = vehicle_kinematics(vs, steps.qpos[k:k + 1], steps.qvel[k:k + 1])
        ke = 0.5 * d.qvel @ mass @ d.qvel
        assert kin.kinetic[0] == pytest.approx(ke, rel=1e-12), f"kinetic energy, step {k}"
        jac = np.zeros((3, m.nv))
        p = np.zeros(3)
        for body in range(1, m.nbody):
            mujoco.mj_jacBodyCom(m, d, jac, None, body)
            p += m.body_mass[body] * (jac @ d.qvel)
        assert kin.momentum[0] == pytest.approx(p[:2], rel=1e-12, abs=1e-9), f"momentum, step {k}"


@pytest.mark.parametrize("kwargs,match", [
    ({"mass": -25.0}, r"Wheel\.mass = -25\.0: must be >= 0"),
    ({"radius": 0.0}, r"Wheel\.radius = 0\.0: must be > 0"),
    ({"width": -0.2}, r"Wheel\.width = -0\.2: must be > 0"),
    ({"width": 0.7}, r"Wheel\.width = 0\.7: must not exceed the tyre's diameter 0\.66 m"),
    ({"free_travel": 0.01}, r"Wheel\.free_travel = 0\.01: must be more than the free force's "
                            r"ramp 0\.02 m"),
    ({"free_force": -1.0}, r"Wheel\.free_force = -1\.0: must be > 0"),
    ({"stop_stiffness": float("nan")}, r"Wheel\.stop_stiffness = nan: must be finite"),
    ({"travel": 0.16}, r"Wheel\.travel = 0\.16: must be more than free_travel \+ 0\.02 m"),
    ({"unloading": 0.5}, r"Wheel\.unloading = 0\.5: must be >= 1"),
    ({"mass": True}, r"Wheel\.mass = True: must be a number"),
])
def test_bad_wheels_are_refused_by_name(kwargs, match: str) -> None:
    with pytest.raises(ValueError, match=match):
        Wheel(**kwargs)


def test_a_wheel_that_does_not_fit_the_vehicle_is_refused() -> None:
    with pytest.raises(ValueError, match=r"wheel\.width = 0\.3: the tyre must lie inside the "
                                         r"outline"):
        replace(CAR, wheel=Wheel(width=0.3))
    with pytest.raises(ValueError, match=r"wheel\.radius = 1\.1: the tyre must lie behind the "
                                         r"front face"):
        replace(CAR, wheel=Wheel(radius=1.1, free_travel=0.15))
    with pytest.raises(ValueError, match=r"Vehicle3D\('car'\)\.wheel = 'big': must be a Wheel"):
        Vehicle3D(vehicle=CAR.vehicle, wheel="big")  # type: ignore[arg-type]


def test_scene_files_read_and_write_the_wheel() -> None:
    text = scenefile.dumps(SMALL)
    assert "[vehicle.planar.wheel]" in text
    assert scenefile.loads(text) == SMALL
    assert "[vehicle.planar.wheel]" not in scenefile.dumps(replace(SMALL, vehicle=BARE))
    bad = text.replace("[vehicle.planar.wheel]\nmass = 25.0", "[vehicle.planar.wheel]\nmass = -3")
    assert bad != text
    with pytest.raises(ValueError, match=r"vehicle\[0\]\.planar\.wheel: Wheel\.mass = -3\.0?: "
                                         r"must be >= 0"):
        scenefile.loads(bad, "bad.toml")
    typo = text.replace("[vehicle.planar.wheel]\n", "[vehicle.planar.wheel]\nmas = 3\n")
    with pytest.raises(ValueError, match=r"wheel\.mas = 3: unknown key.*did you mean 'mass'"):
        scenefile.loads(typo, "typo.toml")
