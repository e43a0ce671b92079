"""Re-parameterise a compiled 3D model for a case that differs only in its speeds.

A 3D sweep over the impact speed (the most common one: delta-V and crush against speed)
compiles the same model again and again: the speeds enter a 3D model only through its
impact keyframe (each vehicle's world velocity on its slides) and, for a rigid wall,
the wall's length (it is made long enough for the vehicle to slide along it for the
whole run). :class:`Reparameteriser3D` derives such a case's built model from an
already-built template: a copy of the compiled model with

* ``key_qvel``: each vehicle's (vx, vy) on its ``x``, ``y`` slides, as the build writes
  them;
* the barrier's rigid shapes (body ``pos``/``quat``, its mass and inertia from the
  geom, geom ``pos``, ``size``, ``rbound``, ``aabb``) where the case's layout moves or
  resizes them (boxes only: a pole or a block that changes is another structure);
* the derived constants: ``mj_setConst`` and :func:`.reparam.set_stat` (``stat``);

and the template's MjSpec copied with the same values (it compiles to the same model).
Everything else (the outline, the laws, the timestep rule's rates, the contact
parameters) does not depend on the speeds, so it is the template's.

Exactness: a case is derived only when its scenario, with the template's speeds
written in, equals the template's scenario, and its layout puts the vehicles where the
template's does; otherwise it is built in full (never wrong, only slower).
``tests/engine/test_reparam3d.py`` checks field by field, and the MJB byte by byte,
that a derived model equals a fresh build's, and that the Results are equal.

Chosen over re-parameterising every value of a 3D model (masses, laws, outline
factors): those move the cells' masses and stiffnesses, hence the timestep rule's
eigenvalues, the contact time constant and the hard stops' softness, which only the
build computes; a build that rewrote all of that would be the build again.
"""

from __future__ import annotations

import copy
import math
from dataclasses import dataclass, field, replace

import mujoco
import numpy as np

from ..model import BarrierImpact3D, Scenario, VehicleImpact3D
from ..model.layout import Layout, layout
from .build_planar import BuiltModel3D, shape_body, yaw_quat
from .reparam import set_stat
from .spec import KEYFRAME

__all__ = ["Reparameteriser3D", "SPEED_FIELDS"]

#: the scenario fields a derived case may change, per 3D scenario type
SPEED_FIELDS: dict[type, tuple[str, ...]] = {
    BarrierImpact3D: ("speed",),
    VehicleImpact3D: ("speed_a", "speed_b"),
}

_BODY, _GEOM = mujoco.mjtObj.mjOBJ_BODY, mujoco.mjtObj.mjOBJ_GEOM


@dataclass(frozen=True, eq=False)
class Reparameteriser3D:
    """Derives the built models of speed-only variants of a built 3D ``template`` (see
    the module docstring): ``rep(scenario)`` equals ``build(scenario)`` field by field
    when :meth:`matches` is true. Not thread-safe (one scratch ``mjData``)."""

    template: BuiltModel3D
    speed_fields: tuple[str, ...]
    data: mujoco.MjData = field(repr=False)

    @classmethod
    def of(cls, template: object) -> Reparameteriser3D | None:
        """The reparameteriser of a built 3D model, else None."""
        if not isinstance(template, BuiltModel3D):
            return None
        names = SPEED_FIELDS.get(type(template.scenario))
        if names is None:
            return None
        return cls(template=template, speed_fields=names,
                   data=mujoco.MjData(template.model))

    def matches(self, scenario: Scenario) -> bool:
        """True when ``scenario`` differs from the template's only in its speeds and
        its layout keeps the template's poses and shapes' kinds."""
        tmpl = self.template.scenario
        if type(scenario) is not type(tmpl):
            return False
        same_speeds = replace(scenario, **{n: getattr(tmpl, n) for n in self.speed_fields})
        if same_speeds != tmpl:
            return False
        return self._layout_compatible(layout(scenario))

    def _layout_compatible(self, lay: Layout) -> bool:
        old = self.template.layout
        if lay.faces != old.faces or len(lay.shapes) != len(old.shapes):
            return False
        if [(v.name, v.x, v.y, v.heading) for v in lay.vehicles] != \
                [(v.name, v.x, v.y, v.heading) for v in old.vehicles]:
            return False
        for new, was in zip(lay.shapes, old.shapes, strict=True):
            if new[:2] != was[:2] or (new != was and new[1] != "box"):
                return False
        return True

    def __call__(self, scenario: Scenario) -> BuiltModel3D:
        """The built model of ``scenario`` (which must match: :meth:`matches`)."""
        t = self.template
        lay = layout(scenario)
        model = copy.copy(t.model)
        spec = t.spec.copy()
        qvel = np.zeros(model.nv)
        vehicles = []
        for slot, pose in zip(t.vehicles, lay.vehicles, strict=True):
            qvel[slot.dof_x] = pose.vx
            qvel[slot.dof_y] = pose.vy
            vehicles.append(replace(slot, vx0=pose.vx, vy0=pose.vy))
        model.key_qvel[0] = qvel
        spec.key(KEYFRAME).qvel = [float(x) for x in qvel]
        moved = False
        for shape, was in zip(lay.shapes, t.layout.shapes, strict=True):
            if shape == was:
                continue
            moved = True
            name, _kind, (cx, cy), yaw, size = shape
            body_name = f"barrier/{shape_body(name)}"
            bid = mujoco.mj_name2id(model, _BODY, body_name)
            gid = mujoco.mj_name2id(model, _GEOM, body_name)
            model.body_pos[bid] = [cx, cy, 0.0]
            model.body_quat[bid] = yaw_quat(yaw)
            model.geom_pos[gid] = [0.0, 0.0, size[2]]
            model.geom_size[gid] = size
            model.geom_rbound[gid] = math.sqrt(size[0] * size[0] + size[1] * size[1]
                                               + size[2] * size[2])
            model.geom_aabb[gid] = [0.0, 0.0, 0.0, *size]
            sb, sg = spec.body(body_name), spec.geom(body_name)
            # the static shape's mass and inertia from its geom, as the compiler
            # computes a box's (they move no dof, but the model must be the build's)
            mass = sg.density * (size[0] * size[1] * size[2] * 8)
            model.body_mass[bid] = mass
            model.body_inertia[bid] = [mass * (size[1] * size[1] + size[2] * size[2]) / 3,
                                       mass * (size[0] * size[0] + size[2] * size[2]) / 3,
                                       mass * (size[0] * size[0] + size[1] * size[1]) / 3]
            model.body_ipos[bid] = [0.0, 0.0, size[2]]
            sb.pos = [cx, cy, 0.0]
            sb.quat = yaw_quat(yaw)
            sg.pos = [0.0, 0.0, size[2]]
            sg.size = list(size)
        if moved:
            mujoco.mj_setConst(model, self.data)
            set_stat(model, self.data)
        return replace(t, scenario=scenario, spec=spec, model=model,
                       vehicles=tuple(vehicles), layout=lay)
