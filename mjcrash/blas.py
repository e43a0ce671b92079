"""One BLAS thread where mjcrash's reductions run: their products are small, and a
sweep's parallelism is across cases.

A run's reduction multiplies records by small vectors and matrices (``qvel @ coef``,
[n, nv] @ [nv]; 3D: [n, cells] @ [cells, 2]), which numpy's OpenBLAS splits over all
cores, its threads then spinning for the next call. Measured on this 2-core machine:

* a 12-case sweep of ``small_overlap_64kph`` on threads: 21 % of the process's CPU in
  OpenBLAS's thread server (``perf``: ``blas_thread_server``, ``exec_blas``), on the
  cores the other cases' rollouts need; with one BLAS thread it ran at 4.19 / 4.43 /
  4.89 cases/s against 3.58 / 3.74 / 3.94 with the default (three interleaved pairs);
* the reduction of one ``car_to_car_offset_50kph`` run: the same wall time (73 ms) on
  one BLAS thread as on two, 117 against 175 ms of the process's CPU.

1-D models (nv = 5) stay below OpenBLAS's threading size. ``np.einsum``, which needs
no BLAS, is 3 to 8 times slower for these products (measured), so the products stay
on BLAS, on one thread.

:func:`one_blas_thread` limits the process's BLAS libraries to one thread
(``threadpoolctl``) for the time of the block. The limit is the process's (OpenBLAS
with its own threads has one pool), so it is counted under a lock: the first of
overlapping blocks (sweep threads, a user's threads) sets it, the last one out puts
back what was there. threadpoolctl lets only one thread change OpenBLAS's limit (the
first to set it, until it lets go; others "silently do nothing"), so each change here
first clears that claim and lets go after it; other code of the process that calls
BLAS meanwhile runs on one thread too.
"""

from __future__ import annotations

import contextlib
from collections.abc import Callable, Iterator
from typing import Any

from .counted import CountedSetting

__all__ = ["on_one_blas_thread", "one_blas_thread"]


def _release_claim() -> None:
    """Let any thread change OpenBLAS's limit next (threadpoolctl's controlling thread;
    versions before 3.7 have no such claim: nothing to release)."""
    import threadpoolctl

    controller = getattr(threadpoolctl, "OpenBLASController", None)
    clear = getattr(controller, "clear_controlling_thread", None)
    if clear is not None:
        clear(force=True)


def _limit() -> Any:
    # imported on use: `mjcrash --help` need not load it (about 2 ms)
    from threadpoolctl import threadpool_limits

    _release_claim()
    limits = threadpool_limits(limits=1, user_api="blas")
    _release_claim()
    return limits


def _unlimit(limits: Any) -> None:
    _release_claim()
    limits.restore_original_limits()
    _release_claim()


_BLAS = CountedSetting(_limit, _unlimit)


@contextlib.contextmanager
def one_blas_thread() -> Iterator[None]:
    """Run the block with every BLAS library of the process on one thread (nests and
    overlaps across threads; see the module doc)."""
    with _BLAS.held():
        yield


def on_one_blas_thread(runner: Callable[..., Any], *args: Any) -> Any:
    """``runner(*args)`` on one BLAS thread (a Dask task: its worker runs one case at a
    time and other workers the others)."""
    with one_blas_thread():
        return runner(*args)
