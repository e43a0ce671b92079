"""Beams on every row (mjcrash.model.beam): a link's force is its definition,
shear_stiffness x the dent's slope, in the compiled model and in the run; the links
do not shorten the step; the ledger closes on them; and with them the struck rear of
rear_end_50kph converges in the cell width, where without them it does not."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from mjcrash import scenes
from mjcrash.engine import build, simulate
from mjcrash.metrics import metrics
from mjcrash.model import BumperBeam

SHEAR = 9.0e4  # N per unit slope: a load spread over about 0.3 m on B ~ 1 MN/m^2
BEAM = BumperBeam(shear_stiffness=SHEAR)


def rear_end(fraction: float = 1.0, beam: BumperBeam | None = BEAM):
    """rear_end_50kph with the cells ``fraction`` as wide and ``beam`` on every row of
    both cars (None: as built)."""
    sc = scenes.load("rear_end_50kph")

    def fit(v):
        out = replace(v, outline=replace(v.outline, cell_width=fraction * v.outline.cell_width))
        return out if beam is None else replace(out, beam=beam, rear_beam=beam, side_beam=beam)
    return replace(sc, vehicle_a=fit(sc.vehicle_a), vehicle_b=fit(sc.vehicle_b))


@pytest.fixture(scope="module")
def run():
    return simulate(rear_end())


def test_links_are_shear_stiffness_over_the_pitch_at_any_width() -> None:
    for fraction in (1.0, 0.5):
        sc = rear_end(fraction)
        m = build(sc).model
        for row, prefix in (("front", "beam"), ("rear", "beam_rear"), ("left", "beam_left"),
                            ("right", "beam_right")):
            cells = sc.vehicle_a.row(row)  # a side's cells differ in width: pitch per pair
            pitch = np.abs(np.diff([c.station for c in cells]))
            names = [f"car/{prefix}{j}" for j in range(len(cells) - 1)]
            ids = [m.tendon(n).id for n in names]  # every link is there
            np.testing.assert_allclose(m.tendon_stiffness[ids], SHEAR / pitch, rtol=1e-12,
                                       err_msg=f"{row} links at {fraction} x the width")
    per_link = BumperBeam(k=2e5)
    for fraction in (1.0, 0.5):
        sc = rear_end(fraction, per_link)
        m = build(sc).model
        assert m.tendon_stiffness[m.tendon("car/beam0").id] == 2e5, "k: per link at any width"


def test_link_force_is_the_slope_of_the_dent(run) -> None:
    """F = shear_stiffness (C_{j+1} - C_j) / pitch while no link yields (the largest
    link force stays under the 15 kN yield here): the recorded force against the
    recorded crushes."""
    sc = rear_end()
    for veh, row, prefix in (("car", "front", "beam"), ("other", "rear", "beam_rear")):
        cells = (sc.vehicle_a if veh == "car" else sc.vehicle_b).row(row)
        pitch = abs(cells[1].station - cells[0].station)
        worst = 0.0
        for j in range(len(cells) - 1):
            f = run.channels[f"{veh}/{prefix}{j}/force"]
            slope = (run.channels[f"{veh}/{cells[j + 1].name}/crush"]
                     - run.channels[f"{veh}/{cells[j].name}/crush"]) / pitch
            assert np.abs(f).max() < BEAM.yield_force, f"{veh}/{prefix}{j} yielded"
            worst = max(worst, float(np.abs(f - SHEAR * slope).max()))
        assert worst <= 1e-9 * BEAM.yield_force, f"{veh} {row} links: {worst:.3g} N off"
        assert max(np.abs(run.channels[f"{veh}/{prefix}{j}/force"]).max()
                   for j in range(len(cells) - 1)) > 100.0, f"{veh} {row}: the beam carries load"


def test_links_keep_the_step_and_the_ledger_closes(run) -> None:
    assert build(rear_end()).timestep == build(rear_end(beam=None)).timestep, \
        "the links are held stable, not resolved: the step stays"
    assert run.energy_error < 0.005, f"energy error {run.energy_error:.3g}"
    beams = [k for k in run.channels if "/beam" in k and k.endswith("/elastic")]
    assert beams and all(np.all(np.isfinite(run.channels[k])) for k in beams)


def test_beams_make_the_struck_rear_converge() -> None:
    """The struck rear's deepest cell at 100 and 50 mm cells: within 1 % of each other
    with the beams (a load spread wider than the cells), more than 5 % apart without
    (analysis/report/cell_convergence.md: the contact's spread, about a cell)."""
    def deepest(fraction: float, beam) -> float:
        (_, struck) = metrics(simulate(rear_end(fraction, beam))).vehicles
        return struck.max_cell_crush
    with_beam = [deepest(f, BEAM) for f in (1.0, 0.5)]
    without = [deepest(f, None) for f in (1.0, 0.5)]
    assert abs(with_beam[1] / with_beam[0] - 1) < 0.01, f"with beams: {with_beam}"
    assert abs(without[1] / without[0] - 1) > 0.05, f"without: {without}"


def test_a_yielding_beam_keeps_the_pole_notch() -> None:
    """pole_32kph with the beam: the links next to the pole yield (15 kN), so the cells
    that crushed more than 5 % of the deepest still lie within the pole's diameter plus
    a cell either side (as tests/test_simulate3d.py holds them without a beam)."""
    sc = scenes.load("pole_32kph")
    sc = replace(sc, vehicle=replace(sc.vehicle, beam=BEAM))
    r = simulate(sc)
    front = sc.vehicle.row("front")
    peak = np.array([r.channels[f"car/{c.name}/crush"].max() for c in front])
    deep = [c for c, p in zip(front, peak, strict=True) if p > 0.05 * peak.max()]
    span = max(c.station + 0.5 * c.width for c in deep) - \
        min(c.station - 0.5 * c.width for c in deep)
    assert span <= sc.barrier.diameter + 2 * front[0].width + 1e-9, \
        f"notch {span * 1e3:.0f} mm wide"
    yielded = max(np.abs(r.channels[f"car/beam{j}/force"]).max() for j in range(len(front) - 1))
    assert yielded == pytest.approx(BEAM.yield_force, rel=1e-6), "the links by the pole yield"
