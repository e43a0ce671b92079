"""Benchmark: 3D runs of 200 ms (cars with crushable outlines) against bare MuJoCo.

Run it from the repository root (a minute or two on a 2-core box)::

    python analysis/bench_3d.py

It prints a table and writes the same as markdown to ``analysis/report/bench_3d.md``.

The target: a 200 ms car-to-car run (``car_to_car_offset_50kph``: two cars of 134 cells
each) at most 0.5 s. Scenes: that one and ``rear_end_50kph`` (car to car),
``oblique_low_overlap_56kph`` (car to car with groove flanks, and again without them:
the flanks' cost), ``small_overlap_64kph``, ``side_pole_32kph`` and ``wall_3d_56kph``
(one car). For each,
with the timestep mjcrash chooses and N = nsteps(built) steps, medians over REPEATS
interleaved rounds of:

* ``build``: scenario -> compiled model (two compiles, the timestep rule's eigenvalues);
* ``run``: the run of a built model: rollout and reduction to a Result (the target);
* ``simulate``: build + run, the whole user call;
* ``rollout``: the one-case ``mujoco.batch`` rollout recording every step;
* ``step``: the compiled model stepped by ``batch.step`` without recording;
* ``bare``: the same model without its crush actuators (every ``mjcrash.element``
  plugin actuator and plugin instance deleted: bodies, joints, contact, tyres,
  keyframe and timestep unchanged), stepped the same way: bare MuJoCo's rate. The side
  and rear cells' rest stops are part of their laws (:func:`mjcrash.laws.held_stop`),
  so the bare model has none for them (only the joints' backstops).

Beside the times, from one run stepped with ``mj_step``: ``rows/step``, the constraint
rows of the solve per step (contacts and joint limits; mean) and of them ``limits``,
and ``stand-off``, the farthest a cell with an elastic rest stop
(:func:`mjcrash.laws.held_stop`) went out past its undeformed place (mm).

Times are CPU seconds of this process (``time.process_time``): the machine is shared
with other sessions, whose load slows the wall clock far more than this process's own
CPU time (the load average is printed beside the table; quiet-machine figures are
lower). OpenBLAS runs single-threaded here (its threads spin against the other
sessions' processes and make the timestep rule's eigenvalue problem ten times slower).
"""

from __future__ import annotations

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import datetime  # noqa: E402
import platform  # noqa: E402
import statistics  # noqa: E402
import sys  # noqa: E402
import time  # noqa: E402
from collections.abc import Callable  # noqa: E402
from dataclasses import replace  # noqa: E402
from pathlib import Path  # noqa: E402

import mujoco  # noqa: E402
import mujoco.batch  # noqa: E402
import numpy as np  # noqa: E402

import mjcrash  # noqa: E402
from mjcrash import scenes  # noqa: E402
from mjcrash.engine import (  # noqa: E402
    BuiltModel3D,
    build,
    record,
    run,
    simulate,
    without_crush_actuators,  # noqa: E402
)
from mjcrash.engine.timer import timer_off  # noqa: E402

TARGET = "car_to_car_offset_50kph"
SCENES = (TARGET, "rear_end_50kph", "oblique_low_overlap_56kph", "small_overlap_64kph",
          "side_pole_32kph", "wall_3d_56kph")
#: a scene with groove flanks, run again without them: what the flanks cost
FLANKED = "oblique_low_overlap_56kph"
REPEATS = 5
LIMIT_S = 0.5  # a 200 ms car-to-car run must take at most this


def stepper(model: mujoco.MjModel, n: int) -> Callable[[], None]:
    batch = mujoco.batch.Batch(model, nsim=1, nthread=1)

    def go() -> None:
        batch.reset(keyframe=[0])
        with timer_off():  # as the engine steps (mjcrash.engine.timer)
            batch.step(nstep=n)
    return go


def solve_rows(built: BuiltModel3D) -> tuple[float, float, float]:
    """(constraint rows per step, of them joint limits, the deepest stand-off mm) of
    one run stepped with mj_step."""
    m = built.model
    d = mujoco.MjData(m)
    mujoco.mj_resetDataKeyframe(m, d, 0)
    elastic = [int(m.jnt_qposadr[m.dof_jntid[c.dof]]) for v in built.vehicles for c in v.cells
               if m.jnt_range[m.dof_jntid[c.dof]][0] < 0.0]
    rows = limits = 0
    deepest = 0.0
    for _ in range(built.nsteps):
        mujoco.mj_step(m, d)
        rows += d.nefc
        limits += int(np.count_nonzero(d.efc_type[:d.nefc] ==
                                       mujoco.mjtConstraint.mjCNSTR_LIMIT_JOINT))
        if elastic:
            deepest = min(deepest, float(d.qpos[elastic].min()))
    return rows / built.nsteps, limits / built.nsteps, -1e3 * deepest


def cpu(fn: Callable[[], object]) -> float:
    """CPU seconds of one call."""
    t0 = time.process_time()
    fn()
    return time.process_time() - t0


def without_flanks(sc):
    """The two-vehicle scene with its vehicles' groove flanks off."""
    def off(v):
        return replace(v, outline=replace(v.outline, flank_slope=0.0))
    return replace(sc, vehicle_a=off(sc.vehicle_a), vehicle_b=off(sc.vehicle_b))


def cases() -> list[tuple[str, object]]:
    """(label, scenario) of every row."""
    out: list[tuple[str, object]] = []
    for name in SCENES:
        out.append((name, scenes.load(name)))
        if name == FLANKED:
            out.append((f"{name}, no flanks", without_flanks(scenes.load(name))))
    return out


def main() -> int:
    started = time.perf_counter()
    load0 = os.getloadavg()
    rows = []
    for name, sc in cases():
        built = build(sc)
        assert isinstance(built, BuiltModel3D)
        n = built.nsteps
        bare = without_crush_actuators(built)
        cells = sum(len(v.cells) for v in built.vehicles)
        measures: dict[str, Callable[[], object]] = {
            "build": lambda sc=sc: build(sc),
            "run": lambda b=built: run(b),
            "simulate": lambda sc=sc: simulate(sc),
            "rollout": lambda b=built: record(b),
            "step": stepper(built.model, n),
            "bare": stepper(bare, n),
        }
        times: dict[str, list[float]] = {k: [] for k in measures}
        for r in range(REPEATS):
            keys = list(measures)
            keys = keys[r % len(keys):] + keys[:r % len(keys)]
            for k in keys:
                times[k].append(cpu(measures[k]))
        med = {k: statistics.median(v) for k, v in times.items()}
        rows.append((name, sc.duration, built.timestep, n, built.model.nv, built.model.nu,
                     cells, built.model.ngeom, med, solve_rows(built)))
    total = time.perf_counter() - started
    load1 = os.getloadavg()

    lines = [
        "# bench_3d: 3D runs against bare MuJoCo",
        "",
        "Written by `python analysis/bench_3d.py` (see its docstring for what each column "
        "measures). CPU seconds of this process, medians of "
        f"{REPEATS} interleaved rounds.",
        "",
        f"- date {datetime.datetime.now(datetime.timezone.utc).isoformat(timespec='seconds')}; "
        f"machine {platform.machine()}, os.cpu_count() = {os.cpu_count()}, {platform.platform()}",
        f"- versions: python {sys.version.split()[0]}, mujoco {mujoco.__version__}, numpy "
        f"{np.__version__}, mjcrash {mjcrash.__version__}",
        f"- shared machine: load average {load0[0]:.1f} at the start, {load1[0]:.1f} at the "
        f"end (on {os.cpu_count()} cores); total wall time {total:.1f} s",
        "",
        "| scene | duration | timestep | steps N | nv | actuators | cells | geoms | build s "
        "| run s "
        "| simulate s | rollout s | step us/step | bare us/step | step / bare | run / bare "
        "| run <= 0.5 s | rows/step | limits/step | stand-off mm |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    ok = True
    for name, dur, h, n, nv, nu, cells, ngeom, med, (nrow, nlim, standoff) in rows:
        target = name == TARGET
        passed = med["run"] <= LIMIT_S * dur / 0.2
        ok &= passed or not target
        lines.append(
            f"| {name} | {dur * 1e3:.0f} ms | {h * 1e6:.0f} us | {n} | {nv} | {nu} | {cells} | "
            f"{ngeom} | "
            f"{med['build']:.3f} | {med['run']:.3f} | {med['simulate']:.3f} | "
            f"{med['rollout']:.3f} | {1e6 * med['step'] / n:.0f} | {1e6 * med['bare'] / n:.0f} | "
            f"{med['step'] / med['bare']:.2f} | {med['run'] / med['bare']:.2f} | "
            f"{('yes' if passed else 'NO') if target else '-'} | {nrow:.1f} | {nlim:.1f} | "
            f"{standoff:.3f} |")
    lines += ["", f"200 ms car-to-car run ({TARGET}) within {LIMIT_S} s: "
              + ("yes" if ok else "NO")]
    text = "\n".join(lines) + "\n"
    sys.stdout.write(text)
    out = Path(__file__).resolve().parent / "report" / "bench_3d.md"
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(text)
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
