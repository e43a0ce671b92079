"""Result Parquet round trip and clear errors on files that are not results."""

from __future__ import annotations

import json

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq
import pytest

from mjcrash import scenes
from mjcrash.engine import simulate
from mjcrash.result import Result


@pytest.fixture(scope="module")
def result() -> Result:
    return simulate(scenes.load("sedan_barrier_14mph"))


def test_parquet_round_trip_is_exact(result: Result, tmp_path) -> None:
    path = result.save(tmp_path / "r" / "channels.parquet")
    back = Result.load(path)
    assert back.scenario == result.scenario, "scenario survives as metadata"
    assert np.array_equal(back.time, result.time)
    assert set(back.channels) == set(result.channels)
    for name, values in result.channels.items():
        assert np.array_equal(back.channels[name], values), f"channel {name}"
    assert back.timestep == result.timestep and back.energy_error == result.energy_error
    assert back.meta["mujoco"] == "4.0.1"
    meta = pq.read_schema(path).metadata
    assert json.loads(meta[b"scene"])["scenario"]["type"] == "rigid_barrier"


def test_numpy_scalars_in_the_header_read_back(result: Result, tmp_path) -> None:
    """A Result whose timestep, energy error or omega_max is a numpy scalar (an engine's
    max() of numpy rates) saves and loads: its header holds plain numbers."""
    from dataclasses import replace

    r = replace(result, omega_max=np.float64(1041.9178417875464),
                energy_error=np.float64(result.energy_error))
    back = Result.load(r.save(tmp_path / "np.parquet"))
    assert back.omega_max == 1041.9178417875464 and back.energy_error == result.energy_error


def test_missing_and_corrupt_files(tmp_path, result: Result) -> None:
    with pytest.raises(FileNotFoundError, match="no such result file"):
        Result.load(tmp_path / "nope.parquet")
    bad = tmp_path / "bad.parquet"
    bad.write_bytes(b"not parquet at all")
    with pytest.raises(ValueError, match="bad.parquet: not a readable Parquet file"):
        Result.load(bad)
    other = tmp_path / "other.parquet"
    pq.write_table(pa.table({"x": [1.0, 2.0]}), other)
    with pytest.raises(ValueError, match="other.parquet: not an mjcrash result"):
        Result.load(other)


def test_channel_lookup_suggests_names(result: Result) -> None:
    with pytest.raises(KeyError, match="did you mean"):
        result["sedan/body/acc"]


def test_save_is_atomic(tmp_path, result: Result, monkeypatch) -> None:
    path = tmp_path / "channels.parquet"
    result.save(path)
    before = path.read_bytes()

    def boom(*args, **kwargs):
        raise OSError("disk full")

    monkeypatch.setattr(pq, "write_table", boom)
    with pytest.raises(OSError, match="disk full"):
        result.save(path)
    assert path.read_bytes() == before, "a failed save leaves the old file untouched"
    assert [p.name for p in tmp_path.iterdir()] == ["channels.parquet"], "no temp files left"
