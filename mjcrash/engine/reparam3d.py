"""Re-parameterise a compiled 3D model for a case that differs only in where and how fast
its vehicles meet: speeds, headings, overlap, offset, impact angle, wall angle.

3D sweeps mostly vary the impact: speed (delta-V and crush against speed), overlap and
angle (the glancing map). None of that changes a 3D model's bodies, laws or outline:
it places the vehicles' root bodies, orients their world-axis slides, sets the impact
keyframe and places (and, for a rigid wall, sizes) the barrier's shapes.
:class:`Reparameteriser3D` derives such a case's built model from an already-built
template: a copy of the compiled model with

* each vehicle's root body ``pos`` and ``quat`` and its ``x``, ``y`` slides' axes (world
  axes in the body frame), and ``key_qvel`` (its (vx, vy) on those slides);
* the barrier's rigid shapes (body ``pos``/``quat``; for a box that changes size its
  mass and inertia from the geom, geom ``pos``, ``size``, ``rbound``, ``aabb``);
* the derived constants: ``mj_setConst`` and :func:`.reparam.set_stat` (``stat``),
  where a vehicle or a shape moved;
* where a vehicle moved, the timestep rule's rates, from the derived model by the build's
  own function
  (:func:`.build_planar.model_rates`: the mass matrix of a turned vehicle moves in its
  last bits, and with it omega_max), and where they move the contact time constant
  (``geom_solref``, the hard stops' ``jnt_solref``);

and the template's MjSpec copied with the same values (it compiles to the same model).
A case whose rates give another timestep, whose deformable barrier faces or pole move
or resize, or that differs in anything else (masses, laws, outline, friction, duration)
is built in full (never wrong, only slower).

``tests/engine/test_reparam3d.py`` checks field by field, and the MJB byte by byte,
that a derived model equals a fresh build's, and that the Results are equal.
"""

from __future__ import annotations

import copy
import math
from dataclasses import dataclass, field, replace

import mujoco
import numpy as np

from ..model import BarrierImpact3D, Scenario, VehicleImpact3D
from ..model.barriers import OffsetBarrier, Pole, RigidWall
from ..model.layout import Layout, layout
from .build_planar import (
    CONTACT_DAMPRATIO,
    UNLOADING_MARGIN,
    BuiltModel3D,
    build3d,
    model_rates,
    shape_body,
    timestep_where,
)
from .reparam import set_stat
from .spec import KEYFRAME
from .timestep import H_RATE_EXPLICIT_PLANAR, choose_timestep
from .vehicle3d import yaw_quat

__all__ = ["IMPACT_FIELDS", "Reparameteriser3D"]

#: the scenario fields a derived case may change, per 3D scenario type
IMPACT_FIELDS: dict[type, tuple[str, ...]] = {
    BarrierImpact3D: ("speed", "heading"),
    VehicleImpact3D: ("speed_a", "speed_b", "heading", "offset", "longitudinal",
                      "impact_angle", "overlap", "overlap_width", "overlap_side", "crab_a",
                      "crab_b"),
}
#: the barrier fields a derived case may change, per barrier type (those that only place
#: or size rigid shapes)
BARRIER_FIELDS: dict[type, tuple[str, ...]] = {
    RigidWall: ("angle",), OffsetBarrier: ("overlap", "side"), Pole: ("offset",),
}

_BODY, _GEOM, _JOINT = (mujoco.mjtObj.mjOBJ_BODY, mujoco.mjtObj.mjOBJ_GEOM,
                        mujoco.mjtObj.mjOBJ_JOINT)


@dataclass(frozen=True, eq=False)
class Reparameteriser3D:
    """Derives the built models of impact variants of a built 3D ``template`` (see the
    module docstring): ``rep(scenario)`` equals ``build(scenario)`` field by field, or
    is that build where the case cannot be derived. Not thread-safe (one scratch
    ``mjData``)."""

    template: BuiltModel3D
    impact_fields: tuple[str, ...]
    data: mujoco.MjData = field(repr=False)

    @classmethod
    def of(cls, template: object) -> Reparameteriser3D | None:
        """The reparameteriser of a built 3D model (one that keeps its timestep rule's
        inputs), else None."""
        if not isinstance(template, BuiltModel3D) or not template.law_rows:
            return None
        names = IMPACT_FIELDS.get(type(template.scenario))
        if names is None:
            return None
        return cls(template=template, impact_fields=names,
                   data=mujoco.MjData(template.model))

    def matches(self, scenario: Scenario) -> bool:
        """True when ``scenario`` differs from the template's only in its impact (the
        fields of :data:`IMPACT_FIELDS` and :data:`BARRIER_FIELDS`) and its layout keeps
        the template's vehicles, faces and shapes' kinds (a pole of the same size)."""
        return self._matching_layout(scenario) is not None

    def _matching_layout(self, scenario: Scenario) -> Layout | None:
        """The layout of ``scenario`` where it :meth:`matches`, else None."""
        tmpl = self.template.scenario
        if type(scenario) is not type(tmpl):
            return None
        changes = {n: getattr(tmpl, n) for n in self.impact_fields}
        if isinstance(tmpl, BarrierImpact3D):
            b, tb = scenario.barrier, tmpl.barrier  # type: ignore[attr-defined]
            if type(b) is not type(tb):
                return None
            movable = BARRIER_FIELDS.get(type(tb), ())
            changes["barrier"] = replace(b, **{n: getattr(tb, n) for n in movable}) \
                if movable else b
        try:
            same_impact = replace(scenario, **changes)
        except ValueError:  # the mixed fields do not make a valid scenario
            return None
        if same_impact != tmpl:
            return None
        lay = layout(scenario)
        return lay if self._layout_compatible(lay) else None

    def _layout_compatible(self, lay: Layout) -> bool:
        old = self.template.layout
        if lay.faces != old.faces or len(lay.shapes) != len(old.shapes):
            return False
        if [v.name for v in lay.vehicles] != [v.name for v in old.vehicles]:
            return False
        for new, was in zip(lay.shapes, old.shapes, strict=True):
            if new[:2] != was[:2] or (new[4] != was[4] and new[1] != "box"):
                return False
        return True

    def __call__(self, scenario: Scenario) -> BuiltModel3D:
        """The built model of ``scenario`` (a full build where it cannot be derived)."""
        derived = self.derive(scenario)
        return derived if derived is not None else build3d(scenario)

    def derive(self, scenario: Scenario) -> BuiltModel3D | None:
        """The derived built model of ``scenario``, or None where it must be built in
        full (it does not match, or its rates give another timestep)."""
        lay = self._matching_layout(scenario)
        if lay is None:
            return None
        t = self.template
        model = copy.copy(t.model)
        spec = t.spec.copy()
        qvel = np.zeros(model.nv)
        vehicles = []
        moved = False  # a vehicle placed or turned: the mass matrix and the rates move
        for slot, pose in zip(t.vehicles, lay.vehicles, strict=True):
            qvel[slot.dof_x] = pose.vx
            qvel[slot.dof_y] = pose.vy
            vehicles.append(replace(slot, x0=pose.x, y0=pose.y, heading0=pose.heading,
                                    vx0=pose.vx, vy0=pose.vy))
            if (pose.x, pose.y, pose.heading) == (slot.x0, slot.y0, slot.heading0):
                continue
            moved = True
            c, s = math.cos(pose.heading), math.sin(pose.heading)
            body = f"{slot.name}/body"
            model.body_pos[slot.body] = [pose.x, pose.y, 0.0]
            model.body_quat[slot.body] = yaw_quat(pose.heading)
            sb = spec.body(body)
            sb.pos = [pose.x, pose.y, 0.0]
            sb.quat = yaw_quat(pose.heading)
            for axis_name, axis in (("x", [c, -s, 0.0]), ("y", [s, c, 0.0])):
                jname = f"{slot.name}/{axis_name}"
                model.jnt_axis[mujoco.mj_name2id(model, _JOINT, jname)] = axis
                spec.joint(jname).axis = axis
        model.key_qvel[0] = qvel
        spec.key(KEYFRAME).qvel = [float(x) for x in qvel]
        reshaped = False  # a barrier shape moved or resized: only the constants move
        for shape, was in zip(lay.shapes, t.layout.shapes, strict=True):
            if shape != was:
                _place_shape(model, spec, shape)
                reshaped = True
        if moved or reshaped:
            mujoco.mj_setConst(model, self.data)
            set_stat(model, self.data)
        if not moved:  # the speeds and the barrier's shapes enter no rate
            return replace(t, scenario=scenario, spec=spec, model=model,
                           vehicles=tuple(vehicles), layout=lay)
        w_load, w_unload, rate = model_rates(model, t.law_rows, t.tyre_rows)
        omega_max = max(w_load, rate, w_unload / UNLOADING_MARGIN)
        h = choose_timestep(scenario, omega_max, explicit_rate=rate,
                            explicit_limit=H_RATE_EXPLICIT_PLANAR,
                            where=timestep_where(w_unload))
        if h != t.timestep:
            return None
        tau = 1.0 / (CONTACT_DAMPRATIO * omega_max)
        if tau != t.contact_timeconst:
            _retime_contacts(model, spec, t.contact_timeconst, tau)
        return replace(t, scenario=scenario, spec=spec, model=model,
                       vehicles=tuple(vehicles), layout=lay, omega_max=omega_max,
                       contact_timeconst=tau, omega_loading=w_load,
                       omega_unloading=w_unload)


def _place_shape(model: mujoco.MjModel, spec: mujoco.MjSpec, shape: tuple) -> None:
    """Move (and, for a box, size) a barrier shape of the layout, in the model and the
    spec, as the build places it."""
    name, kind, (cx, cy), yaw, size = shape
    body_name = f"barrier/{shape_body(name)}"
    bid = mujoco.mj_name2id(model, _BODY, body_name)
    gid = mujoco.mj_name2id(model, _GEOM, body_name)
    sb, sg = spec.body(body_name), spec.geom(body_name)
    model.body_pos[bid] = [cx, cy, 0.0]
    model.body_quat[bid] = yaw_quat(yaw)
    sb.pos = [cx, cy, 0.0]
    sb.quat = yaw_quat(yaw)
    if kind != "box":  # a cylinder (the pole) only moves: matches() holds its size
        return
    model.geom_pos[gid] = [0.0, 0.0, size[2]]
    model.geom_size[gid] = size
    model.geom_rbound[gid] = math.sqrt(size[0] * size[0] + size[1] * size[1]
                                       + size[2] * size[2])
    model.geom_aabb[gid] = [0.0, 0.0, 0.0, *size]
    # the static shape's mass and inertia from its geom, as the compiler computes a
    # box's (they move no dof, but the model must be the build's)
    mass = sg.density * (size[0] * size[1] * size[2] * 8)
    model.body_mass[bid] = mass
    model.body_inertia[bid] = [mass * (size[1] * size[1] + size[2] * size[2]) / 3,
                               mass * (size[0] * size[0] + size[2] * size[2]) / 3,
                               mass * (size[0] * size[0] + size[1] * size[1]) / 3]
    model.body_ipos[bid] = [0.0, 0.0, size[2]]
    sg.pos = [0.0, 0.0, size[2]]
    sg.size = list(size)


def _retime_contacts(model: mujoco.MjModel, spec: mujoco.MjSpec, old: float,
                     new: float) -> None:
    """Give every contact and hard stop that has the time constant ``old`` the time
    constant ``new`` (s), in the model and the spec."""
    for g in np.flatnonzero(model.geom_solref[:, 0] == old):
        model.geom_solref[g, 0] = new
        sg = spec.geom(mujoco.mj_id2name(model, _GEOM, int(g)))
        sg.solref = [new, float(model.geom_solref[g, 1])]
    for j in np.flatnonzero(model.jnt_solref[:, 0] == old):
        model.jnt_solref[j, 0] = new
        sj = spec.joint(mujoco.mj_id2name(model, _JOINT, int(j)))
        sj.solref_limit = [new, float(model.jnt_solref[j, 1])]
