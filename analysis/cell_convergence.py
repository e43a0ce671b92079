"""Convergence in the cell width: every built-in 3D scene at the default cell width
(100 mm), at half of it and at a quarter, side by side. A deformable barrier's face
strips are the other side of the same interface, so they are refined with the cells
(``segments`` halved in width with them, at most 40): refining the cells alone leaves
the interface as coarse as the face (measured on ``moderate_overlap_64kph``: the
deepest cell grows 17 % at 50 mm cells against a 10-strip face, 0.4 % with 20 strips).

Run it from the repository root (several minutes on a 2-core box)::

    python analysis/cell_convergence.py

For each vehicle: the resultant delta-V, the deepest cell crush (the largest dent of
any cell) and C-max (the largest of the C1..C6 residual crush profile over its damaged
rows, the maximum crush a reconstruction quotes), and their changes from the default
when the cells are halved (the issue's criterion: below 1 %) and quartered (an
estimate of the default's discretisation error against a finer outline). Writes
``analysis/report/cell_convergence.md``; with ``--flanks SLOPE`` every vehicle's
groove flanks are set to that slope (``Outline.flank_slope``) and the report is
``cell_convergence_flanks.md``; with ``--beam N`` every vehicle gets beams of shear
stiffness N on every row (front, rear, sides: :mod:`mjcrash.model.beam`) and the report is
``cell_convergence_beam.md``.
tests/test_impact3d.py holds the scenes with flat partners to 1 %.
"""

from __future__ import annotations

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import sys  # noqa: E402
from dataclasses import replace  # noqa: E402
from pathlib import Path  # noqa: E402

from mjcrash import scenes  # noqa: E402
from mjcrash.engine import simulate, vehicle3d  # noqa: E402
from mjcrash.metrics import metrics  # noqa: E402
from mjcrash.model import SCENARIO_TYPES_3D, BumperBeam, DeformableBarrier  # noqa: E402

#: the cell widths run, as fractions of each scene's own
FRACTIONS = (1.0, 0.5, 0.25)
#: the most face strips a deformable barrier takes (DeformableBarrier.segments)
MAX_SEGMENTS = 40
#: the scene whose interface the report's last section measures
INTERFACE_SCENE = "rear_end_50kph"
#: m, the capsule radius of that section's thin-capsule variant (the builder's radius
#: at 25 mm cells, half the cell width)
THIN_CAPSULE = 0.0125


def scaled(sc, fraction: float, flank_slope: float | None = None,
           beam_shear: float | None = None):
    """The scene with every vehicle's cells ``fraction`` as wide, and a deformable
    barrier's face strips with them (groove flanks' slope ``flank_slope``, None: as they
    are; with ``beam_shear`` N, beams of that shear stiffness on every row,
    :mod:`mjcrash.model.beam`)."""
    def narrow(v):
        slope = v.outline.flank_slope if flank_slope is None else flank_slope
        out = replace(v, outline=replace(v.outline, flank_slope=slope,
                                         cell_width=fraction * v.outline.cell_width))
        if beam_shear is not None:
            beam = BumperBeam(shear_stiffness=beam_shear)
            out = replace(out, beam=beam, rear_beam=beam, side_beam=beam)
        return out
    if hasattr(sc, "vehicle_a"):
        return replace(sc, vehicle_a=narrow(sc.vehicle_a), vehicle_b=narrow(sc.vehicle_b))
    barrier = sc.barrier
    if isinstance(barrier, DeformableBarrier):  # its face strips are refined with the cells
        barrier = replace(barrier, segments=min(MAX_SEGMENTS,
                                                round(barrier.segments / fraction)))
    return replace(sc, vehicle=narrow(sc.vehicle), barrier=barrier)


def cell_force_per_width(result, vehicle: str, cell) -> float:
    """N/m, the peak over the run of the summed force of a cell's laws over its width."""
    prefix = f"{vehicle}/{cell.name}/"
    total = sum(v for k, v in result.channels.items()
                if k.startswith(prefix) and k.endswith("/force"))
    return float(max(total)) / cell.width


def struck_deepest(sc, fraction: float) -> float:
    """m, the deepest crush of the struck car's rear cells (rear_end_50kph)."""
    narrow = scaled(sc, fraction)
    r = simulate(narrow)
    b = narrow.vehicle_b
    return max(float(r.channels[f"{b.name}/{c.name}/crush"].max()) for c in b.row("rear"))


def interface_section() -> list[str]:
    """Where the crush's dependence on the cell width comes from, measured on
    rear_end_50kph: the force per width of the striker's cell at its left rail's centre
    against the struck cell facing it (a load that crosses the interface one to one
    gives the same on both), and the struck rear's deepest crush with the rails' edges
    on cell boundaries and with thinner capsules."""
    sc = scenes.load(INTERFACE_SCENE)
    a, b = sc.vehicle_a, sc.vehicle_b
    rail = 0.5 * (a.path_edges[-3] + a.path_edges[-2])  # the left rail's centre
    out = ["", f"## Where it comes from: the interface ({INTERFACE_SCENE})", "",
           "Peak force per width over the run of the striker's front cell at the centre of "
           f"its left rail (y = {1e3 * rail:.0f} mm) and of the struck car's rear cell "
           "facing it; a load that crossed the interface cell to cell would give the same "
           "on both sides.", "",
           "| cells mm | striker kN/m | struck kN/m | struck / striker | striker crush mm | "
           "struck crush mm |", "|---|---|---|---|---|---|"]
    for f in FRACTIONS:
        s = scaled(sc, f)
        r = simulate(s)
        fa = min(s.vehicle_a.row("front"), key=lambda c: abs(c.station - rail))
        fb = min(s.vehicle_b.row("rear"), key=lambda c: abs(c.station - rail))
        pa = cell_force_per_width(r, a.name, fa)
        pb = cell_force_per_width(r, b.name, fb)
        ca = float(r.channels[f"{a.name}/{fa.name}/crush"].max())
        cb = float(r.channels[f"{b.name}/{fb.name}/crush"].max())
        out.append(f"| {1e3 * fa.width:.0f} | {pa / 1e3:.0f} | {pb / 1e3:.0f} | "
                   f"{pb / pa:.2f} | {1e3 * ca:.0f} | {1e3 * cb:.0f} |")
        sys.stdout.write(out[-1] + "\n")
    edges = (-0.9, -0.6, -0.4, 0.4, 0.6, 0.9)
    aligned = replace(sc, vehicle_a=_on_edges(a, edges), vehicle_b=_on_edges(b, edges))
    out += ["", "The struck rear's deepest cell (mm) at 100 / 50 / 25 mm cells, as built and "
            "in two variants that remove a suspect:", "",
            "| variant | deepest struck cell mm | change at 50 | change at 25 |",
            "|---|---|---|---|"]
    variants = [("as built", sc, None),
                ("rails' edges on cell boundaries (both cars 1.8 m wide, paths at "
                 "+-400 / 600 / 900 mm)", aligned, None),
                (f"capsules {1e3 * THIN_CAPSULE:.1f} mm in radius at every width", sc,
                 THIN_CAPSULE)]
    for label, scene, radius in variants:
        kept = vehicle3d.CAPSULE_RADIUS
        try:
            if radius is not None:
                vehicle3d.CAPSULE_RADIUS = radius  # the builder's capsule radius (a probe)
            deep = [struck_deepest(scene, f) for f in FRACTIONS]
        finally:
            vehicle3d.CAPSULE_RADIUS = kept
        out.append(f"| {label} | {' / '.join(f'{1e3 * x:.0f}' for x in deep)} | "
                   f"{change(deep[0], deep[1])} | {change(deep[0], deep[2])} |")
        sys.stdout.write(out[-1] + "\n")
    out += ["", "Reading: the struck cell behind the rail takes less per width than the rail "
            "cell pushes with, and the rest goes to its neighbours through the contact: the "
            "load crosses the interface spread over about a cell, that spread narrows with "
            "the cells, and so the crush behind a stiff feature deepens as they narrow. The "
            "variants show that neither the rails' edges falling inside cells nor the "
            "capsules' radius is the cause. A lateral coupling with a length of its own, "
            "wider than the cells, would set the spread instead (the front's bumper beam, "
            "`[vehicle.planar.beam]`, is one, given per link)."]
    return out


def _on_edges(v, edges):
    """The vehicle 1.8 m wide with its paths' edges at ``edges`` (m)."""
    return replace(v, vehicle=replace(v.v, width=1.8), path_edges=edges)


def change(a: float, b: float) -> str:
    return "-" if abs(a) < 1e-3 else f"{100 * (b / a - 1):+.1f} %"


def main() -> int:
    args = sys.argv[1:]
    slope = float(args[args.index("--flanks") + 1]) if "--flanks" in args else None
    shear = float(args[args.index("--beam") + 1]) if "--beam" in args else None
    how = ("" if slope is None else f" --flanks {slope:g}") + \
        ("" if shear is None else f" --beam {shear:g}")
    title = ["" if slope is None else f"groove flanks of slope {slope:g}",
             "" if shear is None else f"beams of {shear / 1e3:g} kN on every row"]
    what = [f"groove flanks of slope {slope:g} on its front and rear rows" if slope else "",
            f"beams on every row (front, rear, sides) of shear stiffness {shear / 1e3:g} kN "
            "(`BumperBeam.shear_stiffness`: links of that over the cells' pitch)" if shear
            else ""]
    lines = ["# Convergence in the cell width" + "".join(f", {t}" for t in title if t), "",
             f"Written by `python analysis/cell_convergence.py{how}` (see its docstring): each "
             "built-in 3D scene at its cell width (100 mm in every built-in scene), at half "
             "of it and at a quarter; the changes are from the default"
             + ("; every vehicle with " + " and ".join(w for w in what if w) + "."
                if any(what) else "."), "",
             "| scene | vehicle | delta-V m/s at 100 / 50 / 25 mm | change at 50 | "
             "change at 25 | deepest cell mm at 100 / 50 / 25 mm | change at 50 | "
             "change at 25 | C-max mm at 100 / 50 / 25 mm | change at 50 | change at 25 |",
             "|---|---|---|---|---|---|---|---|---|---|---|"]
    for name in scenes.names():
        sc = scenes.load(name)
        if sc.kind not in SCENARIO_TYPES_3D:
            continue
        runs = [metrics(simulate(scaled(sc, f, slope, shear))) for f in FRACTIONS]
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
    if slope is None and shear is None:
        lines += interface_section()
    name = "cell_convergence" + ("" if slope is None else "_flanks") + \
        ("" if shear is None else "_beam") + ".md"
    out = Path(__file__).resolve().parent / "report" / name
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text("\n".join(lines) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
