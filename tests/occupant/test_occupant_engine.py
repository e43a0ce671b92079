"""The occupant sled is a row of the engine and metrics tables: the package-level
run, metrics, Result save/load and summary work on it as on every scenario."""

from __future__ import annotations

import mjcrash
from mjcrash.cli.text import summary_text
from mjcrash.engine import family_of
from mjcrash.model import HalfSinePulse
from mjcrash.model.occupant_sled import OccupantSled, driver_interior
from mjcrash.result import Result
from mjcrash.units import G0


def test_occupant_sled_runs_through_the_engine_table(tmp_path) -> None:
    sc = OccupantSled(interior=driver_interior(), pulse=HalfSinePulse(peak=25 * G0, duration=0.1),
                      speed=15.6, duration=0.15, title="driver, 25 g half-sine")
    assert family_of(sc).name == "occupant"
    result = mjcrash.run_scene(sc)
    injury = mjcrash.pulse_metrics(result)
    assert injury.chest_deflection is not None and injury.chest_deflection > 0
    assert injury.hic15 is not None and injury.hic15 > 0
    back = Result.load(result.save(tmp_path / "r.parquet"))
    assert back.scenario == sc
    text = summary_text(result, injury)
    assert "HIC15" in text and "deflection" in text


def test_5th_female_passenger_runs_with_a_closed_ledger() -> None:
    """The Hybrid III 5th female in the passenger seat (the interior built around her) on
    a 25 g sled: the run's energy ledger closes (the engine raises otherwise), its
    chest deflects, and the whole model moves 49 kg, not the 50th's 78."""
    from mjcrash.model.occupant import hybrid_iii_5th
    from mjcrash.model.occupant_sled import passenger_interior

    occ = hybrid_iii_5th()
    sc = OccupantSled(occupant=occ, interior=passenger_interior(occ),
                      pulse=HalfSinePulse(peak=25 * G0, duration=0.1), speed=15.6,
                      duration=0.15, title="5th female passenger, 25 g half-sine")
    result = mjcrash.run_scene(sc)
    balance = float(abs(result["energy/balance"]).max())
    initial = 0.5 * occ.mass * sc.speed ** 2
    assert balance < 5e-3 * initial, f"energy balance {balance:.1f} J of {initial:.0f} J"
    injury = mjcrash.pulse_metrics(result)
    assert injury.chest_deflection is not None and injury.chest_deflection > 0
    assert occ.mass < 0.65 * OccupantSled(interior=driver_interior(),
                                          pulse=sc.pulse).occupant.mass
