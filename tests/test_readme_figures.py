"""The README's figures in prose (outside the generated blocks, which test_readme.py
holds to their reports) agree with what measured them: the report each comes from, or
a fresh run where one is quick."""

from __future__ import annotations

import math
import re
from pathlib import Path

import pytest

from mjcrash import scenes
from mjcrash.engine import simulate
from mjcrash.occupant_ride import cabin_pulse

ROOT = Path(__file__).resolve().parents[1]
README = " ".join((ROOT / "README.md").read_text().split())  # line breaks as spaces
REPORT = ROOT / "analysis" / "report"


def readme_numbers(pattern: str) -> tuple[float, ...]:
    """The numbers a README phrase holds (its regex groups); fails if it is gone."""
    m = re.search(pattern, README)
    assert m, f"README no longer says /{pattern}/: update this test with it"
    return tuple(float(g) for g in m.groups())


def table_rows(report: str) -> list[dict[str, str]]:
    """The rows of a report's first markdown table, as {header: cell}."""
    text = (REPORT / report).read_text()
    start = text.index("\n|") + 1
    lines = text[start:].split("\n\n", 1)[0].splitlines()
    head = [c.strip() for c in lines[0].strip("|").split("|")]
    return [dict(zip(head, (c.strip() for c in ln.strip("|").split("|")), strict=True))
            for ln in lines[2:] if not ln.startswith("|---")]


def struck_rear_deepest(report: str) -> tuple[float, ...]:
    """rear_end_50kph's struck rear, deepest cell mm at 100 / 50 / 25 mm, in a
    convergence report."""
    (row,) = [r for r in table_rows(report)
              if r["scene"] == "rear_end_50kph" and r["vehicle"] == "other"]
    return tuple(float(x) for x in row["deepest cell mm at 100 / 50 / 25 mm"].split(" / "))


@pytest.mark.parametrize("phrase,report", [
    (r"`rear_end_50kph`'s struck rear: (\d+) / (\d+) / (\d+) mm at 100 / 50 / 25 mm cells",
     "cell_convergence.md"),
    (r"with 90 kN on every row .*? the struck rear reads (\d+) / (\d+) / (\d+) mm",
     "cell_convergence_beam.md"),
])
def test_struck_rear_convergence_is_the_reports(phrase: str, report: str) -> None:
    said, measured = readme_numbers(phrase), struck_rear_deepest(report)
    assert said == measured, f"README {said} mm, {report} {measured} mm"


def test_the_beam_report_has_the_readmes_beam() -> None:
    head = (REPORT / "cell_convergence_beam.md").read_text()
    assert "--beam 90000`" in head and "shear stiffness 90 kN" in head, "the report's beam"


def test_rows_a_step_and_stand_off_are_bench_3d() -> None:
    (rows,) = readme_numbers(r"`car_to_car_offset_50kph`: (\d+) rows a step")
    table = table_rows("bench_3d.md")
    (row,) = [r for r in table if r["scene"] == "car_to_car_offset_50kph"]
    assert rows == round(float(row["rows/step"])), \
        f"README {rows:g} rows a step, bench_3d.md {row['rows/step']}"
    (limit,) = readme_numbers(r"stands them off by at most ([\d.]+) mm in the built-in scenes")
    builtin = [r for r in table if r["scene"] in scenes.names()]  # not the variants
    assert builtin, "bench_3d.md has no built-in scene"
    worst = max(builtin, key=lambda r: float(r["stand-off mm"]))
    assert float(worst["stand-off mm"]) <= limit, \
        f"{worst['scene']} stands off {worst['stand-off mm']} mm, README says at most {limit}"


def test_oblique_wall_neglected_terms_are_a_fresh_run() -> None:
    ratio, yaw = readme_numbers(r"at most ([\d.]+) % of the delta-V in the built-in "
                                r"`oblique_wall_50kph`\) and the yaw \(([\d.]+) deg there\)")
    ride = cabin_pulse(simulate(scenes.load("oblique_wall_50kph")))
    assert f"{100 * ride.perpendicular_ratio:.1f}" == f"{ratio:.1f}", \
        f"perpendicular ratio {100 * ride.perpendicular_ratio:.2f} %, README {ratio} %"
    assert f"{abs(math.degrees(ride.yaw)):.1f}" == f"{yaw:.1f}", \
        f"yaw {math.degrees(ride.yaw):.2f} deg, README {yaw} deg"
