"""Typed pending elements and their wiring into an MjSpec, shared by every builder.

A builder first collects what the model needs as :class:`PendingElement` rows (one per
element, beam, face strip or contact spring), then :func:`wire` turns each row into a
fixed tendon over the joints it spans, with its law: a plain tendon spring/damper
(``springlength`` dead band), an ``mjcrash.element`` plugin actuator (parameters in
the numeric ``mjcrash/<actuator>``), an elastic-perfectly plastic beam
(``springyield``), or a one-sided contact spring. Rows are wired in order, so the
model's tendon, actuator and numeric indices follow the builder's order.

:func:`exact_xml` writes the compiled model back as MJCF with every number the
dynamics depend on in shortest round-trip decimals (MuJoCo 4.0.1 writes 6
significant digits), so the file reproduces the run exactly.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from dataclasses import dataclass, field

import mujoco
import numpy as np

from .. import laws
from ..model import AnyElement, Belt, BumperBeam, Damper, Kelvin, Spring

#: a dead band bound that stands for "no bound" (MuJoCo has no infinite springlength)
FAR = 1e9
#: the keyframe holding the impact state (initial positions and velocities)
KEYFRAME = "impact"


@dataclass(frozen=True)
class PendingElement:
    """One tendon-borne law, before the model is compiled.

    name: tendon (and actuator) name. vehicle: owner ("" for a two-vehicle junction,
    "barrier" for a face strip). element: the law (None for a contact spring or a beam).
    coefs: joint name -> coefficient, so that the tendon length is the deflection.
    channel: channel prefix of its Result channels. source: the 1-D element a path copy
    shares out ("" otherwise). path: path (or face strip) index, -1 if none.
    share: its share of ``source``. beam: the bumper beam law of a beam tendon.
    contact_stiffness: N/m of a one-sided contact spring (element None, no beam).
    """

    name: str
    vehicle: str
    element: AnyElement | None
    coefs: dict[str, float] = field(default_factory=dict)
    channel: str = ""
    source: str = ""
    path: int = -1
    share: float = 1.0
    beam: BumperBeam | None = None
    contact_stiffness: float = 0.0

    @property
    def is_plugin(self) -> bool:
        """True when the law is a plugin actuator (stateful laws)."""
        return self.beam is None and self.element is not None and bool(self.element.stateful)

    @property
    def law_stiffness(self) -> float:
        """N/m, the highest stiffness of the law (for the timestep rule)."""
        if self.beam is not None:
            return self.beam.k
        if self.element is None:
            return self.contact_stiffness
        return self.element.max_stiffness()

    @property
    def law_damping(self) -> float:
        """N s/m, the highest damping of the law (for the timestep rule)."""
        if self.beam is not None:
            return self.beam.c
        if self.element is None:
            return 0.0
        return self.element.max_damping()


def deadband(e: AnyElement) -> tuple[float, float]:
    """The tendon ``springlength`` range (m) of a plain tendon law."""
    if isinstance(e, Spring):
        g = e.free_play
        if e.one_sided == "compression":
            return (-FAR, g)
        if e.one_sided == "tension":
            return (-g, FAR)
        return (-g, g)
    if isinstance(e, Belt):
        return (-FAR, e.slack)
    return (0.0, 0.0)


def tendon_law(e: AnyElement) -> tuple[float, float]:
    """(stiffness N/m, damping N s/m) of an element that is a plain tendon."""
    if isinstance(e, (Spring, Belt)):
        return e.k, 0.0
    if isinstance(e, Damper):
        return 0.0, e.c
    if isinstance(e, Kelvin):
        return e.k, e.c
    raise ValueError(f"{type(e).__name__} {e.name!r}: not a plain tendon law")


def add_plugin_actuator(spec: mujoco.MjSpec, name: str, trntype: mujoco.mjtTrn,
                        target: str, params: np.ndarray) -> None:
    """An ``mjcrash.element`` actuator on ``target`` with its packed law ``params``
    (``mjcrash.field`` for a pulse_field law: :func:`mjcrash.laws.plugin_name`)."""
    plugin = laws.plugin_name(params)
    spec.activate_plugin(plugin)
    instance = spec.add_plugin(name=f"law/{name}", plugin_name=plugin, active=True)
    act = spec.add_actuator(name=name, trntype=trntype, target=target)
    act.plugin = instance
    act.plugin.name = f"law/{name}"
    act.plugin.active = True
    spec.add_numeric(name=laws.NUMERIC_PREFIX + name, data=[float(v) for v in params])


def wire(spec: mujoco.MjSpec, pending: list[PendingElement]) -> None:
    """Add a fixed tendon with its law for each pending row, in order."""
    for p in pending:
        tendon = spec.add_tendon(name=p.name)
        for jname, coef in p.coefs.items():
            tendon.wrap_joint(jname, coef)
        if p.beam is not None:
            tendon.stiffness = [p.beam.k, 0.0, 0.0]
            tendon.damping = [p.beam.c, 0.0, 0.0]
            tendon.springlength = [0.0, 0.0]
            if p.beam.k > 0.0:
                tendon.springyield = p.beam.yield_force / p.beam.k
        elif p.element is None:
            tendon.stiffness = [p.contact_stiffness, 0.0, 0.0]
            tendon.springlength = [-FAR, 0.0]
        elif p.is_plugin:
            add_plugin_actuator(spec, p.name, mujoco.mjtTrn.mjTRN_TENDON, p.name,
                                laws.pack(p.element))
        else:
            k, c = tendon_law(p.element)
            tendon.stiffness = [k, 0.0, 0.0]
            tendon.damping = [c, 0.0, 0.0]
            tendon.springlength = list(deadband(p.element))


def block_size(mass: float) -> tuple[float, float, float]:
    """A block of steel-ish density for the picture (m)."""
    side = max((mass / 2000.0) ** (1 / 3), 0.05)
    return (side, side, side)


def box_inertia(mass: float, size: tuple[float, float, float]) -> list[float]:
    """Principal inertias (kg m^2) of a uniform box of full edge lengths ``size`` (m)."""
    a, b, c = size
    return [mass * (b * b + c * c) / 12, mass * (a * a + c * c) / 12, mass * (a * a + b * b) / 12]


def number_text(values: np.ndarray | float) -> str:
    """Numbers as MJCF text in shortest round-trip decimals."""
    return " ".join(repr(float(v)) for v in np.atleast_1d(values))


def compile_spec(spec: mujoco.MjSpec, kind: str) -> mujoco.MjModel:
    """Compile, turning MuJoCo's refusal into a ValueError that names the scenario."""
    try:
        return spec.compile()
    except ValueError as exc:
        raise ValueError(f"{kind}: MuJoCo refused the model: {exc}") from exc


def without_crush_actuators(spec: mujoco.MjSpec, timestep: float) -> mujoco.MjModel:
    """The model of ``spec`` with its plugin actuators (and their plugin instances)
    removed, everything else as it is: bare MuJoCo's rate on the same model, the limit
    the benchmarks compare against."""
    bare = spec.copy()
    for act in list(bare.actuators):
        if act.plugin.plugin_name:
            bare.delete(act)
    for plugin in list(bare.plugins):
        bare.delete(plugin)
    model = bare.compile()
    if model.nplugin != 0 or model.opt.timestep != timestep:
        raise RuntimeError("without_crush_actuators: the bare model kept a plugin or "
                           "changed its timestep")
    return model


def model_binary(model: mujoco.MjModel) -> bytes:
    """The compiled model as MuJoCo's binary MJB (every number exact; loads with
    ``mujoco.MjModel.from_binary_path`` once the plugin library is loaded, in the same
    MuJoCo version)."""
    buffer = np.zeros(mujoco.mj_sizeModel(model), dtype=np.uint8)
    mujoco.mj_saveModel(model, None, buffer)
    return buffer.tobytes()


def exact_xml(xml: str, model: mujoco.MjModel) -> str:
    """Rewrite the dynamics-relevant numbers of a 1-D model's MJCF from ``model``."""
    root = ET.fromstring(xml)
    name = lambda obj, i: mujoco.mj_id2name(model, obj, i)  # noqa: E731
    opt = root.find("option")
    if opt is not None:
        opt.set("timestep", number_text(model.opt.timestep))
    bodies = {name(mujoco.mjtObj.mjOBJ_BODY, i): i for i in range(1, model.nbody)}
    for el in root.iter("body"):
        i = bodies.get(el.get("name"))
        inertial = el.find("inertial")
        if i is None or inertial is None:
            continue
        inertial.set("mass", number_text(model.body_mass[i]))
        inertial.set("pos", number_text(model.body_ipos[i]))
        inertial.set("diaginertia", number_text(model.body_inertia[i]))
    tendons = {name(mujoco.mjtObj.mjOBJ_TENDON, i): i for i in range(model.ntendon)}
    for el in root.iter("fixed"):
        i = tendons[el.get("name")]
        for attr, value in (("stiffness", model.tendon_stiffness[i]),
                            ("damping", model.tendon_damping[i]),
                            ("armature", model.tendon_armature[i]),
                            ("springlength", model.tendon_lengthspring[i])):
            if el.get(attr) is not None or np.any(value != 0):
                el.set(attr, number_text(value))
        for w, joint in enumerate(el.findall("joint")):
            joint.set("coef", number_text(model.wrap_prm[model.tendon_adr[i] + w]))
    numerics = {name(mujoco.mjtObj.mjOBJ_NUMERIC, i): i for i in range(model.nnumeric)}
    for el in root.iter("numeric"):
        i = numerics[el.get("name")]
        adr, size = model.numeric_adr[i], model.numeric_size[i]
        el.set("data", number_text(model.numeric_data[adr:adr + size]))
    for i, el in enumerate(root.iter("key")):
        el.set("qvel", number_text(model.key_qvel[i]))
        el.set("qpos", number_text(model.key_qpos[i]))
    return ET.tostring(root, encoding="unicode")


def _count(model: mujoco.MjModel, obj: mujoco.mjtObj) -> int:
    return {
        mujoco.mjtObj.mjOBJ_BODY: model.nbody, mujoco.mjtObj.mjOBJ_JOINT: model.njnt,
        mujoco.mjtObj.mjOBJ_GEOM: model.ngeom, mujoco.mjtObj.mjOBJ_SITE: model.nsite,
        mujoco.mjtObj.mjOBJ_PAIR: model.npair, mujoco.mjtObj.mjOBJ_TENDON: model.ntendon,
        mujoco.mjtObj.mjOBJ_ACTUATOR: model.nactuator,
    }[obj]


def exact_xml_planar(xml: str, model: mujoco.MjModel) -> str:
    """:func:`exact_xml` plus the numbers a 3D model adds: body poses, joint axes and
    limits, geom sizes and poses, sites, contact pairs, tendon yield, general actuators
    (tyres)."""
    root = ET.fromstring(exact_xml(xml, model))
    ids = lambda obj: {mujoco.mj_id2name(model, obj, i): i  # noqa: E731
                       for i in range(_count(model, obj))}
    bodies = ids(mujoco.mjtObj.mjOBJ_BODY)
    for el in root.iter("body"):
        i = bodies.get(el.get("name"))
        if i is None:
            continue
        el.set("pos", number_text(model.body_pos[i]))
        el.set("quat", number_text(model.body_quat[i]))
    joints = ids(mujoco.mjtObj.mjOBJ_JOINT)
    for el in root.iter("joint"):
        i = joints.get(el.get("name"))
        if i is None:
            continue
        el.set("axis", number_text(model.jnt_axis[i]))
        el.set("pos", number_text(model.jnt_pos[i]))
        if model.jnt_limited[i]:
            el.set("range", number_text(model.jnt_range[i]))
            el.set("solreflimit", number_text(model.jnt_solref[i]))
            el.set("solimplimit", number_text(model.jnt_solimp[i]))
    nsize = {int(mujoco.mjtGeom.mjGEOM_BOX): 3, int(mujoco.mjtGeom.mjGEOM_CYLINDER): 2,
             int(mujoco.mjtGeom.mjGEOM_SPHERE): 1, int(mujoco.mjtGeom.mjGEOM_CAPSULE): 2}
    geoms = ids(mujoco.mjtObj.mjOBJ_GEOM)
    for el in root.iter("geom"):
        i = geoms.get(el.get("name"))
        if i is None or el.get("fromto") is not None:
            continue
        n = nsize.get(int(model.geom_type[i]))
        if n is not None:
            el.set("size", number_text(model.geom_size[i][:n]))
        el.set("pos", number_text(model.geom_pos[i]))
        el.set("quat", number_text(model.geom_quat[i]))
    sites = ids(mujoco.mjtObj.mjOBJ_SITE)
    for el in root.iter("site"):
        i = sites.get(el.get("name"))
        if i is not None:
            el.set("pos", number_text(model.site_pos[i]))
    pairs = ids(mujoco.mjtObj.mjOBJ_PAIR)
    for el in root.iter("pair"):
        i = pairs.get(el.get("name"))
        if i is None:
            continue
        el.set("solref", number_text(model.pair_solref[i]))
        el.set("solimp", number_text(model.pair_solimp[i]))
        el.set("friction", number_text(model.pair_friction[i]))
    tendons = ids(mujoco.mjtObj.mjOBJ_TENDON)
    for el in root.iter("fixed"):
        i = tendons[el.get("name")]
        if model.tendon_springyield[i] > 0:
            el.set("springyield", number_text(model.tendon_springyield[i]))
    acts = ids(mujoco.mjtObj.mjOBJ_ACTUATOR)
    for el in root.iter("general"):
        i = acts.get(el.get("name"))
        if i is None:
            continue
        el.set("gear", number_text(model.actuator_gear[i]))
        el.set("biasprm", number_text(model.actuator_biasprm[i]))
        el.set("gainprm", number_text(model.actuator_gainprm[i]))
        if model.actuator_forcelimited[i]:
            el.set("forcerange", number_text(model.actuator_forcerange[i]))
    return ET.tostring(root, encoding="unicode")
