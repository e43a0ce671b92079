"""NHTSA test 10146 (2018 Toyota Camry, 57 km/h full-frontal rigid barrier): the belted
multibody Hybrid III 50th on the test's own cabin pulse, calibrated on the driver and
then run, unchanged, as the front passenger.

Run: ``python analysis/occupant_10146.py [TEST_DIR] [--no-fit]`` ->
``analysis/report/occupant_10146.md``, figures ``analysis/report/occupant_10146_*.png``
and the numbers in ``analysis/report/occupant_10146.json``. ``--no-fit`` takes the
fitted parameters from that JSON instead of fitting again (a few minutes).

1. The sled pulse: the mean of the rear-seat crossmember X accelerometers (093, 094),
   CFC 60, from t = 0 (NHTSA time zero, first contact), every 0.5 ms.
2. The thorax against the 49 CFR 572.34 pendulum corridor: a 3-mass estimate (probe,
   sternum, the free upper body) with the model's chest spring, damper and sternum mass.
3. Calibration on the driver (chest X 013, chest deflection 019, both CFC 180): the
   shoulder belt's load limit, stiffness and pretensioner firing time, the airbag's
   clearance and force scale for the chest and for the head, and the knee bolster's
   force scale are fitted (a Sobol
   survey, then Powell; bounded to the ranges of production restraints) to the ISO/TS 18571 rating of chest
   X over 0-140 ms and the peaks of chest X and chest deflection, with hinge penalties
   that hold each inside its target with a margin. Targets: ISO >= 0.8, chest X peak
   within 10 %, deflection peak within 15 %. Steps 1 and 3 are the library's
   (:mod:`mjcrash.calibrate.occupant_multibody`, also ``mjcrash fit --occupant
   --multibody``).
4. Prediction: the passenger (chest X 059, deflection 065) in the mirrored seat with the
   driver's parameters, not re-tuned, as the dummy the test's header puts there
   (``OCCUPANT.02``: a Hybrid III 5th female, :func:`mjcrash.calibrate.occupant_multibody.
   test_dummy`); target: both peaks within 20 %.
5. The model's injury criteria beside the header's summary of each dummy (``OCCUPANT``
   HIC with its window, 3 ms chest clip, femur loads): summary values, not channels.
"""

from __future__ import annotations

import json
import sys
import time
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
from scipy.integrate import solve_ivp

from mjcrash.calibrate import occupant_channel
from mjcrash.calibrate.occupant_multibody import (
    BOUNDS,
    NAMES,
    SEAT_OCCLOC,
    UNITS,
    MultibodyRestraint,
    chest_deflection_channel,
    fit_multibody_occupant,
    measured_chest,
    multibody_sled,
    score_run,
    simulated_chest,
    test_dummy,
)
from mjcrash.engine.occupant_reduce import run_occupant_sled
from mjcrash.io import TestData, read_nhtsa
from mjcrash.metrics.occupant import occupant_injury
from mjcrash.model.occupant import Chest, hybrid_iii_50th
from mjcrash.model.occupant_sled import OccupantSled
from mjcrash.result import Result
from mjcrash.units import G0

ROOT = Path(__file__).resolve().parent.parent
REPORT = ROOT / "analysis" / "report"
DEFAULT_TEST = ROOT.parent / "shared" / "data" / "nhtsa" / "v10146"


#: the calibrated restraint parameters (SI): the library's
Restraint = MultibodyRestraint


def scenario(test: TestData, p: Restraint, seat: str) -> OccupantSled:
    return multibody_sled(test, p, seat)  # type: ignore[arg-type]


def measured(test: TestData, seat: str, time: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Chest X (m/s^2) and chest deflection (m, compression > 0), CFC 180, on ``time``."""
    return measured_chest(test, seat, time)  # type: ignore[arg-type]


def score(test: TestData, r: Result, seat: str) -> dict[str, float]:
    return score_run(test, r, seat).as_dict()  # type: ignore[arg-type]


def calibrate(test: TestData, start: Restraint) -> tuple[Restraint, list[dict[str, float]]]:
    """:func:`mjcrash.calibrate.occupant_multibody.fit_multibody_occupant` on the driver:
    a scrambled Sobol survey of 64 points, then Powell (120 runs each) from the 3 best;
    the runs that completed (a failed, unstable trial is not counted)."""
    fit = fit_multibody_occupant(test, seat="driver", start=start,
                                 progress=lambda m: print(f"  {m}", file=sys.stderr))
    return fit.restraint, [h for h in fit.history if "iso_chest_x" in h]


def thorax_check(chest: Chest, *, probe: float = 23.36, speed: float = 6.71,
                 upper_body: float = 30.0, skin: float = 2.0e5) -> dict[str, float]:
    """49 CFR 572.34 pendulum (23.36 kg at 22 fps) on a 3-mass estimate: probe, skin
    (a stiff jacket spring), sternum, chest spring and damper, the upper body (torso,
    head, neck, arms: about 30 kg) free. Peak probe force (N), peak deflection (m),
    hysteresis (loop area / loading area)."""
    ms, k, c = chest.sternum_mass, chest.stiffness, chest.damping

    def f(_t: float, y: np.ndarray) -> list[float]:
        xp, vp, xs, vs, xt, vt = y
        fc = max(skin * (xp - xs), 0.0)
        d = xs - xt
        fch = k * d + c * (vs - vt) + (chest.stop_stiffness * (d - chest.max_deflection)
                                       if d > chest.max_deflection else 0.0)
        return [vp, -fc / probe, vs, (fc - fch) / ms, vt, fch / upper_body]

    sol = solve_ivp(f, (0.0, 0.08), [0, speed, 0, 0, 0, 0], max_step=2e-5, rtol=1e-8)
    xp, _vp, xs, _vs, xt, _vt = sol.y
    fc = np.maximum(skin * (xp - xs), 0.0)
    d = xs - xt
    i = int(np.argmax(d))
    load = float(np.trapezoid(fc[:i + 1], d[:i + 1]))
    unload = float(-np.trapezoid(fc[i:], d[i:]))
    return {"force": float(fc.max()), "deflection": float(d.max()),
            "hysteresis": (load - unload) / load}


def _fmt(p: Restraint) -> list[str]:
    return [f"| {n} | {getattr(p, n) * UNITS[n][1]:.4g} {UNITS[n][0]} |" for n in NAMES]


def figures(test: TestData, runs: dict[str, Result]) -> list[str]:
    names = []
    channels = {seat: (occupant_channel(test, seat).number,  # type: ignore[arg-type]
                       chest_deflection_channel(test, seat).number)  # type: ignore[arg-type]
                for seat in ("driver", "passenger")}
    fig, axes = plt.subplots(2, 2, figsize=(12, 7), sharex=True)
    for col, seat in enumerate(("driver", "passenger")):
        r = runs[seat]
        sx, sd = simulated_chest(r)
        mx, md = measured(test, seat, r.time)
        t = r.time * 1e3
        ax = axes[0, col]
        ax.plot(t, mx / G0, "k", label=f"test {channels[seat][0]:03d}")
        ax.plot(t, sx / G0, "C3", label="model")
        ax.set_title(f"{seat}: chest X (CFC 180)" + (" - calibrated" if seat == "driver"
                                                     else " - predicted"))
        ax.set_ylabel("g")
        ax.legend()
        ax = axes[1, col]
        ax.plot(t, md * 1e3, "k", label=f"test {channels[seat][1]:03d}")
        ax.plot(t, sd * 1e3, "C3", label="model")
        ax.set_title(f"{seat}: chest deflection (CFC 180)")
        ax.set_ylabel("mm")
        ax.set_xlabel("time (ms)")
        ax.legend()
    fig.tight_layout()
    name = "occupant_10146_chest.png"
    fig.savefig(REPORT / name, dpi=110)
    plt.close(fig)
    names.append(name)

    fig, axes = plt.subplots(1, 2, figsize=(12, 4))
    for col, seat in enumerate(("driver", "passenger")):
        r = runs[seat]
        ax = axes[col]
        t = r.time * 1e3
        for ch, label in (("belt/shoulder/force", "shoulder belt"), ("belt/lap/force", "lap belt"),
                          ("contact/airbag/force", "airbag (chest)"),
                          ("contact/airbag_head/force", "airbag (head)"),
                          ("contact/knee_bolster/force", "knee bolster"),
                          ("contact/seat_cushion/force", "seat cushion")):
            ax.plot(t, r[ch] / 1e3, label=label)
        ax.set_title(f"{seat}: restraint forces")
        ax.set_xlabel("time (ms)")
        ax.set_ylabel("kN")
        ax.legend(fontsize=8)
    fig.tight_layout()
    name = "occupant_10146_restraints.png"
    fig.savefig(REPORT / name, dpi=110)
    plt.close(fig)
    names.append(name)

    r = runs["driver"]
    fig, ax = plt.subplots(figsize=(7, 6))
    chain = [["pelvis", "torso", "neck", "head"], ["torso", "upper_arm_l", "lower_arm_l"],
             ["pelvis", "thigh_l", "femur_l", "lower_leg_l", "foot_l"]]
    for ms, shade in ((0, "0.7"), (40, "0.5"), (70, "0.3"), (100, "C3")):
        k = round(ms * 1e-3 * r.scenario.output_rate)
        for c in chain:
            xs = [r[f"occupant/{s}/px"][k] for s in c]
            zs = [r[f"occupant/{s}/pz"][k] for s in c]
            ax.plot(xs, zs, "-o", color=shade, ms=3)
        ax.plot([r["occupant/head/x"][k]], [r["occupant/head/z"][k]], "o", color=shade, ms=12,
                mfc="none", label=f"{ms} ms")
    ax.set_aspect("equal")
    ax.set_xlabel("x (m, sled frame)")
    ax.set_ylabel("z (m)")
    ax.set_title("driver: side view (joint origins, left side)")
    ax.legend()
    fig.tight_layout()
    name = "occupant_10146_kinematics.png"
    fig.savefig(REPORT / name, dpi=110)
    plt.close(fig)
    names.append(name)
    return names


def main(argv: list[str]) -> int:
    args = [a for a in argv[1:] if not a.startswith("--")]
    folder = Path(args[0]) if args else DEFAULT_TEST
    test = read_nhtsa(folder)
    REPORT.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    start = Restraint()
    base = score(test, run_occupant_sled(scenario(test, start, "driver")), "driver")
    if "--no-fit" in argv:
        old = json.loads((REPORT / "occupant_10146.json").read_text())
        fitted = Restraint(**old["fitted"])
        history = [{}] * int(old["evaluations"])
        t_fit = float(old["fit_seconds"])
    else:
        fitted, history = calibrate(test, start)
        t_fit = time.perf_counter() - t0
    runs = {seat: run_occupant_sled(scenario(test, fitted, seat))
            for seat in ("driver", "passenger")}
    scores = {seat: score(test, runs[seat], seat) for seat in runs}
    injury = {seat: occupant_injury(runs[seat]) for seat in runs}
    thorax = thorax_check(hybrid_iii_50th().chest)  # type: ignore[arg-type]
    figs = figures(test, runs)
    dummies = {seat: test_dummy(test, seat) for seat in runs}  # type: ignore[arg-type]
    # the prediction as it was made before the header's dummy was read: the 50th male
    as_50th = score(test, run_occupant_sled(multibody_sled(
        test, fitted, "passenger", occupant=hybrid_iii_50th())), "passenger")
    header = {seat: header_injury(test, seat) for seat in runs}
    d, p = scores["driver"], scores["passenger"]
    checks = {
        "driver chest X ISO/TS 18571 >= 0.8": d["iso_chest_x"] >= 0.8,
        "driver chest X peak within 10 %": abs(d["chest_peak_error"]) <= 0.10,
        "driver chest deflection peak within 15 %": abs(d["deflection_error"]) <= 0.15,
        "passenger chest X peak within 20 %": abs(p["chest_peak_error"]) <= 0.20,
        "passenger chest deflection peak within 20 %": abs(p["deflection_error"]) <= 0.20,
    }
    numbers = {
        "test": str(folder), "fitted": {n: getattr(fitted, n) for n in NAMES},
        "start": {n: getattr(start, n) for n in NAMES}, "start_score": base,
        "scores": scores, "checks": checks, "evaluations": len(history),
        "fit_seconds": t_fit, "thorax_572_34": thorax,
        "injury": {seat: {k: v for k, v in vars(inj).items()} for seat, inj in injury.items()},
        "dummies": dummies, "header_injury": header, "passenger_as_50th": as_50th,
    }
    (REPORT / "occupant_10146.json").write_text(json.dumps(numbers, indent=2, default=float))
    lines = report_lines(numbers, figs, injury)
    (REPORT / "occupant_10146.md").write_text("\n".join(lines) + "\n")
    for what, ok in checks.items():
        print(f"{'PASS' if ok else 'MISS'}  {what}")
    return 0


def near_bounds(p: Restraint, margin: float = 0.02) -> list[str]:
    """Fitted parameters within ``margin`` of their range's ends."""
    out = []
    for name, (lo, hi) in zip(NAMES, BOUNDS, strict=False):
        u = (getattr(p, name) - lo) / (hi - lo)
        if u < margin or u > 1 - margin:
            out.append(f"{name} {'low' if u < margin else 'high'}")
    return out


def header_injury(test: TestData, seat: str) -> dict[str, float | None]:
    """The header's summary of the dummy in ``seat`` (EV5 OCCUPANT record): HIC and its
    window T1-T2 (s), the 3 ms chest clip (m/s^2) and the femur loads (N, compression
    > 0); None where the header leaves a value out (0 or blank)."""
    loc = SEAT_OCCLOC[seat]  # type: ignore[index]

    def value(field: str) -> float | None:
        text = str(test.attributes.get(f"OCCUPANT.{loc}.{field}", "")).strip()
        try:
            v = float(text)
        except ValueError:
            return None
        return v if v != 0.0 else None

    t1, t2, clip = value("T1"), value("T2"), value("CLIP3M")
    lf, rf = value("LFEM"), value("RFEM")
    return {"hic": value("HIC"), "t1": None if t1 is None else t1 * 1e-3,
            "t2": None if t2 is None else t2 * 1e-3,
            "clip3m": None if clip is None else clip * G0,
            "femur_l": None if lf is None else -lf, "femur_r": None if rf is None else -rf}


def hic_femur_line(n: dict, injury: dict) -> str:
    """The misses against the header's HIC and femur loads, as measured."""
    parts = []
    for seat in ("driver", "passenger"):
        test_hic = n["header_injury"][seat]["hic"]
        model_hic = injury[seat].hic15
        if test_hic and model_hic:
            parts.append(f"{seat} HIC15 {model_hic:.0f} against {test_hic:.0f} "
                         f"({model_hic / test_hic:.1f} x)")
    femur = []
    for seat in ("driver", "passenger"):
        for side in ("l", "r"):
            t = n["header_injury"][seat][f"femur_{side}"]
            m = injury[seat].femur.get(f"femur_{side}")
            if t and m is not None:
                femur.append(m / t)
    femur_text = ("no femur loads in the header" if not femur else
                  f"the femur loads come out at {min(femur):.2f}-{max(femur):.2f} of the "
                  "test's: this car's knee restraint is a knee airbag (header RESTRAINT "
                  "KNE), the model's a generic bolster law whose scale the fit sets from "
                  "the chest alone, and the lower legs leave the toe pan (above), so the "
                  "legs carry less of the deceleration than the dummy's did")
    return ("* **HIC and femurs (header values).** " + ("; ".join(parts) or "no HIC in the "
            "header") + ". The head meets the airbag's upper part through a law fitted to "
            "the chest channels only, so its HIC is not calibrated; " + femur_text + ".")


def header_rows(n: dict, injury: dict) -> list[str]:
    """Rows of the model's criteria beside the header's summary (n["header_injury"])."""
    def fmt(v: float | None, scale: float, digits: int) -> str:
        return "-" if v is None else f"{v * scale:.{digits}f}"

    rows = []
    for label, model_key, test_key, scale, digits in (
            ("HIC15", "hic15", "hic", 1.0, 0),
            ("chest 3 ms clip (g)", "chest_3ms", "clip3m", 1 / G0, 1),
            ("femur compression left (kN)", "femur_l", "femur_l", 1e-3, 2),
            ("femur compression right (kN)", "femur_r", "femur_r", 1e-3, 2)):
        cells = []
        for seat in ("driver", "passenger"):
            inj = injury[seat]
            mv = inj.femur.get(model_key) if model_key.startswith("femur") else \
                getattr(inj, model_key)
            if model_key == "chest_3ms" and mv is not None:
                mv = abs(mv)
            cells += [fmt(mv, scale, digits), fmt(n["header_injury"][seat][test_key], scale,
                                                  digits)]
        rows.append(f"| {label} | " + " | ".join(cells) + " |")
    return rows


def _pct(x: float) -> str:
    return f"{100 * x:+.1f} %"


def report_lines(n: dict, figs: list[str], injury: dict) -> list[str]:
    d, p = n["scores"]["driver"], n["scores"]["passenger"]
    th = n["thorax_572_34"]
    out = [
        ("# NHTSA 10146: the multibody Hybrid III, calibrated on the driver, predicting "
         "the passenger"),
        "",
        ("Generated by `analysis/occupant_10146.py` (2018 Toyota Camry, 57 km/h full "
         "frontal rigid barrier). Each occupant is the dummy the test's header puts in its "
         f"seat (driver: `{n['dummies']['driver']}`, passenger: "
         f"`{n['dummies']['passenger']}`, from `OCCUPANT.01` / `.02` DUMSIZ, "
         "`mjcrash.model.occupant`), on a sled driven by the test's cabin pulse "
         "(crossmember X 093/094 mean, CFC 60) in `frontal_interior` (seat, floor, toe "
         "pan, knee bolster, airbag, 3-point belt with retractor pretensioner and load "
         "limiter, lap pretensioner)."),
        "",
        "## Acceptance",
        "",
        "| check | result |",
        "|---|---|",
        *[f"| {k} | {'pass' if v else '**miss**'} |" for k, v in n["checks"].items()],
        "",
        "## Driver (calibrated)",
        "",
        "| quantity | model | test | error |",
        "|---|---|---|---|",
        (f"| chest X peak (g) | {d['chest_peak_sim'] / G0:.1f} at "
         f"{d['chest_peak_time_sim'] * 1e3:.0f} ms | {d['chest_peak_test'] / G0:.1f} at "
         f"{d['chest_peak_time_test'] * 1e3:.0f} ms | {_pct(d['chest_peak_error'])} |"),
        (f"| chest deflection peak (mm) | {d['deflection_sim'] * 1e3:.1f} | "
         f"{d['deflection_test'] * 1e3:.1f} | {_pct(d['deflection_error'])} |"),
        (f"| ISO/TS 18571 chest X (0-140 ms) | {d['iso_chest_x']:.3f} (corridor "
         f"{d['iso_corridor']:.2f}, phase {d['iso_phase']:.2f}, magnitude "
         f"{d['iso_magnitude']:.2f}, slope {d['iso_slope']:.2f}) | | |"),
        f"| ISO/TS 18571 chest deflection | {d['iso_deflection']:.3f} | | |",
        "",
        (f"Start (default interior): ISO {n['start_score']['iso_chest_x']:.3f}, chest peak "
         f"{_pct(n['start_score']['chest_peak_error'])}, deflection "
         f"{_pct(n['start_score']['deflection_error'])}. Fit: Sobol survey and Powell, "
         f"{n['evaluations']} runs, {n['fit_seconds']:.0f} s."),
        "",
        "| fitted parameter | value |",
        "|---|---|",
        *_fmt(Restraint(**n["fitted"])),
        "",
        (f"## Passenger (`{n['dummies']['passenger']}`, predicted with the driver's "
         "parameters)"),
        "",
        "| quantity | model | test | error |",
        "|---|---|---|---|",
        (f"| chest X peak (g) | {p['chest_peak_sim'] / G0:.1f} | {p['chest_peak_test'] / G0:.1f}"
         f" | {_pct(p['chest_peak_error'])} |"),
        (f"| chest deflection peak (mm) | {p['deflection_sim'] * 1e3:.1f} | "
         f"{p['deflection_test'] * 1e3:.1f} | {_pct(p['deflection_error'])} |"),
        f"| ISO/TS 18571 chest X | {p['iso_chest_x']:.3f} | | |",
        "",
        "## Against the header's injury summary",
        "",
        ("The EV5 header's OCCUPANT record summarises each dummy (no channels of these "
         "are in the shared data): HIC over its window T1-T2 (15 ms here: HIC15), the "
         "3 ms chest clip and the femur loads. The model's, beside them:"),
        "",
        "| quantity | driver model | driver test | passenger model | passenger test |",
        "|---|---|---|---|---|",
        *header_rows(n, injury),
        "",
        "## Injury criteria (model)",
        "",
        "| criterion | driver | passenger |",
        "|---|---|---|",
    ]
    rows = (("head resultant peak (g, CFC 1000)", "head_peak", 1 / G0),
            ("HIC15", "hic15", 1.0), ("HIC36", "hic36", 1.0),
            ("chest 3 ms clip (g, CFC 180)", "chest_3ms", 1 / G0),
            ("chest deflection (mm, CFC 180)", "chest_deflection", 1e3),
            ("pelvis resultant peak (g, CFC 1000)", "pelvis_peak", 1 / G0),
            ("head excursion (mm)", "head_excursion", 1e3),
            ("knee excursion (mm)", "knee_excursion", 1e3))
    for label, key, scale in rows:
        vals = [getattr(injury[s], key) for s in ("driver", "passenger")]
        out.append(f"| {label} | " + " | ".join(f"{v * scale:.1f}" for v in vals) + " |")
    for label, key, scale in (("femur compression (kN, CFC 600)", "femur", 1e-3),
                              ("belt force (kN, CFC 60)", "belts", 1e-3)):
        for part in injury["driver"].__dict__[key]:
            vals = [injury[s].__dict__[key][part] * scale for s in ("driver", "passenger")]
            out.append(f"| {label}: {part} | {vals[0]:.2f} | {vals[1]:.2f} |")
    out += [
        "",
        "## Thorax against 49 CFR 572.34",
        "",
        (f"Pendulum 23.36 kg at 6.71 m/s on a 3-mass estimate of the model's thorax "
         f"(skin 200 kN/m, upper body 30 kg free): peak force {th['force'] / 1e3:.2f} kN "
         f"(corridor 5.16-5.89), sternum deflection {th['deflection'] * 1e3:.1f} mm "
         f"(63.5-72.6), hysteresis {100 * th['hysteresis']:.0f} % (69-85)."),
        "",
        *[f"![{f}]({f})" for f in figs],
        "",
        "## Where it misses, and why",
        "",
        (f"* **The passenger is a smaller dummy.** The test's passenger deflects "
         f"{100 * (1 - p['deflection_test'] / d['deflection_test']):.0f} % less than its "
         "driver. The header says why: the passenger is a Hybrid III 5th female (49 kg), "
         "the driver a 50th male (78 kg). Run as the 50th male, the passenger prediction "
         f"missed its deflection by {_pct(n['passenger_as_50th']['deflection_error'])} "
         f"(chest X {_pct(n['passenger_as_50th']['chest_peak_error'])}); as the 5th "
         f"female, by {_pct(p['deflection_error'])} (chest X "
         f"{_pct(p['chest_peak_error'])}). The 5th female model is the 50th's layout "
         "with the 5th's published segment weights and lengths and stiffnesses scaled as "
         "the Hybrid III family was scaled (Mertz et al.); its thorax is not checked "
         "against its own 572.134 corridor here. The passenger's restraint keeps the "
         "driver's fitted parameters: its real airbag is dash-mounted and its belt its "
         "own, which the shared data does not describe."),
        ("* **Chest deflection after the peak.** The model's sternum returns on its spring "
         "and damper within 30 ms; the Hybrid III's ribs (steel with bonded damping "
         "material) recover slowly, and the test still shows about 10 mm at 140 ms. Hence "
         f"the low ISO rating of the deflection ({d['iso_deflection']:.2f}) while its peak "
         "matches; a slowly recovering (Maxwell) element in the thorax would address it."),
        (f"* **Timing.** The model's chest X peaks {d['chest_peak_time_sim'] * 1e3:.0f} ms, "
         f"the test's {d['chest_peak_time_test'] * 1e3:.0f} ms; the model's deceleration "
         "starts a few ms early (pretensioner and belt coupling) and ends a few ms early. "
         "Its deflection has two humps, the belt's plateau and the airbag's later peak, "
         "where the test's deflection is one broad plateau: the peaks agree in value more "
         "than in time, hence the deflection's low ISO rating."),
        ("* **Parameters on their bounds** (within 2 % of the production range): "
         + (", ".join(near_bounds(Restraint(**n["fitted"]))) or "none")
         + ". A fitted value on a bound means the fit wanted to go further; the airbag "
         "and knee bolster laws are generic tables scaled as a whole, so their shape, not "
         "only their level, is a likely cause."),
        ("* **Legs and pelvis.** The pelvis sinks about 80 mm into the seat under the lap "
         "belt's downward pull (gravity is off, so it starts unloaded; the seat pan and "
         "anti-submarining ramp are folded into the foam's stiffening), and after about "
         "70 ms the lower legs swing forward and up off the toe pan (kinematics figure): "
         "the model has no pedal or footwell wall ahead of the feet, a regularised foot "
         "friction, and no constant-torque friction in the knees as the dummy's joints "
         "have. The knee bolster still loads the knees (femur forces in the table)."),
        hic_femur_line(n, injury),
        ("* **Head, femurs, belts.** Only the header's summary values (table above) check "
         "HIC and the femur loads; the shared data holds no head, femur or belt channel, "
         "so their histories and the excursions are the model's alone. The seat is frictional "
         "foam over a stiffening seat pan, gravity is off (the occupant starts unloaded on "
         "its seat), and the lap belt's downward pull loads the cushion heavily: the seat "
         "cushion force in the restraint plot is likely too high."),
        "",
    ]
    return out


if __name__ == "__main__":
    sys.exit(main(sys.argv))
