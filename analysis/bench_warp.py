"""Benchmark: world-steps/s of the MuJoCo Warp engine against the CPU engine.

Run from the repository root (the same command on a GPU machine, with ``--device
cuda``)::

    python analysis/bench_warp.py [--device cpu|cuda] [--worlds 64 256 1024 4096]
                                  [--steps N] [--repeats 3] [--json PATH]
                                  [--pool-cases 128] [--sweep-cases N]

Measured side by side in one run, on the 5-mass scene ``frontal_56kph`` (cases: Latin
hypercube of impact speed 40..64 km/h and front-rail force scale 0.8..1.2, one common
timestep; ``--distinct`` cases tiled over the worlds):

* Warp: the cases as the worlds of one MJWarp model (:class:`mjcrash.engine.warp.Worlds`),
  ``--steps`` steps from the keyframe, the laws as Warp kernels, no recording; kernel
  compilation, model upload and graph capture are timed apart and left out;
* CPU engine, C plugin in ``mujoco.batch``: the same cases as per-case models stepped
  in C threads on every core, no recording (the engine's stepping limit);
* CPU engine, the sweep's process pool (``mjcrash sweep --executor processes``):
  ``--pool-cases`` cases end to end (build, run with recording, reduce, metrics),
  as world-steps/s (``--pool-cases 0``: not measured);
* sweeps end to end, with ``--sweep-cases N``: N cases through ``run_sweep`` with
  ``engine="warp"`` (the cases as worlds, in this process) beside the C engine's sweep
  (``executor="auto"``), as cases/s; a small warp sweep first loads the kernels, untimed.

``--worlds`` with no sizes leaves the world-steps rows out (e.g. only the sweeps:
``--worlds --pool-cases 0 --sweep-cases 256``).

Each figure is the median of ``--repeats`` timings. Prints a table with the ratios
and writes the figures to ``--json`` (default ``analysis/report/bench_warp.json``).
Target (issue 13, on a GPU): >= 10 M world-steps/s and >= 10x that machine's process pool.
"""

from __future__ import annotations

import argparse
import dataclasses
import datetime
import json
import math
import os
import platform
import shutil
import statistics
import tempfile
import time
from pathlib import Path

import mujoco
import mujoco.batch

from mjcrash import scenes, sweep
from mjcrash.engine import build, nsteps
from mjcrash.engine.timer import timer_off
from mjcrash.engine.warp import Worlds, init, user_model
from mjcrash.io import scenefile
from mjcrash.units import KPH

REPORT = Path(__file__).resolve().parent / "report" / "bench_warp.json"
SCENE = "frontal_56kph"
PARAMETERS = [sweep.Parameter("speed", low=40 * KPH, high=64 * KPH),
              sweep.Parameter("front_rails.scale", low=0.8, high=1.2)]


def cases(n: int) -> tuple[list, list[dict[str, float]]]:
    """n Latin-hypercube cases of the scene, built with one common timestep."""
    base = scenes.load(SCENE)
    values = sweep.design(PARAMETERS, samples=n, sampling="lhs", seed=1)
    scene = scenefile.to_dict(base)
    scs = [scenefile.from_dict(sweep.apply(scene, v), source="bench case") for v in values]
    h = min(build(sc).timestep for sc in scs)
    period = 1.0 / base.output_rate
    h = period / math.ceil(period / h * (1 - 1e-12))
    return [build(dataclasses.replace(sc, timestep=h)) for sc in scs], values


def median_time(fn, repeats: int, setup=None) -> float:
    """Median seconds of fn() over repeats, setup() (untimed) before each."""
    times = []
    for _ in range(repeats):
        if setup is not None:
            setup()
        t = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t)
    return statistics.median(times)


def warp_rate(users, nworld: int, nstep: int, repeats: int, device: str) -> dict:
    """Median world-steps/s of nworld worlds (the cases tiled) over nstep steps."""
    t0 = time.perf_counter()
    worlds = Worlds([users[w % len(users)] for w in range(nworld)], device=device, record=False)
    setup = time.perf_counter() - t0
    t0 = time.perf_counter()
    worlds.prepare(nstep, record=False)
    prepare = time.perf_counter() - t0

    worlds.advance(nstep)  # warm
    t = median_time(lambda: worlds.advance(nstep), repeats, setup=worlds.reset)
    return {"world_steps_per_s": nworld * nstep / t, "seconds": t,
            "setup_seconds": setup, "compile_seconds": worlds.compile_seconds,
            "prepare_seconds": prepare, "steps_per_graph": worlds.steps_per_graph}


def cpu_batch_rate(builts, nworld: int, nstep: int, repeats: int, nthread: int) -> dict:
    """Median world-steps/s of the C engine stepping nworld per-case models in
    mujoco.batch C threads (no recording)."""
    models = [builts[w % len(builts)].model for w in range(nworld)]
    batch = mujoco.batch.Batch(models[0], nsim=nworld, nthread=nthread)
    batch.set_models(models)

    def reset() -> None:
        batch.reset(keyframe=[0] * nworld)

    reset()
    batch.step(nstep=nstep)  # warm

    def go() -> None:
        with timer_off():  # as the engine steps (mjcrash.engine.timer)
            batch.step(nstep=nstep)

    t = median_time(go, repeats, setup=reset)
    return {"world_steps_per_s": nworld * nstep / t, "seconds": t}


def pool_rate(values: list[dict[str, float]], nstep_case: int, repeats: int,
              nthread: int) -> dict:
    """Median world-steps/s of the sweep's process pool, end to end."""
    base = scenes.load(SCENE)

    def once() -> None:
        folder = Path(tempfile.mkdtemp(prefix="mjcrash-bench-warp-"))
        try:
            s = sweep.run_sweep(base, values, folder / "t", executor="processes",
                                nthread=nthread)
            if s.failed:
                raise RuntimeError(f"{s.failed} cases failed")
        finally:
            shutil.rmtree(folder, ignore_errors=True)

    t = median_time(once, repeats)
    return {"cases": len(values), "world_steps_per_s": len(values) * nstep_case / t,
            "cases_per_s": len(values) / t, "seconds": t}


def sweep_rate(values: list[dict[str, float]], repeats: int, nthread: int,
               device: str) -> dict:
    """Median cases/s of run_sweep end to end on the Warp engine and on the C engine."""
    base = scenes.load(SCENE)

    def once(engine: str, todo: list[dict[str, float]], out: list[str]) -> None:
        folder = Path(tempfile.mkdtemp(prefix="mjcrash-bench-sweep-"))
        try:
            s = sweep.run_sweep(base, todo, folder / "t", engine=engine, warp_device=device,
                                nthread=nthread)
            if s.failed:
                raise RuntimeError(f"{s.failed} cases failed")
            out.append(s.executor)
        finally:
            shutil.rmtree(folder, ignore_errors=True)

    once("warp", values[:2], [])  # loads the kernels (from Warp's cache), untimed
    report = {"cases": len(values)}
    for engine in ("warp", "cpu"):
        ran: list[str] = []
        t = median_time(lambda e=engine, r=ran: once(e, values, r), repeats)
        report[engine] = {"cases_per_s": len(values) / t, "seconds": t, "executor": ran[-1]}
    report["ratio_warp_to_cpu"] = report["warp"]["cases_per_s"] / report["cpu"]["cases_per_s"]
    return report


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--device", default=None, help="Warp device: cpu or cuda (default: "
                    "cuda if Warp sees a GPU)")
    ap.add_argument("--worlds", type=int, nargs="*", default=[64, 256, 1024, 4096])
    ap.add_argument("--steps", type=int, default=None,
                    help="steps per timing (default: 300 on the CPU, a whole run on a GPU)")
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--distinct", type=int, default=64, help="distinct cases tiled over worlds")
    ap.add_argument("--pool-cases", type=int, default=128, help="0: no process pool")
    ap.add_argument("--sweep-cases", type=int, default=0,
                    help="cases of the end-to-end sweeps, warp and C engine (0: none)")
    ap.add_argument("--threads", type=int, default=os.cpu_count() or 1,
                    help="CPU threads / processes for the CPU engine")
    ap.add_argument("--json", type=Path, default=REPORT)
    args = ap.parse_args()

    device = init(args.device)
    t_start = time.perf_counter()
    builts, values = cases(max(args.distinct, 1))
    nstep_case = nsteps(builts[0]) + 1  # the steps one recorded run takes
    nstep = args.steps or (300 if device == "cpu" else nstep_case)
    users = [user_model(b) for b in builts]
    rows = []
    for nworld in args.worlds:
        w = warp_rate(users, nworld, nstep, args.repeats, device)
        c = cpu_batch_rate(builts, nworld, nstep, args.repeats, args.threads)
        rows.append({"worlds": nworld, "warp": w, "cpu_batch": c,
                     "ratio_warp_to_cpu_batch": w["world_steps_per_s"] / c["world_steps_per_s"]})
    pool = None
    if args.pool_cases > 0:
        pool_values = (values * (args.pool_cases // len(values) + 1))[:args.pool_cases]
        pool = pool_rate(pool_values, nstep_case, args.repeats, args.threads)
    for r in rows:
        r["ratio_warp_to_pool"] = (r["warp"]["world_steps_per_s"] / pool["world_steps_per_s"]
                                   if pool else None)
    sweeps = None
    if args.sweep_cases > 0:
        sweep_values = sweep.design(PARAMETERS, samples=args.sweep_cases, sampling="lhs",
                                    seed=2)
        sweeps = sweep_rate(sweep_values, args.repeats, args.threads, device)
    wall = time.perf_counter() - t_start

    import mujoco_warp
    import warp

    report = {
        "benchmark": "analysis/bench_warp.py", "date": datetime.date.today().isoformat(),
        "scene": SCENE, "device": device, "steps_per_timing": nstep,
        "steps_per_case": nstep_case, "timestep": builts[0].timestep,
        "repeats": args.repeats, "distinct_cases": len(builts), "cpu_threads": args.threads,
        "machine": {"platform": platform.platform(), "processor": platform.processor(),
                    "cores": os.cpu_count()},
        "versions": {"mujoco": mujoco.__version__, "mujoco_warp": mujoco_warp.__version__,
                     "warp": warp.__version__},
        "rows": rows, "process_pool": pool, "sweeps": sweeps, "wall_seconds": wall,
    }
    args.json.parent.mkdir(parents=True, exist_ok=True)
    args.json.write_text(json.dumps(report, indent=2) + "\n")

    print(f"{SCENE}: Warp on {device} vs the CPU engine ({args.threads} threads) on "
          f"{platform.machine()} with {os.cpu_count()} cores; {nstep} steps per timing, "
          f"median of {args.repeats}")
    print(f"{'worlds':>7} {'Warp wst/s':>13} {'C batch wst/s':>14} {'Warp/C batch':>13} "
          f"{'Warp/pool':>10} {'compile s':>10} {'setup s':>8} {'capture s':>10}")
    for r in rows:
        w = r["warp"]
        to_pool = r["ratio_warp_to_pool"]
        print(f"{r['worlds']:>7} {w['world_steps_per_s']:>13,.0f} "
              f"{r['cpu_batch']['world_steps_per_s']:>14,.0f} "
              f"{r['ratio_warp_to_cpu_batch']:>13.2f} "
              f"{'-' if to_pool is None else f'{to_pool:.2f}':>10} "
              f"{w['compile_seconds']:>10.2f} {w['setup_seconds']:>8.2f} "
              f"{w['prepare_seconds'] - w['compile_seconds']:>10.2f}")
    if pool:
        print(f"process pool ({pool['cases']} cases end to end): "
              f"{pool['world_steps_per_s']:,.0f} world-steps/s "
              f"({pool['cases_per_s']:.1f} cases/s)")
    if sweeps:
        w, c = sweeps["warp"], sweeps["cpu"]
        print(f"sweep of {sweeps['cases']} cases end to end (run_sweep): warp "
              f"{w['cases_per_s']:.1f} cases/s ({w['executor']}), C engine "
              f"{c['cases_per_s']:.1f} cases/s ({c['executor']}); warp/C "
              f"{sweeps['ratio_warp_to_cpu']:.2f}")
    print(f"wall {wall:.0f} s; figures in {args.json}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
