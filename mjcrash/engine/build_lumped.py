"""Scenario -> MuJoCo model (MjSpec), with the crush actuators of the C plugin.

1-D scenes: every mass is a body on a slide joint along its vehicle's forward axis
(vehicle b of a vehicle-to-vehicle run faces -x), so each joint's qpos is the mass's
displacement u in its vehicle's frame and qvel its forward speed. Each element is a
fixed tendon whose length is the element's engagement deflection
(``u_rear - u_front`` for structure, ``u_front - u_rear`` for belts). Linear elements
(Spring, Damper, bilateral Kelvin, Belt without load limiter) are tendon springs and
dampers with ``springlength`` dead bands; the others are ``mjcrash.element`` plugin
actuators on their tendon, parameters in the numeric field ``mjcrash/<actuator>``.
The initial velocities are the model's keyframe ``impact``.

Integration (see :mod:`.timestep`): the plain tendon dampers carry the armature
h c / 2, so that they act on the centred velocity, and the keyframe holds the
half-kick velocity ``v0 - h a0 / 2`` (a0 = M^-1 f at the impact state with the
velocities v0), so that the first step reaches v(h/2) = v0 + h a0 / 2 and the run is
the leapfrog of the impact from v0. The masses' initial speeds v0 are in
:class:`MassSlot`.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import mujoco
import numpy as np

from .. import laws
from ..model import (
    BARRIER,
    SLED,
    BarrierImpact,
    Belt,
    Scenario,
    SeriesSolid,
    SledTest,
    Vehicle,
    VehicleImpact,
)
from ..result import INTERFACE
from . import templates
from .plugin import ensure_plugin_loaded
from .slots import Built, ElementSlot, MassSlot, PulseSlot
from .spec import (
    KEYFRAME,
    PendingElement,
    add_plugin_actuator,
    block_size,
    box_inertia,
    compile_spec,
    exact_xml,
    wire,
)
from .timestep import (
    Rates,
    choose_timestep,
    compensate_dampers,
    lumped_rates,
    output_rate_for,
)


@dataclass(frozen=True)
class BuiltModel(Built):
    """A compiled 1-D scenario: its masses (one slide dof each) and sled pulses."""

    masses: tuple[MassSlot, ...]
    pulses: tuple[PulseSlot, ...]
    #: why the run's scenario differs from the one asked for (the output rate raised,
    #: see :func:`.timestep.output_rate_for`); "" when it does not
    note: str = ""
    #: the impact state (positions 0, velocities v0): [nv] accelerations (m/s^2) and
    #: [nu] actuator forces (N) the model's laws give there (the keyframe holds the
    #: half-kick velocities instead, see the module docstring)
    impact_qacc: np.ndarray | None = None
    impact_actuator_force: np.ndarray | None = None
    #: what it was compiled from (:func:`plan`), for :mod:`.reparam`; None where unknown
    plan: LumpedPlan | None = field(default=None, compare=False, repr=False)

    def to_xml(self) -> str:
        """The model as MJCF; it loads in plain MuJoCo once the plugin is loaded.

        MuJoCo 4.0.1 writes numbers with 6 significant digits; the values the
        dynamics depend on (timestep, body masses and inertias, tendon laws, plugin
        parameters, initial velocities) are rewritten here from the compiled model
        with shortest round-trip decimals, so the file reproduces the run exactly.
        """
        return exact_xml(self.spec.to_xml(), self.model)


@dataclass(frozen=True)
class LumpedBody:
    """A body of a 1-D model before compilation: a mass on a slide along its vehicle's
    forward axis (``sign`` its direction in world x), at world ``x`` (m) with the
    initial forward ``speed`` (m/s); ``size`` (m) is the picture's block."""

    vehicle: str
    name: str
    mass: float
    sign: float
    x: float
    speed: float
    interface: bool
    size: tuple[float, float, float]

    @property
    def joint(self) -> str:
        return f"{self.vehicle}/{self.name}"


def _masses_of(sc: Scenario) -> list[tuple[Vehicle, float, float]]:
    """(vehicle, direction of its forward axis in world x, initial speed)."""
    if isinstance(sc, BarrierImpact):
        return [(sc.vehicle, 1.0, sc.speed)]
    if isinstance(sc, VehicleImpact):
        return [(sc.vehicle_a, 1.0, sc.speed_a), (sc.vehicle_b, -1.0, sc.speed_b)]
    if isinstance(sc, SledTest):
        return [(sc.occupant, 1.0, 0.0)]
    raise ValueError(f"scenario {type(sc).__name__}: not a 1-D scenario mjcrash can build")


def impact_state(model: mujoco.MjModel, masses: np.ndarray,
                 data: mujoco.MjData | None = None) -> tuple[np.ndarray, np.ndarray]:
    """([nv] accelerations a0 = f / m (m/s^2), [nu] actuator forces (N)) of a compiled
    1-D model at its keyframe state (each dof one mass of ``masses`` kg): the forces f
    the laws give at the impact state, without the armatures' inertia. ``data``: a
    scratch mjData of a model of the same structure (None: a new one)."""
    data = mujoco.MjData(model) if data is None else data
    mujoco.mj_resetDataKeyframe(model, data, 0)
    mujoco.mj_forward(model, data)
    a0 = (data.qfrc_passive + data.qfrc_actuator) / masses
    return a0, np.array(data.actuator_force)


@dataclass(frozen=True)
class LumpedPlan:
    """A 1-D model before any MjSpec exists: what :func:`build` wires and compiles.

    scenario: the one to run (output rate raised where :func:`.timestep.output_rate_for`
    says, with ``note`` saying why). bodies: the masses in dof order. pending: the
    tendon-borne laws in tendon order; junction: (vehicle, front element) of each half
    of a massless pair. pulses: (actuator, mass name, packed pulse) of a sled.
    masses: [nv] kg. rates, timestep (s): the timestep rule's rates and its step.
    """

    scenario: Scenario
    note: str
    bodies: tuple[LumpedBody, ...]
    pending: tuple[PendingElement, ...]
    junction: tuple[tuple[str, SeriesSolid], ...]
    pulses: tuple[tuple[str, str, np.ndarray], ...]
    masses: np.ndarray
    rates: Rates
    timestep: float

    @property
    def modelname(self) -> str:
        return self.scenario.title or self.scenario.kind

    def structure(self) -> tuple:
        """What fixes the compiled model's layout (object counts, names, order, the
        joints each tendon spans, the templates, the law kinds and parameter sizes),
        and nothing a value write can change: plans of equal structure compile to
        models that differ only in the fields :func:`write_values` writes."""
        sc = self.scenario
        elements = []
        for p in self.pending:
            law: tuple = ()
            if p.is_plugin:
                packed = laws.pack(p.element)
                law = (float(packed[0]), len(packed))
            elements.append((p.name, p.vehicle, p.channel, tuple(p.coefs.items()), p.is_plugin,
                             p.element is None, p.beam is None, type(p.element).__name__, law))
        return (type(sc).__name__, sc.kind, self.modelname,
                tuple((b.joint, b.sign, b.interface) for b in self.bodies), tuple(elements),
                tuple((v, e.name, e.rear) for v, e in self.junction),
                tuple((a, m, len(q), float(q[0])) for a, m, q in self.pulses))


def plan(scenario: Scenario) -> LumpedPlan:
    """The bodies, laws, pulses and timestep of a 1-D scenario (no MuJoCo call)."""
    massless = isinstance(scenario, VehicleImpact) and scenario.interface == "massless"

    # -- bodies -------------------------------------------------------------------------
    bodies: list[LumpedBody] = []
    for vehicle, sign, speed in _masses_of(scenario):
        for m in vehicle.masses:
            bodies.append(LumpedBody(vehicle.name, m.name, m.mass, sign, -sign * m.x, speed,
                                     False, m.size or block_size(m.mass)))
        if isinstance(scenario, VehicleImpact) and not massless:
            mi = scenario.interface_mass or 0.005 * min(v.total_mass for v in scenario.vehicles)
            bodies.append(LumpedBody(vehicle.name, INTERFACE, mi, sign, 0.0, speed, True,
                                     (0.02, 1.2, 0.3)))

    # -- elements ------------------------------------------------------------------
    k_contact = 0.0
    if isinstance(scenario, VehicleImpact) and not massless:
        k_front = max(e.max_stiffness() for v in scenario.vehicles for e in v.ends(BARRIER))
        k_contact = scenario.interface_stiffness or 20.0 * k_front
    pending: list[PendingElement] = []
    junction: list[tuple[str, SeriesSolid]] = []  # (vehicle, front element) of a massless pair
    for vehicle, _sign, _speed in _masses_of(scenario):
        for e in vehicle.elements:
            if massless and BARRIER in (e.front, e.rear):
                junction.append((vehicle.name, e))
                continue
            coefs: dict[str, float] = {}
            sgn_front, sgn_rear = (1.0, -1.0) if isinstance(e, Belt) else (-1.0, 1.0)
            for end, sgn in ((e.front, sgn_front), (e.rear, sgn_rear)):
                if end == SLED or (end == BARRIER and not isinstance(scenario, VehicleImpact)):
                    continue  # anchored to the world
                mname = INTERFACE if end == BARRIER else end
                coefs[f"{vehicle.name}/{mname}"] = sgn
            full = f"{vehicle.name}/{e.name}"
            pending.append(PendingElement(name=full, vehicle=vehicle.name, element=e,
                                          coefs=coefs, channel=full))
    if massless:
        (na, ea), (nb, eb) = junction
        pair = SeriesSolid(
            name="junction",
            front=BARRIER,
            rear=ea.rear,
            k1_front=ea.k1,
            k2_front=ea.k2,
            c_front=ea.c,
            form_front=ea.form,
            k1_rear=eb.k1,
            k2_rear=eb.k2,
            c_rear=eb.c,
            form_rear=eb.form,
        )
        pending.append(PendingElement(
            name="junction", vehicle="", element=pair, channel="junction",
            coefs={f"{na}/{ea.rear}": 1.0, f"{nb}/{eb.rear}": 1.0}))
    elif isinstance(scenario, VehicleImpact):
        va, vb = scenario.vehicles
        pending.append(PendingElement(
            name="interface_contact", vehicle="", element=None, channel="interface_contact",
            coefs={f"{va.name}/{INTERFACE}": 1.0, f"{vb.name}/{INTERFACE}": 1.0},
            contact_stiffness=k_contact))

    pulses: list[tuple[str, str, np.ndarray]] = []
    if isinstance(scenario, SledTest):
        for m in scenario.occupant.masses:
            jname = f"{scenario.occupant.name}/{m.name}"
            pulses.append((f"pulse/{jname}", m.name, laws.pack_pulse(scenario.pulse, m.mass)))

    # -- timestep -----------------------------------------------------------------
    jindex = {b.joint: i for i, b in enumerate(bodies)}
    masses = np.array([b.mass for b in bodies])
    rates = lumped_rates(pending, jindex.__getitem__, np.diag(masses))
    scenario, note = output_rate_for(scenario, rates.omega)
    h = choose_timestep(scenario, rates)
    return LumpedPlan(scenario=scenario, note=note, bodies=tuple(bodies),
                      pending=tuple(pending), junction=tuple(junction), pulses=tuple(pulses),
                      masses=masses, rates=rates, timestep=h)


def model_spec(pl: LumpedPlan) -> mujoco.MjSpec:
    """The MjSpec of a plan: templates, bodies, laws, pulses, timestep, damper
    armatures, and the keyframe at the initial speeds v0 (not yet the half kick)."""
    ensure_plugin_loaded()
    sc = pl.scenario
    spec = templates.spec("world.xml")
    spec.modelname = pl.modelname
    # a 1-D model has no sensors, and MuJoCo otherwise visits every plugin instance at
    # each of a step's three sensor stages: 5 % of a 1-D step (the results are the same
    # bit for bit)
    spec.option.disableflags = int(spec.option.disableflags) | int(
        mujoco.mjtDisableBit.mjDSBL_SENSOR)
    world = spec.worldbody
    if isinstance(sc, SledTest):
        world.add_frame().attach_body(templates.spec("sled.xml").body("sled"), "sled/", "")
    elif isinstance(sc, BarrierImpact):
        world.add_frame().attach_body(templates.spec("barrier.xml").body("barrier"),
                                      "barrier/", "")
    for b in pl.bodies:
        body = world.add_body(name=b.joint, pos=body_pos(b))
        body.explicitinertial = True
        body.mass = b.mass
        body.inertia = box_inertia(b.mass, b.size)
        body.add_joint(name=b.joint, type=mujoco.mjtJoint.mjJNT_SLIDE, axis=[b.sign, 0.0, 0.0])
        body.add_geom(
            name=b.joint, type=mujoco.mjtGeom.mjGEOM_BOX, size=[s / 2 for s in b.size],
            material="interface" if b.interface else "mass",
        )
    wire(spec, list(pl.pending))
    for aname, mname, params in pl.pulses:
        jname = f"{sc.occupant.name}/{mname}"
        add_plugin_actuator(spec, aname, mujoco.mjtTrn.mjTRN_JOINT, jname, params)
    spec.add_key(name=KEYFRAME, qvel=[b.speed for b in pl.bodies], qpos=[0.0] * len(pl.bodies))
    spec.option.timestep = pl.timestep
    compensate_dampers(spec, pl.pending, pl.timestep)
    spec.compiler.saveinertial = True  # model.xml carries the lumped masses
    return spec


def body_pos(b: LumpedBody) -> list[float]:
    """The body's position (m, world): the block's centre half its length behind the
    mass's station (picture only)."""
    return [b.x - b.sign * 0.5 * b.size[0], 0.0, 0.4]


def build(scenario: Scenario) -> BuiltModel:
    """Compile a 1-D scenario into a MuJoCo model; see the module docstring."""
    pl = plan(scenario)
    spec = model_spec(pl)
    model = compile_spec(spec, pl.scenario.kind)
    a0, force0 = impact_state(model, pl.masses)
    h = pl.timestep
    spec.key(KEYFRAME).qvel = [float(q) for q in model.key_qvel[0] - 0.5 * h * a0]  # half kick
    model = compile_spec(spec, pl.scenario.kind)
    return assemble(pl, spec, model, a0, force0)


def assemble(pl: LumpedPlan, spec: mujoco.MjSpec, model: mujoco.MjModel, a0: np.ndarray,
             force0: np.ndarray) -> BuiltModel:
    """The built model of a plan from its compiled ``model``: the slots (index maps)."""
    def joint_id(name: str) -> int:
        return mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, name)

    mass_slots = [MassSlot(vehicle=b.vehicle, name=b.name, mass=b.mass,
                           body=int(model.jnt_bodyid[joint_id(b.joint)]),
                           dof=int(model.jnt_dofadr[joint_id(b.joint)]),
                           speed=b.speed, interface=b.interface) for b in pl.bodies]
    element_slots = []
    for p in pl.pending:
        tid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_TENDON, p.name)
        coef = np.zeros(model.nv)
        for jname, cf in p.coefs.items():
            coef[model.jnt_dofadr[joint_id(jname)]] = cf
        aid, sadr, params = -1, -1, None
        if p.is_plugin:
            aid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_ACTUATOR, p.name)
            sadr = int(model.plugin_stateadr[model.actuator_plugin[aid]])
            params = laws.pack(p.element)
        common = dict(
            tendon=tid, actuator=aid, coef=coef, params=params, state_adr=sadr,
            stiffness=float(model.tendon_stiffness[tid]), damping=float(model.tendon_damping[tid]),
            deadband=(float(model.tendon_lengthspring[tid][0]),
                      float(model.tendon_lengthspring[tid][1])),
        )
        if p.name == "junction":
            for (jv, je), part in zip(pl.junction, ("front", "rear"), strict=False):
                element_slots.append(ElementSlot(vehicle=jv, element=je, name=je.name, part=part,
                                                 channel=f"{jv}/{je.name}", **common))
            continue
        name = p.element.name if p.element is not None else "interface_contact"
        element_slots.append(ElementSlot(vehicle=p.vehicle, element=p.element, name=name,
                                         channel=p.channel, **common))
    pulse_slots = []
    for aname, mname, params in pl.pulses:
        aid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_ACTUATOR, aname)
        slot = next(s for s in mass_slots if s.name == mname and not s.interface)
        pulse_slots.append(PulseSlot(mass=slot, actuator=aid, params=params))
    return BuiltModel(
        scenario=pl.scenario, spec=spec, model=model, timestep=pl.timestep,
        omega_max=pl.rates.omega_max, elements=tuple(element_slots),
        masses=tuple(mass_slots), pulses=tuple(pulse_slots), note=pl.note,
        impact_qacc=a0, impact_actuator_force=force0, plan=pl)
