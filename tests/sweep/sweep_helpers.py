"""Case runners for the sweep fault-injection tests (module level, so that worker
processes import them by name), and helpers to watch processes.

The synthetic runners return a row without running the engine: ``metric`` =
2 * speed, so a table can be checked exactly and the tests stay fast.
"""

from __future__ import annotations

import os
import time
from pathlib import Path

from mjcrash.sweep.spec import case_params

#: environment variable naming a folder where runners leave markers
MARKERS = "MJCRASH_TEST_MARKERS"
#: environment variable tagging every process of one test run (children inherit it)
TAG = "MJCRASH_TEST_TAG"


def _mark(kind: str, values) -> None:
    folder = Path(os.environ[MARKERS])
    name = f"{kind}-{values['speed']!r}-{os.getpid()}-{time.monotonic_ns()}"
    (folder / name).write_text(str(os.getpid()))


def markers(folder: Path, kind: str) -> list[str]:
    return [p.name for p in folder.glob(f"{kind}-*")]


def synthetic(scene, values) -> dict:
    """A row at once: metric = 2 * speed."""
    row = {**case_params(values), "metric": 2.0 * values["speed"], "status": "ok", "error": "",
           "wall_time": 0.0}
    _mark("done", values)
    return row


def slow_above_10(scene, values) -> dict:
    """Cases with speed >= 10 take a minute; the others finish at once."""
    if values["speed"] >= 10:
        _mark("slow", values)
        time.sleep(60)
    return synthetic(scene, values)


def dies_on_odd_hundreds(scene, values) -> dict:
    """The worker running speed 100, 300 or 500 dies (exit 17), every time."""
    if values["speed"] in (100.0, 300.0, 500.0):
        _mark("death", values)
        os._exit(17)
    return synthetic(scene, values)


def dies_first_time(scene, values) -> dict:
    """The worker running speed 100, 300 or 500 dies the first time it is asked to,
    but not when that case runs again (a fault of the moment, e.g. memory)."""
    if values["speed"] in (100.0, 300.0, 500.0):
        if not markers(Path(os.environ[MARKERS]), f"death-{values['speed']!r}"):
            _mark("death", values)
            os._exit(17)
    return synthetic(scene, values)


def unstable_mujoco(scene, values) -> dict:
    """Step a model that goes unstable in MuJoCo (it prints and logs a warning), then
    return a synthetic row."""
    import mujoco

    m = mujoco.MjModel.from_xml_string(
        '<mujoco><option timestep="1"/><worldbody><body><joint type="slide" '
        'stiffness="1e30"/><geom size=".1" mass="1"/></body></worldbody></mujoco>')
    d = mujoco.MjData(m)
    d.qpos[0] = 1.0
    for _ in range(3):
        mujoco.mj_step(m, d)
    return synthetic(scene, values)


def tagged_processes(tag: str) -> list[int]:
    """Live (not zombie) processes whose environment holds TAG=tag."""
    found = []
    needle = f"{TAG}={tag}".encode()
    for proc in Path("/proc").iterdir():
        if not proc.name.isdigit() or int(proc.name) == os.getpid():
            continue
        try:
            if needle not in (proc / "environ").read_bytes().split(b"\0"):
                continue
            state = (proc / "stat").read_text().rsplit(")", 1)[1].split()[0]
        except OSError:
            continue
        if state not in ("Z", "X"):
            found.append(int(proc.name))
    return found


def blas_threads(scene, values) -> dict:
    """metric = the most threads any BLAS library of this worker process may use."""
    from threadpoolctl import threadpool_info

    most = max(i["num_threads"] for i in threadpool_info() if i["user_api"] == "blas")
    return {**case_params(values), "metric": float(most), "status": "ok", "error": "",
            "wall_time": 0.0}
