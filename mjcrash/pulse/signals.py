"""Filters and integration of sampled signals: SAE J211 / ISO 6487 CFC filters,
velocity and displacement of an acceleration, input checks shared by the criteria."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

import numpy as np

#: The channel frequency classes of SAE J211-1 / ISO 6487.
CFC_CLASSES = (60, 180, 600, 1000)

#: wd = 2 pi CFC * constant: SAE J211-1 Appendix C and ISO 6487 (1.25 / 0.6).
_CORNER = {"SAE_J211": 2.0775, "ISO_6487": 1.25 / 0.6}

#: Lowest sample rate accepted, as a multiple of the CFC (see :func:`cfc_filter`).
MIN_RATE_PER_CFC = 10.0


# ---------------------------------------------------------------------------------
# Input checks


def as_signal(x: object, name: str, min_len: int = 2) -> np.ndarray:
    """``x`` as a finite 1-D float array of at least ``min_len`` samples (ValueError naming it)."""
    a = np.asarray(x, dtype=np.float64)
    if a.ndim != 1:
        raise ValueError(f"{name}: expected a 1-D array of samples, got shape {a.shape}")
    if a.size < min_len:
        raise ValueError(f"{name}: {a.size} samples, need at least {min_len}")
    bad = ~np.isfinite(a)
    if bad.any():
        i = int(np.flatnonzero(bad)[0])
        raise ValueError(f"{name}: sample {i} is {float(a[i])!r}; all samples must be finite "
                         f"({int(bad.sum())} non-finite)")
    return a


def positive(value: float, name: str) -> float:
    """``value`` as a finite float > 0 (ValueError naming it)."""
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} = {value!r}: must be a number") from None
    if not math.isfinite(v) or v <= 0.0:
        raise ValueError(f"{name} = {value!r}: must be a finite number > 0")
    return v


def finite(value: float, name: str) -> float:
    """``value`` as a finite float (ValueError naming it)."""
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} = {value!r}: must be a number") from None
    if not math.isfinite(v):
        raise ValueError(f"{name} = {value!r}: must be finite")
    return v


def time_axis(n: int, sample_rate: float, t0: float = 0.0) -> np.ndarray:
    """Sample times ``t0 + k / sample_rate`` (s), shape [n]."""
    return finite(t0, "t0") + np.arange(int(n)) / positive(sample_rate, "sample_rate")


# ---------------------------------------------------------------------------------
# CFC filter (SAE J211-1 Appendix C)


def cfc_coefficients(cfc: float, sample_rate: float, *,
                     standard: str = "SAE_J211") -> tuple[float, float, float, float, float]:
    """The J211 coefficients ``(a0, a1, a2, b1, b2)`` of one pass of the CFC filter.

    ``Y[n] = a0 X[n] + a1 X[n-1] + a2 X[n-2] + b1 Y[n-1] + b2 Y[n-2]`` with
    wd = 2 pi CFC k (k = 2.0775 for SAE J211, 1.25/0.6 for ISO 6487), T = 1/sample_rate,
    wa = tan(wd T / 2). ``cfc`` is the channel frequency class, *not* a cutoff.
    """
    cfc = positive(cfc, "cfc")
    fs = positive(sample_rate, "sample_rate")
    if standard not in _CORNER:
        raise ValueError(f"standard = {standard!r}: must be one of {sorted(_CORNER)}")
    if fs < MIN_RATE_PER_CFC * cfc:
        raise ValueError(
            f"sample_rate = {fs:g} Hz is too low for CFC {cfc:g}: the filter needs "
            f">= {MIN_RATE_PER_CFC:g} x CFC = {MIN_RATE_PER_CFC * cfc:g} Hz (SAE J211-1 "
            f"practice; the -3 dB corner of the class is at 1.667 x CFC)")
    wd = 2.0 * math.pi * cfc * _CORNER[standard]
    t = 1.0 / fs
    wa = math.sin(wd * t / 2.0) / math.cos(wd * t / 2.0)
    den = 1.0 + math.sqrt(2.0) * wa + wa * wa
    a0 = wa * wa / den
    b1 = -2.0 * (wa * wa - 1.0) / den
    b2 = (-1.0 + math.sqrt(2.0) * wa - wa * wa) / den
    return a0, 2.0 * a0, a0, b1, b2


def pad_signal(x: np.ndarray, n_pad: int, pad: str) -> np.ndarray:
    if pad == "none" or n_pad == 0:
        return x
    left = x[n_pad:0:-1]
    right = x[-2:-n_pad - 2:-1]
    if pad == "odd":
        left = 2.0 * x[0] - left
        right = 2.0 * x[-1] - right
    return np.concatenate([left, x, right])


def difference_pass(x: np.ndarray, coefficients: tuple[float, float, float, float, float]
                    ) -> np.ndarray:
    """One pass of the J211 difference equation over x [n], from the steady state of its
    first sample (past inputs and outputs equal to x[0]; the filter's gain at DC is 1).

    Written out as the standard gives it, a loop over samples (numpy's and scipy's
    filters would cost a second of import time for a millisecond of work).
    """
    a0, a1, a2, b1, b2 = coefficients
    xs = x.tolist()
    out = [0.0] * len(xs)
    x1 = x2 = y1 = y2 = xs[0]
    for i, xi in enumerate(xs):
        yi = a0 * xi + a1 * x1 + a2 * x2 + b1 * y1 + b2 * y2
        out[i] = yi
        x2, x1, y2, y1 = x1, xi, y1, yi
    return np.array(out)


def cfc_filter(signal: object, sample_rate: float, cfc: float = 60, *,
               standard: str = "SAE_J211", pad: Literal["odd", "even", "none"] = "odd",
               pad_time: float | None = None) -> np.ndarray:
    """Filter ``signal`` [n] with the channel frequency class filter ``cfc``.

    SAE J211-1 Appendix C: the 2-pole Butterworth difference equation of
    :func:`cfc_coefficients` run forward, then backward over the result (4 poles, zero
    phase, unit gain at DC, -3 dB at 1.667 x CFC for SAE J211). ``standard="ISO_6487"``
    uses 1.25/0.6 instead of 2.0775. The classes are 60, 180, 600 and 1000
    (:data:`CFC_CLASSES`); other positive values (e.g. CFC 20 for angular velocity)
    follow the same equation.

    Ends: J211 asks for data beyond each end of the interval of interest. The record is
    extended by ``pad_time`` (default max(10 ms, 1/CFC), at least the 10 ms J211 asks
    and about nine time constants of one pass) with its odd mirror image about each end
    sample (``2 x[0] - x[k]``: value *and* slope continue, so a record that starts or
    ends mid-pulse gets no step or kink; ``"even"`` mirrors the values only), and each
    pass starts from the steady state of its first sample (past inputs and outputs equal
    to it), so a constant record passes unchanged. The padding is cut off again.

    Raises ValueError for non-finite samples, fewer samples than the padding plus one
    (or than 3), and a sample rate below 10 x CFC.
    """
    x = as_signal(signal, "signal", min_len=3)
    coefficients, n_pad = _cfc_setup(x.size, sample_rate, cfc, standard, pad, pad_time)
    y = difference_pass(pad_signal(x, n_pad, pad), coefficients)
    y = difference_pass(y[::-1], coefficients)[::-1]
    return y[n_pad:n_pad + x.size] if n_pad else y


def _cfc_setup(n: int, sample_rate: float, cfc: float, standard: str, pad: str,
               pad_time: float | None) -> tuple[tuple[float, float, float, float, float], int]:
    """(difference-equation coefficients, end padding in samples) of :func:`cfc_filter`
    for a record of n samples; ValueError as it documents."""
    a0, a1, a2, b1, b2 = cfc_coefficients(cfc, sample_rate, standard=standard)
    fs = float(sample_rate)
    if pad not in ("odd", "even", "none"):
        raise ValueError(f"pad = {pad!r}: must be 'odd', 'even' or 'none'")
    if pad_time is None:
        pad_time = max(0.010, 1.0 / float(cfc))
    pad_time = finite(pad_time, "pad_time")
    if pad_time < 0:
        raise ValueError(f"pad_time = {pad_time!r}: must be >= 0")
    n_pad = 0 if pad == "none" else math.ceil(pad_time * fs - 1e-9)
    if n_pad >= n:
        raise ValueError(
            f"signal: {n} samples ({n / fs * 1e3:g} ms) is too short for the "
            f"{pad_time * 1e3:g} ms ({n_pad} samples) end padding; need more than "
            f"{n_pad} samples, or pass a shorter pad_time / pad='none'")
    return (a0, a1, a2, b1, b2), n_pad


def difference_pass_many(x: np.ndarray, coefficients: tuple[float, float, float, float, float]
                         ) -> np.ndarray:
    """:func:`difference_pass` of every row of x [B, n] at once: the recursion runs along
    the samples with numpy across the rows, the same operations in the same order, so
    each row of the result is bit for bit :func:`difference_pass` of that row. Pays
    from about ten rows (a numpy call per term and sample instead of a float one)."""
    a0, a1, a2, b1, b2 = coefficients
    cols = np.ascontiguousarray(np.asarray(x, dtype=float).T)  # [n, B]
    # the input terms of every sample at once, in the order of the sum of the scalar
    # pass: ((a0 x[i] + a1 x[i-1]) + a2 x[i-2]) + b1 y[i-1] + b2 y[i-2]
    x1 = np.concatenate([cols[:1], cols[:-1]])
    x2 = np.concatenate([cols[:1], cols[:1], cols[:-2]])[: len(cols)]
    fir = a0 * cols + a1 * x1 + a2 * x2
    out = np.empty_like(cols)
    tmp = np.empty(cols.shape[1])
    y1 = y2 = cols[0]
    for i in range(cols.shape[0]):
        yi = out[i]
        np.multiply(y1, b1, out=yi)
        np.add(fir[i], yi, out=yi)
        np.multiply(y2, b2, out=tmp)
        np.add(yi, tmp, out=yi)
        y2, y1 = y1, yi
    return out.T


def cfc_filter_many(signals: object, sample_rate: float, cfc: float = 60, *,
                    standard: str = "SAE_J211", pad: Literal["odd", "even", "none"] = "odd",
                    pad_time: float | None = None) -> np.ndarray:
    """:func:`cfc_filter` of every row of ``signals`` [B, n] (records of one length and
    sample rate, e.g. the same channel of a sweep's cases), vectorised across the rows:
    row b of the result [B, n] is bit for bit ``cfc_filter(signals[b], ...)``. Raises
    the ValueError :func:`cfc_filter` raises, for non-finite samples as well."""
    x = np.asarray(signals, dtype=float)
    if x.ndim != 2:
        raise ValueError(f"signals: shape {x.shape}, need [records, samples]")
    if x.shape[1] < 3 or not np.all(np.isfinite(x)):
        for row in x:  # the message of the single-record check
            as_signal(row, "signal", min_len=3)
    coefficients, n_pad = _cfc_setup(x.shape[1], sample_rate, cfc, standard, pad, pad_time)
    if n_pad and pad != "none":
        left, right = x[:, n_pad:0:-1], x[:, -2:-n_pad - 2:-1]
        if pad == "odd":
            left = 2.0 * x[:, :1] - left
            right = 2.0 * x[:, -1:] - right
        x_pad = np.concatenate([left, x, right], axis=1)
    else:
        x_pad = x
    y = difference_pass_many(x_pad, coefficients)
    y = difference_pass_many(y[:, ::-1], coefficients)[:, ::-1]
    return y[:, n_pad:n_pad + x.shape[1]] if n_pad else y


# ---------------------------------------------------------------------------------
# Integration and kinematics of a pulse


def velocity(accel: object, sample_rate: float, v0: float = 0.0, *,
             t0: float | None = None) -> np.ndarray:
    """Velocity (m/s) [n] from acceleration (m/s^2) [n].

    ``v0`` is the velocity at the first sample, or, with ``t0`` (s, time of the first
    sample), at t = 0 (the impact; for records with pre-trigger data). Trapezoid rule:
    exact for the piecewise-linear interpolant of the samples.
    """
    a = as_signal(accel, "accel")
    h = 1.0 / positive(sample_rate, "sample_rate")
    v = np.empty_like(a)
    v[0] = 0.0
    np.cumsum(0.5 * h * (a[1:] + a[:-1]), out=v[1:])
    if t0 is not None:
        v -= at_zero(a, v, np.zeros_like(v), h, t0)[0]
    return v + finite(v0, "v0")


def displacement(accel: object, sample_rate: float, v0: float = 0.0, x0: float = 0.0, *,
                 t0: float | None = None) -> np.ndarray:
    """Displacement (m) [n] from acceleration (m/s^2) [n].

    ``x0``, ``v0``: displacement and velocity at the first sample, or, with ``t0`` (s,
    time of the first sample), at t = 0. ``x[k+1] = x[k] + v[k] h + (2 a[k] + a[k+1])
    h^2 / 6``: the exact double integral of the piecewise-linear interpolant
    (consistent with :func:`velocity`).
    """
    a = as_signal(accel, "accel")
    h = 1.0 / positive(sample_rate, "sample_rate")
    v = velocity(a, sample_rate)
    x = np.empty_like(a)
    x[0] = 0.0
    np.cumsum(v[:-1] * h + (2.0 * a[:-1] + a[1:]) * (h * h / 6.0), out=x[1:])
    v0, x0 = finite(v0, "v0"), finite(x0, "x0")
    if t0 is None:
        return x0 + x + v0 * h * np.arange(a.size)
    vz, xz = at_zero(a, v, x, h, t0)
    t = time_axis(a.size, 1.0 / h, t0)
    return x0 + x - xz + (v0 - vz) * t


def delta_v(accel: object, sample_rate: float) -> float:
    """Speed lost over the record (m/s): ``-integral(a dt)``.

    Positive for a pulse that slows a vehicle moving in +x (J211 sign: a < 0). Over a
    whole barrier test this includes the rebound (delta-V = impact + rebound speed).
    """
    a = as_signal(accel, "accel")
    h = 1.0 / positive(sample_rate, "sample_rate")
    return float(-0.5 * h * np.sum(a[1:] + a[:-1]))




def cumtrapz(x: np.ndarray, h: float) -> np.ndarray:
    out = np.empty_like(x)
    out[0] = 0.0
    np.cumsum(0.5 * h * (x[1:] + x[:-1]), out=out[1:])
    return out


@dataclass(frozen=True)
class PulseKinematics:
    """Piecewise-polynomial motion from the impact instant (t = 0)."""

    t: np.ndarray  # [n] s
    a: np.ndarray  # [n] m/s^2
    v: np.ndarray  # [n] m/s, v(0) = impact speed
    x: np.ndarray  # [n] m, x(0) = 0
    h: float

    def at(self, i: int, tau: float) -> tuple[float, float]:
        """(v, x) at t[i] + tau, 0 <= tau <= h, on the interpolant."""
        a0, a1, h = self.a[i], self.a[i + 1], self.h
        da = (a1 - a0) / h
        v = self.v[i] + a0 * tau + 0.5 * da * tau * tau
        x = self.x[i] + self.v[i] * tau + 0.5 * a0 * tau * tau + da * tau ** 3 / 6.0
        return float(v), float(x)

    def locate(self, time: float) -> tuple[int, float]:
        i = int(np.clip(np.floor((time - self.t[0]) / self.h), 0, self.t.size - 2))
        return i, float(time - self.t[i])


def at_zero(a: np.ndarray, v: np.ndarray, x: np.ndarray, h: float,
             t0: float) -> tuple[float, float]:
    """(v, x) at t = 0 on the interpolant of a record starting at t0."""
    t = time_axis(a.size, 1.0 / h, t0)
    if not t[0] <= 0.0 <= t[-1]:
        raise ValueError(f"t0 = {t0!r}: time zero (impact) must lie within the record "
                         f"[{t[0]:g}, {t[-1]:g}] s")
    k = PulseKinematics(t, a, v, x, h)
    return k.at(*k.locate(0.0))
