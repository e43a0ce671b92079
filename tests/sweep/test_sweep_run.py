"""Sweeps: equal to one-by-one runs, resumable, robust to failing cases, same on Dask.

(The fault injections, Ctrl-C, kills and worker deaths, are in test_sweep_faults.py.)"""

from __future__ import annotations

import json

import numpy as np
import pytest

from mjcrash import scenes, sweep
from mjcrash.engine import simulate
from mjcrash.io import scenefile
from mjcrash.metrics import metrics
from mjcrash.units import KPH


@pytest.fixture(scope="module")
def base():
    return scenes.load("frontal_56kph")


def _rows(folder) -> dict[str, dict]:
    t = sweep.read_table(folder).to_pylist()
    return {r["case"]: r for r in t}


def assert_rows_equal_run_case(scene, cases, rows) -> None:
    """Each row of a run_chunk equals run_case's row of its case (a fresh build, one
    reduction, its metrics alone), column for column but the wall time."""
    from mjcrash.sweep.cases import run_case

    for case, row in zip(cases, rows, strict=True):
        alone = run_case(scene, case)
        assert row.keys() == alone.keys(), case
        for k, v in alone.items():
            if k == "wall_time":
                continue
            assert row[k] == v or (isinstance(v, float) and np.isnan(v) and np.isnan(row[k])), \
                f"case {case}: {k} = {row[k]!r} from run_chunk, {v!r} from run_case"


def test_parse_vary_grammar(base) -> None:
    p = sweep.parse_vary("speed=40:64:4", base)
    assert p.values == pytest.approx(tuple(v * KPH for v in range(40, 65, 4)))
    assert sweep.parse_vary("speed=10,20 m/s", base).values == (10.0, 20.0)
    r = sweep.parse_vary("speed=40..64", base)
    assert (r.low, r.high) == pytest.approx((40 * KPH, 64 * KPH))
    assert sweep.parse_vary("cabin.mass=1000,1200", base).values == (1000.0, 1200.0)
    assert sweep.parse_vary("engine_stack.gap=200,300", base).values == pytest.approx((0.2, 0.3))
    with pytest.raises(ValueError, match=r"no mass or element 'cabn' \(did you mean 'cabin'\?\)"):
        sweep.parse_vary("cabn.mass=1", base)
    with pytest.raises(ValueError,
                       match=r"no scenario field of that name \(did you mean 'speed'\?\)"):
        sweep.parse_vary("sped=1", base)
    with pytest.raises(ValueError, match="expected NAME=VALUES"):
        sweep.parse_vary("speed", base)
    # exponents are numbers, not units
    assert sweep.parse_vary("front_rails.scale=1,1e3,2.5E-1", base).values == (1.0, 1e3, 0.25)
    assert sweep.parse_vary("speed=1e1:2e1:5 m/s", base).values == (10.0, 15.0, 20.0)
    with pytest.raises(ValueError, match="'nan' is not a finite number"):
        sweep.parse_vary("speed=10,nan", base)
    with pytest.raises(ValueError, match=r"not a swept quantity"):
        sweep.parse_vary("belt.front=1", base)


def test_design_grid_and_samples() -> None:
    a = sweep.Parameter("speed", values=(1.0, 2.0, 3.0))
    b = sweep.Parameter("cabin.mass", values=(10.0, 20.0))
    grid = sweep.design([a, b])
    assert len(grid) == 6 and grid[0] == {"speed": 1.0, "cabin.mass": 10.0}
    lhs = sweep.design([sweep.Parameter("speed", low=10.0, high=20.0)], samples=50,
                       sampling="lhs", seed=3)
    v = np.sort([c["speed"] for c in lhs])
    # one sample in each of the 50 strata
    assert np.array_equal(np.floor((v - 10.0) / 0.2).astype(int), np.arange(50))
    with pytest.raises(ValueError, match="needs sampling 'random' or 'lhs'"):
        sweep.design([sweep.Parameter("speed", low=1.0, high=2.0)])


def test_sweep_equals_cases_run_one_by_one(base, tmp_path) -> None:
    params = [sweep.Parameter("speed", values=(45 * KPH, 56 * KPH)),
              sweep.Parameter("front_rails.scale", values=(0.9, 1.1)),
              sweep.Parameter("cabin.mass", values=(1100.0, 1200.0))]
    cases = sweep.design(params)
    summary = sweep.run_sweep(base, cases, tmp_path / "t", nthread=2)
    assert summary.run == 8 and summary.failed == 0
    rows = _rows(tmp_path / "t")
    scene = scenefile.to_dict(base)
    for case in cases:
        row = rows[sweep.case_key(case)]
        sc = scenefile.from_dict(sweep.apply(scene, case))
        alone = sweep.flatten_metrics(metrics(simulate(sc)))
        for k, v in alone.items():
            assert row[k] == v or (np.isnan(v) and np.isnan(row[k])), \
                f"case {case}: {k} = {row[k]!r} in the sweep, {v!r} alone"


def test_run_chunk_rows_equal_run_case_rows(base) -> None:
    # the reference: run_case (a fresh build, one reduction, metrics alone); run_chunk
    # derives the models, rolls out in background batches and filters the metrics of
    # 14 cases together; a failing case (a scale <= 0) stays an error row in its place
    from mjcrash.sweep.cases import run_chunk

    rng = np.random.default_rng(3)
    cases = [{"speed": float(rng.uniform(40, 64)) * KPH,
              "cabin.mass": float(rng.uniform(1000, 1300)),
              "front_rails.scale": float(rng.uniform(0.8, 1.2))} for _ in range(14)]
    cases[5]["front_rails.scale"] = -1.0
    scene = scenefile.to_dict(base)
    rows = run_chunk(scene, cases, 2)
    assert_rows_equal_run_case(scene, cases, rows)
    assert rows[5]["status"] == "error" and "scale must be > 0" in rows[5]["error"]


def test_3d_speed_sweep_rows_equal_run_case_rows() -> None:
    # 3D cases run one per thread, each thread deriving its speed-only variants from the
    # first case it built (engine.CaseBuilder); the reference builds every case afresh
    from mjcrash.sweep.cases import run_chunk

    scene = scenefile.to_dict(scenes.load("wall_3d_56kph"))
    scene["scenario"]["duration"] = 0.04
    cases = [{"speed": s * KPH} for s in (40.0, 47.0, 52.0, 61.0)]
    cases.append({"speed": 50 * KPH, "contact_friction": 0.2})  # built in full
    rows = run_chunk(scene, cases, 2)
    assert all(row["status"] == "ok" for row in rows), [row["error"] for row in rows]
    assert_rows_equal_run_case(scene, cases, rows)


def test_barrier_fields_are_sweep_parameters() -> None:
    # barrier.FIELD names a 3D barrier's numeric field, in its usual unit (an overlap a
    # fraction, or % written after the numbers; an offset mm); a misspelt or non-numeric
    # field is refused by name; the cases run as one-by-one runs do (the derived models
    # move the barrier)
    from mjcrash.sweep.cases import run_chunk

    so = scenes.load("small_overlap_64kph")
    assert sweep.parse_vary("barrier.overlap=20:30:5 %", so).values == (0.2, 0.25, 0.3)
    assert sweep.parse_vary("barrier.overlap=0.2,0.3", so).values == (0.2, 0.3)
    assert sweep.parse_vary("barrier.offset=-300:300:300",
                            scenes.load("pole_offset_32kph")).values == (-0.3, 0.0, 0.3)
    with pytest.raises(ValueError, match="no numeric field 'overlab'.*did you mean 'overlap'"):
        sweep.parse_vary("barrier.overlab=20:30:5", so)
    with pytest.raises(ValueError, match="no numeric field 'side'"):
        sweep.parse_vary("barrier.side=1", so)
    scene = scenefile.to_dict(so)
    scene["scenario"]["duration"] = 0.03
    cases = [{"barrier.overlap": x} for x in (0.2, 0.25, 0.3, 0.35)]
    rows = run_chunk(scene, cases, 2)
    assert all(row["status"] == "ok" for row in rows), [row["error"] for row in rows]
    assert_rows_equal_run_case(scene, cases, rows)


def test_scale_multiplies_the_loading_forces(base) -> None:
    d = sweep.apply(scenefile.to_dict(base), {"front_rails.scale": 2.0})
    rails = next(e for e in d["vehicle"][0]["element"] if e["name"] == "front_rails")
    orig = next(e for e in base.vehicle.elements if e.name == "front_rails")
    assert [f for _, f in rails["loading"]] == [2.0 * f for _, f in orig.loading]
    assert rails["unloading_stiffness"] == 2.0 * orig.unloading_stiffness


def test_failing_case_is_recorded_and_the_sweep_goes_on(base, tmp_path) -> None:
    cases = [{"belt.load_limit": v} for v in (25e3, -5.0, 35e3)]
    summary = sweep.run_sweep(base, cases, tmp_path / "f")
    assert (summary.run, summary.failed) == (3, 1)
    rows = _rows(tmp_path / "f")
    bad = rows[sweep.case_key(cases[1])]
    assert bad["status"] == "error" and "load_limit = -5.0: must be > 0" in bad["error"]
    assert rows[sweep.case_key(cases[2])]["status"] == "ok"


def test_resume_skips_finished_cases(base, tmp_path) -> None:
    cases = sweep.design([sweep.Parameter("speed", values=tuple(np.linspace(12, 17, 6)))])
    sweep.run_sweep(base, cases[:4], tmp_path / "r", chunk=2)
    with pytest.raises(FileExistsError, match="--resume"):
        sweep.run_sweep(base, cases, tmp_path / "r")
    summary = sweep.run_sweep(base, cases, tmp_path / "r", resume=True)
    assert (summary.skipped, summary.run) == (4, 2)
    rows = sweep.read_table(tmp_path / "r").to_pylist()
    assert sorted(r["case"] for r in rows) == sorted(sweep.case_key(c) for c in cases)


def test_interrupted_sweep_leaves_a_valid_table(base, tmp_path) -> None:
    cases = sweep.design([sweep.Parameter("speed", values=tuple(np.linspace(12, 17, 6)))])

    def stop(done: int, total: int) -> None:
        if done >= 2:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        sweep.run_sweep(base, cases, tmp_path / "i", chunk=2, progress=stop)
    table = sweep.read_table(tmp_path / "i")
    assert table.num_rows == 2 and set(table.column("status").to_pylist()) == {"ok"}
    assert not list((tmp_path / "i" / sweep.TABLE).glob(".part-*")), "no half-written parts"
    meta = json.loads((tmp_path / "i" / sweep.SPEC).read_text())
    assert meta["scene"]["scenario"]["type"] == "rigid_barrier"
    assert meta["parameters"] == ["speed"] and meta["dimensions"] == {"speed": "velocity"}


def test_dask_gives_the_same_table_as_the_local_path(base, tmp_path) -> None:
    distributed = pytest.importorskip("dask.distributed")
    cases = sweep.design([sweep.Parameter("speed", values=(12.0, 14.0, 16.0)),
                          sweep.Parameter("rear_rails.scale", values=(0.9, 1.1))])
    sweep.run_sweep(base, cases, tmp_path / "local")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=":0") as cluster, \
            distributed.Client(cluster) as client:
        sweep.run_sweep(base, cases, tmp_path / "dask", executor="dask", client=client)
    local, remote = _rows(tmp_path / "local"), _rows(tmp_path / "dask")
    assert local.keys() == remote.keys()
    for key, row in local.items():
        for col, v in row.items():
            if col == "wall_time":
                continue
            w = remote[key][col]
            assert v == w or (isinstance(v, float) and np.isnan(v) and np.isnan(w)), \
                f"case {key}: {col} local {v!r} dask {w!r}"


def test_processes_path_matches(base, tmp_path) -> None:
    cases = [{"speed": 13.0}, {"speed": 15.0}]
    sweep.run_sweep(base, cases, tmp_path / "a")
    sweep.run_sweep(base, cases, tmp_path / "b", executor="processes", nthread=2)
    a, b = _rows(tmp_path / "a"), _rows(tmp_path / "b")
    for key in a:
        assert a[key]["car.peak_deceleration"] == b[key]["car.peak_deceleration"]


def test_plots(base, tmp_path) -> None:
    pytest.importorskip("matplotlib", reason="the plots extra")
    cases = sweep.design([sweep.Parameter("speed", values=(12.0, 15.0)),
                          sweep.Parameter("cabin.mass", values=(1000.0, 1200.0))])
    sweep.run_sweep(base, cases, tmp_path / "p")
    t = sweep.read_table(tmp_path / "p")
    line = sweep.plot_metric(t, "param.speed", "car.peak_deceleration", tmp_path / "l.png",
                             hue="param.cabin.mass")
    heat = sweep.plot_heatmap(t, "param.speed", "param.cabin.mass", "car.dynamic_crush",
                              tmp_path / "h.png")
    assert line.stat().st_size > 1000 and heat.stat().st_size > 1000
    with pytest.raises(ValueError, match="not in the sweep table"):
        sweep.plot_metric(t, "param.sped", "car.peak_deceleration", tmp_path / "x.png")


def _dies_once(scene, values):
    """A case runner whose worker process dies the first time it meets speed 14."""
    import os
    from pathlib import Path

    marker = Path(os.environ["MJCRASH_TEST_MARKER"])
    if values.get("speed") == 14.0 and not marker.exists():
        marker.write_text("died")
        os._exit(17)
    return sweep.run_case(scene, values)


def test_a_dying_worker_process_has_its_cases_retried(base, tmp_path, monkeypatch) -> None:
    monkeypatch.setenv("MJCRASH_TEST_MARKER", str(tmp_path / "marker"))
    cases = [{"speed": v} for v in (12.0, 14.0, 16.0)]
    summary = sweep.run_sweep(base, cases, tmp_path / "p", executor="processes", nthread=2,
                              case_runner=_dies_once)
    assert (tmp_path / "marker").exists(), "the injected worker death happened"
    assert (summary.run, summary.failed) == (3, 0)
    rows = _rows(tmp_path / "p")
    assert sorted(rows) == sorted(sweep.case_key(c) for c in cases)
    assert all(r["status"] == "ok" for r in rows.values())


def test_auto_executor_rule() -> None:
    """choose_executor: processes only on free cores, and where
    start * n / p + rest * cpu / p < 0.8 * rest * wall (p: the free cores)."""
    choose = sweep.choose_executor
    # 1-D-like on an idle 2-core machine: 14 ms of CPU a case, threads at 9.9 ms a case
    assert choose(10_000, 1, 0.014, 0.014) == "threads", "one core: threads"
    assert choose(200, 2, 0.014, 0.0099) == "threads", "small sweep: the start does not pay"
    assert choose(10_000, 2, 0.014, 0.0099) == "processes", "large sweep, idle machine"
    # 2 * 2 / 2 + n * 0.007 < 0.8 * n * 0.0099  <=>  n > 2 / (0.00792 - 0.007) = 2174
    assert choose(2100, 2, 0.014, 0.0099) == "threads"
    assert choose(2250, 2, 0.014, 0.0099) == "processes"
    assert choose(10_000, 2, 0.014, 0.0099, load=1.4) == "processes", "our own load"
    assert choose(10_000, 2, 0.03, 0.04, load=7.5) == "threads", \
        "a machine other work keeps busy: threads (measured faster there)"
    # 16 cores: Python 5 ms + C 9 ms a case; threads 5.6 ms a case
    assert choose(400, 16, 0.014, 0.0056) == "threads"
    assert choose(1000, 16, 0.014, 0.0056) == "processes"
    # 3D-like: threads already keep both cores busy (cpu / wall = 2)
    assert choose(100_000, 2, 0.115, 0.0575) == "threads"
