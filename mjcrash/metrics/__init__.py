"""Crash-pulse metrics: pure functions of a Result (no mujoco), one per scenario family.

:func:`metrics` looks the Result's scenario type up in :data:`METRICS`; a new scenario
is a new row there. 1-D runs give :class:`Metrics`, 3D runs :class:`Metrics3D` (a
Metrics with the 3D fields added), occupant sleds :class:`OccupantInjury`.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

from ..model import BarrierImpact, BarrierImpact3D, SledTest, VehicleImpact, VehicleImpact3D
from ..model.occupant_sled import OccupantSled
from ..result import Result
from .lumped import Metrics, VehicleMetrics, metrics_lumped, metrics_lumped_many, vehicle_metrics
from .occupant import OccupantInjury, occupant_injury
from .planar import Metrics3D, VehicleMetrics3D, metrics3d, vehicle_metrics3d

__all__ = ["METRICS", "Metrics", "Metrics3D", "OccupantInjury", "VehicleMetrics",
           "VehicleMetrics3D", "metrics", "metrics3d", "metrics_lumped", "metrics_lumped_many",
           "metrics_many", "occupant_injury",
           "vehicle_metrics", "vehicle_metrics3d"]

#: scenario type -> the function that reduces its Result to metrics
METRICS: dict[type, Callable[[Result], Metrics | OccupantInjury]] = {
    BarrierImpact: metrics_lumped,
    VehicleImpact: metrics_lumped,
    SledTest: metrics_lumped,
    BarrierImpact3D: metrics3d,
    VehicleImpact3D: metrics3d,
    OccupantSled: occupant_injury,
}


def metrics(result: Result) -> Metrics | OccupantInjury:
    """All metrics of a Result, by its scenario type (see :data:`METRICS`)."""
    for cls in type(result.scenario).__mro__:
        if cls in METRICS:
            return METRICS[cls](result)
    raise ValueError(f"metrics: no metrics for scenario {result.scenario.kind!r}")


def metrics_many(results: Sequence[Result]) -> list[Metrics | OccupantInjury]:
    """:func:`metrics` of each Result, those of the 1-D family together
    (:func:`metrics_lumped_many`: their filters vectorised across the Results); equal to
    the one-by-one metrics, in the order given."""
    out: list[Metrics | OccupantInjury | None] = [None] * len(results)
    lumped = [k for k, r in enumerate(results) if _family(r) is metrics_lumped]
    for k, m in zip(lumped, metrics_lumped_many([results[k] for k in lumped]), strict=True):
        out[k] = m
    for k, r in enumerate(results):
        if out[k] is None:
            out[k] = metrics(r)
    return out  # type: ignore[return-value]


def _family(result: Result) -> Callable[[Result], Metrics | OccupantInjury] | None:
    for cls in type(result.scenario).__mro__:
        if cls in METRICS:
            return METRICS[cls]
    return None
