"""The engine: the only layer that imports mujoco (with the plugin loader in it).

scenario -> :func:`build` (typed pending elements wired into an MjSpec, the timestep
rule; or, for a case of a structure already built, :class:`CaseBuilder` /
:func:`rebuild_like`: the built model's values rewritten, no compile: any value of a
1-D case, :class:`Reparameteriser`; the impact of a 3D case, :class:`Reparameteriser3D`) ->
:func:`record_many` (one ``mujoco.batch`` recorder) -> the family's reducer (one energy
ledger) -> :class:`mjcrash.result.Result`. :mod:`.table` maps each scenario
type to its family (builder, reducer).
"""

from __future__ import annotations

from collections.abc import Sequence

from ..model import Scenario
from ..result import Result
from . import templates
from .build_lumped import INTERFACE, BuiltModel
from .build_planar import CONTACT_IMPEDANCE, TYRE_SLIP, BuiltModel3D, VehicleSlot, build3d
from .case_builder import CaseBuilder, rebuild_like
from .ledger import (
    ENERGY_TOLERANCE,
    SimulationError,
    check_energy,
    element_elastic,
    element_force,
)
from .plugin import ensure_plugin_loaded, plugin_path
from .record import MEMORY_BUDGET, RECORD, Steps, record_bytes
from .record import record_many as _record_many
from .reduce_planar import Kinematics, vehicle_kinematics
from .reparam import Reparameteriser
from .reparam3d import Reparameteriser3D
from .slots import Built, ElementSlot, MassSlot
from .spec import KEYFRAME
from .spec import without_crush_actuators as _bare
from .table import FAMILIES, Family, blas_scope, family_of, register
from .timestep import H_OMEGA_MAX, choose_timestep

__all__ = [
    "Built",
    "BuiltModel",
    "BuiltModel3D",
    "CaseBuilder",
    "CONTACT_IMPEDANCE",
    "ENERGY_TOLERANCE",
    "ElementSlot",
    "FAMILIES",
    "Family",
    "H_OMEGA_MAX",
    "INTERFACE",
    "KEYFRAME",
    "Kinematics",
    "MEMORY_BUDGET",
    "MassSlot",
    "RECORD",
    "Reparameteriser",
    "Reparameteriser3D",
    "SimulationError",
    "Steps",
    "TYRE_SLIP",
    "VehicleSlot",
    "build",
    "build3d",
    "templates",
    "check_energy",
    "choose_timestep",
    "element_elastic",
    "element_force",
    "ensure_plugin_loaded",
    "family_of",
    "nsteps",
    "plugin_path",
    "record",
    "record_many",
    "record_bytes",
    "rebuild_like",
    "reduce",
    "register",
    "run",
    "simulate",
    "vehicle_kinematics",
    "without_crush_actuators",
]


def build(scenario: Scenario) -> Built:
    """Compile a scenario into a MuJoCo model with its family's builder."""
    return family_of(scenario).build(scenario)


def nsteps(built: Built) -> int:
    """Integration steps for the scenario's duration."""
    return built.nsteps


def record_many(builts: Sequence[Built], *, nthread: int = 0,
                memory_budget: float | None = None) -> list[Steps]:
    """Run several built models of one structure in mujoco.batch C threads, recording
    every step of each (bit for bit those of each model run alone). Records beyond
    ``memory_budget`` bytes (None: 2 GB) are refused before the run (SimulationError)."""
    family = family_of(builts[0].scenario)
    return _record_many(builts, nthread=nthread, memory_budget=memory_budget,
                        constraint=family.constraint, extra=family.extra)


def record(built: Built, *, memory_budget: float | None = None) -> Steps:
    """Run one built model from its impact keyframe and record every step."""
    return record_many([built], nthread=1, memory_budget=memory_budget)[0]


def reduce(built: Built, steps: Steps, *, energy_tolerance: float = ENERGY_TOLERANCE) -> Result:
    """Turn the recorded steps of a run into a Result (raises SimulationError). 3D and
    occupant models reduce on one BLAS thread (:func:`blas_scope`)."""
    family = family_of(built.scenario)
    with blas_scope(family):
        return family.reduce(built, steps, energy_tolerance=energy_tolerance)


def run(built: Built, *, energy_tolerance: float = ENERGY_TOLERANCE,
        memory_budget: float | None = None) -> Result:
    """Run a built scenario and reduce it to a Result (raises SimulationError)."""
    return reduce(built, record(built, memory_budget=memory_budget),
                  energy_tolerance=energy_tolerance)


def simulate(scenario: Scenario, *, energy_tolerance: float = ENERGY_TOLERANCE,
             memory_budget: float | None = None) -> Result:
    """Build and run a scenario (records beyond ``memory_budget`` bytes, None: 2 GB, are
    refused before the run)."""
    return run(build(scenario), energy_tolerance=energy_tolerance,
               memory_budget=memory_budget)


def without_crush_actuators(built: Built):
    """The built model with its plugin actuators removed (bare MuJoCo's rate on the same
    model, the limit the benchmarks compare against): a ``mujoco.MjModel``."""
    return _bare(built.spec, built.timestep)

