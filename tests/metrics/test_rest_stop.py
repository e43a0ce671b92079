"""Warnings for outline cells pulled out past their undeformed place: a catching
sideswipe (the oblique low-overlap scene without its groove flanks) pulls a side cell of
the striker out by centimetres and says so; the cells' own inertia in every built-in
3D scene stays under a tenth of the threshold; a 1-D run warns of nothing."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from mjcrash import scenes
from mjcrash.engine import simulate
from mjcrash.metrics import metrics
from mjcrash.metrics.rest_stop import STANDOFF_WARNING, stop_warnings
from mjcrash.model import SCENARIO_TYPES_3D


def _without_flanks(sc):
    def off(v):
        return replace(v, outline=replace(v.outline, flank_slope=0.0))
    return replace(sc, vehicle_a=off(sc.vehicle_a), vehicle_b=off(sc.vehicle_b))


@pytest.fixture(scope="module")
def caught():
    return simulate(_without_flanks(scenes.load("oblique_low_overlap_56kph")))


def test_a_catching_sideswipe_warns_of_the_cell_it_pulls_out(caught) -> None:
    lines = stop_warnings(caught)
    assert lines, "the caught sideswipe pulls a side cell out: a warning"
    # the worst cell named is the one the channels say, by the amount they say
    worst = min((float(caught[k].min()), k) for k in caught.channels
                if k.endswith("/structure/deflection"))
    depth, channel = -worst[0], worst[1]
    assert depth > STANDOFF_WARNING
    cell = channel.removesuffix("/structure/deflection")
    line = next(w for w in lines if w.startswith(f"{cell}:"))
    assert f"stood {1e3 * depth:.1f} mm out" in line, line
    k = int(np.argmin(caught[channel]))
    assert f"{-float(caught[channel.replace('deflection', 'force')][k]) / 1e3:.4g} kN" in line
    assert line in metrics(caught).warnings, "the metrics carry it"


@pytest.mark.parametrize("name", [n for n in scenes.names()
                                  if scenes.load(n).kind in SCENARIO_TYPES_3D])
def test_inertia_alone_gives_no_warning(name: str) -> None:
    """In every built-in 3D scene the cells on elastic rest stops (side and rear, not
    the rows' ends) stand off by their inertia alone: under a tenth of the threshold
    (the 0.1 mm the docs quote), and nothing warns."""
    sc = scenes.load(name)
    r = simulate(sc)
    deepest = 0.0
    for veh in sc.vehicles3d:
        for cell in veh.cells:
            if cell.row == "front" or cell.index in (0, len(veh.row(cell.row)) - 1):
                continue
            deepest = max(deepest, -float(r[f"{veh.name}/{cell.name}/structure/deflection"].min()))
    assert deepest < STANDOFF_WARNING / 10, f"stand-off {deepest * 1e3:.4f} mm"
    assert stop_warnings(r) == ()


def test_a_one_dimensional_run_has_no_rest_stops() -> None:
    assert stop_warnings(simulate(scenes.load("frontal_56kph"))) == ()
