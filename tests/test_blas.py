"""mjcrash.blas: one BLAS thread for the block, counted across threads, restored by the
last one out; a 3D reduction runs inside it."""

from __future__ import annotations

import dataclasses
import threading

from threadpoolctl import threadpool_info, threadpool_limits

from mjcrash import blas, engine, scenes
from mjcrash.engine import build, record, reduce


def _blas_threads() -> list[int]:
    return [i["num_threads"] for i in threadpool_info() if i["user_api"] == "blas"]


def test_one_blas_thread_limits_nests_and_restores():
    before = _blas_threads()
    assert before, "numpy loaded no BLAS library threadpoolctl can see"
    with blas.one_blas_thread():
        assert _blas_threads() == [1] * len(before), _blas_threads()
        with blas.one_blas_thread():
            assert _blas_threads() == [1] * len(before)
        assert _blas_threads() == [1] * len(before), "leaving a nested block restored early"
    assert _blas_threads() == before, f"not restored after the block: {_blas_threads()}"


def test_overlapping_threads_restore_only_when_the_last_leaves():
    first_in, second_in, first_out = threading.Event(), threading.Event(), threading.Event()
    seen: dict[str, list[int]] = {}

    def first() -> None:
        with blas.one_blas_thread():
            first_in.set()
            second_in.wait(10)
        first_out.set()

    def second() -> None:
        first_in.wait(10)
        with blas.one_blas_thread():
            second_in.set()
            first_out.wait(10)
            seen["after the first left"] = _blas_threads()

    with threadpool_limits(limits=2, user_api="blas"):
        threads = [threading.Thread(target=first), threading.Thread(target=second)]
        for t in threads:
            t.start()
        for t in threads:
            t.join(20)
        after = _blas_threads()
    assert set(seen["after the first left"]) == {1}, \
        f"a thread leaving restored the BLAS threads under another: {seen}"
    assert set(after) == {2}, f"not restored after both left (the last one out, on " \
        f"another thread than the first in): {after}"


def test_a_3d_reduction_runs_on_one_blas_thread(monkeypatch):
    built = build(scenes.load("small_overlap_64kph"))
    steps = record(built)
    family = engine.family_of(built.scenario)
    seen: list[list[int]] = []

    def spy(*args, **kwargs):
        seen.append(_blas_threads())
        return family.reduce(*args, **kwargs)

    monkeypatch.setattr(engine, "family_of", lambda sc: dataclasses.replace(family, reduce=spy))
    with threadpool_limits(limits=2, user_api="blas"):
        reduce(built, steps)
        after = _blas_threads()
    assert seen and set(seen[0]) == {1}, f"BLAS threads in a 3D reduction: {seen}"
    assert set(after) == {2}, f"BLAS threads after it: {after}"
