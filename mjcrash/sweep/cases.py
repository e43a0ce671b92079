"""Running cases: a scene dict plus parameter values -> one row of the table.

This module is the sweep's only door to the engine: it builds, runs and reduces the
cases (:func:`run_case` one at a time; :func:`run_chunk` many at once in
``mujoco.batch`` C threads, grouped by model structure and step count;
:func:`run_chunk_warp` many at once as the worlds of MJWarp models, the Warp engine).
The engine names it uses are imported in :func:`_engine` and nowhere else in the sweep
package.

A row holds ``case`` (:func:`mjcrash.sweep.spec.case_key`), ``param.NAME`` (SI), the
flattened metrics (SI, :func:`flatten_metrics`), ``status`` ("ok" / "error"),
``error`` (the message) and ``wall_time`` (s of this process per case).
"""

from __future__ import annotations

import logging
import threading
import time
from collections.abc import Callable, Mapping, Sequence
from concurrent.futures import Future, ThreadPoolExecutor
from types import SimpleNamespace
from typing import Any

from ..io import scenefile
from .spec import apply, case_params

log = logging.getLogger(__name__)

#: runs one case from (scene dict, parameter values) into a row; must not raise
CaseRunner = Callable[[Mapping[str, Any], Mapping[str, float]], dict[str, Any]]
#: scenario kinds that run as one mujoco.batch group; the others (3D) run one per thread
#: (the Warp engine runs these kinds only: :data:`mjcrash.engine.warp.KINDS`)
BATCHED_KINDS = ("rigid_barrier", "vehicle_to_vehicle", "sled")
#: cases per C thread in one rollout batch of :func:`run_chunk` (small batches overlap the
#: Python work of the others and bound the records held at once)
ROLLOUT_BATCH = 4
#: reduced cases whose metrics :func:`run_chunk` computes together (vectorised filters)
METRICS_BATCH = 32
#: the most cases the Warp engine runs as the worlds of one MJWarp model (its device
#: and host records are bounded as well: :func:`mjcrash.engine.warp.record_cases`)
WARP_MAX_WORLDS = 1024


def _engine() -> SimpleNamespace:
    """The engine functions the sweep calls (the one place that names them)."""
    from ..engine import (
        CaseBuilder,
        SimulationError,
        build,
        nsteps,
        record_many,
        reduce,
        run,
        simulate,
        warp,
    )
    from ..metrics import metrics, metrics_many

    return SimpleNamespace(build=build, metrics=metrics, metrics_many=metrics_many,
                           simulate=simulate, run=run, nsteps=nsteps,
                           record_many=record_many, reduce=reduce, warp=warp,
                           CaseBuilder=CaseBuilder, SimulationError=SimulationError)


def preload() -> None:
    """Import the engine now (worker processes call this before their first case)."""
    _engine()


def flatten_metrics(m: Any) -> dict[str, float]:
    """Scalar columns of a Metrics object (``vehicle.field``, ``vehicle.absorbed.element``,
    ``vehicle.crush_profile.i``); None and text become NaN."""
    out: dict[str, float] = {}
    for key, value in m.to_dict().items():
        if key == "vehicles":
            for v in value:
                for k, x in v.items():
                    if k in ("vehicle", "reference_mass"):
                        continue
                    if isinstance(x, dict):
                        for e, y in x.items():
                            out[f"{v['vehicle']}.absorbed.{e}"] = _num(y)
                    elif isinstance(x, (list, tuple)):  # e.g. the crush profile
                        for i, y in enumerate(x):
                            if isinstance(y, (int, float)) or y is None:
                                out[f"{v['vehicle']}.{k}.{i}"] = _num(y)
                    else:
                        out[f"{v['vehicle']}.{k}"] = _num(x)
        elif isinstance(value, (int, float)) or value is None:
            out[key] = _num(value)
        elif isinstance(value, (list, tuple)) and all(isinstance(x, (int, float)) for x in value):
            for i, x in enumerate(value):
                out[f"{key}.{i}"] = _num(x)
    return out


def _num(x: Any) -> float:
    if x is None or isinstance(x, str):
        return float("nan")
    return float(x)


def error_row(values: Mapping[str, float], message: str) -> dict[str, Any]:
    """The row of a case that failed with ``message``."""
    return {**case_params(values), "status": "error", "error": message, "wall_time": 0.0}


def _message(exc: BaseException) -> str:
    return f"{type(exc).__name__}: {exc}"


def run_case(scene: Mapping[str, Any], values: Mapping[str, float],
             builder: Callable[[Any], Any] | None = None) -> dict[str, Any]:
    """Run one case from its scene dict; never raises: errors go into the row.
    builder: scenario -> built model (an ``engine.CaseBuilder``, which derives cases
    from one already built; None: a full build), equal to ``engine.build``."""
    eng = _engine()
    row: dict[str, Any] = case_params(values)
    t0 = time.perf_counter()
    try:
        sc = scenefile.from_dict(apply(scene, values), source="sweep case")
        built = (builder or eng.build)(sc)
        row.update(flatten_metrics(eng.metrics(eng.run(built))))
        row["status"], row["error"] = "ok", ""
    except Exception as exc:  # a failing case is recorded, the sweep goes on
        row["status"], row["error"] = "error", _message(exc)
    row["wall_time"] = time.perf_counter() - t0
    return row


def run_chunk(scene: Mapping[str, Any], chunk: Sequence[Mapping[str, float]],
              nthread: int) -> list[dict[str, Any]]:
    """Run cases in mujoco.batch C threads, grouped by structure and step count (1-D), or
    one per Python thread (3D: their C rollouts overlap); rows in the order of ``chunk``.
    Results are bit for bit those of :func:`run_case`.

    1-D cases: the first of each structure is built in full, the others derived from it
    by writing values (``engine.CaseBuilder``, no compile). Each group runs in batches
    of :data:`ROLLOUT_BATCH` cases per thread, on a background thread, so that the
    Python work (building the next cases, reducing the finished ones) overlaps the C
    rollouts; a batch's records are freed once it is reduced. The metrics of
    :data:`METRICS_BATCH` reduced cases at a time are computed together
    (``metrics_many``)."""
    eng = _engine()
    rows: list[dict[str, Any]] = [case_params(values) for values in chunk]
    size = ROLLOUT_BATCH * max(1, nthread)
    groups: dict[tuple, list[tuple[int, Any]]] = {}
    alone: list[int] = []
    batches: list[tuple[list[tuple[int, Any]], Future]] = []
    builder = eng.CaseBuilder()
    t0 = time.perf_counter()
    rollouts = ThreadPoolExecutor(max_workers=1)
    try:
        for i, values in enumerate(chunk):
            try:
                sc = scenefile.from_dict(apply(scene, values), source="sweep case")
                if sc.kind not in BATCHED_KINDS:
                    alone.append(i)
                    continue
                built = builder(sc)
                m = built.model
                sig = (eng.nsteps(built), built.timestep, m.nq, m.nu, m.ntendon,
                       m.npluginstate)
                members = groups.setdefault(sig, [])
                members.append((i, built))
                if len(members) == size:
                    batches.append((members, rollouts.submit(
                        eng.record_many, [b for _, b in members], nthread=nthread)))
                    groups[sig] = []
            except Exception as exc:
                rows[i].update(status="error", error=_message(exc), wall_time=0.0)
        for members in groups.values():
            if members:
                batches.append((members, rollouts.submit(
                    eng.record_many, [b for _, b in members], nthread=nthread)))
        if alone:
            _run_alone(scene, chunk, alone, rows, nthread)
        reduced: list[tuple[int, Any]] = []
        while batches:
            members, fut = batches.pop(0)
            reduced += _reduce_batch(eng, members, fut, rows)
            if len(reduced) >= METRICS_BATCH or not batches:
                _metrics_rows(eng, reduced, rows)
                reduced = []
    finally:  # on Ctrl-C: drop the batches not started, wait only for the running one
        rollouts.shutdown(wait=True, cancel_futures=True)
    elapsed = (time.perf_counter() - t0) / max(len(chunk), 1)
    for row in rows:
        row.setdefault("wall_time", elapsed)
    return rows


def _run_alone(scene: Mapping[str, Any], chunk: Sequence[Mapping[str, float]],
               alone: list[int], rows: list[dict[str, Any]], nthread: int) -> None:
    """The cases that run one per Python thread (3D), into ``rows``; each thread builds
    its cases with its own ``engine.CaseBuilder`` (impact variants of a 3D case it
    has built are derived from it, not compiled)."""
    eng = _engine()
    local = threading.local()

    def one(values: Mapping[str, float]) -> dict[str, Any]:
        if not hasattr(local, "builder"):
            local.builder = eng.CaseBuilder()
        return run_case(scene, values, builder=local.builder)

    pool = ThreadPoolExecutor(max_workers=max(1, nthread))
    try:
        futures = [pool.submit(one, chunk[j]) for j in alone]
        for i, fut in zip(alone, futures, strict=True):
            rows[i] = fut.result()
    finally:  # on Ctrl-C: drop the cases not started, wait only for the running ones
        pool.shutdown(wait=True, cancel_futures=True)


def _reduce_batch(eng: SimpleNamespace, members: list[tuple[int, Any]], fut: Future,
                  rows: list[dict[str, Any]]) -> list[tuple[int, Any]]:
    """Wait for a batch's rollout and reduce its cases: [(row index, Result)]; a case
    that fails is an error row."""
    try:
        steps = fut.result()
    except Exception as exc:  # not expected: the batch shares one structure
        for i, _built in members:
            rows[i].update(status="error", error=_message(exc))
        return []
    out = []
    for (i, built), st in zip(members, steps, strict=True):
        try:
            out.append((i, eng.reduce(built, st)))
        except Exception as exc:  # as run_case: the row records it
            rows[i]["status"], rows[i]["error"] = "error", _message(exc)
    return out


def _metrics_rows(eng: SimpleNamespace, reduced: list[tuple[int, Any]],
                  rows: list[dict[str, Any]]) -> None:
    """The metrics of reduced cases into their rows, computed together
    (``metrics_many``: equal to one by one); should that fail, one by one."""
    try:
        many = eng.metrics_many([r for _, r in reduced])
    except Exception:  # a case the batch cannot take: each case says for itself
        many = [None] * len(reduced)
    for (i, result), m in zip(reduced, many, strict=True):
        try:
            rows[i].update(flatten_metrics(m if m is not None else eng.metrics(result)))
            rows[i]["status"], rows[i]["error"] = "ok", ""
        except Exception as exc:  # as run_case: the row records it
            rows[i]["status"], rows[i]["error"] = "error", _message(exc)


def warp_engine(device: str | None = None, kind: str | None = None) -> str:
    """Check that the Warp engine is installed (ImportError naming the install command)
    and runs scenes of ``kind`` (ValueError); initialise it and return the Warp device
    its cases will run on (``device``, else a GPU when there is one, else the CPU)."""
    warp = _engine().warp
    warp.require()
    if kind is not None:
        warp.check_kind(kind)
    return warp.init(device)


def run_chunk_warp(scene: Mapping[str, Any], chunk: Sequence[Mapping[str, float]], *,
                   device: str | None = None,
                   max_worlds: int = WARP_MAX_WORLDS) -> list[dict[str, Any]]:
    """Run 1-D cases on the Warp engine: cases of one structure and step count as the
    worlds of one MJWarp model (at most ``max_worlds`` a model), then reduced as
    :func:`run_chunk` reduces them, into the same rows (float32 results). The cases'
    models are derived from the first of their structure as in :func:`run_chunk`
    (``engine.CaseBuilder``: equal to fresh builds). A case that fails (its scene, its
    build, a kind the engine does not run, its reduction) is an error row; the others
    run."""
    eng = _engine()
    rows: list[dict[str, Any]] = [case_params(values) for values in chunk]
    members: list[tuple[int, Any]] = []
    builder = eng.CaseBuilder()
    t0 = time.perf_counter()
    for i, values in enumerate(chunk):
        try:
            sc = scenefile.from_dict(apply(scene, values), source="sweep case")
            eng.warp.check_kind(sc.kind)
            members.append((i, builder(sc)))
        except Exception as exc:
            rows[i].update(status="error", error=_message(exc), wall_time=0.0)
    if members:
        steps = eng.warp.record_cases([b for _, b in members], device=device,
                                      max_worlds=max_worlds)
        for (i, built), st in zip(members, steps, strict=True):
            try:
                if isinstance(st, Exception):
                    raise st
                rows[i].update(flatten_metrics(eng.metrics(eng.reduce(built, st))))
                rows[i]["status"], rows[i]["error"] = "ok", ""
            except Exception as exc:  # as run_case: the row records it
                rows[i]["status"], rows[i]["error"] = "error", _message(exc)
    elapsed = (time.perf_counter() - t0) / max(len(chunk), 1)
    for row in rows:
        row.setdefault("wall_time", elapsed)
    return rows


def run_task(scene: Mapping[str, Any], cases: Sequence[Mapping[str, float]],
             case_runner: CaseRunner | None) -> list[dict[str, Any]]:
    """A worker's task: its cases as one single-thread batch (``case_runner`` None), or
    one by one through a custom runner."""
    if case_runner is None or case_runner is run_case:
        return run_chunk(scene, cases, 1)
    return [case_runner(scene, c) for c in cases]


__all__ = ["BATCHED_KINDS", "CaseRunner", "METRICS_BATCH", "ROLLOUT_BATCH", "WARP_MAX_WORLDS",
           "error_row", "flatten_metrics", "preload", "run_case", "run_chunk", "run_chunk_warp",
           "run_task", "warp_engine"]
