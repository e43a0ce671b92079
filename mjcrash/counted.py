"""A process-wide setting held while any of several overlapping blocks runs.

MuJoCo's timer callback (:mod:`mjcrash.engine.timer`) and the BLAS thread limit
(:mod:`mjcrash.blas`) belong to the process, not to a thread, and mjcrash changes them
for the time of a rollout or a reduction that may overlap others on other threads
(a sweep's). :class:`CountedSetting` counts the blocks under a lock: the first one in
applies the setting, the last one out restores what was there before, so no block
restores it under another's feet.
"""

from __future__ import annotations

import contextlib
import threading
from collections.abc import Callable, Iterator
from typing import Any

__all__ = ["CountedSetting"]


class CountedSetting:
    """``apply()`` when the first block enters (it returns what to restore), and
    ``restore(that)`` when the last one leaves."""

    def __init__(self, apply: Callable[[], Any], restore: Callable[[Any], None]) -> None:
        self._apply = apply
        self._restore = restore
        self._lock = threading.Lock()
        self._users = 0
        self._saved: Any = None

    @contextlib.contextmanager
    def held(self) -> Iterator[None]:
        """Run the block with the setting applied (nests and overlaps across threads)."""
        with self._lock:
            if self._users == 0:
                self._saved = self._apply()
            self._users += 1
        try:
            yield
        finally:
            with self._lock:
                self._users -= 1
                if self._users == 0:
                    saved, self._saved = self._saved, None
                    self._restore(saved)
