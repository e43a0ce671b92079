"""small_overlap_64kph with and without the front wheel lumps: delta-V, yaw, peak pulse
and the CPU time of building and running (time.process_time, best of 5).

Run it from the repository root (half a minute)::

    python analysis/wheel_small_overlap.py

It prints a table and writes it to ``analysis/report/wheel_small_overlap.md``.
"""

from __future__ import annotations

import math
import sys
import time
from dataclasses import replace
from pathlib import Path

from mjcrash import scenes
from mjcrash.engine import build, simulate
from mjcrash.metrics import metrics

G0 = 9.80665
REPORT = Path(__file__).resolve().parent / "report" / "wheel_small_overlap.md"


def best(f, n: int = 5) -> float:
    times = []
    for _ in range(n):
        t0 = time.process_time()
        f()
        times.append(time.process_time() - t0)
    return min(times)


def main() -> None:
    on = scenes.load("small_overlap_64kph")
    off = replace(on, vehicle=replace(on.vehicle, wheel=None))
    lines = ["# small_overlap_64kph with and without the front wheel lumps", "",
             "Written by `python analysis/wheel_small_overlap.py` (CPU times: "
             "time.process_time, best of 5, on a shared 2-core machine).", "",
             "| | wheels | no wheels |", "|---|---|---|"]
    rows: dict[str, list[str]] = {}
    for sc in (on, off):
        r = simulate(sc)
        m = metrics(r).vehicles[0]
        dvx, dvy = r["car/body/delta_v_x"][-1], r["car/body/delta_v_y"][-1]
        values = {
            "delta-V x (J211, m/s)": f"{dvx:.3f}",
            "delta-V y (J211, m/s)": f"{dvy:.3f}",
            "delta-V resultant (m/s)": f"{math.hypot(dvx, dvy):.3f}",
            "delta-V (metrics, m/s)": f"{m.delta_v:.3f}",
            "yaw at 200 ms (deg)": f"{math.degrees(r['car/body/yaw'][-1]):.2f}",
            "peak yaw rate (deg/s)": f"{math.degrees(m.peak_yaw_rate):.1f}",
            "peak a_x raw (g)": f"{-r['car/body/a_x'].min() / G0:.1f}",
            "peak deceleration (metrics, g)": f"{m.peak_deceleration / G0:.1f}",
            "peak deceleration CFC 60 (metrics, g)": f"{m.peak_deceleration_cfc60 / G0:.1f}"
            if m.peak_deceleration_cfc60 is not None else "-",
            "max front crush (m)": f"{max(m.crush_profile):.3f}",
            "left wheel travel (m)": f"{r['car/wheel0/travel'].max():.3f}"
            if "car/wheel0/travel" in r.channels else "-",
            "left wheel peak force (kN)": f"{r['car/wheel0/stop/force'].max() / 1e3:.0f}"
            if "car/wheel0/travel" in r.channels else "-",
            "energy error": f"{r.energy_error:.2e}",
            "timestep (s)": f"{r.timestep:g}",
            "build CPU (s)": f"{best(lambda sc=sc: build(sc)):.3f}",
            "simulate CPU (s)": f"{best(lambda sc=sc: simulate(sc)):.3f}",
        }
        for k, v in values.items():
            rows.setdefault(k, []).append(v)
    lines += [f"| {k} | {a} | {b} |" for k, (a, b) in rows.items()]
    sys.stdout.write("\n".join(lines) + "\n")
    REPORT.parent.mkdir(parents=True, exist_ok=True)
    REPORT.write_text("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
