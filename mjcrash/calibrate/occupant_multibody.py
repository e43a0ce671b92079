"""The multibody occupant (Hybrid III 50th, :mod:`mjcrash.model.occupant`) calibrated on
a crash test's chest channels.

The occupant rides :class:`~mjcrash.model.occupant_sled.OccupantSled` on the test's own
cabin pulse (:func:`cabin_pulse`: the mean of the rear-seat crossmember X
accelerometers, CFC 60, from t = 0, every 0.5 ms) in
:func:`~mjcrash.model.occupant_sled.frontal_interior`. :func:`fit_multibody_occupant`
fits the restraint (:class:`MultibodyRestraint`: shoulder belt load limit and
stiffness, pretensioner firing time, the airbag's clearance and force scale for the
chest and for the head, the knee bolster's force scale) to the occupant's chest X
(ISO/TS 18571 rating over 0-140 ms) and to the peaks of chest X and chest deflection,
all CFC 180 on both sides (:func:`chest_score`), with hinge penalties that hold each
inside its target with a margin (:func:`objective`). The search: a scrambled Sobol
survey of the bounded box (the objective is rough: contacts start and stop), then
Powell from the best points found; the best point of all. This is the calibration of
``analysis/occupant_10146.py`` (steps 1 and 3), which calls it.
"""

from __future__ import annotations

import logging
import os
import time as _time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import asdict, dataclass, fields
from typing import Literal

import numpy as np

from .. import pulse
from ..io import Channel, TestData
from ..model import TablePulse
from ..model.occupant import Occupant, hybrid_iii_50th
from ..model.occupant_sled import OCCUPANT_MODELS, OccupantSled, frontal_interior
from ..model.restraint import Interior
from ..result import Result
from .channels import crossmember_channels, is_invalid, occupant_channel

__all__ = [
    "BOUNDS",
    "CFC_CHEST",
    "NAMES",
    "UNITS",
    "WINDOW",
    "ChestScore",
    "MultibodyFit",
    "MultibodyRestraint",
    "cabin_pulse",
    "chest_deflection_channel",
    "chest_score",
    "fit_multibody_occupant",
    "interior_options",
    "measured_chest",
    "multibody_interior",
    "multibody_sled",
    "occupant_scene_toml",
    "objective",
    "score_run",
    "simulated_chest",
    "test_dummy",
    "write_occupant_scene",
]

log = logging.getLogger(__name__)

Seat = Literal["driver", "passenger"]
#: s, the interval of the ratings (and the sled run's duration)
WINDOW = (0.0, 0.14)
#: SAE J211 filter class of the chest channels, test and model
CFC_CHEST = 180
#: the objective of a trial whose run failed (unstable): far worse than any real one
FAILED = 10.0


@dataclass(frozen=True)
class MultibodyRestraint:
    """The fitted restraint parameters of :func:`fit_multibody_occupant` (SI); the
    defaults are :func:`~mjcrash.model.occupant_sled.frontal_interior`'s, the start of
    the fit. Bounds (:data:`BOUNDS`): the ranges a production restraint of this class
    spans.

    load_limit: N, the shoulder retractor's load limiter (3-6 kN).
    shoulder_stiffness: N/m, shoulder belt webbing and spool (60-200 kN/m).
    fire_time: s, firing time of both pretensioners, shoulder and lap (8-25 ms).
    airbag_clearance: m, airbag face ahead of the chest (50-250 mm).
    airbag_scale: force scale of the airbag's law against the chest (0.3-5).
    knee_scale: force scale of the knee bolster's law (0.3-3).
    head_airbag_clearance: m, the bag's upper part ahead of the head (0-200 mm).
    head_airbag_scale: force scale of the bag's law against the head (0.3-3).
    """

    load_limit: float = 4500.0
    shoulder_stiffness: float = 80_000.0
    fire_time: float = 0.012
    airbag_clearance: float = 0.15
    airbag_scale: float = 1.0
    knee_scale: float = 1.0
    head_airbag_clearance: float = 0.08
    head_airbag_scale: float = 1.0

    def as_array(self) -> np.ndarray:
        """The parameters in :data:`NAMES` order."""
        return np.array([getattr(self, n) for n in NAMES])

    def as_dict(self) -> dict[str, float]:
        return asdict(self)

    def outside_bounds(self) -> list[str]:
        """Names of the parameters outside :data:`BOUNDS` (none for a fitted one)."""
        return [n for n, (lo, hi) in zip(NAMES, BOUNDS, strict=True)
                if not lo <= getattr(self, n) <= hi]


#: the parameters of :class:`MultibodyRestraint`, in the fit's order
NAMES = tuple(f.name for f in fields(MultibodyRestraint))
#: (low, high) of each of :data:`NAMES`, SI: load limiters 3-6 kN, webbing and spool
#: 60-200 kN/m, pretensioners fired within 8-25 ms, clearances and force scales
BOUNDS = ((3000.0, 6000.0), (60e3, 200e3), (0.008, 0.025), (0.05, 0.25), (0.3, 5.0),
          (0.3, 3.0), (0.0, 0.20), (0.3, 3.0))
#: name -> (display unit, factor from SI) for reports
UNITS = {"load_limit": ("kN", 1e-3), "shoulder_stiffness": ("kN/m", 1e-3),
         "fire_time": ("ms", 1e3), "airbag_clearance": ("mm", 1e3), "airbag_scale": ("-", 1),
         "knee_scale": ("-", 1), "head_airbag_clearance": ("mm", 1e3),
         "head_airbag_scale": ("-", 1)}


def interior_options(p: MultibodyRestraint) -> dict[str, float]:
    """The :func:`~mjcrash.model.occupant_sled.frontal_interior` options (and the
    short scene form's ``[interior]`` keys, :data:`~mjcrash.model.occupant_sled.
    INTERIOR_OPTIONS`) that state ``p``, SI."""
    return {"load_limit": p.load_limit, "shoulder_stiffness": p.shoulder_stiffness,
            "fire_time": p.fire_time, "airbag_clearance": p.airbag_clearance,
            "airbag_scale": p.airbag_scale, "knee_bolster_scale": p.knee_scale,
            "head_airbag_clearance": p.head_airbag_clearance,
            "head_airbag_scale": p.head_airbag_scale}


#: NHTSA OCCUPANT.OCCLOC of each front seat
SEAT_OCCLOC = {"driver": "01", "passenger": "02"}
#: the occupant model (a key of mjcrash.model.occupant_sled.OCCUPANT_MODELS) of each
#: Hybrid III size in NHTSA's OCCUPANT.DUMSIZ
DUMMY_MODELS = {"50": "hybrid_iii_50th", "05": "hybrid_iii_5th"}


def test_dummy(test: TestData, seat: Seat) -> str:
    """The occupant model of the dummy ``test`` put in ``seat``: its header's
    ``OCCUPANT.<OCCLOC>.OCCTYP`` (H3, the Hybrid III) and ``DUMSIZ`` (50: the 50th male,
    "hybrid_iii_50th"; 05: the 5th female, "hybrid_iii_5th", the NCAP front passenger
    since 2011). A header without the record gives the 50th male; another dummy is a
    ValueError naming the field."""
    loc = SEAT_OCCLOC[seat]
    kind = test.attributes.get(f"OCCUPANT.{loc}.OCCTYP")
    size = test.attributes.get(f"OCCUPANT.{loc}.DUMSIZ")
    if kind is None and size is None:
        return "hybrid_iii_50th"
    if str(kind).strip().upper() != "H3" or str(size).strip() not in DUMMY_MODELS:
        raise ValueError(
            f"test {test.test_number}: OCCUPANT.{loc} (the {seat}) is OCCTYP = {kind!r}, "
            f"DUMSIZ = {size!r}: the multibody occupant models the Hybrid III (OCCTYP H3) "
            f"of DUMSIZ {' or '.join(DUMMY_MODELS)} only")
    return DUMMY_MODELS[str(size).strip()]


def multibody_interior(p: MultibodyRestraint, seat: Seat = "driver",
                       occupant: Occupant | None = None) -> Interior:
    """The frontal interior of ``p`` around ``occupant`` (default the Hybrid III 50th),
    belt outboard on the left (driver) or right (passenger)."""
    occ = occupant if occupant is not None else hybrid_iii_50th()
    return frontal_interior(occ, outboard="left" if seat == "driver" else "right",
                            **interior_options(p))


def primary_crossmember_channels(test: TestData) -> tuple[Channel, ...]:
    """The rear-seat crossmember X accelerometers, without NHTSA's redundant ones
    (description ending in "XR") where primaries exist."""
    chs = crossmember_channels(test)
    primary = tuple(c for c in chs if not c.description.strip().upper().endswith("XR"))
    return primary or chs


def cabin_pulse(test: TestData, channels: Sequence[int] | None = None, *,
                cfc: float = 60, end: float = 0.2, step: float = 0.0005) -> TablePulse:
    """The cabin deceleration (m/s^2, > 0 slowing down) as a sled pulse: the mean of
    ``channels`` (default :func:`primary_crossmember_channels`; 093 and 094 in NHTSA
    10146) filtered CFC ``cfc``, from t = 0 (first contact) to ``end`` s, every ``step``
    s, its first point set to zero. The channels must share one time grid."""
    chs = (primary_crossmember_channels(test) if channels is None
           else tuple(test.channel(int(n)) for n in channels))
    if not chs:
        raise ValueError(f"test {test.test_number}: no valid rear-seat crossmember X "
                         f"accelerometer; pass channels=")
    c1 = chs[0]
    for c in chs[1:]:
        if c.values.shape != c1.values.shape or c.t_start != c1.t_start or c.dt != c1.dt:
            raise ValueError(f"channel {c.number}: its time grid differs from channel "
                             f"{c1.number}'s; resample first")
    mean = (0.5 * (c1.values + chs[1].values) if len(chs) == 2
            else np.mean([c.values for c in chs], axis=0))
    a = pulse.cfc_filter(mean, c1.sample_rate, cfc)
    keep = (c1.time >= 0.0) & (c1.time <= end)
    stride = round(step / c1.dt)
    t, d = c1.time[keep][::stride], -a[keep][::stride]
    d[0] = 0.0
    return TablePulse(time=tuple(t - t[0]), accel=tuple(d))


def multibody_sled(test: TestData, p: MultibodyRestraint, seat: Seat = "driver", *,
                   sled_pulse: TablePulse | None = None,
                   occupant: Occupant | None = None) -> OccupantSled:
    """``occupant`` (default the test's own dummy in ``seat``, :func:`test_dummy`) in
    ``seat`` on the test's cabin pulse (``sled_pulse``, default :func:`cabin_pulse`)
    from its impact speed, restrained by ``p``, run over :data:`WINDOW`."""
    occ = occupant if occupant is not None else OCCUPANT_MODELS[test_dummy(test, seat)]()
    return OccupantSled(occupant=occ, interior=multibody_interior(p, seat, occ),
                        pulse=sled_pulse if sled_pulse is not None else cabin_pulse(test),
                        speed=float(test.vehicle.speed), duration=WINDOW[1],
                        title=f"test {test.test_number} {seat}")


def chest_deflection_channel(test: TestData, seat: Seat = "driver") -> Channel:
    """The chest deflection (displacement) channel of the driver or front passenger."""
    hits = [ch for ch in test.find(location=f"{seat.upper()} CHEST", axis="X", unit="m")
            if not is_invalid(ch)]
    if not hits:
        raise ValueError(f"test {test.test_number}: no valid {seat} chest deflection channel")
    return hits[0]


def measured_chest(test: TestData, seat: Seat, time: np.ndarray
                   ) -> tuple[np.ndarray, np.ndarray]:
    """Chest X (m/s^2) and chest deflection (m, compression > 0), CFC 180, on ``time``."""
    out = []
    for ch, sign in ((occupant_channel(test, seat), 1.0),
                     (chest_deflection_channel(test, seat), -1.0)):
        v = pulse.cfc_filter(ch.values, ch.sample_rate, CFC_CHEST)
        out.append(sign * np.interp(time, ch.time, v))
    return out[0], out[1]


def simulated_chest(r: Result) -> tuple[np.ndarray, np.ndarray]:
    """The model's chest X (m/s^2) and chest deflection (m), CFC 180."""
    fs = r.scenario.output_rate
    return (pulse.cfc_filter(r["occupant/chest/a_x"], fs, CFC_CHEST),
            pulse.cfc_filter(r["occupant/chest/deflection"], fs, CFC_CHEST))


@dataclass(frozen=True)
class ChestScore:
    """The model's chest against the test's over :data:`WINDOW` (:func:`chest_score`).

    iso_chest_x: ISO/TS 18571 overall rating of chest X, with its corridor, phase,
    magnitude and slope scores; iso_deflection: the overall rating of the deflection.
    chest_peak_sim, chest_peak_test: m/s^2, the peak deceleration (-min of chest X);
    chest_peak_time_sim, chest_peak_time_test: s, its time. deflection_sim,
    deflection_test: m, the peak deflection. chest_peak_error, deflection_error: model /
    test - 1 of those peaks.
    """

    iso_chest_x: float
    iso_corridor: float
    iso_phase: float
    iso_magnitude: float
    iso_slope: float
    iso_deflection: float
    chest_peak_sim: float
    chest_peak_test: float
    chest_peak_time_sim: float
    chest_peak_time_test: float
    deflection_sim: float
    deflection_test: float
    chest_peak_error: float
    deflection_error: float

    def as_dict(self) -> dict[str, float]:
        return asdict(self)


def chest_score(time: np.ndarray, sample_rate: float, model_x: np.ndarray,
                model_deflection: np.ndarray, test_x: np.ndarray,
                test_deflection: np.ndarray, window: tuple[float, float] = WINDOW
                ) -> ChestScore:
    """Score a model's chest X (m/s^2, a frontal deceleration negative) and deflection
    (m, compression > 0) against the test's, all on ``time`` (s) sampled at
    ``sample_rate`` (Hz) and already filtered: ISO/TS 18571 (:func:`mjcrash.pulse.
    iso18571`, the test as reference) and the peaks over ``window``."""
    t = np.asarray(time)
    sx, sd = np.asarray(model_x), np.asarray(model_deflection)
    mx, md = np.asarray(test_x), np.asarray(test_deflection)
    w = (t >= window[0]) & (t <= window[1])
    iso = pulse.iso18571(mx[w], sx[w], sample_rate)
    iso_d = pulse.iso18571(md[w], sd[w], sample_rate)
    return ChestScore(
        iso_chest_x=iso.overall, iso_corridor=iso.corridor, iso_phase=iso.phase,
        iso_magnitude=iso.magnitude, iso_slope=iso.slope, iso_deflection=iso_d.overall,
        chest_peak_sim=float(-sx[w].min()), chest_peak_test=float(-mx[w].min()),
        chest_peak_time_sim=float(t[w][np.argmin(sx[w])]),
        chest_peak_time_test=float(t[w][np.argmin(mx[w])]),
        deflection_sim=float(sd[w].max()), deflection_test=float(md[w].max()),
        chest_peak_error=float(-sx[w].min() / -mx[w].min() - 1.0),
        deflection_error=float(sd[w].max() / md[w].max() - 1.0))


def score_run(test: TestData, r: Result, seat: Seat = "driver") -> ChestScore:
    """:func:`chest_score` of a multibody run against the test's ``seat`` channels."""
    sx, sd = simulated_chest(r)
    mx, md = measured_chest(test, seat, r.time)
    return chest_score(r.time, r.scenario.output_rate, sx, sd, mx, md)


def objective(s: ChestScore) -> float:
    """What the fit minimises: (1 - ISO chest X) + |chest peak error| + |deflection
    peak error| + 0.25 (1 - ISO deflection), plus 5 times the hinges that push each
    inside its target with a margin (ISO >= 0.82, chest peak within 7 %, deflection
    within 10 %; the targets are 0.8, 10 % and 15 %)."""
    e_x, e_d = abs(s.chest_peak_error), abs(s.deflection_error)
    return (1.0 - s.iso_chest_x) + e_x + e_d + 0.25 * (1.0 - s.iso_deflection) + \
        5.0 * (max(0.0, 0.82 - s.iso_chest_x) + max(0.0, e_x - 0.07)
               + max(0.0, e_d - 0.10))


@dataclass(frozen=True)
class MultibodyFit:
    """What :func:`fit_multibody_occupant` found.

    seat: the seat fitted. restraint: the fitted parameters; start: where the fit
    started. score, start_score: their :class:`ChestScore`; value, start_value: their
    :func:`objective`. scenario: the fitted OccupantSled. evaluations: model runs made
    (at most ``budget``); history: one entry per run (the score's fields, "objective"
    and the parameters; a failed run: "objective" and the parameters only). seconds:
    wall time of the search. survey, starts, max_evals: the search's sizes (Sobol
    points, Powell starts, most runs of each Powell search). budget: the bound asked
    for (None: none). chest_channels: (chest X, deflection) channel numbers;
    pulse_channels: the crossmember channels of the cabin pulse.
    """

    seat: str
    restraint: MultibodyRestraint
    start: MultibodyRestraint
    score: ChestScore
    start_score: ChestScore
    value: float
    start_value: float
    scenario: OccupantSled
    evaluations: int
    history: tuple[Mapping[str, float], ...]
    seconds: float
    survey: int
    starts: int
    max_evals: int
    budget: int | None
    chest_channels: tuple[int, int]
    pulse_channels: tuple[int, ...]


class _Spent(Exception):
    """The evaluation budget is used up."""


def search_sizes(budget: int | None) -> tuple[int, int, int]:
    """(survey, starts, max_evals) of the search for ``budget`` runs.

    None: the analysis's 64 Sobol points, 3 Powell starts of at most 120 runs each
    (with the start point at most 425 runs). A budget N >= 1: the start point, a
    survey of the largest power of two <= (N - 1) / 4 points (at most 64; none under
    5), and what is left split over up to 3 Powell searches (one per 40 runs), so at
    most N runs in all (425 gives the sizes of None)."""
    if budget is None:
        return 64, 3, 120
    if isinstance(budget, bool) or not isinstance(budget, int) or budget < 1:
        raise ValueError(f"budget = {budget!r}: a whole number of model runs, >= 1")
    quarter = (budget - 1) // 4
    survey = min(64, 1 << (quarter.bit_length() - 1)) if quarter >= 1 else 0
    rest = budget - 1 - survey
    starts = min(3, max(1, rest // 40)) if rest else 0
    return survey, starts, rest // starts if starts else 0


def fit_multibody_occupant(test: TestData, *, seat: Seat = "driver",
                           budget: int | None = None,
                           start: MultibodyRestraint | None = None,
                           pulse_channels: Sequence[int] | None = None,
                           seed: int = 10146,
                           progress: Callable[[str], None] | None = None) -> MultibodyFit:
    """Fit :class:`MultibodyRestraint` to ``seat``'s chest channels of ``test``.

    The occupant rides :func:`multibody_sled` (the cabin pulse of ``pulse_channels``,
    default the primary crossmember X accelerometers); each run is scored by
    :func:`score_run` and :func:`objective`; a run that fails (unstable) scores
    :data:`FAILED`. The search, on the box of :data:`BOUNDS` mapped to [0, 1]: the
    ``start`` point (default :class:`MultibodyRestraint`), a scrambled Sobol survey
    (``seed``), then Powell (xtol 1e-3, ftol 1e-4, at most ``max_evals`` runs) from
    the best survey points; the result is the best of the survey points and Powell's
    results, so never worse than ``start``. ``budget`` bounds the model runs
    (:func:`search_sizes`), and each Powell search then also contributes the best
    point it ran (Powell's own result drops an improvement found in a line search
    that its maxfev cut short: with a tiny budget that is most of them). None: the
    search of ``analysis/occupant_10146.py`` exactly, at most 425 runs. The fitted
    and starting scores are those of the search's own runs (no extra runs).
    progress: called with a line of text as the search goes on. Raises ValueError
    where the test lacks the channels, or when the start point's own run fails.
    """
    from scipy.optimize import minimize
    from scipy.stats import qmc

    from ..engine import SimulationError
    from ..engine.occupant_reduce import run_occupant_sled

    def say(message: str) -> None:
        log.info(message)
        if progress is not None:
            progress(message)

    start = start if start is not None else MultibodyRestraint()
    survey, starts, max_evals = search_sizes(budget)
    if pulse_channels is None:
        used = tuple(c.number for c in primary_crossmember_channels(test))
    else:
        used = tuple(int(n) for n in pulse_channels)
    sled_pulse = cabin_pulse(test, used)
    chest = (occupant_channel(test, seat).number, chest_deflection_channel(test, seat).number)
    lo = np.array([b[0] for b in BOUNDS])
    hi = np.array([b[1] for b in BOUNDS])
    history: list[dict[str, float]] = []
    scores: dict[bytes, ChestScore | None] = {}  # by the point's bytes
    best: list[tuple[float, np.ndarray]] = []  # the best point of the current search

    def unpack(u: np.ndarray) -> MultibodyRestraint:
        return MultibodyRestraint(
            **dict(zip(NAMES, (lo + np.clip(u, 0, 1) * (hi - lo)).tolist(), strict=False)))

    def evaluate(u: np.ndarray) -> float:
        if budget is not None and len(history) >= budget:
            raise _Spent
        u = np.asarray(u, dtype=float)
        p = unpack(u)
        s: ChestScore | None
        try:
            s = score_run(test, run_occupant_sled(
                multibody_sled(test, p, seat, sled_pulse=sled_pulse)), seat)
        except (SimulationError, ValueError) as exc:  # an unstable trial scores badly
            say(f"trial failed: {exc}")
            s, j = None, FAILED
            history.append({"objective": j, **p.as_dict()})
        else:
            j = objective(s)
            history.append({**s.as_dict(), "objective": j, **p.as_dict()})
        scores[u.tobytes()] = s
        if not best or j < best[0][0]:
            best[:] = [(j, u.copy())]
        if len(history) % 10 == 0:
            say(f"run {len(history)}: objective {j:.4f}")
        return j

    t0 = _time.perf_counter()
    say(f"multibody {seat}: fitting {len(NAMES)} restraint parameters to chest X "
        f"{chest[0]:03d} and deflection {chest[1]:03d} (ISO/TS 18571, CFC {CFC_CHEST}); "
        f"survey {survey}, Powell {starts} x {max_evals} runs"
        + (f", at most {budget} runs" if budget is not None else ""))
    u0 = (start.as_array() - lo) / (hi - lo)
    points = [u0]
    if survey:
        points += list(qmc.Sobol(len(NAMES), scramble=True, seed=seed).random(survey))
    values = []
    for u in points:
        try:
            values.append(evaluate(u))
        except _Spent:
            break
    start_score = scores[u0.tobytes()]
    if start_score is None:
        raise ValueError(f"the start point's run failed: {start}")
    found = [(v, u) for v, u in zip(values, points, strict=False)]
    say(f"survey done: {len(values)} runs, best objective {min(values):.4f}")
    for i in np.argsort(values)[:starts]:
        if budget is not None and len(history) >= budget:
            break
        best.clear()
        try:
            res = minimize(evaluate, points[i], method="Powell",
                           bounds=[(0.0, 1.0)] * len(NAMES),
                           options={"maxfev": max_evals, "xtol": 1e-3, "ftol": 1e-4})
        except _Spent:
            if best:
                found.append(best[0])
            break
        found.append((float(res.fun), res.x))
        if budget is not None and best:
            found.append(best[0])
        say(f"Powell from survey point {int(i)}: objective {float(res.fun):.4f}, "
            f"{len(history)} runs so far")
    seconds = _time.perf_counter() - t0
    value, u_best = min(found, key=lambda f: f[0])
    fitted = unpack(u_best)
    score = scores.get(np.asarray(u_best, dtype=float).tobytes())
    if score is None:  # not one of the points run (Powell returns one): score it
        score = score_run(test, run_occupant_sled(
            multibody_sled(test, fitted, seat, sled_pulse=sled_pulse)), seat)
    say(f"fitted in {len(history)} runs, {seconds:.0f} s: objective {value:.4f} "
        f"(start {values[0]:.4f}), ISO chest X {score.iso_chest_x:.3f}")
    return MultibodyFit(
        seat=seat, restraint=fitted, start=start, score=score, start_score=start_score,
        value=float(value), start_value=float(values[0]),
        scenario=multibody_sled(test, fitted, seat, sled_pulse=sled_pulse),
        evaluations=len(history), history=tuple(history), seconds=seconds, survey=survey,
        starts=starts, max_evals=max_evals, budget=budget, chest_channels=chest,
        pulse_channels=used)


# ---------------------------------------------------------------------------------
# the fitted occupant as a scene file

#: dimension -> the SI unit the occupant scene writes its quantities in (exact: factor 1)
_SI = {"length": "m", "time": "s", "velocity": "m/s", "force": "N", "stiffness": "N/m",
       "frequency": "Hz", "acceleration": "m/s^2"}


def _quantity(value: float, dimension: str) -> str:
    """``value`` (SI) as TOML: a string with its SI unit, or a bare number; repr keeps
    every digit, so it reads back to the same float."""
    unit = _SI.get(dimension)
    return f'"{float(value)!r} {unit}"' if unit else repr(float(value))


def occupant_scene_toml(fit: MultibodyFit, header: Sequence[str] = ()) -> str:
    """The fitted occupant as the short occupant-sled scene form
    (:func:`mjcrash.io.scenefile.load` reads it back to ``fit.scenario``, exactly):
    ``[scenario]`` type "occupant_sled", title, duration, output rate and speed;
    ``[occupant] model`` (the fitted dummy's, :data:`DUMMY_MODELS`); ``[interior]
    preset`` (the seat) with the fitted :func:`interior_options`; ``[pulse]`` type
    "table" with the cabin pulse (``time_unit = "s"``, ``accel_unit = "m/s^2"``).
    Quantities are written in SI with their units and every digit. ``header``: comment
    lines at the top."""
    from ..model.occupant_sled import INTERIOR_OPTIONS

    sc = fit.scenario
    assert isinstance(sc.pulse, TablePulse)
    lines = [f"# {line}".rstrip() for text in header for line in text.splitlines()]
    model = next((k for k, make in OCCUPANT_MODELS.items() if make() == sc.occupant), None)
    if model is None:
        raise ValueError(f"occupant {sc.occupant.name!r}: the short occupant scene form names a "
                         f"built-in model ({', '.join(OCCUPANT_MODELS)}); this occupant is none "
                         "of them as built")
    lines += ["# mjcrash occupant scene (mjcrash fit --occupant --multibody): the multibody",
              f"# {model} on the test's cabin pulse, restraint parameters fitted", "",
              "[scenario]", 'type = "occupant_sled"',
              f"title = {_toml_string(sc.title)}",
              f"duration = {_quantity(sc.duration, 'time')}",
              f"output_rate = {_quantity(sc.output_rate, 'frequency')}",
              f"speed = {_quantity(sc.speed, 'velocity')}", "",
              "[occupant]", f'model = "{model}"', "",
              "[interior]", f'preset = "{fit.seat}"']
    for key, value in interior_options(fit.restraint).items():
        lines.append(f"{key} = {_quantity(value, INTERIOR_OPTIONS[key])}")
    lines += ["", "[pulse]", 'type = "table"', 'time_unit = "s"', 'accel_unit = "m/s^2"']
    for key, values in (("time", sc.pulse.time), ("accel", sc.pulse.accel)):
        body = [", ".join(repr(float(v)) for v in values[i:i + 6])
                for i in range(0, len(values), 6)]
        lines += [f"{key} = [", *[f"    {b}," for b in body], "]"]
    return "\n".join(lines) + "\n"


def _toml_string(text: str) -> str:
    import json

    return json.dumps(text)  # a JSON string is a TOML basic string


def write_occupant_scene(fit: MultibodyFit, path: str | os.PathLike[str],
                         header: Sequence[str] = ()) -> None:
    """Write :func:`occupant_scene_toml` to ``path`` (UTF-8), after checking that it
    reads back (:func:`mjcrash.io.scenefile.loads`) to ``fit.scenario``."""
    from ..io import scenefile

    text = occupant_scene_toml(fit, header)
    back = scenefile.loads(text, os.fspath(path))
    if back != fit.scenario:
        raise ValueError(f"{os.fspath(path)}: the occupant scene does not read back to the "
                         f"fitted scenario")
    with open(path, "w", encoding="utf-8") as fh:
        fh.write(text)
