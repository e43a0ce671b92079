"""Warnings for outline cells pulled out past their undeformed place.

A side or rear cell of a 3D vehicle rests on an elastic stop, not a rigid one: its law
(:class:`~mjcrash.model.outline.CellCrush`) pushes it back in with the unloading
stiffness when it stands out past its place (:func:`mjcrash.laws.held_stop`; where and
why, :mod:`mjcrash.engine.vehicle3d`). Its own inertia stands it off by at most 0.1 mm
in the built-in scenes. A cell that stands off much farther is being pulled out by
something the stop was not meant to carry: two outlines locked together along a row
(a sideswipe catching), or a partner's friction along the cell's slide. The outline
there is then off by that much, and the lock itself is worth a look.
:func:`stop_warnings` says which cell, how far, when and with what force. Pure
function of a Result (3D scenes; none for the others).
"""

from __future__ import annotations

import numpy as np

from ..model import BarrierImpact3D, VehicleImpact3D
from ..model.outline import rests_on_elastic_stop
from ..result import Result

__all__ = ["STANDOFF_WARNING", "stop_warnings"]

#: m, a stand-off past the undeformed place beyond which a run warns: ten times the
#: largest the cells' own inertia gives in the built-in scenes (checked for each of them
#: in tests/metrics/test_rest_stop.py)
STANDOFF_WARNING = 1e-3


def stop_warnings(result: Result) -> tuple[str, ...]:
    """One line per vehicle row whose cells stood out past their undeformed place by
    more than :data:`STANDOFF_WARNING` on their elastic rest stops: the worst cell, by
    how much (mm), when, and the pull its law then carried (kN)."""
    sc = result.scenario
    if not isinstance(sc, (BarrierImpact3D, VehicleImpact3D)):
        return ()
    out = []
    for veh in sc.vehicles3d:
        worst: dict[str, tuple[float, float, float, str]] = {}
        for cell in veh.cells:
            if not rests_on_elastic_stop(cell, len(veh.row(cell.row)),
                                         veh.cell_elements(cell)):
                continue  # a rigid stop (front and row-end cells)
            base = f"{veh.name}/{cell.name}/structure"
            channel = f"{base}/deflection"
            if channel not in result.channels:
                continue
            x = result[channel]
            k = int(np.argmin(x))
            depth = -float(x[k])
            if depth > STANDOFF_WARNING and (cell.row not in worst or
                                             depth > worst[cell.row][0]):
                worst[cell.row] = (depth, float(result.time[k]),
                                   float(result[f"{base}/force"][k]), cell.name)
        for row, (depth, t, force, name) in sorted(worst.items()):
            out.append(
                f"{veh.name}/{name}: stood {1e3 * depth:.1f} mm out past its undeformed "
                f"place at {1e3 * t:.1f} ms, its rest stop pulling it back with "
                f"{-force / 1e3:.4g} kN (the worst of the {row} row; the cells' own inertia "
                f"gives under {1e3 * STANDOFF_WARNING / 10:g} mm): something pulled the "
                f"outline out there, such as two outlines locked together along the row; "
                f"the dent there is off by as much")
    return tuple(out)
