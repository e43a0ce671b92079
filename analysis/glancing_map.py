"""Glancing map: from full engagement to sideswipe over overlap and angle (car to car).

Run it from the repository root (a few minutes on a 2-core box)::

    python analysis/glancing_map.py

Two of the built-in mid-size cars (car_to_car_offset_50kph's) head-on at 56 km/h each,
b overlapping a given share of a's width on a's left and turned by a given angle so that
its path leaves a's (b's heading 180 deg - angle). For each case: the engagement, the
share of the closing speed along a's axis that the impact removes (1: the fronts lock
and stop, above 1 with rebound, near 0: the cars slide past each other), both cars'
delta-V and the deepest crush. Every case runs four times (VARIANTS): as the cars are
(square corners, no groove flanks: the model's defaults); with groove flanks on their
front and rear rows (``Outline.flank_slope`` = FLANK_SLOPE,
:mod:`mjcrash.engine.vehicle3d`), which let a corner plough along a row where without
them it catches on the next cell's end; and with flanks and rounded corners
(``Outline.corner_radius`` = CORNER_RADIUS, an estimate of a mid-size car's plan-view
bumper corner), whose arcs push a partner's corner sideways; and with those and beams on
every row (``BEAM_SHEAR``, :mod:`mjcrash.model.beam`), which couple each row's cells
laterally. Writes
``analysis/report/glancing_map.md`` (the table) and ``analysis/report/glancing_map.png``
(the engagement maps and the striker's delta-V over overlap, one line per angle). A case
whose run fails its energy check is run again at half the step, as the check's message
advises, and the table's last column gives the step each case ran at (a locked contact
letting go at once can put more than 0.5 % of the energy into the trapezoid rule's error
at the default step).
tests/test_impact3d.py checks three points of the map without flanks,
tests/engine/test_flanks.py the oblique scene with them, tests/engine/test_corners.py
the 5 % head-on case with rounded corners.
"""

from __future__ import annotations

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import math  # noqa: E402
import sys  # noqa: E402
import time  # noqa: E402
from dataclasses import replace  # noqa: E402
from pathlib import Path  # noqa: E402

import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from mjcrash import scenes  # noqa: E402
from mjcrash.engine import SimulationError, build, simulate  # noqa: E402
from mjcrash.metrics import metrics  # noqa: E402
from mjcrash.model import BumperBeam, VehicleImpact3D  # noqa: E402

OVERLAPS = (0.05, 0.10, 0.20, 0.30, 0.40, 0.50)
ANGLES = (0.0, 5.0, 10.0, 15.0, 20.0, 30.0)
SPEED = 56 / 3.6
#: the groove flanks' slope (oblique_low_overlap_56kph's)
FLANK_SLOPE = 0.25
#: m, the rounded corners' radius of the third variant
CORNER_RADIUS = 0.3
#: N, the beams' shear stiffness of the fourth variant (mjcrash.model.beam)
BEAM_SHEAR = 9.0e4
#: (label, flank slope, corner radius m, beam shear stiffness N) of each run of every case
VARIANTS = (("square, no flanks", 0.0, 0.0, 0.0), ("square, flanks", FLANK_SLOPE, 0.0, 0.0),
            ("rounded, flanks", FLANK_SLOPE, CORNER_RADIUS, 0.0),
            ("rounded, flanks, beams", FLANK_SLOPE, CORNER_RADIUS, BEAM_SHEAR))


def world(r, name: str, k: int) -> np.ndarray:
    vx, vy, psi = r[f"{name}/body/v_x"][k], r[f"{name}/body/v_y"][k], r[f"{name}/body/heading"][k]
    c, s = math.cos(psi), math.sin(psi)
    return np.array([vx * c + vy * s, vx * s - vy * c])


def shaped(v, slope: float, radius: float, shear: float = 0.0):
    out = replace(v, outline=replace(v.outline, flank_slope=slope, corner_radius=radius))
    if shear > 0.0:
        beam = BumperBeam(shear_stiffness=shear)
        out = replace(out, beam=beam, rear_beam=beam, side_beam=beam)
    return out


def case(overlap: float, angle_deg: float, variant: tuple[str, float, float, float]) -> dict:
    base = scenes.load("car_to_car_offset_50kph")
    _, slope, radius, shear = variant
    sc = VehicleImpact3D(vehicle_a=shaped(base.vehicle_a, slope, radius, shear),
                         vehicle_b=shaped(base.vehicle_b, slope, radius, shear), speed_a=SPEED,
                         speed_b=SPEED, impact_angle=-math.radians(angle_deg), overlap=overlap,
                         duration=0.12, ground_friction=0.7, contact_friction=0.3)
    try:
        r = simulate(sc)
    except SimulationError:  # as its message says: at a shorter step (the table says so)
        r = simulate(replace(sc, timestep=0.5 * build(sc).timestep))
    m = metrics(r)
    a, b = m.vehicles
    rel0 = world(r, "car", 0)[0] - world(r, "other", 0)[0]
    rel1 = world(r, "car", -1)[0] - world(r, "other", -1)[0]
    return dict(overlap=overlap, angle=angle_deg, variant=variant[0],
                engagement=1.0 - rel1 / rel0,
                dv_a=a.delta_v_resultant, dv_b=b.delta_v_resultant,
                crush_a=a.max_cell_crush, crush_b=b.max_cell_crush,
                separation=a.separation_time, yaw_a=math.degrees(a.yaw_end), step=r.timestep)


def engagement_map(ax, rows: list[dict], title: str, vmax: float):
    grid = np.array([[next(x["engagement"] for x in rows if x["overlap"] == o and x["angle"] == g)
                      for o in OVERLAPS] for g in ANGLES])
    im = ax.imshow(grid, origin="lower", aspect="auto", cmap="viridis", vmin=0.0, vmax=vmax,
                   extent=(0, len(OVERLAPS), 0, len(ANGLES)))
    ax.set_xticks(np.arange(len(OVERLAPS)) + 0.5, [f"{100 * o:.0f}" for o in OVERLAPS])
    ax.set_yticks(np.arange(len(ANGLES)) + 0.5, [f"{g:.0f}" for g in ANGLES])
    for i in range(len(ANGLES)):
        for j in range(len(OVERLAPS)):
            ax.text(j + 0.5, i + 0.5, f"{grid[i, j]:.2f}", ha="center", va="center",
                    color="w" if grid[i, j] < 0.6 else "k", fontsize=8)
    ax.set_xlabel("overlap (% of a's width)")
    ax.set_ylabel("angle off head-on, paths diverging (deg)")
    ax.set_title(title, fontsize=10)
    return im


def main() -> int:
    started = time.perf_counter()
    rows = [case(o, g, v) for v in VARIANTS for g in ANGLES for o in OVERLAPS]
    groups = [[x for x in rows if x["variant"] == v[0]] for v in VARIANTS]
    out = Path(__file__).resolve().parent / "report"
    out.mkdir(parents=True, exist_ok=True)
    fig, axes = plt.subplots(1, len(VARIANTS) + 1, figsize=(5.2 * (len(VARIANTS) + 1), 4.4))
    vmax = max(1.2, max(x["engagement"] for x in rows))
    for ax, (label, slope, radius, shear), group in zip(axes, VARIANTS, groups, strict=False):
        beams = f", beams {shear / 1e3:g} kN" if shear else ""
        im = engagement_map(ax, group, f"engagement: {label}\n(slope {slope:g}, corner "
                            f"radius {radius:g} m{beams})", vmax)
    fig.colorbar(im, ax=list(axes[:-1]), label="share of the closing speed removed")
    right = axes[-1]
    styles = (":", "--", "-.", "-")
    for k, g in enumerate(ANGLES):
        for group, style in zip(groups, styles, strict=True):
            dv = [next(x["dv_a"] for x in group if x["overlap"] == o and x["angle"] == g)
                  for o in OVERLAPS]
            right.plot([100 * o for o in OVERLAPS], [3.6 * v for v in dv], marker="o",
                       linestyle=style, color=f"C{k}",
                       label=f"{g:.0f} deg" if style == "-" else None)
    right.set_xlabel("overlap (% of a's width)")
    right.set_ylabel("striker's delta-V (km/h)")
    right.set_title("striker's delta-V, two mid-size cars at 56 km/h\n(dotted: square, no "
                    "flanks; dashed: flanks; dash-dot: rounded, flanks; solid: and beams)",
                    fontsize=9)
    right.legend(fontsize=8)
    right.grid(alpha=0.3)
    fig.savefig(out / "glancing_map.png", dpi=110, bbox_inches="tight")
    lines = [
        "# Glancing map: full engagement to sideswipe",
        "",
        "Written by `python analysis/glancing_map.py` (see its docstring). Two mid-size "
        "cars at 56 km/h each; b overlaps a's left by the overlap and is turned by the "
        "angle so that its path leaves a's; each case as the cars are (square corners, no "
        f"groove flanks), with flanks (slope {FLANK_SLOPE:g}), with flanks and rounded "
        f"corners (radius {CORNER_RADIUS:g} m), and with those and beams on every row "
        f"(shear stiffness {BEAM_SHEAR / 1e3:g} kN, `mjcrash.model.beam`).",
        "",
        "![engagement map](glancing_map.png)",
        "",
        "| outline | overlap | angle | engagement | delta-V a km/h | delta-V b km/h "
        "| deepest crush a mm | deepest crush b mm | separation ms | yaw a deg | step us |",
        "|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for x in rows:
        sep = "-" if x["separation"] is None else f"{1e3 * x['separation']:.0f}"
        lines.append(f"| {x['variant']} | {100 * x['overlap']:.0f} % | "
                     f"{x['angle']:.0f} deg | "
                     f"{x['engagement']:.3f} | {3.6 * x['dv_a']:.1f} | {3.6 * x['dv_b']:.1f} | "
                     f"{1e3 * x['crush_a']:.0f} | {1e3 * x['crush_b']:.0f} | {sep} | "
                     f"{x['yaw_a']:.1f} | {1e6 * x['step']:.0f} |")
    lines += ["", f"{len(rows)} runs, {time.perf_counter() - started:.0f} s wall time on a "
              "shared machine."]
    (out / "glancing_map.md").write_text("\n".join(lines) + "\n")
    sys.stdout.write("\n".join(lines) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
