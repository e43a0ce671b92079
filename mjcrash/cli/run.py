"""``mjcrash run SCENE --out DIR`` and ``mjcrash demo``: simulate, write, summarise.

``run`` writes ``summary.json`` (metrics, SI), ``channels.parquet`` (the Result),
``model.xml`` (the MuJoCo model as MJCF) and ``model.mjb`` (the compiled model, exact:
the occupant's contact laws cannot be stated in MJCF) into DIR, then prints a
one-screen summary in the units of the field (g, km/h, mm, ms, kJ). With ``--occupant
driver|passenger`` the multibody occupant then rides on the vehicle's cabin
(:func:`mjcrash.occupant_ride.occupant_in_vehicle`) and its run is written into
DIR/occupant/ (the same four files, its summary with the cabin pulse it rode on), inside
the same atomic replacement of DIR. ``--occupant-vehicle NAME`` picks the vehicle (default
the first: in a vehicle-to-vehicle side impact the struck car is usually the second).
Where the seat's near side intrudes (3D side impacts) a door panel driven by that
intrusion stands beside the occupant (``--door-clearance``, ``--no-door``), and the
summary shows the door forces, the intrusion and the pelvis and thorax lateral
accelerations (:func:`mjcrash.occupant_ride.door_from_run`).
"""

from __future__ import annotations

import argparse
import json
from dataclasses import dataclass
from pathlib import Path

from .common import UsageError, load_scene_arg, memory_flag, require_warp, view, viewer_flags

DEMO_SCENE = "frontal_56kph"


#: the files a run folder holds; a folder with anything else is not replaced
RUN_FILES = frozenset({"summary.json", "channels.parquet", "model.xml", "model.mjb",
                       "replay.rrd", "compare.rrd"})
#: the subfolder of a run folder that holds the occupant's run (``--occupant``)
OCCUPANT_FOLDER = "occupant"
#: the occupant interiors ``--occupant`` names
OCCUPANT_SEATS = ("driver", "passenger")


def check_run_folder(out: Path) -> None:
    """Refuse, before anything runs, an --out folder that holds files other than a
    previous run's (a run replaces the whole folder, so nothing of two runs mixes); its
    ``occupant`` subfolder may hold a previous occupant run's files."""
    if out.exists() and not out.is_dir():
        raise UsageError(f"--out {out}: exists and is not a folder")
    if out.is_dir():
        foreign = sorted(p.name for p in out.iterdir()
                         if not (p.name in RUN_FILES and p.is_file())
                         and not (p.name == OCCUPANT_FOLDER and p.is_dir()))
        sub = out / OCCUPANT_FOLDER
        if sub.is_dir():
            foreign += sorted(f"{OCCUPANT_FOLDER}/{p.name}" for p in sub.iterdir()
                              if not (p.name in RUN_FILES and p.is_file()))
        if foreign:
            raise UsageError(f"--out {out}: holds files that are not an mjcrash run "
                             f"({', '.join(foreign[:5])}); a run replaces the folder whole, "
                             f"so choose an empty or new folder")


@dataclass(frozen=True)
class OccupantRun:
    """The occupant's run on the vehicle's cabin: its Result, OccupantInjury and the
    CabinPulse it rode on."""

    result: object
    metrics: object
    cabin: object


def check_occupant(scenario, occupant: str | None) -> None:
    """Refuse, before anything runs, ``--occupant`` on a scene with no cabin to ride on."""
    if occupant is None:
        return
    from ..occupant_ride import is_vehicle_run

    if occupant not in OCCUPANT_SEATS:
        raise UsageError(f"--occupant {occupant}: must be one of {', '.join(OCCUPANT_SEATS)}")
    if not is_vehicle_run(scenario):
        raise UsageError(
            f"--occupant {occupant}: the scene is of kind {scenario.kind!r}; --occupant puts "
            "the multibody occupant on a vehicle run's cabin, so it needs a barrier or "
            "vehicle-to-vehicle scene (1-D or 3D); run an occupant scene without --occupant")


def _write_files(tmp: Path, built, result, m, extra: dict | None = None) -> None:
    from ..result import versions

    result.save(tmp / "channels.parquet")
    (tmp / "model.xml").write_text(built.to_xml())
    (tmp / "model.mjb").write_bytes(built.to_mjb())
    summary = {"metrics": m.to_dict(), "versions": versions(),
               "timestep": result.timestep, "omega_max": result.omega_max, **(extra or {})}
    (tmp / "summary.json").write_text(json.dumps(summary, indent=2, allow_nan=True))


def write_run(scenario, out: Path, *, memory_budget: float | None = None,
              engine: str = "cpu", replay: bool = False, isomme: Path | None = None,
              replace_isomme: bool = False, occupant: str | None = None,
              occupant_lateral: bool = False, occupant_vehicle: str | None = None,
              door: bool = True, door_clearance: float | None = None,
              occupant_model: str = "hybrid_iii_50th"):
    """Simulate and write summary.json, channels.parquet, model.xml and model.mjb (and with
    ``replay`` the replay.rrd) into the folder ``out``; with ``isomme`` also an ISO-MME
    test folder there. With ``occupant`` ("driver" or "passenger") the occupant then
    rides on the first vehicle's cabin (one-way coupling) and its run's four files go
    into ``out/occupant/`` (``occupant_lateral``: also on a sideways-loaded cabin, which
    is refused otherwise; ``occupant_vehicle``: whose cabin, default the first vehicle;
    ``door``, ``door_clearance`` (m, None: the default): the near side's door, see
    :func:`mjcrash.occupant_ride.occupant_in_vehicle`; ``occupant_model``: a key of
    :data:`mjcrash.model.occupant_sled.OCCUPANT_MODELS`). Returns (Result, Metrics,
    OccupantRun or None).

    Every output is composed in a temporary folder beside its target and renamed into
    place only once complete (the previous run's folder is replaced whole), so a failed
    or killed run never leaves half an output or a mix of two runs. ``engine``: "cpu"
    (MuJoCo with the C plugin) or "warp" (MuJoCo Warp, float32; 1-D scenes).
    """
    from ..engine import build, run
    from ..io.atomic import atomic_folder
    from ..metrics import metrics

    check_run_folder(out)
    check_occupant(scenario, occupant)
    if isomme is not None and isomme.is_dir() and any(isomme.iterdir()) and not replace_isomme:
        raise UsageError(f"--isomme {isomme}: folder exists and is not empty; pass "
                         f"--replace-isomme to replace it")
    if engine == "warp":
        require_warp(scenario.kind)
    built = build(scenario)
    if engine == "warp":
        from ..engine import warp

        result = warp.run_warp([built])[0]
    else:
        result = run(built, memory_budget=memory_budget)
    m = metrics(result)
    ride = None
    if occupant is not None:
        from dataclasses import asdict

        from ..metrics.occupant_door import door_loads
        from ..model.occupant_door import DOOR_CLEARANCE
        from ..model.occupant_sled import OCCUPANT_MODELS
        from ..occupant_ride import cabin_pulse, occupant_in_vehicle

        try:
            sled = occupant_in_vehicle(
                result, interior=occupant, occupant=OCCUPANT_MODELS[occupant_model](),
                allow_lateral=occupant_lateral,
                vehicle=occupant_vehicle, door=door,
                door_clearance=DOOR_CLEARANCE if door_clearance is None else door_clearance)
        except ValueError as exc:
            raise UsageError(f"--occupant {occupant}: {exc}") from exc
        built_o = build(sled)
        result_o = run(built_o, memory_budget=memory_budget)
        cabin = cabin_pulse(result, vehicle=occupant_vehicle)
        ride = OccupantRun(result_o, metrics(result_o), cabin)
        ride_info = {k: v for k, v in asdict(cabin).items() if k != "pulse"}
        loads = door_loads(result_o)
        if loads is not None:
            d = sled.door
            ride_info["door"] = {**loads.to_dict(), "clearance": d.clearance,
                                 "station": d.station, "cells": list(d.cells)}
    with atomic_folder(out, replace=True) as tmp:
        _write_files(tmp, built, result, m)
        if ride is not None:
            (tmp / OCCUPANT_FOLDER).mkdir()
            _write_files(tmp / OCCUPANT_FOLDER, built_o, ride.result, ride.metrics,
                         {"ride": {"seat": occupant, **ride_info}})
        if replay:
            from .. import replay as rr

            rr.write_rrd(result, tmp / "replay.rrd")
        if isomme is not None:
            from ..io.isomme import result_to_isomme

            result_to_isomme(result, isomme, replace=replace_isomme)
    return result, m, ride


def run_command(args: argparse.Namespace) -> int:
    from ..units import show
    from .text import summary_text

    scenario = load_scene_arg(args.scene)
    out = Path(args.out)
    in_folder = (
        args.save is not None and Path(args.save).resolve() == (out / "replay.rrd").resolve()
    )
    isomme = Path(args.isomme) if getattr(args, "isomme", None) else None
    occupant = getattr(args, "occupant", None)
    lateral = getattr(args, "occupant_lateral", False)
    if lateral and occupant is None:
        raise UsageError("--occupant-lateral: needs --occupant driver|passenger")
    vehicle = getattr(args, "occupant_vehicle", None)
    model = getattr(args, "occupant_model", None)
    no_door = getattr(args, "no_door", False)
    clearance = getattr(args, "door_clearance", None)
    for flag, given in (("--occupant-vehicle", vehicle is not None),
                        ("--occupant-model", model is not None), ("--no-door", no_door),
                        ("--door-clearance", clearance is not None)):
        if given and occupant is None:
            raise UsageError(f"{flag}: needs --occupant driver|passenger")
    if no_door and clearance is not None:
        raise UsageError("--door-clearance: not with --no-door")
    if clearance is not None:
        from ..units import parse

        try:
            clearance = float(clearance)
        except ValueError:
            pass
        try:
            clearance = parse(clearance, "length", "--door-clearance")
        except ValueError as exc:
            raise UsageError(str(exc)) from exc
        if not clearance >= 0.0:
            raise UsageError(f"--door-clearance {args.door_clearance}: must be >= 0 (the gap "
                             "from the occupant to the door's inner face)")
    result, m, ride = write_run(scenario, out, memory_budget=args.memory_budget * 1e9,
                                engine=args.engine, replay=in_folder, isomme=isomme,
                                replace_isomme=getattr(args, "replace_isomme", False),
                                occupant=occupant, occupant_lateral=lateral,
                                occupant_vehicle=vehicle, door=not no_door,
                                door_clearance=clearance,
                                occupant_model=model or "hybrid_iii_50th")
    print(summary_text(result, m))
    print(f"  wrote {args.out}/summary.json, channels.parquet, model.xml, model.mjb")
    if ride is not None:
        c = ride.cabin
        x, y, _ = c.load_direction
        print(f"occupant ({occupant}) on {c.vehicle}/{c.mass}, one-way coupling: load "
              f"direction ({x:.3f}, {y:.3f}), speed {show(c.speed, 'velocity')}")
        print(summary_text(ride.result, ride.metrics))
        print("\n".join(f"  note: {n}" for n in c.notes) or "  (no ride notes)")
        print(f"  wrote {args.out}/{OCCUPANT_FOLDER}/summary.json, channels.parquet, "
              "model.xml, model.mjb")
    if isomme is not None:
        print(f"  ISO-MME test: {isomme}")
    if in_folder:
        print(f"  replay: {args.save}  (open it with: rerun {args.save})")
        args.save = None
    view(result, args)
    return 0


def demo_command(args: argparse.Namespace) -> int:
    args.scene = DEMO_SCENE
    if args.save is None and not args.no_replay:
        args.save = str(Path(args.out) / "replay.rrd")
    return run_command(args)


def add_parsers(sub) -> None:
    r = sub.add_parser("run", help="simulate a scene file or built-in scene",
                       description="Simulate SCENE (a .toml file or a built-in scene name) and "
                                   "write summary.json, channels.parquet, model.xml and model.mjb "
                                   "to --out.")
    r.add_argument("scene", help="scene file (.toml) or built-in scene name (see `mjcrash scenes`)")
    r.add_argument("--out", default="out", help="output folder (default: out)")
    r.add_argument("--isomme", metavar="DIR",
                   help="also export the channels as an ISO-MME (ISO/TS 13499) test folder")
    r.add_argument("--occupant", choices=OCCUPANT_SEATS,
                   help="then run the multibody occupant (--occupant-model) in this seat "
                        "on the first vehicle's cabin (one-way coupling) into OUT/occupant/")
    r.add_argument("--occupant-model", choices=("hybrid_iii_50th", "hybrid_iii_5th"),
                   help="with --occupant: the dummy (default hybrid_iii_50th; "
                        "hybrid_iii_5th: the 5th female, the NCAP front passenger)")
    r.add_argument("--occupant-lateral", action="store_true",
                   help="with --occupant: run it on a sideways-loaded cabin too (refused "
                        "otherwise: no side airbag, a frontal dummy)")
    r.add_argument("--occupant-vehicle", metavar="NAME",
                   help="with --occupant: ride in this vehicle's cabin (default: the first "
                        "vehicle; the struck car of a side impact is often the second)")
    r.add_argument("--door-clearance", metavar="LENGTH",
                   help="with --occupant: gap from the occupant to the near-side door's "
                        "inner face (default 100 mm; a number is in m, or e.g. '80 mm')")
    r.add_argument("--no-door", action="store_true",
                   help="with --occupant: no door beside the occupant even where its side "
                        "intrudes")
    r.add_argument("--replace-isomme", action="store_true",
                   help="replace a non-empty --isomme folder (refused otherwise)")
    viewer_flags(r, "write the 3D replay (rerun recording) to FILE.rrd")
    memory_flag(r)
    r.set_defaults(func=run_command)
    d = sub.add_parser("demo", help=f"run the default scene ({DEMO_SCENE})",
                       description=f"Run the built-in default scene {DEMO_SCENE} and write "
                                   "its replay to OUT/replay.rrd (open it with `rerun FILE`).")
    d.add_argument("--out", default="out/demo", help="output folder (default: out/demo)")
    viewer_flags(d, "write the replay here instead of OUT/replay.rrd")
    d.add_argument("--no-replay", action="store_true", help="do not write the replay")
    memory_flag(d)
    d.set_defaults(func=demo_command)
