"""The occupant laws of the C plugin (contact, retractor, friction, pulse field) against
mjcrash.laws.

As tests/test_plugin.py does for the vehicle laws: a body on a slide joint, held by a
joint spring and pushed by a motor with a random piecewise-linear force, carries one
plugin actuator; at every step the force the plugin wrote is laws.force at
(x_k, v_k, state_k, t_k) and the state after the step is laws.advance from x_k to
x_{k+1} with the clock at the step's end, bit for bit. The drive is checked to have
passed through every regime (loading, unloading, reloading, separation; slack,
pretensioner pull-in, both load-limiter stages), so that agreement means something.

The occupant laws also sit on spatial tendons and on site transmissions with a
refsite, where the plugin takes the length after the step to first order
(x0 + h * moment . qvel_new): checked against the same arithmetic here.
"""

from __future__ import annotations

import math
from collections.abc import Iterator

import mujoco
import numpy as np
import pytest

from mjcrash import laws
from mjcrash.engine.plugin import ensure_plugin_loaded

H = 1e-4  # s
NSTEP = 3000
KS = 1e5  # N/m, joint spring
MASS = 1.0  # kg
KNOT = 0.012  # s


@pytest.fixture(scope="module", autouse=True)
def _plugin() -> None:
    ensure_plugin_loaded()


class _Warnings:
    def __init__(self) -> None:
        self.messages: list[str] = []

    def __call__(self, message: str) -> None:
        self.messages.append(message)


@pytest.fixture
def mj_warnings() -> Iterator[_Warnings]:
    sink = _Warnings()
    previous = mujoco.get_mju_user_warning()
    mujoco.set_mju_user_warning(sink)
    try:
        yield sink
    finally:
        mujoco.set_mju_user_warning(previous)


def _attach(spec: mujoco.MjSpec, name: str, params: np.ndarray, trntype: mujoco.mjtTrn,
            target: str, *, refsite: str = "", gear: tuple[float, ...] = (1.0,)) -> None:
    spec.add_numeric(name=laws.NUMERIC_PREFIX + name, data=[float(v) for v in params])
    plugin = laws.plugin_name(params)
    spec.activate_plugin(plugin)
    pl = spec.add_plugin(name=f"inst_{name}", plugin_name=plugin, active=True)
    act = spec.add_actuator(name=name, trntype=trntype, target=target)
    if refsite:
        act.refsite = refsite
    act.gear[:len(gear)] = gear
    act.plugin = pl
    act.plugin.name = f"inst_{name}"
    act.plugin.active = True


def _slider(params: np.ndarray, transmission: str) -> mujoco.MjModel:
    """One 1 kg body on a slide joint x with a spring, a motor and the law on the joint
    (transmission "joint") or on a fixed tendon of coefficient 1 ("tendon")."""
    spec = mujoco.MjSpec()
    spec.option.timestep = H
    spec.option.gravity = [0.0, 0.0, 0.0]
    spec.activate_plugin(laws.PLUGIN_NAME)
    body = spec.worldbody.add_body(name="b")
    joint = body.add_joint(name="x", type=mujoco.mjtJoint.mjJNT_SLIDE, axis=[1, 0, 0])
    joint.stiffness[0] = KS
    joint.damping[0] = 2 * 0.15 * math.sqrt(KS * MASS)
    body.add_geom(type=mujoco.mjtGeom.mjGEOM_SPHERE, size=[0.05, 0, 0], mass=MASS,
                  contype=0, conaffinity=0)
    spec.add_actuator(name="motor", trntype=mujoco.mjtTrn.mjTRN_JOINT, target="x")
    if transmission == "tendon":
        ten = spec.add_tendon(name="t")
        ten.wrap_joint("x", 1.0)
        _attach(spec, "law", params, mujoco.mjtTrn.mjTRN_TENDON, "t")
    else:
        _attach(spec, "law", params, mujoco.mjtTrn.mjTRN_JOINT, "x")
    return spec.compile()


def _drive(rng: np.random.Generator, lo: float, hi: float) -> np.ndarray:
    """[NSTEP] motor force: random piecewise linear, static deflection in [lo, hi] m."""
    nknot = int(NSTEP * H / KNOT) + 2
    tk = np.arange(nknot) * KNOT
    level = rng.uniform(lo, hi, nknot)
    level[0] = 0.0
    return KS * np.interp(np.arange(NSTEP) * H, tk, level)


def _run_and_check(m: mujoco.MjModel, p: np.ndarray, drive: np.ndarray
                   ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Step the model under the drive; assert the plugin equals laws at every step.
    Returns x [NSTEP], F [NSTEP], state [NSTEP+1, NSTATE]."""
    d = mujoco.MjData(m)
    i = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_ACTUATOR, "law")
    adr = m.plugin_stateadr[m.actuator_plugin[i]]
    xs, fs, states = [], [], [np.zeros(laws.NSTATE)]
    for k in range(NSTEP):
        d.ctrl[0] = drive[k]
        s0 = [float(q) for q in d.plugin_state[adr:adr + laws.NSTATE]]
        t0 = float(d.time)
        mujoco.mj_step(m, d)
        x0, v0 = float(d.actuator_length[i]), float(d.actuator_velocity[i])
        got = -float(d.actuator_force[i])
        want = laws.force(p, x0, v0, s0, t0)
        assert got == want, (
            f"law {int(p[0])}: step {k}: force: plugin {got!r}, laws.force {want!r} "
            f"(x={x0!r}, v={v0!r}, state={s0})")
        x1 = float(d.qpos[0])  # the transmission length at the new qpos (coef, gear 1)
        want_s = laws.advance(p, x0, x1, H, s0, float(d.time))
        got_s = [float(q) for q in d.plugin_state[adr:adr + laws.NSTATE]]
        assert got_s == [float(q) for q in want_s], (
            f"law {int(p[0])}: step {k}: state after the step: plugin {got_s}, "
            f"laws.advance {want_s} (x0={x0!r}, x1={x1!r}, t1={float(d.time)!r})")
        xs.append(x0)
        fs.append(got)
        states.append(np.array(got_s))
    return np.array(xs), np.array(fs), np.array(states)


@pytest.mark.parametrize("transmission", ["joint", "tendon"])
def test_contact_law_matches_reference_every_step(transmission: str,
                                                  mj_warnings: _Warnings) -> None:
    rng = np.random.default_rng(11)
    p = laws.pack_contact(((0.0, 0.0), (0.01, 800.0), (0.03, 1500.0), (0.05, 4000.0)),
                          unloading_stiffness=4e5, unloading_exponent=2.0, gap=0.004,
                          loading_damping=300.0)
    x, f, st = _run_and_check(_slider(p, transmission), p, _drive(rng, -0.03, 0.08))
    dm = st[:-1, 0]
    regimes = {
        "separated (x < gap)": np.any(x < 0.004),
        "loading (x - gap >= d_m)": np.any((x - 0.004 >= dm) & (x > 0.004)),
        "unloading below d_m with force": np.any((x - 0.004 < dm) & (f > 0)),
        "beyond the permanent set, no force": np.any((x > 0.004) & (x - 0.004 < dm) & (f == 0)),
        "beyond the table": np.any(x - 0.004 > 0.05),
    }
    missed = [r for r, hit in regimes.items() if not hit]
    assert not missed, f"the drive never reached: {missed}"
    assert not mj_warnings.messages


@pytest.mark.parametrize("transmission", ["joint", "tendon"])
def test_retractor_law_matches_reference_every_step(transmission: str,
                                                    mj_warnings: _Warnings) -> None:
    """Slack, a pretensioner fired at 50 ms (up to 50 mm in 4 ms, at most 1 kN), a
    two-stage load limiter (3 kN to 6 mm of payout, then 1.5 kN) and webbing damping."""
    rng = np.random.default_rng(14)
    k = 2e5
    p = laws.pack_retractor(k, 0.01, fire_time=0.05, stroke=0.05, stroke_time=0.004,
                            pretension_force=1000.0, limit=3000.0, switch_payout=0.006,
                            limit2=1500.0, damping=2000.0)
    x, f, st = _run_and_check(_slider(p, transmission), p, _drive(rng, -0.05, 0.09))
    pay, pull = st[:, 0], st[:, 1]
    regimes = {
        "slack (no force)": np.any(f == 0),
        "taut but the damper cancels the spring (force 0)": np.any(
            (f == 0) & (x - 0.01 + st[:-1, 1] - st[:-1, 0] > 0)),
        "elastic below the limit": np.any((f > 0) & (f < 1500.0)),
        "pretensioner pulled in": pull[-1] > 0,
        "pull-in stopped at the pretension force": 0 < pull[-1] < 0.05,
        "stage 1 payout at 3 kN": np.any((pay[1:-1] > 0) & (pay[1:-1] < 0.006)
                                         & (f[1:] == 3000.0)),
        "stage 2 payout at 1.5 kN": pay[-1] > 0.006 and np.any(f == 1500.0),
    }
    missed = [r for r, hit in regimes.items() if not hit]
    assert not missed, f"the drive never reached: {missed}"
    assert np.all(np.diff(pay) >= 0) and np.all(np.diff(pull) >= 0), (
        "retractor: payout and pull-in must never decrease")
    assert not mj_warnings.messages


def test_retractor_branch_edges() -> None:
    """laws.advance and laws.force of the retractor exactly on its branch edges, against
    the formulas written out (binary fractions make every operation exact)."""
    k = 2.0**16
    f1, sw, f2 = 2.0**11, 2.0**-7, 2.0**10
    p = laws.pack_retractor(k, 2.0**-5, fire_time=2.0**-4, stroke=2.0**-7,
                            stroke_time=2.0**-8, pretension_force=2.0**8, limit=f1,
                            switch_payout=sw, limit2=f2)
    rest, fire, dur, h = 2.0**-5, 2.0**-4, 2.0**-8, 2.0**-13
    # slack: e <= 0 gives no force, e > 0 gives k e
    assert laws.force(p, rest, 0.0, [0.0, 0.0]) == 0.0
    assert laws.force(p, rest + 2.0**-12, 0.0, [0.0, 0.0]) == k * 2.0**-12
    # stage 1 limit reached exactly: no payout; beyond it: payout to F = f1
    e_lim = f1 / k
    assert laws.advance(p, rest, rest + e_lim, h, [0.0, 0.0]) == [0.0, 0.0]
    s = laws.advance(p, rest, rest + e_lim + 2.0**-10, h, [0.0, 0.0])
    assert s == [2.0**-10, 0.0]
    assert laws.force(p, rest + e_lim + 2.0**-10, 0.0, s) == f1
    # payout crossing the switch: continues at f2
    s = laws.advance(p, rest, rest + e_lim + sw + 2.0**-10, h, [0.0, 0.0])
    assert s == [rest + e_lim + sw + 2.0**-10 - rest - f2 / k, 0.0]
    assert laws.force(p, rest + e_lim + sw + 2.0**-10, 0.0, s) == f2
    # at the switch exactly the limit is already f2
    assert laws.retractor_limit(p, sw) == f2 and laws.retractor_limit(p, sw - 2.0**-20) == f1
    # pretensioner: nothing at t1 == fire, half the stroke half-way (slack belt)
    assert laws.advance(p, 0.0, 0.0, h, [0.0, 0.0], fire) == [0.0, 0.0]
    assert laws.advance(p, 0.0, 0.0, h, [0.0, 0.0], fire + dur / 2) == [0.0, 2.0**-8]
    # with the belt at its rest length the pull-in stops where k * pull = pretension force
    s = laws.advance(p, rest, rest, h, [0.0, 0.0], fire + dur)
    assert s == [0.0, 2.0**8 / k]
    assert laws.force(p, rest, 0.0, s) == 2.0**8
    # the spool keeps what it pulled in when the occupant pulls back on it
    assert laws.advance(p, rest, rest + 2.0**-9, h, s, fire + dur)[1] == s[1]
    # the last step that touches the window still pulls, the next one no longer
    assert laws.advance(p, 0.0, 0.0, h, [0.0, 0.0], fire + dur + h / 2)[1] == 2.0**-7
    assert laws.advance(p, 0.0, 0.0, h, [0.0, 0.0], fire + dur + h) == [0.0, 0.0]


def _spatial(params: np.ndarray, kind: str) -> tuple[mujoco.MjModel, int]:
    """A free ball; the law on a spatial tendon through a world site and the ball's site
    (kind "tendon"), or on the ball's site against a tilted refsite ("site")."""
    spec = mujoco.MjSpec()
    spec.option.timestep = H
    spec.option.gravity = [0.0, 0.0, 0.0]
    spec.activate_plugin(laws.PLUGIN_NAME)
    spec.worldbody.add_site(name="anchor", pos=[-0.4, 0.1, 0.2])
    spec.worldbody.add_site(name="via", pos=[-0.2, -0.1, 0.3])
    spec.worldbody.add_site(name="surface", pos=[0.1, 0.0, -0.05], euler=[0.3, -0.5, 0.2])
    body = spec.worldbody.add_body(name="ball", pos=[0.0, 0.0, 0.0])
    body.add_freejoint(name="free")
    body.add_geom(type=mujoco.mjtGeom.mjGEOM_SPHERE, size=[0.05, 0, 0], mass=2.0,
                  contype=0, conaffinity=0)
    body.add_site(name="point", pos=[0.02, 0.01, -0.03])
    if kind == "tendon":
        ten = spec.add_tendon(name="belt")
        for s in ("anchor", "via", "point"):
            ten.wrap_site(s)
        _attach(spec, "law", params, mujoco.mjtTrn.mjTRN_TENDON, "belt")
    else:
        _attach(spec, "law", params, mujoco.mjtTrn.mjTRN_SITE, "point", refsite="surface",
                gear=(0.0, 0.0, -1.0, 0.0, 0.0, 0.0))
    m = spec.compile()
    return m, mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_ACTUATOR, "law")


@pytest.mark.parametrize("kind", ["tendon", "site"])
def test_first_order_length_on_spatial_and_site_transmissions(kind: str,
                                                              mj_warnings: _Warnings) -> None:
    """The ball flies through the contact / pulls the belt taut; force and state follow
    laws with x1 = x0 + h * sum(moment_j * qvel_new_j), in the plugin's order."""
    if kind == "tendon":
        p = laws.pack_retractor(5e4, 0.0, limit=250.0)
    else:
        p = laws.pack_contact(((0.0, 0.0), (0.02, 500.0)), unloading_stiffness=1e5,
                              loading_damping=50.0)
    m, i = _spatial(p, kind)
    d = mujoco.MjData(m)
    mujoco.mj_forward(m, d)
    if kind == "tendon":
        p[2] = float(d.actuator_length[i]) + 0.002  # 2 mm slack
        m.numeric_data[:] = p
        d.qvel[:6] = [1.5, 0.2, -0.4, 3.0, -2.0, 1.0]
    else:
        d.qvel[:6] = [0.5, 0.3, -2.0, 4.0, 1.0, -3.0]
    adr = m.plugin_stateadr[m.actuator_plugin[i]]
    forces = []
    for k in range(1500):
        s0 = [float(q) for q in d.plugin_state[adr:adr + laws.NSTATE]]
        t0 = float(d.time)
        mujoco.mj_step(m, d)
        x0, v0 = float(d.actuator_length[i]), float(d.actuator_velocity[i])
        got = -float(d.actuator_force[i])
        tol = H * v0 if v0 > 0.0 else 0.0  # the plugin's loading tolerance off a joint
        assert got == laws.force(p, x0, v0, s0, t0, tol), f"{kind}: step {k}: force"
        rate = 0.0
        out = m.actuator_outadr[i]
        for j in range(d.moment_rowadr[out], d.moment_rowadr[out] + d.moment_rownnz[out]):
            rate += float(d.actuator_moment[j]) * float(d.qvel[d.moment_colind[j]])
        want = laws.advance(p, x0, x0 + H * rate, H, s0, float(d.time))
        got_s = [float(q) for q in d.plugin_state[adr:adr + laws.NSTATE]]
        assert got_s == pytest.approx(want, rel=1e-14, abs=1e-17), (
            f"{kind}: step {k}: state after the step: plugin {got_s}, laws {want}")
        forces.append(got)
    assert max(forces) > 0, f"{kind}: the law never engaged"
    if kind == "tendon":
        assert d.plugin_state[adr] > 0, "tendon: the load limiter never paid out"
    assert not mj_warnings.messages


def test_site_contact_damps_on_every_loading_step(mj_warnings: _Warnings) -> None:
    """A ball driven into a site contact by a constant force loads it monotonically: its
    loading damper acts on every step of that loading, F = F_load(x) + c v or, when
    the first-order d_m is a hair above the exact length, the unloading line at x plus
    c v. (With the exact comparison x - gap >= d_m the damper was off on about half
    those steps: d_m is x0 + h J qvel, which the next exact length misses by rounding.)"""
    c = 50.0
    p = laws.pack_contact(((0.0, 0.0), (0.02, 500.0), (0.2, 2000.0)), unloading_stiffness=1e5,
                          loading_damping=c)
    m, i = _spatial(p, "site")
    d = mujoco.MjData(m)
    mujoco.mj_forward(m, d)
    adr = m.plugin_stateadr[m.actuator_plugin[i]]
    # push the ball along the surface's inward normal (gear (0, 0, -1) in the refsite
    # frame) with a constant force: a steady, monotonic loading
    rot = d.site_xmat[mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SITE, "surface")].reshape(3, 3)
    inward = -rot[:, 2]
    d.qvel[:3] = 1.0 * inward
    loading, damped = 0, 0
    for _ in range(300):
        d.xfrc_applied[1, :3] = 400.0 * inward
        s0 = float(d.plugin_state[adr])
        mujoco.mj_step(m, d)
        x0, v0 = float(d.actuator_length[i]), float(d.actuator_velocity[i])
        if x0 <= 1e-4 or v0 <= 1e-3:
            continue
        loading += 1
        f = -float(d.actuator_force[i])
        elastic = float(laws.crush_loading(p, x0)) if x0 >= s0 else laws.force(p, x0, 0.0, [s0, 0])
        damped += f - elastic == pytest.approx(c * v0, rel=1e-9)
    assert loading > 100, f"the ball loaded the contact on {loading} steps only"
    assert damped == loading, f"loading damper on {damped} of {loading} loading steps"
    assert not mj_warnings.messages


def test_old_laws_still_refuse_spatial_tendons() -> None:
    p = laws.pack_contact(((0.0, 0.0), (0.02, 500.0)), unloading_stiffness=1e5)
    p[0] = laws.CRUSH
    with pytest.raises(ValueError, match="fixed tendon"):
        _spatial(p, "tendon")


def _sliding_block(mu: float, v_eps: float) -> tuple[mujoco.MjModel, dict[str, int]]:
    """A 1 kg block on slides x, y, z; a contact law pushes it up out of the floor
    z < 0 (joint z, gear -1: x = -z), friction along x and y (twins of each other);
    motors on every slide."""
    spec = mujoco.MjSpec()
    spec.option.timestep = H
    spec.option.gravity = [0.0, 0.0, 0.0]
    spec.activate_plugin(laws.PLUGIN_NAME)
    body = spec.worldbody.add_body(name="b")
    for ax, axis in (("x", [1, 0, 0]), ("y", [0, 1, 0]), ("z", [0, 0, 1])):
        body.add_joint(name=ax, type=mujoco.mjtJoint.mjJNT_SLIDE, axis=axis)
    body.add_geom(type=mujoco.mjtGeom.mjGEOM_SPHERE, size=[0.05, 0, 0], mass=MASS,
                  contype=0, conaffinity=0)
    normal = laws.pack_contact(((0.0, 0.0), (0.01, 500.0), (0.03, 3000.0)),
                               unloading_stiffness=4e5, loading_damping=100.0)
    _attach(spec, "normal", normal, mujoco.mjtTrn.mjTRN_JOINT, "z", gear=(-1.0,))
    _attach(spec, "fx", laws.pack_friction(0, 2, mu, v_eps), mujoco.mjtTrn.mjTRN_JOINT, "x")
    _attach(spec, "fy", laws.pack_friction(0, 1, mu, v_eps), mujoco.mjtTrn.mjTRN_JOINT, "y")
    for ax in "xyz":
        spec.add_actuator(name=f"motor_{ax}", trntype=mujoco.mjtTrn.mjTRN_JOINT, target=ax)
    m = spec.compile()
    ids = {n: mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_ACTUATOR, n) for n in ("normal", "fx", "fy")}
    assert ids == {"normal": 0, "fx": 1, "fy": 2}
    return m, ids


def test_friction_law_matches_reference_every_step(mj_warnings: _Warnings) -> None:
    """Friction = mu F_n tanh(|s| / v_eps) v / |s| with F_n the contact's force at the
    same state and |s| over both tangents; the drive slides, sticks, lifts off."""
    rng = np.random.default_rng(21)
    mu, v_eps = 0.4, 0.05
    m, _ids = _sliding_block(mu, v_eps)
    d = mujoco.MjData(m)
    pn = m.numeric_data[m.numeric_adr[0]:m.numeric_adr[0] + m.numeric_size[0]].copy()
    pfx = laws.pack_friction(0, 2, mu, v_eps)
    nstate = m.plugin_stateadr[m.actuator_plugin[0]]
    drive = np.stack([_drive(rng, -0.02, 0.02) / KS * 300.0, _drive(rng, -0.02, 0.02) / KS * 300.0,
                      _drive(rng, -0.03, 0.01) / KS * 8e4], axis=1)
    regimes = {"sliding": False, "nearly stuck": False, "lifted off": False}
    for k in range(NSTEP):
        d.ctrl[3:6] = drive[k]
        s0 = [float(q) for q in d.plugin_state[nstate:nstate + laws.NSTATE]]
        t0 = float(d.time)
        mujoco.mj_step(m, d)
        xn, vn = float(d.actuator_length[0]), float(d.actuator_velocity[0])
        fn = laws.force(pn, xn, vn, s0, t0)
        vx, vy = float(d.actuator_velocity[1]), float(d.actuator_velocity[2])
        want = laws.friction_force(pfx, fn, vx, vy)
        got = -float(d.actuator_force[1])
        assert got == want, f"friction x, step {k}: plugin {got!r}, laws {want!r}"
        assert -float(d.actuator_force[2]) == laws.friction_force(pfx, fn, vy, vx), (
            f"friction y, step {k}")
        speed = math.hypot(vx, vy)
        regimes["sliding"] |= fn > 0 and speed > 3 * v_eps
        regimes["nearly stuck"] |= fn > 0 and 0 < speed < 0.2 * v_eps
        regimes["lifted off"] |= fn == 0 and speed > 0
    missed = [r for r, hit in regimes.items() if not hit]
    assert not missed, f"the drive never reached: {missed}"
    assert not mj_warnings.messages


def test_friction_partner_must_be_a_contact_law() -> None:
    spec = mujoco.MjSpec()
    spec.activate_plugin(laws.PLUGIN_NAME)
    body = spec.worldbody.add_body(name="b")
    body.add_joint(name="x", type=mujoco.mjtJoint.mjJNT_SLIDE, axis=[1, 0, 0])
    body.add_geom(type=mujoco.mjtGeom.mjGEOM_SPHERE, size=[0.05, 0, 0], mass=1.0)
    _attach(spec, "stop", laws.pack_retractor(1e3, 0.1), mujoco.mjtTrn.mjTRN_JOINT, "x")
    _attach(spec, "slip", laws.pack_friction(0, -1, 0.3, 0.1), mujoco.mjtTrn.mjTRN_JOINT, "x")
    with pytest.raises(ValueError, match="slip.*not a contact law"):
        spec.compile()


def test_pulse_field_is_m_a_on_every_body() -> None:
    """qfrc_passive of a pulse_field law = sum over bodies of m_b a(t) J_b^T dir (the
    bodies' centre-of-mass Jacobians), at random states of a 3-body chain."""
    from mjcrash.model import TablePulse

    spec = mujoco.MjSpec()
    spec.option.gravity = [0.0, 0.0, 0.0]
    spec.activate_plugin(laws.PLUGIN_NAME)
    parent = spec.worldbody
    for i, (mass, axis) in enumerate(((3.0, [0, 1, 0]), (1.5, [1, 0, 0]), (0.7, [0, 0, 1]))):
        parent = parent.add_body(name=f"b{i}", pos=[0.1, 0.05 * i, 0.2])
        parent.add_joint(name=f"j{i}", type=mujoco.mjtJoint.mjJNT_HINGE, axis=axis)
        parent.add_joint(name=f"s{i}", type=mujoco.mjtJoint.mjJNT_SLIDE, axis=[1, 1, 0])
        parent.add_geom(type=mujoco.mjtGeom.mjGEOM_BOX, size=[0.1, 0.05, 0.02],
                        pos=[0.05, 0.02, -0.03], mass=mass)
    pulse = TablePulse(time=(0.0, 0.05, 0.1), accel=(0.0, 300.0, 100.0))
    direction = (0.6, 0.0, 0.8)
    p = laws.pack_pulse_field(pulse, direction)
    _attach(spec, "pulse", p, mujoco.mjtTrn.mjTRN_JOINT, "j0", gear=(0.0,))
    m = spec.compile()
    d = mujoco.MjData(m)
    rng = np.random.default_rng(5)
    for t in (0.0, 0.013, 0.05, 0.077, 0.2):
        d.qpos[:] = rng.normal(0.0, 0.5, m.nq)
        d.time = t
        mujoco.mj_forward(m, d)
        a = laws.pulse_field_accel(p, t)
        want = np.zeros(m.nv)
        for b in range(1, m.nbody):
            jac = np.zeros((3, m.nv))
            mujoco.mj_jacBodyCom(m, d, jac, None, b)
            want += m.body_mass[b] * a * jac.T @ np.array(direction)
        np.testing.assert_allclose(d.qfrc_passive, want, rtol=1e-12, atol=1e-12 * (1 + abs(a)),
                                   err_msg=f"pulse field at t = {t}")
        assert float(d.actuator_force[0]) == a, "the field's actuator shows a(t)"
        assert np.all(d.qfrc_actuator == 0.0), "gear 0: the actuator itself adds no force"


@pytest.mark.parametrize("law,wrong", [("pulse_field", laws.PLUGIN_NAME),
                                       ("crush", laws.FIELD_PLUGIN_NAME)])
def test_a_law_on_the_other_plugin_is_refused(law: str, wrong: str) -> None:
    """The pulse field's passive force needs the plugin with the passive capability
    (mjcrash.field); every other law runs on mjcrash.element: a law on the other one
    fails to compile, naming the actuator and the plugin it belongs on."""
    from mjcrash.model import Crush, TablePulse

    if law == "pulse_field":
        p = laws.pack_pulse_field(TablePulse(time=(0.0, 0.1), accel=(100.0, 100.0)),
                                  (1.0, 0.0, 0.0))
    else:
        p = laws.pack(Crush(name="c", front="barrier", rear="m", loading=((0.0, 0.0),
                            (0.1, 1e4)), unloading_stiffness=1e6))
    spec = mujoco.MjSpec()
    spec.worldbody.add_body(name="b").add_joint(name="x", type=mujoco.mjtJoint.mjJNT_SLIDE)
    spec.body("b").add_geom(type=mujoco.mjtGeom.mjGEOM_SPHERE, size=[0.1, 0, 0], mass=1.0)
    spec.activate_plugin(wrong)
    spec.add_numeric(name=laws.NUMERIC_PREFIX + "el", data=[float(v) for v in p])
    pl = spec.add_plugin(name="inst_el", plugin_name=wrong, active=True)
    act = spec.add_actuator(name="el", trntype=mujoco.mjtTrn.mjTRN_JOINT, target="x")
    act.plugin = pl
    act.plugin.name = "inst_el"
    act.plugin.active = True
    right = laws.plugin_name(p)
    with pytest.raises(ValueError, match=f"actuator 'el': law {int(p[0])} belongs on plugin "
                                         f"'{right}', not '{wrong}'"):
        spec.compile()
