"""mjcrash.pulse: the CFC filter against its defining recursion and frequency response,
and the pulse metrics and criteria against closed forms."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy import optimize

from mjcrash import pulse as P
from mjcrash.pulse.rating import dtw_warp
from mjcrash.units import G0

FS = 10_000.0


def t_axis(duration: float, fs: float = FS) -> np.ndarray:
    return np.arange(round(duration * fs) + 1) / fs


# ---------------------------------------------------------------------------------
# CFC filter


def j211_coefficients(cfc: float, fs: float, constant: float = 2.0775):
    """SAE J211-1 Appendix C, written out as in CONVENTIONS.md."""
    wd = 2 * math.pi * cfc * constant
    t = 1 / fs
    wa = math.sin(wd * t / 2) / math.cos(wd * t / 2)
    den = 1 + math.sqrt(2) * wa + wa ** 2
    a0 = wa ** 2 / den
    return a0, 2 * a0, a0, -2 * (wa ** 2 - 1) / den, (-1 + math.sqrt(2) * wa - wa ** 2) / den


def j211_pass(x: np.ndarray, coef) -> np.ndarray:
    """Y[n] = a0 X[n] + a1 X[n-1] + a2 X[n-2] + b1 Y[n-1] + b2 Y[n-2], literally; the
    values before the first sample are taken equal to it (steady state)."""
    a0, a1, a2, b1, b2 = coef
    y = np.empty_like(x)
    x1 = x2 = y1 = y2 = x[0]
    for n in range(x.size):
        y[n] = a0 * x[n] + a1 * x1 + a2 * x2 + b1 * y1 + b2 * y2
        x2, x1 = x1, x[n]
        y2, y1 = y1, y[n]
    return y


def j211_filter(x: np.ndarray, coef) -> np.ndarray:
    return j211_pass(j211_pass(x, coef)[::-1], coef)[::-1]


def noisy_pulse() -> np.ndarray:
    rng = np.random.default_rng(1)
    t = t_axis(0.2)
    return -30 * G0 * np.sin(np.pi * np.clip(t - 0.02, 0, 0.08) / 0.08) + 20 * rng.normal(
        size=t.size
    )


@pytest.mark.parametrize("standard,constant", [("SAE_J211", 2.0775), ("ISO_6487", 1.25 / 0.6)])
@pytest.mark.parametrize("cfc", [60, 180, 600, 1000])
def test_coefficients_are_the_j211_formulas(cfc, standard, constant):
    got = P.cfc_coefficients(cfc, FS, standard=standard)
    want = j211_coefficients(cfc, FS, constant)
    np.testing.assert_allclose(got, want, rtol=1e-13, err_msg="coefficients (a0, a1, a2, b1, b2)")
    a0, a1, a2, b1, b2 = got
    assert (a0 + a1 + a2) / (1 - b1 - b2) == pytest.approx(1.0, rel=1e-12), "DC gain of one pass"


@pytest.mark.parametrize("cfc", [60, 180, 600, 1000])
def test_filter_is_the_difference_equation_forward_then_backward(cfc):
    x = noisy_pulse()
    coef = j211_coefficients(cfc, FS)
    scale = np.max(np.abs(x))
    # without padding: the bare recursion
    y = P.cfc_filter(x, FS, cfc, pad="none")
    np.testing.assert_allclose(y, j211_filter(x, coef), rtol=0, atol=1e-11 * scale,
                               err_msg=f"CFC {cfc}, pad='none'")
    # default: odd extension by max(10 ms, 1/CFC) at each end, then the recursion
    n = math.ceil(max(0.010, 1 / cfc) * FS - 1e-9)
    xp = np.concatenate([2 * x[0] - x[n:0:-1], x, 2 * x[-1] - x[-2:-n - 2:-1]])
    want = j211_filter(xp, coef)[n:n + x.size]
    np.testing.assert_allclose(P.cfc_filter(x, FS, cfc), want, rtol=0, atol=1e-11 * scale,
                               err_msg=f"CFC {cfc}, odd padding")


def sine_gain(cfc: float, f: float, fs: float) -> tuple[float, float]:
    """Steady-state gain and phase (rad) of cfc_filter for a sinusoid at f Hz."""
    t = np.arange(round(40 / f * fs)) / fs  # 40 periods
    x = np.sin(2 * np.pi * f * t)
    y = P.cfc_filter(x, fs, cfc)
    mid = slice(t.size // 4, 3 * t.size // 4)
    basis = np.column_stack([np.sin(2 * np.pi * f * t[mid]), np.cos(2 * np.pi * f * t[mid])])
    (s, c), *_ = np.linalg.lstsq(basis, y[mid], rcond=None)
    return math.hypot(s, c), math.atan2(c, s)


@pytest.mark.parametrize("cfc,fs", [(60, 10_000.0), (180, 10_000.0), (600, 100_000.0),
                                    (1000, 100_000.0)])
def test_frequency_response(cfc, fs):
    """Forward-backward gain |H|^2 with |H(f)|^2 = 1 / (1 + (tan(pi f / fs) / wa)^4).

    2.0775 = 1.6667 / (sqrt(2) - 1)^(1/4): the zero-phase filter is -3 dB at
    F_N = 1.6667 CFC (J211's corner, 100 Hz for CFC 60) and -0.45 dB at the CFC
    itself (inside J211's +0.5 / -1 dB pass band up to F_H = CFC).
    """
    wa = math.tan(math.pi * cfc * 2.0775 / fs)
    for f in (0.3 * cfc, cfc, 1.6667 * cfc, 3 * cfc):
        gain, phase = sine_gain(cfc, f, fs)
        expect = 1 / (1 + (math.tan(math.pi * f / fs) / wa) ** 4)
        assert gain == pytest.approx(expect, rel=2e-4), f"gain at {f:g} Hz (CFC {cfc})"
        assert abs(phase) < 1e-3, f"phase at {f:g} Hz (CFC {cfc}): zero-phase filter"
    g_n, _ = sine_gain(cfc, 1.6667 * cfc, fs)
    assert 20 * math.log10(g_n) == pytest.approx(-3.01, abs=0.03), "-3 dB at 1.6667 CFC"
    g_h, _ = sine_gain(cfc, cfc, fs)
    assert -1.0 < 20 * math.log10(g_h) < 0.5, "J211 pass band at F_H = CFC"
    assert 20 * math.log10(g_h) == pytest.approx(-0.453, abs=0.02), "gain at the CFC"


def test_symmetric_pulse_stays_symmetric():
    t = t_axis(0.3)
    x = 40 * G0 * np.exp(-(((t - 0.15) / 0.01) ** 2))
    for cfc in (60, 180, 600, 1000):
        y = P.cfc_filter(x, FS, cfc)
        np.testing.assert_allclose(y, y[::-1], rtol=0, atol=1e-9 * x.max(),
                                   err_msg=f"CFC {cfc}: zero phase keeps symmetry")
        assert t[np.argmax(y)] == pytest.approx(0.15, abs=0.5 / FS), f"CFC {cfc}: peak moved"


def test_ends_constant_and_ramp_pass_unchanged():
    """A constant passes exactly (each pass starts in its steady state); a ramp that
    runs through both ends keeps its value and slope there (odd extension): what is left
    is the start-up transient of each pass, decayed over the padding to < 1e-5."""
    t = t_axis(0.05)
    x = np.full(t.size, 3.5)
    for cfc in (60, 1000):
        np.testing.assert_allclose(P.cfc_filter(x, FS, cfc), x, rtol=0, atol=1e-12,
                                   err_msg=f"CFC {cfc}: a constant")
    x = 2.0 + 300.0 * t
    for cfc in (60, 180, 600, 1000):
        np.testing.assert_allclose(P.cfc_filter(x, FS, cfc), x, rtol=0, atol=1e-5 * x.max(),
                                   err_msg=f"CFC {cfc}: odd padding keeps a line")
        even = P.cfc_filter(x, FS, cfc, pad="even")
        assert abs(even[0] - x[0]) > 10 * 1e-5 * x.max(), "even padding bends the ends"


def test_filter_bad_inputs():
    x = noisy_pulse()
    with pytest.raises(ValueError, match="sample 5 is nan"):
        y = x.copy()
        y[5] = np.nan
        P.cfc_filter(y, FS, 60)
    with pytest.raises(ValueError, match="too low for CFC 1000"):
        P.cfc_filter(x, 8000.0, 1000)
    with pytest.raises(ValueError, match="too short"):
        P.cfc_filter(x[:50], FS, 60)
    with pytest.raises(ValueError, match="cfc"):
        P.cfc_filter(x, FS, -60)
    with pytest.raises(ValueError, match="standard"):
        P.cfc_filter(x, FS, 60, standard="J211")
    with pytest.raises(ValueError, match="1-D"):
        P.cfc_filter(np.ones((10, 2)), FS, 60)
    assert P.cfc_filter(x[:50], FS, 60, pad="none").shape == (50,)


# ---------------------------------------------------------------------------------
# Integration and crash-pulse metrics


def test_integration_is_exact_for_piecewise_linear_pulses():
    t = t_axis(0.1)
    a = -150.0 - 2000.0 * t
    np.testing.assert_allclose(P.velocity(a, FS, 15.0), 15.0 - 150.0 * t - 1000.0 * t ** 2,
                               rtol=0, atol=1e-12, err_msg="velocity of a ramp")
    np.testing.assert_allclose(P.displacement(a, FS, 15.0, 0.5),
                               0.5 + 15.0 * t - 75.0 * t ** 2 - 1000.0 / 3 * t ** 3,
                               rtol=0, atol=1e-12, err_msg="displacement of a ramp")


def test_integration_from_time_zero_with_pre_trigger_data():
    t = t_axis(0.1) - 0.0123  # t = 0 falls between samples
    a = np.where(t >= 0, -100.0, 0.0)
    v = P.velocity(a, FS, 15.0, t0=t[0])
    x = P.displacement(a, FS, 15.0, 0.0, t0=t[0])
    i = np.searchsorted(t, 0.05)
    assert v[0] == pytest.approx(15.0, abs=100.0 / FS), "pre-trigger: moving at v0"
    assert v[i] == pytest.approx(15.0 - 100.0 * t[i], abs=100.0 / FS)
    assert x[i] == pytest.approx(15.0 * t[i] - 50.0 * t[i] ** 2, abs=15.0 / FS)
    assert x[0] == pytest.approx(15.0 * t[0], rel=1e-3), "negative before impact"
    with pytest.raises(ValueError, match="time zero"):
        P.velocity(a, FS, 15.0, t0=1.0)


def test_half_sine_delta_v():
    amp, dur = 40 * G0, 0.06
    t = t_axis(0.15)
    a = np.where(t <= dur, -amp * np.sin(np.pi * t / dur), 0.0)
    assert P.delta_v(a, FS) == pytest.approx(2 * amp * dur / math.pi, rel=1e-5), "2 A T / pi"


def test_square_wave_esw_crush_and_tesw():
    d, v0 = 20 * G0, 15.6
    t = t_axis(0.12)
    a = np.full(t.size, -d)
    assert P.delta_v(a, FS) == pytest.approx(d * t[-1], rel=1e-12), "delta-V of a square wave"
    c, tm = P.dynamic_crush(a, FS, v0)
    assert tm == pytest.approx(v0 / d, rel=1e-12), "t_m = V / D"
    assert c == pytest.approx(v0 ** 2 / (2 * d), rel=1e-12), "C = V^2 / 2D"
    assert P.esw(v0, c) == pytest.approx(d, rel=1e-12), "ESW of a square wave"
    fit = P.tesw_fit(v0, c, tm)
    assert fit.e == pytest.approx(d, rel=1e-10) and abs(fit.j) < 1e-6 * d / tm, "TESW of a square"


def test_tesw_recovered_from_a_tesw_pulse():
    e, j, tm = 8 * G0, 400 * G0, 0.075  # m/s^2, m/s^3, s (t_m on the sample grid)
    v0 = e * tm + j * tm ** 2 / 2
    t = t_axis(0.15) - 0.02  # 20 ms of pre-trigger data
    a = np.where((t >= 0) & (t <= tm + 1e-12), -(e + j * t), 0.0)
    c, t_m = P.dynamic_crush(a, FS, v0, t0=t[0])
    assert t_m == pytest.approx(tm, rel=1e-9), "t_m of the TESW"
    assert c == pytest.approx(v0 * tm - e * tm ** 2 / 2 - j * tm ** 3 / 6, rel=1e-9), "crush"
    fit = P.tesw_fit(v0, c, t_m)
    assert fit.e == pytest.approx(e, rel=1e-7), "E recovered"
    assert fit.j == pytest.approx(j, rel=1e-7), "slope j recovered"
    assert fit.duration == pytest.approx(tm, rel=1e-9)
    np.testing.assert_allclose(fit.deceleration([0.0, tm, tm + 0.01]), [e, e + j * tm, 0.0],
                               rtol=1e-7)


def test_half_sine_and_sine_fits():
    amp, dur = 35 * G0, 0.07
    t = t_axis(0.12)
    a = np.where(t <= dur, -amp * np.sin(np.pi * t / dur), 0.0)
    v0 = P.delta_v(a, FS) * (1 - 1e-12)  # the pulse just stops the vehicle at t = T
    c, tm = P.dynamic_crush(a, FS, v0)
    assert c == pytest.approx(v0 * dur / 2, rel=1e-5), "half-sine stopping distance V T / 2"
    hs = P.half_sine_fit(v0, c)
    assert hs.peak == pytest.approx(amp, rel=1e-5) and hs.duration == pytest.approx(dur, rel=1e-5)
    assert hs.peak == pytest.approx(math.pi / 2 * P.esw(v0, c), rel=1e-12), "(pi/2) ESW"
    s = P.sine_fit(v0, c, tm)
    assert s.amplitude == pytest.approx(amp, rel=1e-4), "sine fit of a half-sine: amplitude"
    assert s.frequency == pytest.approx(1 / (2 * dur), rel=1e-4), "sine fit: frequency"
    # a sine pulse cut where the vehicle stops (theta = 2 rad)
    amp, w = 30 * G0, 25.0
    tm = 2.0 / w
    v0 = amp / w * (1 - math.cos(2.0))
    t = t_axis(0.2)
    a = np.where(t <= tm, -amp * np.sin(w * t), 0.0)
    c, t_m = P.dynamic_crush(a, FS, v0)
    assert t_m == pytest.approx(tm, rel=1e-4)
    s = P.sine_fit(v0, c, t_m)
    assert s.amplitude == pytest.approx(amp, rel=1e-4) and s.omega == pytest.approx(w, rel=1e-4)
    with pytest.raises(ValueError, match="ratio in"):
        P.sine_fit(10.0, 0.7, 0.1)  # C / (V t_m) = 0.7 > 2/3


def test_rebound_and_restitution():
    d, v0, k = 25 * G0, 15.0, 800  # decelerate for k samples, then free
    t = t_axis(0.2)
    a = np.where(np.arange(t.size) <= k, -d, 0.0)
    rebound = d * (k + 0.5) / FS - v0  # the interpolant ramps to zero over one sample
    assert P.rebound_velocity(a, FS, v0) == pytest.approx(rebound, rel=1e-10)
    assert P.restitution(a, FS, v0) == pytest.approx(rebound / v0, rel=1e-10)
    s = P.pulse_summary(a, FS, v0)
    assert s.peak_deceleration == d and s.rebound_velocity == pytest.approx(rebound, rel=1e-10)
    assert s.delta_v == pytest.approx(v0 + rebound, rel=1e-10), "delta-V = impact + rebound"
    assert s.crush == pytest.approx(v0 ** 2 / (2 * d), rel=1e-10)


def test_metric_bad_inputs():
    t = t_axis(0.05)
    with pytest.raises(ValueError, match="does not reach zero"):
        P.dynamic_crush(np.full(t.size, -10.0), FS, 15.0)
    with pytest.raises(ValueError, match="impact_speed"):
        P.dynamic_crush(np.full(t.size, -10.0), FS, 0.0)
    with pytest.raises(ValueError, match="time zero"):
        P.dynamic_crush(np.full(t.size, -10.0), FS, 15.0, t0=0.1)
    with pytest.raises(ValueError, match="sample 3 is inf"):
        P.delta_v(np.array([0, 1, 2, np.inf, 4.0]), FS)


# ---------------------------------------------------------------------------------
# Occupant and roadside criteria


def hic_half_sine(amp_g: float, dur: float, window: float) -> float:
    """Closed form: a symmetric window of width D gives D^-1.5 (2 A T/pi sin(pi D/2T))^2.5,
    largest at tan u = 5u/3 (u = pi D / 2T, D = 0.67 T) unless the window is shorter."""
    u_star = optimize.brentq(lambda u: math.tan(u) - 5 * u / 3, 0.5, 1.5)
    width = min(window, 2 * dur * u_star / math.pi)
    return width**-1.5 * (2 * amp_g * dur / math.pi * math.sin(math.pi * width / (2 * dur))) ** 2.5


@pytest.mark.parametrize("dur", [0.010, 0.040])
def test_hic_of_a_half_sine(dur):
    fs = 20_000.0
    amp = 80.0
    t = t_axis(0.1, fs)
    a = np.where(t <= dur, amp * G0 * np.sin(np.pi * t / dur), 0.0)
    for window, fn in ((0.015, P.hic15), (0.036, P.hic36)):
        want = hic_half_sine(amp, dur, window)
        assert fn(a, fs) == pytest.approx(want, rel=1e-3), f"HIC{window * 1e3:.0f}, T = {dur}"
    r = P.hic(a, fs, 0.015)
    assert (r.t1 + r.t2) / 2 == pytest.approx(dur / 2, abs=1 / fs), "window centred on the peak"


def test_3ms_clip_of_square_waves():
    t = t_axis(0.1)
    level = 50 * G0
    x = np.where((t >= 0.02) & (t < 0.025), level, 0.0)  # 5 ms at the level
    x = np.where((t >= 0.05) & (t < 0.052), 2 * level, x)  # plus 2 ms at twice it
    assert P.clip3ms(x, FS) == level, "cumulative: 2 ms above 2L is not enough"
    assert P.clip3ms(x, FS, cumulative=False) == level
    y = np.where((t >= 0.02) & (t < 0.023), level, 0.0)  # exactly 3 ms (30 samples)
    assert P.clip3ms(y, FS) == level
    y = np.where((t >= 0.02) & (t < 0.0229), level, 1.0)  # 2.9 ms: not exceeded for 3 ms
    assert P.clip3ms(y, FS) == 1.0
    z = np.where((t >= 0.02) & (t < 0.0215), level, 0.0)  # two separate 1.5 ms plateaus
    z = np.where((t >= 0.04) & (t < 0.0415), level, z)
    assert P.clip3ms(z, FS) == level and P.clip3ms(z, FS, cumulative=False) == 0.0


def test_3ms_clip_of_a_half_sine():
    fs, amp, dur = 100_000.0, 60 * G0, 0.03
    t = t_axis(0.05, fs)
    x = np.where(t <= dur, amp * np.sin(np.pi * t / dur), 0.0)
    assert P.clip3ms(x, fs) == pytest.approx(amp * math.cos(math.pi * 0.003 / (2 * dur)), rel=1e-4)


def test_olc_of_a_square_wave():
    """Constant vehicle deceleration D: s = D t^2/2 gives t1 = sqrt(2 * 65 mm / D); the
    restraint ends where D t2 t1 / 2 = 300 mm; OLC = D t2 / (t2 - t1)."""
    d, v0 = 8 * G0, 15.6
    t = t_axis(0.3) - 0.01
    v = np.clip(v0 - d * np.clip(t, 0, None), 0, None)
    r = P.olc(v, FS, t0=t[0])
    t1 = math.sqrt(2 * 0.065 / d)
    t2 = 0.6 / (d * t1)
    assert r.t1 == pytest.approx(t1, rel=1e-5), "t1: end of the 65 mm free flight"
    assert r.t2 == pytest.approx(t2, rel=1e-5), "t2: end of the 235 mm restraint"
    assert r.value == pytest.approx(d * t2 / (t2 - t1), rel=1e-5), "OLC"
    with pytest.raises(ValueError, match="restraint phase does not end"):
        P.olc(v[:1500], FS, t0=t[0])


def test_asi_of_constant_accelerations():
    t = t_axis(0.2)
    ax = np.where((t >= 0.05) & (t <= 0.15), -6 * G0, 0.0)
    ay = np.where((t >= 0.05) & (t <= 0.15), 4.5 * G0, 0.0)
    assert P.asi(ax, FS).value == pytest.approx(0.5, rel=1e-9), "6 g / 12 g"
    r = P.asi(ax, FS, ay)
    assert r.value == pytest.approx(math.sqrt(0.5), rel=1e-9), "sqrt((6/12)^2 + (4.5/9)^2)"
    assert 0.05 <= r.time <= 0.1


def test_thiv_and_phd_of_constant_accelerations():
    t = t_axis(0.3)
    d = 10 * G0
    r = P.thiv(np.full(t.size, -d), np.zeros(t.size), FS)
    assert r.surface == "front"
    assert r.time == pytest.approx(math.sqrt(2 * 0.6 / d), rel=1e-5), "0.6 m at D t^2 / 2"
    assert r.thiv == pytest.approx(math.sqrt(2 * 0.6 * d), rel=1e-5), "THIV = sqrt(2 D 0.6 m)"
    assert r.phd == pytest.approx(d, rel=1e-9), "PHD of a constant deceleration"
    ay = 6 * G0
    r = P.thiv(np.zeros(t.size), np.full(t.size, ay), FS)
    assert r.surface == "side" and r.thiv == pytest.approx(math.sqrt(2 * 0.3 * ay), rel=1e-5)
    with pytest.raises(ValueError, match="reaches no surface"):
        P.thiv(np.full(100, -1.0), np.zeros(100), FS)


def test_thiv_pure_yaw_moves_an_offset_head_sideways():
    """No acceleration at the CoG, constant yaw rate w: a head 0.5 m ahead of the CoG
    keeps its ground position while the vehicle turns under it; in the vehicle frame it
    moves on a circle; its speed relative to the vehicle is w * 0.5 m."""
    t = t_axis(0.5)
    w = 3.0
    r = P.thiv(np.zeros(t.size), np.zeros(t.size), FS, np.full(t.size, w),
               head_position=(0.5, 0.0))
    # lateral offset 0.5 sin(w t) reaches 0.3 m first (forward 0.5 (1 - cos) is smaller)
    assert r.surface == "side"
    assert r.time == pytest.approx(math.asin(0.3 / 0.5) / w, rel=1e-4)
    assert r.thiv == pytest.approx(w * 0.5, rel=1e-4)


# ---------------------------------------------------------------------------------
# ISO/TS 18571


def reference_curve() -> np.ndarray:
    t = t_axis(0.15)
    return -30 * G0 * np.sin(np.pi * np.clip(t - 0.01, 0, 0.09) / 0.09) ** 2 + \
        5 * G0 * np.sin(2 * np.pi * 40 * t) * (t > 0.01)


def test_iso18571_identical_curves_score_one():
    r = reference_curve()
    s = P.iso18571(r, r.copy(), FS)
    assert (s.corridor, s.phase, s.magnitude, s.slope, s.overall) == (1.0, 1.0, 1.0, 1.0, 1.0)
    assert s.shift_samples == 0 and s.grade == "excellent"


def test_iso18571_shifted_and_scaled_curves_score_lower():
    r = reference_curve()
    n = r.size
    shift = 40
    c = np.concatenate([np.zeros(shift), r[:-shift]])  # lags by 4 ms
    s = P.iso18571(r, c, FS)
    assert s.shift_samples == shift and s.shift == pytest.approx(shift / FS)
    assert s.phase == pytest.approx(1 - shift / (0.2 * n), rel=1e-12), "phase score"
    assert s.magnitude == 1.0 and s.slope == pytest.approx(1.0, abs=1e-12), "after the shift"
    assert s.corridor < 1.0 and s.overall < 1.0
    s = P.iso18571(r, 1.2 * r, FS)
    assert s.phase == 1.0
    assert s.slope == pytest.approx((2.0 - 0.2) / 2.0, rel=1e-9), "slope error 0.2 -> 0.9"
    assert s.magnitude < 1.0 and s.corridor < 1.0
    assert s.overall == pytest.approx(0.4 * s.corridor + 0.2 * (s.phase + s.magnitude + s.slope))
    assert P.iso18571(r, 2.0 * r, FS).overall < s.overall < 1.0
    assert P.iso18571(r, -r, FS).overall < 0.2
    far = np.concatenate([np.zeros(n // 4), r[:-(n // 4)]])
    assert P.iso18571(r, far, FS).phase < 0.01, "beyond 20 % of the interval: about 0"


def naive_dtw_cost(x: np.ndarray, y: np.ndarray, window: float) -> float:
    n = x.size
    radius = math.ceil(window * n)
    acc = np.full((n + 1, n + 1), np.inf)
    acc[0, 0] = 0.0
    for i in range(1, n + 1):
        for j in range(1, n + 1):
            if abs(i - j) < radius:
                acc[i, j] = (x[i - 1] - y[j - 1]) ** 2 + min(acc[i - 1, j], acc[i, j - 1],
                                                             acc[i - 1, j - 1])
    return float(acc[n, n])


def test_banded_dtw_matches_a_naive_dynamic_program():
    rng = np.random.default_rng(7)
    for n, window in ((40, 0.1), (57, 0.1), (30, 0.3)):
        x, y = np.cumsum(rng.normal(size=n)), np.cumsum(rng.normal(size=n))
        xw, yw = dtw_warp(x, y, window)
        assert float(np.sum((xw - yw) ** 2)) == pytest.approx(naive_dtw_cost(x, y, window),
                                                              rel=1e-10), f"n = {n}"


def test_iso18571_bad_inputs():
    r = reference_curve()
    with pytest.raises(ValueError, match="same time grid"):
        P.iso18571(r, r[:-1], FS)
    with pytest.raises(ValueError, match="all samples are zero"):
        P.iso18571(np.zeros(100), np.ones(100), FS)


@pytest.mark.parametrize("pad", ["odd", "even", "none"])
@pytest.mark.parametrize("cfc", [60, 180])
def test_filter_many_rows_are_the_filter_of_each_row(pad, cfc):
    # the reference: cfc_filter one record at a time; the vectorised filter runs the
    # same operations in the same order, so the rows must agree to the bit
    rng = np.random.default_rng(cfc)
    x = np.cumsum(rng.normal(size=(13, 700)), axis=1)
    many = P.cfc_filter_many(x, 10000.0, cfc, pad=pad)
    assert many.shape == x.shape
    for b, row in enumerate(x):
        one = P.cfc_filter(row, 10000.0, cfc, pad=pad)
        assert np.array_equal(many[b], one), f"row {b}: max |diff| {np.abs(many[b] - one).max()}"


def test_filter_many_refuses_what_the_filter_refuses():
    with pytest.raises(ValueError, match="too short"):
        P.cfc_filter_many(np.zeros((3, 50)), 10000.0, 60)
    bad = np.zeros((2, 500))
    bad[1, 7] = np.nan
    with pytest.raises(ValueError, match="sample 7"):
        P.cfc_filter_many(bad, 10000.0, 60)
    with pytest.raises(ValueError, match="records, samples"):
        P.cfc_filter_many(np.zeros(500), 10000.0, 60)
