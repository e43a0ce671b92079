"""Validation report: every numbered case study of Huang ch. 4-5 through mjcrash.

Run: ``python analysis/validate.py`` (the same as ``mjcrash validate --out
analysis/report``). Regenerates ``analysis/report/validation.md`` and the figures
``analysis/report/validation_*.png``, prints the summary, and exits with status 1 if
any MuJoCo-vs-closed-form difference exceeds its tolerance (0.5 % on magnitudes, one
output sample on times). The cases, models and tolerances are in
:mod:`mjcrash.validation`.
"""

from __future__ import annotations

import sys
from pathlib import Path

from mjcrash.validation import main

REPORT = Path(__file__).resolve().parent / "report"

if __name__ == "__main__":
    sys.exit(main(["--out", str(REPORT), *sys.argv[1:]]))
