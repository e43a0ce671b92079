"""3D scenario -> MuJoCo model (MjSpec): planar vehicles with crushable outlines, their
partner, contact, tyres.

Each vehicle is built by :func:`mjcrash.engine.vehicle3d.add_vehicle` (root body on
planar joints, riders, outline cells, tyres, laws). Stateful laws are
``mjcrash.element`` plugin actuators exactly as in 1-D. The offset deformable barrier's
face strips ``barrier/face<j>`` slide along +x into the block, each on its share of the
face law.

Contact: by contype/conaffinity, no explicit pairs. The first vehicle's cells (and front
wheel lumps, :mod:`mjcrash.model.wheel`) are contype 1 / conaffinity 2 | 8, the second
vehicle's contype 2 / conaffinity 1 | 4 (the barrier's shapes and face strips contype 2
/ conaffinity 1, but a pole contype POLE_BIT = 16 / conaffinity 1), and a vehicle's
groove flanks (:mod:`mjcrash.engine.vehicle3d`) contype 4 (first) or 8 (second) /
conaffinity the partner's cells' bit, so a body meets only the other side's geoms, never
its own, flanks never meet flanks, and flanks never meet a pole (a flank it reached
would drag the neighbour into the pole's notch: only the cells meet it); the ground
and the riders' boxes collide with nothing. Every colliding geom carries the contact
friction (condim 3 with MuJoCo's elliptic cone, Coulomb's circle; condim 1 when
frictionless), so a glancing impact slides or sticks as Coulomb's law in the contact
says. MuJoCo contact is a
near-rigid barrier here, not a crush spring: solref = (tau, 1) is mass-scaled
(critically damped, time constant tau), solimp = (0.995, 0.995, 0.001), so a cell's
penetration under a force F is about 0.005 tau^2 F / m_cell (a fraction of a
millimetre); the crush law is in the cell behind. The cells' joint limits (their hard
stops, and the rigid rest stops of :mod:`mjcrash.engine.vehicle3d`) and the face strips'
limits use the same solref and solimp.

Timestep (the engine's rule h * omega_max <= 0.1, :mod:`mjcrash.engine.timestep`):
omega_max is the larger of (a) the highest natural frequency of the model with every
law at its highest *loading* stiffness (a crush law's loading slopes, every other law
as it is) and every damping rate, and (b) one tenth of the highest frequency with the
crush laws at their unloading stiffness (n k_u). So the loading pulse is resolved at
h omega <= 0.1 and the unloading branches, which drop a cell's force to its permanent
set within F/k_u (a fraction of a millimetre) and hold F^2/(2 k_u) of elastic energy,
at h omega <= 1 (stable; semi-implicit Euler's limit is 2). A bumper beam's links
(:mod:`mjcrash.model.beam`) count in (b) too, at their stiffness: they join light cells
to each other, and the fast modes they make (the cells moving against their
neighbours) carry no part of the crash pulse, so they are held stable rather than
resolved; the energy ledger still closes on them (tests/engine/test_beam.py). Contact:
tau = 1/omega_max.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field, replace

import mujoco
import numpy as np

from .. import laws
from ..blas import one_blas_thread
from ..model import (
    FACE_Z0,
    BarrierImpact3D,
    Crush,
    DeformableBarrier,
    Scenario,
    Vehicle3D,
    VehicleImpact3D,
)
from ..model.layout import Layout, layout
from . import templates
from .plugin import ensure_plugin_loaded
from .slots import Built, ElementSlot, FaceSlot, RiderSlot, TyreSlot
from .spec import (
    KEYFRAME,
    PendingElement,
    box_inertia,
    compile_spec,
    exact_xml_planar,
    number_text,
    wire,
)
from .timestep import H_RATE_EXPLICIT_PLANAR, choose_timestep, largest_eigenvalues
from .vehicle3d import TYRE_SLIP, CellSlot, VehicleParts, WheelSlot, add_vehicle, yaw_quat

__all__ = ["BuiltModel3D", "CONTACT_IMPEDANCE", "CellSlot", "TYRE_SLIP", "UNLOADING_MARGIN",
           "VehicleSlot", "build3d"]

#: contype of a pole: the first vehicle's cells meet it by their conaffinity 1, its
#: groove flanks (contype 4, conaffinity 2) do not
POLE_BIT = 16
#: solimp d of every contact (and hard stop): 0.5 % of a force shows up as penetration
CONTACT_IMPEDANCE = 0.995
CONTACT_DAMPRATIO = 1.0
#: the crush laws' unloading branches are held to h * omega <= UNLOADING_MARGIN * 0.1
UNLOADING_MARGIN = 10.0


@dataclass(frozen=True)
class VehicleSlot:
    """Where a 3D vehicle lives in the model (dofs, initial pose, its parts)."""

    name: str
    vehicle: Vehicle3D
    body: int
    dof_x: int
    dof_y: int
    dof_yaw: int
    x0: float
    y0: float
    heading0: float
    vx0: float
    vy0: float
    body_mass: float  # kg, the root body's own mass
    body_com: tuple[float, float]  # m, its centre of mass in the body frame
    body_izz: float  # kg m^2, its own yaw inertia about its centre of mass
    riders: tuple[RiderSlot, ...]
    cells: tuple[CellSlot, ...]
    tyres: tuple[TyreSlot, ...]
    wheels: tuple[WheelSlot, ...] = ()  # the front wheel lumps (none without a Wheel)

    @property
    def dofs(self) -> tuple[int, int, int]:
        return (self.dof_x, self.dof_y, self.dof_yaw)

    @property
    def speed(self) -> float:
        """m/s, the initial speed."""
        return math.hypot(self.vx0, self.vy0)


@dataclass(frozen=True)
class BuiltModel3D(Built):
    """A compiled 3D scenario and the map from its objects to model indices.

    omega_max: rad/s, the frequency the timestep was chosen for (see the module
    docstring), which also sets the contact time constant ``contact_timeconst`` =
    1 / omega_max (s). omega_loading, omega_unloading: its two parts (rad/s).
    """

    contact_timeconst: float
    vehicles: tuple[VehicleSlot, ...]
    faces: tuple[FaceSlot, ...]
    layout: Layout
    omega_loading: float = 0.0
    omega_unloading: float = 0.0
    #: the timestep rule's inputs, kept for models derived from this one
    #: (:mod:`.reparam3d`): the laws' rows and the tyres' (site, limits)
    law_rows: tuple = field(default=(), repr=False)
    tyre_rows: tuple = field(default=(), repr=False)

    def to_xml(self) -> str:
        """The model as MJCF with every number the dynamics depend on written exactly
        (shortest round-trip decimals from the compiled model), the geoms' contact
        parameters included."""
        return _exact_contacts(exact_xml_planar(self.spec.to_xml(), self.model), self.model)


def _exact_contacts(xml: str, model: mujoco.MjModel) -> str:
    """Rewrite the geoms' solref, solimp, friction and margin from ``model`` in
    shortest round-trip decimals."""
    root = ET.fromstring(xml)
    ids = {mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_GEOM, i): i for i in range(model.ngeom)}
    for el in root.iter("geom"):
        i = ids.get(el.get("name"))
        if i is None or not (model.geom_contype[i] or model.geom_conaffinity[i]):
            continue
        for attr, value in (("solref", model.geom_solref[i]), ("solimp", model.geom_solimp[i]),
                            ("friction", model.geom_friction[i]),
                            ("margin", model.geom_margin[i])):
            el.set(attr, number_text(value))
    return ET.tostring(root, encoding="unicode")


#: a barrier shape of the layout -> (its MJCF template, the body and geom name in it)
SHAPE_TEMPLATES = {"wall": ("wall.xml", "wall"), "barrier": ("offset_barrier.xml", "barrier"),
                   "pole": ("pole.xml", "pole"), "block": ("deformable_barrier.xml", "block")}


def shape_body(name: str) -> str:
    """The body (and geom) name, less the ``barrier/`` prefix, of a layout shape."""
    return SHAPE_TEMPLATES[name][1]


def _loading_stiffness(p: PendingElement) -> tuple[float, float]:
    """(loading, unloading) stiffness N/m of a pending law for the timestep rule."""
    e = p.element
    if p.beam is not None:  # under the unloading rule (the module docstring)
        return 0.0, p.beam.k
    if isinstance(e, Crush):
        slopes = [
            (f1 - f0) / (d1 - d0)
            for (d0, f0), (d1, f1) in zip(e.loading, e.loading[1:], strict=False)
        ]
        return max(max(slopes), 0.0), e.unloading_exponent * e.unloading_stiffness
    k = p.law_stiffness
    return k, k


class _Builder:
    """One build: accumulates bodies and laws, then compiles twice (the first time to
    measure the mass matrix for the timestep)."""

    def __init__(self, sc: Scenario) -> None:
        self.sc = sc
        self.lay = layout(sc)
        spec = templates.spec("world.xml")
        spec.modelname = sc.title or sc.kind
        # contact on; sensors off (a 3D model has none, and MuJoCo otherwise visits
        # every plugin instance three times a step for sensor work: 5 % of the step);
        # island discovery off (the cells ride on their vehicle and vehicles in contact
        # make one island anyway, so splitting buys nothing and its bookkeeping is 5 % of
        # the step; the solution moves within the solver's tolerance, 5e-11 m in qpos)
        dsbl = mujoco.mjtDisableBit
        spec.option.disableflags = (
            int(spec.option.disableflags) & ~int(dsbl.mjDSBL_CONTACT)
        ) | int(dsbl.mjDSBL_SENSOR) | int(dsbl.mjDSBL_ISLAND)
        spec.compiler.saveinertial = True
        spec.option.cone = mujoco.mjtCone.mjCONE_ELLIPTIC  # Coulomb's circular cone
        self.spec = spec
        self.pending: list[PendingElement] = []
        self.partner_geoms: list[str] = []  # rigid shapes and face strips of the barrier
        self.faces: list[dict] = []
        self.vehicles: list[VehicleParts] = []

    def barrier(self) -> None:
        sc = self.sc
        if not isinstance(sc, BarrierImpact3D):
            return
        b = sc.barrier
        for name, kind, (cx, cy), yaw, size in self.lay.shapes:
            template, body = SHAPE_TEMPLATES[name]
            src = templates.spec(template)
            self.spec.worldbody.add_frame().attach_body(src.body(body), "barrier/", "")
            bs = self.spec.body(f"barrier/{body}")
            g = self.spec.geom(f"barrier/{body}")
            bs.pos = [cx, cy, 0.0]
            bs.quat = yaw_quat(yaw)
            g.pos = [0.0, 0.0, size[2] if kind == "box" else size[1]]  # on the ground
            g.size = list(size) if kind == "box" else [size[0], size[1], 0.0]
            self.partner_geoms.append(f"barrier/{body}")
        if isinstance(b, DeformableBarrier):
            law_mass = b.mass / b.segments
            for j, (_name, _kind, (cx, cy), _yaw, size) in enumerate(self.lay.faces):
                src = templates.spec("deformable_barrier.xml")
                self.spec.worldbody.add_frame().attach_body(src.body("face"), "barrier/", str(j))
                body = self.spec.body(f"barrier/face{j}")
                body.pos = [cx, cy, FACE_Z0 + size[2]]
                body.explicitinertial = True
                body.mass = law_mass
                body.ipos = [0.0, 0.0, 0.0]
                body.iquat = [1.0, 0.0, 0.0, 0.0]
                body.inertia = box_inertia(law_mass, (2 * size[0], 2 * size[1], 2 * size[2]))
                joint = self.spec.joint(f"barrier/face{j}")
                joint.range = [0.0, b.depth + 1.0]  # no way out of the block
                g = self.spec.geom(f"barrier/face{j}")
                g.size = list(size)
                self.partner_geoms.append(f"barrier/face{j}")
                self.faces.append(dict(index=j, mass=law_mass, y=cy, joint=f"barrier/face{j}"))
                self.pending.append(PendingElement(
                    name=f"barrier/face{j}", vehicle="barrier", element=b.segment_law(j),
                    coefs={f"barrier/face{j}": 1.0}, channel=f"barrier/face{j}", source="face",
                    path=j, share=1.0 / b.segments))

    def add_vehicles(self) -> None:
        for i, veh in enumerate(self.sc.vehicles3d):  # type: ignore[attr-defined]
            self.vehicles.append(add_vehicle(
                self.spec, veh, self.lay.vehicles[i], group=1 + i,
                ground_friction=self.sc.ground_friction,  # type: ignore[attr-defined]
                pending=self.pending))

    def contact(self, tau: float, friction: float) -> None:
        """Contact parameters on every colliding geom, and the hard stops' softness."""
        solref = [tau, CONTACT_DAMPRATIO]
        solimp = [CONTACT_IMPEDANCE, CONTACT_IMPEDANCE, 0.001, 0.5, 2.0]
        geoms = [c["joint"] for v in self.vehicles for c in v.cells + v.wheels] + \
            [g for v in self.vehicles for c in v.cells for g in c["flanks"]] + \
            self.partner_geoms
        for gname in geoms:
            g = self.spec.geom(gname)
            if gname == "barrier/pole":  # the cells', not the flanks'
                g.contype, g.conaffinity = POLE_BIT, 1
            elif gname.startswith("barrier/"):
                g.contype, g.conaffinity = 2, 1
            g.condim = 3 if friction > 0.0 else 1
            g.friction = [friction, 0.005, 0.0001]
            g.solref = solref
            g.solimp = solimp
            g.solmix = 1.0
            g.margin = 0.0
            g.gap = 0.0
        stops = [c["joint"] for v in self.vehicles for c in v.cells + v.wheels]
        stops += [f["joint"] for f in self.faces]
        for name in stops:
            j = self.spec.joint(name)
            j.solref_limit = solref
            j.solimp_limit = solimp

    def tyre_rows(self) -> tuple[tuple[str, float, float], ...]:
        """(site name, longitudinal limit N, lateral limit N) of every tyre."""
        return tuple((f"{v.name}/tyre{j}", t["limit_long"], t["limit_lat"])
                     for v in self.vehicles for j, t in enumerate(v.tyres))


#: one law's row in the timestep rule: (dofs, coefficients, loading and unloading
#: stiffness N/m, damping N s/m)
LawRow = tuple[np.ndarray, np.ndarray, float, float, float]


def law_rows(pending: list[PendingElement], model: mujoco.MjModel) -> tuple[LawRow, ...]:
    """The laws' rows of the timestep rule, on the dofs of ``model``."""
    dof_of = {mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_JOINT, j):
              int(model.jnt_dofadr[j]) for j in range(model.njnt)}
    rows = []
    for p in pending:
        row: dict[int, float] = {}
        for jname, coef in p.coefs.items():
            d = dof_of[jname]
            row[d] = row.get(d, 0.0) + coef
        idx = np.fromiter(row, dtype=int, count=len(row))
        vals = np.fromiter(row.values(), dtype=float, count=len(row))
        kl, ku = _loading_stiffness(p)
        rows.append((idx, vals, kl, ku, p.law_damping))
    return tuple(rows)


def model_rates(model: mujoco.MjModel, rows: tuple[LawRow, ...],
                tyres: tuple[tuple[str, float, float], ...]) -> tuple[float, float, float]:
    """(omega_loading, omega_unloading, damping rate) of ``model`` at qpos0 with the
    laws ``rows`` and the tyres ``tyres`` (:meth:`_Builder.tyre_rows`)."""
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    nv = model.nv
    mass = np.zeros((nv, nv))
    mujoco.mj_fullM(model, data, mass)
    k_load = np.zeros((nv, nv))
    k_unload = np.zeros((nv, nv))
    cmat = np.zeros((nv, nv))
    for idx, vals, kl, ku, c in rows:
        # a law's row has a few dofs: its outer product added on those entries only,
        # the same products in the same order as the dense sum (the other entries
        # would add exact zeros), so the matrices are those of the dense sum exactly
        block = np.ix_(idx, idx)
        outer = np.outer(vals, vals)
        k_load[block] += kl * outer
        k_unload[block] += ku * outer
        cmat[block] += c * outer
    for site, limit_long, limit_lat in tyres:
        sid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, site)
        jacp = np.zeros((3, nv))
        mujoco.mj_jacSite(model, data, jacp, None, sid)
        frame = data.site_xmat[sid].reshape(3, 3)
        for axis, limit in ((0, limit_long), (1, limit_lat)):
            if limit > 0.0:
                row = frame[:, axis] @ jacp
                cmat += limit / TYRE_SLIP * np.outer(row, row)
    # on one BLAS thread: LAPACK's eigenvalues round by OpenBLAS's thread count, and a
    # model built beside a sweep's other cases (which hold one thread, mjcrash.blas)
    # must be the model built alone, to the bit (its contact solref follows from them)
    with one_blas_thread():
        lk, lc, lu = largest_eigenvalues(mass, k_load, cmat, k_unload)
    return math.sqrt(max(lk, 0.0)), math.sqrt(max(lu, 0.0)), max(lc, 0.0)


def timestep_where(w_unload: float) -> str:
    """What a refused 3D timestep was chosen for (the timestep rule's message)."""
    return (" (the laws' loading and damping on the cells and masses, and "
            f"{1 / UNLOADING_MARGIN:g} x the unloading frequency {w_unload:.6g} rad/s)")


def build3d(scenario: Scenario) -> BuiltModel3D:
    """Compile a 3D scenario into a MuJoCo model; see the module docstring."""
    if not isinstance(scenario, (BarrierImpact3D, VehicleImpact3D)):
        raise ValueError(f"build3d: {type(scenario).__name__} is not a 3D scenario")
    ensure_plugin_loaded()
    b = _Builder(scenario)
    b.barrier()
    b.add_vehicles()
    wire(b.spec, b.pending)
    b.spec.option.timestep = 1e-5  # placeholder for the first compile
    first = compile_spec(b.spec, scenario.kind)
    rows, tyres = law_rows(b.pending, first), b.tyre_rows()
    w_load, w_unload, rate = model_rates(first, rows, tyres)
    omega_max = max(w_load, rate, w_unload / UNLOADING_MARGIN)
    # every 3D damper (tendon, plugin law, tyre) acts at the start of the step
    h = choose_timestep(scenario, omega_max, explicit_rate=rate,
                        explicit_limit=H_RATE_EXPLICIT_PLANAR, where=timestep_where(w_unload))
    tau = 1.0 / (CONTACT_DAMPRATIO * omega_max)
    b.contact(tau, scenario.contact_friction)
    b.spec.option.timestep = h
    # impact keyframe: each vehicle's world velocity on its slides
    qvel = np.zeros(first.nv)
    for v in b.vehicles:
        for axis, value in (("x", v.pose.vx), ("y", v.pose.vy)):
            jid = mujoco.mj_name2id(first, mujoco.mjtObj.mjOBJ_JOINT, f"{v.name}/{axis}")
            qvel[first.jnt_dofadr[jid]] = value
    b.spec.add_key(name=KEYFRAME, qvel=[float(x) for x in qvel], qpos=[0.0] * first.nq)
    model = compile_spec(b.spec, scenario.kind)
    built = _slots(b, scenario, model, h, omega_max, tau, w_load, w_unload)
    return replace(built, law_rows=rows, tyre_rows=tyres)


def _slots(b: _Builder, sc: Scenario, model: mujoco.MjModel, h: float, omega_max: float,
           tau: float, w_load: float, w_unload: float) -> BuiltModel3D:
    def jid(name: str) -> int:
        return mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, name)

    def dof(name: str) -> int:
        return int(model.jnt_dofadr[jid(name)])

    def gid(name: str) -> int:
        return mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, name)

    def aid(name: str) -> int:
        return mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_ACTUATOR, name) if name else -1

    vehicles = []
    for v in b.vehicles:
        n, pose = v.name, v.pose
        riders = tuple(RiderSlot(name=r["name"], mass=r["mass"],
                                 body=int(model.jnt_bodyid[jid(f"{n}/{r['name']}")]),
                                 dof=dof(f"{n}/{r['name']}"), station=r["station"], izz=r["izz"])
                       for r in v.riders)
        cells = tuple(CellSlot(cell=c["cell"], body=int(model.jnt_bodyid[jid(c["joint"])]),
                               dof=dof(c["joint"]), geom=gid(c["joint"]), anchor=c["anchor"],
                               axis=c["axis"], mass=c["mass"], izz=c["izz"],
                               carrier_dof=dof(c["carrier"]) if c["carrier"] else -1,
                               carrier_axis=next((x["axis"] for x in v.cells
                                                  if x["joint"] == c["carrier"]), (0.0, 0.0)))
                      for c in v.cells)
        tyres = tuple(TyreSlot(x=t["x"], y=t["y"], normal=t["normal"],
                               limit_long=t["limit_long"], limit_lat=t["limit_lat"],
                               act_long=aid(t["act_long"]), act_lat=aid(t["act_lat"]))
                      for t in v.tyres)
        wheels = tuple(WheelSlot(wheel=w["wheel"], body=int(model.jnt_bodyid[jid(w["joint"])]),
                                 dof=dof(w["joint"]), geom=gid(w["joint"]), anchor=w["anchor"],
                                 axis=w["axis"], mass=w["mass"], izz=w["izz"])
                       for w in v.wheels)
        vehicles.append(VehicleSlot(
            name=n, vehicle=v.vehicle, body=int(model.jnt_bodyid[jid(f"{n}/x")]),
            dof_x=dof(f"{n}/x"), dof_y=dof(f"{n}/y"), dof_yaw=dof(f"{n}/yaw"),
            x0=pose.x, y0=pose.y, heading0=pose.heading, vx0=pose.vx, vy0=pose.vy,
            body_mass=v.body_mass, body_com=v.body_com, body_izz=v.body_izz,
            riders=riders, cells=cells, tyres=tyres, wheels=wheels))
    faces = tuple(FaceSlot(index=f["index"], mass=f["mass"],
                           body=int(model.jnt_bodyid[jid(f["joint"])]), dof=dof(f["joint"]),
                           y=f["y"], geom=gid(f["joint"]))
                  for f in b.faces)
    elements = []
    for p in b.pending:
        tid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_TENDON, p.name)
        coef = np.zeros(model.nv)
        for jname, cf in p.coefs.items():
            coef[dof(jname)] += cf
        act, sadr, params = -1, -1, None
        if p.is_plugin:
            act = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_ACTUATOR, p.name)
            sadr = int(model.plugin_stateadr[model.actuator_plugin[act]])
            params = laws.pack(p.element)
        elements.append(ElementSlot(
            vehicle=p.vehicle, element=p.element, name=p.name.split("/")[-1], tendon=tid,
            actuator=act, coef=coef, params=params, state_adr=sadr,
            stiffness=float(model.tendon_stiffness[tid]), damping=float(model.tendon_damping[tid]),
            deadband=(float(model.tendon_lengthspring[tid][0]),
                      float(model.tendon_lengthspring[tid][1])),
            channel=p.channel, source=p.source, path=p.path, share=p.share,
            plastic_adr=int(model.tendon_plasticadr[tid]), beam=p.beam is not None))
    return BuiltModel3D(scenario=sc, spec=b.spec, model=model, timestep=h, omega_max=omega_max,
                        contact_timeconst=tau, vehicles=tuple(vehicles),
                        elements=tuple(elements), faces=faces, layout=b.lay,
                        omega_loading=w_load, omega_unloading=w_unload)
