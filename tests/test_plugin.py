"""The C plugin ``mjcrash.element`` against the numpy reference laws (mjcrash.laws).

Small MjSpec models (one or two masses on slide joints along x, held by joint springs
and pushed around by plain motor actuators with random controls) carry one plugin
actuator per element, on a fixed tendon whose length is x = u_rear - u_front (or
u_rear alone). Every step of every run is checked: the force the plugin wrote at the
start of step k is laws.force at (x_k, v_k, state before step k, t_k), and the state
after step k is laws.advance from x_k to x_{k+1}. The randomised drive is checked to
have passed through every regime of each law (loading, unloading, reloading,
separation, re-contact, payout, ...), so that agreement means something.

Also: mj_getState/mj_setState mid-run, init failures, and the hysteresis of the crush
law itself against its closed form.
"""

from __future__ import annotations

import dataclasses
import itertools
import math
import zlib
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass, field

import mujoco
import mujoco.batch
import numpy as np
import pytest

from mjcrash import laws
from mjcrash.engine import ensure_plugin_loaded, plugin_path
from mjcrash.model import (
    Belt,
    Crush,
    HalfSinePulse,
    Kelvin,
    Maxwell,
    SeriesSolid,
    SinePulse,
    StandardSolid,
    TablePulse,
    TeswPulse,
)
from mjcrash.model.outline import CellCrush

H = 1e-4  # s, timestep
NSTEP = 3000  # steps per run (0.3 s)
MASS = 1.0  # kg, every body
KS = 1e5  # N/m, joint spring holding each body near its origin
CS = 2 * 0.15 * math.sqrt(KS * MASS)  # N s/m, joint damping (15 % of critical)
SCALE = 0.05  # m, deflection scale of the laws and of the drive
KNOT = 0.012  # s, spacing of the random drive's knots
NSIM = 3  # per-case models run side by side in one batch

RTOL = 1e-12
FORCE_ATOL = 1e-9  # N
STATE_ATOL = 1e-15  # m

STATE = mujoco.mjtState


@pytest.fixture(scope="module", autouse=True)
def _plugin() -> None:
    ensure_plugin_loaded()


class _Warnings:
    """MuJoCo warnings (mju_warning) captured while a test runs."""

    def __init__(self) -> None:
        self.messages: list[str] = []

    def __call__(self, message: str) -> None:
        self.messages.append(message)


@pytest.fixture
def mj_warnings() -> Iterator[_Warnings]:
    """Capture MuJoCo's warnings; a test that does not expect any fails on them."""
    sink = _Warnings()
    previous = mujoco.get_mju_user_warning()
    mujoco.set_mju_user_warning(sink)
    try:
        yield sink
    finally:
        mujoco.set_mju_user_warning(previous)


# ---------------------------------------------------------------------------------
# model building


@dataclass
class Slot:
    """One plugin actuator in a test model.

    topology: "one" (tendon x = u_rear), "two" (x = u_rear - u_front) or "joint"
    (joint transmission on the rear mass's slide joint, as the sled pulse uses).
    """

    name: str
    params: np.ndarray
    topology: str = "two"
    gear: float = 1.0
    plugin_first: bool = False  # add the plugin actuator before the slot's motors
    numeric: bool = True  # write the parameter numeric (False: an init failure)


@dataclass
class Built:
    model: mujoco.MjModel
    spec: mujoco.MjSpec
    slots: list[Slot]
    act: dict[str, int] = field(default_factory=dict)  # plugin actuator ids by name
    motors: list[tuple[int, str, str]] = field(default_factory=list)  # (id, slot, end)


def _body(spec: mujoco.MjSpec, name: str, y: float) -> str:
    body = spec.worldbody.add_body(name=name, pos=[0.0, y, 0.0])
    joint = body.add_joint(name=f"{name}_x", type=mujoco.mjtJoint.mjJNT_SLIDE, axis=[1, 0, 0])
    joint.stiffness[0] = KS
    joint.damping[0] = CS
    body.add_geom(type=mujoco.mjtGeom.mjGEOM_SPHERE, size=[0.05, 0, 0], mass=MASS,
                  contype=0, conaffinity=0)
    return f"{name}_x"


def make_spec(slots: Sequence[Slot]) -> tuple[mujoco.MjSpec, list[tuple[str, str]]]:
    """The spec of a model holding the slots; also the motors as (slot, end) in order."""
    spec = mujoco.MjSpec()
    spec.option.timestep = H
    spec.option.gravity = [0.0, 0.0, 0.0]
    spec.option.integrator = mujoco.mjtIntegrator.mjINT_EULER
    spec.activate_plugin(laws.PLUGIN_NAME)
    motors: list[tuple[str, str]] = []
    for j, slot in enumerate(slots):
        rear = _body(spec, f"{slot.name}_rear", 0.3 * j)
        ends = [("rear", rear)]
        if slot.topology == "two":
            ends.append(("front", _body(spec, f"{slot.name}_front", 0.3 * j + 0.1)))
        target, trn = rear, mujoco.mjtTrn.mjTRN_JOINT
        if slot.topology in ("one", "two"):
            tendon = spec.add_tendon(name=f"{slot.name}_ten")
            tendon.wrap_joint(rear, 1.0)
            if slot.topology == "two":
                tendon.wrap_joint(ends[1][1], -1.0)
            target, trn = f"{slot.name}_ten", mujoco.mjtTrn.mjTRN_TENDON
        if slot.numeric:
            spec.add_numeric(name=laws.NUMERIC_PREFIX + slot.name,
                             data=[float(v) for v in slot.params])

        def add_plugin_actuator(slot: Slot = slot, target: str = target,
                                trn: mujoco.mjtTrn = trn) -> None:
            inst = f"inst_{slot.name}"
            pl = spec.add_plugin(name=inst, plugin_name=laws.PLUGIN_NAME, active=True)
            act = spec.add_actuator(name=slot.name, trntype=trn, target=target)
            act.gear[0] = slot.gear
            act.plugin = pl
            act.plugin.name = inst
            act.plugin.active = True

        if slot.plugin_first:
            add_plugin_actuator()
        for end, joint in ends:
            spec.add_actuator(name=f"{slot.name}_motor_{end}",
                              trntype=mujoco.mjtTrn.mjTRN_JOINT, target=joint)
            motors.append((slot.name, end))
        if not slot.plugin_first:
            add_plugin_actuator()
    return spec, motors


def build(slots: Sequence[Slot]) -> Built:
    spec, motors = make_spec(slots)
    model = spec.compile()
    built = Built(model, spec, list(slots))
    for slot in slots:
        built.act[slot.name] = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_ACTUATOR, slot.name)
    for name, end in motors:
        i = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_ACTUATOR, f"{name}_motor_{end}")
        built.motors.append((i, name, end))
    return built


def random_controls(rng: np.random.Generator, built: Built, nstep: int,
                    rear: tuple[float, float] = (-1.5, 4.0)) -> np.ndarray:
    """(nstep, nu) controls: each motor follows a random piecewise-linear force whose
    static deflection (force / KS) spans rear (x SCALE) for rear masses and +-1.5 SCALE
    for front masses; plugin actuators get random garbage (the plugin ignores ctrl)."""
    m = built.model
    u = rng.normal(0.0, 1e3, (nstep, m.nu))
    t = np.arange(nstep) * H
    nknot = int(nstep * H / KNOT) + 2
    tk = np.arange(nknot) * KNOT
    for i, _, end in built.motors:
        lo, hi = rear if end == "rear" else (-1.5, 1.5)
        level = rng.uniform(lo, hi, nknot) * SCALE
        level[0] = 0.0
        u[:, m.actuator_ctrladr[i]] = KS * np.interp(t, tk, level)
    return u


# ---------------------------------------------------------------------------------
# randomised laws


def u(rng: np.random.Generator, lo: float, hi: float) -> float:
    return float(rng.uniform(lo, hi))


def crush(rng: np.random.Generator, npts: int, expo: float = 1.0, gap: bool = False,
          damping: bool = False) -> Crush:
    """Loading table of npts points ending at 0.6-1 SCALE (the drive goes beyond it)."""
    d_end = u(rng, 0.6, 1.0) * SCALE
    steps = rng.uniform(0.4, 1.0, npts - 1)
    d = np.concatenate([[0.0], np.cumsum(steps) / steps.sum() * d_end])
    f = np.concatenate([[0.0], rng.uniform(0.15, 0.6, npts - 1) * KS * SCALE])
    if npts == 2:
        f[1] = u(rng, 0.5, 1.5) * KS * d[1]
    # a rising last segment: beyond a falling one the force falls to zero and the drive
    # never unloads (the falling extension is probed in _probe_laws)
    f[-1] = max(f[-1], f[-2])
    loading = tuple((float(a), float(b)) for a, b in zip(d, f, strict=False))
    secant = max(b / a for a, b in loading[1:])
    last = max((f[-1] - f[-2]) / (d[-1] - d[-2]), 0.0)
    return Crush(
        name="c", front="barrier", rear="m", loading=loading,
        unloading_stiffness=max(secant, last) * u(rng, 1.5, 4.0),
        unloading_exponent=expo,
        gap=u(rng, 0.1, 0.4) * SCALE if gap else 0.0,
        loading_damping=u(rng, 50.0, 300.0) if damping else 0.0,
    )


def held_crush(rng: np.random.Generator, npts: int, damping: bool = False) -> CellCrush:
    """A crush law that holds its set (the 3D outline cells'), with a damped rest stop."""
    c = crush(rng, npts, damping=damping)
    return CellCrush(**{f.name: getattr(c, f.name) for f in dataclasses.fields(c)},
                     hold=u(rng, 0.05, 0.3), stop_damping=u(rng, 20.0, 200.0))


def kelvin(rng: np.random.Generator) -> Kelvin:
    return Kelvin(name="k", front="barrier", rear="m", k=u(rng, 0.5, 2.0) * KS,
                  c=u(rng, 100.0, 600.0), contact=True)


def maxwell(rng: np.random.Generator, contact: bool) -> Maxwell:
    k = u(rng, 0.5, 2.0) * KS
    return Maxwell(name="mx", front="barrier", rear="m", k=k, c=k * u(rng, 2e-3, 2e-2),
                   contact=contact)


def standard_solid(rng: np.random.Generator, form: str, contact: bool) -> StandardSolid:
    k1, k2 = u(rng, 0.3, 1.5) * KS, u(rng, 0.3, 1.5) * KS
    tau = u(rng, 2e-3, 2e-2)
    c = k2 * tau if form == "hybrid1" else (k1 + k2) * tau
    return StandardSolid(name="ss", front="barrier", rear="m", k1=k1, k2=k2, c=c,
                         form=form, contact=contact)  # type: ignore[arg-type]


def series_solid(rng: np.random.Generator, form_front: str, form_rear: str) -> SeriesSolid:
    def part(form: str) -> tuple[float, float, float]:
        k1, k2 = u(rng, 0.3, 1.5) * KS, u(rng, 0.3, 1.5) * KS
        tau = u(rng, 2e-3, 2e-2)
        return k1, k2, (k2 if form == "hybrid1" else k1 + k2) * tau

    (k1f, k2f, cf), (k1r, k2r, cr) = part(form_front), part(form_rear)
    return SeriesSolid(name="pair", front="barrier", rear="m", k1_front=k1f, k2_front=k2f,
                       c_front=cf, form_front=form_front, k1_rear=k1r, k2_rear=k2r,  # type: ignore[arg-type]
                       c_rear=cr, form_rear=form_rear)  # type: ignore[arg-type]


def belt(rng: np.random.Generator) -> Belt:
    k = u(rng, 0.5, 2.0) * KS
    return Belt(name="b", front="m", rear="sled", k=k, slack=u(rng, 0.1, 0.3) * SCALE,
                load_limit=k * u(rng, 0.3, 0.6) * SCALE)


PULSE_MASS = 1.0


def pulse(rng: np.random.Generator, shape: str) -> np.ndarray:
    if shape == "tesw":
        p = TeswPulse(e=u(rng, 100, 300), j=u(rng, -2000, 2000), duration=u(rng, 0.1, 0.2))
    elif shape == "halfsine":
        p = HalfSinePulse(peak=u(rng, 100, 300), duration=u(rng, 0.08, 0.2))
    elif shape == "sine":
        p = SinePulse(amplitude=u(rng, 100, 300), frequency=u(rng, 5, 30),
                      duration=u(rng, 0.1, 0.2))
    elif shape == "sine_forever":
        p = SinePulse(amplitude=u(rng, 100, 300), frequency=u(rng, 5, 30))
    else:
        n = int(rng.integers(4, 9))
        tt = np.sort(rng.uniform(0.02, 0.2, n))
        tt[0] = u(rng, 0.01, 0.02)
        p = TablePulse(time=tuple(tt), accel=tuple(rng.uniform(-100, 400, n)))
    return laws.pack_pulse(p, PULSE_MASS)


# ---------------------------------------------------------------------------------
# regimes of each law (what the drive must have visited)


def regimes(p: np.ndarray, x: np.ndarray, v: np.ndarray, s: np.ndarray,
            t: np.ndarray, s_after: np.ndarray) -> set[str]:
    """Names of the regimes the steps (x, v, state before, t) went through."""
    kind = int(p[0])
    seen: set[str] = set()
    if kind in (laws.CRUSH, laws.HELD_CRUSH):
        n = int(p[5])
        d_end = p[6 + n - 1]
        for xi, vi, si in zip(x, v, s[:, 0], strict=False):
            xe = xi - p[3]
            if xe < 0:
                seen.add("separated" if kind == laws.CRUSH else "past its place (stop)")
                if kind == laws.CRUSH:
                    continue
            if xe >= si:
                seen.add("loading")
                if xe >= d_end:
                    seen.add("beyond table")
                continue
            fm = laws._crush_load(p, si)
            dp = si - fm / p[1]
            if xe <= dp:
                seen.add("below permanent set")
            else:
                seen.add("unloading" if vi < 0 else "reloading")
        if p[3] > 0 and np.any((x > 0) & (x <= p[3])):
            seen.add("in gap")
        # every table segment was crossed while loading
        if s_after[-1, 0] > d_end:
            seen.add("all segments")
    elif kind == laws.KELVIN_CONTACT:
        for xi, vi in zip(x, v, strict=False):
            if xi < 0:
                seen.add("separated")
            elif p[1] * xi + p[2] * vi > 0:
                seen.add("pushing")
            else:
                seen.add("clipped (would pull)")
    elif kind == laws.MAXWELL:
        e = x - s[:, 0]
        if np.any(e < 0):
            seen.add("e<0")
        if np.any(e > 0):
            seen.add("e>0")
        if np.any(np.diff(s_after[:, 0]) < 0) and np.any(np.diff(s_after[:, 0]) > 0):
            seen.add("damper both ways")
    elif kind == laws.STANDARD_SOLID:
        e = x - s[:, 0]
        if np.any(x < 0):
            seen.add("x<0")
        if np.any(e < 0):
            seen.add("e<0")
        if np.any((x > 0) & (e > 0)):
            seen.add("both engaged")
        if np.any((x > 0) & (e < 0)):
            seen.add("x>0 e<0")
        if np.any((x < 0) & (e > 0)):
            seen.add("x<0 e>0")
    elif kind == laws.BELT:
        e = x - p[2] - s[:, 0]
        f = p[1] * e
        if np.any(e <= 0):
            seen.add("slack")
        if np.any((e > 0) & (f < p[3])):
            seen.add("elastic")
        if np.any(f >= p[3]):
            seen.add("limited")
        grew = np.flatnonzero(np.diff(s_after[:, 0]) > 0)
        if grew.size and np.any(e[grew[0] + 1:] <= 0) and np.any(
                (e[grew[0] + 1:] > 0) & (f[grew[0] + 1:] < p[3])):
            seen.add("re-engaged after payout")
    elif kind == laws.SERIES_SOLID:
        if np.any(x > 0):
            seen.add("compressed")
        if np.any(x < 0):
            seen.add("extended")
        for j, name in ((0, "front"), (1, "rear")):
            ds = np.diff(s_after[:, j])
            if np.any(ds < 0) and np.any(ds > 0):
                seen.add(f"{name} damper both ways")
    elif kind == laws.PULSE:
        a = np.array([laws.pulse_accel(p, ti) for ti in t])
        shape = int(p[2])
        start = p[7] if shape == laws.PULSE_TABLE else 0.0
        end = {laws.PULSE_TESW: p[5], laws.PULSE_HALFSINE: p[4], laws.PULSE_SINE: p[5],
               laws.PULSE_TABLE: p[7 + int(p[6]) - 1]}[shape]
        if np.any(t < start):
            seen.add("before")
        if np.any((t >= start) & (t <= end) & (a != 0)):
            seen.add("during")
        if np.any(t > end):
            seen.add("after")
    return seen


def required(p: np.ndarray) -> set[str]:
    kind = int(p[0])
    if kind == laws.HELD_CRUSH:
        return {"past its place (stop)", "loading", "beyond table", "unloading", "reloading",
                "below permanent set", "all segments"}
    if kind == laws.CRUSH:
        need = {"separated", "loading", "beyond table", "unloading", "reloading",
                "below permanent set", "all segments"}
        if p[3] > 0:
            need.add("in gap")
        return need
    if kind == laws.KELVIN_CONTACT:
        return {"separated", "pushing", "clipped (would pull)"}
    if kind == laws.MAXWELL:
        return {"e<0", "e>0", "damper both ways"}
    if kind == laws.STANDARD_SOLID:
        need = {"x<0", "e<0", "both engaged", "x>0 e<0"}
        if not p[5]:  # bilateral: also pulled apart by the Maxwell / Kelvin branch
            need.add("x<0 e>0")
        return need
    if kind == laws.BELT:
        return {"slack", "elastic", "limited", "re-engaged after payout"}
    if kind == laws.SERIES_SOLID:
        return {"compressed", "extended", "front damper both ways", "rear damper both ways"}
    shape = int(p[2])
    if shape == laws.PULSE_SINE and p[5] >= laws.FOREVER:
        return {"before", "during"}
    return {"before", "during", "after"}


# ---------------------------------------------------------------------------------
# the comparison


def _close(a: float, b: float, atol: float) -> bool:
    return abs(a - b) <= atol + RTOL * max(abs(a), abs(b))


@dataclass
class Record:
    """One plugin actuator's run: per step k, fields from the start of step k
    (x, v, force) and after it (state, time)."""

    x: np.ndarray  # (n,)
    v: np.ndarray  # (n,)
    force: np.ndarray  # (n,) actuator_force written by the plugin
    state: np.ndarray  # (n, NSTATE) after step k
    time: np.ndarray  # (n,) after step k
    state0: np.ndarray  # (NSTATE,) before step 0
    time0: float


def check_against_laws(label: str, p: np.ndarray, rec: Record, h: float,
                       check_regimes: bool = True) -> dict[str, int]:
    """Assert force and advance at every step; returns counts of exact agreement."""
    n = len(rec.x)
    s_before = np.vstack([rec.state0[None, :], rec.state[:-1]])
    t_before = np.concatenate([[rec.time0], rec.time[:-1]])
    sign = 1.0 if int(p[0]) == laws.PULSE else -1.0
    exact_f = exact_s = 0
    for k in range(n):
        x, v, s, t = float(rec.x[k]), float(rec.v[k]), s_before[k], float(t_before[k])
        want = laws.force(p, x, v, [float(q) for q in s], t)
        got = sign * float(rec.force[k])
        assert _close(got, want, FORCE_ATOL), (
            f"{label}: step {k}: force: plugin {got!r} N, laws.force {want!r} N "
            f"(x={x!r}, v={v!r}, state={list(s)}, t={t!r})")
        exact_f += got == want
        if k + 1 < n:
            want_s = laws.advance(p, x, float(rec.x[k + 1]), h, [float(q) for q in s])
            for j in range(laws.NSTATE):
                got_s = float(rec.state[k, j])
                assert _close(got_s, float(want_s[j]), STATE_ATOL), (
                    f"{label}: step {k}: state[{j}] after the step: plugin {got_s!r}, "
                    f"laws.advance {float(want_s[j])!r} (x0={x!r}, "
                    f"x1={float(rec.x[k + 1])!r}, state before={list(s)})")
            exact_s += bool(np.all(rec.state[k] == np.asarray(want_s)))
    if check_regimes:
        seen = regimes(p, rec.x, rec.v, s_before, t_before, rec.state)
        missing = required(p) - seen
        assert not missing, (
            f"{label}: the random history never reached {sorted(missing)} "
            f"(reached {sorted(seen)}): the test drive is too tame")
    return {"force_exact": exact_f, "state_exact": exact_s, "steps": n}


def batch_records(models: Sequence[mujoco.MjModel], controls: np.ndarray, nstep: int,
                  time0: float = 0.0) -> dict[object, np.ndarray]:
    """Roll out one simulation per model in one mujoco.batch (models share MjData)."""
    batch = mujoco.batch.Batch(models[0], nsim=len(models), nthread=2)
    batch.set_models(list(models))
    batch.bind("time")[:] = time0
    out = batch.rollout(
        nstep, control=controls,
        record=("actuator_length", "actuator_velocity", "actuator_force",
                STATE.mjSTATE_PLUGIN, STATE.mjSTATE_TIME))
    assert np.all(batch.status == 0), f"batch status {batch.status}"
    return out


def record_of(out: dict[object, np.ndarray], sim: int, model: mujoco.MjModel,
              act: int, instance: int, time0: float) -> Record:
    o = model.actuator_outadr[act]
    adr = model.plugin_stateadr[instance]
    return Record(
        x=out["actuator_length"][sim, :, o],
        v=out["actuator_velocity"][sim, :, o],
        force=out["actuator_force"][sim, :, o],
        state=out[STATE.mjSTATE_PLUGIN][sim, :, adr:adr + laws.NSTATE],
        time=out[STATE.mjSTATE_TIME][sim, :, 0],
        state0=np.zeros(laws.NSTATE),
        time0=time0,
    )


# case label -> (parameter factory, topology)
CASES: dict[str, tuple[Callable[[np.random.Generator], np.ndarray], str]] = {
    "crush linear 2pt": (lambda r: laws.pack(crush(r, 2)), "one"),
    "crush linear 5pt gap": (lambda r: laws.pack(crush(r, 5, gap=True)), "two"),
    "crush power n=2 4pt": (lambda r: laws.pack(crush(r, 4, expo=2.0)), "two"),
    "crush power n=3.5 gap damping 6pt": (
        lambda r: laws.pack(crush(r, 6, expo=3.5, gap=True, damping=True)), "one"),
    "crush linear damping 3pt": (lambda r: laws.pack(crush(r, 3, damping=True)), "two"),
    "held_crush 3pt": (lambda r: laws.pack(held_crush(r, 3)), "one"),
    "held_crush damping 5pt": (lambda r: laws.pack(held_crush(r, 5, damping=True)), "two"),
    "kelvin_contact": (lambda r: laws.pack(kelvin(r)), "two"),
    "maxwell bilateral": (lambda r: laws.pack(maxwell(r, False)), "two"),
    "maxwell contact": (lambda r: laws.pack(maxwell(r, True)), "one"),
    "standard_solid hybrid1": (lambda r: laws.pack(standard_solid(r, "hybrid1", False)), "two"),
    "standard_solid hybrid1 contact": (
        lambda r: laws.pack(standard_solid(r, "hybrid1", True)), "one"),
    "standard_solid hybrid2": (lambda r: laws.pack(standard_solid(r, "hybrid2", False)), "two"),
    "standard_solid hybrid2 contact": (
        lambda r: laws.pack(standard_solid(r, "hybrid2", True)), "two"),
    "belt load limit": (lambda r: laws.pack(belt(r)), "two"),
    "series_solid hybrid1-hybrid1": (
        lambda r: laws.pack(series_solid(r, "hybrid1", "hybrid1")), "two"),
    "series_solid hybrid2-hybrid1": (
        lambda r: laws.pack(series_solid(r, "hybrid2", "hybrid1")), "one"),
    "pulse tesw": (lambda r: pulse(r, "tesw"), "joint"),
    "pulse halfsine": (lambda r: pulse(r, "halfsine"), "joint"),
    "pulse sine": (lambda r: pulse(r, "sine"), "joint"),
    "pulse sine forever": (lambda r: pulse(r, "sine_forever"), "joint"),
    "pulse table": (lambda r: pulse(r, "table"), "joint"),
}


@pytest.mark.parametrize("label", list(CASES))
def test_plugin_matches_laws(label: str, mj_warnings: _Warnings) -> None:
    """NSIM models of one law with different random parameters, in one batch."""
    factory, topology = CASES[label]
    rng = np.random.default_rng(zlib.crc32(label.encode()))
    name = "el"
    params = [factory(rng) for _ in range(NSIM)]
    # actuator order differs between the models (the plugin's cached ids go stale)
    builts = [build([Slot(name, p, topology=topology, plugin_first=sim % 2 == 1)])
              for sim, p in enumerate(params)]
    models = [b.model for b in builts]
    controls = np.stack([random_controls(rng, b, NSTEP + 1) for b in builts])
    time0 = -0.01 if topology == "joint" else 0.0
    out = batch_records(models, controls, NSTEP + 1, time0)
    for sim, (model, p) in enumerate(zip(models, params, strict=False)):
        act = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_ACTUATOR, name)
        rec = record_of(out, sim, model, act, int(model.actuator_plugin[act]), time0)
        check_against_laws(f"{label} (sim {sim})", p, rec, H)
        assert np.all(np.isfinite(rec.x)), f"{label} (sim {sim}): non-finite deflection"
    assert not mj_warnings.messages, f"{label}: MuJoCo warned: {mj_warnings.messages}"


def _multi_slots(rng: np.random.Generator) -> list[Slot]:
    return [
        Slot("crush_a", laws.pack(crush(rng, 4, expo=1.5, gap=True)), "two"),
        Slot("pulse_a", pulse(rng, "table"), "joint", plugin_first=True),
        Slot("belt_a", laws.pack(belt(rng)), "two", plugin_first=True),
        Slot("ss_a", laws.pack(standard_solid(rng, "hybrid2", True)), "one"),
        # a crush law on a joint transmission with a gear: x = gear * q
        Slot("crush_joint", laws.pack(crush(rng, 3)), "joint", gear=0.5),
        # on a tendon with a gear: x = gear * (u_rear - u_front)
        Slot("maxwell_geared", laws.pack(maxwell(rng, True)), "two", gear=2.0,
             plugin_first=True),
        Slot("kelvin_a", laws.pack(kelvin(rng)), "one"),
    ]


def _step_loop(m: mujoco.MjModel, d: mujoco.MjData, controls: np.ndarray,
               start: int = 0) -> dict[str, np.ndarray]:
    n = len(controls) - start
    out = {
        "actuator_length": np.empty((n, m.nout)), "actuator_velocity": np.empty((n, m.nout)),
        "actuator_force": np.empty((n, m.nout)), "plugin_state": np.empty((n, m.npluginstate)),
        "time": np.empty(n), "qpos": np.empty((n, m.nq)), "qvel": np.empty((n, m.nv)),
    }
    for k in range(n):
        d.ctrl[:] = controls[start + k]
        mujoco.mj_step(m, d)
        out["actuator_length"][k] = d.actuator_length
        out["actuator_velocity"][k] = d.actuator_velocity
        out["actuator_force"][k] = d.actuator_force
        out["plugin_state"][k] = d.plugin_state
        out["time"][k] = d.time
        out["qpos"][k] = d.qpos
        out["qvel"][k] = d.qvel
    return out


def test_multi_element_model_matches_laws(mj_warnings: _Warnings) -> None:
    """Seven plugin actuators of different kinds in one model, actuator order unlike
    plugin order, joint and geared transmissions, stepped with mj_step."""
    rng = np.random.default_rng(20240601)
    slots = _multi_slots(rng)
    built = build(slots)
    m = built.model
    assert m.nplugin == len(slots)
    assert list(m.plugin_statenum) == [laws.NSTATE] * len(slots)
    d = mujoco.MjData(m)
    controls = random_controls(rng, built, NSTEP + 1)
    out = _step_loop(m, d, controls)
    for slot in slots:
        i = built.act[slot.name]
        o, adr = m.actuator_outadr[i], m.plugin_stateadr[m.actuator_plugin[i]]
        rec = Record(out["actuator_length"][:, o], out["actuator_velocity"][:, o],
                     out["actuator_force"][:, o],
                     out["plugin_state"][:, adr:adr + laws.NSTATE], out["time"],
                     np.zeros(laws.NSTATE), 0.0)
        # the pulse starts at t = 0 here: no "before" regime for tesw-like shapes
        check_against_laws(f"multi/{slot.name}", slot.params, rec, H,
                           check_regimes=int(slot.params[0]) != laws.PULSE)
    assert not mj_warnings.messages, f"MuJoCo warned: {mj_warnings.messages}"


def test_get_set_state_mid_run_is_bit_exact(mj_warnings: _Warnings) -> None:
    """mjSTATE_INTEGRATION saved mid-run and loaded into a fresh MjData continues the
    run bit for bit (the plugin keeps nothing outside plugin_state)."""
    rng = np.random.default_rng(7)
    built = build(_multi_slots(rng))
    m = built.model
    controls = random_controls(rng, built, 2000)
    d = mujoco.MjData(m)
    first = _step_loop(m, d, controls[:1000])
    spec = STATE.mjSTATE_INTEGRATION
    saved = np.empty(mujoco.mj_stateSize(m, spec))
    mujoco.mj_getState(m, d, saved, spec)
    rest = _step_loop(m, d, controls, start=1000)
    assert np.any(first["plugin_state"][-1] != 0), "the state was never used"

    d2 = mujoco.MjData(m)
    mujoco.mj_step(m, d2)  # dirty it first
    mujoco.mj_setState(m, d2, saved, spec)
    again = _step_loop(m, d2, controls, start=1000)
    for key in rest:
        diff = np.flatnonzero(np.any((rest[key] != again[key]).reshape(len(rest[key]), -1),
                                     axis=1))
        assert diff.size == 0, (
            f"mj_setState continuation: {key} differs from step {1000 + diff[0]} on")


# ---------------------------------------------------------------------------------
# branch boundaries, hit exactly (binary fractions: x - gap, e, k e are exact)

G = 2.0**-7  # gap
D_TAB = (0.0, 2.0**-6, 3 * 2.0**-6, 2.0**-4)
KU = 2.0**17  # N/m; 1000 / KU is exact, so is the permanent set from d_m = D_TAB[1]
DP1 = D_TAB[1] - 1000.0 / KU


def _probe_laws() -> dict[str, tuple[np.ndarray, list[tuple[float, float, float, float]]]]:
    """label -> (params, [(x, v, state[0], t), ...]) at and around each branch edge."""
    tiny = 2.0**-40
    cr = laws.pack(Crush(name="c", front="barrier", rear="m",
                         loading=tuple(zip(D_TAB, (0.0, 1000.0, 1500.0, 1200.0), strict=False)),
                         unloading_stiffness=KU, unloading_exponent=2.0, gap=G,
                         loading_damping=64.0))
    crush_probes = []
    for xe in (-tiny, 0.0, tiny, *D_TAB[1:], 0.5 * (D_TAB[1] + D_TAB[2]), 2.0**-3, DP1,
               DP1 - tiny, DP1 + tiny):
        for dm in (0.0, xe, D_TAB[1], D_TAB[3], 2.0**-3):
            for v in (-1.0, 0.0, 1.0):
                crush_probes.append((G + xe, v, max(dm, 0.0), 0.0))
    k, c = 1024.0, 2.0
    kel = laws.pack(Kelvin(name="k", front="barrier", rear="m", k=k, c=c, contact=True))
    kel_probes = [(x, v, 0.0, 0.0) for x in (-tiny, 0.0, 2.0**-10)
                  for v in (-0.5, -0.5 + 2.0**-30, -0.5 - 2.0**-30, 0.0, 1.0)]
    e_probes = [(x, v, s, 0.0) for x in (-2.0**-8, 0.0, 2.0**-8)
                for s in (-2.0**-8, 0.0, 2.0**-8) for v in (-1.0, 1.0)]
    mx = laws.pack(Maxwell(name="m", front="barrier", rear="m", k=k, c=8.0, contact=True))
    ss = {f"standard_solid {form}{' contact' if con else ''}": laws.pack(StandardSolid(
        name="s", front="barrier", rear="m", k1=k, k2=512.0, c=16.0, form=form,
        contact=con)) for form in ("hybrid1", "hybrid2") for con in (False, True)}
    bl = laws.pack(Belt(name="b", front="m", rear="sled", k=k, slack=2.0**-6,
                        load_limit=k * 2.0**-7))
    belt_probes = [(2.0**-6 + s + e, 0.0, s, 0.0) for s in (0.0, 2.0**-8)
                   for e in (-tiny, 0.0, tiny, 2.0**-8, 2.0**-7, 2.0**-7 + tiny, 2.0**-6)]
    probes = {
        "crush": (cr, crush_probes),
        "kelvin_contact": (kel, kel_probes),
        "maxwell contact": (mx, e_probes),
        **{label: (p, e_probes) for label, p in ss.items()},
        "belt": (bl, belt_probes),
    }
    table = TablePulse(time=(0.0625, 0.125, 0.25, 0.375), accel=(10.0, 30.0, 30.0, -20.0))
    pulses = {
        "pulse tesw": (TeswPulse(e=100.0, j=-300.0, duration=0.125), [0.0, 0.125]),
        "pulse halfsine": (HalfSinePulse(peak=200.0, duration=0.125), [0.0, 0.125]),
        "pulse sine": (SinePulse(amplitude=50.0, frequency=8.0, duration=0.25), [0.0, 0.25]),
        "pulse table": (table, list(table.time)),
    }
    for label, (pl, edges) in pulses.items():
        times = [-tiny, *edges, *(t + tiny for t in edges), *(t - tiny for t in edges),
                 0.2, 0.3]
        probes[label] = (laws.pack_pulse(pl, 2.0), [(0.0, 0.0, 0.0, t) for t in times])
    return probes


@pytest.mark.parametrize("label", list(_probe_laws()))
def test_plugin_at_branch_boundaries(label: str, mj_warnings: _Warnings) -> None:
    """Force (mj_forward) and state update (one mj_step) at states set exactly on the
    edges of every branch: gap, table points, d_m, permanent set, contact e = 0,
    Kelvin sum = 0, belt slack and load limit, pulse start/end and table knots."""
    p, probes = _probe_laws()[label]
    pulse_law = int(p[0]) == laws.PULSE
    built = build([Slot("el", p, "joint" if pulse_law else "one")])
    m = built.model
    i = built.act["el"]
    adr = m.plugin_stateadr[m.actuator_plugin[i]]
    d = mujoco.MjData(m)
    for n, (x, v, s, t) in enumerate(probes):
        mujoco.mj_resetData(m, d)
        d.qpos[0], d.qvel[0], d.time = x, v, t
        d.plugin_state[adr] = s
        mujoco.mj_forward(m, d)
        assert float(d.actuator_length[i]) == x
        want = laws.force(p, x, v, [s, 0.0], t)
        got = (1.0 if pulse_law else -1.0) * float(d.actuator_force[i])
        assert got == want, (
            f"{label}: probe {n} (x={x!r}, v={v!r}, state={s!r}, t={t!r}): force: "
            f"plugin {got!r}, laws.force {want!r}")
        mujoco.mj_step(m, d)
        x1 = float(d.qpos[0])
        want_s = laws.advance(p, x, x1, H, [s, 0.0])
        got_s = [float(q) for q in d.plugin_state[adr:adr + laws.NSTATE]]
        assert got_s == [float(q) for q in want_s], (
            f"{label}: probe {n} (x0={x!r}, x1={x1!r}, state={s!r}): state after the "
            f"step: plugin {got_s}, laws.advance {want_s}")
    assert not mj_warnings.messages


# ---------------------------------------------------------------------------------
# init failures


def _expect_compile_error(slot: Slot, *words: str) -> None:
    spec, _ = make_spec([slot])
    with pytest.raises(ValueError) as err:
        spec.compile()
    for word in words:
        assert word in str(err.value), (
            f"compile error for actuator {slot.name!r} should mention {word!r}: {err.value}")


def test_missing_numeric_fails_compile_naming_the_actuator() -> None:
    rng = np.random.default_rng(1)
    slot = Slot("front_rail", laws.pack(crush(rng, 3)), numeric=False)
    _expect_compile_error(slot, "plugin->init failed", "front_rail", "mjcrash/front_rail")


def test_plugin_instance_without_actuator_fails_compile() -> None:
    spec, _ = make_spec([Slot("rail", laws.pack(crush(np.random.default_rng(6), 2)))])
    spec.add_plugin(name="orphan", plugin_name=laws.PLUGIN_NAME, active=True)
    with pytest.raises(ValueError, match="instance 'orphan'.*no actuator"):
        spec.compile()


@pytest.mark.parametrize("what", ["unknown kind", "size too small", "npts < 2",
                                  "table pulse npts < 2", "unknown pulse shape", "empty"])
def test_bad_layout_fails_compile_naming_the_actuator(what: str) -> None:
    rng = np.random.default_rng(2)
    p = laws.pack(crush(rng, 3))
    topology = "two"
    if what == "unknown kind":
        p[0] = 9.0
    elif what == "size too small":
        p = p[:-1]
    elif what == "npts < 2":
        p = np.concatenate([p[:5], [1.0, 0.0, 0.0]])
    elif what == "table pulse npts < 2":
        p = np.array([laws.PULSE, 1.0, laws.PULSE_TABLE, 0, 0, 0, 1, 0.1, 5.0])
        topology = "joint"
    elif what == "unknown pulse shape":
        p = np.array([laws.PULSE, 1.0, 7.0, 1, 1, 1, 0])
        topology = "joint"
    elif what == "empty":
        p = np.array([0.0])
    _expect_compile_error(Slot("bumper", p, topology), "plugin->init failed", "bumper")


def test_spatial_tendon_is_refused() -> None:
    rng = np.random.default_rng(3)
    spec = mujoco.MjSpec()
    spec.activate_plugin(laws.PLUGIN_NAME)
    body = spec.worldbody.add_body(name="b", pos=[0.5, 0, 0])
    body.add_joint(name="j", type=mujoco.mjtJoint.mjJNT_SLIDE, axis=[1, 0, 0])
    body.add_geom(type=mujoco.mjtGeom.mjGEOM_SPHERE, size=[0.05, 0, 0], mass=1.0)
    body.add_site(name="s1")
    spec.worldbody.add_site(name="s0")
    ten = spec.add_tendon(name="t")
    ten.wrap_site("s0")
    ten.wrap_site("s1")
    spec.add_numeric(name="mjcrash/spring", data=list(laws.pack(crush(rng, 2))))
    pl = spec.add_plugin(name="inst_spring", plugin_name=laws.PLUGIN_NAME, active=True)
    act = spec.add_actuator(name="spring", trntype=mujoco.mjtTrn.mjTRN_TENDON, target="t")
    act.plugin = pl
    act.plugin.name = "inst_spring"
    act.plugin.active = True
    with pytest.raises(ValueError, match="spring.*fixed tendon"):
        spec.compile()


def test_bad_layout_fails_mjdata_creation(mj_warnings: _Warnings) -> None:
    """A compiled model edited into a bad layout: MjData creation raises, and the
    warning names the actuator and the reason."""
    rng = np.random.default_rng(4)
    built = build([Slot("sill", laws.pack(crush(rng, 3)))])
    m = built.model
    nid = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_NUMERIC, "mjcrash/sill")
    m.numeric_data[m.numeric_adr[nid]] = 42.0
    with pytest.raises(Exception, match="plugin->init failed"):
        mujoco.MjData(m)
    assert any("sill" in w and "unknown law kind 42" in w for w in mj_warnings.messages), (
        f"warnings should name actuator 'sill' and the bad kind: {mj_warnings.messages}")


def test_parameters_are_read_from_the_model_on_every_call(mj_warnings: _Warnings) -> None:
    """One MjData stepped alternately with two models of different parameters: each
    step uses the parameters of the model it is given."""
    rng = np.random.default_rng(5)
    p1, p2 = laws.pack(kelvin(rng)), laws.pack(kelvin(rng))
    m1 = build([Slot("k", p1, "one")]).model
    m2 = build([Slot("k", p2, "one")]).model
    d = mujoco.MjData(m1)
    d.qpos[0] = 0.01
    for m, p in ((m1, p1), (m2, p2), (m1, p1), (m2, p2)):
        mujoco.mj_forward(m, d)
        want = -laws.force(p, float(d.actuator_length[1]), float(d.actuator_velocity[1]),
                           [0.0, 0.0])
        i = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_ACTUATOR, "k")
        assert float(d.actuator_force[i]) == want, (
            f"kelvin_contact: force with the model of k={p[1]:g}: "
            f"{d.actuator_force[i]!r} != {want!r}")
    assert not mj_warnings.messages


def test_plugin_path_and_loading() -> None:
    path = plugin_path()
    assert path.is_file() and path.name.startswith("_elements")
    ensure_plugin_loaded()  # idempotent
    ensure_plugin_loaded()


# ---------------------------------------------------------------------------------
# hysteresis of the reference crush law


def _cycle_path(points: Sequence[float], dx: float) -> np.ndarray:
    """Piecewise-linear deflection path through points, in steps of at most dx, every
    turning point on the grid."""
    path = [points[0]]
    for a, b in itertools.pairwise(points):
        n = max(1, math.ceil(abs(b - a) / dx))
        path.extend(np.linspace(a, b, n + 1)[1:])
    return np.array(path)


@pytest.mark.parametrize("expo", [1.0, 2.0])
def test_crush_hysteresis_work_equals_loop_area(expo: float) -> None:
    """For a linear loading curve F = k_l d and unloading from d_m with
    F = F_m ((d - d_p)/(d_m - d_p))^n, d_p = d_m - F_m/k_u, the work of a
    load-unload cycle is the area between the curves:
        W = 0.5 F_m d_m - F_m (d_m - d_p)/(n + 1)
    (n = 1: the triangle (0,0), (d_p,0), (d_m,F_m): W = 0.5 F_m d_p). Reloading to d_m
    returns along the unloading path (no work over reload-unload); loading on to
    d_m2 > d_m and unloading adds W(d_m2) - W(d_m): the total after full unloading is
    W(max crush). Checked on load-unload-reload cycles, with a gap, by trapezoid
    quadrature of F dx."""
    k_l, k_u, gap = 2.0e5, 8.0e5, 0.004
    el = Crush(name="c", front="barrier", rear="m", loading=((0.0, 0.0), (0.05, k_l * 0.05)),
               unloading_stiffness=k_u, unloading_exponent=expo, gap=gap)
    p = laws.pack(el)

    def loop_work(dm: float) -> float:
        fm = k_l * dm
        dp = dm - fm / k_u
        w = 0.5 * fm * dm - fm * (dm - dp) / (expo + 1.0)
        if expo == 1.0:
            assert w == pytest.approx(0.5 * fm * dp, rel=1e-14)
        return w

    dm1, dm2, dm3 = 0.02, 0.035, 0.07  # the last one beyond the table (same slope)
    dx = 2e-6
    # x: gap, load to dm1, unload below the set, reload partly and unload again,
    # reload past dm1 to dm2, unload to separation, reload to dm3 (beyond the table)
    legs = [0.0, gap + dm1, gap - 0.001, gap + 0.6 * dm1, 0.0, gap + dm2, -0.002,
            gap + dm3, 0.0]
    x = _cycle_path(legs, dx)
    f, st = laws.run_history(p, x, 1e-5)
    work = np.cumsum(0.5 * (f[1:] + f[:-1]) * np.diff(x))
    # Trapezoid error: on a smooth branch a step errs by |F''| dx^3 / 12, summed over a
    # monotone pass across an unloading branch <= dx^2/12 * (F'(d_m) - F'(d_p)) =
    # dx^2/12 * n k_u (0 for n = 1); a step across a kink (the set, the gap, the turn
    # from reloading onto the loading curve) errs by < (slope jump) dx^2 / 4, slope
    # jumps < n k_u + k_l. Fewer than 20 kink crossings and 10 passes here.
    tol = (20 * (expo * k_u + k_l) / 4 + 10 * expo * k_u / 12) * dx**2

    ends = _leg_ends(legs, dx)
    checks = {
        "after the first unloading (below the set)": (ends[2], loop_work(dm1)),
        "after a partial reload and unload": (ends[4], loop_work(dm1)),
        "after loading to dm2 and unloading": (ends[6], loop_work(dm2)),
        "after loading beyond the table and unloading": (ends[8], loop_work(dm3)),
    }
    # up to the first turning point: the loading work 0.5 F_m d_m, of which the stored
    # (recoverable) part is laws.elastic_energy = F_m (d_m - d_p)/(n + 1)
    fm1 = k_l * dm1
    dp1 = dm1 - fm1 / k_u
    checks["loading to dm1"] = (ends[1], 0.5 * fm1 * dm1)
    stored = float(laws.elastic_energy(p, np.array(gap + dm1), np.array(dm1)))
    assert stored == pytest.approx(fm1 * (dm1 - dp1) / (expo + 1.0), rel=1e-12), (
        f"crush n={expo}: elastic energy at d_m")
    assert 0.5 * fm1 * dm1 - stored == pytest.approx(loop_work(dm1), rel=1e-12)
    for what, (i, want) in checks.items():
        got = work[i - 1]
        assert abs(got - want) <= tol + 1e-12 * want, (
            f"crush n={expo}: work {what}: quadrature {got!r} J, closed form {want!r} J, "
            f"difference {got - want:.3g} J > tolerance {tol:.3g} J")
    # the state is the maximum engaged crush, and the permanent set is where F returns
    assert st[-1, 0] == pytest.approx(dm3, rel=0, abs=1e-15), "crush: d_m after the run"
    fm3 = k_l * dm3
    dp3 = dm3 - fm3 / k_u
    zero = x[ends[7]:][f[ends[7]:] == 0.0]
    assert zero.max() == pytest.approx(gap + dp3, abs=dx), "crush: permanent set"


def _leg_ends(legs: Sequence[float], dx: float) -> list[int]:
    ends, i = [0], 0
    for a, b in itertools.pairwise(legs):
        i += max(1, math.ceil(abs(b - a) / dx))
        ends.append(i)
    return ends
