"""A sweep runs its cases on one BLAS thread (mjcrash.blas) and gives the
process its BLAS threads back afterwards."""

from __future__ import annotations

import numpy as np
import sweep_helpers as h
from threadpoolctl import threadpool_info, threadpool_limits

from mjcrash import scenes, sweep


def _blas_threads() -> list[int]:
    return [i["num_threads"] for i in threadpool_info() if i["user_api"] == "blas"]


def test_cases_run_on_one_blas_thread_on_threads_and_in_workers(tmp_path):
    base = scenes.load("sedan_barrier_14mph")
    seen: list[list[int]] = []
    with threadpool_limits(limits=2, user_api="blas"):
        sweep.run_sweep(base, [{"speed": 5.0}, {"speed": 6.0}], tmp_path / "threads",
                        executor="threads", nthread=1,
                        progress=lambda done, total: seen.append(_blas_threads()))
        after = _blas_threads()
        sweep.run_sweep(base, [{"speed": float(v)} for v in (5, 6, 7)], tmp_path / "procs",
                        executor="processes", nthread=2, case_runner=h.blas_threads)
    assert seen and all(t == [1] * len(t) for t in seen), f"BLAS threads during the sweep: {seen}"
    assert after == [2] * len(after), f"BLAS threads after the sweep: {after}, were 2"
    table = sweep.read_table(tmp_path / "procs")
    np.testing.assert_array_equal(np.asarray(table.column("metric").to_pylist()), 1.0,
                                  err_msg="BLAS threads in the worker processes")
