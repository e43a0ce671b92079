"""Built-in scenes: TOML files shipped with the package (``mjcrash scenes``)."""

from __future__ import annotations

from importlib import resources
from pathlib import Path
from typing import TYPE_CHECKING

if TYPE_CHECKING:  # the model package is imported by load() only: `mjcrash scenes` lists
    from ..model import Scenario  # the scenes from their [scenario] tables, fast


def _folder() -> Path:
    return Path(str(resources.files(__name__)))


def names() -> list[str]:
    """Names of the built-in scenes, sorted."""
    return sorted(p.stem for p in _folder().glob("*.toml"))


def path(name: str) -> Path:
    """The TOML file of a built-in scene (KeyError naming the valid ones)."""
    p = _folder() / f"{name}.toml"
    if not p.is_file():
        import difflib

        close = difflib.get_close_matches(name, names(), n=1)
        hint = f"did you mean {close[0]!r}? " if close else ""
        raise KeyError(f"no built-in scene {name!r}; {hint}known: {', '.join(names())}")
    return p


def summary(name: str) -> tuple[str, str]:
    """(type, title) of a built-in scene from its ``[scenario]`` table, without building
    the scenario (tests/test_cli.py holds them to the loaded scenarios' kind and
    title)."""
    import tomllib

    table = tomllib.loads(path(name).read_text(encoding="utf-8")).get("scenario", {})
    return str(table.get("type", "")), str(table.get("title", ""))


def load(name: str) -> Scenario:
    """The scenario of a built-in scene."""
    from ..io.scenefile import load as load_file

    return load_file(path(name))
