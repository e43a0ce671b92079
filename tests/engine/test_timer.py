"""MuJoCo's profiling timer is off while the engine's rollouts run, and only then."""

from __future__ import annotations

import threading

import mujoco
import mujoco.batch
import numpy as np

from mjcrash import scenes
from mjcrash.engine import build, record
from mjcrash.engine.timer import timer_callback, timer_off


def _step_duration() -> float:
    """MjData.timer's step duration after one mj_step of a one-body model."""
    model = mujoco.MjModel.from_xml_string(
        "<mujoco><worldbody><body><freejoint/><geom size='0.1'/></body></worldbody></mujoco>")
    data = mujoco.MjData(model)
    mujoco.mj_step(model, data)
    return float(data.timer[int(mujoco.mjtTimer.mjTIMER_STEP)].duration)


def test_the_callback_is_reachable_and_off_only_inside():
    before = timer_callback()
    assert before is not None, "MuJoCo's mjcb_time symbol was not found: timer_off does nothing"
    assert before != 0, "import mujoco installs a timer; none was found"
    assert _step_duration() > 0.0, "with the timer on, mj_step must time itself"
    with timer_off():
        assert timer_callback() == 0, f"inside timer_off the callback is {timer_callback():#x}"
        assert _step_duration() == 0.0, "inside timer_off mj_step still timed itself"
        with timer_off():  # nested
            assert timer_callback() == 0
        assert timer_callback() == 0, "leaving a nested timer_off restored the timer early"
    assert timer_callback() == before, "the timer was not restored"


def test_overlapping_threads_restore_it_only_when_the_last_leaves():
    before = timer_callback()
    first_in, second_in, first_out = threading.Event(), threading.Event(), threading.Event()
    seen: dict[str, int | None] = {}

    def first() -> None:
        with timer_off():
            first_in.set()
            second_in.wait(10)
        first_out.set()

    def second() -> None:
        first_in.wait(10)
        with timer_off():
            second_in.set()
            first_out.wait(10)
            seen["after the first left"] = timer_callback()

    threads = [threading.Thread(target=first), threading.Thread(target=second)]
    for t in threads:
        t.start()
    for t in threads:
        t.join(20)
    assert seen["after the first left"] == 0, "a thread leaving restored the timer under another"
    assert timer_callback() == before, "the timer was not restored after both left"


def test_records_are_bit_for_bit_those_with_the_timer_on():
    built = build(scenes.load("frontal_56kph"))
    steps = record(built)
    batch = mujoco.batch.Batch(built.model, nsim=1, nthread=1)
    batch.reset(keyframe=[0])
    assert timer_callback() != 0
    out = batch.rollout(built.nsteps + 1, record=("qpos", "actuator_force"))
    n = built.nsteps
    np.testing.assert_array_equal(steps.qpos[1:], out["qpos"][0, :n],
                                  err_msg="qpos differs with the timer off")
    np.testing.assert_array_equal(steps.actuator_force, out["actuator_force"][0],
                                  err_msg="actuator_force differs with the timer off")


def test_the_recorder_steps_with_the_timer_off(monkeypatch):
    """engine.record_many's rollout runs inside timer_off (not just any block)."""
    import contextlib
    import importlib

    recorder = importlib.import_module("mjcrash.engine.record")  # the module, not the function

    seen: list[int | None] = []
    real = recorder.timer_off

    @contextlib.contextmanager
    def spy():
        with real():
            yield
            seen.append(timer_callback())

    monkeypatch.setattr(recorder, "timer_off", spy)
    record(build(scenes.load("frontal_56kph")))
    assert seen == [0], f"the rollout's timer callback: {seen} (expected one rollout, off)"
