"""Result of a run: sampled channels (SI) plus the scenario, saved as Parquet.

Channel names (all SI, forward positive in each vehicle's own frame):

* ``<vehicle>/<mass>/x`` displacement (m), ``/v`` velocity (m/s), ``/a`` acceleration
  (m/s^2; a deceleration is negative). Sled tests: x, v, a are relative to the sled,
  ``/a_abs`` and ``/v_abs`` are in the ground frame; ``sled/a`` and ``sled/v`` are
  the sled's own (ground frame) acceleration and speed.
* ``<vehicle>/<element>/deflection`` (m, engagement: compression, or elongation for
  belts), ``/force`` (N, >= 0 resists engagement), ``/absorbed`` and ``/elastic`` (J).
* ``interface_contact/...`` (vehicle-to-vehicle: the contact of the two fronts).
* ``energy/kinetic``, ``/elastic``, ``/absorbed``, ``/external``, ``/balance`` (J);
  ``energy/lag`` (J, 1-D runs): the work of the dampers' half-step velocity lag, which
  the balance cannot see; ``Result.energy_error`` is the largest |balance| + |lag| over
  the run as a fraction of the initial energy (``engine/ledger.py``).
* ``meta["output_rate"]`` (when present): why the run raised its output rate above the
  scene's (its shortest natural period spanned fewer than 10 samples).
"""

from __future__ import annotations

import functools
import json
import os
import tempfile
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .model import Scenario

FORMAT = "mjcrash-result-1"
#: the light front body of each vehicle in a 1-D vehicle-to-vehicle run
INTERFACE = "interface"


def channel_name(vehicle: str, item: str) -> str:
    return f"{vehicle}/{item}"


def versions() -> dict[str, str]:
    """Versions of the software that produced a result (read from the installed
    distributions, so that this module needs no mujoco import). A fresh copy of a
    per-process cache: reading distribution metadata costs about 6 ms, which a sweep
    paid for every case."""
    return dict(_versions())


@functools.cache
def _versions() -> tuple[tuple[str, str], ...]:
    from importlib.metadata import version

    from . import __version__

    return (("mjcrash", __version__), ("mujoco", version("mujoco")),
            ("numpy", np.__version__), ("pyarrow", version("pyarrow")))


@dataclass(frozen=True)
class Result:
    """Channels of one run sampled at the scenario's output rate.

    time: [n] s from first contact. channels: name -> [n] array (see module doc).
    timestep: s, integration step. energy_error: largest |balance| / reference energy.
    omega_max: rad/s, the highest natural frequency the timestep was chosen for.
    """

    scenario: Scenario
    time: np.ndarray
    channels: dict[str, np.ndarray]
    timestep: float
    energy_error: float
    omega_max: float
    meta: dict[str, str] = field(default_factory=versions)

    def __getitem__(self, name: str) -> np.ndarray:
        try:
            return self.channels[name]
        except KeyError:
            import difflib

            close = difflib.get_close_matches(name, list(self.channels), n=3)
            raise KeyError(
                f"no channel {name!r}" + (f"; did you mean {close}?" if close else "")
            ) from None

    def names(self, prefix: str = "") -> list[str]:
        return [n for n in self.channels if n.startswith(prefix)]

    # -- Parquet -----------------------------------------------------------------
    def table(self):
        """The channels as a ``pyarrow.Table`` (column ``time`` first) with metadata
        (pyarrow is imported on first use: it is slow to import)."""
        import pyarrow as pa

        from .io.scenefile import to_dict

        cols = {"time": self.time, **self.channels}
        meta = {
            "format": FORMAT,
            "scene": json.dumps(to_dict(self.scenario)),
            # float(): a numpy scalar's repr is "np.float64(...)", which does not read back
            "timestep": repr(float(self.timestep)),
            "energy_error": repr(float(self.energy_error)),
            "omega_max": repr(float(self.omega_max)),
            "versions": json.dumps(self.meta),
        }
        t = pa.table({k: pa.array(np.asarray(v, dtype=np.float64)) for k, v in cols.items()})
        return t.replace_schema_metadata({k.encode(): v.encode() for k, v in meta.items()})

    def save(self, path: str | os.PathLike[str]) -> Path:
        """Write the channels to a Parquet file, atomically (a temp file, then rename)."""
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
        os.close(fd)
        import pyarrow.parquet as pq

        try:
            pq.write_table(self.table(), tmp)
            os.chmod(tmp, 0o644)  # mkstemp makes 0600; a result is an ordinary file
            os.replace(tmp, path)
        finally:
            if os.path.exists(tmp):
                os.unlink(tmp)
        return path

    @classmethod
    def load(cls, path: str | os.PathLike[str]) -> Result:
        """Read a Result written by :meth:`save`; clear errors for other files."""
        import pyarrow as pa
        import pyarrow.parquet as pq

        from .io.scenefile import from_dict

        path = Path(path)
        if not path.is_file():
            raise FileNotFoundError(f"{path}: no such result file")
        try:
            table = pq.read_table(path)
        except (pa.ArrowInvalid, OSError) as exc:
            raise ValueError(f"{path}: not a readable Parquet file ({exc})") from exc
        meta = {k.decode(): v.decode() for k, v in (table.schema.metadata or {}).items()}
        if meta.get("format") != FORMAT:
            raise ValueError(f"{path}: not an mjcrash result (metadata format = "
                             f"{meta.get('format')!r}, expected {FORMAT!r})")
        data = {name: table.column(name).to_numpy() for name in table.column_names}
        time = data.pop("time")
        return cls(
            scenario=from_dict(json.loads(meta["scene"]), source=str(path)),
            time=time, channels=data, timestep=float(meta["timestep"]),
            energy_error=float(meta["energy_error"]), omega_max=float(meta["omega_max"]),
            meta=json.loads(meta["versions"]))
