"""``mjcrash nhtsa-scene TEST_DIR --vehicle SCENE --out scene.toml``: a 3D scene from an
NHTSA test's header (:func:`mjcrash.io.nhtsa_scene.scene_from_test`)."""

from __future__ import annotations

import argparse
from dataclasses import replace


def _vehicle3d(scene: str, flag: str):
    """The first 3D vehicle of a scene file or built-in scene (a car-to-car scene's a)."""
    from .common import UsageError, load_scene_arg

    sc = load_scene_arg(scene)
    vehicles = getattr(sc, "vehicles3d", None)
    if not vehicles:
        raise UsageError(f"{flag} {scene}: a {sc.kind} scene has no 3D vehicle; give a "
                         "barrier_3d or vehicle_to_vehicle_3d scene (its [vehicle.planar])")
    return vehicles[0]


def nhtsa_scene_command(args: argparse.Namespace) -> int:
    from ..io import read_nhtsa, scenefile
    from ..io.nhtsa_scene import scene_from_test
    from .common import UsageError

    if args.duration <= 0:
        raise UsageError(f"--duration {args.duration:g}: must be > 0 (ms)")
    vehicle = _vehicle3d(args.vehicle, "--vehicle")
    other = _vehicle3d(args.other, "--other") if args.other else None
    if other is not None and other.name == vehicle.name:
        other = replace(other, vehicle=replace(other.vehicle, name=f"{other.name}_striker"))
    test = read_nhtsa(args.test_dir)
    config = test.configuration.strip().upper()
    if config == "VTB" and other is not None:
        raise UsageError(f"--other {args.other}: test {test.test_number} is VTB (a vehicle "
                         "into a barrier or pole): there is no striking vehicle to give")
    if config in ("VTV", "ITV") and other is None:
        raise UsageError(f"test {test.test_number} is {config}: give the striking vehicle "
                         "or moving barrier with --other SCENE")
    sc = scene_from_test(test, vehicle, other, test_vehicle=args.test_vehicle,
                         duration=args.duration / 1e3)
    scenefile.dump(sc, args.out)
    print(f"NHTSA {test.test_number} ({test.configuration}) -> {sc.kind}: {sc.title}")
    print(f"  wrote {args.out}")
    return 0


def add_parsers(sub) -> None:
    s = sub.add_parser(
        "nhtsa-scene", help="a 3D scene from an NHTSA test's header",
        description="Build a 3D scene from an NHTSA test folder's EV5 header (test "
                    "configuration, impact angle, offset, impact point, speeds, crab, "
                    "barrier shape; the mapping of mjcrash.io.nhtsa_scene) and the "
                    "vehicle descriptions you give, and write it as a scene file.")
    s.add_argument("test_dir", help="NHTSA test folder (its .EV5 header)")
    s.add_argument("--vehicle", required=True, metavar="SCENE",
                   help="the test vehicle: the first 3D vehicle of a scene file or "
                        "built-in scene")
    s.add_argument("--other", metavar="SCENE",
                   help="the striking vehicle or moving barrier of a VTV / ITV test")
    s.add_argument("--test-vehicle", dest="test_vehicle", type=int, default=1, metavar="N",
                   help="the header's vehicle number (VEHNO) of the test vehicle (default 1)")
    s.add_argument("--duration", type=float, default=200.0, help="ms (default 200)")
    s.add_argument("--out", default="nhtsa_scene.toml",
                   help="scene file to write (default nhtsa_scene.toml)")
    s.set_defaults(func=nhtsa_scene_command)
