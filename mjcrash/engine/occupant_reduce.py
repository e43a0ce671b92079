"""Run a built occupant sled (``mujoco.batch``, C loop) and reduce it to a Result.

Recorded steps are reduced as the 1-D runs are (see ``mjcrash.simulate``): positions at
the sample times, velocities centred (the mean of the semi-implicit Euler velocities
before and after), forces and accelerations as MuJoCo evaluated them at the start of
the step.

Channels (SI; vehicle frame x forward, y left, z up; "ground frame" adds the sled's
own motion to the sled-frame motion MuJoCo solves):

* ``occupant/<role>/a_x``, ``/a_y``, ``/a_z``: ground-frame acceleration (m/s^2) of
  the head, chest and pelvis accelerometers along the segment's own axes (J211 x
  forward: a chest decelerating in a frontal impact reads negative), ``/a_r`` the
  resultant; ``/x``, ``/y``, ``/z`` their position in the sled frame (m),
  ``/excursion_x`` the forward travel from t = 0 (m).
* ``occupant/chest/deflection``: sternum travel toward the spine (m, > 0 compressed).
* ``occupant/<femur>/force``: axial force across the femur load cell (N, > 0
  compression), from the momentum balance of everything distal of the cut.
* ``occupant/<knee site>/excursion_x``: forward knee travel (m).
* ``occupant/<segment>/px``, ``/py``, ``/pz``, ``/qw``, ``/qx``, ``/qy``, ``/qz``:
  every body's frame (origin m, orientation quaternion) in the sled frame (replay);
  ``/com_ax``, ``/com_ay``, ``/com_az``: the ground-frame acceleration of its centre
  of mass along the vehicle axes (m/s^2);
  ``occupant/joint/<joint>/q``: every joint's angle (rad) or slide (m).
* ``belt/<belt>/force`` (N), ``/length`` (m), ``/payout`` (load limiter), ``/pull_in``
  (pretensioner) (m), ``/absorbed``, ``/elastic`` (J).
* ``contact/<surface>/<sphere>/force`` (N, >= 0) and ``/deflection`` (m, the
  sphere's penetration; < 0: clearance), ``/friction_t1``, ``/friction_t2`` (N, the
  friction resisting sliding along the plane's fore-aft and lateral tangents),
  ``contact/<surface>/force`` the sum of the normal forces, ``/work`` their work and
  ``/friction_work`` the friction's (J).
* ``sled/a`` (m/s^2, the sled's acceleration along the load direction: -pulse) and
  ``sled/v`` (m/s).
* with a door (:mod:`mjcrash.engine.occupant_door`): ``contact/door/<contact>/force``
  and ``/deflection`` per body (pelvis, thorax, shoulder, ...), ``contact/door/force``,
  ``door/intrusion`` (m, the prescribed history), ``/displacement`` (m, as run),
  ``/velocity`` (m/s), ``/force`` (N) and ``energy/door`` (J, its work: external).
* ``energy/kinetic``, ``/elastic``, ``/absorbed``, ``/external``, ``/balance`` (J).

Energy ledger (sled frame): kinetic energy 0.5 v^T M(q) v with centred velocities;
external work of the inertial field (a(t) times the rate of the mass-weighted
position along the load direction) and the work of every law, W = integral of F dx
(trapezoid rule on F times the centred rate of the transmission length); elastic energy
of the joint springs, the locks, gravity (when on), the stops, and of every law from
its state;
absorbed = work - elastic for the contacts and belts (hysteresis, damping, load limiter
and, negative, the pretensioner's input), the friction work and the joint dampers'
work. balance = initial
kinetic + external - (kinetic + elastic + absorbed): more than 0.5 % of the reference
energy (initial kinetic plus the largest external work) fails the run.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import mujoco
import mujoco.batch
import numpy as np

from mjcrash import laws
from mjcrash.engine.ledger import check_energy
from mjcrash.engine.occupant_build import G0, BuiltOccupant, build_occupant_sled
from mjcrash.engine.occupant_door import door_terms
from mjcrash.engine.record import Steps
from mjcrash.engine.record import record_many as engine_record_many
from mjcrash.errors import SimulationError
from mjcrash.model.occupant_sled import OccupantSled
from mjcrash.result import Result

ENERGY_TOLERANCE = 0.005
TIME = int(mujoco.mjtState.mjSTATE_TIME)
PLUGIN = int(mujoco.mjtState.mjSTATE_PLUGIN)
RECORD = ("qpos", "qvel", "actuator_length", "actuator_force", "sensordata", "xpos",
          "xipos", "xquat", "site_xpos", "M", TIME, PLUGIN)


@dataclass(frozen=True)
class OccupantSteps:
    """Per-step records of one run of N steps (states 0..N).

    qpos [N+1, nq]; qvel [N+2, nv] (qvel[k]: the velocity state k starts with);
    actuator_length, actuator_force, sensordata, xpos, xipos, xquat, site_xpos, M
    [N+1, ...] as evaluated at the start of step k; plugin_state [N+1, nstate]: the law
    states step k starts with; time [N+1] (s); warnings: MuJoCo's warning counters.
    """

    qpos: np.ndarray
    qvel: np.ndarray
    actuator_length: np.ndarray
    actuator_force: np.ndarray
    sensordata: np.ndarray
    xpos: np.ndarray
    xipos: np.ndarray
    xquat: np.ndarray
    site_xpos: np.ndarray
    M: np.ndarray
    plugin_state: np.ndarray
    time: np.ndarray
    warnings: np.ndarray


#: what the occupant reducer needs beyond the engine's common records
OCCUPANT_FIELDS = ("actuator_length", "sensordata", "xpos", "xipos", "xquat", "site_xpos", "M")


def occupant_steps(built: BuiltOccupant, steps: Steps) -> OccupantSteps:
    """The occupant's view of the engine recorder's Steps (body poses reshaped)."""
    m, n1 = built.model, len(steps.qpos)
    x = steps.extra
    return OccupantSteps(
        qpos=steps.qpos, qvel=steps.qvel, actuator_length=x["actuator_length"],
        actuator_force=steps.actuator_force, sensordata=x["sensordata"],
        xpos=x["xpos"].reshape(n1, m.nbody, 3), xipos=x["xipos"].reshape(n1, m.nbody, 3),
        xquat=x["xquat"].reshape(n1, m.nbody, 4),
        site_xpos=x["site_xpos"].reshape(n1, m.nsite, 3), M=x["M"],
        plugin_state=steps.plugin_state, time=steps.time, warnings=steps.warnings)


def record_many(builts: Sequence[BuiltOccupant], *, nthread: int = 0) -> list[OccupantSteps]:
    """Run built occupant sleds of one structure and step count side by side in the
    engine's one recorder (``mujoco.batch`` C threads), recording every step.
    nthread: threads including the caller's; 0: one per simulation."""
    steps = engine_record_many(builts, nthread=nthread, extra=OCCUPANT_FIELDS)
    return [occupant_steps(b, s) for b, s in zip(builts, steps, strict=True)]


def reduce_steps(built: BuiltOccupant, steps: Steps, *,
                 energy_tolerance: float = ENERGY_TOLERANCE) -> Result:
    """The engine table's reducer: the recorder's Steps -> Result."""
    return reduce_occupant_sled(built, occupant_steps(built, steps),
                                energy_tolerance=energy_tolerance)


def record_occupant_sled(built: BuiltOccupant) -> OccupantSteps:
    """Run the model from its posture keyframe and record every step."""
    return record_many([built], nthread=1)[0]


def _cumtrapz(power: np.ndarray, h: float) -> np.ndarray:
    out = np.zeros(len(power))
    out[1:] = np.cumsum(0.5 * h * (power[1:] + power[:-1]))
    return out


def _rate(x: np.ndarray, h: float) -> np.ndarray:
    """Centred rate [N+1] of a length x [N+1] recorded at the step starts: for a
    transmission linear in qpos (x_{k+1} - x_{k-1}) / 2h is exactly its rate at the
    centred velocity; the run starts at rest (x_{-1} = x_0)."""
    xd = np.empty_like(x)
    xd[1:-1] = (x[2:] - x[:-2]) / (2 * h)
    xd[0] = (x[1] - x[0]) / (2 * h)
    xd[-1] = (x[-1] - x[-2]) / h
    return xd


def _rotations(q: np.ndarray) -> np.ndarray:
    """[n, 3, 3] rotation matrices of unit quaternions q [n, 4] (w, x, y, z)."""
    w, x, y, z = q[:, 0], q[:, 1], q[:, 2], q[:, 3]
    return np.stack([
        np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)], -1),
        np.stack([2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)], -1),
        np.stack([2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)], -1),
    ], -2)


def kinetic_energy(model: mujoco.MjModel, mass: np.ndarray, v: np.ndarray) -> np.ndarray:
    """[n] 0.5 v^T M v from MuJoCo's sparse (lower-triangular CSR) inertia M [n, nC]
    and velocities v [n, nv]."""
    rows = np.repeat(np.arange(model.nv), model.M_rownnz)
    cols = np.asarray(model.M_colind)
    weight = np.where(rows == cols, 0.5, 1.0)
    return np.einsum("kc,kc->k", mass * weight, v[:, rows] * v[:, cols])


def _subtree(model: mujoco.MjModel, root: int) -> list[int]:
    return [b for b in range(model.nbody)
            if b == root or _ancestor(model, root, b)]


def _ancestor(model: mujoco.MjModel, a: int, b: int) -> bool:
    while b > 0:
        b = int(model.body_parentid[b])
        if b == a:
            return True
    return False


def reduce_occupant_sled(built: BuiltOccupant, steps: OccupantSteps, *,
                         energy_tolerance: float = ENERGY_TOLERANCE) -> Result:
    """Turn the recorded steps of an occupant sled run into a Result (raises
    SimulationError on a non-finite state, a MuJoCo warning or a broken ledger)."""
    sc, m, h = built.scenario, built.model, built.timestep
    n = built.nsteps
    if not (np.isfinite(steps.qpos).all() and np.isfinite(steps.qvel).all()) or (
            steps.warnings.size and steps.warnings.any()):
        bad = np.flatnonzero(~np.isfinite(steps.qvel).all(axis=1))
        at = (bad[0] if bad.size else n) * h
        raise SimulationError(
            f"{sc.kind}: the simulation went unstable (non-finite state or MuJoCo warning "
            f"near t = {at:.6g} s with timestep {h:.3g} s); check the stiffness and mass "
            f"values (omega_max = {built.omega_max:.4g} rad/s)")
    if np.any(steps.qvel[0] != 0):
        raise ValueError("reduce_occupant_sled: the run must start at rest in the sled frame")
    sample = np.arange(0, n + 1, built.output_stride)
    ch: dict[str, np.ndarray] = {}
    vbar = 0.5 * (steps.qvel[:-1] + steps.qvel[1:])
    direction = np.array(sc.load_direction)
    gravity = np.array([0.0, 0.0, -G0 if sc.gravity else 0.0])
    field = built.slots("pulse")[0]
    a_pulse = steps.actuator_force[:, field.actuator]  # a(t) as the plugin evaluated it
    v_sled = sc.speed - _cumtrapz(a_pulse, h)
    ch["sled/a"] = -a_pulse[sample]
    ch["sled/v"] = v_sled[sample]

    def accel(name: str) -> np.ndarray:
        """[N+1, 3] ground-frame kinematic acceleration of a sensor's point (world axes)."""
        adr = built.sensors[name]
        return steps.sensordata[:, adr:adr + 3] + gravity - a_pulse[:, None] * direction

    rot = {b: _rotations(steps.xquat[:, b]) for b in set(built.bodies.values())}
    occ = sc.occupant
    for role, site in occ.instruments:  # noqa: B007
        sid = built.instruments[role]
        body = int(m.site_bodyid[sid])
        a_local = np.einsum("kji,kj->ki", rot[body], accel(f"acc/{role}"))
        base = f"occupant/{role}"
        for i, ax in enumerate("xyz"):
            ch[f"{base}/a_{ax}"] = a_local[sample, i]
            ch[f"{base}/{ax}"] = steps.site_xpos[sample, sid, i]
        ch[f"{base}/a_r"] = np.linalg.norm(a_local[sample], axis=1)
        ch[f"{base}/excursion_x"] = steps.site_xpos[sample, sid, 0] - steps.site_xpos[0, sid, 0]
    if built.sternum_dof >= 0:
        ch["occupant/chest/deflection"] = -steps.qpos[sample, built.sternum_dof]
    for site, sid in built.knees.items():
        ch[f"occupant/{site}/excursion_x"] = (steps.site_xpos[sample, sid, 0]
                                             - steps.site_xpos[0, sid, 0])
    for seg, body in built.bodies.items():
        base = f"occupant/{seg}"
        com_acc = accel(f"acc/com/{seg}")
        for i, c in enumerate(("x", "y", "z")):
            ch[f"{base}/p{c}"] = steps.xpos[sample, body, i]
            ch[f"{base}/com_a{c}"] = com_acc[sample, i]
        for i, c in enumerate(("qw", "qx", "qy", "qz")):
            ch[f"{base}/{c}"] = steps.xquat[sample, body, i]
    for j in built.joints:
        ch[f"occupant/joint/{j.name}/q"] = steps.qpos[sample, j.dof]

    # -- laws: forces, states, work
    sphere_segment = {sp.name: s.name for s in occ.segments for sp in s.spheres}
    sphere_segment["chest"] = "sternum"
    external = np.zeros(n + 1)
    elastic = np.zeros(n + 1)
    absorbed = np.zeros(n + 1)
    contact_force: dict[str, np.ndarray] = {}
    contact_work: dict[str, np.ndarray] = {}
    friction_work: dict[str, np.ndarray] = {}
    law_forces: dict[str, np.ndarray] = {}
    body_ids = np.array(list(built.bodies.values()))
    body_mass = np.array([built.masses[s] for s in built.bodies])
    # the field's work: a(t) times the rate of the mass-weighted position along it
    momentum_x = np.einsum("kbi,b,i->k", steps.xipos[:, body_ids], body_mass, direction)
    external += _cumtrapz(a_pulse * _rate(momentum_x, h), h)
    door_force: dict[str, np.ndarray] = {}
    for slot in built.laws:
        if slot.role in ("pulse", "door_drive"):
            continue
        x = steps.actuator_length[:, slot.actuator]
        f = -steps.actuator_force[:, slot.actuator]
        work = _cumtrapz(f * _rate(x, h), h)
        state = steps.plugin_state[:, slot.state_adr:slot.state_adr + laws.NSTATE]
        law_forces[slot.name] = f
        if slot.role == "belt":
            el = laws.retractor_elastic_energy(slot.params, x, state[:, 0], state[:, 1])
            base = f"belt/{slot.key[0]}"
            ch[f"{base}/force"] = f[sample]
            ch[f"{base}/length"] = x[sample]
            ch[f"{base}/payout"] = state[sample, 0]
            ch[f"{base}/pull_in"] = state[sample, 1]
            ch[f"{base}/elastic"] = el[sample]
            ch[f"{base}/absorbed"] = (work - el)[sample]
            elastic += el
            absorbed += work - el
        elif slot.role in ("contact", "door"):
            el = laws.elastic_energy(slot.params, x, state[:, 0])
            surface, sphere = slot.key
            if slot.role == "door":
                door_force[sphere] = f
            ch[f"contact/{surface}/{sphere}/force"] = f[sample]
            ch[f"contact/{surface}/{sphere}/deflection"] = x[sample]
            contact_force[surface] = contact_force.get(surface, 0.0) + f
            contact_work[surface] = contact_work.get(surface, 0.0) + work
            elastic += el
            absorbed += work - el
        elif slot.role == "friction":
            surface, sphere, tangent = slot.key
            ch[f"contact/{surface}/{sphere}/friction_{tangent}"] = f[sample]
            friction_work[surface] = friction_work.get(surface, 0.0) + work
            absorbed += work
        else:  # joint stops: elastic
            elastic += laws.elastic_energy(slot.params, x, state[:, 0])
    for surface, f in contact_force.items():
        ch[f"contact/{surface}/force"] = f[sample]
        ch[f"contact/{surface}/work"] = contact_work[surface][sample]
    for surface, w in friction_work.items():
        ch[f"contact/{surface}/friction_work"] = w[sample]

    # -- femur forces: the momentum balance of everything distal of the cut
    for femur, body in built.femurs.items():
        tree = _subtree(m, body)
        names = [seg for seg, b in built.bodies.items() if b in tree]
        cut = np.zeros((n + 1, 3))
        for seg in names:
            mass = built.masses[seg]
            cut += mass * accel(f"acc/com/{seg}") - mass * gravity
        for slot in built.laws:
            if slot.role in ("contact", "friction") and sphere_segment.get(slot.key[1]) in names:
                cut -= law_forces[slot.name][:, None] * np.array(slot.direction)[None, :]
        # in the ground frame the inertial loads are gone: m a_abs = sum of real forces
        axis = np.einsum("kij,j->ki", rot[body], np.array([0.0, 0.0, -1.0]))
        ch[f"occupant/{femur}/force"] = np.einsum("ki,ki->k", cut, axis)[sample]

    # -- energy ledger
    kinetic = kinetic_energy(m, steps.M, vbar)
    if sc.door is not None:  # the door is outside the occupant's system
        rate = _rate(steps.qpos[:, built.door_dof], h)
        door_ch, door_work, door_kinetic = door_terms(
            sc, steps.qpos, vbar, built.door_dof, door_force, rate, h, sample)
        ch.update(door_ch)
        external += door_work
        kinetic = kinetic - door_kinetic
    stiff = np.array([j.stiffness for j in built.joints])
    damp = np.array([j.damping for j in built.joints])
    dofs = np.array([j.dof for j in built.joints])
    q = steps.qpos[:, dofs]
    elastic += 0.5 * (q ** 2) @ stiff
    absorbed += _cumtrapz((steps.qvel[:-1, dofs] * vbar[:, dofs]) @ damp, h)
    for lock in built.locks:  # fixed tendons along qpos: spring and damper
        length = steps.qpos @ lock.coef
        elastic += 0.5 * lock.stiffness * length ** 2
        absorbed += _cumtrapz(lock.damping * (steps.qvel[:-1] @ lock.coef)
                              * (vbar @ lock.coef), h)
    if sc.gravity:
        height = steps.xipos[:, body_ids, 2] @ body_mass
        elastic += G0 * (height - height[0])
    balance = kinetic[0] + external - (kinetic + elastic + absorbed)
    reference = float(kinetic[0] + np.max(np.abs(external)))
    ch["energy/kinetic"] = kinetic[sample]
    ch["energy/elastic"] = elastic[sample]
    ch["energy/absorbed"] = absorbed[sample]
    ch["energy/external"] = external[sample]
    ch["energy/balance"] = balance[sample]
    error = check_energy(sc.kind, balance, reference, h, built.omega_max, energy_tolerance,
                         what="the reference energy")
    return Result(scenario=sc, time=sample * h, channels=ch, timestep=h, energy_error=error,
                  omega_max=built.omega_max)


def run_occupant_sled(scenario: OccupantSled, *,
                      energy_tolerance: float = ENERGY_TOLERANCE) -> Result:
    """Build, run and reduce an occupant sled scenario."""
    built = build_occupant_sled(scenario)
    return reduce_occupant_sled(built, record_occupant_sled(built),
                                energy_tolerance=energy_tolerance)


__all__ = ["OccupantSteps", "kinetic_energy", "record_many", "record_occupant_sled",
           "reduce_occupant_sled", "run_occupant_sled"]
