"""Convergence in the cell width: every built-in 3D scene at the default cell width
(100 mm), at half of it and at a quarter, side by side.

Run it from the repository root (several minutes on a 2-core box)::

    python analysis/cell_convergence.py

For each vehicle: the resultant delta-V, the deepest cell crush (the largest dent of
any cell) and C-max (the largest of the C1..C6 residual crush profile over its damaged
rows, the maximum crush a reconstruction quotes), and their changes from the default
when the cells are halved (the issue's criterion: below 1 %) and quartered (an
estimate of the default's discretisation error against a finer outline). Writes
``analysis/report/cell_convergence.md``; with ``--flanks SLOPE`` every vehicle's
groove flanks are set to that slope (``Outline.flank_slope``) and the report is
``cell_convergence_flanks.md``.
tests/test_impact3d.py holds the scenes with flat partners to 1 %.
"""

from __future__ import annotations

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import sys  # noqa: E402
from dataclasses import replace  # noqa: E402
from pathlib import Path  # noqa: E402

from mjcrash import scenes  # noqa: E402
from mjcrash.engine import simulate  # noqa: E402
from mjcrash.metrics import metrics  # noqa: E402
from mjcrash.model import SCENARIO_TYPES_3D  # noqa: E402

#: the cell widths run, as fractions of each scene's own
FRACTIONS = (1.0, 0.5, 0.25)


def scaled(sc, fraction: float, flank_slope: float | None = None):
    """The scene with every vehicle's cells ``fraction`` as wide (and its groove flanks'
    slope ``flank_slope``, None: as they are)."""
    def narrow(v):
        slope = v.outline.flank_slope if flank_slope is None else flank_slope
        return replace(v, outline=replace(v.outline, flank_slope=slope,
                                          cell_width=fraction * v.outline.cell_width))
    if hasattr(sc, "vehicle_a"):
        return replace(sc, vehicle_a=narrow(sc.vehicle_a), vehicle_b=narrow(sc.vehicle_b))
    return replace(sc, vehicle=narrow(sc.vehicle))


def change(a: float, b: float) -> str:
    return "-" if abs(a) < 1e-3 else f"{100 * (b / a - 1):+.1f} %"


def main() -> int:
    args = sys.argv[1:]
    slope = float(args[args.index("--flanks") + 1]) if "--flanks" in args else None
    how = "" if slope is None else f" --flanks {slope:g}"
    lines = ["# Convergence in the cell width" + ("" if slope is None else
                                                  f", groove flanks of slope {slope:g}"), "",
             f"Written by `python analysis/cell_convergence.py{how}` (see its docstring): each "
             "built-in 3D scene at its cell width (100 mm in every built-in scene), at half "
             "of it and at a quarter; the changes are from the default"
             + ("." if slope is None else f"; every vehicle with groove flanks of slope "
                                           f"{slope:g} on its front and rear rows."), "",
             "| scene | vehicle | delta-V m/s at 100 / 50 / 25 mm | change at 50 | "
             "change at 25 | deepest cell mm at 100 / 50 / 25 mm | change at 50 | "
             "change at 25 | C-max mm at 100 / 50 / 25 mm | change at 50 | change at 25 |",
             "|---|---|---|---|---|---|---|---|---|---|---|"]
    for name in scenes.names():
        sc = scenes.load(name)
        if sc.kind not in SCENARIO_TYPES_3D:
            continue
        runs = [metrics(simulate(scaled(sc, f, slope))) for f in FRACTIONS]
        for vs in zip(*(r.vehicles for r in runs), strict=True):
            dv = [v.delta_v_resultant for v in vs]
            deep = [v.max_cell_crush for v in vs]
            cmax = [max((max(d.profile) for d in v.damage), default=0.0) for v in vs]
            lines.append(
                f"| {name} | {vs[0].vehicle} | {' / '.join(f'{x:.3f}' for x in dv)} | "
                f"{change(dv[0], dv[1])} | {change(dv[0], dv[2])} | "
                f"{' / '.join(f'{1e3 * x:.0f}' for x in deep)} | "
                f"{change(deep[0], deep[1])} | {change(deep[0], deep[2])} | "
                f"{' / '.join(f'{1e3 * x:.0f}' for x in cmax)} | "
                f"{change(cmax[0], cmax[1])} | {change(cmax[0], cmax[2])} |")
            sys.stdout.write(lines[-1] + "\n")
    name = "cell_convergence.md" if slope is None else "cell_convergence_flanks.md"
    out = Path(__file__).resolve().parent / "report" / name
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text("\n".join(lines) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
