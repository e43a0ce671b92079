"""Closed-form and semi-closed-form responses of crash lumped-parameter models.

Huang, *Vehicle Crash Dynamics* (2002), ch. 4-5, re-derived from the mechanics:
spring-mass, Kelvin and Maxwell barrier impacts, hybrid (standard solid) models #1 and
#2 with their dynamic equivalency and series combination, the two-mass-spring-damper
model with its pre-program and post-crash inverse problems, vehicle-to-vehicle
effective-mass relations, and the occupant spring-mass model with restraint slack
under TESW and sine excitation (dynamic amplification factor).

Pure numpy/scipy; SI throughout (kg, m, s, N/m, N s/m, m/s, m/s^2, J, rad/s). Convert
book units at the edges with :mod:`mjcrash.units` (e.g. ``w * KLB`` for a weight of
``w`` klb, ``k * KIP / INCH`` for klb/in, ``c * KIP / INCH`` for klb-s/in).

Sign conventions. Barrier models: ``x`` is the crush of the mass toward the barrier
(the mass moves at ``+speed`` at t = 0 and the elements are unstressed), ``v = dx/dt``
and ``a = dv/dt`` (negative while decelerating). The responses are those of the linear
(bonded) model for every t >= 0; in a real impact the mass leaves the barrier when the
barrier force ``-m a`` first returns to zero, after which the formulas no longer apply.
Occupant models use decelerations (positive when the sled slows down).

Each ``response(t)`` takes times ``t`` [n] (s, >= 0) and returns a frozen dataclass of
read-only arrays [n]. Characteristic roots are complex arrays (1/s).
"""

from __future__ import annotations

import abc

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from functools import cached_property

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.optimize import brentq, least_squares

__all__ = [
    "HybridModel1",
    "HybridModel2",
    "HybridResponse",
    "Kelvin",
    "Maxwell",
    "Motion",
    "OccupantPeak",
    "OccupantResponse",
    "OccupantSine",
    "OccupantTESW",
    "SpringMassBarrier",
    "TargetFit",
    "TwoMassFit",
    "TwoMassModel",
    "TwoMassResponse",
    "VehicleToVehicle",
    "combine_hybrid_in_series",
    "effective_mass",
    "fit_two_mass",
    "halfsine_displacement",
    "hybrid1_to_hybrid2",
    "hybrid2_to_hybrid1",
    "mass_reduction_factors",
    "restitution",
    "series",
    "sine_daf_zero_slack",
    "sine_peak_time_zero_slack",
    "stiffness_from_crush",
    "stiffness_from_peak_deceleration",
    "superpose",
    "tesw_peak_zero_slack",
    "two_mass_from_targets",
]

FloatArray = NDArray[np.float64]
ComplexArray = NDArray[np.complex128]


# ---------------------------------------------------------------------------------
# helpers


def _positive(name: str, value: float) -> float:
    v = float(value)
    if not math.isfinite(v) or v <= 0.0:
        raise ValueError(f"{name} = {value!r}: must be finite and > 0")
    return v


def _nonnegative(name: str, value: float) -> float:
    v = float(value)
    if not math.isfinite(v) or v < 0.0:
        raise ValueError(f"{name} = {value!r}: must be finite and >= 0")
    return v


def _finite(name: str, value: float) -> float:
    v = float(value)
    if not math.isfinite(v):
        raise ValueError(f"{name} = {value!r}: must be finite")
    return v


def _times(t: ArrayLike) -> FloatArray:
    """Times as a 1-D float array [n] (s), finite and >= 0."""
    arr = np.atleast_1d(np.asarray(t, dtype=float))
    if arr.ndim != 1:
        raise ValueError(f"t: expected a 1-D array of times, got shape {arr.shape}")
    if not np.all(np.isfinite(arr)) or np.any(arr < 0.0):
        raise ValueError("t: times must be finite and >= 0 (s)")
    return arr


def _frozen(*arrays: NDArray) -> tuple[FloatArray, ...]:
    out = []
    for a in arrays:
        a = np.array(a, dtype=float)
        a.setflags(write=False)
        out.append(a)
    return tuple(out)


def _damped_pair(sigma: float, beta2: float, t: FloatArray) -> tuple[FloatArray, FloatArray]:
    """``(e^{-sigma t} cosh(beta t), e^{-sigma t} sinh(beta t) / beta)`` for real beta^2.

    beta^2 < 0 gives ``cos(w t)``, ``sin(w t) / w`` (w = sqrt(-beta^2)) and beta^2 = 0
    gives ``1``, ``t``, each times ``e^{-sigma t}``; the pair is continuous in beta^2.
    """
    if beta2 > 0.0:
        b = math.sqrt(beta2)
        e1, e2 = np.exp((b - sigma) * t), np.exp(-(b + sigma) * t)
        near = 2.0 * b * t < 1.0  # avoid cancellation in e1 - e2
        sh = np.where(near, e2 * np.expm1(np.minimum(2.0 * b * t, 1.0)), e1 - e2) / (2.0 * b)
        return 0.5 * (e1 + e2), sh
    decay = np.exp(-sigma * t)
    if beta2 < 0.0:
        w = math.sqrt(-beta2)
        return decay * np.cos(w * t), decay * np.sin(w * t) / w
    return decay, decay * t


def _phi1(z: ComplexArray) -> ComplexArray:
    """(e^z - 1) / z (complex), 1 at z = 0."""
    z = np.asarray(z, dtype=complex)
    zero = z == 0
    return np.where(zero, 1.0, np.expm1(z) / np.where(zero, 1.0, z))


def _roots(coeffs: Sequence[float]) -> ComplexArray:
    """Roots of a real polynomial (highest power first), polished by Newton steps."""
    p = np.asarray(coeffs, dtype=float)
    r = np.roots(p).astype(complex)
    dp = np.polyder(p)
    for _ in range(3):
        d = np.polyval(dp, r)
        step = np.where(d != 0, np.polyval(p, r) / np.where(d != 0, d, 1.0), 0.0)
        r = r - step
    return r[np.lexsort((r.imag, r.real))]


def _check_distinct(roots: ComplexArray, what: str) -> None:
    scale = float(np.max(np.abs(roots))) or 1.0
    n = len(roots)
    for i in range(n):
        for j in range(i + 1, n):
            if abs(roots[i] - roots[j]) <= 1e-7 * scale:
                raise ValueError(
                    f"{what}: repeated characteristic roots {roots[i]:.6g}, {roots[j]:.6g}; "
                    "the modal expansion needs distinct roots (perturb a parameter)"
                )


def _modal_coefficients(roots: ComplexArray, initial: Sequence[float]) -> ComplexArray:
    """C with sum_i C_i s_i^p = initial[p], p = 0..n-1 (x = sum_i C_i e^{s_i t})."""
    vander = np.vander(roots, len(roots), increasing=True).T
    return np.linalg.solve(vander, np.asarray(initial, dtype=complex))


def _modal_eval(roots: ComplexArray, amps: ComplexArray, t: FloatArray) -> FloatArray:
    """Re sum_i amps_i e^{s_i t} at times t [n]."""
    return np.real(np.exp(np.outer(t, roots)) @ amps)


def _modal_square_integral(roots: ComplexArray, amps: ComplexArray, t: FloatArray) -> FloatArray:
    """int_0^t w(s)^2 ds for real w = sum_i amps_i e^{s_i t} (closed form), at t [n]."""
    lam = roots[:, None] + roots[None, :]
    pair = amps[:, None] * amps[None, :]
    z = t[:, None, None] * lam[None, :, :]
    return np.real(np.sum(pair[None] * t[:, None, None] * _phi1(z), axis=(1, 2)))


def _downcrossings(f: Callable[[FloatArray], FloatArray], t0: float, t1: float,
                   step: float) -> list[float]:
    """Times in (t0, t1] where the vectorised f goes from > 0 to <= 0, refined by
    Brent's method on a grid of spacing ``step``."""
    n = max(int(math.ceil((t1 - t0) / step)), 1)
    grid = np.linspace(t0, t1, n + 1)
    val = f(grid)
    idx = np.nonzero((val[:-1] > 0.0) & (val[1:] <= 0.0))[0]

    def scalar(tau: float) -> float:
        return float(f(np.array([tau]))[0])

    return [float(brentq(scalar, grid[i], grid[i + 1], xtol=1e-15,
                         rtol=4 * np.finfo(float).eps, maxiter=200)) for i in idx]


def _first_downcrossing(f: Callable[[FloatArray], FloatArray], t0: float, step: float,
                        t_end: float) -> float | None:
    """First time after t0 (f(t0) >= 0) where f goes from > 0 to <= 0; None if none
    before t_end. Returns t0 itself when f is already <= 0 one step later."""
    chunk = 256 * step
    a = t0
    if f(np.array([t0 + step]))[0] <= 0.0 and f(np.array([t0]))[0] <= 0.0:
        return t0
    while a < t_end:
        b = min(a + chunk, t_end)
        found = _downcrossings(f, a, b, step)
        if found:
            return found[0]
        a = b
    return None


# ---------------------------------------------------------------------------------
# kinematics container and superposition


@dataclass(frozen=True)
class Motion:
    """Kinematics of one mass at times ``t``.

    Attributes:
        t: times [n] (s).
        x: displacement (crush toward the barrier) [n] (m).
        v: velocity dx/dt [n] (m/s).
        a: acceleration dv/dt [n] (m/s^2; negative while decelerating).
    """

    t: FloatArray
    x: FloatArray
    v: FloatArray
    a: FloatArray

    @classmethod
    def of(cls, t: ArrayLike, x: ArrayLike, v: ArrayLike, a: ArrayLike) -> Motion:
        """Build with read-only float copies of the arrays (all [n])."""
        return cls(*_frozen(t, x, v, a))


def superpose(*responses: Motion) -> Motion:
    """Sum of linear responses evaluated at the same times (principle of superposition).

    For a linear model with unstressed initial state the response is proportional to
    the impact speed, so the responses at V1 and V2 add up to the response at V1 + V2.

    Args:
        responses: one or more :class:`Motion` with identical ``t`` [n] (s).

    Returns:
        A :class:`Motion` whose x, v, a [n] (m, m/s, m/s^2) are the sums.
    """
    if not responses:
        raise ValueError("superpose: give at least one response")
    t = responses[0].t
    for r in responses[1:]:
        if r.t.shape != t.shape or not np.array_equal(r.t, t):
            raise ValueError("superpose: responses must share the same times t")
    return Motion.of(t, sum(r.x for r in responses), sum(r.v for r in responses),
                     sum(r.a for r in responses))


# ---------------------------------------------------------------------------------
# spring-mass barrier impact (Huang 4.5)


@dataclass(frozen=True)
class SpringMassBarrier:
    """Mass ``m`` on a linear spring ``k`` hitting a rigid barrier at ``speed``.

    m x'' + k x = 0, x(0) = 0, x'(0) = V:  x = (V/omega) sin(omega t),
    v = V cos(omega t), a = -V omega sin(omega t), omega = sqrt(k/m).

    Attributes:
        mass: m (kg).
        stiffness: k (N/m).
        speed: impact speed V (m/s).
    """

    mass: float
    stiffness: float
    speed: float

    def __post_init__(self) -> None:
        _positive("mass", self.mass)
        _positive("stiffness", self.stiffness)
        _finite("speed", self.speed)

    @property
    def omega(self) -> float:
        """Natural circular frequency sqrt(k/m) (rad/s)."""
        return math.sqrt(self.stiffness / self.mass)

    @property
    def frequency(self) -> float:
        """Natural frequency omega / 2 pi (Hz)."""
        return self.omega / (2.0 * math.pi)

    @property
    def dynamic_crush(self) -> float:
        """Dynamic (maximum) crush C = V / omega (m)."""
        return self.speed / self.omega

    @property
    def peak_deceleration(self) -> float:
        """Peak deceleration A = V omega (m/s^2), at the time of dynamic crush."""
        return self.speed * self.omega

    @property
    def time_of_dynamic_crush(self) -> float:
        """T_m = pi / (2 omega) (s)."""
        return 0.5 * math.pi / self.omega

    @property
    def separation_time(self) -> float:
        """pi / omega (s): the spring force returns to zero, the mass leaves at -V."""
        return math.pi / self.omega

    def response(self, t: ArrayLike) -> Motion:
        """x, v, a at times t [n] (s) -> :class:`Motion` (m, m/s, m/s^2)."""
        tt = _times(t)
        w, v0 = self.omega, self.speed
        s, c = np.sin(w * tt), np.cos(w * tt)
        return Motion.of(tt, v0 / w * s, v0 * c, -v0 * w * s)


def stiffness_from_crush(mass: float, speed: float, crush: float) -> float:
    """Spring-mass stiffness reproducing a test's dynamic crush: k = m V^2 / C^2.

    Args:
        mass: m (kg). speed: impact speed V (m/s). crush: dynamic crush C (m).

    Returns:
        k (N/m).
    """
    _positive("mass", mass)
    _positive("crush", crush)
    return mass * _finite("speed", speed) ** 2 / crush**2


def stiffness_from_peak_deceleration(mass: float, speed: float,
                                     peak_deceleration: float) -> float:
    """Spring-mass stiffness reproducing a test's peak deceleration: k = m (A / V)^2.

    Args:
        mass: m (kg). speed: impact speed V (m/s, != 0).
        peak_deceleration: A (m/s^2).

    Returns:
        k (N/m).
    """
    _positive("mass", mass)
    _positive("peak_deceleration", peak_deceleration)
    v = _finite("speed", speed)
    if v == 0.0:
        raise ValueError("speed = 0: the peak deceleration gives no stiffness")
    return mass * (peak_deceleration / v) ** 2


# ---------------------------------------------------------------------------------
# Kelvin model (Huang 4.9, 5.2.2)


@dataclass(frozen=True)
class Kelvin:
    """Mass on a spring ``k`` in parallel with a damper ``c`` against a rigid barrier.

    m x'' + c x' + k x = 0, x(0) = 0, x'(0) = V. With sigma = c/2m = zeta omega and
    beta^2 = sigma^2 - omega^2:  x = V e^{-sigma t} sinh(beta t)/beta,
    v = V e^{-sigma t} (cosh(beta t) - sigma sinh(beta t)/beta), a = -(c v + k x)/m
    (beta imaginary: underdamped; beta = 0: critically damped; beta real: overdamped).

    Attributes:
        mass: m (kg). stiffness: k (N/m). damping: c (N s/m, >= 0). speed: V (m/s).
    """

    mass: float
    stiffness: float
    damping: float
    speed: float

    def __post_init__(self) -> None:
        _positive("mass", self.mass)
        _positive("stiffness", self.stiffness)
        _nonnegative("damping", self.damping)
        _finite("speed", self.speed)

    @property
    def omega(self) -> float:
        """Undamped natural circular frequency sqrt(k/m) (rad/s)."""
        return math.sqrt(self.stiffness / self.mass)

    @property
    def zeta(self) -> float:
        """Damping factor c / (2 sqrt(k m)) (1)."""
        return self.damping / (2.0 * math.sqrt(self.stiffness * self.mass))

    @property
    def _sigma_beta2(self) -> tuple[float, float]:
        sigma = self.damping / (2.0 * self.mass)
        w2 = self.stiffness / self.mass
        beta2 = sigma**2 - w2
        if abs(beta2) <= 1e-12 * w2:
            beta2 = 0.0
        return sigma, beta2

    @property
    def regime(self) -> str:
        """'underdamped', 'critically damped' or 'overdamped'."""
        beta2 = self._sigma_beta2[1]
        return "underdamped" if beta2 < 0 else "overdamped" if beta2 > 0 else \
            "critically damped"

    @property
    def characteristic_roots(self) -> ComplexArray:
        """Roots of m s^2 + c s + k = 0 [2] (1/s, complex)."""
        return _roots([self.mass, self.damping, self.stiffness])

    @property
    def initial_deceleration(self) -> float:
        """Deceleration at t = 0: c V / m (m/s^2)."""
        return self.damping * self.speed / self.mass

    @property
    def initial_slope(self) -> float:
        """Initial slope of the deceleration-vs-crush curve, d(-a)/dx at t = 0 (1/s^2).

        d(-a)/dt = (c a + k v)/m gives at t = 0 (a = -cV/m, v = V) a jerk
        V (k/m - c^2/m^2); dividing by dx/dt = V: omega^2 (1 - 4 zeta^2). Independent
        of the impact speed; positive for zeta < 0.5, negative for zeta > 0.5.
        """
        return self.omega**2 * (1.0 - 4.0 * self.zeta**2)

    @property
    def initial_jerk(self) -> float:
        """Rate of change of the deceleration at t = 0, d(-a)/dt = V * initial_slope
        (m/s^3)."""
        return self.speed * self.initial_slope

    @property
    def time_of_dynamic_crush(self) -> float:
        """First time of zero velocity (s): atan(w_d/sigma)/w_d (under), 1/omega
        (critical), atanh(beta/sigma)/beta (over)."""
        sigma, beta2 = self._sigma_beta2
        if beta2 < 0:
            wd = math.sqrt(-beta2)
            return math.atan2(wd, sigma) / wd
        if beta2 == 0:
            return 1.0 / sigma
        b = math.sqrt(beta2)
        return math.atanh(b / sigma) / b

    @property
    def dynamic_crush(self) -> float:
        """Maximum crush x(time_of_dynamic_crush) (m)."""
        return float(self.response([self.time_of_dynamic_crush]).x[0])

    def response(self, t: ArrayLike) -> Motion:
        """x, v, a at times t [n] (s) -> :class:`Motion` (m, m/s, m/s^2)."""
        tt = _times(t)
        sigma, beta2 = self._sigma_beta2
        ch, sh = _damped_pair(sigma, beta2, tt)
        x = self.speed * sh
        v = self.speed * (ch - sigma * sh)
        a = -(self.damping * v + self.stiffness * x) / self.mass
        return Motion.of(tt, x, v, a)


# ---------------------------------------------------------------------------------
# Maxwell model (Huang 4.8)


@dataclass(frozen=True)
class Maxwell:
    """Mass on a spring ``k`` in series with a damper ``c`` against a rigid barrier.

    Spring force F = k (x - y) = c y' (y: damper stroke), m x'' = -F. Eliminating y:
    x''' + (k/c) x'' + (k/m) x' = 0, characteristic equation s^3 + (k/c) s^2 +
    (k/m) s = 0 with roots 0 and -sigma +- beta (sigma = k/2c, beta^2 = sigma^2 - k/m).
    Initial conditions x = 0, x' = V, x'' = 0 (spring unstressed). The velocity obeys
    v'' + 2 sigma v' + omega^2 v = 0: v = V e^{-sigma t}(cosh(beta t) + sigma
    sinh(beta t)/beta), a = -V omega^2 e^{-sigma t} sinh(beta t)/beta and
    x = (2 sigma (V - v) - a) / omega^2, which tends to m V / c (permanent set).

    Attributes:
        mass: m (kg). stiffness: k (N/m). damping: c (N s/m). speed: V (m/s).
    """

    mass: float
    stiffness: float
    damping: float
    speed: float

    def __post_init__(self) -> None:
        _positive("mass", self.mass)
        _positive("stiffness", self.stiffness)
        _positive("damping", self.damping)
        _finite("speed", self.speed)

    @property
    def characteristic_coefficients(self) -> tuple[float, float, float, float]:
        """(1, k/c, k/m, 0): monic cubic s^3 + (k/c) s^2 + (k/m) s + 0 (1/s^n)."""
        return (1.0, self.stiffness / self.damping, self.stiffness / self.mass, 0.0)

    @property
    def characteristic_roots(self) -> ComplexArray:
        """Roots [3] (1/s, complex), one of them 0."""
        sigma, beta2 = self._sigma_beta2
        b = np.sqrt(complex(beta2))
        r = np.array([0.0, -sigma + b, -sigma - b], dtype=complex)
        return r[np.lexsort((r.imag, r.real))]

    @property
    def omega(self) -> float:
        """sqrt(k/m) (rad/s)."""
        return math.sqrt(self.stiffness / self.mass)

    @property
    def zeta(self) -> float:
        """Equivalent damping factor of the velocity equation, sqrt(k m) / (2 c) (1)."""
        return math.sqrt(self.stiffness * self.mass) / (2.0 * self.damping)

    @property
    def final_crush(self) -> float:
        """Limit of x as t -> infinity, m V / c (m)."""
        return self.mass * self.speed / self.damping

    @property
    def _sigma_beta2(self) -> tuple[float, float]:
        sigma = 0.5 * self.stiffness / self.damping
        w2 = self.stiffness / self.mass
        beta2 = sigma**2 - w2
        if abs(beta2) <= 1e-12 * w2:
            beta2 = 0.0
        return sigma, beta2

    def response(self, t: ArrayLike) -> Motion:
        """x, v, a at times t [n] (s) -> :class:`Motion` (m, m/s, m/s^2)."""
        tt = _times(t)
        sigma, beta2 = self._sigma_beta2
        ch, sh = _damped_pair(sigma, beta2, tt)
        w2 = self.stiffness / self.mass
        v = self.speed * (ch + sigma * sh)
        a = -self.speed * w2 * sh
        x = (2.0 * sigma * (self.speed - v) - a) / w2
        return Motion.of(tt, x, v, a)


# ---------------------------------------------------------------------------------
# hybrid (standard solid) models (Huang 5.2)


@dataclass(frozen=True)
class HybridResponse:
    """Response of a hybrid model at times ``t``; all arrays [n].

    Attributes:
        t: times (s). x: crush (m). v: velocity (m/s). a: acceleration (m/s^2).
        force: barrier force -m a (N, compression positive).
        spring1_energy: strain energy of spring k1 (J).
        spring2_energy: strain energy of spring k2 (J).
        damper_energy: energy dissipated by the damper since t = 0 (J).
    """

    t: FloatArray
    x: FloatArray
    v: FloatArray
    a: FloatArray
    force: FloatArray
    spring1_energy: FloatArray
    spring2_energy: FloatArray
    damper_energy: FloatArray

    @property
    def crush_energy(self) -> FloatArray:
        """Total crush energy: both spring energies plus the dissipated energy (J) [n]."""
        return self.spring1_energy + self.spring2_energy + self.damper_energy

    @property
    def motion(self) -> Motion:
        """The kinematics as a :class:`Motion`."""
        return Motion(self.t, self.x, self.v, self.a)


@dataclass(frozen=True)
class _Hybrid(abc.ABC):
    mass: float
    k1: float
    k2: float
    damping: float
    speed: float

    def __post_init__(self) -> None:
        _positive("mass", self.mass)
        _positive("k1", self.k1)
        _positive("k2", self.k2)
        _positive("damping", self.damping)
        _finite("speed", self.speed)

    @property
    @abc.abstractmethod
    def characteristic_coefficients(self) -> tuple[float, float, float, float]:
        """(1, t, u, v) of the monic cubic s^3 + t s^2 + u s + v = 0 (1/s, 1/s^2, 1/s^3)."""

    @cached_property
    def characteristic_roots(self) -> ComplexArray:
        """Roots of the characteristic cubic [3] (1/s, complex)."""
        r = _roots(self.characteristic_coefficients)
        _check_distinct(r, type(self).__name__)
        return r

    @cached_property
    def _amps(self) -> ComplexArray:
        # x(0) = 0, x'(0) = V, x''(0) = 0: every spring starts unstressed
        return _modal_coefficients(self.characteristic_roots, [0.0, self.speed, 0.0])

    def _kinematics(self, tt: FloatArray) -> tuple[FloatArray, ...]:
        s, c = self.characteristic_roots, self._amps
        return tuple(_modal_eval(s, c * s**p, tt) for p in range(4))


@dataclass(frozen=True)
class HybridModel1(_Hybrid):
    """Hybrid model #1: spring k1 parallel to a Maxwell branch [k2 in series with c].

    Effective mass m against a rigid barrier; both branches bear on the barrier. With
    the branch force F2 = k2 (x - y) = c y': m x'' = -k1 x - F2 and
    F2' = k2 (x' - F2 / c), so x''' + (k2/c) x'' + ((k1+k2)/m) x' + (k1 k2/(m c)) x = 0:
    t1 = k2/c, u1 = (k1+k2)/m, v1 = k1 k2/(m c). Modal solution
    x = sum_i C_i e^{s_i t} with x(0) = 0, x'(0) = V, x''(0) = 0; the damper energy is
    c int (F2/c)^2 dt, integrated term by term in closed form.

    Book check (Huang 5.2.4: 2 klb, 60 mph, k1 = 2, k2 = 4 klb/in, c = 0.0444 klb-s/in):
    240.7 klb-ft at the dynamic crush 41.7 in at 68.1 ms (printed 240 klb-ft, 68 ms);
    peak -50.47 g at 48.4 ms where "-51 g @ 46 ms" is printed (not reproduced in time).

    Attributes:
        mass: m (kg). k1: parallel spring k11 (N/m). k2: series spring k21 (N/m).
        damping: c1 (N s/m). speed: V (m/s).
    """

    @property
    def characteristic_coefficients(self) -> tuple[float, float, float, float]:
        """(1, k2/c, (k1+k2)/m, k1 k2/(m c)) (1/s, 1/s^2, 1/s^3)."""
        m, k1, k2, c = self.mass, self.k1, self.k2, self.damping
        return (1.0, k2 / c, (k1 + k2) / m, k1 * k2 / (m * c))

    @property
    def initial_slope(self) -> float:
        """d(-a)/dx at t = 0: (k1 + k2)/m (1/s^2); the deceleration starts at 0."""
        return (self.k1 + self.k2) / self.mass

    def equivalent(self) -> HybridModel2:
        """The dynamically equivalent hybrid model #2 (same mass and speed)."""
        k1, k2, c = hybrid1_to_hybrid2(self.k1, self.k2, self.damping)
        return HybridModel2(self.mass, k1, k2, c, self.speed)

    def response(self, t: ArrayLike) -> HybridResponse:
        """Kinematics and element energies at times t [n] (s) -> :class:`HybridResponse`."""
        tt = _times(t)
        x, v, a, _ = self._kinematics(tt)
        m, k1, k2, c = self.mass, self.k1, self.k2, self.damping
        s = self.characteristic_roots
        f2 = -m * a - k1 * x  # Maxwell-branch force; damper velocity F2 / c
        w_amps = self._amps * (-m * s**2 - k1) / c
        e_d = c * _modal_square_integral(s, w_amps, tt)
        return HybridResponse(*_frozen(tt, x, v, a, -m * a, 0.5 * k1 * x**2,
                                       0.5 * f2**2 / k2, e_d))


@dataclass(frozen=True)
class HybridModel2(_Hybrid):
    """Hybrid model #2: spring k2 at the barrier in series with [k1 parallel to c].

    Effective mass m; junction (massless) displacement y = compression of k2. Force
    balance k2 y = k1 (x - y) + c (x' - y'), m x'' = -k2 y give
    x''' + ((k1+k2)/c) x'' + (k2/m) x' + (k1 k2/(m c)) x = 0:
    t2 = (k1+k2)/c, u2 = k2/m, v2 = k1 k2/(m c). Initial conditions as model #1.
    Dynamically equivalent models (:meth:`equivalent`) share x, v, a and the total crush
    energy while bonded, not the element energies; the book's differences late in the
    rebound come from barrier contact, which the bonded linear model does not have.

    Attributes:
        mass: m (kg). k1: spring parallel to the damper, k12 (N/m). k2: barrier spring
        k22 (N/m). damping: c2 (N s/m). speed: V (m/s).
    """

    @property
    def characteristic_coefficients(self) -> tuple[float, float, float, float]:
        """(1, (k1+k2)/c, k2/m, k1 k2/(m c)) (1/s, 1/s^2, 1/s^3)."""
        m, k1, k2, c = self.mass, self.k1, self.k2, self.damping
        return (1.0, (k1 + k2) / c, k2 / m, k1 * k2 / (m * c))

    @property
    def initial_slope(self) -> float:
        """d(-a)/dx at t = 0: k2/m (1/s^2); the deceleration starts at 0."""
        return self.k2 / self.mass

    def equivalent(self) -> HybridModel1:
        """The dynamically equivalent hybrid model #1 (same mass and speed)."""
        k1, k2, c = hybrid2_to_hybrid1(self.k1, self.k2, self.damping)
        return HybridModel1(self.mass, k1, k2, c, self.speed)

    def response(self, t: ArrayLike) -> HybridResponse:
        """Kinematics and element energies at times t [n] (s) -> :class:`HybridResponse`."""
        tt = _times(t)
        x, v, a, _ = self._kinematics(tt)
        m, k1, k2, c = self.mass, self.k1, self.k2, self.damping
        s = self.characteristic_roots
        y = -m * a / k2
        w_amps = self._amps * (s + m * s**3 / k2)  # damper velocity x' - y'
        e_d = c * _modal_square_integral(s, w_amps, tt)
        return HybridResponse(*_frozen(tt, x, v, a, -m * a, 0.5 * k1 * (x - y) ** 2,
                                       0.5 * k2 * y**2, e_d))


def hybrid1_to_hybrid2(k1: float, k2: float, c: float) -> tuple[float, float, float]:
    """Dynamic equivalency #1 -> #2: parameters of model #2 with the same cubic.

    Equating t, u, v of the two characteristic equations (same mass):
    k22 = k11 + k21, k12 = k11 k22 / k21, c2 = c1 (k22 / k21)^2.

    Args:
        k1, k2, c: k11, k21 (N/m), c1 (N s/m) of hybrid model #1.

    Returns:
        (k12, k22, c2) of hybrid model #2 (N/m, N/m, N s/m).
    """
    k1, k2, c = _positive("k1", k1), _positive("k2", k2), _positive("c", c)
    k22 = k1 + k2
    return k1 * k22 / k2, k22, c * (k22 / k2) ** 2


def hybrid2_to_hybrid1(k1: float, k2: float, c: float) -> tuple[float, float, float]:
    """Dynamic equivalency #2 -> #1 (inverse of :func:`hybrid1_to_hybrid2`):
    k21 = k22^2/(k12 + k22), k11 = k12 k22/(k12 + k22), c1 = c2 (k22/(k12 + k22))^2.

    Args:
        k1, k2, c: k12, k22 (N/m), c2 (N s/m) of hybrid model #2.

    Returns:
        (k11, k21, c1) of hybrid model #1 (N/m, N/m, N s/m).
    """
    k1, k2, c = _positive("k1", k1), _positive("k2", k2), _positive("c", c)
    total = k1 + k2
    return k1 * k2 / total, k2**2 / total, c * (k2 / total) ** 2


def series(*values: float) -> float:
    """Series combination 1 / sum(1 / v_i) of springs (N/m) or dampers (N s/m)."""
    if not values:
        raise ValueError("series: give at least one value")
    return 1.0 / sum(1.0 / _positive("value", v) for v in values)


def combine_hybrid_in_series(first: tuple[float, float, float],
                             second: tuple[float, float, float]
                             ) -> tuple[float, float, float]:
    """Effective hybrid structure of two hybrid structures in series (Huang Eq. 5.3):
    each element in series with its counterpart, K1 = k1a k1b/(k1a + k1b), and so on.

    Exact when the two structures are proportional (second = lambda * first); otherwise
    the book's approximation of the two-hybrid chain by one hybrid model.

    Args:
        first, second: (k1 (N/m), k2 (N/m), c (N s/m)) of each structure.

    Returns:
        (K1, K2, C) (N/m, N/m, N s/m).
    """
    if len(first) != 3 or len(second) != 3:
        raise ValueError("combine_hybrid_in_series: give (k1, k2, c) for each structure")
    (k1a, k2a, ca), (k1b, k2b, cb) = first, second
    return series(k1a, k1b), series(k2a, k2b), series(ca, cb)


# ---------------------------------------------------------------------------------
# two-mass-spring-damper model (Huang 5.3, 5.4)


@dataclass(frozen=True)
class TwoMassResponse:
    """Response of the two-mass model at times ``t``; all arrays [n].

    Attributes:
        t: times (s). x1, v1, a1: mass 1 (m, m/s, m/s^2). x2, v2, a2: mass 2.
    """

    t: FloatArray
    x1: FloatArray
    v1: FloatArray
    a1: FloatArray
    x2: FloatArray
    v2: FloatArray
    a2: FloatArray

    @property
    def mass1(self) -> Motion:
        """Kinematics of mass 1."""
        return Motion(self.t, self.x1, self.v1, self.a1)

    @property
    def mass2(self) -> Motion:
        """Kinematics of mass 2."""
        return Motion(self.t, self.x2, self.v2, self.a2)


@dataclass(frozen=True)
class TwoMassModel:
    """Two masses in a rigid barrier impact, both at ``speed`` at t = 0 (Huang Fig. 5.13).

    m1 bears on the barrier through k1 parallel c1; m2 on m1 through k2 parallel c2:
        m1 x1'' = -k1 x1 - c1 x1' + k2 (x2 - x1) + c2 (x2' - x1')
        m2 x2'' = -k2 (x2 - x1) - c2 (x2' - x1').
    x_i = sum_j C_ij e^{s_j t} with s_j the roots of the quartic
    m1 m2 s^4 + (m1 c2 + m2 c1 + m2 c2) s^3 + (m1 k2 + m2 k1 + m2 k2 + c1 c2) s^2
    + (c1 k2 + c2 k1) s + k1 k2 = 0, C_2j = R_j C_1j with the mode ratio
    R_j = (c2 s_j + k2) / (m2 s_j^2 + c2 s_j + k2), and C_1j from x_i(0) = 0,
    x_i'(0) = V.

    Attributes:
        m1, m2: masses (kg). k1, k2: stiffnesses (N/m). c1, c2: damping (N s/m, >= 0).
        speed: V (m/s).
    """

    m1: float
    m2: float
    k1: float
    c1: float
    k2: float
    c2: float
    speed: float

    def __post_init__(self) -> None:
        for name in ("m1", "m2", "k1", "k2"):
            _positive(name, getattr(self, name))
        _nonnegative("c1", self.c1)
        _nonnegative("c2", self.c2)
        _finite("speed", self.speed)

    @property
    def characteristic_coefficients(self) -> tuple[float, float, float, float, float]:
        """Quartic coefficients, highest power first (kg^2, kg^2/s, ..., kg^2/s^4)."""
        m1, m2, k1, c1, k2, c2 = self.m1, self.m2, self.k1, self.c1, self.k2, self.c2
        return (m1 * m2, m1 * c2 + m2 * c1 + m2 * c2, m1 * k2 + m2 * k1 + m2 * k2 + c1 * c2,
                c1 * k2 + c2 * k1, k1 * k2)

    @cached_property
    def characteristic_roots(self) -> ComplexArray:
        """Roots of the quartic [4] (1/s, complex)."""
        r = _roots(self.characteristic_coefficients)
        _check_distinct(r, "TwoMassModel")
        return r

    @cached_property
    def mode_ratios(self) -> ComplexArray:
        """R_j = x2/x1 amplitude ratio of each mode [4] (1, complex)."""
        s = self.characteristic_roots
        num2, den2 = self.c2 * s + self.k2, self.m2 * s**2 + self.c2 * s + self.k2
        num1 = self.m1 * s**2 + (self.c1 + self.c2) * s + self.k1 + self.k2
        use2 = np.abs(den2) >= np.abs(num2)
        return np.where(use2, num2 / np.where(use2, den2, 1.0),
                        num1 / np.where(use2, 1.0, num2))

    @cached_property
    def _amps(self) -> ComplexArray:
        s, r = self.characteristic_roots, self.mode_ratios
        mat = np.array([np.ones(4), r, s, r * s], dtype=complex)
        return np.linalg.solve(mat, np.array([0.0, 0.0, self.speed, self.speed], complex))

    @property
    def natural_frequencies(self) -> tuple[float, float]:
        """Undamped natural circular frequencies (omega_1 < omega_2) (rad/s).

        omega^2 = (b -+ sqrt(b^2 - 4 k1 k2/(m1 m2))) / 2 with b = (k1 + k2)/m1 + k2/m2,
        the eigenvalues of M^-1 K of the undamped system.
        """
        b = (self.k1 + self.k2) / self.m1 + self.k2 / self.m2
        d = math.sqrt(b * b - 4.0 * self.k1 * self.k2 / (self.m1 * self.m2))
        lo = 2.0 * self.k1 * self.k2 / (self.m1 * self.m2) / (b + d)  # stable form
        return math.sqrt(lo), math.sqrt(0.5 * (b + d))

    @property
    def decoupled_frequencies(self) -> tuple[float, float]:
        """Decoupled estimates used in suspension dynamics (rad/s): m2 on the series
        rate k1 k2/(k1 + k2), and m1 on k1 + k2 (good when m1 << m2)."""
        return (math.sqrt(self.k1 * self.k2 / ((self.k1 + self.k2) * self.m2)),
                math.sqrt((self.k1 + self.k2) / self.m1))

    def response(self, t: ArrayLike) -> TwoMassResponse:
        """x, v, a of both masses at times t [n] (s) -> :class:`TwoMassResponse`."""
        tt = _times(t)
        s, c, r = self.characteristic_roots, self._amps, self.mode_ratios
        e = np.exp(np.outer(tt, s))
        out = []
        for amps in (c, c * r):
            out += [np.real(e @ (amps * s**p)) for p in range(3)]
        return TwoMassResponse(*_frozen(tt, *out))

    def _signal(self, which: int, order: int) -> Callable[[FloatArray], FloatArray]:
        s = self.characteristic_roots
        amps = self._amps * (self.mode_ratios if which == 2 else 1.0) * s**order
        return lambda tau: _modal_eval(s, amps, np.asarray(tau, dtype=float))

    def peak_displacements(self) -> tuple[tuple[float, float], tuple[float, float]]:
        """Maximum displacement of each mass over t >= 0 and its time.

        Local maxima (velocity down-crossings) are scanned until the modal envelope
        sum_j |C_j| e^{Re(s_j) t} falls below the largest one found (ValueError if that
        takes more than 200 periods of the slowest mode).

        Returns:
            ((x1_max (m), t1 (s)), (x2_max (m), t2 (s))).
        """
        s = self.characteristic_roots
        if float(np.max(s.real)) >= 0.0:
            raise ValueError("peak_displacements: needs damping (a mode does not decay)")
        step = 2.0 * math.pi / float(np.max(np.abs(s))) / 32.0
        chunk = 2.0 * math.pi / float(np.min(np.abs(s)))
        out = []
        for which in (1, 2):
            xf, vf = self._signal(which, 0), self._signal(which, 1)
            amps = np.abs(self._amps * (self.mode_ratios if which == 2 else 1.0))
            best, t_best, t0 = -math.inf, 0.0, 0.0
            for _ in range(200):
                for tm in _downcrossings(vf, t0, t0 + chunk, step):
                    xm = float(xf(np.array([tm]))[0])
                    if xm > best:
                        best, t_best = xm, tm
                t0 += chunk
                if float(np.sum(amps * np.exp(s.real * t0))) < best:
                    break
            else:
                raise ValueError("peak_displacements: too weakly damped to bound the "
                                 "maximum within 200 periods")
            out.append((best, t_best))
        return out[0], out[1]


def _two_mass(m1: float, m2: float, speed: float, p: FloatArray) -> TwoMassModel:
    k1, c1, k2, c2 = np.exp(p)
    return TwoMassModel(m1, m2, float(k1), float(c1), float(k2), float(c2), speed)


def _two_mass_zeta(m1: float, m2: float, speed: float, q: FloatArray) -> TwoMassModel:
    """Model from q = log(k1, zeta1, k2, zeta2), zeta_i = c_i / (2 sqrt(k_i m_i))."""
    k1, z1, k2, z2 = np.exp(q)
    return TwoMassModel(m1, m2, float(k1), float(2 * z1 * math.sqrt(k1 * m1)), float(k2),
                        float(2 * z2 * math.sqrt(k2 * m2)), speed)


@dataclass(frozen=True)
class TargetFit:
    """Result of :func:`two_mass_from_targets`.

    Attributes:
        model: the fitted :class:`TwoMassModel`.
        peaks: its ((x1_max (m), t1 (s)), (x2_max (m), t2 (s))).
        residual: relative residuals [4] (x1, t1, x2, t2), model / target - 1.
        success: True when every residual is below ``tol``.
    """

    model: TwoMassModel
    peaks: tuple[tuple[float, float], tuple[float, float]]
    residual: FloatArray
    success: bool


def two_mass_from_targets(m1: float, m2: float, speed: float, crush1: float, time1: float,
                          crush2: float, time2: float,
                          guess: tuple[float, float, float, float] | None = None,
                          tol: float = 1e-6) -> TargetFit:
    """Pre-program inverse problem: (k1, c1, k2, c2) whose peak displacements and their
    times (:meth:`TwoMassModel.peak_displacements`) hit the targets.

    Four equations in four unknowns, solved by bounded least squares in
    log(k1, zeta1, k2, zeta2) (zeta_i = c_i / (2 sqrt(k_i m_i)) within 0.005..5) from
    the guess, then from a deterministic set of starts derived from a spring-mass
    estimate (series springs sharing one force: k1 X1 = k2 (X2 - X1),
    (m1 + m2) V^2 = k_eff X2^2). The best fit is returned whether or not it meets
    ``tol``: targets outside the model's reach give success = False and the
    least-squares compromise.

    Book check (Huang 5.3.3, 1 and 2 klb, 31 mph): Case B (10 in @ 50 ms, 20 in @ 60 ms)
    is met exactly (k1 7.561, c1 0.0881, k2 5.485, c2 0.1070 in klb/in, klb-s/in; the
    printed 8.91, 0.045, 7.67, 0.070 give 10.03 in @ 47.0 ms and 20.07 in @ 55.8 ms).
    Case A (10 in @ 50 ms, 24 in @ 60 ms) is out of reach: with x1 = 10 in @ 50 ms and x2
    peaking at 60 ms, x2 reaches at most about 22.06 in.

    Args:
        m1, m2: masses (kg). speed: V (m/s). crush1, time1: target x1 max (m) and its
        time (s). crush2, time2: target x2 max (m) and its time (s).
        guess: optional (k1 (N/m), c1 (N s/m), k2 (N/m), c2 (N s/m)) start.
        tol: largest relative residual counted as success.

    Returns:
        A :class:`TargetFit`.
    """
    targets = np.array([_positive("crush1", crush1), _positive("time1", time1),
                        _positive("crush2", crush2), _positive("time2", time2)])
    _positive("m1", m1)
    _positive("m2", m2)
    _positive("speed", speed)

    def residual(q: FloatArray) -> FloatArray:
        try:
            (x1, t1), (x2, t2) = _two_mass_zeta(m1, m2, speed, q).peak_displacements()
        except ValueError:
            return np.full(4, 10.0)
        return np.array([x1, t1, x2, t2]) / targets - 1.0

    big = max(crush2, crush1 * 1.05)
    k_eff = (m1 + m2) * speed**2 / big**2
    k1e = k_eff * big / crush1
    k2e = k1e * crush1 / (big - crush1)
    lo = np.log([1e-3 * k1e, 0.005, 1e-3 * k2e, 0.005])
    hi = np.log([1e3 * k1e, 5.0, 1e3 * k2e, 5.0])
    starts = []
    if guess is not None:
        k1, c1, k2, c2 = (_positive(n, g) for n, g in zip(("k1", "c1", "k2", "c2"), guess))
        zs = (c1 / (2 * math.sqrt(k1 * m1)), c2 / (2 * math.sqrt(k2 * m2)))
        starts.append(np.clip(np.log([k1, zs[0], k2, zs[1]]), lo, hi))
    for kf in (1.0, 0.6, 1.6):
        for z in (0.15, 0.4):
            starts.append(np.log([kf * k1e, z, kf * k2e, z]))
    best = None
    for q0 in starts:
        sol = least_squares(residual, q0, bounds=(lo, hi), method="trf", x_scale=1.0,
                            diff_step=1e-7, xtol=1e-15, ftol=1e-15, gtol=1e-15,
                            max_nfev=200)
        if best is None or sol.cost < best.cost:
            best = sol
        if np.max(np.abs(sol.fun)) < tol:
            break
    model = _two_mass_zeta(m1, m2, speed, best.x)
    res = residual(best.x)
    res.setflags(write=False)
    return TargetFit(model, model.peak_displacements(), res,
                     bool(np.max(np.abs(res)) < tol))


@dataclass(frozen=True)
class TwoMassFit:
    """Result of :func:`fit_two_mass`.

    Attributes:
        model: the fitted :class:`TwoMassModel`.
        rms: root-mean-square residual of both measured signals, relative to their
            largest magnitude (1).
        success: the optimizer's convergence flag.
    """

    model: TwoMassModel
    rms: float
    success: bool


def fit_two_mass(t: ArrayLike, measured1: ArrayLike, measured2: ArrayLike, m1: float,
                 m2: float, speed: float, guess: tuple[float, float, float, float],
                 quantity: str = "a") -> TwoMassFit:
    """Post-crash inverse problem: (k1, c1, k2, c2) from two measured responses.

    Least squares (scipy.optimize.least_squares, log-parameters) of the modal model
    against the two signals, each scaled by its largest magnitude.

    Args:
        t: sample times [n] (s).
        measured1, measured2: measured signals of mass 1 and mass 2 [n]; accelerations
            (m/s^2), velocities (m/s) or displacements (m) as ``quantity`` says.
        m1, m2: masses (kg). speed: impact speed V (m/s).
        guess: (k1 (N/m), c1 (N s/m), k2 (N/m), c2 (N s/m)) to start from.
        quantity: ``"a"``, ``"v"`` or ``"x"``.

    Returns:
        A :class:`TwoMassFit`.
    """
    tt = _times(t)
    y1, y2 = np.asarray(measured1, float), np.asarray(measured2, float)
    if y1.shape != tt.shape or y2.shape != tt.shape:
        raise ValueError("fit_two_mass: measured signals must have the shape of t")
    if quantity not in ("a", "v", "x"):
        raise ValueError(f"quantity = {quantity!r}: expected 'a', 'v' or 'x'")
    s1, s2 = float(np.max(np.abs(y1))) or 1.0, float(np.max(np.abs(y2))) or 1.0
    p0 = np.log([_positive(n, g) for n, g in zip(("k1", "c1", "k2", "c2"), guess)])

    def residual(p: FloatArray) -> FloatArray:
        r = _two_mass(m1, m2, speed, p).response(tt)
        g1, g2 = getattr(r, quantity + "1"), getattr(r, quantity + "2")
        return np.concatenate([(g1 - y1) / s1, (g2 - y2) / s2])

    sol = least_squares(residual, p0, method="lm", xtol=1e-15, ftol=1e-15, gtol=1e-15)
    rms = float(np.sqrt(np.mean(sol.fun**2)))
    return TwoMassFit(_two_mass(m1, m2, speed, sol.x), rms, bool(sol.success))


# ---------------------------------------------------------------------------------
# vehicle-to-vehicle impact (Huang 4.4.4, 4.7)


def effective_mass(m1: float, m2: float) -> float:
    """Effective mass m1 m2 / (m1 + m2) of a two-vehicle impact (kg)."""
    m1, m2 = _positive("m1", m1), _positive("m2", m2)
    return m1 * m2 / (m1 + m2)


def mass_reduction_factors(m1: float, m2: float) -> tuple[float, float]:
    """(m2/(m1+m2), m1/(m1+m2)): each vehicle's deceleration and delta-V as a fraction of
    the relative (effective-system) deceleration and delta-V (1)."""
    m1, m2 = _positive("m1", m1), _positive("m2", m2)
    return m2 / (m1 + m2), m1 / (m1 + m2)


def restitution(separation_speed: float, closing_speed: float) -> float:
    """Coefficient of restitution e = separation speed / closing speed (1)."""
    return _nonnegative("separation_speed", separation_speed) / _positive(
        "closing_speed", closing_speed)


@dataclass(frozen=True)
class VehicleToVehicle:
    """Central impact of vehicle 1 (at ``closing_speed``) into vehicle 2 (at rest),
    reduced to an effective mass m_e = m1 m2/(m1+m2) hitting a barrier at V12.

    Attributes:
        m1, m2: masses (kg). closing_speed: V12 (m/s). restitution: e (1, 0..1).
    """

    m1: float
    m2: float
    closing_speed: float
    restitution: float = 0.0

    def __post_init__(self) -> None:
        _positive("m1", self.m1)
        _positive("m2", self.m2)
        _positive("closing_speed", self.closing_speed)
        e = _nonnegative("restitution", self.restitution)
        if e > 1.0:
            raise ValueError(f"restitution = {e!r}: must be within 0..1")

    @property
    def effective_mass(self) -> float:
        """m1 m2 / (m1 + m2) (kg)."""
        return effective_mass(self.m1, self.m2)

    @property
    def mass_reduction_factors(self) -> tuple[float, float]:
        """(m2/(m1+m2), m1/(m1+m2)) (1)."""
        return mass_reduction_factors(self.m1, self.m2)

    @property
    def relative_delta_v(self) -> float:
        """Change of the closing velocity (1 + e) V12 (m/s)."""
        return (1.0 + self.restitution) * self.closing_speed

    @property
    def delta_v(self) -> tuple[float, float]:
        """Speed changes of vehicles 1 and 2, (1 + e) V12 times their factors (m/s)."""
        f1, f2 = self.mass_reduction_factors
        return f1 * self.relative_delta_v, f2 * self.relative_delta_v

    @property
    def common_velocity(self) -> float:
        """Velocity of both vehicles at maximum engagement, m1 V12/(m1+m2) (m/s)."""
        return self.m1 * self.closing_speed / (self.m1 + self.m2)

    @property
    def final_velocities(self) -> tuple[float, float]:
        """Velocities after separation (m/s), positive in vehicle 1's direction."""
        d1, d2 = self.delta_v
        return self.closing_speed - d1, d2

    @property
    def kinetic_energy(self) -> float:
        """Energy available for crush, 1/2 m_e V12^2 (J)."""
        return 0.5 * self.effective_mass * self.closing_speed**2

    @property
    def dissipated_energy(self) -> float:
        """(1 - e^2) 1/2 m_e V12^2 (J)."""
        return (1.0 - self.restitution**2) * self.kinetic_energy

    def decelerations(self, relative: ArrayLike) -> tuple[FloatArray, FloatArray]:
        """Individual decelerations from the relative one [n] (m/s^2): each times its
        mass reduction factor."""
        rel = np.asarray(relative, float)
        f1, f2 = self.mass_reduction_factors
        return f1 * rel, f2 * rel


# ---------------------------------------------------------------------------------
# occupant spring-mass model with restraint slack (Huang 4.6)


@dataclass(frozen=True)
class OccupantResponse:
    """Occupant response at times ``t``; all arrays [n].

    Attributes:
        t: times (s).
        sled_deceleration: excitation D(t) (m/s^2).
        relative_displacement: occupant forward travel relative to the sled (m).
        relative_velocity: its rate (m/s).
        relative_acceleration: its second derivative, D - occupant deceleration (m/s^2).
        occupant_deceleration: restraint force / occupant mass, omega^2 (d - slack)
            once in contact, else 0 (m/s^2).
    """

    t: FloatArray
    sled_deceleration: FloatArray
    relative_displacement: FloatArray
    relative_velocity: FloatArray
    relative_acceleration: FloatArray
    occupant_deceleration: FloatArray


@dataclass(frozen=True)
class OccupantPeak:
    """Maximum occupant deceleration of the first restraint loading.

    Attributes:
        deceleration: a_o max (m/s^2). time: its time t_g (s).
        daf: dynamic amplification factor a_o max / E (1).
    """

    deceleration: float
    time: float
    daf: float


class _Occupant(abc.ABC):
    """Piecewise machinery shared by the occupant models (free flight, coupling,
    pulse end). Subclasses are frozen dataclasses with ``restraint_omega`` (rad/s),
    ``slack`` (m) and ``duration`` (s) fields and the pulse-specific methods."""

    restraint_omega: float
    slack: float
    duration: float

    def _validate(self) -> None:
        _positive("restraint_omega", self.restraint_omega)
        _nonnegative("slack", self.slack)
        d = float(self.duration)
        if math.isnan(d) or d <= 0.0:
            raise ValueError(f"duration = {self.duration!r}: must be > 0 (s) or inf")

    # pulse specifics, valid for 0 <= t <= duration
    @property
    @abc.abstractmethod
    def reference(self) -> float:
        """The excitation's reference magnitude (m/s^2) that the DAF divides by."""

    @abc.abstractmethod
    def _pulse(self, t: FloatArray) -> FloatArray:
        """The excitation a(t) (m/s^2) inside the pulse."""

    @abc.abstractmethod
    def _free(self, t: FloatArray) -> tuple[FloatArray, FloatArray]:
        """Relative displacement and velocity in free flight (m, m/s)."""

    @abc.abstractmethod
    def _forced(self, t0: float, u0: float, v0: float, t: FloatArray
                ) -> tuple[FloatArray, FloatArray]:
        """Relative motion coupled to the restraint from state (u0, v0) at t0."""

    @abc.abstractmethod
    def _contact_in_pulse(self) -> float | None:
        """Time (s) the slack is taken up inside the pulse, None if it is not."""

    def _periods(self) -> list[float]:
        return [2.0 * math.pi / self.restraint_omega]

    def _free_at(self, tau: float) -> tuple[float, float]:
        d, v = self._free(np.array([tau]))
        return float(d[0]), float(v[0])

    @cached_property
    def contact_time(self) -> float:
        """Restraint contact time t*: the relative travel reaches the slack (s)."""
        if self.slack == 0.0:
            return 0.0
        tc = self._contact_in_pulse()
        if tc is not None:
            return tc
        if not math.isfinite(self.duration):
            raise ValueError("the occupant never takes up the slack")
        d_end, v_end = self._free_at(self.duration)
        if v_end <= 0.0:
            raise ValueError("the occupant never takes up the slack")
        return self.duration + (self.slack - d_end) / v_end

    @cached_property
    def contact_velocity(self) -> float:
        """Occupant velocity relative to the sled at contact, v* (m/s)."""
        return self._free_at(min(self.contact_time, self.duration))[1]

    def _coupled(self, t: FloatArray) -> tuple[FloatArray, FloatArray]:
        """u = d - slack and u' at times t >= t* (linear restraint spring)."""
        tc, vc, w = self.contact_time, self.contact_velocity, self.restraint_omega
        if tc > self.duration:
            tau = t - tc
            return vc / w * np.sin(w * tau), vc * np.cos(w * tau)
        inp = t <= self.duration
        u, du = np.empty_like(t), np.empty_like(t)
        u[inp], du[inp] = self._forced(tc, 0.0, vc, t[inp])
        if not np.all(inp):
            u_end, v_end = (float(q[0]) for q in self._forced(tc, 0.0, vc,
                                                               np.array([self.duration])))
            tau = t[~inp] - self.duration
            u[~inp] = u_end * np.cos(w * tau) + v_end / w * np.sin(w * tau)
            du[~inp] = -u_end * w * np.sin(w * tau) + v_end * np.cos(w * tau)
        return u, du

    def response(self, t: ArrayLike) -> OccupantResponse:
        """Sled, relative and occupant kinematics at times t [n] (s) ->
        :class:`OccupantResponse` (m, m/s, m/s^2)."""
        tt = _times(t)
        inp = tt <= self.duration
        pulse = np.zeros_like(tt)
        pulse[inp] = self._pulse(tt[inp])
        d, dv = np.empty_like(tt), np.empty_like(tt)
        free = tt < self.contact_time
        f_in, f_out = free & inp, free & ~inp
        if np.any(f_in):
            d[f_in], dv[f_in] = self._free(tt[f_in])
        if np.any(f_out):
            d_end, v_end = self._free_at(self.duration)
            d[f_out], dv[f_out] = d_end + v_end * (tt[f_out] - self.duration), v_end
        occ = np.zeros_like(tt)
        if not np.all(free):
            u, du = self._coupled(tt[~free])
            d[~free], dv[~free] = u + self.slack, du
            occ[~free] = self.restraint_omega**2 * u
        return OccupantResponse(*_frozen(tt, pulse, d, dv, pulse - occ, occ))

    def _peak_at(self, tm: float) -> OccupantPeak:
        a = float(self.restraint_omega**2 * self._coupled(np.array([tm]))[0][0])
        return OccupantPeak(a, tm, a / self.reference)

    def _first_peak_search(self) -> OccupantPeak:
        tc = self.contact_time
        step = min(self._periods()) / 256.0
        tm = _first_downcrossing(lambda tau: self._coupled(tau)[1], tc, step,
                                 tc + 200.0 * max(self._periods()))
        if tm is None:
            raise ValueError("the occupant deceleration has no maximum after contact")
        return self._peak_at(tm)

    def first_peak(self) -> OccupantPeak:
        """First maximum of the occupant deceleration after restraint contact: the
        book's a_o max, its time t_g and DAF = a_o max / E (found as the first
        down-crossing of the relative velocity, refined by Brent's method)."""
        return self._first_peak_search()

    def peak(self, t_end: float) -> OccupantPeak:
        """Largest occupant deceleration over [0, t_end] (s): the largest of the local
        maxima within contact and the value at t_end."""
        t_end = _positive("t_end", t_end)
        tc = self.contact_time
        if t_end <= tc:
            return OccupantPeak(0.0, t_end, 0.0)
        cands = _downcrossings(lambda tau: self._coupled(tau)[1], tc, t_end,
                               min(self._periods()) / 256.0)
        peaks = [self._peak_at(tm) for tm in cands] + [self._peak_at(t_end)]
        return max(peaks, key=lambda p: p.deceleration)


@dataclass(frozen=True)
class OccupantTESW(_Occupant):
    """Occupant spring-mass model with slack under a TESW sled pulse D = E + j t.

    Free flight d'' = D until d = slack at t* (d = E t^2/2 + j t^3/6), then
    u = d - slack obeys u'' + omega^2 u = E + j t (undetermined coefficients):
    a_o = omega^2 u = E + j t - (E + j t*) cos(omega tau) + (omega v* - j/omega)
    sin(omega tau), tau = t - t*, v* = E t* + j t*^2/2. Slack 0: the first maximum is
    a_o = 2E + j t_g, t_g = 2 atan2(E omega, -j)/omega (Huang Eq. 4.42); j = 0:
    a_o = E (1 + sqrt(1 + 2 omega^2 slack / E)). The pulse is 0 after ``duration``.

    Attributes:
        initial: E, first TESW point (m/s^2, >= 0). jerk: slope j (m/s^3).
        restraint_omega: restraint natural circular frequency omega = 2 pi f_e (rad/s).
        slack: restraint slack (m). duration: pulse duration (s; inf: unbounded).
    """

    initial: float
    jerk: float
    restraint_omega: float
    slack: float = 0.0
    duration: float = math.inf

    def __post_init__(self) -> None:
        self._validate()
        _nonnegative("initial", self.initial)
        _finite("jerk", self.jerk)
        if self.initial == 0.0 and self.jerk <= 0.0:
            raise ValueError("TESW: needs initial > 0, or initial = 0 with jerk > 0")

    @property
    def reference(self) -> float:
        """E, the level the DAF refers to (m/s^2)."""
        return self.initial

    def _pulse(self, t: FloatArray) -> FloatArray:
        return self.initial + self.jerk * t

    def _free(self, t: FloatArray) -> tuple[FloatArray, FloatArray]:
        e, j = self.initial, self.jerk
        return e * t**2 / 2.0 + j * t**3 / 6.0, e * t + j * t**2 / 2.0

    def _forced(self, t0: float, u0: float, v0: float, t: FloatArray
                ) -> tuple[FloatArray, FloatArray]:
        e, j, w = self.initial, self.jerk, self.restraint_omega
        tau = t - t0
        a = u0 - (e + j * t0) / w**2
        b = (v0 - j / w**2) / w
        c, s = np.cos(w * tau), np.sin(w * tau)
        return (e + j * t) / w**2 + a * c + b * s, j / w**2 - a * w * s + b * w * c

    def _contact_in_pulse(self) -> float | None:
        e, j, d = self.initial, self.jerk, self.slack
        if j >= 0.0:  # d(hi) >= slack, with a margin for rounding
            hi = 1.01 * (math.sqrt(2.0 * d / e) if e > 0 else (6.0 * d / j) ** (1.0 / 3.0))
        else:
            hi = -2.0 * e / j  # the relative velocity is back to zero here
        hi = min(hi, self.duration)

        def gap(tau: float) -> float:
            return self._free_at(tau)[0] - d

        if gap(hi) < 0.0:
            return None
        return float(brentq(gap, 0.0, hi, xtol=1e-15, rtol=4 * np.finfo(float).eps))

    def first_peak(self) -> OccupantPeak:
        """First maximum of the occupant deceleration after contact; in closed form
        when it falls within the pulse: with P = omega (E + j t*), Q = omega^2 v* - j,
        R = hypot(P, Q), phi = atan2(Q, P): omega tau_g = (pi + asin(j/R) - phi) mod 2 pi.
        """
        tc, vc, w = self.contact_time, self.contact_velocity, self.restraint_omega
        e, j = self.initial, self.jerk
        if tc <= self.duration:
            p, q = w * (e + j * tc), w**2 * vc - j
            r = math.hypot(p, q)
            if r > abs(j):
                tau = ((math.pi + math.asin(j / r) - math.atan2(q, p)) % (2 * math.pi)) / w
                if tc + tau <= self.duration:
                    return self._peak_at(tc + tau)
        return self._first_peak_search()


@dataclass(frozen=True)
class OccupantSine(_Occupant):
    """Occupant spring-mass model with slack under a sine sled pulse D = E sin(Omega t).

    Free flight: d = (E/Omega)(t - sin(Omega t)/Omega), d' = (E/Omega)(1 - cos(Omega t))
    until d = slack at t*. Then u = d - slack obeys u'' + omega^2 u = E sin(Omega t),
    solved from (t*, 0, v*) by the Duhamel integral in closed form (valid at resonance).
    For Omega != omega, u = u_c + u_p with u_p = E sin(Omega t)/(omega^2 - Omega^2) and
    a_o = omega^2 u is the sum of complementary omega^2 u_c, particular -u_p'' and
    excitation E sin(Omega t) parts (:meth:`daf_parts`). The pulse is 0 after
    ``duration`` (pi/Omega for a half-sine, :meth:`half_sine`; inf: the continued sine
    of Huang Eq. 4.43).

    Book check (body-mount cable: 100 g, 40 Hz, slack 1 in): t* = 9.345 ms (printed
    9.3); the cable frequency is not printed, f_e = 10 Hz reproduces DAF 0.251 and
    25.1 g (max at 21.04 ms; the printed 21.5 ms lies on the flat top, where the three
    parts are the printed 0.199, 0.822, -0.771).

    Attributes:
        amplitude: E (m/s^2). excitation_omega: Omega = 2 pi f (rad/s).
        restraint_omega: omega = 2 pi f_e (rad/s). slack: (m). duration: (s).
    """

    amplitude: float
    excitation_omega: float
    restraint_omega: float
    slack: float = 0.0
    duration: float = math.inf

    def __post_init__(self) -> None:
        self._validate()
        _positive("amplitude", self.amplitude)
        _positive("excitation_omega", self.excitation_omega)

    @classmethod
    def half_sine(cls, amplitude: float, pulse_duration: float, restraint_omega: float,
                  slack: float = 0.0) -> OccupantSine:
        """Half-sine pulse of peak ``amplitude`` (m/s^2) lasting ``pulse_duration`` (s):
        Omega = pi / pulse_duration, zero afterwards."""
        width = _positive("pulse_duration", pulse_duration)
        return cls(amplitude, math.pi / width, restraint_omega, slack, width)

    @property
    def reference(self) -> float:
        """E, the sine amplitude the DAF refers to (m/s^2)."""
        return self.amplitude

    @property
    def frequency_ratio(self) -> float:
        """r = Omega / omega (1)."""
        return self.excitation_omega / self.restraint_omega

    def _periods(self) -> list[float]:
        return [2.0 * math.pi / self.restraint_omega, 2.0 * math.pi / self.excitation_omega]

    def _pulse(self, t: FloatArray) -> FloatArray:
        return self.amplitude * np.sin(self.excitation_omega * t)

    def _free(self, t: FloatArray) -> tuple[FloatArray, FloatArray]:
        e, om = self.amplitude, self.excitation_omega
        x = om * t
        small = x < 0.1
        xs = np.where(small, x, 0.0)
        x_minus_sin = np.where(
            small, xs**3 / 6 - xs**5 / 120 + xs**7 / 5040 - xs**9 / 362880, x - np.sin(x))
        return e / om**2 * x_minus_sin, 2.0 * e / om * np.sin(x / 2) ** 2

    def _forced(self, t0: float, u0: float, v0: float, t: FloatArray
                ) -> tuple[FloatArray, FloatArray]:
        e, om, w = self.amplitude, self.excitation_omega, self.restraint_omega
        tau = t - t0
        hp, hm = (w + om) * tau / 2, (w - om) * tau / 2
        sp, sm = np.sinc(hp / np.pi), np.sinc(hm / np.pi)
        js = tau / 2 * (np.cos(hm - om * t0) * sp - np.cos(hp + om * t0) * sm)
        jc = tau / 2 * (np.sin(hp + om * t0) * sm - np.sin(hm - om * t0) * sp)
        c, s = np.cos(w * tau), np.sin(w * tau)
        return u0 * c + v0 / w * s + e / w * js, -u0 * w * s + v0 * c + e * jc

    def _contact_in_pulse(self) -> float | None:
        e, om, d = self.amplitude, self.excitation_omega, self.slack
        hi = min(1.01 * (d * om / e + 1.0 / om), self.duration)  # d(hi) >= slack

        def gap(tau: float) -> float:
            return self._free_at(tau)[0] - d

        if gap(hi) < 0.0:
            return None
        return float(brentq(gap, 0.0, hi, xtol=1e-15, rtol=4 * np.finfo(float).eps))

    def daf_parts(self, t: ArrayLike) -> tuple[FloatArray, FloatArray, FloatArray]:
        """Complementary, particular and excitation parts of DAF(t) = a_o(t)/E at times
        t [n] (s) within contact and the pulse (Omega != omega):
        omega^2 u_c / E, r^2 sin(Omega t)/(1 - r^2) and sin(Omega t); they sum to
        a_o / E. Returns three arrays [n] (1)."""
        tt = _times(t)
        if np.any(tt < self.contact_time) or np.any(tt > self.duration):
            raise ValueError("daf_parts: times must lie within contact and the pulse")
        r = self.frequency_ratio
        if abs(1.0 - r) < 1e-9:
            raise ValueError("daf_parts: undefined at resonance (Omega = omega)")
        w, e = self.restraint_omega, self.amplitude
        u = self._coupled(tt)[0]
        sn = np.sin(self.excitation_omega * tt)
        u_p = e * sn / (w**2 * (1.0 - r**2))
        comp, part, exc = _frozen(w**2 * (u - u_p) / e, r**2 * sn / (1.0 - r**2), sn)
        return comp, part, exc


def tesw_peak_zero_slack(initial: float, jerk: float, restraint_omega: float
                         ) -> tuple[float, float]:
    """First maximum of the occupant deceleration under a TESW with zero slack.

    a_o = E + j t - E cos(omega t) - (j/omega) sin(omega t); da_o/dt = 0 at
    tan(omega t/2) = -E omega/j, where a_o = 2E + j t_g (Huang Eq. 4.42).

    Args:
        initial: E (m/s^2, > 0). jerk: j (m/s^3). restraint_omega: omega (rad/s).

    Returns:
        (a_o max (m/s^2), t_g (s)).
    """
    e, j = _positive("initial", initial), _finite("jerk", jerk)
    w = _positive("restraint_omega", restraint_omega)
    tg = 2.0 * math.atan2(e * w, -j) / w
    return 2.0 * e + j * tg, tg


def sine_daf_zero_slack(ratio: ArrayLike) -> FloatArray:
    """DAF of a sine-excited spring-mass without slack vs frequency ratio r = f / f_e.

    u = E/(omega^2 - Omega^2) (sin(Omega t) - r sin(omega t)); the first maximum of
    a_o = omega^2 u is at t_g = 2 pi/(Omega + omega) = 1/(f + f_e), where
    DAF = sin(2 pi r/(1 + r))/(1 - r) = pi/(1 + r) sinc((1 - r)/(1 + r)) (pi/2 at r = 1).
    DAF > 1 for 0.1805 < r < 1.762, largest 1.768 at r = 0.617 (Huang: 0.18, 1.8, ~1.75
    near 0.6). This is the first maximum, the book's definition; for r below ~0.3 a
    later maximum within the half-sine is larger (r = 0.1: 0.60 first, 1.10 overall,
    :meth:`OccupantSine.peak`), so the "static" DAF < 1 at small r is a property of the
    first peak only.

    Args:
        ratio: r [n] (1, >= 0).

    Returns:
        DAF [n] (1).
    """
    r = np.asarray(ratio, dtype=float)
    if np.any(~np.isfinite(r)) or np.any(r < 0):
        raise ValueError("ratio: must be finite and >= 0")
    return np.pi / (1.0 + r) * np.sinc((1.0 - r) / (1.0 + r))


def sine_peak_time_zero_slack(excitation_omega: float, restraint_omega: float) -> float:
    """t_g = 2 pi / (Omega + omega) = 1 / (f + f_e) (s): first maximum without slack."""
    return 2.0 * math.pi / (_positive("excitation_omega", excitation_omega)
                            + _positive("restraint_omega", restraint_omega))


def halfsine_displacement(amplitude: float, duration: float) -> float:
    """Relative displacement at the end of a half-sine pulse from rest, A T^2 / pi (m)
    (Huang 2.4.15: 122.9 A T^2 in with A in g, T in s).

    Args:
        amplitude: A (m/s^2). duration: T (s).
    """
    return _positive("amplitude", amplitude) * _positive("duration", duration) ** 2 / math.pi
