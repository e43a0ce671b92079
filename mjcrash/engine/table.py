"""The one table from scenario type to its engine family: how it is built and reduced.

A new scenario is a new row here (a builder, a reducer and what the recorder must
keep), not a branch in every module.
"""

from __future__ import annotations

import contextlib
from collections.abc import Callable
from dataclasses import dataclass

from ..blas import one_blas_thread
from ..model import (
    BarrierImpact,
    BarrierImpact3D,
    Scenario,
    SledTest,
    VehicleImpact,
    VehicleImpact3D,
)
from ..model.occupant_sled import OccupantSled
from ..result import Result
from . import (
    build_lumped,
    build_planar,
    occupant_build,
    occupant_reduce,
    reduce_lumped,
    reduce_planar,
)
from .slots import Built


@dataclass(frozen=True)
class Family:
    """How one family of scenarios runs.

    name: "lumped" (1-D), "planar" (3D) or "occupant" (the multibody occupant sled).
    build: scenario -> built model. reduce: (built model, recorded steps, energy
    tolerance) -> Result. constraint: the recorder keeps constraint forces and plastic
    ranges (contact). extra: further MuJoCo fields the reducer needs recorded.
    """

    name: str
    build: Callable[[Scenario], Built]
    reduce: Callable[..., Result]
    constraint: bool
    extra: tuple[str, ...] = ()


LUMPED = Family("lumped", build_lumped.build, reduce_lumped.reduce, constraint=False)
PLANAR = Family("planar", build_planar.build3d, reduce_planar.reduce3d, constraint=True)
OCCUPANT = Family("occupant", occupant_build.build_occupant_sled, occupant_reduce.reduce_steps,
                  constraint=False, extra=occupant_reduce.OCCUPANT_FIELDS)

#: scenario type -> its family
FAMILIES: dict[type, Family] = {
    BarrierImpact: LUMPED,
    VehicleImpact: LUMPED,
    SledTest: LUMPED,
    BarrierImpact3D: PLANAR,
    VehicleImpact3D: PLANAR,
    OccupantSled: OCCUPANT,
}


def family_of(scenario: Scenario | type) -> Family:
    """The family of a scenario (or scenario type); ValueError for an unknown type."""
    kind = scenario if isinstance(scenario, type) else type(scenario)
    for cls in kind.__mro__:
        if cls in FAMILIES:
            return FAMILIES[cls]
    raise ValueError(f"scenario {kind.__name__}: not a scenario type mjcrash can build "
                     f"(known: {', '.join(t.__name__ for t in FAMILIES)})")


def register(scenario_type: type, family: Family) -> None:
    """Add a row to the table (for scenario types defined outside the package)."""
    FAMILIES[scenario_type] = family


def blas_scope(family: Family) -> contextlib.AbstractContextManager[None]:
    """Where a family's reduction runs: 3D and occupant models (nv 40-290) on one BLAS
    thread (:func:`mjcrash.blas.one_blas_thread`: their [n, nv] products spun
    OpenBLAS's threads for a third of a 3D reduction's CPU, at the same wall time);
    1-D models (nv about 5) stay below OpenBLAS's threading size: no scope."""
    return contextlib.nullcontext() if family.name == "lumped" else one_blas_thread()
