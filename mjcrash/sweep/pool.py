"""A process pool for sweeps that survives its workers and never outlives its parent.

Why not :class:`concurrent.futures.ProcessPoolExecutor`: when one of its workers dies,
every pending task fails (``BrokenProcessPool``) and nothing says which case killed it;
Ctrl-C waits for the running tasks; its workers outlive a parent killed by SIGKILL; and
with the ``spawn``/``forkserver`` start methods every worker runs the user's main
script again. Here:

* each worker holds one task (a few cases) at a time, so the parent knows which cases
  a dead worker held. Those cases run again, each alone; a case whose own task kills
  its worker more than ``retries`` times is recorded as failed ("WorkerDied", with the
  exit status or signal). No other case is charged for it.
* Ctrl-C (KeyboardInterrupt in the parent) ends the workers at once (SIGTERM, then
  SIGKILL after :data:`GRACE` s) and returns within about a second; the rows that
  arrived before it are the caller's to keep.
* a worker dies with its parent: ``prctl(PR_SET_PDEATHSIG, SIGKILL)`` on Linux, and on
  every platform a lifeline pipe whose other end only the parent holds, watched by a
  thread (EOF: the parent is gone).
* workers ignore SIGINT (the parent decides), run in ``OUT/logs`` as their working
  directory, and send what they print (MuJoCo warnings, tracebacks) to
  ``OUT/logs/worker-N.log``, so nothing is written outside the sweep folder.

A worker is a fresh interpreter (``python -c``, :func:`worker_main`) with the parent's
environment and ``sys.path``; it imports the engine once and then runs tasks sent as
pickles over a socket pair. It inherits no threads and no other file descriptors.
"""

from __future__ import annotations

import contextlib
import ctypes
import logging
import multiprocessing.connection as mpc
import os
import pickle
import signal
import socket
import subprocess
import sys
import threading
import time
from collections import deque
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from ..blas import one_blas_thread
from .cases import CaseRunner, error_row, preload, run_task
from .spec import case_key

log = logging.getLogger(__name__)

#: s a worker gets to end after SIGTERM before SIGKILL
GRACE = 0.5
#: s between checks of the workers while waiting for results
POLL = 0.2
#: workers that may die before they can run a case, before the pool gives up
MAX_START_FAILURES = 3
_PR_SET_PDEATHSIG = 1
_BOOT = ("import signal; signal.signal(signal.SIGINT, signal.SIG_IGN); "
         "import sys, pickle; sys.path[:] = pickle.load(sys.stdin.buffer); "
         "from mjcrash.sweep.pool import worker_main; worker_main()")


def _die_with_parent(parent: int, lifeline_fd: int) -> None:
    """Arrange for this worker process to end when its parent (pid ``parent``) does."""
    if sys.platform.startswith("linux"):
        with contextlib.suppress(OSError, AttributeError):
            libc = ctypes.CDLL(None, use_errno=True)
            libc.prctl(_PR_SET_PDEATHSIG, signal.SIGKILL, 0, 0, 0)
    if os.getppid() != parent:  # the parent died before prctl took effect
        os._exit(1)

    def watch() -> None:
        with contextlib.suppress(OSError):
            while os.read(lifeline_fd, 1):  # the parent never writes: b"" is EOF
                pass
        os._exit(1)

    threading.Thread(target=watch, name="mjcrash-lifeline", daemon=True).start()


def worker_main() -> None:
    """Body of a worker process (started by :func:`run_pool`): stdin gives its setup
    (parent pid, lifeline fd, socket fd, scene, case runner), the socket its tasks."""
    setup = pickle.load(sys.stdin.buffer)
    _die_with_parent(setup["parent"], setup["lifeline"])
    conn = mpc.Connection(setup["socket"])
    scene, runner = setup["scene"], setup["case_runner"]
    if runner is None:
        preload()
    conn.send(("ready", os.getpid(), None))
    with one_blas_thread():  # the other workers run the other cases (mjcrash.blas)
        _serve(conn, scene, runner)


def _serve(conn: Any, scene: Mapping[str, Any], runner: CaseRunner | None) -> None:
    """A worker's task loop: run each task sent, reply with its rows, until told to
    stop or the parent goes."""
    while True:
        try:
            msg = conn.recv()
        except (EOFError, OSError):
            return
        if msg is None:
            return
        task_id, cases = msg
        try:
            reply: tuple = (task_id, run_task(scene, cases, runner), None)
        except Exception as exc:  # a case runner that raised: the task's cases failed
            reply = (task_id, None, f"{type(exc).__name__}: {exc}")
        conn.send(reply)


@dataclass
class _Worker:
    process: subprocess.Popen
    conn: Any  # multiprocessing.connection.Connection, the parent's end
    number: int
    task: int | None = None
    ready: bool = False  # it has imported the engine and said so
    done: int = 0  # tasks finished

    @property
    def log_name(self) -> str:
        return f"worker-{self.number}.log"


@dataclass
class _Tasks:
    """The queue of tasks and what each case has cost."""

    queue: deque = field(default_factory=deque)
    held: dict[int, list[Mapping[str, float]]] = field(default_factory=dict)
    deaths: dict[str, int] = field(default_factory=dict)
    next_id: int = 0


def _exit_text(code: int | None) -> str:
    if code is None:
        return "exit status unknown"
    if code < 0:
        try:
            return f"killed by signal {signal.Signals(-code).name}"
        except ValueError:
            return f"killed by signal {-code}"
    return f"exit status {code}"


def _spawn(number: int, logs: Path, lifeline_r: int, scene: Mapping[str, Any],
           case_runner: CaseRunner | None) -> _Worker:
    """Start worker ``number``: a fresh interpreter running :func:`worker_main`."""
    ours, theirs = socket.socketpair()
    try:
        setup = pickle.dumps({"parent": os.getpid(), "lifeline": lifeline_r,
                              "socket": theirs.fileno(), "scene": scene,
                              "case_runner": case_runner})
    except (pickle.PicklingError, AttributeError, TypeError) as exc:
        ours.close()
        theirs.close()
        raise ValueError(f"case_runner = {case_runner!r}: a worker process cannot receive it "
                         f"({exc}); pass a module-level function") from None
    with open(logs / f"worker-{number}.log", "ab") as out:
        proc = subprocess.Popen(
            [sys.executable, "-c", _BOOT], stdin=subprocess.PIPE, stdout=out,
            stderr=subprocess.STDOUT, cwd=logs, pass_fds=(lifeline_r, theirs.fileno()),
            close_fds=True)
    theirs.close()
    try:
        assert proc.stdin is not None
        proc.stdin.write(pickle.dumps(list(sys.path)) + setup)
        proc.stdin.close()
    except OSError:  # it died at once; the pool sees that as a start failure
        pass
    return _Worker(process=proc, conn=mpc.Connection(ours.detach()), number=number)


def run_pool(scene: Mapping[str, Any], cases: Sequence[Mapping[str, float]], *,
             nproc: int, per_task: int, logs: Path, on_rows: Callable[[list[dict]], None],
             case_runner: CaseRunner | None = None, retries: int = 2,
             on_idle: Callable[[], None] | None = None) -> None:
    """Run ``cases`` on ``nproc`` worker processes, ``per_task`` cases a task, calling
    ``on_rows`` (in this process) with each task's rows as it finishes. Returns when
    every case has a row; KeyboardInterrupt ends the workers and propagates.

    case_runner: as :func:`mjcrash.sweep.cases.run_task` (None: batches of the engine);
        a module-level function, importable by name in a fresh interpreter.
    retries: how often a case that killed its worker, alone in its task, runs again.
    on_idle: called every :data:`POLL` s or so while waiting (e.g. to flush rows).
    """
    tasks = _Tasks()
    for i in range(0, len(cases), max(1, per_task)):
        tasks.queue.append(list(cases[i:i + per_task]))
    if not tasks.queue:
        return
    logs.mkdir(parents=True, exist_ok=True)
    lifeline_r, lifeline_w = os.pipe()
    workers: list[_Worker] = []
    started = 0
    start_failures = 0

    def start() -> None:
        nonlocal started
        workers.append(_spawn(started, logs, lifeline_r, scene, case_runner))
        started += 1

    def dispatch(w: _Worker) -> None:
        held = tasks.queue.popleft()
        tid = tasks.next_id
        tasks.next_id += 1
        tasks.held[tid] = held
        w.task = tid
        try:
            w.conn.send((tid, held))
        except OSError:  # it died; the next wait sees it
            pass

    def died(w: _Worker) -> None:
        nonlocal start_failures
        workers.remove(w)
        with contextlib.suppress(OSError):
            w.conn.close()
        try:
            code = w.process.wait(GRACE)
        except subprocess.TimeoutExpired:
            w.process.kill()
            code = w.process.wait()
        if not w.ready:
            start_failures += 1
            if start_failures > MAX_START_FAILURES:
                raise RuntimeError(f"sweep worker processes die before they can run a case "
                                   f"({_exit_text(code)}); see {logs / w.log_name}")
        if w.task is None:
            return
        held = tasks.held.pop(w.task)
        if not w.ready:  # it never got to run them
            tasks.queue.appendleft(held)
            return
        log.warning("sweep worker %d died (%s) holding %d case(s)", w.number,
                    _exit_text(code), len(held))
        if len(held) > 1:  # which one? run each alone
            for c in reversed(held):
                tasks.queue.appendleft([c])
            return
        c = held[0]
        key = case_key(c)
        tasks.deaths[key] = tasks.deaths.get(key, 0) + 1
        if tasks.deaths[key] > retries:
            on_rows([error_row(c, f"WorkerDied: the worker process running this case alone "
                                  f"died {tasks.deaths[key]} times (last: {_exit_text(code)}; "
                                  f"its output: {logs / w.log_name})")])
        else:
            tasks.queue.appendleft([c])

    try:
        for _ in range(min(nproc, len(tasks.queue))):
            start()
        while tasks.queue or tasks.held:
            for w in workers:
                if w.task is None and tasks.queue:
                    dispatch(w)
            ready = mpc.wait([w.conn for w in workers], timeout=POLL)
            for w in [w for w in workers if w.conn in ready]:
                try:
                    tid, rows, error = w.conn.recv()
                except (EOFError, OSError):
                    died(w)
                    continue
                if tid == "ready":
                    w.ready = True
                    continue
                held = tasks.held.pop(tid)
                w.task = None
                w.done += 1
                on_rows(rows if error is None else [error_row(c, error) for c in held])
            for w in [w for w in workers if w.process.poll() is not None
                      and w.conn not in ready]:
                if not w.conn.poll():
                    died(w)
            if on_idle is not None:
                on_idle()
            missing = min(nproc, len(tasks.queue) + len(tasks.held)) - len(workers)
            for _ in range(max(0, missing)):
                start()
    finally:
        _stop(workers)
        os.close(lifeline_w)
        os.close(lifeline_r)


def _stop(workers: list[_Worker]) -> None:
    """End the workers: idle ones are asked to leave, busy ones terminated."""
    for w in workers:
        with contextlib.suppress(OSError, ValueError):
            if w.task is None:
                w.conn.send(None)
            else:
                w.process.terminate()
    deadline = time.monotonic() + GRACE
    for w in workers:
        with contextlib.suppress(subprocess.TimeoutExpired):
            w.process.wait(max(0.0, deadline - time.monotonic()))
    for w in workers:
        if w.process.poll() is None:
            w.process.kill()
            with contextlib.suppress(subprocess.TimeoutExpired):
                w.process.wait(GRACE)
        with contextlib.suppress(OSError):
            w.conn.close()


__all__ = ["GRACE", "run_pool", "worker_main"]
