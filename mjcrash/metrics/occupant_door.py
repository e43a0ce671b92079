"""The door loads of an occupant sled Result with a door (pure functions).

:func:`door_loads` reads the channels of :mod:`mjcrash.engine.occupant_door`: the
peak force of every door contact (pelvis, thorax, shoulder, ...; CFC 600, as a load
cell), the door's peak intrusion at the occupant and its travel speed, and the peak
lateral (y, segment axes) accelerations of the pelvis (CFC 1000) and of the thorax
(the chest accelerometer on the upper torso, CFC 180). SI: N, m, m/s, m/s^2, s.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np

from .. import pulse
from ..result import Result

__all__ = ["CFC_DOOR", "DoorLoads", "door_loads"]

#: J211 channel class of the door contact forces (a load cell's)
CFC_DOOR = 600
CFC_PELVIS, CFC_THORAX = 1000, 180


@dataclass(frozen=True)
class DoorLoads:
    """Door loads of one run.

    side: the door's side. forces: contact -> peak force (N); force_times: contact ->
    when (s); total: peak of the sum (N). intrusion: the door's largest intrusion at
    the occupant (m, as run); intrusion_velocity: its largest inward speed (m/s).
    pelvis_lateral, thorax_lateral: the lateral acceleration of largest magnitude
    (m/s^2, signed, segment y: + toward the occupant's left) and when (s).
    """

    side: str
    forces: dict[str, float]
    force_times: dict[str, float]
    total: float
    intrusion: float
    intrusion_velocity: float
    pelvis_lateral: float | None
    pelvis_lateral_time: float | None
    thorax_lateral: float | None
    thorax_lateral_time: float | None

    def to_dict(self) -> dict:
        return asdict(self)


def _peak_signed(result: Result, name: str, cfc: float) -> tuple[float | None, float | None]:
    if name not in result.channels:
        return None, None
    y = pulse.cfc_filter(result[name], result.scenario.output_rate, cfc)
    i = int(np.argmax(np.abs(y)))
    return float(y[i]), float(result.time[i])


def door_loads(result: Result) -> DoorLoads | None:
    """The door loads of an occupant run (None: the run has no door)."""
    door = getattr(result.scenario, "door", None)
    if door is None or "door/displacement" not in result.channels:
        return None
    fs = result.scenario.output_rate
    forces, times = {}, {}
    for c in door.contacts:
        f = pulse.cfc_filter(result[f"contact/door/{c.name}/force"], fs, CFC_DOOR)
        i = int(np.argmax(f))
        forces[c.name], times[c.name] = float(f[i]), float(result.time[i])
    total = pulse.cfc_filter(result["door/force"], fs, CFC_DOOR)
    pel, pel_t = _peak_signed(result, "occupant/pelvis/a_y", CFC_PELVIS)
    tho, tho_t = _peak_signed(result, "occupant/chest/a_y", CFC_THORAX)
    return DoorLoads(
        side=door.side, forces=forces, force_times=times, total=float(total.max()),
        intrusion=float(result["door/displacement"].max()),
        intrusion_velocity=float(result["door/velocity"].max()),
        pelvis_lateral=pel, pelvis_lateral_time=pel_t, thorax_lateral=tho,
        thorax_lateral_time=tho_t)
