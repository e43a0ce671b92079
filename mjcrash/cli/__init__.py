"""Command line: ``mjcrash run | demo | replay | scenes | sweep | fit | nhtsa-scene | validate``.

One module per command (``add_parsers`` adds its subcommand, its ``*_command`` runs it);
:mod:`.text` formats what is printed. This module imports nothing heavy: each command
imports the engine, the replay or the plots only when it runs.
"""

from __future__ import annotations

import argparse
import logging
import os
import sys
from collections.abc import Sequence

from .. import __version__
from ..errors import SimulationError
from . import fit, nhtsa, replay, run, scenes, sweep, validate
from .common import UsageError

COMMANDS = (run, replay, scenes, sweep, fit, nhtsa, validate)


def parser() -> argparse.ArgumentParser:
    """The argument parser of ``mjcrash`` and its subcommands."""
    p = argparse.ArgumentParser(prog="mjcrash", description=__doc__.split("\n")[0])
    p.add_argument("--version", action="version", version=f"mjcrash {__version__}")
    p.add_argument("-v", "--verbose", action="store_true",
                   help="log what the library does (to stderr)")
    sub = p.add_subparsers(dest="command", required=True)
    for command in COMMANDS:
        command.add_parsers(sub)
    return p


def main(argv: Sequence[str] | None = None) -> int:
    """Run ``mjcrash``; returns the exit status (2: bad input or a failed run)."""
    args = parser().parse_args(argv)
    # the command line never renders with MuJoCo (the replay is rerun's): skip MuJoCo's
    # OpenGL probing at import, a few tenths of a second (this process only)
    os.environ.setdefault("MUJOCO_GL", "disable")
    logging.basicConfig(level=logging.INFO if args.verbose else logging.WARNING,
                        format="mjcrash: %(levelname)s: %(name)s: %(message)s", stream=sys.stderr)
    try:
        return int(args.func(args))
    except (UsageError, ValueError, SimulationError, FileNotFoundError, FileExistsError,
            MemoryError, RecursionError, UnicodeError) as exc:
        print(f"mjcrash: error: {error_text(exc, args)}", file=sys.stderr)
        return 2
    except BrokenPipeError:
        # the reader went away (``mjcrash scenes | head``): stop without a traceback,
        # status 1 (Python's advice); stdout now points at devnull so that the
        # interpreter's final flush stays quiet
        try:
            devnull = os.open(os.devnull, os.O_WRONLY)
            os.dup2(devnull, sys.stdout.fileno())
        except (OSError, ValueError):  # no file descriptor (a test's captured stdout)
            pass
        return 1


def error_text(exc: BaseException, args: argparse.Namespace) -> str:
    """The message of a refused command: names the input it came from (the scene file or
    folder argument) when the message does not already, and is never longer than a
    screen."""
    text = str(exc) or type(exc).__name__
    if isinstance(exc, MemoryError):
        text = "not enough memory for this run (lower the duration or the output rate)"
    elif isinstance(exc, RecursionError):
        text = "the input is nested too deeply to read"
    source = next((str(v if not isinstance(v, list) else " ".join(v)) for a in
                   ("scene", "test_dir", "result_dir") if (v := getattr(args, a, None))), None)
    if source and source not in text:
        text = f"{source}: {text}"
    return text if len(text) <= 2000 else text[:2000] + " ..."


__all__ = ["main", "parser"]
