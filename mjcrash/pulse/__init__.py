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

from .barrier import (
    HalfSineFit,
    PulseSummary,
    SineFit,
    TeswFit,
    dynamic_crush,
    esw,
    half_sine_fit,
    pulse_summary,
    rebound_velocity,
    restitution,
    sine_fit,
    tesw_fit,
)
from .criteria import (
    AsiResult,
    HicResult,
    OlcResult,
    ThivResult,
    asi,
    clip3ms,
    hic,
    hic15,
    hic36,
    olc,
    thiv,
)
from .rating import Iso18571Rating, iso18571
from .signals import (
    CFC_CLASSES,
    MIN_RATE_PER_CFC,
    cfc_coefficients,
    cfc_filter,
    cfc_filter_many,
    delta_v,
    displacement,
    time_axis,
    velocity,
)

__all__ = [
    "CFC_CLASSES",
    "MIN_RATE_PER_CFC",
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
    "cfc_filter_many",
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
