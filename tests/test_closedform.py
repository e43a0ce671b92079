"""Closed forms of mjcrash.closedform against independent integration, and the book.

Every closed or modal form is checked against scipy's solve_ivp (DOP853, rtol 1e-10,
atol 1e-14) over seeded random parameters: magnitudes to rtol 1e-7 of the signal's
largest value, times of maxima to 1e-9 s (events on the integrated solution) or to the
output grid. The numbers printed in Huang's case studies (ch. 4-5) are checked
separately, to the precision they are printed with. Printed numbers that the printed
parameters do not reproduce are pinned to what the model gives, and the docstring of
the test says why (they are inconsistent in the book, not tuned here).

Book units: weights w klb -> mass w * KLB (the package's convention, g = 9.80665 m/s^2;
the book's g = 386.4 in/s^2 differs by 0.08 % and changes no printed digit used here),
klb/in and klb-s/in -> KIP / INCH, mph -> MPH, g -> G0.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

from mjcrash.closedform import (
    HybridModel1, HybridModel2, Kelvin, Maxwell, Motion, OccupantSine, OccupantTESW,
    SpringMassBarrier, TwoMassModel, VehicleToVehicle, combine_hybrid_in_series,
    effective_mass, fit_two_mass, halfsine_displacement, hybrid1_to_hybrid2,
    hybrid2_to_hybrid1, mass_reduction_factors, restitution, series, sine_daf_zero_slack,
    sine_peak_time_zero_slack, stiffness_from_crush, stiffness_from_peak_deceleration,
    superpose, tesw_peak_zero_slack, two_mass_from_targets,
)
from mjcrash.units import G0, INCH, KIP, KLB, MPH, MS

KPI = KIP / INCH  # N/m per klb/in, and N s/m per klb-s/in
FT_KLB = KIP * 0.3048  # J per ft-klb
RTOL = 1e-7
SEEDS = range(4)


def integrate(f: Callable, y0: list[float], t: np.ndarray, **kw: Any) -> Any:
    sol = solve_ivp(f, (0.0, float(t[-1])), y0, t_eval=t, method=kw.pop("method", "DOP853"),
                    rtol=1e-10, atol=1e-14, **kw)
    assert sol.success, sol.message
    return sol


def assert_close(got: np.ndarray, want: np.ndarray, what: str, rtol: float = RTOL) -> None:
    got, want = np.asarray(got, float), np.asarray(want, float)
    scale = float(np.max(np.abs(want)))
    err = float(np.max(np.abs(got - want)))
    assert err <= rtol * scale, f"{what}: max error {err:.3e} > {rtol:g} x {scale:.4g}"


def draw(rng: np.random.Generator, lo: float, hi: float) -> float:
    """Log-uniform draw in [lo, hi]."""
    return float(np.exp(rng.uniform(math.log(lo), math.log(hi))))


# ---------------------------------------------------------------------------------
# spring-mass barrier impact


@pytest.mark.parametrize("seed", SEEDS)
def test_spring_mass_against_integration(seed: int) -> None:
    rng = np.random.default_rng(seed)
    m, k, v0 = draw(rng, 500, 3000), draw(rng, 2e5, 3e6), draw(rng, 3, 25)
    model = SpringMassBarrier(m, k, v0)
    t = np.linspace(0.0, 1.5 * model.separation_time, 1201)
    sol = integrate(lambda _, y: [y[1], -k / m * y[0]], [0.0, v0], t)
    r = model.response(t)
    assert_close(r.x, sol.y[0], "x")
    assert_close(r.v, sol.y[1], "v")
    assert_close(r.a, -k / m * sol.y[0], "a")
    dt = t[1] - t[0]
    decel = k / m * sol.y[0]
    i, j = int(np.argmax(sol.y[0])), int(np.argmax(decel))
    assert sol.y[0][i] == pytest.approx(model.dynamic_crush, rel=(model.omega * dt) ** 2)
    assert decel[j] == pytest.approx(model.peak_deceleration, rel=(model.omega * dt) ** 2)
    assert abs(t[i] - model.time_of_dynamic_crush) <= dt, "T_m = pi / (2 omega)"
    assert abs(t[j] - model.time_of_dynamic_crush) <= dt, "peak deceleration at T_m"
    assert model.response([model.separation_time]).v[0] == pytest.approx(-v0, rel=1e-12)
    assert model.dynamic_crush == pytest.approx(v0 * math.sqrt(m / k), rel=1e-14)
    assert model.peak_deceleration == pytest.approx(v0 * math.sqrt(k / m), rel=1e-14)


@pytest.mark.parametrize("seed", SEEDS)
def test_spring_mass_stiffness_from_test_data(seed: int) -> None:
    rng = np.random.default_rng(seed)
    m, k, v0 = draw(rng, 500, 3000), draw(rng, 2e5, 3e6), draw(rng, 3, 25)
    model = SpringMassBarrier(m, k, v0)
    assert stiffness_from_crush(m, v0, model.dynamic_crush) == pytest.approx(k, rel=1e-13)
    assert stiffness_from_peak_deceleration(m, v0, model.peak_deceleration) == \
        pytest.approx(k, rel=1e-13)


@pytest.mark.parametrize("seed", SEEDS)
def test_superposition_of_linear_responses(seed: int) -> None:
    """Linear models with unstressed initial state: the response is proportional to the
    impact speed, and responses at V1 and V2 sum to the response at V1 + V2."""
    rng = np.random.default_rng(seed)
    m, k1, k2, c = draw(rng, 500, 3000), draw(rng, 2e5, 3e6), draw(rng, 2e5, 3e6), \
        draw(rng, 5e3, 8e4)
    v1, v2 = draw(rng, 2, 10), draw(rng, 2, 10)
    t = np.linspace(0.0, 0.15, 301)
    makers = [lambda v: SpringMassBarrier(m, k1, v).response(t),
              lambda v: Kelvin(m, k1, c, v).response(t),
              lambda v: Maxwell(m, k1, c, v).response(t),
              lambda v: HybridModel1(m, k1, k2, c, v).response(t).motion,
              lambda v: HybridModel2(m, k1, k2, c, v).response(t).motion,
              lambda v: TwoMassModel(m, 2 * m, k1, c, k2, c, v).response(t).mass2]
    for make in makers:
        a, b, ab = make(v1), make(v2), make(v1 + v2)
        s = superpose(a, b)
        for q in ("x", "v", "a"):
            assert_close(getattr(s, q), getattr(ab, q), f"superposed {q}", rtol=1e-12)
            assert_close(getattr(a, q) * (v2 / v1), getattr(b, q), f"scaled {q}", rtol=1e-12)
    with pytest.raises(ValueError):
        superpose(Motion.of([0.0], [0.0], [0.0], [0.0]), Motion.of([1.0], [0.0], [0.0], [0.0]))


def test_book_spring_mass_case_studies() -> None:
    """Huang 4.5, case studies 2 and 3 (Table 4.3).

    Case 2 (truck, 14 mph, 19 g, 5.8 klb): k = 13.31 klb/in, C = 8.28 in ("compares
    fairly well" with the 8.4 in of the test film), T_m = 52.8 ms.

    Case 3 (4.2 klb sedan, C = 6.9 in at 8 mph and 12.2 in at 14 mph), k = m V^2 / C^2:
    8 mph: k 4.53 klb/in, omega 20.41 rad/s (3.25 Hz), A 7.44 g, T_m 77.0 ms;
    14 mph: k 4.44 klb/in, omega 20.20 rad/s (3.21 Hz), A 12.89 g, T_m 77.8 ms.
    Printed: 4.47, 20.30 (3.23), 7.4 g, 77 ms and 4.54, 20.44 (3.25), 13.2 g, 79 ms.
    Reproduced: A = 7.4 g and T_m = 77 ms at 8 mph, and the model crushes (equal to the
    test by construction). Not reproduced: the printed k and omega pairs are consistent
    with each other (k = m omega^2) but not with omega = V / C of the printed speed and
    crush (they look swapped between the rows, 4.47 ~ 4.44 and 4.54 ~ 4.53), and the
    14 mph A = 13.2 g and T_m = 79 ms match neither omega. The printed superposition at
    22 mph (20.6 g, 19.1 in) adds two different models; one model (the 8 mph k) gives
    18.98 in and 20.46 g, exactly the sum of its own 8 and 14 mph responses.
    """
    truck = SpringMassBarrier(5.8 * KLB, stiffness_from_peak_deceleration(
        5.8 * KLB, 14 * MPH, 19 * G0), 14 * MPH)
    assert truck.stiffness / KPI == pytest.approx(13.31, abs=0.01)
    assert truck.dynamic_crush / INCH == pytest.approx(8.28, abs=0.01)
    assert truck.dynamic_crush / INCH == pytest.approx(8.4, rel=0.02)  # "fairly well"
    assert truck.time_of_dynamic_crush / MS == pytest.approx(52.8, abs=0.05)

    m = 4.2 * KLB
    low = SpringMassBarrier(m, stiffness_from_crush(m, 8 * MPH, 6.9 * INCH), 8 * MPH)
    high = SpringMassBarrier(m, stiffness_from_crush(m, 14 * MPH, 12.2 * INCH), 14 * MPH)
    assert low.dynamic_crush / INCH == pytest.approx(6.9, rel=1e-12)
    assert high.dynamic_crush / INCH == pytest.approx(12.2, rel=1e-12)
    assert round(low.peak_deceleration / G0, 1) == 7.4, "printed A at 8 mph"
    assert round(low.time_of_dynamic_crush / MS) == 77, "printed T_m at 8 mph"
    # what the printed parameters give where the table disagrees
    assert low.stiffness / KPI == pytest.approx(4.530, abs=5e-4)      # printed 4.47
    assert high.stiffness / KPI == pytest.approx(4.437, abs=5e-4)     # printed 4.54
    assert low.omega == pytest.approx(20.406, abs=1e-3)               # printed 20.30
    assert high.omega == pytest.approx(20.197, abs=1e-3)              # printed 20.44
    assert high.peak_deceleration / G0 == pytest.approx(12.89, abs=0.005)  # printed 13.2
    assert high.time_of_dynamic_crush / MS == pytest.approx(77.8, abs=0.05)  # printed 79
    # the printed k and omega are consistent with each other, not with V / C
    for k_book, w_book in ((4.47, 20.30), (4.54, 20.44)):
        assert math.sqrt(k_book * KPI / m) == pytest.approx(w_book, abs=0.03)
    assert abs(low.omega - 20.30) > 0.05 and abs(high.omega - 20.44) > 0.05
    # one linear model: responses at 8 and 14 mph add up to 22 mph
    k = low.stiffness
    both = SpringMassBarrier(m, k, 8 * MPH), SpringMassBarrier(m, k, 14 * MPH)
    s22 = SpringMassBarrier(m, k, 22 * MPH)
    assert s22.dynamic_crush == pytest.approx(sum(s.dynamic_crush for s in both), rel=1e-13)
    assert s22.dynamic_crush / INCH == pytest.approx(18.98, abs=0.005)
    assert s22.peak_deceleration / G0 == pytest.approx(20.46, abs=0.005)


# ---------------------------------------------------------------------------------
# Kelvin and Maxwell


@pytest.mark.parametrize("zeta", [0.0, 0.07, 0.35, 0.5, 0.9, 1.0, 1.6, 4.0])
def test_kelvin_against_integration(zeta: float) -> None:
    rng = np.random.default_rng(int(zeta * 100))
    m, k, v0 = draw(rng, 500, 3000), draw(rng, 2e5, 3e6), draw(rng, 3, 25)
    c = 2 * zeta * math.sqrt(k * m)
    model = Kelvin(m, k, c, v0)
    assert model.zeta == pytest.approx(zeta, abs=1e-15)
    assert model.regime == ("overdamped" if zeta > 1 else "critically damped" if zeta == 1
                            else "underdamped")
    t = np.linspace(0.0, 6.0 / model.omega, 1201)

    def f(_: float, y: np.ndarray) -> list[float]:
        return [y[1], -(c * y[1] + k * y[0]) / m]

    def stop(_: float, y: np.ndarray) -> float:
        return y[1]

    stop.direction = -1.0
    sol = integrate(f, [0.0, v0], t, events=stop)
    r = model.response(t)
    assert_close(r.x, sol.y[0], "x")
    assert_close(r.v, sol.y[1], "v")
    assert_close(r.a, -(c * sol.y[1] + k * sol.y[0]) / m, "a")
    t_stop = sol.t_events[0][0]
    assert model.time_of_dynamic_crush == pytest.approx(t_stop, abs=1e-9)
    assert model.dynamic_crush == pytest.approx(sol.y_events[0][0][0], rel=RTOL)
    roots = model.characteristic_roots
    assert np.allclose(m * roots**2 + c * roots + k, 0.0, atol=1e-9 * k)


@pytest.mark.parametrize("zeta", [0.1, 0.3, 0.49, 0.51, 0.8, 2.0])
def test_kelvin_initial_deceleration_slope_and_jerk(zeta: float) -> None:
    """At t = 0: deceleration c V / m; the slope of deceleration vs crush is
    omega^2 (1 - 4 zeta^2), independent of V, changing sign at zeta = 0.5; the jerk
    (rate of the deceleration) is V times the slope."""
    m, k = 1500.0, 1.2e6
    c = 2 * zeta * math.sqrt(k * m)
    h = 1e-6
    slopes = []
    for v0 in (5.0, 12.0):
        model = Kelvin(m, k, c, v0)
        sol = integrate(lambda _, y: [y[1], -(c * y[1] + k * y[0]) / m], [0.0, v0],
                        np.array([0.0, h, 2 * h]))
        decel = (c * sol.y[1] + k * sol.y[0]) / m
        assert model.initial_deceleration == pytest.approx(decel[0], rel=1e-12)
        assert model.initial_deceleration == pytest.approx(c * v0 / m, rel=1e-15)
        jerk = (-3 * decel[0] + 4 * decel[1] - decel[2]) / (2 * h)  # one-sided, O(h^2)
        assert model.initial_jerk == pytest.approx(jerk, rel=1e-5, abs=1e-6 * k / m * v0)
        slope = (decel[1] - decel[0]) / sol.y[0][1]
        assert model.initial_slope == pytest.approx(slope, rel=2e-3, abs=1e-3 * k / m)
        assert model.initial_jerk == pytest.approx(v0 * model.initial_slope, rel=1e-14)
        slopes.append(model.initial_slope)
    assert slopes[0] == slopes[1], "independent of the impact speed"
    assert (slopes[0] > 0) == (zeta < 0.5), "sign change at zeta = 0.5"


@pytest.mark.parametrize("seed", SEEDS)
def test_maxwell_against_integration(seed: int) -> None:
    rng = np.random.default_rng(seed)
    m, k, v0 = draw(rng, 500, 3000), draw(rng, 2e5, 3e6), draw(rng, 3, 25)
    zeta = [0.15, 0.6, 1.4, 5.0][seed]
    c = math.sqrt(k * m) / (2 * zeta)  # Maxwell: more damping coefficient, less damping
    model = Maxwell(m, k, c, v0)
    assert model.zeta == pytest.approx(zeta, rel=1e-14)
    t = np.linspace(0.0, 15.0 / model.omega * max(1.0 / zeta, 2.0 * zeta), 2001)

    def f(_: float, y: np.ndarray) -> list[float]:
        force = k * (y[0] - y[2])
        return [y[1], -force / m, force / c]

    # the strongly overdamped case is stiff (root ratio ~100): DOP853 drifts to 1e-6
    sol = integrate(f, [0.0, v0, 0.0], t, method="Radau" if zeta > 1 else "DOP853")
    r = model.response(t)
    assert_close(r.x, sol.y[0], "x")
    assert_close(r.v, sol.y[1], "v")
    assert_close(r.a, -k * (sol.y[0] - sol.y[2]) / m, "a")
    assert r.x[-1] == pytest.approx(model.final_crush, rel=1e-5), "x -> m V / c"
    coeffs = model.characteristic_coefficients
    roots = model.characteristic_roots
    assert np.allclose(np.polyval(coeffs, roots), 0.0, atol=1e-9 * coeffs[2] * model.omega)
    assert np.min(np.abs(roots)) == 0.0


# ---------------------------------------------------------------------------------
# hybrid models


def hybrid_rhs(kind: int, m: float, k1: float, k2: float, c: float) -> Callable:
    if kind == 1:  # state x, v, F2 (Maxwell-branch force), dissipated energy
        def f(_: float, y: np.ndarray) -> list[float]:
            x, v, f2, _e = y
            return [v, (-k1 * x - f2) / m, k2 * (v - f2 / c), f2**2 / c]
    else:  # state x, v, y (compression of k2), dissipated energy
        def f(_: float, y: np.ndarray) -> list[float]:
            x, v, yy, _e = y
            yd = (k1 * (x - yy) + c * v - k2 * yy) / c
            return [v, -k2 * yy / m, yd, c * (v - yd) ** 2]
    return f


@pytest.mark.parametrize("seed", SEEDS)
@pytest.mark.parametrize("kind", [1, 2])
def test_hybrid_against_integration(seed: int, kind: int) -> None:
    rng = np.random.default_rng(10 * seed + kind)
    m, v0 = draw(rng, 500, 3000), draw(rng, 3, 25)
    k1, k2, c = draw(rng, 2e5, 3e6), draw(rng, 2e5, 3e6), draw(rng, 3e3, 2e5)
    model = (HybridModel1 if kind == 1 else HybridModel2)(m, k1, k2, c, v0)
    t = np.linspace(0.0, 0.25, 1001)
    sol = integrate(hybrid_rhs(kind, m, k1, k2, c), [0.0, v0, 0.0, 0.0], t)
    r = model.response(t)
    x, v, z, ed = sol.y
    if kind == 1:
        a = (-k1 * x - z) / m
        e1, e2 = 0.5 * k1 * x**2, 0.5 * z**2 / k2
    else:
        a = -k2 * z / m
        e1, e2 = 0.5 * k1 * (x - z) ** 2, 0.5 * k2 * z**2
    assert_close(r.x, x, "x")
    assert_close(r.v, v, "v")
    assert_close(r.a, a, "a")
    assert_close(r.force, -m * a, "barrier force")
    assert_close(r.spring1_energy, e1, "spring 1 energy")
    assert_close(r.spring2_energy, e2, "spring 2 energy")
    assert_close(r.damper_energy, ed, "damper energy")
    ke0 = 0.5 * m * v0**2
    assert_close(r.crush_energy + 0.5 * m * r.v**2, np.full_like(t, ke0), "energy balance",
                 rtol=1e-10)
    coeffs = model.characteristic_coefficients
    assert np.allclose(np.polyval(coeffs, model.characteristic_roots), 0.0,
                       atol=1e-9 * coeffs[3])
    # deceleration starts at zero with a speed-independent slope vs crush
    h = 1e-7
    early = model.response([h])
    assert -early.a[0] / early.x[0] == pytest.approx(model.initial_slope, rel=1e-4)


@pytest.mark.parametrize("seed", SEEDS)
def test_hybrid_dynamic_equivalency(seed: int) -> None:
    """#1 -> #2 -> #1 round trip; the equivalent models share the cubic and the
    kinematics and total crush energy; the element energies differ."""
    rng = np.random.default_rng(100 + seed)
    m, v0 = draw(rng, 500, 3000), draw(rng, 3, 25)
    one = HybridModel1(m, draw(rng, 2e5, 3e6), draw(rng, 2e5, 3e6), draw(rng, 3e3, 2e5), v0)
    two = one.equivalent()
    assert isinstance(two, HybridModel2)
    back = two.equivalent()
    for q in ("k1", "k2", "damping"):
        assert getattr(back, q) == pytest.approx(getattr(one, q), rel=1e-13)
    assert np.allclose(one.characteristic_coefficients, two.characteristic_coefficients,
                       rtol=1e-13, atol=0)
    t = np.linspace(0.0, 0.2, 401)
    r1, r2 = one.response(t), two.response(t)
    for q in ("x", "v", "a", "crush_energy"):
        assert_close(getattr(r2, q), getattr(r1, q), q, rtol=1e-9)
    assert np.max(np.abs(r1.spring1_energy - r2.spring1_energy)) > 1e-3 * 0.5 * m * v0**2


def test_book_hybrid_equivalency_case() -> None:
    """Huang 5.2.4: k11 = 2, k21 = 4 klb/in, c1 = 0.0444 klb-s/in, w1 = 6, w2 = 3 klb,
    60 mph. Reproduced: k12 = 3, k22 = 6, c2 = 0.0999; effective weight 2 klb; crush
    energy 240 klb-ft at the dynamic crush, 68 ms (model: 240.7 klb-ft, 41.7 in at
    68.1 ms). Not reproduced: the printed peak "-51 g @ 46 ms"; the model (both #1 and
    #2, closed form and integration alike) peaks at -50.47 g at 48.4 ms (-50.49 g with
    the book's g = 386.4 in/s^2): the magnitude agrees to 1 %, the time is 2.4 ms later.
    """
    k12, k22, c2 = hybrid1_to_hybrid2(2.0, 4.0, 0.0444)
    assert (k12, k22) == (pytest.approx(3.0, rel=1e-15), pytest.approx(6.0, rel=1e-15))
    assert c2 == pytest.approx(0.0999, rel=1e-12)
    assert k22 / k12 == pytest.approx(4.0 / 2.0)
    assert hybrid2_to_hybrid1(3.0, 6.0, 0.0999) == pytest.approx((2.0, 4.0, 0.0444), rel=1e-14)
    me = effective_mass(6 * KLB, 3 * KLB)
    assert me / KLB == pytest.approx(2.0, rel=1e-15)
    one = HybridModel1(me, 2 * KPI, 4 * KPI, 0.0444 * KPI, 60 * MPH)
    two = one.equivalent()
    assert two.k1 / KPI == pytest.approx(3.0) and two.damping / KPI == pytest.approx(0.0999)
    t = np.linspace(0.0, 0.1, 10001)
    for model in (one, two):
        r = model.response(t)
        i, j = int(np.argmax(r.x)), int(np.argmin(r.a))
        assert r.crush_energy[i] / FT_KLB == pytest.approx(240, abs=1), "240 klb-ft"
        assert r.crush_energy[i] == pytest.approx(0.5 * me * (60 * MPH) ** 2, rel=1e-7)
        assert round(t[i] / MS) == 68, "dynamic crush at 68 ms"
        assert r.x[i] / INCH == pytest.approx(41.67, abs=0.01)
        assert r.a[j] / G0 == pytest.approx(-50.47, abs=0.01)   # printed -51 g
        assert t[j] / MS == pytest.approx(48.41, abs=0.01)      # printed 46 ms
    sol = integrate(hybrid_rhs(1, me, 2 * KPI, 4 * KPI, 0.0444 * KPI),
                    [0.0, 60 * MPH, 0.0, 0.0], t)
    a_ivp = (-2 * KPI * sol.y[0] - sol.y[2]) / me
    assert np.min(a_ivp) / G0 == pytest.approx(-50.47, abs=0.01)


def series_chain_ivp(me: float, a: tuple, b: tuple, v0: float, t: np.ndarray
                     ) -> tuple[np.ndarray, np.ndarray]:
    """Two hybrid #1 structures in series through a massless interface, effective mass:
    crush x and relative acceleration (the interface force balance eliminated)."""
    k1a, k2a, ca = a
    k1b, k2b, cb = b
    ks = k1a + k1b

    def f(_: float, y: np.ndarray) -> list[float]:
        x, v, fa, fb = y
        da = (k1b * x + fb - fa) / ks
        dad = ((k1b + k2b) * v - k2b * fb / cb + k2a * fa / ca) / (ks + k2a + k2b)
        return [v, -(k1a * da + fa) / me, k2a * (dad - fa / ca),
                k2b * (v - dad - fb / cb)]

    sol = integrate(f, [0.0, v0, 0.0, 0.0], t)
    x, _, fa, fb = sol.y
    return x, -(k1a * (k1b * x + fb - fa) / ks + fa) / me


def test_book_series_combination_of_two_hybrids() -> None:
    """Huang 5.2.3, Table 5.1: (6, 12, 0.1) and (3, 6, 0.08) in series give
    (2, 4, 0.0444) element by element (reproduced). The rule is exact for proportional
    structures; for Table 5.1 the exact chain (massless interface) peaks at -50.90 g
    relative (m1 -16.97 g, m2 33.93 g) against -50.48 g of the effective model (-16.83,
    33.65 g): printed -17 and 34 g (reproduced, both models) "at 45 ms" (not
    reproduced: both peak at 48.4 ms)."""
    got = combine_hybrid_in_series((6.0, 12.0, 0.1), (3.0, 6.0, 0.08))
    assert got == pytest.approx((2.0, 4.0, 0.0444), abs=5e-5)
    assert series(6.0, 3.0) == pytest.approx(2.0)
    w1, w2 = 6 * KLB, 3 * KLB
    me, v0 = effective_mass(w1, w2), 60 * MPH
    f1, f2 = mass_reduction_factors(w1, w2)
    t = np.linspace(0.0, 0.1, 10001)
    a = (6 * KPI, 12 * KPI, 0.1 * KPI)
    b = (3 * KPI, 6 * KPI, 0.08 * KPI)
    x_chain, a_chain = series_chain_ivp(me, a, b, v0, t)
    eff = HybridModel1(me, *combine_hybrid_in_series(a, b), v0).response(t)
    for rel in (a_chain, eff.a):
        i = int(np.argmin(rel))
        assert round(f1 * rel[i] / G0) == -17 and round(-f2 * rel[i] / G0) == 34
        assert t[i] / MS == pytest.approx(48.4, abs=0.05)  # printed 45 ms
    assert np.min(a_chain) / G0 == pytest.approx(-50.90, abs=0.01)
    assert np.min(eff.a) / G0 == pytest.approx(-50.48, abs=0.01)
    # proportional structures: the element-wise rule is exact
    b_prop = tuple(0.4 * q for q in a)
    x_chain, a_chain = series_chain_ivp(me, a, b_prop, v0, t)
    eff = HybridModel1(me, *combine_hybrid_in_series(a, b_prop), v0).response(t)
    assert_close(eff.x, x_chain, "proportional chain x")
    assert_close(eff.a, a_chain, "proportional chain a")


# ---------------------------------------------------------------------------------
# two-mass-spring-damper model


def two_mass_rhs(m1: float, m2: float, k1: float, c1: float, k2: float, c2: float
                 ) -> Callable:
    def f(_: float, y: np.ndarray) -> list[float]:
        x1, x2, v1, v2 = y
        f2 = k2 * (x2 - x1) + c2 * (v2 - v1)
        return [v1, v2, (-k1 * x1 - c1 * v1 + f2) / m1, -f2 / m2]
    return f


def random_two_mass(rng: np.random.Generator) -> TwoMassModel:
    m1, m2 = draw(rng, 300, 1500), draw(rng, 500, 2500)
    k1, k2 = draw(rng, 5e5, 3e6), draw(rng, 3e5, 2e6)
    z1, z2 = draw(rng, 0.05, 0.6), draw(rng, 0.05, 0.6)
    return TwoMassModel(m1, m2, k1, 2 * z1 * math.sqrt(k1 * m1), k2,
                        2 * z2 * math.sqrt(k2 * m2), draw(rng, 5, 20))


@pytest.mark.parametrize("seed", SEEDS)
def test_two_mass_against_integration(seed: int) -> None:
    rng = np.random.default_rng(200 + seed)
    md = random_two_mass(rng)
    t = np.linspace(0.0, 0.4, 1601)

    def turn(i: int) -> Callable:
        def ev(_: float, y: np.ndarray) -> float:
            return y[2 + i]
        ev.direction = -1.0
        return ev

    rhs = two_mass_rhs(md.m1, md.m2, md.k1, md.c1, md.k2, md.c2)
    sol = integrate(rhs, [0.0, 0.0, md.speed, md.speed], t, events=[turn(0), turn(1)])
    r = md.response(t)
    acc = np.array([rhs(0.0, y)[2:] for y in sol.y.T]).T
    assert_close(r.x1, sol.y[0], "x1")
    assert_close(r.x2, sol.y[1], "x2")
    assert_close(r.v1, sol.y[2], "v1")
    assert_close(r.v2, sol.y[3], "v2")
    assert_close(r.a1, acc[0], "a1")
    assert_close(r.a2, acc[1], "a2")
    peaks = md.peak_displacements()
    for i in (0, 1):
        j = int(np.argmax(sol.y_events[i][:, i]))
        assert peaks[i][0] == pytest.approx(sol.y_events[i][j, i], rel=RTOL)
        assert peaks[i][1] == pytest.approx(sol.t_events[i][j], abs=1e-9)
    # quartic roots = eigenvalues of the state matrix
    m1, m2, k1, c1, k2, c2 = md.m1, md.m2, md.k1, md.c1, md.k2, md.c2
    a_mat = np.array([[0, 0, 1, 0], [0, 0, 0, 1],
                      [-(k1 + k2) / m1, k2 / m1, -(c1 + c2) / m1, c2 / m1],
                      [k2 / m2, -k2 / m2, c2 / m2, -c2 / m2]])
    eig = np.sort_complex(np.linalg.eigvals(a_mat))
    assert np.allclose(np.sort_complex(md.characteristic_roots), eig, rtol=1e-10)
    # undamped natural frequencies = sqrt of the eigenvalues of M^-1 K
    mk = np.array([[(k1 + k2) / m1, -k2 / m1], [-k2 / m2, k2 / m2]])
    assert np.allclose(md.natural_frequencies, np.sqrt(np.sort(np.linalg.eigvals(mk).real)),
                       rtol=1e-12)


def test_two_mass_natural_frequencies_limits() -> None:
    """The decoupled (suspension-dynamics) estimates approach the exact undamped
    frequencies when m1 << m2: m2 on k1 k2/(k1 + k2), m1 on k1 + k2."""
    md = TwoMassModel(10.0, 2000.0, 1e6, 0.0, 4e5, 0.0, 10.0)
    assert np.allclose(md.natural_frequencies, md.decoupled_frequencies, rtol=5e-3)


def test_book_two_mass_forward_and_pre_program() -> None:
    """Huang 5.3.2 and 5.3.3 (w1 = 1, w2 = 2 klb, 31 mph).

    5.3.2: k1 = 6.28, k2 = 3.96 klb/in, c1 = 0.076, c2 = 0.056 klb-s/in: the model
    crushes 10.04 in at 58.5 ms (mass 1) and 24.07 in at 69.7 ms (mass 2), natural
    frequencies 3.31 and 10.42 Hz. These are Case A's crush targets (10 and 24 in) but
    not its times (50 and 60 ms).

    Case A (10 in @ 50 ms, 24 in @ 60 ms) has no exact solution in this model: with x1
    = 10 in at 50 ms and x2 peaking at 60 ms, the largest x2 found (SLSQP from 30 random
    starts, all converging to one point) is 22.06 in, at k1 = 8.051, c1 = 0.0399,
    k2 = 6.506, c2 = 0.0431; two_mass_from_targets returns a least-squares compromise
    with success False.

    Case B (10 in @ 50 ms, 20 in @ 60 ms) is solved exactly, e.g. k1 = 7.561, c1 = 0.0881,
    k2 = 5.485, c2 = 0.1070. The book's Case B parameters (k1 = 8.91, c1 = 0.045,
    k2 = 7.67, c2 = 0.070) give 10.03 in @ 47.0 ms and 20.07 in @ 55.8 ms: the printed
    "20.0 in @ 55 ms" of mass 2 is reproduced to its printed digits, the printed
    "9.7 in @ 62 ms" of mass 1 is not (x1 is 9.70 in at 62 ms, after its maximum).
    """
    m1, m2, v0 = 1 * KLB, 2 * KLB, 31 * MPH
    fwd = TwoMassModel(m1, m2, 6.28 * KPI, 0.076 * KPI, 3.96 * KPI, 0.056 * KPI, v0)
    (x1, t1), (x2, t2) = fwd.peak_displacements()
    assert (x1 / INCH, t1 / MS) == (pytest.approx(10.04, abs=0.01), pytest.approx(58.5, abs=0.1))
    assert (x2 / INCH, t2 / MS) == (pytest.approx(24.07, abs=0.01), pytest.approx(69.7, abs=0.1))
    assert np.array(fwd.natural_frequencies) / (2 * math.pi) == pytest.approx([3.31, 10.42],
                                                                              abs=0.005)
    frontier = TwoMassModel(m1, m2, 8.0506 * KPI, 0.039879 * KPI, 6.5061 * KPI,
                            0.043085 * KPI, v0)
    (x1, t1), (x2, t2) = frontier.peak_displacements()
    assert (x1 / INCH, t1 / MS, t2 / MS) == pytest.approx((10.0, 50.0, 60.0), abs=0.01)
    assert x2 / INCH == pytest.approx(22.06, abs=0.005)
    case_a = two_mass_from_targets(m1, m2, v0, 10 * INCH, 50 * MS, 24 * INCH, 60 * MS)
    assert not case_a.success
    assert case_a.peaks[1][0] / INCH < 23.5, "x2 falls short of 24 in"

    case_b = two_mass_from_targets(m1, m2, v0, 10 * INCH, 50 * MS, 20 * INCH, 60 * MS)
    assert case_b.success
    (x1, t1), (x2, t2) = case_b.model.peak_displacements()
    assert (x1 / INCH, t1 / MS, x2 / INCH, t2 / MS) == pytest.approx((10, 50, 20, 60),
                                                                      rel=1e-6)
    book_b = TwoMassModel(m1, m2, 8.91 * KPI, 0.045 * KPI, 7.67 * KPI, 0.070 * KPI, v0)
    (x1, t1), (x2, t2) = book_b.peak_displacements()
    assert round(x2 / INCH, 1) in (20.0, 20.1) and int(t2 / MS) == 55, "20.0 in @ 55 ms"
    assert x1 / INCH == pytest.approx(10.03, abs=0.01) and t1 / MS == pytest.approx(47.0,
                                                                                  abs=0.05)
    assert book_b.response([62 * MS]).x1[0] / INCH == pytest.approx(9.70, abs=0.01)


@pytest.mark.parametrize("seed", range(2))
def test_pre_program_round_trip(seed: int) -> None:
    rng = np.random.default_rng(300 + seed)
    md = random_two_mass(rng)
    (x1, t1), (x2, t2) = md.peak_displacements()
    fit = two_mass_from_targets(md.m1, md.m2, md.speed, x1, t1, x2, t2)
    assert fit.success, fit.residual
    (y1, s1), (y2, s2) = fit.model.peak_displacements()
    assert (y1, s1, y2, s2) == pytest.approx((x1, t1, x2, t2), rel=1e-6)


@pytest.mark.parametrize("seed", range(2))
def test_post_crash_fit_recovers_parameters(seed: int) -> None:
    """Accelerations integrated by solve_ivp, fitted from a guess 30-60 % off."""
    rng = np.random.default_rng(400 + seed)
    md = random_two_mass(rng)
    t = np.linspace(0.0, 0.12, 241)
    rhs = two_mass_rhs(md.m1, md.m2, md.k1, md.c1, md.k2, md.c2)
    sol = integrate(rhs, [0.0, 0.0, md.speed, md.speed], t)
    acc = np.array([rhs(0.0, y)[2:] for y in sol.y.T]).T
    truth = np.array([md.k1, md.c1, md.k2, md.c2])
    guess = truth * rng.choice([0.6, 0.7, 1.4, 1.6], size=4)
    fit = fit_two_mass(t, acc[0], acc[1], md.m1, md.m2, md.speed, tuple(guess))
    got = np.array([fit.model.k1, fit.model.c1, fit.model.k2, fit.model.c2])
    assert fit.rms < 1e-8
    assert np.allclose(got, truth, rtol=1e-6)
    disp = fit_two_mass(t, sol.y[0], sol.y[1], md.m1, md.m2, md.speed, tuple(guess),
                        quantity="x")
    assert np.allclose([disp.model.k1, disp.model.c1, disp.model.k2, disp.model.c2], truth,
                       rtol=1e-6)


# ---------------------------------------------------------------------------------
# vehicle-to-vehicle


@pytest.mark.parametrize("seed", SEEDS)
def test_vehicle_to_vehicle_against_two_mass_integration(seed: int) -> None:
    """Two free masses with a Kelvin contact (compression only) against the effective
    system: relative motion = Kelvin(m_e), individual deceleration = factor x relative,
    delta-V and dissipated energy from the measured restitution."""
    rng = np.random.default_rng(500 + seed)
    m1, m2, v12 = draw(rng, 800, 5000), draw(rng, 800, 5000), draw(rng, 5, 30)
    k = draw(rng, 3e5, 3e6)
    me = effective_mass(m1, m2)
    c = 2 * draw(rng, 0.05, 0.5) * math.sqrt(k * me)

    def f(_: float, y: np.ndarray) -> list[float]:
        x1, x2, u1, u2, _e = y
        d, dd = x1 - x2, u1 - u2
        force = k * d + c * dd
        return [u1, u2, -force / m1, force / m2, c * dd**2]

    def apart(_: float, y: np.ndarray) -> float:
        return k * (y[0] - y[1]) + c * (y[2] - y[3])

    apart.terminal, apart.direction = True, -1.0
    t = np.linspace(0.0, 2.0, 40001)
    sol = solve_ivp(f, (0.0, 2.0), [0.0, 0.0, v12, 0.0, 0.0], method="DOP853", rtol=1e-10,
                    atol=1e-14, events=apart, dense_output=True)
    t_sep = sol.t_events[0][0]
    x1, x2, u1, u2, ed = sol.y_events[0][0]
    e = restitution(u2 - u1, v12)
    vtv = VehicleToVehicle(m1, m2, v12, e)
    assert vtv.final_velocities == pytest.approx((u1, u2), rel=1e-8, abs=1e-9 * v12)
    assert vtv.delta_v == pytest.approx((v12 - u1, u2), rel=1e-8)
    # kinetic energy lost = damper work + strain energy left in the spring at separation
    assert vtv.dissipated_energy == pytest.approx(ed + 0.5 * k * (x1 - x2) ** 2, rel=1e-8)
    ke_after = 0.5 * m1 * u1**2 + 0.5 * m2 * u2**2
    assert vtv.dissipated_energy == pytest.approx(0.5 * m1 * v12**2 - ke_after, rel=1e-8)
    tt = t[t < t_sep]
    y = sol.sol(tt)
    rel = Kelvin(me, k, c, v12).response(tt)
    assert_close(rel.x, y[0] - y[1], "relative crush")
    force = k * (y[0] - y[1]) + c * (y[2] - y[3])
    dec1, dec2 = vtv.decelerations(-rel.a)
    assert_close(dec1, force / m1, "vehicle 1 deceleration")
    assert_close(dec2, force / m2, "vehicle 2 deceleration")
    i = int(np.argmax(y[0] - y[1]))
    assert y[2][i] == pytest.approx(vtv.common_velocity, rel=1e-3)


def test_book_vehicle_to_vehicle_truck_into_car() -> None:
    """Huang 4.7: 4920 lb truck at 58 mph into a 3000 lb car, 10 mph separation.
    Reproduced: e = 17 %, 1 - e^2 = 97 %. Relative peak 35.6 g split by the mass
    reduction factors: truck 13.48 g, car 22.12 g; printed 13.4 and 22.2 g (they add up
    to 35.6 but split as for a weight ratio of 1.66 instead of 1.64: not reproduced at
    the printed digits, 0.6 % off). Delta-V: truck 25.8 mph, car 42.2 mph."""
    truck, car = 4.92 * KLB, 3.0 * KLB
    e = restitution(10 * MPH, 58 * MPH)
    vtv = VehicleToVehicle(truck, car, 58 * MPH, e)
    assert round(100 * e) == 17
    assert round(100 * (1 - e**2)) == 97
    assert vtv.dissipated_energy / vtv.kinetic_energy == pytest.approx(1 - e**2)
    f_truck, f_car = vtv.mass_reduction_factors
    assert 35.6 * f_truck == pytest.approx(13.48, abs=0.005)  # printed 13.4
    assert 35.6 * f_car == pytest.approx(22.12, abs=0.005)    # printed 22.2
    assert 35.6 * f_truck + 35.6 * f_car == pytest.approx(13.4 + 22.2)
    dv = np.array(vtv.delta_v) / MPH
    assert dv == pytest.approx([25.76, 42.24], abs=0.005)


# ---------------------------------------------------------------------------------
# occupant spring-mass with slack


def occupant_ivp(pulse: Callable[[float], float], duration: float, omega: float,
                 slack: float, t: np.ndarray) -> tuple[np.ndarray, np.ndarray, float, float]:
    """Relative travel d and occupant deceleration at t, contact time and the first
    maximum of d after contact, integrated phase by phase (free flight until the contact
    event, then the restraint spring; the pulse ends at ``duration``)."""
    t_end = float(t[-1]) * 1.5

    def dec(s: float) -> float:
        return pulse(s) if s <= duration else 0.0

    def rhs(s: float, y: np.ndarray, coupled: bool) -> list[float]:
        return [y[1], dec(s) - (omega**2 * (y[0] - slack) if coupled else 0.0)]

    def hit(_: float, y: np.ndarray, coupled: bool) -> float:
        return 1.0 if coupled else y[0] - slack

    def turn(_: float, y: np.ndarray, coupled: bool) -> float:
        return y[1] if coupled else 1.0

    hit.terminal, hit.direction, turn.direction = True, 1.0, -1.0
    s0, y = 0.0, np.zeros(2)
    coupled = slack == 0.0
    t_contact = 0.0 if coupled else math.inf
    t_turn = math.inf
    pieces = []
    while s0 < t_end:
        s1 = duration if s0 < duration < t_end else t_end
        sol = solve_ivp(rhs, (s0, s1), y, args=(coupled,), method="DOP853", rtol=1e-10,
                        atol=1e-14, events=[hit, turn], dense_output=True)
        assert sol.success
        pieces.append((s0, sol.t[-1], sol.sol))
        if coupled and len(sol.t_events[1]) and t_turn == math.inf:
            t_turn = float(sol.t_events[1][0])
        if not coupled and sol.status == 1:
            t_contact, coupled = float(sol.t_events[0][0]), True
        s0, y = float(sol.t[-1]), sol.y[:, -1]
    d = np.empty_like(t)
    for a, b, dense in pieces:
        sel = (t >= a) & (t <= b)
        d[sel] = dense(t[sel])[0]
    occ = np.where(t >= t_contact, omega**2 * (d - slack), 0.0)
    return d, occ, t_contact, t_turn


@pytest.mark.parametrize("seed", range(6))
def test_occupant_tesw_against_integration(seed: int) -> None:
    rng = np.random.default_rng(600 + seed)
    e0 = draw(rng, 5, 30) * G0
    jerk = rng.uniform(-1, 1) * e0 / 0.2
    omega = 2 * math.pi * draw(rng, 4, 12)
    slack = 0.0 if seed % 3 == 0 else draw(rng, 0.005, 0.08)
    duration = math.inf if seed < 3 else draw(rng, 0.06, 0.15)
    model = OccupantTESW(e0, jerk, omega, slack, duration)
    t = np.linspace(0.0, 0.2, 801)
    d, occ, t_contact, t_turn = occupant_ivp(lambda s: e0 + jerk * s, duration, omega,
                                             slack, t)
    r = model.response(t)
    assert model.contact_time == pytest.approx(t_contact, abs=1e-9)
    assert_close(r.relative_displacement, d, "relative travel")
    assert_close(r.occupant_deceleration, occ, "occupant deceleration")
    peak = model.first_peak()
    assert peak.time == pytest.approx(t_turn, abs=1e-9)
    assert peak.deceleration == pytest.approx(omega**2 * (model.response([t_turn])
                                              .relative_displacement[0] - slack), rel=RTOL)
    assert peak.daf == pytest.approx(peak.deceleration / e0)
    generic = model._first_peak_search()
    assert generic.time == pytest.approx(peak.time, abs=1e-12)
    if slack == 0.0 and peak.time <= duration:
        a_max, t_g = tesw_peak_zero_slack(e0, jerk, omega)
        assert (peak.deceleration, peak.time) == pytest.approx((a_max, t_g), rel=1e-12)
        assert a_max == pytest.approx(2 * e0 + jerk * t_g, rel=1e-15), "Eq. 4.42"


def test_occupant_tesw_constant_pulse_with_slack() -> None:
    """j = 0: a_o max = E (1 + sqrt(1 + 2 omega^2 slack / E)) (Huang special case 1)."""
    e0, omega, slack = 20 * G0, 2 * math.pi * 8, 0.05
    peak = OccupantTESW(e0, 0.0, omega, slack).first_peak()
    assert peak.deceleration == pytest.approx(
        e0 * (1 + math.sqrt(1 + 2 * omega**2 * slack / e0)), rel=1e-12)


def test_book_table_4_4_tesw_pulses() -> None:
    """Huang Table 4.4 (slack 0, f = 7 Hz): rear-loaded 15 -> 20 g in 100 ms gives
    33.7 g @ 75 ms, front-loaded 20 -> 15 g gives 36.6 g @ 69 ms; an even 17.5 g pulse
    gives 35 g. All reproduced (33.74 g @ 74.87 ms, 36.56 g @ 68.85 ms)."""
    omega = 2 * math.pi * 7
    for p0, p1, a_book, t_book in ((15, 20, 33.7, 75), (20, 15, 36.6, 69)):
        model = OccupantTESW(p0 * G0, (p1 - p0) * G0 / 0.1, omega, 0.0, 0.1)
        peak = model.first_peak()
        assert round(peak.deceleration / G0, 1) == a_book
        assert round(peak.time / MS) == t_book
        assert peak.deceleration == pytest.approx(model.peak(0.1).deceleration, rel=1e-12)
    assert OccupantTESW(17.5 * G0, 0.0, omega).first_peak().deceleration / G0 == \
        pytest.approx(35.0, rel=1e-12)


@pytest.mark.parametrize("case", range(7))
def test_occupant_sine_against_integration(case: int) -> None:
    rng = np.random.default_rng(700 + case)
    amp = draw(rng, 10, 60) * G0
    f_e = draw(rng, 4, 12)
    ratio = [0.4, 1.0, 1.0 + 1e-7, 2.5, 0.7, 1.6, 4.0][case]  # exact and near resonance
    omega, big = 2 * math.pi * f_e, 2 * math.pi * f_e * ratio
    slack = 0.0 if case in (0, 1) else draw(rng, 0.005, 0.05)
    half = case >= 4
    model = (OccupantSine.half_sine(amp, math.pi / big, omega, slack) if half
             else OccupantSine(amp, big, omega, slack))
    t = np.linspace(0.0, 0.25, 1001)
    d, occ, t_contact, t_turn = occupant_ivp(lambda s: amp * math.sin(big * s),
                                             model.duration, omega, slack, t)
    r = model.response(t)
    assert model.contact_time == pytest.approx(t_contact, abs=1e-9)
    assert_close(r.relative_displacement, d, "relative travel")
    assert_close(r.occupant_deceleration, occ, "occupant deceleration")
    assert_close(r.sled_deceleration,
                 np.where(t <= model.duration, amp * np.sin(big * t), 0.0), "pulse")
    peak = model.first_peak()
    assert peak.time == pytest.approx(t_turn, abs=1e-9)
    if slack == 0.0:
        assert peak.time == pytest.approx(sine_peak_time_zero_slack(big, omega), rel=1e-12)
        assert peak.daf == pytest.approx(float(sine_daf_zero_slack(ratio)), rel=1e-9)
    if not half and abs(ratio - 1) > 1e-3 and peak.time >= model.contact_time:
        parts = model.daf_parts(t[t >= model.contact_time])
        assert_close(sum(parts), r.occupant_deceleration[t >= model.contact_time] / amp,
                     "DAF parts", rtol=1e-9)


def test_book_daf_curve_zero_slack() -> None:
    """Huang Fig. 4.50 and case studies (sine, slack 0): DAF = sin(2 pi r/(1+r))/(1-r)
    at t_g = 1/(f + f_e). Book: DAF > 1 for r between ~0.18 and ~1.8 (model: 0.1805 and
    1.762), a maximum of ~1.75 near r = 0.6 (model: 1.768 at r = 0.617), ~1.5 at r = 1
    (pi/2), ~1.7 at r = 0.5 (1.732). Truck: f = 3 Hz, E = 30 g, f_e = 7 Hz: DAF 1.67,
    50 g at 100 ms (model: 1.664, 49.9 g, 100.0 ms). Truck/car occupants (f = 3.6 Hz):
    f_e = 8 Hz: r 0.45, DAF 1.69, 13.4 g -> 23 g @ 86 ms; f_e = 7 Hz (printed "6",
    but r = 0.51 and 94 ms both need 7 Hz): DAF 1.74, 22.2 g -> 39 g @ 94 ms. All
    reproduced."""
    r = np.linspace(0.0, 3.0, 30001)
    daf = sine_daf_zero_slack(r)
    assert daf[0] == pytest.approx(0.0, abs=1e-15)
    i = int(np.argmax(daf))
    assert daf[i] == pytest.approx(1.768, abs=5e-4) and r[i] == pytest.approx(0.617, abs=1e-3)
    assert daf[i] == pytest.approx(1.75, abs=0.025) and round(r[i], 1) == 0.6
    lo = brentq(lambda q: float(sine_daf_zero_slack(q)) - 1, 0.05, 0.5)
    hi = brentq(lambda q: float(sine_daf_zero_slack(q)) - 1, 1.0, 2.5)
    assert round(lo, 2) == 0.18 and round(hi, 1) == 1.8
    assert float(sine_daf_zero_slack(1.0)) == pytest.approx(math.pi / 2, rel=1e-15)
    assert float(sine_daf_zero_slack(0.5)) == pytest.approx(1.732, abs=5e-4)
    # the closed form against the integrated first maximum
    for ratio in (0.1, 0.43, 0.6, 1.0, 1.8, 3.0):
        omega = 2 * math.pi * 7
        model = OccupantSine(G0, ratio * omega, omega)
        t = np.linspace(0.0, 0.2, 201)
        _, _, _, t_turn = occupant_ivp(lambda s: G0 * math.sin(ratio * omega * s), math.inf,
                                       omega, 0.0, t)
        u = model.response([t_turn]).occupant_deceleration[0]
        assert t_turn == pytest.approx(1 / (7 * ratio + 7), abs=1e-9)
        assert u / G0 == pytest.approx(float(sine_daf_zero_slack(ratio)), rel=RTOL)
    truck = OccupantSine(30 * G0, 2 * math.pi * 3, 2 * math.pi * 7).first_peak()
    assert round(truck.daf, 2) == pytest.approx(1.67, abs=0.011)
    assert round(truck.deceleration / G0) == 50 and round(truck.time / MS) == 100
    for f_e, a_vehicle, daf_book, a_book, t_book in ((8, 13.4, 1.69, 23, 86),
                                                     (7, 22.2, 1.74, 39, 94)):
        assert round(3.6 / f_e, 2) in (0.45, 0.51)
        peak = OccupantSine(a_vehicle * G0, 2 * math.pi * 3.6, 2 * math.pi * f_e).first_peak()
        assert round(peak.daf, 2) == daf_book
        assert round(peak.deceleration / G0) == a_book
        assert round(peak.time / MS) == t_book


def test_daf_first_peak_versus_pulse_maximum() -> None:
    """The book's DAF is the first maximum (t_g = 1/(f + f_e)); for small frequency
    ratios a later maximum within the half-sine is larger and above 1 (quasi-static),
    so DAF < 1 below r = 0.18 holds for the first peak only. From r ~ 0.3 on they agree.
    """
    omega = 2 * math.pi * 7
    for ratio, first, overall in ((0.1, 0.6007, 1.0998), (0.18, 0.9979, 1.1472),
                                  (0.5, 1.7321, 1.7321)):
        model = OccupantSine(G0, ratio * omega, omega)
        width = math.pi / (ratio * omega)
        assert model.first_peak().daf == pytest.approx(first, abs=1e-4)
        assert model.peak(width).daf == pytest.approx(overall, abs=1e-4)
        t = np.linspace(0.0, width, 20001)
        _, occ, _, _ = occupant_ivp(lambda s, b=ratio * omega: G0 * math.sin(b * s),
                                    math.inf, omega, 0.0, t)
        assert np.max(occ) / G0 == pytest.approx(overall, abs=1e-4)


def test_book_body_mount_cable() -> None:
    """Huang 4.6.1.2 case 2: sine excitation 100 g at 40 Hz (12.5 ms half period),
    cable slack 1 in. The cable frequency is not printed; f_e = 10 Hz (r = 4) makes
    every printed number consistent: half-sine travel 1.92 in (reproduced), t* = 9.3 ms
    (9.345 ms; independent of f_e), DAF 0.251 and 25.1 g (model: 0.2509, 25.09 g;
    DAF = 0.251 needs f_e = 10.00 Hz to 0.01 Hz). The printed time 21.5 ms is not the
    maximum (21.04 ms) but a point 0.46 ms later on its flat top, where DAF = 0.2505 and
    the complementary, particular and excitation parts are 0.199, 0.822 and -0.771: the
    printed .199, .822 and 771 (sign lost). The book continues the sine past 12.5 ms; a
    true half-sine (zero after 12.5 ms) gives 50.0 g at 34.5 ms instead."""
    amp, big = 100 * G0, 2 * math.pi * 40
    assert halfsine_displacement(amp, 0.0125) / INCH == pytest.approx(1.92, abs=0.005)
    model = OccupantSine(amp, big, 2 * math.pi * 10, 1 * INCH)
    assert model.frequency_ratio == pytest.approx(4.0)
    assert model.contact_time / MS == pytest.approx(9.345, abs=5e-4)
    assert round(model.contact_time / MS, 1) == 9.3
    peak = model.first_peak()
    assert round(peak.daf, 3) == 0.251 and round(peak.deceleration / G0, 1) == 25.1
    assert peak.time / MS == pytest.approx(21.04, abs=0.005)    # printed 21.5 ms
    parts = [float(p[0]) for p in model.daf_parts([21.5 * MS])]
    assert [round(p, 3) for p in parts] == [0.199, 0.822, -0.771]
    assert sum(parts) == pytest.approx(0.2505, abs=5e-5)
    f_e = brentq(lambda f: OccupantSine(amp, big, 2 * math.pi * f, INCH).first_peak().daf
                 - 0.251, 8.0, 12.0)
    assert f_e == pytest.approx(10.0, abs=0.01)
    for other in (8.0, 12.0):
        assert abs(OccupantSine(amp, big, 2 * math.pi * other, INCH).first_peak().daf
                   - 0.251) > 0.05
    half = OccupantSine.half_sine(amp, 0.0125, 2 * math.pi * 10, 1 * INCH).first_peak()
    assert half.deceleration / G0 == pytest.approx(50.0, abs=0.05)
    assert half.time / MS == pytest.approx(34.5, abs=0.05)


# ---------------------------------------------------------------------------------
# input validation


@pytest.mark.parametrize("make", [
    lambda: SpringMassBarrier(0.0, 1e6, 10.0),
    lambda: Kelvin(1000.0, 1e6, -1.0, 10.0),
    lambda: Maxwell(1000.0, 1e6, 0.0, 10.0),
    lambda: HybridModel1(1000.0, 1e6, float("nan"), 1e4, 10.0),
    lambda: TwoMassModel(1000.0, 1000.0, 1e6, 1e4, -1e6, 1e4, 10.0),
    lambda: VehicleToVehicle(1000.0, 1000.0, 10.0, 1.5),
    lambda: OccupantTESW(0.0, -1.0, 40.0),
    lambda: OccupantSine(10.0, 20.0, 0.0),
    lambda: OccupantTESW(100.0, -2000.0, 40.0, slack=1.0).contact_time,
    lambda: SpringMassBarrier(1000.0, 1e6, 10.0).response([-1.0]),
    lambda: sine_daf_zero_slack([-0.5]),
    lambda: fit_two_mass([0.0, 0.1], [0.0], [0.0, 1.0], 1.0, 1.0, 1.0, (1, 1, 1, 1)),
])
def test_invalid_inputs_raise(make: Callable) -> None:
    with pytest.raises(ValueError):
        make()
