"""``mjcrash fit TEST_DIR --out scene.toml``: calibrate a model to a crash test."""

from __future__ import annotations

import argparse
import sys


def fit_command(args: argparse.Namespace) -> int:
    from .. import calibrate
    from .common import UsageError
    from .fit_text import format_fit_report, progress_printer

    if args.multibody and not args.occupant:
        raise UsageError("--multibody needs --occupant: it fits the multibody occupant "
                         "(mjcrash fit TEST_DIR --occupant --multibody)")
    if args.budget is not None and not args.multibody:
        raise UsageError("--budget bounds the runs of the --occupant --multibody fit; "
                         "give it with --multibody")
    if args.budget is not None and args.budget < 1:
        raise UsageError(f"--budget {args.budget}: at least 1 model run")

    report = calibrate.fit_command(
        args.test_dir, args.out, method=args.method, channels=args.channels,
        points=args.points, cfc=args.cfc, duration=args.duration / 1e3,
        occupant=args.occupant, two_mass=args.two_mass, front=args.front, m1=args.m1,
        start=args.start, max_nfev=args.max_nfev, multibody=args.multibody,
        budget=args.budget, progress=progress_printer(sys.stderr))
    print(format_fit_report(report))
    return 0


def add_parsers(sub) -> None:
    f = sub.add_parser(
        "fit", help="calibrate a model to a rigid-barrier crash test",
        description="Calibrate a model to a rigid-barrier test (an NHTSA folder with its "
                    ".EV5 header, or an ISO-MME folder) and write it as a scene file. "
                    "barrier: a Crush element from the barrier force against the "
                    "crossmember crush, unloading from the rebound; pulse: then least "
                    "squares of the loading forces and unloading stiffness to the "
                    "crossmember pulse (ISO/TS 18571 reported); two-mass: the "
                    "two-mass-spring-damper inverse problem.")
    f.add_argument("test_dir", help="test folder (NHTSA EV5 + ASCII, or ISO-MME)")
    f.add_argument("--out", default="fitted.toml", help="scene file to write (default fitted.toml)")
    f.add_argument("--method", choices=("barrier", "pulse", "two-mass"), default="barrier")
    f.add_argument("--channels", type=int, nargs="+", metavar="N",
                   help="crossmember channel numbers (default: all valid ones)")
    f.add_argument("--points", type=int, default=40, help="loading-table points (default 40)")
    f.add_argument("--cfc", type=float, default=60, help="filter class of the pulse (default 60)")
    f.add_argument("--duration", type=float, default=200.0, help="scene duration, ms (default 200)")
    f.add_argument("--occupant", action="store_true",
                   help="add the driver on a belt and airbag fitted to the chest channel")
    f.add_argument("--multibody", action="store_true",
                   help="with --occupant: fit the multibody Hybrid III driver (the header's "
                        "dummy; belt, airbag, knee bolster) to the chest channels instead, "
                        "written as the occupant scene <out stem>_occupant.toml")
    f.add_argument("--budget", type=int, metavar="N",
                   help="most model runs of the --multibody fit (default: its full search, "
                        "425 runs)")
    f.add_argument("--two-mass", dest="two_mass", choices=("accelerometers", "targets"),
                   default="accelerometers", help="two-mass inverse problem to solve")
    f.add_argument("--front", type=int, nargs="+", metavar="N",
                   help="front (engine) accelerometer channels for --method two-mass")
    f.add_argument("--m1", type=float, help="front mass, kg, for --method two-mass")
    f.add_argument("--start", choices=("barrier", "pulse"),
                   help="force-crush curve to start from (default: barrier when load cells exist)")
    f.add_argument("--max-nfev", dest="max_nfev", type=int, default=60,
                   help="most least-squares iterations of the pulse fit")
    f.set_defaults(func=fit_command)
