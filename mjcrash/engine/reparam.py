"""Re-parameterise a compiled 1-D model: a sweep case's model without a rebuild.

A sweep's cases mostly share one structure and differ in values (speeds, masses,
element laws). :class:`Reparameteriser` derives a case's built model from an
already-built one of the same structure: it plans the case
(:func:`.build_lumped.plan`, no MuJoCo call; the timestep rule's eigenproblems are the
build's own, on the plan's mass and law matrices), copies the template's compiled model
and writes the fields a fresh compile gives differently:

* ``opt.timestep``; per mass ``body_mass``, ``body_inertia``, ``body_pos``,
  ``body_ipos``, and its block geom's ``geom_size``, ``geom_rbound``, ``geom_aabb``;
* per plain tendon law ``tendon_stiffness``, ``tendon_damping``,
  ``tendon_lengthspring``, ``tendon_armature`` (a compensated damper's h c / 2); the
  plugin laws' and sled pulses' parameters in ``numeric_data``;
* the constants a compile derives: ``mj_setConst`` (subtree masses, inverse weights,
  ``dof_M0``, ``actuator_acc0``, ...) and :func:`set_stat` (``stat``, which
  ``mj_setConst`` leaves alone in MuJoCo 4.0.1);
* ``key_qpos`` and ``key_qvel``: v0, then the half kick v0 - h a0 / 2 from the impact
  state of the written model, as the build computes it.

Exactness: the case's plan must have the template's
:meth:`~.build_lumped.LumpedPlan.structure` (object names, counts and order, the joints
of each tendon, law kinds and parameter sizes, the templates, the model name), else the
case is built in full. A full build (never wrong, only slower) is also what every case
gets where the template has no plan (a model not from :func:`.build_lumped.build`: 3D,
occupant) or a bumper beam, and what a case of another family gets. What a case may
change freely: speeds, masses and block sizes, mass stations, element laws' values
(tables, stiffnesses, dampings, gaps, slacks, free play, load limits), pulses' values,
duration and output rate (its step count and timestep follow). ``tests/engine/
test_reparam.py`` checks field by field (and the MJB byte by byte) that the written
model equals a fresh build's.

The derived model's ``spec`` is the template's MjSpec copied with the case's values
written in (it compiles to the same model), so ``to_xml`` writes the case.
"""

from __future__ import annotations

import copy
import math
from dataclasses import dataclass, field

import mujoco
import numpy as np

from .. import laws
from ..model import Scenario
from .build_lumped import (
    BuiltModel,
    LumpedPlan,
    assemble,
    body_pos,
    impact_state,
    plan,
)
from .build_lumped import build as build_lumped
from .slots import Built
from .spec import FAR, KEYFRAME, PendingElement, box_inertia, deadband, tendon_law
from .table import family_of
from .timestep import is_compensated

_BODY, _GEOM, _TENDON, _NUMERIC = (mujoco.mjtObj.mjOBJ_BODY, mujoco.mjtObj.mjOBJ_GEOM,
                                   mujoco.mjtObj.mjOBJ_TENDON, mujoco.mjtObj.mjOBJ_NUMERIC)


def _numeric(model: mujoco.MjModel, name: str) -> slice:
    i = mujoco.mj_name2id(model, _NUMERIC, laws.NUMERIC_PREFIX + name)
    adr = int(model.numeric_adr[i])
    return slice(adr, adr + int(model.numeric_size[i]))


def _tendon_values(p: PendingElement, h: float) -> tuple[float, float, tuple[float, float],
                                                          float]:
    """(stiffness N/m, damping N s/m, springlength m, armature kg) of a plain tendon law,
    as :func:`.spec.wire` and :func:`.timestep.compensate_dampers` give them."""
    if p.element is None:
        return p.contact_stiffness, 0.0, (-FAR, 0.0), 0.0
    k, c = tendon_law(p.element)
    return k, c, deadband(p.element), (0.5 * h * c if is_compensated(p) else 0.0)


@dataclass(frozen=True, eq=False)
class Reparameteriser:
    """Derives models of one structure from a built 1-D ``template`` (see the module
    docstring): ``reparameteriser(scenario)`` is the case's built model, equal to
    ``build(scenario)`` field by field; a scenario of another structure is built in
    full. Not thread-safe (one scratch ``mjData``); one per thread."""

    template: BuiltModel
    structure: tuple
    bodies: np.ndarray  # [nbody_plan] body ids, in plan order
    geoms: np.ndarray  # [nbody_plan] their block geoms
    tendons: tuple[int, ...]  # per pending row: its tendon
    numerics: tuple[slice | None, ...]  # per pending row: its numeric_data (plugin laws)
    pulses: tuple[slice, ...]  # per pulse: its numeric_data
    data: mujoco.MjData = field(repr=False)

    @classmethod
    def of(cls, template: Built) -> Reparameteriser | None:
        """The reparameteriser of a template, or None where it cannot write values
        (not a 1-D model of :func:`.build_lumped.build`, so no plan; a bumper beam)."""
        if not isinstance(template, BuiltModel) or template.plan is None:
            return None
        pl, m = template.plan, template.model
        if any(p.beam is not None for p in pl.pending):
            return None
        return cls(
            template=template, structure=pl.structure(),
            bodies=np.array([mujoco.mj_name2id(m, _BODY, b.joint) for b in pl.bodies]),
            geoms=np.array([mujoco.mj_name2id(m, _GEOM, b.joint) for b in pl.bodies]),
            tendons=tuple(mujoco.mj_name2id(m, _TENDON, p.name) for p in pl.pending),
            numerics=tuple(_numeric(m, p.name) if p.is_plugin else None for p in pl.pending),
            pulses=tuple(_numeric(m, a) for a, _m, _q in pl.pulses),
            data=mujoco.MjData(m))

    def plan_of(self, scenario: Scenario) -> LumpedPlan | None:
        """The scenario's plan when it has the template's structure, else None."""
        if family_of(scenario).build is not build_lumped:
            return None
        pl = plan(scenario)
        return pl if pl.structure() == self.structure else None

    def __call__(self, scenario: Scenario) -> Built:
        pl = self.plan_of(scenario)
        if pl is None:
            return family_of(scenario).build(scenario)
        return self.from_plan(pl)

    def from_plan(self, pl: LumpedPlan) -> BuiltModel:
        """The built model of a plan of the template's structure (not checked here)."""
        model = copy.copy(self.template.model)
        self.write(model, pl)
        a0, force0 = impact_state(model, pl.masses, self.data)
        model.key_qvel[0] = model.key_qvel[0] - 0.5 * pl.timestep * a0  # the half kick
        return assemble(pl, self.spec_of(pl, model), model, a0, force0)

    def write(self, model: mujoco.MjModel, pl: LumpedPlan) -> None:
        """Write plan ``pl``'s values into ``model`` (a copy of the template's), in
        place, with the keyframe at the initial speeds v0; then recompute the derived
        constants (``mj_setConst`` and :func:`set_stat`)."""
        h = pl.timestep
        model.opt.timestep = h
        half = np.array([[s / 2 for s in b.size] for b in pl.bodies])
        pos = np.array([body_pos(b) for b in pl.bodies])
        model.body_mass[self.bodies] = pl.masses
        model.body_inertia[self.bodies] = [box_inertia(b.mass, b.size) for b in pl.bodies]
        model.body_pos[self.bodies] = pos
        model.body_ipos[self.bodies] = pos  # the compiler's: an unset ipos is the pos
        model.geom_size[self.geoms] = half
        model.geom_rbound[self.geoms] = [math.sqrt(x * x + y * y + z * z) for x, y, z in half]
        model.geom_aabb[self.geoms, :3] = 0.0
        model.geom_aabb[self.geoms, 3:] = half
        numeric = model.numeric_data
        for p, tid, num in zip(pl.pending, self.tendons, self.numerics, strict=True):
            if num is not None:
                numeric[num] = laws.pack(p.element)
                continue
            k, c, band, armature = _tendon_values(p, h)
            model.tendon_stiffness[tid] = k
            model.tendon_damping[tid] = c
            model.tendon_lengthspring[tid] = band
            model.tendon_armature[tid] = armature
        for (_a, _m, params), num in zip(pl.pulses, self.pulses, strict=True):
            numeric[num] = params
        model.key_qpos[0] = 0.0
        model.key_qvel[0] = [b.speed for b in pl.bodies]
        mujoco.mj_setConst(model, self.data)
        set_stat(model, self.data)

    def spec_of(self, pl: LumpedPlan, model: mujoco.MjModel) -> mujoco.MjSpec:
        """The case's MjSpec: a copy of the template's with the plan's values and the
        keyframe of ``model`` (the half kick), as :func:`.build_lumped.build` leaves it."""
        spec = self.template.spec.copy()
        spec.option.timestep = pl.timestep
        for b in pl.bodies:
            body = spec.body(b.joint)
            body.mass = b.mass
            body.inertia = box_inertia(b.mass, b.size)
            body.pos = body_pos(b)
            spec.geom(b.joint).size = [s / 2 for s in b.size]
        for p in pl.pending:
            if p.is_plugin:
                spec.numeric(laws.NUMERIC_PREFIX + p.name).data = [
                    float(v) for v in laws.pack(p.element)]
                continue
            k, c, band, armature = _tendon_values(p, pl.timestep)
            tendon = spec.tendon(p.name)
            tendon.stiffness = [k, 0.0, 0.0]
            tendon.damping = [c, 0.0, 0.0]
            tendon.springlength = list(band)
            tendon.armature = armature
        for aname, _m, params in pl.pulses:
            spec.numeric(laws.NUMERIC_PREFIX + aname).data = [float(v) for v in params]
        spec.key(KEYFRAME).qvel = [float(q) for q in model.key_qvel[0]]
        return spec


def _box(lo: list[float], hi: list[float], pos: np.ndarray, radius: float) -> None:
    for i in range(3):
        lo[i] = min(lo[i], float(pos[i]) - radius)
        hi[i] = max(hi[i], float(pos[i]) + radius)


def _dist(a: np.ndarray, b: np.ndarray) -> float:
    dx, dy, dz = float(a[0] - b[0]), float(a[1] - b[1]), float(a[2] - b[2])
    return math.sqrt(dx * dx + dy * dy + dz * dz)


def set_stat(model: mujoco.MjModel, data: mujoco.MjData) -> None:
    """Recompute ``model.stat`` (center, extent m; meansize m; meanmass kg; meaninertia)
    at qpos0 as the MuJoCo compiler does (its ``setStat``, which ``mj_setConst`` does not
    run), in the same floating-point order. ``data``: a scratch mjData of the model.
    Height fields and flexes (no 1-D model has one) are refused (ValueError)."""
    data.qpos[:] = model.qpos0
    mujoco.mj_forward(model, data)
    lo, hi = [1e10] * 3, [-1e10] * 3
    for i in range(1, model.nbody):
        _box(lo, hi, data.xpos[i], 0.0)
        _box(lo, hi, data.xipos[i], 0.0)
    for i in range(model.njnt):
        _box(lo, hi, data.xanchor[i], 0.0)
    for i in range(model.nsite):
        _box(lo, hi, data.site_xpos[i], 0.0)
    for i in range(model.ngeom):
        rbound = 0.0
        size = model.geom_size[i]
        if model.geom_rbound[i] > 0:
            rbound = float(model.geom_rbound[i])
        elif model.geom_type[i] == mujoco.mjtGeom.mjGEOM_PLANE:
            rbound = max(float(size[0]), float(size[1])) * 0.1 if (size[0] or size[1]) else 0.01
        elif model.geom_type[i] == mujoco.mjtGeom.mjGEOM_HFIELD:
            raise ValueError("set_stat: height fields are not handled")
        _box(lo, hi, data.geom_xpos[i], rbound)
    stat = model.stat
    stat.center[:] = [(lo[i] + hi[i]) * 0.5 for i in range(3)]
    if hi[0] > lo[0]:
        stat.extent = max(1e-5, max(hi[0] - lo[0], max(hi[1] - lo[1], hi[2] - lo[2])))
    nb = model.nbody
    if nb > 1:
        body = [0.0] * nb
        for j in range(model.njnt):
            b = int(model.jnt_bodyid[j])
            body[b] = max(body[b], _dist(data.xipos[b], data.xanchor[j]))
            p = int(model.body_parentid[b])
            body[p] = max(body[p], _dist(data.xipos[p], data.xanchor[j]))
        body[0] = 0.0
        for i in range(1, nb):
            for g in range(model.body_geomadr[i], model.body_geomadr[i] + model.body_geomnum[i]):
                if model.geom_rbound[g] > 0:
                    body[i] = max(body[i], float(model.geom_rbound[g])
                                  + _dist(data.xipos[i], data.geom_xpos[g]))
        if model.nflex:
            raise ValueError("set_stat: flexes are not handled")
        stat.meansize = 0.0
        for i in range(1, nb):
            stat.meansize += max(body[i], 1e-5) / (nb - 1)
    stat.extent = max(stat.extent, 2 * stat.meansize)
    if nb > 1:
        stat.meanmass = 0.0
        for i in range(1, nb):
            stat.meanmass += float(model.body_mass[i])
        stat.meanmass /= nb - 1
    if model.nv:
        stat.meaninertia = 0.0
        for i in range(model.nv):
            stat.meaninertia += float(data.M[model.M_rowadr[i] + model.M_rownnz[i] - 1])
        stat.meaninertia /= model.nv


__all__ = ["Reparameteriser", "set_stat"]
