"""analysis/nhtsa_10146.py's numbers: the README-ready table it writes is made of the
numbers file it writes beside it (both committed under analysis/report/)."""

from __future__ import annotations

import importlib.util
import json
from pathlib import Path

REPORT = Path(__file__).resolve().parents[2] / "analysis" / "report"
SCRIPT = Path(__file__).resolve().parents[2] / "analysis" / "nhtsa_10146.py"


def _script():
    spec = importlib.util.spec_from_file_location("nhtsa_10146_report", SCRIPT)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_table_is_made_of_the_numbers_file():
    numbers, table = REPORT / "nhtsa_10146.json", REPORT / "nhtsa_10146_table.md"
    assert numbers.is_file(), \
        f"{numbers}: the committed report is missing (python analysis/nhtsa_10146.py)"
    n = json.loads(numbers.read_text(encoding="utf-8"))
    assert _script().readme_table(n) == table.read_text(encoding="utf-8")
    fit = n["calibrated"]
    assert n["accepted"] == (all(abs(fit["differences"][k]) < n["limit"] for k in (
        "peak_deceleration", "crush", "crush_time", "delta_v", "restitution"))
        and fit["iso18571"]["overall"] >= n["iso_min"])
    # the table's first model column is the calibrated model's numbers, as measured
    assert f"{fit['peak_deceleration_g']:.1f} g at {fit['peak_time_ms']:.1f} ms" in \
        table.read_text(encoding="utf-8")


def test_occupant_report_is_its_numbers_and_backs_the_readme() -> None:
    """analysis/occupant_10146.py's report shows its numbers file's checks, and the
    README's claim (the passenger, the test's own 5th female, predicted within 20 %)
    is what that file measured."""
    numbers = REPORT / "occupant_10146.json"
    assert numbers.is_file(), \
        f"{numbers}: the committed report is missing (python analysis/occupant_10146.py)"
    n = json.loads(numbers.read_text(encoding="utf-8"))
    report = (REPORT / "occupant_10146.md").read_text(encoding="utf-8")
    for check, ok in n["checks"].items():
        assert f"| {check} | {'pass' if ok else '**miss**'} |" in report, check
    p = n["scores"]["passenger"]
    assert n["checks"]["passenger chest deflection peak within 20 %"] == \
        (abs(p["deflection_error"]) <= 0.20)
    readme = (REPORT.parents[1] / "README.md").read_text(encoding="utf-8")
    claim = "passenger's chest X and chest deflection peaks within 20 %"
    assert (claim in readme) == (n["dummies"]["passenger"] == "hybrid_iii_5th" and
                                 n["checks"]["passenger chest X peak within 20 %"] and
                                 n["checks"]["passenger chest deflection peak within 20 %"]), \
        "the README's passenger claim and the report disagree"
