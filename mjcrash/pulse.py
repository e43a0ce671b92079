"""Crash-pulse signal processing and criteria: pure functions of sampled signals.

Everything here works on plain arrays sampled at a constant rate, so it applies the
same way to a :class:`~mjcrash.result.Result` channel (``result["car/cabin/a"]``,
``sample_rate=result.scenario.output_rate``, ``t0=result.time[0]``) and to a test
channel (``ch.values``, ``ch.sample_rate``, ``t0=ch.t_start``). Only numpy, scipy and
:mod:`mjcrash.units` are used.

Units and signs
---------------
* SI in, SI out: s, m, m/s, m/s^2, N. Criteria defined in g (HIC, ASI limits) are
  converted internally with :data:`~mjcrash.units.G0`; limits are passed in m/s^2.
* Signals are ``[n]`` arrays sampled at ``sample_rate`` (Hz); sample ``k`` is at
  ``t0 + k / sample_rate`` (s), where t = 0 is first contact (impact).
* Accelerations follow SAE J211 (x forward): a vehicle moving forward (+x) into a
  barrier has a *negative* x acceleration, as in NHTSA X channels and in an mjcrash
  Result. Quantities the field reports as positive numbers come out positive:
  ``delta_v`` (speed lost), dynamic crush, ESW, TESW E, fitted pulse amplitudes, OLC,
  THIV and PHD. Velocities are forward positive (the impact speed ``impact_speed``
  > 0); a rebound velocity is reported as a positive speed away from the barrier.

Integration
-----------
:func:`velocity` and :func:`displacement` integrate the piecewise-linear interpolant of
the samples exactly (trapezoid for v, the matching cubic for x), so a pulse that is
linear between samples (a TESW, a square wave) gives exact velocities, crush and
crush time; zero crossings are solved on the interpolant, not snapped to samples.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

import numpy as np
from scipy import optimize
from scipy import signal as sps

from .units import G0

__all__ = [
    "CFC_CLASSES",
    "AsiResult",
    "HalfSineFit",
    "HicResult",
    "Iso18571Rating",
    "OlcResult",
    "PulseSummary",
    "SineFit",
    "TeswFit",
    "ThivResult",
    "asi",
    "cfc_coefficients",
    "cfc_filter",
    "clip3ms",
    "delta_v",
    "displacement",
    "dynamic_crush",
    "esw",
    "half_sine_fit",
    "hic",
    "hic15",
    "hic36",
    "iso18571",
    "olc",
    "pulse_summary",
    "rebound_velocity",
    "restitution",
    "sine_fit",
    "tesw_fit",
    "thiv",
    "time_axis",
    "velocity",
]

#: The channel frequency classes of SAE J211-1 / ISO 6487.
CFC_CLASSES = (60, 180, 600, 1000)

#: wd = 2 pi CFC * constant: SAE J211-1 Appendix C and ISO 6487 (1.25 / 0.6).
_CORNER = {"SAE_J211": 2.0775, "ISO_6487": 1.25 / 0.6}

#: Lowest sample rate accepted, as a multiple of the CFC (see :func:`cfc_filter`).
MIN_RATE_PER_CFC = 10.0


# ---------------------------------------------------------------------------------
# Input checks


def _signal(x: object, name: str, min_len: int = 2) -> np.ndarray:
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


def _positive(value: float, name: str) -> float:
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} = {value!r}: must be a number") from None
    if not math.isfinite(v) or v <= 0.0:
        raise ValueError(f"{name} = {value!r}: must be a finite number > 0")
    return v


def _finite(value: float, name: str) -> float:
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} = {value!r}: must be a number") from None
    if not math.isfinite(v):
        raise ValueError(f"{name} = {value!r}: must be finite")
    return v


def time_axis(n: int, sample_rate: float, t0: float = 0.0) -> np.ndarray:
    """Sample times ``t0 + k / sample_rate`` (s), shape [n]."""
    return _finite(t0, "t0") + np.arange(int(n)) / _positive(sample_rate, "sample_rate")


# ---------------------------------------------------------------------------------
# CFC filter (SAE J211-1 Appendix C)


def cfc_coefficients(cfc: float, sample_rate: float, *,
                     standard: str = "SAE_J211") -> tuple[float, float, float, float, float]:
    """The J211 coefficients ``(a0, a1, a2, b1, b2)`` of one pass of the CFC filter.

    ``Y[n] = a0 X[n] + a1 X[n-1] + a2 X[n-2] + b1 Y[n-1] + b2 Y[n-2]`` with
    wd = 2 pi CFC k (k = 2.0775 for SAE J211, 1.25/0.6 for ISO 6487), T = 1/sample_rate,
    wa = tan(wd T / 2). ``cfc`` is the channel frequency class, *not* a cutoff.
    """
    cfc = _positive(cfc, "cfc")
    fs = _positive(sample_rate, "sample_rate")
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


def _pad_signal(x: np.ndarray, n_pad: int, pad: str) -> np.ndarray:
    if pad == "none" or n_pad == 0:
        return x
    left = x[n_pad:0:-1]
    right = x[-2:-n_pad - 2:-1]
    if pad == "odd":
        left = 2.0 * x[0] - left
        right = 2.0 * x[-1] - right
    return np.concatenate([left, x, right])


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
    x = _signal(signal, "signal", min_len=3)
    a0, a1, a2, b1, b2 = cfc_coefficients(cfc, sample_rate, standard=standard)
    fs = float(sample_rate)
    if pad not in ("odd", "even", "none"):
        raise ValueError(f"pad = {pad!r}: must be 'odd', 'even' or 'none'")
    if pad_time is None:
        pad_time = max(0.010, 1.0 / float(cfc))
    pad_time = _finite(pad_time, "pad_time")
    if pad_time < 0:
        raise ValueError(f"pad_time = {pad_time!r}: must be >= 0")
    n_pad = 0 if pad == "none" else math.ceil(pad_time * fs - 1e-9)
    if n_pad >= x.size:
        raise ValueError(
            f"signal: {x.size} samples ({x.size / fs * 1e3:g} ms) is too short for the "
            f"{pad_time * 1e3:g} ms ({n_pad} samples) end padding; need more than "
            f"{n_pad} samples, or pass a shorter pad_time / pad='none'")
    b = np.array([a0, a1, a2])
    a = np.array([1.0, -b1, -b2])
    zi = sps.lfilter_zi(b, a)
    xp = _pad_signal(x, n_pad, pad)
    y, _ = sps.lfilter(b, a, xp, zi=zi * xp[0])
    y = y[::-1]
    y, _ = sps.lfilter(b, a, y, zi=zi * y[0])
    y = y[::-1]
    return y[n_pad:n_pad + x.size] if n_pad else y


# ---------------------------------------------------------------------------------
# Integration and kinematics of a pulse


def velocity(accel: object, sample_rate: float, v0: float = 0.0, *,
             t0: float | None = None) -> np.ndarray:
    """Velocity (m/s) [n] from acceleration (m/s^2) [n].

    ``v0`` is the velocity at the first sample, or, with ``t0`` (s, time of the first
    sample), at t = 0 (the impact; for records with pre-trigger data). Trapezoid rule:
    exact for the piecewise-linear interpolant of the samples.
    """
    a = _signal(accel, "accel")
    h = 1.0 / _positive(sample_rate, "sample_rate")
    v = np.empty_like(a)
    v[0] = 0.0
    np.cumsum(0.5 * h * (a[1:] + a[:-1]), out=v[1:])
    if t0 is not None:
        v -= _at_zero(a, v, np.zeros_like(v), h, t0)[0]
    return v + _finite(v0, "v0")


def displacement(accel: object, sample_rate: float, v0: float = 0.0, x0: float = 0.0, *,
                 t0: float | None = None) -> np.ndarray:
    """Displacement (m) [n] from acceleration (m/s^2) [n].

    ``x0``, ``v0``: displacement and velocity at the first sample, or, with ``t0`` (s,
    time of the first sample), at t = 0. ``x[k+1] = x[k] + v[k] h + (2 a[k] + a[k+1])
    h^2 / 6``: the exact double integral of the piecewise-linear interpolant
    (consistent with :func:`velocity`).
    """
    a = _signal(accel, "accel")
    h = 1.0 / _positive(sample_rate, "sample_rate")
    v = velocity(a, sample_rate)
    x = np.empty_like(a)
    x[0] = 0.0
    np.cumsum(v[:-1] * h + (2.0 * a[:-1] + a[1:]) * (h * h / 6.0), out=x[1:])
    v0, x0 = _finite(v0, "v0"), _finite(x0, "x0")
    if t0 is None:
        return x0 + x + v0 * h * np.arange(a.size)
    vz, xz = _at_zero(a, v, x, h, t0)
    t = time_axis(a.size, 1.0 / h, t0)
    return x0 + x - xz + (v0 - vz) * t


def delta_v(accel: object, sample_rate: float) -> float:
    """Speed lost over the record (m/s): ``-integral(a dt)``.

    Positive for a pulse that slows a vehicle moving in +x (J211 sign: a < 0). Over a
    whole barrier test this includes the rebound (delta-V = impact + rebound speed).
    """
    a = _signal(accel, "accel")
    h = 1.0 / _positive(sample_rate, "sample_rate")
    return float(-0.5 * h * np.sum(a[1:] + a[:-1]))


@dataclass(frozen=True)
class _Kinematics:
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


def _at_zero(a: np.ndarray, v: np.ndarray, x: np.ndarray, h: float,
             t0: float) -> tuple[float, float]:
    """(v, x) at t = 0 on the interpolant of a record starting at t0."""
    t = time_axis(a.size, 1.0 / h, t0)
    if not t[0] <= 0.0 <= t[-1]:
        raise ValueError(f"t0 = {t0!r}: time zero (impact) must lie within the record "
                         f"[{t[0]:g}, {t[-1]:g}] s")
    k = _Kinematics(t, a, v, x, h)
    return k.at(*k.locate(0.0))


def _kinematics(accel: object, sample_rate: float, impact_speed: float,
                t0: float) -> _Kinematics:
    a = _signal(accel, "accel")
    fs = _positive(sample_rate, "sample_rate")
    v0 = _positive(impact_speed, "impact_speed")
    t0 = _finite(t0, "t0")
    return _Kinematics(time_axis(a.size, fs, t0), a, velocity(a, fs, v0, t0=t0),
                       displacement(a, fs, v0, t0=t0), 1.0 / fs)


def _stop(k: _Kinematics) -> tuple[int, float] | None:
    """(interval, tau) of the first zero of v after t = 0, on the interpolant."""
    start = int(np.searchsorted(k.t, 0.0, side="right")) - 1
    idx = np.flatnonzero(k.v[start + 1:] <= 0.0)
    if idx.size == 0:
        return None
    i = start + int(idx[0])
    lo = max(0.0, -float(k.t[i]))
    c2 = 0.5 * (k.a[i + 1] - k.a[i]) / k.h
    c1 = float(k.a[i])
    c0 = float(k.v[i])
    if abs(c2) * k.h < 1e-12 * max(abs(c1), 1e-300):
        roots = [-c0 / c1] if c1 != 0 else []
    else:
        disc = max(c1 * c1 - 4.0 * c2 * c0, 0.0)
        q = -0.5 * (c1 + math.copysign(math.sqrt(disc), c1))
        roots = [q / c2] + ([c0 / q] if q != 0 else [])
    tol = 1e-9 * k.h
    ok = sorted(r for r in roots if lo - tol <= r <= k.h + tol)
    tau = min(max(ok[0], lo), k.h) if ok else k.h
    return i, tau


def dynamic_crush(accel: object, sample_rate: float, impact_speed: float, *,
                  t0: float = 0.0) -> tuple[float, float]:
    """Dynamic crush C (m) and its time t_m (s) of a vehicle hitting at ``impact_speed``.

    ``accel`` [n] (m/s^2, J211 sign) is integrated from the impact (t = 0, where the
    velocity is ``impact_speed`` > 0); t_m is the first instant the velocity reaches
    zero and C the displacement then, its largest value. Raises ValueError if the
    vehicle does not stop within the record.
    """
    k = _kinematics(accel, sample_rate, impact_speed, t0)
    stop = _stop(k)
    if stop is None:
        raise ValueError(f"accel: the velocity does not reach zero within the record "
                         f"(impact_speed = {impact_speed:g} m/s, final velocity "
                         f"{k.v[-1]:.4g} m/s); no dynamic crush")
    i, tau = stop
    _, c = k.at(i, tau)
    return c, float(k.t[i] + tau)


def rebound_velocity(accel: object, sample_rate: float, impact_speed: float, *,
                     t0: float = 0.0) -> float:
    """Rebound speed (m/s, >= 0): the largest speed away from the barrier after t_m.

    The most negative velocity after the vehicle stopped (the separation velocity; later
    ground friction only slows it). Raises ValueError if the vehicle never stops.
    """
    k = _kinematics(accel, sample_rate, impact_speed, t0)
    stop = _stop(k)
    if stop is None:
        raise ValueError(f"accel: the velocity does not reach zero within the record "
                         f"(final velocity {k.v[-1]:.4g} m/s); no rebound")
    return float(max(0.0, -np.min(k.v[stop[0] + 1:])))


def restitution(accel: object, sample_rate: float, impact_speed: float, *,
                t0: float = 0.0) -> float:
    """Coefficient of restitution e = rebound velocity / impact speed (-)."""
    return rebound_velocity(accel, sample_rate, impact_speed, t0=t0) / float(impact_speed)


def esw(impact_speed: float, crush: float) -> float:
    """Equivalent square wave (m/s^2): the constant deceleration V^2 / (2 C)."""
    v = _positive(impact_speed, "impact_speed")
    return v * v / (2.0 * _positive(crush, "crush"))


@dataclass(frozen=True)
class TeswFit:
    """Tipped equivalent square wave: deceleration ``e + j t`` on [0, duration].

    e: m/s^2 (positive: decelerating); j: m/s^3; duration: s (t_m). The field names
    match :class:`mjcrash.model.TeswPulse`.
    """

    e: float
    j: float
    duration: float

    def deceleration(self, t: object) -> np.ndarray:
        """Deceleration (m/s^2) at times ``t`` (s); zero outside [0, duration]."""
        t = np.asarray(t, dtype=np.float64)
        return np.where((t >= 0) & (t <= self.duration), self.e + self.j * t, 0.0)


def tesw_fit(impact_speed: float, crush: float, crush_time: float) -> TeswFit:
    """TESW through (V, C, t_m) (Huang, *Vehicle Crash Mechanics*).

    The line ``a(t) = E + j t`` (deceleration) on [0, t_m] whose integral is the impact
    speed V (the vehicle stops at t_m) and whose double integral gives the crush C:
    ``V = E t_m + j t_m^2 / 2``, ``C = V t_m - E t_m^2 / 2 - j t_m^3 / 6``, so
    ``j = 12 (C - V t_m / 2) / t_m^3`` and ``E = V / t_m - j t_m / 2``.
    """
    v = _positive(impact_speed, "impact_speed")
    c = _positive(crush, "crush")
    tm = _positive(crush_time, "crush_time")
    j = 12.0 * (c - 0.5 * v * tm) / tm ** 3
    return TeswFit(e=v / tm - 0.5 * j * tm, j=j, duration=tm)


@dataclass(frozen=True)
class HalfSineFit:
    """Half-sine deceleration ``peak sin(pi t / duration)`` on [0, duration].

    peak: m/s^2; duration: s. Field names match :class:`mjcrash.model.HalfSinePulse`.
    """

    peak: float
    duration: float


def half_sine_fit(impact_speed: float, crush: float) -> HalfSineFit:
    """The half-sine pulse that stops a vehicle from V within the crush C.

    V = 2 peak duration / pi and C = V duration / 2 (the vehicle comes to rest at the
    end of the half-sine): duration = 2 C / V, peak = pi V^2 / (4 C) = (pi / 2) ESW.
    """
    v = _positive(impact_speed, "impact_speed")
    c = _positive(crush, "crush")
    return HalfSineFit(peak=math.pi * v * v / (4.0 * c), duration=2.0 * c / v)


@dataclass(frozen=True)
class SineFit:
    """Sine deceleration ``amplitude sin(2 pi frequency t)`` on [0, duration = t_m].

    amplitude: m/s^2; frequency: Hz; duration: s. Names match
    :class:`mjcrash.model.SinePulse`.
    """

    amplitude: float
    frequency: float
    duration: float

    @property
    def omega(self) -> float:
        """rad/s."""
        return 2.0 * math.pi * self.frequency


def sine_fit(impact_speed: float, crush: float, crush_time: float) -> SineFit:
    """The sine pulse ``A sin(w t)`` that stops a vehicle from V at t_m within C.

    Huang's sine-wave approximation: v(t_m) = V - (A/w)(1 - cos w t_m) = 0 and
    x(t_m) = V t_m - (A/w)(t_m - sin(w t_m)/w) = C. With theta = w t_m:
    C / (V t_m) = 1 - (1 - sin(theta)/theta) / (1 - cos(theta)), solved for theta in
    (0, 2 pi); A = V w / (1 - cos theta). A solution exists for 0 < C/(V t_m) < 2/3;
    C/(V t_m) = 1/2 gives the half-sine (theta = pi). Raises ValueError otherwise.
    """
    v = _positive(impact_speed, "impact_speed")
    c = _positive(crush, "crush")
    tm = _positive(crush_time, "crush_time")
    ratio = c / (v * tm)

    def g(theta: float) -> float:
        return 1.0 - (1.0 - math.sin(theta) / theta) / (1.0 - math.cos(theta)) - ratio

    lo, hi = 1e-3, 2.0 * math.pi - 1e-6
    if not (g(hi) < 0.0 < g(lo)):
        raise ValueError(f"crush / (impact_speed * crush_time) = {ratio:.4g}: a sine pulse "
                         f"stopping at t_m needs a ratio in (0, 2/3)")
    theta = optimize.brentq(g, lo, hi, xtol=1e-14, rtol=1e-14)
    w = theta / tm
    return SineFit(amplitude=v * w / (1.0 - math.cos(theta)), frequency=w / (2.0 * math.pi),
                   duration=tm)


@dataclass(frozen=True)
class PulseSummary:
    """Metrics of one vehicle pulse (SI; decelerations positive).

    peak_deceleration: m/s^2 (largest -a), at peak_time (s). delta_v: m/s over the
    record. crush (m) at crush_time (s). rebound_velocity: m/s; restitution: -.
    esw: m/s^2. tesw, half_sine, sine: fitted pulses (sine None where none fits).
    """

    impact_speed: float
    peak_deceleration: float
    peak_time: float
    delta_v: float
    crush: float
    crush_time: float
    rebound_velocity: float
    restitution: float
    esw: float
    tesw: TeswFit
    half_sine: HalfSineFit
    sine: SineFit | None


def pulse_summary(accel: object, sample_rate: float, impact_speed: float, *,
                  t0: float = 0.0) -> PulseSummary:
    """All pulse metrics of ``accel`` [n] (m/s^2, J211 sign) for an impact at V (m/s)."""
    a = _signal(accel, "accel")
    t = time_axis(a.size, sample_rate, t0)
    c, tm = dynamic_crush(a, sample_rate, impact_speed, t0=t0)
    rb = rebound_velocity(a, sample_rate, impact_speed, t0=t0)
    i = int(np.argmin(a))
    try:
        sine: SineFit | None = sine_fit(impact_speed, c, tm)
    except ValueError:
        sine = None
    return PulseSummary(
        impact_speed=float(impact_speed), peak_deceleration=float(-a[i]),
        peak_time=float(t[i]), delta_v=delta_v(a, sample_rate), crush=c, crush_time=tm,
        rebound_velocity=rb, restitution=rb / float(impact_speed),
        esw=esw(impact_speed, c), tesw=tesw_fit(impact_speed, c, tm),
        half_sine=half_sine_fit(impact_speed, c), sine=sine)


# ---------------------------------------------------------------------------------
# Occupant and roadside criteria


def _cumtrapz(x: np.ndarray, h: float) -> np.ndarray:
    out = np.empty_like(x)
    out[0] = 0.0
    np.cumsum(0.5 * h * (x[1:] + x[:-1]), out=out[1:])
    return out


def _crossing(t: np.ndarray, y: np.ndarray, level: float, start: int = 0) -> int | None:
    idx = np.flatnonzero(y[start:] >= level)
    return None if idx.size == 0 else start + int(idx[0])


def _interp_time(t: np.ndarray, y: np.ndarray, i: int, level: float) -> tuple[float, float]:
    """Time and fraction where y crosses level between samples i-1 and i."""
    if i == 0 or y[i] == y[i - 1]:
        return float(t[i]), 1.0
    s = float((level - y[i - 1]) / (y[i] - y[i - 1]))
    s = min(max(s, 0.0), 1.0)
    return float(t[i - 1] + s * (t[i] - t[i - 1])), s


@dataclass(frozen=True)
class OlcResult:
    """Occupant load criterion: value (m/s^2), t1 and t2 (s) of the restraint phase."""

    value: float
    t1: float
    t2: float


def olc(velocity: object, sample_rate: float, *, t0: float = 0.0,
        free_flight: float = 0.065, restraint: float = 0.235) -> OlcResult:
    """Occupant load criterion of a vehicle velocity ``velocity`` [n] (m/s, forward).

    Use the velocity integrated from the CFC 180 acceleration. A virtual occupant keeps
    the vehicle's speed v0 = v(0) in free flight until it has moved ``free_flight``
    (65 mm) relative to the vehicle (t1), then decelerates uniformly (the OLC) in an
    ideal restraint and comes to rest relative to the vehicle after a further
    ``restraint`` (235 mm) at t2: ``v(t2) = v0 - OLC (t2 - t1)`` and
    ``s(t2) - OLC (t2 - t1)^2 / 2 = free_flight + restraint`` with
    ``s(t) = integral_0^t (v0 - v) dt``. Crossings are interpolated between samples.
    """
    v = _signal(velocity, "velocity")
    fs = _positive(sample_rate, "sample_rate")
    ff = _positive(free_flight, "free_flight")
    rs = _positive(restraint, "restraint")
    t = time_axis(v.size, fs, t0)
    if not t[0] <= 0.0 < t[-1]:
        raise ValueError(f"t0 = {t0!r}: time zero must lie within the record")
    v0 = float(np.interp(0.0, t, v))
    s_all = _cumtrapz(v0 - v, 1.0 / fs)
    s = s_all - float(np.interp(0.0, t, s_all))
    start = int(np.searchsorted(t, 0.0))
    i1 = _crossing(t, s, ff, start)
    if i1 is None:
        raise ValueError(f"velocity: the occupant never moves {ff * 1e3:g} mm relative to "
                         f"the vehicle (free flight not completed within the record)")
    t1, _ = _interp_time(t, s, i1, ff)
    dv = v0 - v
    d = s - 0.5 * dv * (t - t1)
    d[:i1] = -np.inf
    i2 = _crossing(t, d, ff + rs, i1)
    if i2 is None:
        raise ValueError(f"velocity: the restraint phase does not end within the record "
                         f"({(ff + rs) * 1e3:g} mm not reached)")
    t2, frac = _interp_time(t, d, i2, ff + rs)
    v2 = float(v[i2 - 1] + frac * (v[i2] - v[i2 - 1])) if i2 > 0 else float(v[i2])
    return OlcResult(value=(v0 - v2) / (t2 - t1), t1=t1, t2=t2)


def _moving_average(x: np.ndarray, h: float, n: int) -> np.ndarray:
    """Averages over [t_i, t_i + n h] (trapezoid), shape [len(x) - n]."""
    c = _cumtrapz(x, h)
    return (c[n:] - c[:-n]) / (n * h)


@dataclass(frozen=True)
class AsiResult:
    """Acceleration severity index (-) and the start time (s) of its 50 ms window."""

    value: float
    time: float


def asi(ax: object, sample_rate: float, ay: object | None = None, az: object | None = None,
        *, t0: float = 0.0, window: float = 0.050,
        limits: tuple[float, float, float] = (12.0 * G0, 9.0 * G0, 10.0 * G0)) -> AsiResult:
    """Acceleration severity index (EN 1317-1:1998) of vehicle CoG accelerations.

    ``ASI(t) = sqrt((ax_/12 g)^2 + (ay_/9 g)^2 + (az_/10 g)^2)`` with ax_, ay_, az_ the
    averages over [t, t + 50 ms]; the ASI is the largest value. ``ax``, ``ay``, ``az``
    [n] in m/s^2 (missing components are zero), ``limits`` in m/s^2. (EN 1317-1:2010
    replaced the averages by a 13 Hz 4-pole phaseless Butterworth filter; not done here.)
    """
    x = _signal(ax, "ax")
    fs = _positive(sample_rate, "sample_rate")
    comps = [x]
    for name, c in (("ay", ay), ("az", az)):
        if c is None:
            comps.append(np.zeros_like(x))
        else:
            arr = _signal(c, name)
            if arr.size != x.size:
                raise ValueError(f"{name}: {arr.size} samples, ax has {x.size}")
            comps.append(arr)
    n = round(_positive(window, "window") * fs)
    if n < 1 or n >= x.size:
        raise ValueError(f"ax: {x.size} samples is too short for the {window * 1e3:g} ms "
                         f"average window ({n} samples)")
    lims = [_positive(v, "limits") for v in limits]
    if len(lims) != 3:
        raise ValueError(f"limits = {limits!r}: need (x, y, z) limits")
    h = 1.0 / fs
    s = sum((_moving_average(c, h, n) / lim) ** 2 for c, lim in zip(comps, lims))
    i = int(np.argmax(s))
    return AsiResult(value=float(math.sqrt(s[i])), time=float(time_axis(x.size, fs, t0)[i]))


@dataclass(frozen=True)
class ThivResult:
    """THIV (m/s) at the head's impact time (s) on ``surface`` ('front' or 'side');
    PHD (m/s^2): the largest 10 ms average resultant acceleration after it, window
    starting at phd_time (s); None if the window does not fit the record."""

    thiv: float
    time: float
    surface: str
    phd: float | None
    phd_time: float | None


def thiv(ax: object, ay: object, sample_rate: float, yaw_rate: object | None = None, *,
         t0: float = 0.0, dx: float = 0.6, dy: float = 0.3,
         head_position: tuple[float, float] = (0.0, 0.0)) -> ThivResult:
    """Theoretical head impact velocity and post-impact head deceleration (EN 1317-1).

    The theoretical head is a free body that keeps its velocity from t = 0 while the
    vehicle (CoG accelerations ``ax``, ``ay`` [n] in m/s^2 in the vehicle frame, J211:
    x forward; ``yaw_rate`` [n] rad/s, default 0) decelerates and yaws under it. It hits
    the interior when it has moved ``dx`` (0.6 m) forward or back, or ``dy`` (0.3 m) to
    either side, relative to the vehicle (from ``head_position`` (m) relative to the
    CoG). THIV is the head's speed relative to the vehicle frame then; PHD the largest
    ``sqrt(ax_^2 + ay_^2)`` of 10 ms averages starting at or after that time. Use CFC
    180 accelerations. Raises ValueError if the head never reaches a surface.
    """
    x = _signal(ax, "ax")
    y = _signal(ay, "ay")
    fs = _positive(sample_rate, "sample_rate")
    if y.size != x.size:
        raise ValueError(f"ay: {y.size} samples, ax has {x.size}")
    w = np.zeros_like(x) if yaw_rate is None else _signal(yaw_rate, "yaw_rate")
    if w.size != x.size:
        raise ValueError(f"yaw_rate: {w.size} samples, ax has {x.size}")
    dx = _positive(dx, "dx")
    dy = _positive(dy, "dy")
    hx, hy = (_finite(v, "head_position") for v in head_position)
    t_all = time_axis(x.size, fs, t0)
    start = int(np.searchsorted(t_all, 0.0 - 1e-12 / fs))
    if start >= x.size - 1:
        raise ValueError(f"t0 = {t0!r}: the record must extend beyond time zero")
    t = t_all[start:]
    ax_, ay_, w_ = x[start:], y[start:], w[start:]
    h = 1.0 / fs
    psi = _cumtrapz(w_, h)
    c, s = np.cos(psi), np.sin(psi)
    gx = c * ax_ - s * ay_
    gy = s * ax_ + c * ay_
    ux, uy = -_cumtrapz(gx, h), -_cumtrapz(gy, h)  # head minus vehicle velocity, ground
    px, py = hx + _cumtrapz(ux, h), hy + _cumtrapz(uy, h)
    rx, ry = c * px + s * py, -s * px + c * py  # head position in the vehicle frame
    vx = c * ux + s * uy + w_ * ry
    vy = -s * ux + c * uy - w_ * rx
    ex, ey = np.abs(rx - hx) / dx, np.abs(ry - hy) / dy
    e = np.maximum(ex, ey)
    i = _crossing(t, e, 1.0)
    if i is None:
        raise ValueError(f"ax, ay: the theoretical head reaches no surface within the "
                         f"record (largest travel {np.max(np.abs(rx - hx)):.3g} m forward, "
                         f"{np.max(np.abs(ry - hy)):.3g} m sideways)")
    ti, frac = _interp_time(t, e, i, 1.0)
    j = max(i - 1, 0)
    vxi = vx[j] + frac * (vx[i] - vx[j])
    vyi = vy[j] + frac * (vy[i] - vy[j])
    surface = "front" if ex[i] >= ey[i] else "side"
    n = round(0.010 * fs)
    phd = phd_time = None
    if 1 <= n < ax_.size:
        res = np.hypot(_moving_average(ax_, h, n), _moving_average(ay_, h, n))
        first = int(np.searchsorted(t[:res.size], ti - 1e-12))
        if first < res.size:
            k = first + int(np.argmax(res[first:]))
            phd, phd_time = float(res[k]), float(t[k])
    return ThivResult(thiv=float(math.hypot(vxi, vyi)), time=ti, surface=surface,
                      phd=phd, phd_time=phd_time)


def clip3ms(signal: object, sample_rate: float, duration: float = 0.003, *,
            cumulative: bool = True) -> float:
    """The 3 ms clip: the highest level exceeded for ``duration`` (3 ms) in total.

    Each sample stands for 1/sample_rate of time. ``cumulative=True`` (the usual chest
    3 ms criterion): the largest L with (number of samples >= L) / sample_rate >=
    duration, i.e. the k-th largest sample, k = ceil(duration * sample_rate).
    ``cumulative=False``: exceeded continuously, the largest minimum over any k
    consecutive samples. Values are taken as given (pass a resultant, or -a for a
    deceleration), in their own unit.
    """
    x = _signal(signal, "signal", min_len=1)
    fs = _positive(sample_rate, "sample_rate")
    k = math.ceil(_positive(duration, "duration") * fs - 1e-9)
    if k > x.size:
        raise ValueError(f"signal: {x.size} samples last {x.size / fs * 1e3:g} ms, "
                         f"shorter than duration = {duration * 1e3:g} ms")
    if cumulative:
        return float(np.partition(x, x.size - k)[x.size - k])
    return float(np.lib.stride_tricks.sliding_window_view(x, k).min(axis=1).max())


@dataclass(frozen=True)
class HicResult:
    """Head injury criterion (-) over [t1, t2] (s)."""

    value: float
    t1: float
    t2: float


def hic(accel: object, sample_rate: float, max_window: float = 0.015, *,
        t0: float = 0.0) -> HicResult:
    """Head injury criterion of the resultant head acceleration ``accel`` [n] (m/s^2).

    ``HIC = max (t2 - t1) [integral_t1^t2 a dt / (t2 - t1)]^2.5`` with a in g, over
    sample instants t1 < t2 <= t1 + max_window (15 ms: HIC15, 36 ms: HIC36); the
    integral is the trapezoid rule. Windows with a negative integral are skipped.
    """
    a = _signal(accel, "accel") / G0
    fs = _positive(sample_rate, "sample_rate")
    h = 1.0 / fs
    kmax = min(math.floor(_positive(max_window, "max_window") * fs + 1e-9), a.size - 1)
    if kmax < 1:
        raise ValueError(f"max_window = {max_window!r}: shorter than one sample period")
    c = _cumtrapz(a, h)
    best, b1, b2 = 0.0, 0, 0
    for k in range(1, kmax + 1):
        integral = c[k:] - c[:-k]
        dt = k * h
        val = dt * np.power(np.clip(integral, 0.0, None) / dt, 2.5)
        i = int(np.argmax(val))
        if val[i] > best:
            best, b1, b2 = float(val[i]), i, i + k
    t = time_axis(a.size, fs, t0)
    return HicResult(value=best, t1=float(t[b1]), t2=float(t[b2]))


def hic15(accel: object, sample_rate: float) -> float:
    """HIC with a 15 ms window (see :func:`hic`)."""
    return hic(accel, sample_rate, 0.015).value


def hic36(accel: object, sample_rate: float) -> float:
    """HIC with a 36 ms window (see :func:`hic`)."""
    return hic(accel, sample_rate, 0.036).value


# ---------------------------------------------------------------------------------
# ISO/TS 18571 objective rating


@dataclass(frozen=True)
class Iso18571Rating:
    """ISO/TS 18571 scores in [0, 1] and the phase shift that was applied.

    shift: s, comparison curve relative to the reference (> 0: the comparison lags);
    shift_samples: the same in samples.
    """

    corridor: float
    phase: float
    magnitude: float
    slope: float
    overall: float
    shift: float
    shift_samples: int

    @property
    def grade(self) -> str:
        """ISO/TS 18571 grade: excellent (> 0.94), good (> 0.8), fair (> 0.58), poor."""
        r = self.overall
        return "excellent" if r > 0.94 else "good" if r > 0.8 else "fair" if r > 0.58 else "poor"


def _shift_correlations(ref: np.ndarray, cmp: np.ndarray, max_shift: int) -> np.ndarray:
    """Pearson rho of cmp[k + s] against ref[k] over the overlap, s = -S..S."""
    n = ref.size
    out = np.full(2 * max_shift + 1, -np.inf)
    for idx, s in enumerate(range(-max_shift, max_shift + 1)):
        a = ref[max(0, -s):n - max(0, s)]
        b = cmp[max(0, s):n - max(0, -s)]
        sa, sb = a.std(), b.std()
        if sa > 0 and sb > 0:
            out[idx] = float(np.mean((a - a.mean()) * (b - b.mean())) / (sa * sb))
    return out


def _dtw_warp(x: np.ndarray, y: np.ndarray, window: float) -> tuple[np.ndarray, np.ndarray]:
    """x and y along the DTW path (squared-difference cost, steps (1,0), (0,1), (1,1),
    Sakoe-Chiba band |i - j| < ceil(window n)); ties prefer the diagonal."""
    n = x.size
    w = max(1, math.ceil(window * n)) - 1
    width = 2 * w + 1
    acc = np.full((n, width), np.inf)  # acc[i, j - i + w]
    hi0 = min(w, n - 1)
    acc[0, w:w + hi0 + 1] = np.cumsum((x[0] - y[:hi0 + 1]) ** 2)
    for i in range(1, n):
        lo, hi = max(0, i - w), min(n - 1, i + w)
        j = np.arange(lo, hi + 1)
        cost = (x[i] - y[lo:hi + 1]) ** 2
        prev = acc[i - 1]
        kp = j - (i - 1) + w  # column of (i-1, j) in the previous row
        up = np.where(kp < width, prev[np.minimum(kp, width - 1)], np.inf)
        diag = prev[np.clip(kp - 1, 0, width - 1)]
        diag = np.where((kp - 1 >= 0) & (j >= 1), diag, np.inf)
        m = np.minimum(up, diag)
        s = np.cumsum(cost)
        acc[i, lo - i + w:hi - i + w + 1] = s + np.minimum.accumulate(m - (s - cost))
    i = j_ = n - 1
    pi, pj = [i], [j_]

    def get(a: int, b: int) -> float:
        k = b - a + w
        return acc[a, k] if 0 <= k < width and a >= 0 and b >= 0 else np.inf

    while i > 0 or j_ > 0:
        cands = ((get(i - 1, j_ - 1), i - 1, j_ - 1), (get(i - 1, j_), i - 1, j_),
                 (get(i, j_ - 1), i, j_ - 1))
        _, i, j_ = min(cands, key=lambda c: c[0])
        pi.append(i)
        pj.append(j_)
    pi_a, pj_a = np.array(pi[::-1]), np.array(pj[::-1])
    return x[pi_a], y[pj_a]


def _smoothed_derivative(x: np.ndarray, h: float) -> np.ndarray:
    """Central differences averaged over 9 samples (1, 3, 5, 7 at the ends)."""
    d = np.gradient(x, h)
    out = np.convolve(d, np.ones(9) / 9.0, mode="same")
    n = d.size
    for k, width in enumerate((1, 3, 5, 7)):
        if k < n:
            out[k] = d[:width].mean()
            out[n - 1 - k] = d[n - width:].mean()
    return out


def iso18571(reference: object, comparison: object, sample_rate: float, *,
             a0: float = 0.05, b0: float = 0.5, kz: float = 2.0, eps_p: float = 0.2,
             kp: float = 1.0, eps_m: float = 0.5, km: float = 1.0, eps_s: float = 2.0,
             ks: float = 1.0, dtw_window: float = 0.1,
             weights: tuple[float, float, float, float] = (0.4, 0.2, 0.2, 0.2)
             ) -> Iso18571Rating:
    """ISO/TS 18571 objective rating of ``comparison`` against ``reference`` [n].

    Both on the same time grid (the standard asks 10 kHz over the interval of interest;
    resample first if needed). Parameters (ISO/TS 18571:2014, as in the reference
    implementation of the VIRTUAL project's ``objective_rating_metrics``):

    * corridor Z: inner/outer half widths a0 = 0.05 and b0 = 0.5 of max|reference|;
      a point scores 1 inside the inner corridor, 0 outside the outer and
      ((delta_o - |d|) / (delta_o - delta_i))^kz (kz = 2) between; Z is the mean.
    * phase E_P: the comparison is shifted by up to eps_p = 20 % of n samples either way
      (overlapping parts only) to the largest Pearson correlation; shift n_e scores
      ((eps_p n - |n_e|) / (eps_p n))^kp, kp = 1 (0 beyond the limit). Ties: smallest
      shift.
    * magnitude E_M: on the shifted curves, dynamic time warping (squared differences,
      band of dtw_window = 10 % of their length) gives the warped curves; the error
      eps = ||c_w - r_w||_1 / ||r_w||_1 scores ((eps_m - eps) / eps_m)^km, eps_m = 0.5,
      km = 1.
    * slope E_S: derivatives of the shifted curves (central differences, 9-point
      moving average); eps = ||c' - r'||_1 / ||r'||_1 scores ((eps_s - eps)/eps_s)^ks,
      eps_s = 2, ks = 1.
    * overall R = 0.4 Z + 0.2 E_P + 0.2 E_M + 0.2 E_S.
    """
    r = _signal(reference, "reference", min_len=10)
    c = _signal(comparison, "comparison", min_len=10)
    if c.size != r.size:
        raise ValueError(f"comparison: {c.size} samples, reference has {r.size}; put both "
                         f"on the same time grid")
    fs = _positive(sample_rate, "sample_rate")
    if not math.isclose(sum(weights), 1.0, abs_tol=1e-12) or len(weights) != 4:
        raise ValueError(f"weights = {weights!r}: four weights summing to 1")
    n = r.size
    t_norm = float(np.max(np.abs(r)))
    if t_norm == 0.0:
        raise ValueError("reference: all samples are zero; the corridor is undefined")
    # corridor
    di, do = a0 * t_norm, b0 * t_norm
    d = np.abs(c - r)
    zi = np.where(d <= di, 1.0, np.where(d >= do, 0.0,
                                         ((do - np.minimum(d, do)) / (do - di)) ** kz))
    z = float(np.mean(zi))
    # phase
    smax = math.floor(eps_p * n)
    rho = _shift_correlations(r, c, smax)
    shifts = np.arange(-smax, smax + 1)
    best = np.max(rho)
    if not np.isfinite(best):
        shift = 0
    else:
        cands = shifts[rho >= best - 1e-12 * max(1.0, abs(best))]
        shift = int(cands[np.argmin(np.abs(cands))])
    limit = eps_p * n
    e_p = 0.0 if abs(shift) >= limit else ((limit - abs(shift)) / limit) ** kp
    rs = r[max(0, -shift):n - max(0, shift)]
    cs = c[max(0, shift):n - max(0, -shift)]
    # magnitude
    cw, rw = _dtw_warp(cs, rs, dtw_window)
    num, den = float(np.sum(np.abs(cw - rw))), float(np.sum(np.abs(rw)))
    e_mag = 0.0 if num == 0.0 else (num / den if den > 0 else math.inf)
    e_m = 0.0 if e_mag >= eps_m else ((eps_m - e_mag) / eps_m) ** km
    # slope
    h = 1.0 / fs
    dc, dr = _smoothed_derivative(cs, h), _smoothed_derivative(rs, h)
    num, den = float(np.sum(np.abs(dc - dr))), float(np.sum(np.abs(dr)))
    e_sl = 0.0 if num == 0.0 else (num / den if den > 0 else math.inf)
    e_s = 0.0 if e_sl >= eps_s else ((eps_s - e_sl) / eps_s) ** ks
    wz, wp, wm, ws = weights
    return Iso18571Rating(corridor=z, phase=e_p, magnitude=e_m, slope=e_s,
                          overall=wz * z + wp * e_p + wm * e_m + ws * e_s,
                          shift=shift / fs, shift_samples=shift)
