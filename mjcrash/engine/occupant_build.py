"""OccupantSled -> MuJoCo model (MjSpec): the articulated occupant in its interior.

The model is the sled's frame (the world): the sled is fixed, the occupant's root
segment moves on the scalar joints of ``Occupant.root_dofs`` (slides along and hinges
about the vehicle axes), every other segment on its own hinges, the sternum on a slide
along the torso's x. Every dof is a scalar joint, so qpos and qvel have one entry per
dof and qpos = 0 is the posture.

Every force but the joints' linear springs and dampers (MuJoCo passive forces) is an
``mjcrash.element`` plugin actuator, parameters in the numeric ``mjcrash/<actuator>``:

* ``pulse``: the inertial load m a(t) of every body along the load direction, a
  uniform field added to the passive forces (law ``pulse_field``; its actuator has
  gear 0 and shows a(t));
* ``contact/<surface>/<sphere>``: an interior surface on a contact sphere (law
  ``contact``): a site transmission from the sphere's centre to a refsite on the plane
  lifted by the radius, z axis along the surface normal, gear (0, 0, -1): the length is
  the sphere's penetration;
* ``stop/<joint>/upper|lower``: joint stops (law ``contact`` on the joint, gap at the
  stop angle, linear and elastic);
* ``friction/<surface>/<sphere>/t1|t2``: sliding friction along the plane's two
  tangents (law ``friction``, its normal force the contact's): t1 is the vehicle's x
  axis projected on the plane (fore-aft), t2 = normal x t1;
* ``belt/<name>``: each belt, a spatial tendon through its route's sites with the
  retractor (law ``retractor``); its rest length is the route's length in the posture
  plus the slack.

No MuJoCo contact or constraint is used (contact is disabled): every force is a stated
law, which keeps the energy ledger exact. The timestep follows the highest natural
frequency (or damping rate) of the linearised model at the posture: the stiffest slope
of every law along its transmission's Jacobian, the joint springs and the locks.

A lock (``OccupantSled.lock_omega``) adds nv fixed tendons along the eigenvectors of the
mass matrix at the posture with springs and dampers K = w^2 M, C = 2 zeta w M: every mode
of the locked occupant then has the lock's frequency w and damping ratio zeta.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass

import mujoco
import numpy as np

from mjcrash import laws
from mjcrash.engine import templates
from mjcrash.engine.occupant_door import DOOR_DRIVE, DOOR_JOINT, door_specs, drive_pulse
from mjcrash.engine.plugin import ensure_plugin_loaded
from mjcrash.engine.timestep import choose_timestep
from mjcrash.model.occupant import (
    STERNUM_SITE,
    Occupant,
    Segment,
    segment_pitches,
    site_positions,
    sternum_sphere,
)
from mjcrash.model.occupant_sled import OccupantSled
from mjcrash.model.restraint import ForceDeflection, SeatBelt

G0 = 9.80665
ZERO = (0.0, 0.0, 0.0)
KEYFRAME = "posture"
STERNUM = "sternum"
ORIGIN_SITE = "sled/origin"
_AXES = {"x": (1.0, 0.0, 0.0), "y": (0.0, 1.0, 0.0), "z": (0.0, 0.0, 1.0)}


@dataclass(frozen=True)
class JointSlot:
    """A scalar joint: name (``root_<dof>``, a segment joint's name, or ``sternum``)."""

    name: str
    joint: int
    dof: int  # qpos and qvel address (scalar joints: the same)
    kind: str  # "hinge" or "slide"
    stiffness: float  # N m/rad or N/m, as compiled (locks included)
    damping: float


@dataclass(frozen=True)
class LockSlot:
    """A fixed tendon of the lock: length coef @ qpos (coef [nv]), spring and damper."""

    tendon: int
    coef: np.ndarray
    stiffness: float
    damping: float


@dataclass(frozen=True)
class LawSlot:
    """A plugin actuator with a stateful or stateless law.

    role: "contact" (surface, sphere), "friction" (surface, sphere, tangent), "stop"
    (joint, side), "belt" (name), "pulse" (segment). params: the packed law. state_adr:
    into plugin_state. direction: the world direction of the Cartesian force the law
    puts on the occupant per unit of its force F (contact: the normal; friction: minus
    the tangent; else zeros).
    """

    role: str
    name: str  # actuator name
    key: tuple[str, ...]
    actuator: int
    params: np.ndarray
    state_adr: int
    stiffness: float  # N/m (or N m/rad): the law's largest slope, for the timestep
    damping: float
    direction: tuple[float, float, float] = (0.0, 0.0, 0.0)


@dataclass(frozen=True)
class BuiltOccupant:
    """A compiled occupant sled and the map from its parts to model indices.

    bodies: segment name (and "sternum") -> body id. masses: the same -> kg.
    instruments: role ("head", "chest", "pelvis") -> site id. knees: site name -> id.
    femurs: welded femur segment -> body id. belt_rest: belt -> rest length (m) as
    computed from the posture. sternum_dof: qpos address of the sternum (-1: none).
    door_dof: the door's slide (-1: none; see :mod:`mjcrash.engine.occupant_door`).
    """

    scenario: OccupantSled
    spec: mujoco.MjSpec
    model: mujoco.MjModel
    timestep: float
    omega_max: float
    joints: tuple[JointSlot, ...]
    laws: tuple[LawSlot, ...]
    bodies: dict[str, int]
    masses: dict[str, float]
    instruments: dict[str, int]
    knees: dict[str, int]
    femurs: dict[str, int]
    belt_rest: dict[str, float]
    sternum_dof: int
    sensors: dict[str, int]  # sensor name -> address in sensordata
    locks: tuple[LockSlot, ...] = ()
    door_dof: int = -1  # qpos/qvel address of the door's slide (-1: no door)

    @property
    def output_stride(self) -> int:
        """Integration steps per output sample."""
        return round(1.0 / (self.scenario.output_rate * self.timestep))

    @property
    def nsteps(self) -> int:
        sc = self.scenario
        return self.output_stride * round(sc.duration * sc.output_rate)

    def slots(self, role: str) -> tuple[LawSlot, ...]:
        return tuple(s for s in self.laws if s.role == role)

    def to_xml(self) -> str:
        """The model as MJCF, for reading: MJCF has no ``refsite`` on a plugin actuator
        (MuJoCo 4.0.1 refuses the attribute its own writer emits), so the contact and
        friction laws, whose transmission is a sphere's site in its surface's frame, do
        not load back from it; :meth:`to_mjb` is the exact model."""
        note = ("<!-- mjcrash: MJCF cannot state a plugin actuator's refsite, so this file "
                "does not load back in MuJoCo 4.0.1; model.mjb is the exact model -->\n")
        return note + self.spec.to_xml()

    def to_mjb(self) -> bytes:
        """The compiled model as MuJoCo's binary MJB (exact, this MuJoCo version)."""
        from .spec import model_binary

        return model_binary(self.model)


def _quat_pitch(angle: float) -> list[float]:
    """Quaternion (w, x, y, z) of a rotation about +y by ``angle`` (rad)."""
    return [math.cos(angle / 2), 0.0, math.sin(angle / 2), 0.0]


def surface_frame(n: np.ndarray) -> np.ndarray:
    """[3, 3] columns t1, t2, n: t1 the vehicle x axis projected on the plane of unit
    normal n (the y axis where x is normal to it), t2 = n x t1."""
    for axis in (np.array([1.0, 0.0, 0.0]), np.array([0.0, 1.0, 0.0])):
        t1 = axis - (axis @ n) * n
        if np.linalg.norm(t1) > 1e-6:
            t1 /= np.linalg.norm(t1)
            return np.column_stack([t1, np.cross(n, t1), n])
    raise AssertionError(n)


def _quat_of(r: np.ndarray) -> list[float]:
    q = np.zeros(4)
    mujoco.mju_mat2Quat(q, np.ascontiguousarray(r).ravel())
    return [float(c) for c in q]


def _add_law(spec: mujoco.MjSpec, name: str, params: np.ndarray, trntype: mujoco.mjtTrn,
             target: str, *, refsite: str = "", gear: tuple[float, ...] = (1.0,)) -> None:
    plugin = laws.plugin_name(params)
    spec.activate_plugin(plugin)
    inst = spec.add_plugin(name=f"law/{name}", plugin_name=plugin, active=True)
    act = spec.add_actuator(name=name, trntype=trntype, target=target)
    if refsite:
        act.refsite = refsite
    g = [0.0] * 6
    g[:len(gear)] = gear
    act.gear = g
    act.plugin = inst
    act.plugin.name = f"law/{name}"
    act.plugin.active = True
    spec.add_numeric(name=laws.NUMERIC_PREFIX + name, data=[float(v) for v in params])


def _contact_params(law: ForceDeflection, gap: float = 0.0) -> np.ndarray:
    return laws.pack_contact(law.loading, law.unloading_stiffness, law.unloading_exponent,
                             gap, law.damping)


def _stop_params(stiffness: float, gap: float) -> np.ndarray:
    return laws.pack_contact(((0.0, 0.0), (1.0, stiffness)), stiffness, 1.0, gap, 0.0)


def _retractor_params(belt: SeatBelt, rest: float) -> np.ndarray:
    r = belt.retractor
    kw: dict[str, float] = {}
    if r.pretensioner is not None:
        p = r.pretensioner
        kw.update(fire_time=p.fire_time, stroke=p.stroke, stroke_time=p.duration,
                  pretension_force=p.force)
    if r.load_limiter is not None:
        ll = r.load_limiter
        kw["limit"] = ll.force
        if ll.switch_payout is not None:
            kw.update(switch_payout=ll.switch_payout, limit2=ll.force2)  # type: ignore[arg-type]
    return laws.pack_retractor(belt.stiffness, rest + r.slack, damping=belt.damping, **kw)


def belt_route_length(occupant: Occupant, belt: SeatBelt) -> float:
    """Length (m) of a belt's route in the posture: the sum of its straight spans."""
    sites = site_positions(occupant)
    pts = [np.array(p.pos) if p.pos is not None else sites[p.site] for p in belt.route]
    return float(sum(np.linalg.norm(b - a) for a, b in itertools.pairwise(pts)))


def _add_segment(spec: mujoco.MjSpec, parent: mujoco.MjsBody, seg: Segment, occ: Occupant,
                 pitch: dict[str, float], joint_specs: list[tuple[str, str, float, float]]
                 ) -> mujoco.MjsBody:
    if seg.parent is None:
        pos, quat = list(occ.posture.h_point), _quat_pitch(pitch[seg.name])
    else:
        pos, quat = list(seg.origin), _quat_pitch(pitch[seg.name] - pitch[seg.parent])
    body = parent.add_body(name=f"occupant/{seg.name}", pos=pos, quat=quat)
    body.explicitinertial = True
    body.mass = seg.mass
    body.ipos = list(seg.com)
    body.inertia = list(seg.inertia)
    if seg.parent is None:
        rot = np.array([[math.cos(pitch[seg.name]), 0.0, math.sin(pitch[seg.name])],
                        [0.0, 1.0, 0.0],
                        [-math.sin(pitch[seg.name]), 0.0, math.cos(pitch[seg.name])]])
        for dof in occ.root_dofs:
            name = f"root_{dof}"
            if dof in ("x", "y", "z"):  # slides along the vehicle axes
                axis = rot.T @ np.array(_AXES[dof])
                kind = mujoco.mjtJoint.mjJNT_SLIDE
            else:
                axis = np.array(_AXES[dof[1]])
                kind = mujoco.mjtJoint.mjJNT_HINGE
            body.add_joint(name=f"occupant/{name}", type=kind, axis=list(axis))
            joint_specs.append((name, "slide" if dof in "xyz" else "hinge", 0.0, 0.0))
    for j in seg.joints:
        kind = mujoco.mjtJoint.mjJNT_HINGE if j.kind == "hinge" else mujoco.mjtJoint.mjJNT_SLIDE
        jt = body.add_joint(name=f"occupant/{j.name}", type=kind, axis=list(_AXES[j.axis]))
        jt.stiffness[0] = j.stiffness
        jt.damping[0] = j.damping
        joint_specs.append((j.name, j.kind, j.stiffness, j.damping))
    body.add_geom(name=f"occupant/{seg.name}", type=mujoco.mjtGeom.mjGEOM_BOX,
                  size=list(seg.size), pos=list(seg.com), rgba=[0.95, 0.75, 0.2, 0.6])
    body.add_site(name=f"com/{seg.name}", pos=list(seg.com))
    for st in seg.sites:
        body.add_site(name=f"site/{st.name}", pos=list(st.pos), size=[0.01, 0, 0])
    for sp in seg.spheres:
        body.add_site(name=f"sphere/{sp.name}", pos=list(sp.pos), size=[sp.radius, 0, 0],
                      type=mujoco.mjtGeom.mjGEOM_SPHERE, rgba=[0.3, 0.6, 0.9, 0.3])
    return body


def _spec(sc: OccupantSled) -> tuple[mujoco.MjSpec, list[tuple[str, str, float, float]],
                                     list[tuple], dict[str, float], dict[str, float]]:
    """The spec without timestep and locks; also (joint specs), (law specs: role, key,
    params, stiffness, damping, actuator name, force direction) in actuator order,
    masses and belt rest lengths."""
    occ = sc.occupant
    spec = templates.spec("world.xml")
    spec.modelname = sc.title or sc.kind
    spec.option.gravity = [0.0, 0.0, -G0 if sc.gravity else 0.0]
    world = spec.worldbody
    world.add_site(name=ORIGIN_SITE, pos=[0.0, 0.0, 0.0])
    pitch = segment_pitches(occ)
    bodies: dict[str, mujoco.MjsBody] = {}
    joint_specs: list[tuple[str, str, float, float]] = []
    masses: dict[str, float] = {}
    for seg in occ.segments:
        parent = world if seg.parent is None else bodies[seg.parent]
        bodies[seg.name] = _add_segment(spec, parent, seg, occ, pitch, joint_specs)
        masses[seg.name] = seg.mass
    law_specs: list[tuple] = []
    ch = occ.chest
    if ch is not None:
        st = bodies[occ.chest_segment].add_body(name=f"occupant/{STERNUM}", pos=list(ch.origin))
        st.explicitinertial = True
        st.mass = ch.sternum_mass
        st.inertia = [1e-3, 1e-3, 1e-3]
        jt = st.add_joint(name=f"occupant/{STERNUM}", type=mujoco.mjtJoint.mjJNT_SLIDE,
                          axis=[1.0, 0.0, 0.0])
        jt.stiffness[0] = ch.stiffness
        jt.damping[0] = ch.damping
        joint_specs.append((STERNUM, "slide", ch.stiffness, ch.damping))
        st.add_geom(name=f"occupant/{STERNUM}", type=mujoco.mjtGeom.mjGEOM_BOX,
                    size=[0.01, 0.08, 0.08], rgba=[0.9, 0.3, 0.2, 0.8])
        st.add_site(name=f"com/{STERNUM}", pos=[0.0, 0.0, 0.0])
        st.add_site(name="site/sternum", pos=list(STERNUM_SITE), size=[0.01, 0, 0])
        st.add_site(name="sphere/chest", pos=list(sternum_sphere(ch)),
                    size=[ch.sphere_radius, 0, 0], type=mujoco.mjtGeom.mjGEOM_SPHERE)
        masses[STERNUM] = ch.sternum_mass
        law_specs.append(("stop", (STERNUM, "lower"), _stop_params(ch.stop_stiffness,
                                                                  ch.max_deflection),
                          ch.stop_stiffness, 0.0, f"stop/{STERNUM}/lower", ZERO))
    # -- joint stops
    for seg in occ.segments:
        for j in seg.joints:
            for side, bound, sign in (("upper", j.upper, 1.0), ("lower", j.lower, -1.0)):
                if bound is not None:
                    law_specs.append(("stop", (j.name, side),
                                      _stop_params(j.stop_stiffness, sign * bound),
                                      j.stop_stiffness, 0.0, f"stop/{j.name}/{side}", ZERO))
    # -- interior surfaces
    radius = {sp.name: sp.radius for s in occ.segments for sp in s.spheres}
    if ch is not None:
        radius["chest"] = ch.sphere_radius
    for surf in sc.interior.surfaces:
        n = np.array(surf.normal)
        plane = np.array(surf.point) - surf.gap * n
        frame = surface_frame(n)
        quat = _quat_of(frame)
        world.add_geom(name=f"interior/{surf.name}", type=mujoco.mjtGeom.mjGEOM_BOX,
                       size=[0.2, 0.25, 0.005], pos=list(plane - 0.005 * n), quat=quat,
                       rgba=[0.5, 0.5, 0.55, 0.4])
        for sph in surf.spheres:
            ref = f"surface/{surf.name}/{sph}"
            world.add_site(name=ref, pos=list(plane + radius[sph] * n), quat=quat)
            normal_index = len(law_specs)
            law_specs.append(("contact", (surf.name, sph), _contact_params(surf.law),
                              surf.law.max_stiffness(), surf.law.damping,
                              f"contact/{surf.name}/{sph}", tuple(n)))
            if surf.friction > 0:
                # damping of the regularised friction, mu F / v_eps, at a working normal
                # force: the law's force at half its table (for the timestep only; the
                # energy ledger checks the run)
                c = surf.friction * surf.law.force_at(0.5 * surf.law.loading[-1][0]) \
                    / surf.friction_speed
                for t, twin in (("t1", 1), ("t2", -1)):
                    law_specs.append((
                        "friction", (surf.name, sph, t),
                        laws.pack_friction(normal_index, len(law_specs) + twin, surf.friction,
                                           surf.friction_speed),
                        0.0, c, f"friction/{surf.name}/{sph}/{t}",
                        tuple(-frame[:, 0 if t == "t1" else 1])))
    # -- belts
    rests: dict[str, float] = {}
    for belt in sc.interior.belts:
        ten = spec.add_tendon(name=f"belt/{belt.name}", width=0.02, rgba=[0.1, 0.1, 0.1, 1])
        for p in belt.route:
            if p.pos is not None:
                sname = f"belt/{belt.name}/{p.name}"
                world.add_site(name=sname, pos=list(p.pos), size=[0.015, 0, 0])
                ten.wrap_site(sname)
            else:
                ten.wrap_site(f"site/{p.site}")
        rests[belt.name] = belt_route_length(occ, belt)
        law_specs.append(("belt", (belt.name,), _retractor_params(belt, rests[belt.name]),
                          belt.stiffness, belt.damping, f"belt/{belt.name}", ZERO))
    # -- the pulse: a uniform field on every body's centre of mass
    assert sc.pulse is not None
    law_specs.append(("pulse", (), laws.pack_pulse_field(sc.pulse, sc.load_direction), 0.0,
                      0.0, "pulse", ZERO))
    # -- the struck side's door (after every other law: their actuator ids stay)
    if sc.door is not None:
        law_specs += door_specs(spec, sc, bodies, surface_frame(np.array(sc.door.normal)))
    # -- accelerometers: the instruments, and every body's centre of mass
    for role, site in occ.instruments:
        spec.add_sensor(name=f"acc/{role}", type=mujoco.mjtSensor.mjSENS_FRAMELINACC,
                        objtype=mujoco.mjtObj.mjOBJ_SITE, objname=f"site/{site}")
    for seg in masses:
        spec.add_sensor(name=f"acc/com/{seg}", type=mujoco.mjtSensor.mjSENS_FRAMELINACC,
                        objtype=mujoco.mjtObj.mjOBJ_SITE, objname=f"com/{seg}")
    for role, key, params, _k, _c, name, _dir in law_specs:
        if role == "contact":
            _add_law(spec, name, params, mujoco.mjtTrn.mjTRN_SITE, f"sphere/{key[1]}",
                     refsite=f"surface/{key[0]}/{key[1]}", gear=(0.0, 0.0, -1.0))
        elif role == "friction":
            gear = (1.0, 0.0, 0.0) if key[2] == "t1" else (0.0, 1.0, 0.0)
            _add_law(spec, name, params, mujoco.mjtTrn.mjTRN_SITE, f"sphere/{key[1]}",
                     refsite=f"surface/{key[0]}/{key[1]}", gear=gear)
        elif role == "stop":
            gear = (1.0,) if key[1] == "upper" else (-1.0,)
            _add_law(spec, name, params, mujoco.mjtTrn.mjTRN_JOINT, f"occupant/{key[0]}",
                     gear=gear)
        elif role == "belt":
            _add_law(spec, name, params, mujoco.mjtTrn.mjTRN_TENDON, f"belt/{key[0]}")
        elif role == "door":
            _add_law(spec, name, params, mujoco.mjtTrn.mjTRN_SITE, f"door_sphere/{key[1]}",
                     refsite=f"door_surface/{key[1]}", gear=(0.0, 0.0, -1.0))
        elif role == "door_drive":
            _add_law(spec, name, params, mujoco.mjtTrn.mjTRN_JOINT, DOOR_JOINT)
        else:  # the field: an actuator of gear 0 on the root's first joint
            _add_law(spec, name, params, mujoco.mjtTrn.mjTRN_JOINT,
                     f"occupant/root_{occ.root_dofs[0]}", gear=(0.0,))
    return spec, joint_specs, law_specs, masses, rests


def _moment_rows(model: mujoco.MjModel, data: mujoco.MjData) -> np.ndarray:
    """[nu, nv] dense actuator moments at the data's state."""
    out = np.zeros((model.nu, model.nv))
    for i in range(model.nu):
        r = model.actuator_outadr[i]
        adr, nnz = data.moment_rowadr[r], data.moment_rownnz[r]
        out[i, data.moment_colind[adr:adr + nnz]] = data.actuator_moment[adr:adr + nnz]
    return out


def build_occupant_sled(scenario: OccupantSled) -> BuiltOccupant:
    """Compile an occupant sled scenario; see the module docstring."""
    if not isinstance(scenario, OccupantSled):
        raise TypeError(f"build_occupant_sled: needs an OccupantSled, got "
                         f"{type(scenario).__name__}")
    ensure_plugin_loaded()
    sc = scenario
    spec, joint_specs, law_specs, masses, rests = _spec(sc)
    spec.option.timestep = 1e-4  # placeholder for the first compile
    try:
        model = spec.compile()
    except ValueError as exc:
        raise ValueError(f"{sc.kind}: MuJoCo refused the model: {exc}") from exc
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    mass_matrix = np.zeros((model.nv, model.nv))
    mujoco.mj_fullM(model, data, mass_matrix)
    # -- joint springs and dampers by dof; locks: every joint held at the posture
    stiffness = np.zeros(model.nv)
    damping = np.zeros(model.nv)
    for name, _kind, k, c in joint_specs:
        dof = model.jnt_dofadr[mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT,
                                                 f"occupant/{name}")]
        stiffness[dof], damping[dof] = k, c
    kmat = np.diag(stiffness)
    cmat = np.diag(damping)
    locks: list[tuple[str, np.ndarray, float, float]] = []
    door_jid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, DOOR_JOINT)
    door_dof = int(model.jnt_dofadr[door_jid]) if door_jid >= 0 else -1
    if sc.lock_omega is not None:
        # K = w^2 M(posture), C = 2 zeta w M: fixed tendons along the eigenvectors of M,
        # so that every mode of the locked occupant has the lock's frequency and damping
        # (the occupant's dofs only: the door is driven, not locked)
        w, z = sc.lock_omega, sc.lock_zeta
        own = np.array([d for d in range(model.nv) if d != door_dof])
        mu, vecs = np.linalg.eigh(mass_matrix[np.ix_(own, own)])
        dof_joint = {int(model.jnt_dofadr[j]):
                     mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_JOINT, j)
                     for j in range(model.njnt)}
        for i in range(len(own)):
            ten = spec.add_tendon(name=f"lock/{i}")
            coef = np.zeros(model.nv)
            coef[own] = vecs[:, i]
            for dof in range(model.nv):
                if coef[dof] != 0.0:
                    ten.wrap_joint(dof_joint[dof], float(coef[dof]))
            ten.stiffness = [float(w * w * mu[i]), 0.0, 0.0]
            ten.damping = [float(2.0 * z * w * mu[i]), 0.0, 0.0]
            ten.springlength = [0.0, 0.0]
            locks.append((f"lock/{i}", coef, w * w * mu[i], 2.0 * z * w * mu[i]))
            kmat += w * w * mu[i] * np.outer(coef, coef)
            cmat += 2.0 * z * w * mu[i] * np.outer(coef, coef)
    # -- the timestep from the linearised model at the posture
    moments = _moment_rows(model, data)
    for i, (_role, _key, _p, k, c, name, _dir) in enumerate(law_specs):
        aid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_ACTUATOR, name)
        if aid != i:
            raise AssertionError(f"actuator {name}: id {aid}, expected {i} (friction "
                                 f"partners are addressed by id)")
        row = moments[aid]
        kmat += k * np.outer(row, row)
        cmat += c * np.outer(row, row)
    import scipy.linalg  # here: 0.2 s of import that a 1-D run need not pay

    omega_k = math.sqrt(max(scipy.linalg.eigh(kmat, mass_matrix, eigvals_only=True).max(), 0.0))
    rate_c = max(scipy.linalg.eigh(cmat, mass_matrix, eigvals_only=True).max(), 0.0)
    omega_max = float(max(omega_k, rate_c))
    h = choose_timestep(sc, omega_max, where=" (occupant joints, contacts, belts)")
    spec.option.timestep = h
    if sc.door is not None:  # the door's drive at the engine's steps
        nsteps = round(1.0 / (sc.output_rate * h)) * round(sc.duration * sc.output_rate)
        drive = laws.pack_pulse(drive_pulse(sc.door, h, nsteps), sc.door.mass)
        spec.numeric(laws.NUMERIC_PREFIX + DOOR_DRIVE).data = [float(v) for v in drive]
        law_specs = [ls if ls[5] != DOOR_DRIVE else (*ls[:2], drive, *ls[3:])
                     for ls in law_specs]
    spec.add_key(name=KEYFRAME, qpos=[0.0] * model.nq, qvel=[0.0] * model.nv)
    model = spec.compile()

    # -- index maps
    def oid(kind: mujoco.mjtObj, name: str) -> int:
        i = mujoco.mj_name2id(model, kind, name)
        if i < 0:
            raise AssertionError(f"{name} missing from the compiled model")
        return i

    joints = []
    for name, kind, _k, _c in joint_specs:
        jid = oid(mujoco.mjtObj.mjOBJ_JOINT, f"occupant/{name}")
        joints.append(JointSlot(name=name, joint=jid, dof=int(model.jnt_dofadr[jid]), kind=kind,
                                stiffness=float(model.jnt_stiffness[jid]),
                                damping=float(model.dof_damping[model.jnt_dofadr[jid]])))
    slots = []
    for role, key, params, k, c, name, direction in law_specs:
        aid = oid(mujoco.mjtObj.mjOBJ_ACTUATOR, name)
        slots.append(LawSlot(role=role, name=name, key=key, actuator=aid, params=params,
                             state_adr=int(model.plugin_stateadr[model.actuator_plugin[aid]]),
                             stiffness=k, damping=c, direction=direction))
    bodies = {n: oid(mujoco.mjtObj.mjOBJ_BODY, f"occupant/{n}") for n in masses}
    occ = sc.occupant
    lock_slots = tuple(LockSlot(tendon=oid(mujoco.mjtObj.mjOBJ_TENDON, name),
                                coef=coef, stiffness=float(k), damping=float(c))
                       for name, coef, k, c in locks)
    return BuiltOccupant(
        scenario=sc, spec=spec, model=model, timestep=h, omega_max=omega_max, locks=lock_slots,
        joints=tuple(joints), laws=tuple(slots), bodies=bodies, masses=masses,
        instruments={role: oid(mujoco.mjtObj.mjOBJ_SITE, f"site/{s}")
                     for role, s in occ.instruments},
        knees={s: oid(mujoco.mjtObj.mjOBJ_SITE, f"site/{s}") for s in occ.knees},
        femurs={f: bodies[f] for f in occ.femurs}, belt_rest=rests,
        sternum_dof=next((j.dof for j in joints if j.name == STERNUM), -1), door_dof=door_dof,
        sensors={mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_SENSOR, i):
                 int(model.sensor_adr[i]) for i in range(model.nsensor)})


__all__ = ["BuiltOccupant", "JointSlot", "LawSlot", "belt_route_length", "build_occupant_sled"]
