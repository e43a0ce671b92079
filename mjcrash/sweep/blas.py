"""One BLAS thread while a sweep runs: its parallelism is across cases.

A case's reduction multiplies records by small vectors and matrices, which numpy's
OpenBLAS splits over all cores and whose threads then spin-wait for the next call,
on the cores the other cases' C rollouts need. Measured with ``perf`` on a 12-case
sweep of ``small_overlap_64kph`` on threads (2 cores): 21 % of the process's CPU in
OpenBLAS's thread server (``blas_thread_server``, ``exec_blas``); the same sweep with
one BLAS thread ran at 4.19 / 4.43 / 4.89 cases/s against 3.58 / 3.74 / 3.94 with the
default (three interleaved pairs). 1-D models (nv = 5) are below OpenBLAS's threading
size: no change there. A single 3D run's reduction pays the same spin (117 against
175 ms of CPU for ``car_to_car_offset_50kph`` with one BLAS thread, at the same wall
time); it is not limited there because the limit is the process's (below), and
``np.einsum``, which needs no BLAS, is 3 to 8 times slower for these products
(measured).

:func:`one_blas_thread` limits the process's BLAS libraries to one thread
(``threadpoolctl``) for the time of the block and then puts back what was there.
``run_sweep`` enters it on the thread that calls it, a worker process for its life,
a Dask task for its case. The limit is the process's: threads the block starts obey it
(measured: a product on another thread ran at 1.00 CPU-s per wall-s while the limit
was held, 2.00 without). Not counted across threads: overlapping blocks on several
threads restore in the order they leave.
"""

from __future__ import annotations

import contextlib
from collections.abc import Callable, Iterator
from typing import Any

__all__ = ["on_one_blas_thread", "one_blas_thread"]


@contextlib.contextmanager
def one_blas_thread() -> Iterator[None]:
    """Run the block with every BLAS library of the process on one thread."""
    # imported on use: `mjcrash --help` need not load it (about 2 ms)
    from threadpoolctl import threadpool_limits

    with threadpool_limits(limits=1, user_api="blas"):
        yield


def on_one_blas_thread(runner: Callable[..., Any], *args: Any) -> Any:
    """``runner(*args)`` on one BLAS thread (a Dask task: its worker runs one case at a
    time and other workers the others)."""
    with one_blas_thread():
        return runner(*args)
