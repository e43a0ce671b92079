"""MuJoCo's profiling timer, off while the engine's rollouts run.

``import mujoco`` installs a clock as MuJoCo's global timer callback (``mjcb_time``,
in C: the Python-level ``mujoco.get_mjcb_time()`` does not show it and
``set_mjcb_time(None)`` does not remove it), so that ``MjData.timer`` fills for
viewers and profilers. ``mj_step`` then reads the clock about twenty times a step
(every pipeline stage, start and end). Measured with ``perf`` on ``frontal_56kph``: a
fifth of the step's time in ``clock_gettime``; stepping it in C with the clock off took
2.41 us a step against 3.17 us with it (the fastest of 25 interleaved runs), the same
model without its laws 1.79 against 2.60 us. In a 3D scene (about 100 us a step) the
clock is lost in the noise.

mjcrash reads no ``MjData.timer``, so :func:`timer_off` sets the callback to NULL for
the time of a rollout and puts back what was there. The callback is process-global: the
first of overlapping rollouts (sweep threads) takes it off, the last one out restores
it (counted under a lock), so a rollout on one thread never restores it under
another's feet. While a rollout runs, MuJoCo code on other threads of the process sees
no timer either (their ``MjData.timer`` stays at zero for that time); nothing else
changes: the timer callback has no effect on the physics (the records are bit for
bit the same, ``tests/engine/test_timer.py``).

Where the symbol cannot be reached (another MuJoCo build), :func:`timer_off` does
nothing: the run is the same, only slower.
"""

from __future__ import annotations

import contextlib
import ctypes
import pathlib
from collections.abc import Iterator

import mujoco

from ..counted import CountedSetting

__all__ = ["timer_callback", "timer_off"]

_slot: ctypes.c_void_p | None = None
_looked = False


def _callback_slot() -> ctypes.c_void_p | None:
    """MuJoCo's ``mjcb_time`` global as a ctypes pointer (None if not found)."""
    global _slot, _looked
    if not _looked:  # looked up once; two threads doing it at once find the same
        found = None
        folder = pathlib.Path(mujoco.__file__).resolve().parent
        for lib in sorted(folder.glob("libmujoco.so*")) + sorted(folder.glob("libmujoco*.dylib")):
            try:
                found = ctypes.c_void_p.in_dll(ctypes.CDLL(str(lib)), "mjcb_time")
                break
            except (OSError, ValueError):
                continue
        _slot, _looked = found, True
    return _slot


def timer_callback() -> int | None:
    """The address MuJoCo's timer callback holds now (0: none; None: not reachable)."""
    slot = _callback_slot()
    return None if slot is None else (slot.value or 0)


def _take_off() -> int | None:
    slot = _callback_slot()
    assert slot is not None
    saved = slot.value
    slot.value = None
    return saved


def _put_back(saved: int | None) -> None:
    slot = _callback_slot()
    assert slot is not None
    slot.value = saved


_TIMER = CountedSetting(_take_off, _put_back)


@contextlib.contextmanager
def timer_off() -> Iterator[None]:
    """Run the block with MuJoCo's timer callback off (see the module doc); nests and
    overlaps across threads; the callback there before the first entry is restored
    when the last one leaves."""
    if _callback_slot() is None:
        yield
        return
    with _TIMER.held():
        yield
