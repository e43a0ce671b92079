"""sweep.blas: one BLAS thread for the block, restored after it."""

from __future__ import annotations

from threadpoolctl import threadpool_info

from mjcrash.sweep import blas


def _blas_threads() -> list[int]:
    return [i["num_threads"] for i in threadpool_info() if i["user_api"] == "blas"]


def test_one_blas_thread_limits_nests_and_restores():
    # the process's own setting, no outer threadpoolctl limit: one held elsewhere keeps
    # a thread's own limit from showing (threadpoolctl 3.8, OpenBLAS 0.3.31, measured)
    before = _blas_threads()
    assert before, "numpy loaded no BLAS library threadpoolctl can see"
    with blas.one_blas_thread():
        assert _blas_threads() == [1] * len(before), _blas_threads()
        with blas.one_blas_thread():
            assert _blas_threads() == [1] * len(before)
        assert _blas_threads() == [1] * len(before), "leaving a nested block restored early"
    assert _blas_threads() == before, f"not restored after the block: {_blas_threads()}"
