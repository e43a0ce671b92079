"""Building a sweep's cases without recompiling what they share.

:class:`CaseBuilder` builds the first case of each structure in full and derives the
others from it by writing values into a copy of its compiled model: every value of a
1-D case (:class:`.reparam.Reparameteriser`), the impact of a 3D case (speeds, headings,
overlap, offset, angles: :class:`.reparam3d.Reparameteriser3D`). A case it cannot
derive is built in full. The derived models equal fresh builds field by field
(``tests/engine/test_reparam.py``, ``tests/engine/test_reparam3d.py``).
"""

from __future__ import annotations

from ..model import Scenario
from .build_lumped import build as build_lumped
from .build_lumped import plan
from .reparam import Reparameteriser
from .reparam3d import Reparameteriser3D
from .slots import Built
from .table import family_of

__all__ = ["CaseBuilder", "rebuild_like"]


class CaseBuilder:
    """Builds the cases of a sweep: the first case of each 1-D structure in full, the
    others derived from it (:class:`~.reparam.Reparameteriser`); the first 3D case of
    each structure in full, its impact variants derived from it
    (:class:`~.reparam3d.Reparameteriser3D`); other families in full. Not thread-safe:
    one per thread."""

    def __init__(self) -> None:
        self._reps: dict[tuple, Reparameteriser | None] = {}
        self._reps3d: list[Reparameteriser3D] = []

    def __call__(self, scenario: Scenario) -> Built:
        """The built model of ``scenario``, equal to ``build(scenario)``."""
        family = family_of(scenario)
        if family.build is not build_lumped:
            for rep3 in self._reps3d:
                derived = rep3.derive(scenario)
                if derived is not None:
                    return derived
            built = family.build(scenario)
            rep3 = Reparameteriser3D.of(built)
            if rep3 is not None:
                self._reps3d.append(rep3)
            return built
        pl = plan(scenario)
        key = pl.structure()
        rep = self._reps.get(key)
        if rep is not None:
            return rep.from_plan(pl)
        built = build_lumped(scenario)
        if key not in self._reps:
            self._reps[key] = Reparameteriser.of(built)
        return built


def rebuild_like(template: Built, scenario: Scenario) -> Built:
    """The built model of ``scenario``, derived from ``template`` by writing the fields
    that differ where both have one structure (a 3D template: where only the impact
    differs), else a full build (:func:`mjcrash.engine.build`). Equal, field by field, to
    a fresh build. For many cases keep one :class:`CaseBuilder` instead (it keeps its
    templates and their index maps)."""
    rep3 = Reparameteriser3D.of(template)
    if rep3 is not None:
        return rep3(scenario)
    rep = Reparameteriser.of(template)
    return family_of(scenario).build(scenario) if rep is None else rep(scenario)
