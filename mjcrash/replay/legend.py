"""Where a time plot's legend sits, and the value range that keeps it off the lines.

The viewer draws a plot's legend inside the plot, in one corner, over the lines. A
legend of n entries is ``LEGEND_BOX_PX + n * LEGEND_ROW_PX`` high and about
``LEGEND_TEXT_PX + LEGEND_CHAR_PX * (longest label)`` wide: figures measured on
screenshots of rerun 0.41 at the 1600 x 900 window of ``analysis/screenshots.py``.
:func:`value_range` widens a panel's value range on the legend's side (top or
bottom) until the lines under the legend's horizontal span pass clear of it, so the
legend covers headroom, never data, as far as the value axis stays readable: the
viewer labels ticks at powers of ten only, and only where they lie at least
``TICK_LABEL_PX`` apart, so a range grown past the point where the step would jump
tenfold keeps too few labels (one "0"); there the range stops growing. Numpy only.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

#: px, a legend's height beyond its rows (margins, and its inset from the plot corner)
LEGEND_BOX_PX = 16
#: px, one legend row
LEGEND_ROW_PX = 23
#: px, a legend's width beyond its text (colour dot, margins, inset), and one character
LEGEND_TEXT_PX = 40
LEGEND_CHAR_PX = 6.8
#: the legend's share of the plot height is capped here (room for the lines)
MAX_SHARE = 0.7
#: fraction of the range left between the lines and the legend or the plot edge
GAP = 0.04

#: px, the least spacing of the value axis' labelled ticks (powers of ten of the unit)
TICK_LABEL_PX = 21
#: a range grown for its legend keeps at least this many labelled ticks
MIN_LABELS = 4
#: a given base range keeps at least this many (else it is widened to its step)
MIN_BASE_LABELS = 3

CORNERS = ("LeftTop", "RightTop", "LeftBottom", "RightBottom")


def tick_step(lo: float, hi: float, height_px: float) -> float:
    """The step of the labelled ticks of a value axis from lo to hi over height_px: the
    least power of ten at least :data:`TICK_LABEL_PX` apart."""
    if not (hi > lo and height_px > 0):
        raise ValueError(f"tick_step({lo!r}, {hi!r}, {height_px!r}): needs hi > lo and "
                         f"height_px > 0")
    return 10.0 ** math.ceil(math.log10(TICK_LABEL_PX * (hi - lo) / height_px))


def labelled_ticks(lo: float, hi: float, height_px: float) -> int:
    """How many ticks the viewer labels on a value axis from lo to hi over height_px."""
    step = tick_step(lo, hi, height_px)
    return math.floor(hi / step) - math.ceil(lo / step) + 1


@dataclass(frozen=True)
class LegendBox:
    """A legend in a plot: its corner, and its size as fractions of the plot's width
    and height (0-1)."""

    corner: str
    width: float
    height: float

    def __post_init__(self) -> None:
        if self.corner not in CORNERS:
            raise ValueError(f"LegendBox.corner = {self.corner!r}: must be one of "
                             f"{', '.join(CORNERS)}")
        for name in ("width", "height"):
            value = getattr(self, name)
            if not 0.0 <= value <= 1.0:
                raise ValueError(f"LegendBox.{name} = {value!r}: must lie in [0, 1]")

    @property
    def top(self) -> bool:
        return self.corner.endswith("Top")

    @property
    def right(self) -> bool:
        return self.corner.startswith("Right")


def legend_box(corner: str, labels: Sequence[str], plot_px: tuple[float, float]) -> LegendBox:
    """The legend of ``labels`` in ``corner`` of a plot ``plot_px`` = (width, height) px."""
    width_px, height_px = plot_px
    if width_px <= 0 or height_px <= 0:
        raise ValueError(f"plot_px = {plot_px!r}: width and height must be > 0")
    longest = max((len(s) for s in labels), default=0)
    wide = (LEGEND_TEXT_PX + LEGEND_CHAR_PX * longest) / width_px
    high = (LEGEND_BOX_PX + LEGEND_ROW_PX * len(labels)) / height_px
    return LegendBox(corner, min(1.0, wide), min(1.0, high))


@dataclass(frozen=True)
class ValueRange:
    """A plot's value range (lo < hi, display units) and whether its legend keeps clear
    of the lines there (False: a legend too tall for the plot, or one that would need
    more headroom than a readable axis allows)."""

    lo: float
    hi: float
    clear: bool


def value_range(lines: Sequence[tuple[np.ndarray, np.ndarray]], box: LegendBox, *,
                base: tuple[float, float] | None = None,
                height_px: float | None = None) -> ValueRange | None:
    """The value range of a plot of ``lines`` [(t [n], y [n]), ...] whose legend is
    ``box``: ``base`` (None: the lines' own extent with a margin of :data:`GAP`),
    widened on the legend's side so that every line within ``base`` passes under the
    legend's horizontal span (its share of the time axis, measured from the plot's time
    extent) no closer than :data:`GAP` to it. Lines leaving ``base`` somewhere are cut
    on purpose (``base`` set by the reference pulse) and are not kept clear.
    height_px: the plot's height; given, the range grows only as far as its labelled
    ticks stay at least :data:`MIN_LABELS` or keep the step of the range before growing
    (then the legend is not clear); a ``base`` that would keep fewer than
    :data:`MIN_BASE_LABELS` labelled ticks there is first widened out to multiples of its
    tick step. None when there is nothing finite to plot and no base.
    """
    finite = [(np.asarray(t, float), np.asarray(y, float)) for t, y in lines]
    finite = [(t[np.isfinite(y)], y[np.isfinite(y)]) for t, y in finite]
    finite = [(t, y) for t, y in finite if len(y)]
    if base is None:
        if not finite:
            return None
        lo, hi = min(float(y.min()) for _t, y in finite), max(float(y.max()) for _t, y in finite)
        if hi == lo:
            lo, hi = lo - 1.0, hi + 1.0
        pad = GAP * (hi - lo)
        lo, hi = lo - pad, hi + pad
    else:
        lo, hi = base
        if not hi > lo:
            raise ValueError(f"base = {base!r}: hi must exceed lo")
        if height_px is not None and labelled_ticks(lo, hi, height_px) < MIN_BASE_LABELS:
            # a range just past a power of ten labels only 2 ticks: out to its step
            step = tick_step(lo, hi, height_px)
            lo, hi = math.floor(lo / step) * step, math.ceil(hi / step) * step
    if not finite:
        return ValueRange(lo, hi, True)
    t0 = min(float(t.min()) for t, _y in finite)
    t1 = max(float(t.max()) for t, _y in finite)
    span = (t1 - t0) * min(1.0, box.width + GAP)
    tall = box.height + GAP > MAX_SHARE
    share = min(MAX_SHARE, box.height + GAP)
    values = []
    for t, y in finite:
        if y.min() < lo or y.max() > hi:
            continue  # cut by the base range on purpose
        under = t >= t1 - span if box.right else t <= t0 + span
        values.append(y[under])
    values = [v for v in values if len(v)]
    if not values:
        return ValueRange(lo, hi, not tall)
    if box.top:
        top = max(float(v.max()) for v in values)
        # (hi - top) / (hi - lo) >= share  <=>  hi >= (top - share * lo) / (1 - share)
        grown = lo, max(hi, (top - share * lo) / (1.0 - share))
    else:
        bottom = min(float(v.min()) for v in values)
        grown = min(lo, (bottom - share * hi) / (1.0 - share)), hi
    if height_px is None or labelled_ticks(*grown, height_px) >= MIN_LABELS:
        return ValueRange(*grown, not tall)
    # the widest range that keeps the step of the range before growing
    widest = 0.999 * tick_step(lo, hi, height_px) * height_px / TICK_LABEL_PX
    if grown[1] - grown[0] <= widest:
        return ValueRange(*grown, not tall)
    if box.top:
        return ValueRange(lo, lo + widest, False)
    return ValueRange(hi - widest, hi, False)
