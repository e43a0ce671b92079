"""Lumped-parameter crash models as frozen, validated, keyword-only dataclasses (SI units).

Validation happens at construction: a bad value raises :class:`ValueError` naming the
field, the value and the rule. Nothing is silently clipped.

Modules: :mod:`~mjcrash.model.checks` (the field checks), :mod:`~mjcrash.model.elements`
(element laws and their conventions), :mod:`~mjcrash.model.vehicle` (masses, vehicles),
:mod:`~mjcrash.model.pulses` (sled pulses), :mod:`~mjcrash.model.scenario` (1-D
scenarios), :mod:`~mjcrash.model.planar` (3D vehicles), :mod:`~mjcrash.model.barriers`
(3D partners), :mod:`~mjcrash.model.scenario3d` (3D scenarios) and
:mod:`~mjcrash.model.layout` (their initial geometry). Every public name is re-exported
here: ``from mjcrash.model import Crush, Vehicle3D, layout``.
"""

from .barriers import (
    BARRIER_TYPES,
    EDGE_TOL,
    ODB_LOADING,
    ODB_UNLOADING,
    AnyBarrier,
    DeformableBarrier,
    OffsetBarrier,
    Pole,
    RigidWall,
    Side,
)
from .elements import (
    BARRIER,
    ELEMENT_TYPES,
    EXTERNAL,
    SLED,
    AnyElement,
    Belt,
    Crush,
    Damper,
    Element,
    Form,
    Kelvin,
    Maxwell,
    OneSided,
    SeriesSolid,
    Spring,
    StandardSolid,
)
from .layout import (
    BARRIER_HALF_HEIGHT,
    BARRIER_MARGIN,
    BARRIER_THICKNESS,
    Layout,
    VehiclePose,
    layout,
)
from .outline import ROWS, Cell, Outline, scaled_element
from .planar import (
    CELL_Z,
    FACE_Z0,
    OVERLAP_TOL,
    RESERVED,
    SCENARIO_TYPES_3D,
    BarrierImpact3D,
    BumperBeam,
    PoleMissWarning,
    Vehicle3D,
    VehicleImpact3D,
    yaw_inertia_of_box,
)
from .pulses import PULSE_TYPES, HalfSinePulse, Pulse, SinePulse, TablePulse, TeswPulse
from .scenario import (
    SCENARIO_TYPES,
    AnyScenario,
    BarrierImpact,
    Scenario,
    SledTest,
    VehicleImpact,
)
from .vehicle import Mass, Vehicle
from .wheel import Wheel, WheelLump

__all__ = [
    "BARRIER", "BARRIER_HALF_HEIGHT", "BARRIER_MARGIN", "BARRIER_THICKNESS", "BARRIER_TYPES",
    "CELL_Z", "EDGE_TOL", "ELEMENT_TYPES", "EXTERNAL", "FACE_Z0", "ODB_LOADING",
    "ODB_UNLOADING", "OVERLAP_TOL", "PULSE_TYPES", "RESERVED", "ROWS",
    "SCENARIO_TYPES", "SCENARIO_TYPES_3D", "SLED", "AnyBarrier", "AnyElement", "AnyScenario",
    "BarrierImpact", "BarrierImpact3D", "Belt", "BumperBeam", "Cell", "Crush", "Damper",
    "DeformableBarrier", "Element", "Form", "HalfSinePulse", "Kelvin", "Layout", "Mass",
    "Maxwell", "OffsetBarrier", "OneSided", "Outline", "Pole", "PoleMissWarning", "Pulse",
    "RigidWall", "Scenario", "SeriesSolid", "Side", "SinePulse", "SledTest", "Spring",
    "StandardSolid", "TablePulse", "TeswPulse", "Vehicle", "Vehicle3D", "VehicleImpact",
    "VehicleImpact3D", "VehiclePose", "Wheel", "WheelLump", "layout", "scaled_element",
    "yaw_inertia_of_box",
]
