"""Benchmark: steps per second of mjcrash.simulate against its limit and against
the scripts users write today, on the default demo scene ``frontal_56kph``.

Run it from the repository root (about 30 s on a 2-core box)::

    python analysis/bench_core.py

It prints a table and writes the same as markdown to ``analysis/report/bench_core.md``.

What is measured (all on one scene: 5 masses, 150 ms; 3 crush elements plus the
engine stack that engages after a 250 mm gap, a Kelvin engine mount, a load-limited
belt; the timestep is the one mjcrash.build chooses, ``built.timestep``):

1. ``simulate(sc)``: the whole user call (build + one-case mujoco.batch rollout +
   channels + energy ledger); and ``run(built)``, the same with the build excluded.
   For the breakdown also ``build(sc)`` alone and the model with its crush actuators
   stepped in C (``batch.step``, no recording) and rolled out with simulate's records.
2. The limit: the same compiled model with the plugin actuators (the four crush
   elements and the load-limited belt) and their plugin instances deleted from the
   spec, everything else (bodies, joints, tendons, the Kelvin tendon spring/damper,
   the keyframe, the timestep) unchanged, stepped in C by
   ``mujoco.batch.Batch(model, nsim=1, nthread=1)``: ``batch.step(nstep=N)`` without
   recording, and ``batch.rollout`` with the records simulate uses (the recording
   cost). Each timed run includes its ``batch.reset(keyframe=[0])``; the Batch is
   made once. Every C run, the limit's included, runs with MuJoCo's profiling timer
   off, as the engine's rollouts do (``mjcrash.engine.timer``: ``import mujoco``
   installs a clock that ``mj_step`` reads about twenty times a step); the limit is
   also timed with the timer on, as imported, the limit earlier reports used.
3. The fastest scripts users write for the same equations:
   (a) a pure-Python scalar loop (plain floats, no numpy in the loop) integrating the
       5-mass model with semi-implicit Euler at ``built.timestep``, with the same laws
       in the same order as MuJoCo + the plugin (forces at the step's start, then
       v += h a, u += h v, then the law states: max crush and belt payout); it tracks
       the peak cabin deceleration and the dynamic crush at the output samples, and
       both are checked against mjcrash's metrics (must agree within 1 %);
   (b) scipy ``solve_ivp`` (RK45, rtol 1e-6, atol 1e-9) on the same equations, with
       each crush element's maximum crush and the belt payout carried as extra state
       variables that only grow (d(dm)/dt = max(0, dx/dt) while x >= dm; likewise for
       the payout while the belt is at its load limit), outputs at the sample times.
       Its "steps per second" is (duration / built.timestep) / wall time; its number
       of right-hand-side evaluations is reported.

Every rate is N / (median wall time of one run), N = nsteps(built) (the integration
steps of the 150 ms; simulate's rollout takes N + 1, the Euler loop likewise). The
measurements are interleaved: each of REPEATS rounds takes one sample of every
measurement (in a rotated order), a sample being the mean over enough back-to-back
calls to last at least MIN_SAMPLE_S; the medians over the rounds are reported. The
machine is a noisy shared box: compare the numbers of one run with each other, not
across runs.
"""

from __future__ import annotations

import contextlib
import datetime
import math
import os
import platform
import statistics
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import mujoco
import mujoco.batch
import numpy as np
import scipy
from scipy.integrate import solve_ivp

import mjcrash
from mjcrash import scenes
from mjcrash.engine import RECORD, BuiltModel, build, nsteps, run, simulate, without_crush_actuators
from mjcrash.engine.timer import timer_off
from mjcrash.metrics import metrics
from mjcrash.model import Belt, Crush, Kelvin, Scenario

SCENE = "frontal_56kph"
REPEATS = 7
MIN_SAMPLE_S = 0.4
TARGET_LIMIT = 0.8  # simulate / limit (batch.step)
TARGET_PYTHON = 3.0  # simulate / pure-Python loop
AGREEMENT = 0.01  # pure-Python vs mjcrash: peak deceleration and dynamic crush
RTOL = 1e-6
ATOL = 1e-9
REPORT = Path(__file__).resolve().parent / "report" / "bench_core.md"

# the scene's topology the hand-written scripts assume: element -> (kind, front, rear)
TOPOLOGY = {
    "crash_box": ("crush", "barrier", "bumper"),
    "front_rails": ("crush", "bumper", "rails"),
    "rear_rails": ("crush", "rails", "cabin"),
    "engine_stack": ("crush", "barrier", "engine"),
    "engine_mounts": ("kelvin", "engine", "cabin"),
    "bumper_damping": ("damper", "bumper", "rails"),
    "rail_damping": ("damper", "rails", "cabin"),
    "belt": ("belt", "occupant", "cabin"),
    "seat_back": ("kelvin", "occupant", "cabin"),
}
MASSES = ("bumper", "rails", "engine", "cabin", "occupant")


# ------------------------------------------------------------------------------------
# the scene's numbers as plain floats


@dataclass(frozen=True)
class Table:
    """A crush element as the scripts use it: loading table, slopes, unloading, gap."""

    d: tuple[float, ...]  # m
    f: tuple[float, ...]  # N
    slope: tuple[float, ...]  # N/m per segment; the last one, clamped >= 0, extrapolates
    ku: float  # N/m, unloading stiffness
    expo: float  # unloading exponent
    gap: float  # m
    c_load: float  # N s/m, loading damping


@dataclass(frozen=True)
class Frontal:
    """The frontal_56kph model in plain floats (SI)."""

    h: float  # s, timestep
    nstep: int  # steps of the run (the loop takes nstep + 1, as the rollout)
    stride: int  # steps per output sample
    speed: float  # m/s
    mass: tuple[float, ...]  # kg, in MASSES order
    crush: tuple[Table, Table, Table, Table]  # crash_box, front_rails, rear_rails, engine_stack
    k_mount: float  # N/m
    c_mount: float  # N s/m
    k_belt: float  # N/m
    slack: float  # m
    limit: float  # N
    c_bumper: float  # N s/m, bumper -> rails damper
    c_rails: float  # N s/m, rails -> cabin damper
    k_seat: float  # N/m, seat back (contact Kelvin, occupant -> cabin)
    c_seat: float  # N s/m


def frontal(built: BuiltModel) -> Frontal:
    """Read the scene's parameters; refuse a scene of another topology."""
    sc = built.scenario
    veh = sc.vehicle  # type: ignore[attr-defined]
    if tuple(m.name for m in veh.masses) != MASSES:
        raise ValueError(f"{SCENE}: masses {[m.name for m in veh.masses]}, expected {MASSES}")
    elements = {e.name: e for e in veh.elements}
    for name, (kind, front, rear) in TOPOLOGY.items():
        e = elements.get(name)
        if e is None or e.kind != kind or (e.front, e.rear) != (front, rear):
            raise ValueError(f"{SCENE}: element {name!r} is not a {kind} {front} -> {rear}")

    def table(e: Crush) -> Table:
        d = tuple(float(p[0]) for p in e.loading)
        f = tuple(float(p[1]) for p in e.loading)
        slope = [(f[i + 1] - f[i]) / (d[i + 1] - d[i]) for i in range(len(d) - 1)]
        return Table(d=d, f=f, slope=tuple(slope), ku=e.unloading_stiffness,
                     expo=e.unloading_exponent, gap=e.gap, c_load=e.loading_damping)

    crush = tuple(table(elements[n]) for n in ("crash_box", "front_rails", "rear_rails",
                                               "engine_stack"))
    mount = elements["engine_mounts"]
    belt = elements["belt"]
    assert isinstance(mount, Kelvin) and not mount.contact
    assert isinstance(belt, Belt) and belt.load_limit is not None
    seat = elements["seat_back"]
    assert isinstance(seat, Kelvin) and seat.contact
    return Frontal(
        h=built.timestep, nstep=nsteps(built), stride=built.output_stride,
        speed=float(sc.speed), mass=tuple(float(m.mass) for m in veh.masses),  # type: ignore[attr-defined]
        crush=crush, k_mount=mount.k, c_mount=mount.c, k_belt=belt.k, slack=belt.slack,
        limit=float(belt.load_limit), c_bumper=elements["bumper_damping"].c,  # type: ignore[attr-defined]
        c_rails=elements["rail_damping"].c, k_seat=seat.k, c_seat=seat.c)  # type: ignore[attr-defined]


def load_force(t: Table, x: float) -> float:
    """Loading curve at x >= 0 (m) beyond the gap (N); the last slope beyond the table."""
    d = t.d
    n = len(d)
    if x >= d[n - 1]:
        return t.f[n - 1] + max(t.slope[n - 2], 0.0) * (x - d[n - 1])
    i = 0
    while x >= d[i + 1]:
        i += 1
    return t.f[i] + t.slope[i] * (x - d[i])


def crush_force(t: Table, xe: float, v: float, dm: float) -> float:
    """Crush element force (N) at engaged deflection xe (m), rate v, max crush dm."""
    if xe < 0.0:
        return 0.0
    if xe >= dm:
        f = load_force(t, xe)
        return f + t.c_load * v if v > 0.0 else f
    fm = load_force(t, dm)  # unloading: linear (or power) to the permanent set
    if fm <= 0.0:
        return 0.0
    dp = dm - fm / t.ku
    if xe <= dp:
        return 0.0
    r = (xe - dp) / (dm - dp)
    return fm * (r if t.expo == 1.0 else r ** t.expo)


# ------------------------------------------------------------------------------------
# 3a: the pure-Python semi-implicit Euler loop


def python_loop(p: Frontal) -> tuple[float, float]:
    """Integrate the model; returns (peak cabin deceleration m/s^2, dynamic crush m).

    Same order as MuJoCo's Euler step with the plugin: forces from the state at the
    step's start, v += h a, u += h v, then the law states from the new positions.
    The metrics are taken at the output samples, as mjcrash's are.
    """
    h = p.h
    stride = p.stride
    t1, t2, t3, t4 = p.crush
    gap4 = t4.gap
    ib, ir, ie, ic, io = (1.0 / m for m in p.mass)
    km, cm = p.k_mount, p.c_mount
    kb, slack, limit = p.k_belt, p.slack, p.limit
    cbd, crd, ks, cs = p.c_bumper, p.c_rails, p.k_seat, p.c_seat
    ub = ur = ue = uc = uo = 0.0
    vb = vr = ve = vc = vo = p.speed
    dm1 = dm2 = dm3 = dm4 = 0.0
    pay = 0.0
    peak = 0.0
    crush = 0.0
    for k in range(p.nstep + 1):
        # forces at the start of the step (N; >= 0 resists engagement)
        f1 = crush_force(t1, ub, vb, dm1)  # barrier -> bumper
        f2 = crush_force(t2, ur - ub, vr - vb, dm2)  # bumper -> rails
        f3 = crush_force(t3, uc - ur, vc - vr, dm3)  # rails -> cabin
        f4 = crush_force(t4, ue - gap4, ve, dm4)  # barrier -> engine, after the gap
        fk = km * (uc - ue) + cm * (vc - ve)  # engine mounts (bilateral Kelvin)
        e = uo - uc - slack - pay  # belt elongation beyond slack and payout
        fb = 0.0 if e <= 0.0 else min(kb * e, limit)
        fd2 = cbd * (vr - vb)  # bumper -> rails damper
        fd3 = crd * (vc - vr)  # rails -> cabin damper
        xs = uc - uo  # seat back compression (contact Kelvin)
        fs = 0.0 if xs < 0.0 else max(0.0, ks * xs + cs * (vc - vo))
        ac = (fb - f3 - fd3 - fk - fs) * ic
        if -ac > peak and k % stride == 0:
            peak = -ac
        if uc > crush and k % stride == 0:
            crush = uc
        # semi-implicit Euler
        vb += h * ((f2 + fd2 - f1) * ib)
        vr += h * ((f3 + fd3 - f2 - fd2) * ir)
        ve += h * ((fk - f4) * ie)
        vc += h * ac
        vo += h * ((fs - fb) * io)
        ub += h * vb
        ur += h * vr
        ue += h * ve
        uc += h * vc
        uo += h * vo
        # law states at the new positions
        x = ub
        if x > dm1:
            dm1 = x
        x = ur - ub
        if x > dm2:
            dm2 = x
        x = uc - ur
        if x > dm3:
            dm3 = x
        x = ue - gap4
        if x > dm4:
            dm4 = x
        x = uo - uc - slack
        if kb * (x - pay) > limit:
            pay = x - limit / kb
    return peak, crush


# ------------------------------------------------------------------------------------
# 3b: scipy solve_ivp


def make_rhs(p: Frontal) -> Callable[[float, np.ndarray], list[float]]:
    """dy/dt of y = [u(5), v(5), dm(4), payout]; dm and payout only grow."""
    t1, t2, t3, t4 = p.crush
    gap4 = t4.gap
    ib, ir, ie, ic, io = (1.0 / m for m in p.mass)
    km, cm = p.k_mount, p.c_mount
    kb, slack, limit = p.k_belt, p.slack, p.limit
    cbd, crd, ks, cs = p.c_bumper, p.c_rails, p.k_seat, p.c_seat

    def crush(t: Table, xe: float, v: float, dm: float) -> tuple[float, float]:
        f = crush_force(t, xe, v, dm)
        growing = xe > 0.0 and xe >= dm and v > 0.0
        return f, (v if growing else 0.0)

    def rhs(_t: float, y: np.ndarray) -> list[float]:
        ub, ur, ue, uc, uo, vb, vr, ve, vc, vo, dm1, dm2, dm3, dm4, pay = y.tolist()
        f1, g1 = crush(t1, ub, vb, dm1)
        f2, g2 = crush(t2, ur - ub, vr - vb, dm2)
        f3, g3 = crush(t3, uc - ur, vc - vr, dm3)
        f4, g4 = crush(t4, ue - gap4, ve, dm4)
        fk = km * (uc - ue) + cm * (vc - ve)
        fd2 = cbd * (vr - vb)
        fd3 = crd * (vc - vr)
        xs = uc - uo
        fs = 0.0 if xs < 0.0 else max(0.0, ks * xs + cs * (vc - vo))
        e = uo - uc - slack - pay
        fb = 0.0 if e <= 0.0 else kb * e
        gp = 0.0
        if fb >= limit:
            fb = limit
            gp = max(0.0, vo - vc)  # pays out while at the limit
        return [vb, vr, ve, vc, vo,
                (f2 + fd2 - f1) * ib, (f3 + fd3 - f2 - fd2) * ir, (fk - f4) * ie,
                (fb - f3 - fd3 - fk - fs) * ic, (fs - fb) * io, g1, g2, g3, g4, gp]

    return rhs


@dataclass(frozen=True)
class IvpRun:
    peak: float  # m/s^2
    crush: float  # m
    nfev: int


def scipy_run(p: Frontal) -> IvpRun:
    """solve_ivp RK45 over the run; metrics at the output sample times."""
    rhs = make_rhs(p)
    duration = p.nstep * p.h
    t_eval = np.arange(0, p.nstep + 1, p.stride) * p.h
    y0 = np.array([0.0] * 5 + [p.speed] * 5 + [0.0] * 5)
    sol = solve_ivp(rhs, (0.0, duration), y0, method="RK45", rtol=RTOL, atol=ATOL,
                    t_eval=t_eval)
    if not sol.success:
        raise RuntimeError(f"solve_ivp failed: {sol.message}")
    ac = np.array([rhs(t, sol.y[:, i])[8] for i, t in enumerate(sol.t)])
    return IvpRun(peak=float(np.max(-ac)), crush=float(np.max(sol.y[3])), nfev=int(sol.nfev))


# ------------------------------------------------------------------------------------
# the limit model and the C loops


def limit_model(sc: Scenario) -> mujoco.MjModel:
    """The scene's model without its plugin actuators (and their plugin instances)."""
    model = without_crush_actuators(build(sc))
    assert model.nu == 0
    return model


def c_step(batch: mujoco.batch.Batch, n: int, timer: bool = False) -> Callable[[], None]:
    """One run of n steps in C; with MuJoCo's profiling timer off as the engine runs
    (``mjcrash.engine.timer``), or on as ``import mujoco`` leaves it (timer=True)."""
    def go() -> None:
        batch.reset(keyframe=[0])
        with contextlib.nullcontext() if timer else timer_off():
            batch.step(nstep=n)
    return go


def c_rollout(batch: mujoco.batch.Batch, n: int) -> Callable[[], None]:
    def go() -> None:
        batch.reset(keyframe=[0])
        with timer_off():
            batch.rollout(n + 1, record=RECORD)
    return go


# ------------------------------------------------------------------------------------
# timing


@dataclass(frozen=True)
class Case:
    key: str
    label: str
    fn: Callable[[], object]


@dataclass(frozen=True)
class Timing:
    case: Case
    loops: int
    samples: tuple[float, ...]  # s per call, one per round

    @property
    def median(self) -> float:
        return statistics.median(self.samples)


def sample(fn: Callable[[], object], loops: int) -> float:
    """Mean wall time (s) of one call over ``loops`` back-to-back calls."""
    t0 = time.perf_counter()
    for _ in range(loops):
        fn()
    return (time.perf_counter() - t0) / loops


def calibrate(fn: Callable[[], object]) -> int:
    """Calls per sample so that a sample lasts at least MIN_SAMPLE_S (after a warm-up)."""
    fn()
    once = sample(fn, 1)
    return max(1, math.ceil(MIN_SAMPLE_S / max(once, 1e-9)))


def measure(cases: list[Case]) -> dict[str, Timing]:
    loops = {c.key: calibrate(c.fn) for c in cases}
    samples: dict[str, list[float]] = {c.key: [] for c in cases}
    for r in range(REPEATS):
        order = cases[r % len(cases):] + cases[:r % len(cases)]
        for c in order:
            samples[c.key].append(sample(c.fn, loops[c.key]))
    return {c.key: Timing(c, loops[c.key], tuple(samples[c.key])) for c in cases}


# ------------------------------------------------------------------------------------
# report


def machine() -> str:
    cpu = platform.processor() or platform.machine()
    return f"{cpu}, os.cpu_count() = {os.cpu_count()}, {platform.platform()}"


def versions() -> str:
    return (f"python {platform.python_version()}, mujoco {mujoco.__version__}, "
            f"numpy {np.__version__}, scipy {scipy.__version__}, mjcrash {mjcrash.__version__}")


def rel(a: float, b: float) -> float:
    return abs(a - b) / abs(b)


def report(built: BuiltModel, timings: dict[str, Timing], ref: tuple[float, float],
           py: tuple[float, float], ivp: IvpRun, wall: float) -> tuple[str, str]:
    """(plain-text table, markdown) of the results."""
    n = nsteps(built)
    rate = {k: n / t.median for k, t in timings.items()}
    rows = []
    for k, t in timings.items():
        spread = f"{1e3 * min(t.samples):.2f}-{1e3 * max(t.samples):.2f}"
        rows.append((t.case.label, f"{1e3 * t.median:.2f}", spread, f"{rate[k]:,.0f}",
                     str(t.loops)))
    r_limit = rate["simulate"] / rate["limit_step"]
    r_limit_rec = rate["simulate"] / rate["limit_rollout"]
    r_run = rate["run"] / rate["limit_step"]
    r_python = rate["simulate"] / rate["python"]
    r_scipy = rate["simulate"] / rate["scipy"]
    ok_limit = "meets" if r_limit >= TARGET_LIMIT else "BELOW"
    ok_python = "meets" if r_python >= TARGET_PYTHON else "BELOW"
    ratios = [
        ("simulate / limit (batch.step)", f"{r_limit:.3f}", f">= {TARGET_LIMIT} ({ok_limit})"),
        ("simulate / limit (rollout, records)", f"{r_limit_rec:.3f}", ""),
        ("run / limit (batch.step)", f"{r_run:.3f}", ""),
        ("laws in C / limit (full_step / limit_step): the ceiling the laws set",
         f"{rate['full_step'] / rate['limit_step']:.3f}", ""),
        ("simulate / limit with MuJoCo's timer on (as imported; earlier reports)",
         f"{rate['simulate'] / rate['limit_step_timer']:.3f}", ""),
        ("simulate / pure-Python loop", f"{r_python:.3f}", f">= {TARGET_PYTHON} ({ok_python})"),
        ("simulate / scipy solve_ivp", f"{r_scipy:.3f}", ""),
    ]
    checks = [
        ("mjcrash simulate", f"{ref[0]:.4f}", f"{ref[1] * 1e3:.4f}", "", ""),
        ("pure-Python loop", f"{py[0]:.4f}", f"{py[1] * 1e3:.4f}",
         f"{100 * rel(py[0], ref[0]):.3g}", f"{100 * rel(py[1], ref[1]):.3g}"),
        (f"solve_ivp RK45 ({ivp.nfev} RHS evaluations)", f"{ivp.peak:.4f}",
         f"{ivp.crush * 1e3:.4f}", f"{100 * rel(ivp.peak, ref[0]):.3g}",
         f"{100 * rel(ivp.crush, ref[1]):.3g}"),
    ]
    agree = rel(py[0], ref[0]) <= AGREEMENT and rel(py[1], ref[1]) <= AGREEMENT
    date = datetime.datetime.now().astimezone().isoformat(timespec="seconds")
    head = [
        f"scene {SCENE}: {built.scenario.duration * 1e3:g} ms, timestep {built.timestep:.6g} s, "
        f"N = nsteps = {n} steps; medians of {REPEATS} interleaved rounds",
        f"date {date}; machine {machine()}",
        f"versions: {versions()}",
        f"scipy solve_ivp: RK45, rtol {RTOL:g}, atol {ATOL:g}, {ivp.nfev} RHS evaluations; "
        f"its steps/s = (duration / timestep) / wall",
        f"total benchmark wall time {wall:.1f} s",
    ]

    def text_table(header: tuple[str, ...], body: list[tuple[str, ...]]) -> list[str]:
        w = [max(len(r[i]) for r in [header, *body]) for i in range(len(header))]

        def line(r: tuple[str, ...]) -> str:
            return "  ".join(c.ljust(w[i]) if i == 0 else c.rjust(w[i]) for i, c in enumerate(r))

        return [line(header), "  ".join("-" * x for x in w), *map(line, body)]

    def md_table(header: tuple[str, ...], body: list[tuple[str, ...]]) -> list[str]:
        return ["| " + " | ".join(header) + " |",
                "|" + "|".join("---" for _ in header) + "|",
                *("| " + " | ".join(r) + " |" for r in body)]

    th = ("measurement", "median ms/run", "min-max ms", "steps/s", "calls/sample")
    rh = ("ratio (of steps/s medians)", "value", "target")
    ch = ("same equations?", "peak cabin decel m/s^2", "dynamic crush mm", "peak dev %",
          "crush dev %")
    verdict = (f"pure-Python loop vs mjcrash: {'agree' if agree else 'DISAGREE'} within "
               f"{100 * AGREEMENT:g} %")
    text = "\n".join([*head, "", *text_table(th, rows), "", *text_table(rh, ratios), "",
                      *text_table(ch, checks), verdict])
    md = "\n".join([
        "# bench_core: steps per second of mjcrash.simulate", "",
        "Written by `python analysis/bench_core.py` (see its docstring for what each row "
        "measures).", "",
        *(f"- {x}" for x in head), "",
        *md_table(th, rows), "", *md_table(rh, ratios), "", *md_table(ch, checks), "",
        verdict, ""])
    return text, md


def main() -> int:
    t_start = time.perf_counter()
    sc = scenes.load(SCENE)
    built = build(sc)
    n = nsteps(built)
    params = frontal(built)

    # same equations? (outside the timing)
    m = metrics(simulate(sc)).vehicles[0]
    ref = (m.peak_deceleration, m.dynamic_crush)
    py = python_loop(params)
    ivp = scipy_run(params)

    full = mujoco.batch.Batch(built.model, nsim=1, nthread=1)
    limit = mujoco.batch.Batch(limit_model(sc), nsim=1, nthread=1)
    cases = [
        Case("simulate", "simulate(sc): build + run + channels + ledger", lambda: simulate(sc)),
        Case("run", "run(built): build excluded", lambda: run(built)),
        Case("build", "build(sc) alone", lambda: build(sc)),
        Case("full_step", "model with crush actuators: batch.step", c_step(full, n)),
        Case("full_rollout", "model with crush actuators: rollout, records", c_rollout(full, n)),
        Case("limit_step", "limit (no crush actuators): batch.step", c_step(limit, n)),
        Case("limit_rollout", "limit: rollout with simulate's records", c_rollout(limit, n)),
        Case("limit_step_timer", "limit, MuJoCo's timer on (as imported): batch.step",
             c_step(limit, n, timer=True)),
        Case("python", "pure-Python scalar Euler loop", lambda: python_loop(params)),
        Case("scipy", "scipy solve_ivp RK45", lambda: scipy_run(params)),
    ]
    timings = measure(cases)
    text, md = report(built, timings, ref, py, ivp, time.perf_counter() - t_start)
    print(text)
    REPORT.parent.mkdir(parents=True, exist_ok=True)
    REPORT.write_text(md)
    print(f"\nwritten {REPORT}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
