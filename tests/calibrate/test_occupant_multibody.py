"""mjcrash.calibrate.occupant_multibody: the multibody occupant's restraint fit, its
scoring, its occupant scene, and ``mjcrash fit --occupant --multibody``."""

from __future__ import annotations

import math

import numpy as np
import pytest

from mjcrash import cli, pulse
from mjcrash.calibrate import occupant_multibody as OM
from mjcrash.io import scenefile
from mjcrash.model.occupant import hybrid_iii_50th
from mjcrash.model.occupant_sled import AIRBAG, OccupantSled, frontal_interior
from mjcrash.model.restraint import Retractor

FS = 10_000.0
T = np.arange(0, 2001) / FS  # 0-200 ms


def _chest() -> tuple[np.ndarray, np.ndarray]:
    """A 300 m/s^2, 100 ms half-sine chest deceleration (peak at 50 ms) and a 20 mm
    deflection hump (peak at 60 ms), both zero after."""
    x = np.where(T <= 0.1, -300.0 * np.sin(np.pi * T / 0.1), 0.0)
    d = np.where(T <= 0.12, 0.02 * np.sin(np.pi * T / 0.12), 0.0)
    return x, d


def test_identical_signals_score_one_and_no_peak_error() -> None:
    x, d = _chest()
    s = OM.chest_score(T, FS, x, d, x, d)
    for name in ("iso_chest_x", "iso_corridor", "iso_phase", "iso_magnitude", "iso_slope",
                 "iso_deflection"):
        assert getattr(s, name) == pytest.approx(1.0, abs=1e-12), name
    assert s.chest_peak_error == 0.0 and s.deflection_error == 0.0
    assert s.chest_peak_sim == s.chest_peak_test == pytest.approx(300.0, rel=1e-12)
    assert s.chest_peak_time_test == pytest.approx(0.05, abs=1e-12)
    assert s.deflection_test == pytest.approx(0.02, rel=1e-12)
    assert OM.objective(s) == pytest.approx(0.0, abs=1e-12)


def test_scaled_signals_against_a_hand_computation() -> None:
    """Model chest X 10 % high, deflection 10 % low, a spike after the 140 ms window:
    peak errors +10 % / -10 %; ISO corridor, phase and slope by hand (the difference
    is 0.1 |r|: inside the 5 % inner corridor where |r| <= 150, else
    ((150 - 0.1 |r|) / (150 - 15))^2; no shift; slopes 10 % off: (2 - 0.1) / 2) and the
    objective's terms and hinges."""
    x, d = _chest()
    mx = 1.1 * x
    mx[T > 0.15] = -5000.0  # outside the window: must not count
    s = OM.chest_score(T, FS, mx, 0.9 * d, x, d)
    assert s.chest_peak_error == pytest.approx(0.10, abs=1e-12)
    assert s.deflection_error == pytest.approx(-0.10, abs=1e-12)
    assert s.chest_peak_sim == pytest.approx(330.0, rel=1e-12)
    assert s.chest_peak_time_sim == pytest.approx(0.05, abs=1e-12)
    w = T <= 0.14
    r = np.abs(x[w])
    inner, outer = 0.05 * 300.0, 0.5 * 300.0
    z = np.where(0.1 * r <= inner, 1.0, ((outer - 0.1 * r) / (outer - inner)) ** 2)
    assert s.iso_corridor == pytest.approx(float(z.mean()), rel=1e-9)
    assert s.iso_phase == 1.0
    assert s.iso_slope == pytest.approx(0.95, rel=1e-9)
    # magnitude: DTW warps the curves onto each other, so the error falls below the
    # unwarped 10 % (0.8); not a number to compute by hand
    assert 0.8 <= s.iso_magnitude < 1.0
    assert s.iso_chest_x == pytest.approx(pulse.iso18571(x[w], 1.1 * x[w], FS).overall,
                                          rel=1e-12)
    e_x, e_d = 0.10, 0.10  # hinges: ISO under 0.82?, |e_x| - 0.07, |e_d| - 0.10
    hand = ((1 - s.iso_chest_x) + e_x + e_d + 0.25 * (1 - s.iso_deflection)
            + 5 * (max(0.0, 0.82 - s.iso_chest_x) + (e_x - 0.07) + 0.0))
    assert OM.objective(s) == pytest.approx(hand, rel=1e-9)


def test_search_sizes_stay_in_the_budget() -> None:
    assert OM.search_sizes(None) == (64, 3, 120) == OM.search_sizes(425)
    for n in range(1, 600):
        survey, starts, each = OM.search_sizes(n)
        assert 1 + survey + starts * each <= n
        assert survey == 0 or survey & (survey - 1) == 0  # a power of two (Sobol)
    with pytest.raises(ValueError, match="budget"):
        OM.search_sizes(0)


def test_interior_options_state_the_restraint() -> None:
    """The new frontal_interior options are the explicit retractors and scaled laws; the
    short scene form reads them with units; an explicit retractor beside them is refused."""
    occ = hybrid_iii_50th()
    assert frontal_interior(occ, load_limit=4500.0, fire_time=0.012, airbag_scale=1.0,
                            knee_bolster_scale=1.0, head_airbag_scale=1.0) == \
        frontal_interior(occ)
    a = frontal_interior(occ, airbag_scale=2.0)
    b = frontal_interior(occ, airbag=AIRBAG.scaled(force=2.0))
    assert a == b
    with pytest.raises(ValueError, match="retractor"):
        frontal_interior(occ, retractor=Retractor(slack=0.01), load_limit=5000.0)
    with pytest.raises(ValueError, match="lap_retractor"):
        frontal_interior(occ, lap_retractor=Retractor(slack=0.01), fire_time=0.015)
    text = """
[scenario]
type = "occupant_sled"
duration = "100 ms"
[interior]
preset = "passenger"
load_limit = "5 kN"
fire_time = "15 ms"
airbag_scale = 2.0
[pulse]
type = "halfsine"
peak = "25 g"
duration = "100 ms"
"""
    sc = scenefile.loads(text)
    assert isinstance(sc, OccupantSled)
    assert sc.interior == frontal_interior(occ, outboard="right", load_limit=5000.0,
                                           fire_time=0.015, airbag_scale=2.0)
    shoulder = {b.name: b for b in sc.interior.belts}["shoulder"]
    assert shoulder.retractor.load_limiter.force == 5000.0
    assert shoulder.retractor.pretensioner.fire_time == pytest.approx(0.015)


@pytest.fixture(scope="module")
def tiny(nhtsa):
    """A fit of 8 runs on NHTSA 10146's driver (a few seconds)."""
    return OM.fit_multibody_occupant(nhtsa, budget=8)


def test_tiny_fit_stays_in_bounds_and_beats_its_start(nhtsa, tiny) -> None:
    from mjcrash.engine.occupant_reduce import run_occupant_sled

    fit = tiny
    assert fit.evaluations == len(fit.history) <= 8
    assert fit.restraint.outside_bounds() == []
    assert fit.chest_channels == (13, 19) and fit.pulse_channels == (93, 94)
    # the start's score, computed independently with the same scoring
    start = OM.MultibodyRestraint()
    r0 = run_occupant_sled(OM.multibody_sled(nhtsa, start, "driver"))
    s0 = OM.score_run(nhtsa, r0, "driver")
    assert fit.start_score.as_dict() == pytest.approx(s0.as_dict(), rel=1e-12)
    assert fit.value <= OM.objective(s0)
    # the score reported is the fitted parameters' own
    r = run_occupant_sled(OM.multibody_sled(nhtsa, fit.restraint, "driver"))
    assert OM.objective(OM.score_run(nhtsa, r, "driver")) == pytest.approx(fit.value,
                                                                           rel=1e-12)
    assert OM.objective(fit.score) == pytest.approx(fit.value, rel=1e-12)
    assert math.isfinite(fit.score.iso_chest_x)


def test_occupant_scene_reads_back_to_the_fitted_interior(tmp_path, tiny) -> None:
    path = tmp_path / "fitted_occupant.toml"
    OM.write_occupant_scene(tiny, path, ["a header line"])
    text = path.read_text()
    assert text.startswith("# a header line\n") and 'preset = "driver"' in text
    sc = scenefile.load(path)
    assert isinstance(sc, OccupantSled)
    assert sc.interior == OM.multibody_interior(tiny.restraint, "driver")
    assert sc.pulse == tiny.scenario.pulse and sc == tiny.scenario
    # an occupant that is no built-in model cannot be named in the short form
    from dataclasses import replace

    from mjcrash.model.occupant import with_chest

    odd = replace(tiny, scenario=replace(tiny.scenario,
                                         occupant=with_chest(hybrid_iii_50th(), stiffness=1e4)))
    with pytest.raises(ValueError, match=r"occupant 'hybrid3_50m': the short occupant scene "
                                         r"form names a built-in model"):
        OM.write_occupant_scene(odd, tmp_path / "odd.toml")
    assert not (tmp_path / "odd.toml").exists(), "nothing written"


def test_cli_refuses_multibody_without_occupant(tmp_path, capsys) -> None:
    out = tmp_path / "scene.toml"
    assert cli.main(["fit", str(tmp_path), "--out", str(out), "--multibody"]) == 2
    err = capsys.readouterr().err
    assert "--multibody" in err and "--occupant" in err
    assert not out.exists()
    with pytest.raises(ValueError, match="occupant"):
        from mjcrash.calibrate import fit_command

        fit_command(tmp_path, out, multibody=True)


def test_cli_fits_and_writes_the_occupant_scene(tmp_path, capsys, nhtsa) -> None:
    from shared_data import NHTSA_10146

    out = tmp_path / "scene.toml"
    assert cli.main(["fit", str(NHTSA_10146), "--out", str(out), "--occupant",
                     "--multibody", "--budget", "3"]) == 0
    captured = capsys.readouterr()
    occ = tmp_path / "scene_occupant.toml"
    assert f"wrote {occ}" in captured.out
    assert "load_limit" in captured.out and "kN" in captured.out
    assert "fitted: chest X ISO/TS 18571" in captured.out and "%" in captured.out
    assert "multibody driver" in captured.err  # progress lines on stderr
    sc = scenefile.load(occ)
    assert isinstance(sc, OccupantSled) and sc.duration == pytest.approx(0.14)
    # the vehicle scene has no 1-D occupant: the multibody one replaces it
    assert scenefile.load(out).kind == "rigid_barrier"


def test_test_dummy_reads_the_header(nhtsa) -> None:
    """NHTSA 10146 seats a Hybrid III 50th male driver and a 5th female passenger
    (OCCUPANT DUMSIZ 50 and 05); multibody_sled puts each seat's own dummy in it."""
    assert OM.test_dummy(nhtsa, "driver") == "hybrid_iii_50th"
    assert OM.test_dummy(nhtsa, "passenger") == "hybrid_iii_5th"
    sled = OM.multibody_sled(nhtsa, OM.MultibodyRestraint(), "passenger")
    assert sled.occupant.name == "hybrid3_05f"
    assert sled.occupant.mass == pytest.approx(108.03 * 0.45359237, rel=1e-12)


def test_test_dummy_refuses_a_dummy_it_has_no_model_of(nhtsa) -> None:
    from dataclasses import replace

    attrs = dict(nhtsa.attributes)
    attrs["OCCUPANT.02.DUMSIZ"] = "95"
    other = replace(nhtsa, attributes=attrs)
    with pytest.raises(ValueError, match=r"OCCUPANT\.02 \(the passenger\) is OCCTYP = 'H3', "
                                         r"DUMSIZ = '95'.*DUMSIZ 50 or 05 only"):
        OM.test_dummy(other, "passenger")
    bare = replace(nhtsa, attributes={k: v for k, v in attrs.items()
                                      if not k.startswith("OCCUPANT.")})
    assert OM.test_dummy(bare, "passenger") == "hybrid_iii_50th", "no record: the 50th"
