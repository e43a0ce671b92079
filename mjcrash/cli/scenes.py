"""``mjcrash scenes [--write DIR]``: list the built-in scenes, copy their files."""

from __future__ import annotations

import argparse
import shutil
from pathlib import Path


def scenes_command(args: argparse.Namespace) -> int:
    from .. import scenes

    rows = [(name, *scenes.summary(name)) for name in scenes.names()]
    wide = max(len(name) for name, _, _ in rows)
    kinds = max(len(kind) for _, kind, _ in rows)
    for name, kind, title in rows:
        print(f"{name:{wide}s}  {kind:{kinds}s}  {title}")
    if args.write:
        dest = Path(args.write)
        dest.mkdir(parents=True, exist_ok=True)
        for name in scenes.names():
            shutil.copyfile(scenes.path(name), dest / f"{name}.toml")
        print(f"copied {len(scenes.names())} scene files to {dest}")
    return 0


def add_parsers(sub) -> None:
    s = sub.add_parser("scenes", help="list the built-in scenes",
                       description="List the built-in scenes; --write copies their TOML files.")
    s.add_argument("--write", metavar="DIR", help="copy the scene files into DIR")
    s.set_defaults(func=scenes_command)
