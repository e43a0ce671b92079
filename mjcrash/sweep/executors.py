"""Running a sweep: the cases of a design, on threads, processes or Dask, into its folder.

Execution (``executor=``):

* ``"threads"``: cases with the same model structure and step count run together in
  ``mujoco.batch`` C threads, each on its own compiled model; the Python reduction of
  each case to its metrics follows. Results are bit for bit those of one case run alone.
* ``"processes"``: worker processes (:mod:`mjcrash.sweep.pool`); each task is a few
  cases run as one single-thread ``mujoco.batch`` (bit for bit the same results). A
  worker that dies has its cases run again, each alone; a case that keeps killing its
  worker is recorded as failed. Ctrl-C stops the workers at once; workers end with
  their parent.
* ``"dask"``: Dask distributed; pass ``client=`` (a ``dask.distributed.Client``) or
  ``scheduler=`` (its address). Tasks of a worker that dies are retried by Dask.
* ``"auto"`` (default): the first :data:`PROBE_PER_THREAD` cases per thread run on
  threads; from what they cost, :func:`choose_executor` picks threads or processes for
  the rest (threads for small sweeps and on one core).

Nothing is lost: finished cases are written as they finish (at most
:data:`FLUSH_SECONDS` after), as part files of the table (:mod:`mjcrash.sweep.table`),
so an interrupted sweep leaves a valid table of what finished. ``resume=True`` skips the
cases already in it (finished or failed) and refuses a folder made with another base
scene, another design or another engine, naming the difference; ``retry_failed=True``
also runs the failed cases again, and their new rows replace the old.

Engine (``engine=``): "cpu" (default), or "warp": the 1-D cases of one structure and
step count run as the worlds of one MJWarp model (float32; at most
:data:`~mjcrash.sweep.cases.WARP_MAX_WORLDS` worlds a model), in this process on one
runner whatever ``executor`` says ("auto" and "threads" are accepted; "processes" and
"dask" are refused). The folder's ``sweep.json`` records the engine (``"engine"``).
"""

from __future__ import annotations

import json
import logging
import os
import time
import uuid
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

from ..blas import on_one_blas_thread, one_blas_thread
from ..io import scenefile
from ..model import Scenario
from .cases import (
    WARP_MAX_WORLDS,
    CaseRunner,
    error_row,
    preload,
    run_case,
    run_chunk,
    run_chunk_warp,
    warp_engine,
)
from .pool import run_pool
from .spec import Design, case_key, dimension_of
from .table import (
    LOGS,
    drop_superseded,
    part_files,
    read_spec,
    read_table,
    remove_temporaries,
    rows_by_status,
    unify_parts,
    write_part,
    write_spec,
)

log = logging.getLogger(__name__)

Executor = Literal["auto", "threads", "processes", "dask"]
EXECUTORS: tuple[str, ...] = ("auto", "threads", "processes", "dask")
#: the engines a sweep runs on: "cpu" (MuJoCo, C plugin), "warp" (MuJoCo Warp, 1-D)
ENGINES: tuple[str, ...] = ("cpu", "warp")
#: s: finished rows wait at most this long in memory before they are written
FLUSH_SECONDS = 2.0
#: s of wall time to start the worker processes (a fresh interpreter importing the
#: engine: about 1.7 CPU-s each, measured by analysis/bench_sweep.py on 2 cores)
WORKER_START_S = 2.0
#: cases "auto" runs on threads first, per thread, to measure what a case costs
PROBE_PER_THREAD = 8
#: processes must be predicted at least this much faster (fraction) to be chosen
AUTO_MARGIN = 0.2


@dataclass(frozen=True)
class SweepSummary:
    """What a sweep did.

    total: cases of the design; run: rows written now; skipped: cases already in the
    table (resume); failed: rows written now with status "error"; failed_total: cases
    of the table whose newest row failed, after this run; seconds: wall time of the
    run; executor: the one that ran (after "auto" chose).
    """

    folder: Path
    total: int
    run: int
    skipped: int
    failed: int
    seconds: float
    failed_total: int = 0
    executor: str = ""

    @property
    def cases_per_second(self) -> float:
        return self.run / self.seconds if self.seconds > 0 else float("nan")


def choose_executor(remaining: int, nthread: int, cpu_per_case: float,
                    wall_per_case: float, *, load: float | None = None,
                    start_s: float = WORKER_START_S) -> str:
    """What "auto" runs the rest of a sweep on, once its first cases ran on threads.

    remaining: cases left; nthread: cores to use; cpu_per_case: CPU seconds a case took
    on threads (all threads of this process: C rollouts, Python build and reduction);
    wall_per_case: wall seconds per case there; load: the machine's load average
    (None: an idle machine).

    Threads run the Python part of every case one at a time (the GIL) and got
    ``cpu / wall`` cores; ``nthread`` worker processes would get their fair share of the
    machine beside the other work (the load beyond this sweep's), ``p = n * n / (n +
    others)`` cores. They are chosen only where ``p`` exceeds what threads got by 20 %,
    and where they are predicted at least :data:`AUTO_MARGIN` faster, their start
    included (``start_s`` a worker on a free core)::

        start_s * nthread / p + remaining * cpu_per_case / p
            < (1 - AUTO_MARGIN) * remaining * wall_per_case

    So: never on one core, never for a small sweep, never on a machine other work keeps
    busy (there, ``analysis/bench_sweep.py`` measured threads faster at every size), and
    for a large one only where the Python share keeps threads from free cores (1-D
    scenes; the C rollouts of 3D cases already overlap on threads).
    """
    if nthread <= 1 or os.name != "posix" or remaining <= 0 or wall_per_case <= 0:
        return "threads"
    got = min(float(nthread), cpu_per_case / wall_per_case)
    others = max(0.0, (load or 0.0) - got)
    cores = nthread * nthread / (nthread + others)  # a fair share beside the others
    if cores <= 1.2 * got:
        return "threads"
    processes = start_s * nthread / cores + remaining * cpu_per_case / cores
    threads = remaining * wall_per_case
    return "processes" if processes < (1.0 - AUTO_MARGIN) * threads else "threads"


def _load() -> float | None:
    """The machine's 1-minute load average, or None where there is none."""
    try:
        return os.getloadavg()[0]
    except (AttributeError, OSError):
        return None


def _first_difference(a: Any, b: Any, path: str = "") -> str:
    """Where two JSON-like values first differ, as ``path: a != b``; "" if equal."""
    if isinstance(a, dict) and isinstance(b, dict):
        for k in sorted(set(a) | set(b), key=str):
            if k not in a or k not in b:
                return f"{path}{k}: {'missing' if k not in a else a[k]!r} != " \
                       f"{'missing' if k not in b else b[k]!r}"
            d = _first_difference(a[k], b[k], f"{path}{k}.")
            if d:
                return d
        return ""
    if isinstance(a, list) and isinstance(b, list):
        if len(a) != len(b):
            return f"{path.rstrip('.')}: {len(a)} entries != {len(b)}"
        for i, (x, y) in enumerate(zip(a, b, strict=True)):
            d = _first_difference(x, y, f"{path}{i}.")
            if d:
                return d
        return ""
    return "" if a == b else f"{path.rstrip('.')}: {a!r} != {b!r}"


def _check_resume(folder: Path, stored: Mapping[str, Any] | None, scene: Mapping[str, Any],
                  names: Sequence[str], design: Design | None, engine: str = "cpu") -> None:
    """Refuse to resume a table made with another base scene, another design or another
    engine."""
    where = f"{folder}: --resume"
    table_names = sorted(c[len("param."):] for c in read_table(folder).column_names
                         if c.startswith("param."))
    stored_names = sorted(stored.get("parameters") or table_names) if stored else table_names
    if stored_names and sorted(names) != stored_names:
        mine, theirs = set(names), set(stored_names)
        parts = []
        if theirs - mine:
            parts.append(f"the table varies {', '.join(sorted(theirs - mine))}, this run does not")
        if mine - theirs:
            parts.append(f"this run varies {', '.join(sorted(mine - theirs))}, the table does not")
        raise ValueError(f"{where} with another --vary set: {'; '.join(parts)}; use the "
                         "same --vary options, or another --out")
    if stored is None:
        return
    theirs_engine = stored.get("engine") or "cpu"  # folders from before the engine choice
    if theirs_engine != engine:
        raise ValueError(f"{where} with another engine (the table ran on --engine "
                         f"{theirs_engine}, this run on --engine {engine}); use --engine "
                         f"{theirs_engine}, or another --out")
    if "scene" in stored:
        diff = _first_difference(stored["scene"], json.loads(json.dumps(scene)))
        if diff:
            raise ValueError(f"{where} with another base scene than the table's (table != this "
                             f"run at {diff}); use the same scene, or another --out")
    if design is not None and stored.get("design"):
        diff = design.difference(Design.from_dict(stored["design"]),
                                 stored.get("dimensions"))
        if diff:
            raise ValueError(f"{where} with another design ({diff}); use the same --vary, "
                             "--samples, --sampling and --seed, or another --out")


def _dimensions(base: Scenario, names: Sequence[str]) -> dict[str, str]:
    """Parameter name -> dimension of its scene field (for plot units)."""
    out = {}
    for n in names:
        try:
            out[n] = dimension_of(base, n)
        except ValueError:  # not a scene field: its cases will say so
            pass
    return out


class _Writer:
    """Buffers finished rows and writes them as parts: every ``rows`` rows, when the
    oldest has waited :data:`FLUSH_SECONDS` (checked as rows come and, on processes,
    while waiting), and on :meth:`flush`."""

    def __init__(self, folder: Path, total: int, rows: int,
                 progress: Callable[[int, int], None] | None) -> None:
        self.folder, self.total, self.rows, self.progress = folder, total, max(1, rows), progress
        self.buffer: list[dict[str, Any]] = []
        self.finished = self.failed = 0
        self.keys: list[str] = []
        self.since = time.monotonic()

    def add(self, rows: Sequence[dict[str, Any]]) -> None:
        if not self.buffer:
            self.since = time.monotonic()
        self.buffer.extend(rows)
        if len(self.buffer) >= self.rows:
            self.flush()
        else:
            self.tick()

    def tick(self) -> None:
        """Write the buffer if its oldest row has waited :data:`FLUSH_SECONDS`."""
        if self.buffer and time.monotonic() - self.since >= FLUSH_SECONDS:
            self.flush()

    def flush(self) -> None:
        rows, self.buffer, self.since = self.buffer, [], time.monotonic()
        if not rows:
            return
        write_part(self.folder, rows)
        self.finished += len(rows)
        self.failed += sum(r.get("status") != "ok" for r in rows)
        self.keys += [str(r["case"]) for r in rows]
        if self.progress is not None:
            self.progress(self.finished, self.total)


def run_sweep(base: Scenario, cases: Sequence[Mapping[str, float]] | Design,
              out: str | os.PathLike[str], *, executor: Executor = "auto",
              nthread: int = 0, chunk: int | None = None, resume: bool = False,
              retry_failed: bool = False, client: Any = None, scheduler: str | None = None,
              progress: Callable[[int, int], None] | None = None,
              retries: int = 2, case_runner: CaseRunner | None = None,
              engine: str = "cpu", warp_device: str | None = None) -> SweepSummary:
    """Run the cases of a sweep of ``base`` and write its table into folder ``out``.

    cases: a :class:`Design` (stored in the folder, so that a resume with another one is
        refused) or the cases themselves (parameter name -> value, SI).
    nthread: threads (threads executor) or processes (processes executor); 0: all CPUs.
    chunk: cases per batch of the threads executor (default: 32 per thread).
    resume: skip the cases already in the table. retry_failed: run its failed cases again
        (implies resume).
    progress: called with (finished, total) after each part is written.
    retries: how often a case whose worker process died runs again (processes and dask).
    case_runner: runs one case from (scene dict, parameter values) into a row (processes
        and dask executors; for tests and custom metrics); must not raise; for processes
        a module-level function. None: the engine's batches.
    engine: "cpu" (MuJoCo with the C plugin) or "warp" (MuJoCo Warp in this process, the
        1-D families only; ImportError naming the install command without the extra;
        ``chunk`` default :data:`~mjcrash.sweep.cases.WARP_MAX_WORLDS`).
    warp_device: the Warp device (default: a GPU when there is one, else the CPU).
    """
    if executor not in EXECUTORS:
        raise ValueError(f"executor = {executor!r}: must be one of {', '.join(EXECUTORS)}")
    if engine not in ENGINES:
        raise ValueError(f"engine = {engine!r}: must be one of {', '.join(ENGINES)}")
    if engine == "warp":
        if executor in ("processes", "dask"):
            raise ValueError(f"executor = {executor!r} with engine 'warp': the Warp engine "
                             "runs its cases in this process as the worlds of one model; "
                             "use executor 'auto' or 'threads' (both run it in process)")
        if case_runner is not None:
            raise ValueError("case_runner with engine 'warp': the Warp engine runs its own "
                             "cases; leave case_runner out")
    if executor == "processes" and os.name != "posix":
        raise ValueError("executor = 'processes': needs a POSIX system; use 'threads' or 'dask'")
    folder = Path(out)
    design = cases if isinstance(cases, Design) else None
    case_list = design.cases() if design is not None else [dict(c) for c in cases]
    names = sorted(design.names) if design is not None else \
        sorted({k for c in case_list for k in c})
    if any(sorted(c) != names for c in case_list):
        raise ValueError(f"cases: every case must give the same parameters ({', '.join(names)})")
    resume = resume or retry_failed
    device = warp_engine(warp_device, base.kind) if engine == "warp" else None
    scene = scenefile.to_dict(base)
    stored = read_spec(folder) if folder.is_dir() else None
    if folder.is_dir() and part_files(folder):
        if not resume:
            raise FileExistsError(f"{folder}: holds a sweep already; pass resume=True (--resume)"
                                  " to continue it, or choose another folder")
        _check_resume(folder, stored, scene, names, design, engine)
    elif stored is not None and resume:
        _check_resume(folder, stored, scene, names, design, engine)
    folder.mkdir(parents=True, exist_ok=True)
    if remove_temporaries(folder):
        log.info("%s: removed half-written parts of an interrupted sweep", folder)
    write_spec(folder, {"scene": scene, "parameters": names,
                        "dimensions": _dimensions(base, names),
                        "design": design.to_dict() if design is not None else None,
                        "engine": engine})
    ok, failed_before = rows_by_status(read_table(folder)) if resume else (set(), set())
    skip = ok if retry_failed else ok | failed_before
    todo = [c for c in case_list if case_key(c) not in skip]
    skipped = len(case_list) - len(todo)
    ncpu = os.cpu_count() or 1
    nthread = nthread or ncpu
    size = chunk or (WARP_MAX_WORLDS if engine == "warp" else 32 * nthread)
    writer = _Writer(folder, len(todo), max(size // 4, 1), progress)
    t0 = time.perf_counter()
    ran = executor
    with one_blas_thread():  # the cases are the parallelism (mjcrash.blas)
        try:
            rest = todo
            if engine == "warp":  # one runner in this process: its worlds are the parallelism
                ran = f"warp on {device}"
                for start in range(0, len(rest), size):
                    writer.add(run_chunk_warp(scene, rest[start:start + size], device=device))
                rest, executor = [], "threads"  # nothing is left for the executors below
            elif executor == "auto":  # a first chunk on threads says what a case costs
                probe = rest[:min(size, PROBE_PER_THREAD * nthread)] if nthread > 1 else rest[:size]
                preload()  # the engine's import is not a case's cost
                c0, w0 = time.process_time(), time.perf_counter()
                writer.add(run_chunk(scene, probe, nthread))
                n = max(len(probe), 1)
                rest = rest[len(probe):]
                ran = choose_executor(len(rest), nthread, (time.process_time() - c0) / n,
                                      (time.perf_counter() - w0) / n, load=_load())
                log.info("sweep: auto runs %d cases on %s after %d on threads", len(rest), ran,
                         len(probe))
                executor = ran  # type: ignore[assignment]
                if ran == "processes":
                    ran = "threads, then processes"
            if executor == "threads":
                for start in range(0, len(rest), size):
                    writer.add(run_chunk(scene, rest[start:start + size], nthread))
            elif executor == "processes":
                # a few cases a task: a worker runs them as one mujoco.batch
                per_task = max(1, min(16, len(rest) // (4 * nthread) or 1))
                run_pool(scene, rest, nproc=nthread, per_task=per_task, logs=folder / LOGS,
                         on_rows=writer.add, case_runner=case_runner, retries=retries,
                         on_idle=writer.tick)
            else:
                _run_dask(scene, rest, writer, client, scheduler, retries, case_runner or run_case)
        finally:
            writer.flush()
            if retry_failed:
                drop_superseded(folder, set(writer.keys) & failed_before)
            unify_parts(folder)
    _, failed_now = rows_by_status(read_table(folder))
    return SweepSummary(folder=folder, total=len(case_list), run=writer.finished,
                        skipped=skipped, failed=writer.failed, seconds=time.perf_counter() - t0,
                        failed_total=len(failed_now & {case_key(c) for c in case_list}),
                        executor=ran)


def _run_dask(scene: Mapping[str, Any], todo: Sequence[Mapping[str, float]], writer: _Writer,
              client: Any, scheduler: str | None, retries: int, runner: CaseRunner) -> None:
    from dask.distributed import Client
    from dask.distributed import as_completed as dask_completed

    own = client is None
    if own:
        if scheduler is None:
            raise ValueError("executor 'dask' needs client= or scheduler= (an address)")
        client = Client(scheduler)
    try:
        # a task whose worker dies is rescheduled by Dask itself (up to its
        # distributed.scheduler.allowed-failures); ``retries`` covers exceptions
        futures = {client.submit(on_one_blas_thread, runner, scene, c,
                                 key=f"mjcrash-{uuid.uuid4().hex}", retries=retries,
                                 pure=False): c for c in todo}
        try:
            for fut in dask_completed(list(futures)):
                try:
                    writer.add([fut.result()])
                except Exception as exc:  # KilledWorker: the case keeps killing workers
                    writer.add([error_row(futures[fut], f"{type(exc).__name__}: {exc}")])
        finally:
            client.cancel(list(futures))
    finally:
        if own:
            client.close()


__all__ = ["ENGINES", "EXECUTORS", "Executor", "SweepSummary", "WORKER_START_S", "choose_executor",
           "run_sweep"]
