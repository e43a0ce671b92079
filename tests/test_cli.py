"""The command line, as users run it."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest
from shared_data import NHTSA_10146  # noqa: E402

from mjcrash import cli, scenes
from mjcrash.result import Result


def test_run_writes_summary_channels_and_model(tmp_path, capsys) -> None:
    out = tmp_path / "run"
    assert cli.main(["run", "sedan_barrier_14mph", "--out", str(out)]) == 0
    text = capsys.readouterr().out
    assert "peak deceleration 13.0 g" in text and "balance error" in text
    assert sorted(p.name for p in out.iterdir()) == [
        "channels.parquet",
        "model.mjb",
        "model.xml",
        "summary.json",
    ]
    summary = json.loads((out / "summary.json").read_text())
    veh = summary["metrics"]["vehicles"][0]
    assert veh["dynamic_crush"] == pytest.approx(0.3064, abs=2e-4)
    r = Result.load(out / "channels.parquet")
    assert r["sedan/body/x"].max() == pytest.approx(veh["dynamic_crush"])


def test_run_scene_file_and_bad_file(tmp_path, capsys) -> None:
    scene = tmp_path / "car.toml"
    scene.write_text(scenes.path("sedan_barrier_14mph").read_text().replace("k = ", "kk = "))
    out = tmp_path / "o"
    assert cli.main(["run", str(scene), "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert "car.toml" in err and "kk" in err and "did you mean 'k'" in err
    assert not out.exists(), "a failed run writes nothing"
    with pytest.raises(SystemExit, match="no such scene file"):
        cli.main(["run", str(tmp_path / "missing.toml")])
    with pytest.raises(SystemExit, match="no built-in scene 'frontal'"):
        cli.main(["run", "frontal"])


def test_scenes_lists_and_copies(tmp_path, capsys) -> None:
    assert cli.main(["scenes", "--write", str(tmp_path / "s")]) == 0
    text = capsys.readouterr().out
    assert "frontal_56kph" in text and "truck_into_car" in text
    assert (tmp_path / "s" / "frontal_56kph.toml").is_file()


def test_scene_list_is_the_loaded_scenarios() -> None:
    """The list reads each scene's [scenario] type and title without building it; they
    are the loaded scenario's kind and title, for every built-in scene."""
    from mjcrash import scenes

    for name in scenes.names():
        sc = scenes.load(name)
        assert scenes.summary(name) == (sc.kind, sc.title), name


@pytest.mark.parametrize("args", [["--help"], ["run", "--help"], ["demo", "--help"],
                                  ["scenes", "--help"]])
def test_help(args) -> None:
    p = subprocess.run([sys.executable, "-m", "mjcrash.cli", *args], capture_output=True,
                       text=True, check=False)
    assert p.returncode == 0 and "usage: mjcrash" in p.stdout


def test_demo(tmp_path, capsys) -> None:
    assert cli.main(["demo", "--out", str(tmp_path / "demo")]) == 0
    assert "Mid-size car, 56 km/h" in capsys.readouterr().out


def test_demo_writes_a_replay_and_replay_rereads_the_result(tmp_path, capsys) -> None:
    out = tmp_path / "demo"
    assert cli.main(["demo", "--out", str(out)]) == 0
    assert (out / "replay.rrd").stat().st_size > 100_000
    assert cli.main(["replay", str(out), "--save", str(tmp_path / "again.rrd")]) == 0
    assert (tmp_path / "again.rrd").stat().st_size > 100_000
    assert cli.main(["replay", str(tmp_path / "missing")]) == 2
    assert "no such result folder" in capsys.readouterr().err


def test_sweep_command(tmp_path, capsys) -> None:
    out = tmp_path / "sw"
    assert cli.main(["sweep", "sedan_barrier_14mph", "--vary", "speed=10:20:5", "--out", str(out),
                     "--quiet"]) == 0
    text = capsys.readouterr().out
    assert "3 cases run (0 skipped, 0 failed)" in text
    assert (out / "sedan.peak_deceleration.png").is_file()
    assert cli.main(["sweep", "sedan_barrier_14mph", "--vary", "sped=10", "--out",
                     str(tmp_path / "x"), "--quiet"]) == 2
    assert "did you mean 'speed'" in capsys.readouterr().err


def test_fit_command_writes_a_scene_that_runs(tmp_path, capsys) -> None:
    from shared_data import NHTSA_10146 as test_dir

    if not test_dir.is_dir():
        pytest.skip("the NHTSA 10146 data (shared/data) is not beside the checkout")
    out = tmp_path / "fitted.toml"
    assert cli.main(["fit", str(test_dir), "--out", str(out)]) == 0
    assert "ISO/TS 18571" in capsys.readouterr().out
    assert cli.main(["run", str(out), "--out", str(tmp_path / "run")]) == 0
    assert cli.main(["fit", str(tmp_path), "--out", str(out)]) == 2


def test_validate_command(tmp_path, capsys) -> None:
    assert cli.main(["validate", "--out", str(tmp_path / "v"), "--no-plots"]) == 0
    assert "all checks pass" in capsys.readouterr().out
    assert (tmp_path / "v" / "validation.md").is_file()


def test_run_exports_isomme(tmp_path, capsys) -> None:
    from mjcrash.io.isomme import read_isomme

    iso = tmp_path / "iso"
    assert cli.main(["run", "sedan_barrier_14mph", "--out", str(tmp_path / "r"),
                     "--isomme", str(iso)]) == 0
    test = read_isomme(iso)
    r = Result.load(tmp_path / "r" / "channels.parquet")
    accel = [c for c in test.channels if c.code[12:14] == "AC"]
    assert accel, "an acceleration channel is exported"
    assert max(abs(c.values).max() for c in accel) == pytest.approx(abs(r["sedan/body/a"]).max())


def test_package_level_names() -> None:
    import mjcrash

    sc = mjcrash.load_scene(scenes.path("sedan_barrier_14mph"))
    m = mjcrash.pulse_metrics(mjcrash.run_scene(sc))
    assert m.vehicles[0].dynamic_crush == pytest.approx(0.3064, abs=2e-4)
    assert isinstance(sc, mjcrash.BarrierImpact)
    with pytest.raises(AttributeError, match="no attribute 'nope'"):
        mjcrash.nope  # noqa: B018


def test_replay_two_runs_and_a_test_overlay(tmp_path) -> None:
    from shared_data import NHTSA_10146

    a, b = tmp_path / "a", tmp_path / "b"
    assert cli.main(["run", "sedan_barrier_14mph", "--out", str(a)]) == 0
    assert cli.main(["run", "frontal_56kph", "--out", str(b)]) == 0
    assert cli.main(["replay", str(a), str(b), "--save", str(tmp_path / "ab.rrd")]) == 0
    assert (tmp_path / "ab.rrd").stat().st_size > 0
    assert cli.main(["replay", str(a), str(b), str(a)]) == 2
    if NHTSA_10146.is_dir():
        assert cli.main(["replay", str(b), "--test", str(NHTSA_10146),
                         "--save", str(tmp_path / "t.rrd")]) == 0
        assert (tmp_path / "t.rrd").stat().st_size > 0
    assert cli.main(["replay", str(b), "--test", str(tmp_path)]) == 2


def test_run_refuses_a_folder_of_other_files_and_keeps_isomme_whole(tmp_path, capsys) -> None:
    other = tmp_path / "mine"
    other.mkdir()
    (other / "notes.txt").write_text("keep me")
    assert cli.main(["run", "sedan_barrier_14mph", "--out", str(other)]) == 2
    assert (other / "notes.txt").read_text() == "keep me" and len(list(other.iterdir())) == 1
    iso = tmp_path / "iso"
    iso.mkdir()
    (iso / "old.mme").write_text("x")
    out = tmp_path / "run"
    assert cli.main(["run", "sedan_barrier_14mph", "--out", str(out), "--isomme", str(iso)]) == 2
    assert "--replace-isomme" in capsys.readouterr().err
    assert not out.exists(), "refused before the run: nothing written"
    assert cli.main(["run", "sedan_barrier_14mph", "--out", str(out), "--isomme", str(iso),
                     "--replace-isomme"]) == 0
    assert not (iso / "old.mme").exists() and any(p.suffix == ".mme" for p in iso.iterdir())
    leftovers = [p.name for p in tmp_path.iterdir() if p.name.startswith(".")]
    assert not leftovers, f"temporary folders left: {leftovers}"


def test_run_with_the_occupant_on_the_cabin(tmp_path, capsys) -> None:
    """--occupant: the vehicle run, then the occupant on its cabin in OUT/occupant/, both
    summaries printed; a rerun replaces both whole; a foreign file in occupant/ and an
    occupant scene with --occupant are refused before anything runs."""
    out = tmp_path / "run"
    files = ["channels.parquet", "model.mjb", "model.xml", "summary.json"]
    for _ in range(2):
        assert cli.main(["run", "sedan_barrier_14mph", "--out", str(out),
                         "--occupant", "passenger"]) == 0
        text = capsys.readouterr().out
        assert "rigid_barrier" in text and "occupant_sled" in text and "HIC15" in text
        assert "occupant (passenger) on sedan/body, one-way coupling" in text
        assert sorted(p.name for p in out.iterdir()) == sorted(files + ["occupant"])
        assert sorted(p.name for p in (out / "occupant").iterdir()) == files
    ride = json.loads((out / "occupant" / "summary.json").read_text())["ride"]
    assert ride["seat"] == "passenger" and ride["load_direction"] == [1.0, 0.0, 0.0]
    occ = Result.load(out / "occupant" / "channels.parquet")
    car = Result.load(out / "channels.parquet")
    assert occ.scenario.kind == "occupant_sled"
    assert occ["sled/a"].min() == pytest.approx(car["sedan/body/a"].min(), rel=1e-6)
    (out / "occupant" / "notes.txt").write_text("mine")
    assert cli.main(["run", "sedan_barrier_14mph", "--out", str(out), "--occupant",
                     "driver"]) == 2
    assert "occupant/notes.txt" in capsys.readouterr().err
    fresh = tmp_path / "sled"
    assert cli.main(["run", "occupant_sled_25g", "--out", str(fresh), "--occupant",
                     "driver"]) == 2
    err = capsys.readouterr().err
    assert "--occupant driver" in err and "'occupant_sled'" in err
    assert "vehicle run's cabin" in err and "without --occupant" in err
    assert not fresh.exists(), "refused before the run: nothing written"


def test_closed_pipe_stops_without_a_traceback(monkeypatch) -> None:
    class ClosedPipe:
        def write(self, text: str) -> int:
            raise BrokenPipeError(32, "Broken pipe")

        def flush(self) -> None:
            raise BrokenPipeError(32, "Broken pipe")

        def fileno(self) -> int:
            raise ValueError("no file descriptor")

    monkeypatch.setattr("sys.stdout", ClosedPipe())
    assert cli.main(["scenes"]) == 1


def test_occupant_on_a_sideways_cabin_is_refused_unless_asked(tmp_path, capsys) -> None:
    out = tmp_path / "run"
    assert cli.main(["run", "side_pole_32kph", "--out", str(out), "--occupant", "driver"]) == 2
    err = capsys.readouterr().err
    assert "sideways" in err and "--occupant-lateral" in err, err
    assert not out.exists(), "a refused run writes nothing"
    assert cli.main(["run", "side_pole_32kph", "--out", str(out), "--occupant-lateral"]) == 2
    assert "--occupant-lateral: needs --occupant" in capsys.readouterr().err


def test_side_impact_driver_meets_the_door(tmp_path, capsys) -> None:
    """--occupant-vehicle picks the struck car; its driver's near side intrudes, so the
    summary shows the door loads and summary.json holds them with the clearance given;
    the door's flags need --occupant and a clearance >= 0."""
    out = tmp_path / "side"
    assert cli.main(["run", "fmvss214_side_54kph", "--out", str(out), "--occupant", "driver",
                     "--occupant-vehicle", "car", "--occupant-lateral",
                     "--door-clearance", "80 mm"]) == 0
    text = capsys.readouterr().out
    assert "occupant (driver) on car/cabin" in text and "left door, clearance 80 mm" in text
    assert "door (left): intrusion" in text and "lateral: pelvis" in text
    door = json.loads((out / "occupant" / "summary.json").read_text())["ride"]["door"]
    assert door["clearance"] == pytest.approx(0.08) and door["side"] == "left"
    assert door["forces"]["pelvis"] > 1000.0 and door["cells"]
    for args, msg in ((["--no-door"], "--no-door: needs --occupant"),
                      (["--occupant", "driver", "--door-clearance", "-5 mm"],
                       "--door-clearance -5 mm: must be >= 0"),
                      (["--occupant", "driver", "--no-door", "--door-clearance", "0.1"],
                       "--door-clearance: not with --no-door")):
        assert cli.main(["run", "fmvss214_side_54kph", "--out", str(tmp_path / "x"),
                         *args]) == 2
        assert msg in capsys.readouterr().err


def test_occupant_model_picks_the_dummy(tmp_path, capsys) -> None:
    """--occupant-model hybrid_iii_5th seats the 5th female (her 49 kg in the occupant
    run's scenario); its choices are the scene files' occupant models; it needs
    --occupant. In a side impact her door contacts scale with her torso."""
    from mjcrash.cli.run import add_parsers
    from mjcrash.model.occupant_door import door_contact_scale
    from mjcrash.model.occupant_sled import OCCUPANT_MODELS

    out = tmp_path / "run"
    assert cli.main(["run", "fmvss214_side_54kph", "--out", str(out), "--occupant", "driver",
                     "--occupant-vehicle", "car", "--occupant-lateral",
                     "--occupant-model", "hybrid_iii_5th"]) == 0
    capsys.readouterr()
    occ = Result.load(out / "occupant" / "channels.parquet").scenario
    assert occ.occupant.name == "hybrid3_05f"
    assert occ.occupant.mass == pytest.approx(108.03 * 0.45359237, rel=1e-12)
    scale = door_contact_scale(occ.occupant)
    assert scale == pytest.approx(31.0 / 34.8) and occ.door is not None
    assert occ.door.contacts[0].radius == pytest.approx(0.065 * scale), "scaled contacts"
    import argparse
    parser = argparse.ArgumentParser()
    add_parsers(parser.add_subparsers())
    action = next(a for a in parser._subparsers._group_actions[0].choices["run"]._actions
                  if a.dest == "occupant_model")
    assert tuple(action.choices) == tuple(OCCUPANT_MODELS), "choices = the occupant models"
    assert cli.main(["run", "frontal_56kph", "--out", str(tmp_path / "x"),
                     "--occupant-model", "hybrid_iii_5th"]) == 2
    assert "--occupant-model: needs --occupant" in capsys.readouterr().err


def test_3d_summary_prints_each_damaged_row_with_its_crash3_profile() -> None:
    """car_into_side_50kph damages the striker's front and the struck car's left side:
    the summary prints one damage line per damaged row, its C1..C6 those of metrics."""
    from mjcrash.cli.text import summary_text
    from mjcrash.engine import simulate
    from mjcrash.metrics import metrics

    result = simulate(scenes.load("car_into_side_50kph"))
    m = metrics(result)
    text = summary_text(result, m)
    damaged = [d for v in m.vehicles for d in v.damage]
    lines = [line.strip() for line in text.splitlines() if line.strip().startswith("damage ")]
    assert [line.split(":")[0] for line in lines] == [f"damage {d.row}" for d in damaged]
    assert {d.row for d in damaged} >= {"front", "left"}, "the striker's front, the struck side"
    for d, line in zip(damaged, lines, strict=True):
        profile = ", ".join(f"{1e3 * c:.0f}" for c in d.profile)
        assert f"C1..C6 {profile} mm" in line, line


@pytest.mark.skipif(not NHTSA_10146.is_dir(), reason="NHTSA test 10146 not available")
def test_nhtsa_scene_writes_the_tests_3d_scene(tmp_path, capsys) -> None:
    """mjcrash nhtsa-scene: NHTSA 10146's header and the built-in 3D car -> a barrier_3d
    scene file at the test's speed into a full-width wall; a 1-D vehicle is refused by
    its flag, and nothing is written."""
    from mjcrash.io import scenefile
    from mjcrash.model import RigidWall

    out = tmp_path / "t.toml"
    assert cli.main(["nhtsa-scene", str(NHTSA_10146), "--vehicle", "wall_3d_56kph",
                     "--out", str(out), "--duration", "120"]) == 0
    sc = scenefile.load(out)
    assert sc.kind == "barrier_3d" and isinstance(sc.barrier, RigidWall)
    assert sc.speed == pytest.approx(57.09 / 3.6) and sc.duration == pytest.approx(0.12)
    assert sc.vehicle == scenes.load("wall_3d_56kph").vehicle
    bad = tmp_path / "bad.toml"
    assert cli.main(["nhtsa-scene", str(NHTSA_10146), "--vehicle", "frontal_56kph",
                     "--out", str(bad)]) == 2
    assert "--vehicle frontal_56kph: a rigid_barrier scene has no 3D vehicle" in \
        capsys.readouterr().err
    assert not bad.exists()
    assert cli.main(["nhtsa-scene", str(NHTSA_10146), "--vehicle", "wall_3d_56kph",
                     "--other", "car_to_car_offset_50kph", "--out", str(bad)]) == 2
    assert "is VTB (a vehicle into a barrier or pole): there is no striking vehicle" in \
        capsys.readouterr().err
    assert not bad.exists()
