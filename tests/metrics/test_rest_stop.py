"""Warnings for outline cells pulled out past their undeformed place: a catching
sideswipe (the oblique low-overlap scene without its groove flanks) pulls a side cell of
the striker out by centimetres and says so; the cells' own inertia in a built-in scene
stays under the threshold; a run whose result says nothing of it warns of nothing."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from mjcrash import scenes
from mjcrash.engine import simulate
from mjcrash.metrics import metrics
from mjcrash.metrics.rest_stop import STANDOFF_WARNING, stop_warnings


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


def test_inertia_alone_gives_no_warning() -> None:
    r = simulate(scenes.load("car_to_car_offset_50kph"))
    deepest = max(-float(r[k].min()) for k in r.channels if k.endswith("/structure/deflection"))
    assert 0.0 < deepest < STANDOFF_WARNING / 10, \
        f"idle cells stand off by their inertia alone: {deepest * 1e3:.4f} mm"
    assert stop_warnings(r) == ()


def test_a_one_dimensional_run_has_no_rest_stops() -> None:
    assert stop_warnings(simulate(scenes.load("frontal_56kph"))) == ()
