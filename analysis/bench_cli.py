"""Benchmark: the command line from a cold interpreter (issue target: ``mjcrash run
frontal_56kph --out DIR`` <= 1.0 s wall, ``mjcrash scenes`` and ``mjcrash --help``
<= 0.5 s), beside ``python -c pass`` and ``python -c "import mujoco"`` measured in the
same run, and the import-time breakdown of ``run``.

Run from the repository root with the venv's python::

    python analysis/bench_cli.py [--repeats 5]

Each command runs as a subprocess REPEATS times, interleaved (one of each per round);
the medians are reported. Python's bytecode cache is on for them, as for a user's
installed package (``pip install`` writes it; an editable install writes it on first
import): PYTHONDONTWRITEBYTECODE, which some shells set, is removed from their
environment, and the warm-up round writes the cache, so no run compiles mjcrash's
sources (without the cache every run compiles about 60 modules, 0.25 s here). It
writes analysis/report/bench_cli.json and .md. The machine
is shared: compare the rows of one run with each other (the ratios to
``import mujoco``), not across runs.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPORT = Path(__file__).resolve().parent / "report"
TARGETS = {"mjcrash run frontal_56kph": 1.0, "mjcrash scenes": 0.5, "mjcrash --help": 0.5}


def commands(out: str) -> dict[str, list[str]]:
    py = sys.executable
    cli = [py, "-m", "mjcrash"]
    return {
        "python -c pass": [py, "-c", "pass"],
        'python -c "import mujoco"': [py, "-c", "import mujoco"],
        "mjcrash --help": [*cli, "--help"],
        "mjcrash scenes": [*cli, "scenes"],
        "mjcrash run frontal_56kph": [*cli, "run", "frontal_56kph", "--out", out],
    }


#: the commands' environment: this one's, with the bytecode cache on (see the docstring)
ENV = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}


def wall(cmd: list[str]) -> float:
    t0 = time.perf_counter()
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                   env=ENV)
    return time.perf_counter() - t0


def import_breakdown(cmd: list[str], top: int = 12) -> list[tuple[str, float]]:
    """(module, cumulative import seconds) of the slowest top-level imports of cmd."""
    env = dict(ENV, PYTHONPROFILEIMPORTTIME="1")
    err = subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                         text=True, env=env).stderr
    rows = []
    for line in err.splitlines():
        if not line.startswith("import time:") or "|" not in line:
            continue
        _, cumulative, name = line.split("|")
        if name.startswith("  ") or not cumulative.strip().isdigit():
            continue  # keep top-level imports: nested ones are inside their parents
        rows.append((name.strip(), int(cumulative) * 1e-6))
    return sorted(rows, key=lambda r: -r[1])[:top]


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--repeats", type=int, default=5)
    args = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        cmds = commands(str(Path(tmp) / "run"))
        for cmd in cmds.values():  # warm the file cache once
            wall(cmd)
        samples: dict[str, list[float]] = {k: [] for k in cmds}
        for r in range(args.repeats):
            names = list(cmds)
            names = names[r % len(names):] + names[:r % len(names)]
            for name in names:
                samples[name].append(wall(cmds[name]))
        breakdown = import_breakdown(cmds["mjcrash run frontal_56kph"])
    med = {k: statistics.median(v) for k, v in samples.items()}
    base = med['python -c "import mujoco"']
    rows = [{"command": k, "median_s": med[k], "min_s": min(samples[k]),
             "max_s": max(samples[k]), "over_import_mujoco": med[k] / base,
             "target_s": TARGETS.get(k)} for k in cmds]
    report = {"machine": f"{platform.machine()}, {os.cpu_count()} cores",
              "load_average": os.getloadavg()[0], "repeats": args.repeats,
              "rows": rows, "imports_of_run": breakdown}
    REPORT.mkdir(exist_ok=True)
    (REPORT / "bench_cli.json").write_text(json.dumps(report, indent=1) + "\n")
    lines = [f"Command line, cold interpreter, bytecode cached ({report['machine']}, load "
             f"average {report['load_average']:.1f}; median of {args.repeats}):", "",
             "| command | median | min..max | / import mujoco | target |", "|---|---|---|---|---|"]
    for r in rows:
        target = f"<= {r['target_s']:g} s" if r["target_s"] else ""
        lines.append(f"| `{r['command']}` | {r['median_s']:.2f} s | {r['min_s']:.2f}..."
                     f"{r['max_s']:.2f} s | {r['over_import_mujoco']:.2f} | {target} |")
    lines += ["", "Slowest imports of `mjcrash run` (cumulative):", ""]
    lines += [f"- `{name}` {seconds:.3f} s" for name, seconds in breakdown]
    text = "\n".join(lines) + "\n"
    (REPORT / "bench_cli.md").write_text(text)
    print(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
