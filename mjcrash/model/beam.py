"""A bumper beam: the lateral coupling of a 3D vehicle's neighbouring cells along a row
(SI, no MuJoCo): ``Vehicle3D.beam`` across the front, ``rear_beam`` across the rear,
``side_beam`` along both sides (sill and door beams).

Each pair of neighbouring cells of the row is joined by a link on their relative crush
(a MuJoCo tendon spring with ``springyield``: elastic, perfectly plastic, with viscous
damping), so that a narrow partner also loads the cells beside it and a stiff rail
spreads its load into the structure behind the cells next to it.

Its stiffness is given one of two ways:

* ``shear_stiffness`` (N): the force a link carries per unit slope of the dent along
  the row. Cells a pitch p apart are joined by links of ``shear_stiffness / p`` N/m
  each, so the beam is the same beam at any cell width: a
  string on the cells' crush laws, which spreads a load over about
  ``sqrt(shear_stiffness / b)`` each side (b: the cells' loading stiffness per unit
  width and crush, N/m^2). Why it matters: without it the only lateral coupling of the
  cells is their contact with the partner, whose reach is about a cell, so the deepest
  crush behind a stiff feature changes with the cell width
  (``analysis/report/cell_convergence.md``, its last section; with beams of this kind
  on every row: ``python analysis/cell_convergence.py --beam N``).
* ``k`` (N/m): the stiffness of one link, whatever the cells' pitch (so halving the
  cell width doubles the links and the beam's stiffness per width with them).

``yield_force`` (N) is a link's force at which it bends plastically (a yielded link
passes that force whatever the slope, so where the links yield, beside a pole, the beam
no longer sets a length of its own), ``c`` (N s/m) a link's damping. The timestep rule
treats the links as it treats the crush laws' unloading branches
(:mod:`mjcrash.engine.build_planar`): they couple light cells to each other, and their
fast modes carry no part of the crash pulse.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from .checks import fail as _fail
from .checks import nonnegative as _nonnegative
from .checks import positive as _positive
from .meta import quantity

__all__ = ["BumperBeam"]


@dataclass(frozen=True, kw_only=True)
class BumperBeam:
    """The bumper beam between neighbouring cells of a row (see the module docstring).

    Attributes:
        k: N/m, stiffness of one link (0: none).
        shear_stiffness: N, force of a link per unit slope of the dent: links of
            shear_stiffness / pitch N/m (0: none). At most one of k, shear_stiffness.
        yield_force: N, force at which a link bends plastically (> 0).
        c: N s/m, damping of one link.
    """

    k: float = field(default=0.0, metadata=quantity("stiffness"))
    shear_stiffness: float = field(default=0.0, metadata=quantity("force"))
    yield_force: float = field(default=15.0e3, metadata=quantity("force"))
    c: float = field(default=0.0, metadata=quantity("damping"))

    def __post_init__(self) -> None:
        o = "BumperBeam"
        object.__setattr__(self, "k", _nonnegative(o, "k", self.k))
        object.__setattr__(self, "shear_stiffness",
                           _nonnegative(o, "shear_stiffness", self.shear_stiffness))
        if self.k > 0.0 and self.shear_stiffness > 0.0:
            _fail(o, "shear_stiffness", self.shear_stiffness,
                  f"give k (per link, {self.k:g} N/m) or shear_stiffness (per unit slope, "
                  "N), not both")
        object.__setattr__(self, "yield_force", _positive(o, "yield_force", self.yield_force))
        object.__setattr__(self, "c", _nonnegative(o, "c", self.c))

    @property
    def enabled(self) -> bool:
        """Whether the beam has any link (stiffness or damping)."""
        return self.k > 0.0 or self.shear_stiffness > 0.0 or self.c > 0.0

    def link_stiffness(self, pitch: float) -> float:
        """N/m, one link's stiffness between cells ``pitch`` m apart."""
        return self.shear_stiffness / pitch if self.shear_stiffness > 0.0 else self.k
