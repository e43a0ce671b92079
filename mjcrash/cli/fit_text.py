"""The text of ``mjcrash fit``: a :class:`~mjcrash.calibrate.command.FitReport` as lines
for a person. Quantities are shown through :mod:`mjcrash.units` (its display units)."""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import TextIO

from .. import closedform, units
from ..calibrate.command import FitReport, multibody_lines

__all__ = ["format_fit_report", "progress_printer"]

#: the fitted dummy by its occupant model name (the test header's, test_dummy)
DUMMY_LABELS = {"hybrid3_50m": "Hybrid III 50th", "hybrid3_05f": "Hybrid III 5th female"}


def progress_printer(stream: TextIO) -> Callable[[str], None]:
    """A ``progress`` callback for :func:`~mjcrash.calibrate.command.fit_command` that
    writes each message as a line to ``stream`` (flushed, so it shows at once)."""

    def say(message: str) -> None:
        stream.write(f"  ... {message}\n")
        stream.flush()

    return say


def _number(value: float, quantity: str, digits: int) -> str:
    v = units.to_display(value, quantity)
    return f"{v:9.{digits}f}" if math.isfinite(v) else f"{'-':>9s}"


def format_fit_report(report: FitReport) -> str:
    """The summary text of a fit: the test, what was fitted, test against model (with
    the ISO/TS 18571 score) and the files written."""
    r = report
    lines = [f"mjcrash fit: test {r.test_number} {r.title}".rstrip(),
             f"  method {r.method}; test mass {units.show(r.mass, 'mass')}, impact "
             f"{units.show(r.impact_speed, 'velocity', 2)}; pulse: mean of channels "
             f"{', '.join(str(n) for n in r.pulse_channels)} (CFC {r.cfc:g}); window "
             f"{units.to_display(r.window[0], 'time'):.0f}-"
             f"{units.show(r.window[1], 'time', 0)}"]
    cal, tmc = r.calibration, r.two_mass
    if cal is not None:
        what = "barrier force" if r.source == "barrier" else "pulse (m * deceleration)"
        lines.append(f"  force-crush from the {what}, {r.points} points; unloading from the "
                     f"rebound energy")
        if cal.fitted is not None:
            f = cal.fitted
            lines.append(f"  least squares: {len(f.parameters)} parameters, {f.nfev} runs, "
                         f"{f.message}")
            if r.smoothing > 0:
                lines.append(f"  loading table smoothed in the fit (roughness weight "
                             f"{r.smoothing:g}): {r.zigzags} zig-zags")
        occ = cal.occupant
        if occ is not None:
            parts = []
            for e in occ.restraint:
                text = (f"{e.name} k {units.show(e.k, 'stiffness', 0)}, slack "
                        f"{units.show(e.slack, 'length', 0)}")
                if e.load_limit:
                    text += f", load limit {units.show(e.load_limit, 'force', 1)}"
                parts.append(text)
            lines.append("  occupant: " + "; ".join(parts)
                         + f"; chest ISO/TS 18571 {occ.fit.rating.overall:.3f}")
    if tmc is not None:
        md = tmc.model
        reach = ("" if not isinstance(tmc.fit, closedform.TargetFit) or tmc.fit.success
                 else " (targets out of reach: least-squares compromise)")
        lines.append(f"  two-mass ({tmc.method}): m1 {units.show(tmc.m1, 'mass')}, m2 "
                     f"{units.show(tmc.m2, 'mass')}; k1 {units.show(md.k1, 'stiffness', 0)}, "
                     f"c1 {units.show(md.c1, 'damping')}, k2 "
                     f"{units.show(md.k2, 'stiffness', 0)}, c2 "
                     f"{units.show(md.c2, 'damping')}{reach}")
    lines.append("  quantity                test     model     diff")
    for c in r.compared:
        unit = units.display_unit(c.quantity)
        lines.append(f"  {c.label:18s} {_number(c.test, c.quantity, c.digits)} "
                     f"{_number(c.model, c.quantity, c.digits)} "
                     f"{100 * c.difference:+7.1f} %  {unit}".rstrip())
    g = r.rating
    lines.append(f"  ISO/TS 18571 {g.overall:.3f} ({g.grade}): corridor {g.corridor:.3f}, "
                 f"phase {g.phase:.3f}, magnitude {g.magnitude:.3f}, slope {g.slope:.3f}")
    mb = r.multibody
    if mb is not None:
        s, s0 = mb.score, mb.start_score
        dummy = DUMMY_LABELS.get(mb.scenario.occupant.name, mb.scenario.occupant.name)
        lines.append(f"  multibody {mb.seat} ({dummy}) fitted to chest X "
                     f"{mb.chest_channels[0]:03d} and deflection {mb.chest_channels[1]:03d} "
                     f"(CFC 180) in {mb.evaluations} runs:")
        lines += [f"  {line}" for line in multibody_lines(mb)]
        for label, x in (("start ", s0), ("fitted", s)):
            lines.append(f"  {label}: chest X ISO/TS 18571 {x.iso_chest_x:.3f}, chest peak "
                         f"{units.show(x.chest_peak_sim, 'acceleration')} "
                         f"({100 * x.chest_peak_error:+.1f} %), deflection peak "
                         f"{units.show(x.deflection_sim, 'length')} "
                         f"({100 * x.deflection_error:+.1f} %)")
        lines.append(f"  test: chest peak {units.show(s.chest_peak_test, 'acceleration')}, "
                     f"deflection peak {units.show(s.deflection_test, 'length')}")
    lines += [f"  note: {n}" for n in r.notes]
    lines += [f"  wrote {p}" for p in r.written]
    return "\n".join(lines)
