"""Benchmark: sweep throughput against the bare-MuJoCo limit, and the size at which
worker processes start to beat threads (the rule of ``--executor auto``).

Run from the repository root (about 10-20 minutes on a busy 2-core box)::

    python analysis/bench_sweep.py [--cases-1d 1000] [--cases-3d 200] [--repeats 3]
                                   [--no-dask] [--no-crossover] [--sizes-1d 8,32,...]
                                   [--report PATH]

Measured side by side in one run, each figure the median of ``--repeats`` runs (the
machine is shared and noisy):

* Throughput. 1-D: ``--cases-1d`` Latin-hypercube cases of the demo ``frontal_56kph``
  (impact speed 40..64 km/h, front-rail force scale 0.8..1.2); 3-D: ``--cases-3d``
  cases of ``small_overlap_64kph`` (speed 50..64 km/h). Each with the threads
  executor on one thread and on all cores, the processes executor on all cores, a
  2-worker Dask ``LocalCluster``, and ``auto``. Cases/s are cases over the wall time
  of ``run_sweep`` (worker start included).
* The limit: the scene's model with its crush actuators and plugin instances deleted,
  stepped in C by ``mujoco.batch`` on one thread (no recording): steps/s x cores /
  steps of one case. (In 3-D the side and rear cells' rest stops go with their laws,
  :func:`mjcrash.laws.held_stop`, so the bare model has no limit rows for them.) The
  ratio printed is best cases/s over that limit. Beside it, the full model (the laws
  in the plugin) stepped the same way: the ceiling the laws' own cost puts on that
  ratio. Both with MuJoCo's profiling timer off, as the engine's rollouts run
  (``mjcrash.engine.timer``; reports before 2026-12-18 timed the limit with it on).
* Crossover: wall time of sweeps of growing size, threads against processes on all
  cores (worker start included), beside ``auto`` and what it chose
  (``mjcrash.sweep.executors.choose_executor``: it should track the faster of the two).
* The CPU time of starting one worker process (``WORKER_START_S`` in the rule).

Writes ``analysis/report/bench_sweep.md`` (``--report``: elsewhere).
"""

from __future__ import annotations

import argparse
import datetime
import os
import platform
import resource
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable, Sequence
from pathlib import Path

import mujoco
import mujoco.batch

from mjcrash import scenes, sweep
from mjcrash.engine import build, without_crush_actuators  # the engine: one call site
from mjcrash.engine.timer import timer_off
from mjcrash.sweep import executors
from mjcrash.units import KPH

REPORT = Path(__file__).resolve().parent / "report" / "bench_sweep.md"


def bare_model(sc) -> tuple[mujoco.MjModel, mujoco.MjModel, int]:
    """The scene's model without plugin actuators, the full model (its laws in the
    plugin), and the steps of one case."""
    built = build(sc)
    return (without_crush_actuators(built), built.model,
            int(round(sc.duration / built.timestep)))


def bare_rate(model: mujoco.MjModel, nstep: int, repeats: int = 7) -> float:
    """Median steps/s of one thread stepping the bare model in C."""
    batch = mujoco.batch.Batch(model, nsim=1, nthread=1)
    times = []
    for _ in range(repeats):
        batch.reset(keyframe=[0])
        t = time.perf_counter()
        with timer_off():  # as the engine steps (mjcrash.engine.timer)
            batch.step(nstep=nstep)
        times.append(time.perf_counter() - t)
    return nstep / statistics.median(times)


def wall(base, cases, executor: str, nthread: int, client=None) -> tuple[float, str]:
    """Wall seconds of one sweep into a temporary folder, and the executor that ran."""
    folder = Path(tempfile.mkdtemp(prefix="mjcrash-bench-"))
    try:
        t = time.perf_counter()
        s = sweep.run_sweep(base, cases, folder / "t", executor=executor, nthread=nthread,
                            client=client)
        seconds = time.perf_counter() - t
        if s.failed:
            raise RuntimeError(f"{s.failed} cases failed")
        return seconds, s.executor
    finally:
        shutil.rmtree(folder, ignore_errors=True)


def median_of(repeats: int, f: Callable[[], float]) -> float:
    return statistics.median(f() for _ in range(repeats))


def crossover(base, params, sizes: Sequence[int], cores: int, repeats: int
              ) -> tuple[list[tuple[int, float, float, float, str]], int | None]:
    """[(cases, threads s, processes s, auto s, auto's choice)] medians, and the
    smallest size from which processes stay faster (None if they never are)."""
    rows = []
    for n in sizes:
        cases = sweep.design(params, samples=n, sampling="lhs", seed=2)
        t = median_of(repeats, lambda c=cases: wall(base, c, "threads", cores)[0])
        p = median_of(repeats, lambda c=cases: wall(base, c, "processes", cores)[0])
        autos = [wall(base, cases, "auto", cores) for _ in range(repeats)]
        a = statistics.median(x for x, _ in autos)
        choice = max({c for _, c in autos}, key=[c for _, c in autos].count)
        rows.append((n, t, p, a, choice))
        print(f"  crossover {n:5d} cases: threads {t:7.2f} s, processes {p:7.2f} s, "
              f"auto {a:7.2f} s ({choice})", flush=True)
    first = None
    for i in range(len(rows)):
        if all(r[2] < r[1] for r in rows[i:]):
            first = rows[i][0]
            break
    return rows, first


def worker_start_cpu(repeats: int) -> float:
    """Median CPU seconds of starting one sweep worker (a fresh interpreter importing
    the engine), the cost WORKER_START_S stands for."""
    code = ("from mjcrash.sweep.pool import worker_main; "
            "from mjcrash.sweep.cases import preload; preload()")
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(sys.path)}
    cpu = []
    for _ in range(repeats):
        r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
        subprocess.run([sys.executable, "-c", code], check=True, env=env)
        r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
        cpu.append(r1.ru_utime + r1.ru_stime - r0.ru_utime - r0.ru_stime)
    return statistics.median(cpu)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--cases-1d", type=int, default=1000)
    ap.add_argument("--cases-3d", type=int, default=200)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--no-dask", action="store_true", help="skip the Dask column")
    ap.add_argument("--no-crossover", action="store_true", help="skip the crossover sweep")
    ap.add_argument("--sizes-1d", default="8,32,128,512,1024",
                    help="crossover sweep sizes, 1-D (comma-separated)")
    ap.add_argument("--sizes-3d", default="4,16,64,256", help="crossover sweep sizes, 3-D")
    ap.add_argument("--report", type=Path, default=REPORT,
                    help=f"where to write the report (default {REPORT.name} in analysis/report; "
                         "small trial runs go elsewhere)")
    args = ap.parse_args()

    cores = os.cpu_count() or 1
    setups = [
        ("1-D frontal_56kph", scenes.load("frontal_56kph"), args.cases_1d,
         [sweep.Parameter("speed", low=40 * KPH, high=64 * KPH),
          sweep.Parameter("front_rails.scale", low=0.8, high=1.2)],
         tuple(int(v) for v in args.sizes_1d.split(","))),
        ("3-D small_overlap_64kph", scenes.load("small_overlap_64kph"), args.cases_3d,
         [sweep.Parameter("speed", low=50 * KPH, high=64 * KPH)],
         tuple(int(v) for v in args.sizes_3d.split(","))),
    ]
    t_start = time.perf_counter()
    start_cpu = worker_start_cpu(args.repeats)
    print(f"worker start: {start_cpu:.2f} CPU-s (median of {args.repeats})", flush=True)
    cluster = client = None
    if not args.no_dask:
        from dask.distributed import Client, LocalCluster

        cluster = LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                               dashboard_address=None)
        client = Client(cluster)
    rows, cross = [], []
    try:
        for label, base, n, params, sizes in setups:
            print(f"{label}: {n} cases, median of {args.repeats}", flush=True)
            cases = sweep.design(params, samples=n, sampling="lhs", seed=1)
            model, full, nstep = bare_model(base)
            wall(base, cases[: min(8, n)], "threads", 1)  # warm imports and caches

            def rate(executor: str, nthread: int, c=None, cases=cases, base=base) -> float:
                return len(cases) / median_of(
                    args.repeats, lambda: wall(base, cases, executor, nthread, c)[0])

            one = rate("threads", 1)
            many = rate("threads", cores)
            procs = rate("processes", cores)
            auto_runs = [wall(base, cases, "auto", cores) for _ in range(args.repeats)]
            auto = len(cases) / statistics.median(x for x, _ in auto_runs)
            auto_choice = "/".join(sorted({c for _, c in auto_runs}))
            dask = float("nan")
            if client is not None:
                wall(base, cases[: min(8, n)], "dask", 2, client)
                dask = rate("dask", 2, client)
            steps = median_of(args.repeats, lambda m=model, k=nstep: bare_rate(m, k))
            limit = cores * steps / nstep
            law_steps = median_of(args.repeats, lambda m=full, k=nstep: bare_rate(m, k))
            rows.append((label, n, nstep, one, many, procs, dask, auto, auto_choice, steps,
                         limit, law_steps))
            print(f"  1 thread {one:.1f}, {cores} threads {many:.1f}, {cores} processes "
                  f"{procs:.1f}, dask {dask:.1f}, auto ({auto_choice}) {auto:.1f} cases/s; "
                  f"limit {limit:.1f}; best / limit {max(many, procs) / limit:.2f}; the laws "
                  f"alone reach {law_steps / steps:.2f} of it", flush=True)
            if not args.no_crossover:
                cross.append((label, *crossover(base, params, sizes, cores, args.repeats)))
    finally:
        if client is not None:
            client.close()
            cluster.close()
    total = time.perf_counter() - t_start

    lines = [
        f"# Sweep benchmark ({datetime.date.today().isoformat()})",
        "",
        f"`python analysis/bench_sweep.py {' '.join(sys.argv[1:])}`; machine: "
        f"{platform.machine()}, {cores} cores, load average at the end "
        f"{os.getloadavg()[0]:.1f}; mujoco {mujoco.__version__}; medians of {args.repeats} "
        f"runs; total wall time {total:.0f} s.",
        "",
        "| scene | cases | steps/case | 1 thread | "
        f"{cores} threads | {cores} processes | Dask 2 workers | auto (choice) | "
        f"bare MuJoCo steps/s (1 core) | limit ({cores} cores) | "
        "best / limit | with the laws steps/s (1 core) | laws / bare | best / limit with "
        "the laws | 1 -> all (threads / processes) |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for label, n, nstep, one, many, procs, dask, auto, choice, steps, limit, law in rows:
        best = max(many, procs)
        lines.append(f"| {label} | {n} | {nstep} | {one:.1f} | {many:.1f} | {procs:.1f} | "
                     f"{dask:.1f} | {auto:.1f} ({choice}) | {steps:,.0f} | {limit:.1f} | "
                     f"{best / limit:.2f} | {law:,.0f} | {law / steps:.2f} | "
                     f"{best / (cores * law / nstep):.2f} | "
                     f"{many / one:.2f} / {procs / one:.2f} |")
    lines += ["", "Cases/s over the wall time of `run_sweep`, worker start included. The "
              "limit is the bare model (no laws) stepped in C; \"with the laws\" steps the "
              "full model (its crush, damper and belt laws in the plugin) in C without "
              "recording: no engine that computes the laws per case can pass it, and "
              "\"laws / bare\" is the ceiling it puts on best / limit. "
              f"Starting one worker process takes {start_cpu:.2f} CPU-s (median of "
              f"{args.repeats}); `choose_executor` assumes {executors.WORKER_START_S:g} s.", ""]
    for label, table, first in cross:
        lines += [f"## Threads or processes: {label}", "",
                  "| cases | threads s | processes s | auto s (its choice) | faster |",
                  "|---|---|---|---|---|"]
        lines += [f"| {n} | {t:.2f} | {p:.2f} | {a:.2f} ({c}) | "
                  f"{'processes' if p < t else 'threads'} |" for n, t, p, a, c in table]
        lines += ["", f"Processes stay faster from {first} cases "
                  f"({first / cores:.0f} per core)." if first else
                  "Processes were never faster up to the largest size measured.", ""]
    lines += ["The rule of `--executor auto` (`choose_executor`): the first "
              f"{executors.PROBE_PER_THREAD} cases per core run on threads; processes take "
              "the rest when `start * n / p + rest * cpu / p < 0.8 * rest * wall` and p > 1.2 "
              "cpu / wall (cpu, wall: per case on threads; p = n * n / (n + others): the "
              "processes' fair share of a machine with `others` of load beside the sweep).",
              ""]
    text = "\n".join(lines) + "\n"
    args.report.parent.mkdir(parents=True, exist_ok=True)
    args.report.write_text(text)
    print(text)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
