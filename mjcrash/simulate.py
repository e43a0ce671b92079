"""Run a built scenario in MuJoCo and turn the recorded steps into a Result.

The run is one ``mujoco.batch`` rollout (C loop, plugin laws in C), recording every
integration step. The recorded steps are reduced to the output rate:

* positions at the sample times exactly; velocities centred on them (the mean of the
  semi-implicit Euler velocities before and after), which makes them second-order
  accurate; accelerations and element forces as MuJoCo evaluated them at the start
  of the step.
* Energy ledger: kinetic energy from the centred velocities; element work
  W = integral of F d(deflection) by the trapezoid rule on the power F * v at every
  step; elastic energy from each law's state; absorbed = W - elastic for dissipative
  elements, zero for purely elastic ones; external work of the sled pulse likewise.
  balance = initial kinetic + external work - (kinetic + elastic + absorbed). Its
  size measures the integration error; more than 0.5 % of the reference energy (the
  initial kinetic energy plus the largest external work) fails the run.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import mujoco
import mujoco.batch
import numpy as np

from . import laws
from .build import INTERFACE, BuiltModel, ElementSlot, build
from .model import Scenario, SledTest
from .result import Result, channel_name

ENERGY_TOLERANCE = 0.005


class SimulationError(RuntimeError):
    """The run went unstable or broke its energy balance; the message says what to change."""


@dataclass(frozen=True)
class Steps:
    """Raw per-step records of one run of N steps (states 0..N).

    qpos: [N+1, nv] positions of states 0..N.
    qvel: [N+2, nv] velocities; qvel[k] is the velocity state k starts with (reached
        by step k-1), qvel[N+1] the one step N reaches.
    qacc, ten_length, actuator_force: [N+1, ...] as evaluated at the start of step k.
    plugin_state: [N+1, nstate] the law states that step k starts with.
    """

    qpos: np.ndarray
    qvel: np.ndarray
    qacc: np.ndarray
    ten_length: np.ndarray
    actuator_force: np.ndarray
    plugin_state: np.ndarray
    time: np.ndarray  # [N+1] s, MuJoCo's clock at the start of step k
    warnings: np.ndarray  # [mjNWARNING] counters after the run


TIME = int(mujoco.mjtState.mjSTATE_TIME)
RECORD = ("qpos", "qvel", "qacc", "ten_length", "actuator_force", TIME,
          int(mujoco.mjtState.mjSTATE_PLUGIN))


def simulate(scenario: Scenario, *, energy_tolerance: float = ENERGY_TOLERANCE) -> Result:
    """Build and run a scenario; see the module docstring for what is recorded."""
    return run(build(scenario), energy_tolerance=energy_tolerance)


def nsteps(built: BuiltModel) -> int:
    """Integration steps for the scenario's duration."""
    return built.output_stride * int(round(built.scenario.duration * built.scenario.output_rate))


def record(built: BuiltModel) -> Steps:
    """Run the model from its impact keyframe and record every step."""
    return record_many([built], nthread=1)[0]


def record_many(builts: Sequence[BuiltModel], *, nthread: int = 0) -> list[Steps]:
    """Run several built models of one structure and step count in mujoco.batch C
    threads (each simulation on its own model), recording every step of each.

    nthread: threads including the caller's; 0: one per CPU. The records are bit for bit
    those of one model run alone.
    """
    first = builts[0]
    n = nsteps(first)
    for b in builts[1:]:
        if nsteps(b) != n or b.model.nq != first.model.nq or b.model.nu != first.model.nu \
                or b.model.npluginstate != first.model.npluginstate:
            raise ValueError("record_many: the models differ in structure or step count")
    nsim = len(builts)
    batch = mujoco.batch.Batch(first.model, nsim=nsim, nthread=min(nthread or nsim, nsim))
    if nsim > 1 or builts[0].model is not first.model:
        batch.set_models([b.model for b in builts])
    batch.reset(keyframe=[0] * nsim)
    out = batch.rollout(n + 1, record=RECORD)
    result = []
    for i, b in enumerate(builts):
        m = b.model
        # the state the rollout starts from: the impact keyframe, law states at zero
        result.append(Steps(
            qpos=np.vstack([m.key_qpos[0][None, :], out["qpos"][i, :n]]),
            qvel=np.vstack([m.key_qvel[0][None, :], out["qvel"][i]]),
            qacc=out["qacc"][i],
            ten_length=out["ten_length"][i],
            actuator_force=out["actuator_force"][i],
            plugin_state=np.vstack([np.zeros((1, m.npluginstate)), out[RECORD[-1]][i, :n]]),
            time=np.concatenate([[m.key_time[0]], out[TIME][i, :n, 0]]),
            warnings=np.array(batch.warning[i, :, 1]),  # (lastinfo, number) per kind
        ))
    return result


def element_force(slot: ElementSlot, steps: Steps) -> np.ndarray:
    """[N+1] force of an element (N, >= 0 resists engagement) at the start of each step."""
    if slot.actuator >= 0:
        return -steps.actuator_force[:, slot.actuator]
    x = steps.ten_length[:, slot.tendon]
    v = steps.qvel[: len(x)] @ slot.coef  # the velocity each step starts with
    lo, hi = slot.deadband
    spring = slot.stiffness * (np.where(x > hi, x - hi, 0.0) + np.where(x < lo, x - lo, 0.0))
    return spring + slot.damping * v


def element_elastic(slot: ElementSlot, x: np.ndarray, state: np.ndarray) -> np.ndarray:
    """Recoverable energy (J) of an element at deflections x [n] with law states
    ``state``: [n, NSTATE] (or [n], the first state only, for one-state laws)."""
    if slot.params is not None:
        state = np.asarray(state)
        if int(slot.params[0]) == laws.SERIES_SOLID:
            return laws.series_elastic_energy(slot.params, x, state[:, 0], state[:, 1])
        return laws.elastic_energy(slot.params, x, state[:, 0] if state.ndim == 2 else state)
    lo, hi = slot.deadband
    excess = np.where(x > hi, x - hi, 0.0) + np.where(x < lo, x - lo, 0.0)
    return 0.5 * slot.stiffness * excess ** 2


def check_energy(kind: str, balance: np.ndarray, reference: float, h: float,
                 omega_max: float, tolerance: float, *, what: str,
                 detail: Callable[[int], str] | None = None) -> float:
    """The largest |balance| [N+1] (J) as a fraction of ``reference`` (J); raises
    SimulationError, saying where and what to change, above ``tolerance``.

    what: names the reference energy; detail(k): the ledger terms at step k, if given.
    """
    error = float(np.max(np.abs(balance)) / reference) if reference > 0 else 0.0
    if error > tolerance:
        k = int(np.argmax(np.abs(balance)))
        terms = f": {detail(k)}" if detail is not None else ""
        raise SimulationError(
            f"{kind}: energy balance error {100 * error:.3g} % of {what} {reference:.6g} J "
            f"(at t = {k * h:.6g} s{terms}) exceeds {100 * tolerance:g} %; reduce the "
            f"timestep (now {h:.3g} s, h*omega_max = {h * omega_max:.3g}), or look for an "
            f"element far stiffer, or a mass far lighter, than the rest")
    return error


def _junction_part(built: BuiltModel, slot: ElementSlot, x_total: np.ndarray,
                   state: np.ndarray, qpos: np.ndarray
                   ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Deflection (m) and elastic energy (J) of one half of a massless junction, and
    the displacement (m) of the junction in that vehicle's frame (its front)."""
    p = slot.params
    assert p is not None
    y_front = laws.series_junction(p, x_total, state[:, 0], state[:, 1])
    if slot.part == "front":
        y, s, law = y_front, state[:, 0], (p[1], p[2], p[4])
    else:
        y, s, law = x_total - y_front, state[:, 1], (p[5], p[6], p[8])
    rear = next(m for m in built.masses
                if m.vehicle == slot.vehicle and m.name == slot.element.rear)  # type: ignore[union-attr]
    return y, laws.solid_energy(*law, y, s), qpos[:, rear.dof] - y


def _trapezoid_cumulative(power: np.ndarray, h: float) -> np.ndarray:
    """[n] integral of power sampled every h, from 0 (trapezoid rule)."""
    out = np.zeros(len(power))
    out[1:] = np.cumsum(0.5 * h * (power[1:] + power[:-1]))
    return out


def run(built: BuiltModel, *, energy_tolerance: float = ENERGY_TOLERANCE) -> Result:
    """Run a built scenario and reduce it to a Result (raises SimulationError).

    3D models (:class:`mjcrash.build3d.BuiltModel3D`) run in :func:`mjcrash.simulate3d.run3d`.
    """
    from .build3d import BuiltModel3D

    if isinstance(built, BuiltModel3D):
        from .simulate3d import run3d

        return run3d(built, energy_tolerance=energy_tolerance)
    return reduce(built, record(built), energy_tolerance=energy_tolerance)


def reduce(built: BuiltModel, steps: Steps, *,
           energy_tolerance: float = ENERGY_TOLERANCE) -> Result:
    """Turn the recorded steps of a 1-D run into a Result (raises SimulationError)."""
    sc = built.scenario
    h = built.timestep
    nstep = nsteps(built)
    stride = built.output_stride
    if not (np.isfinite(steps.qpos).all() and np.isfinite(steps.qvel).all()) or (
            steps.warnings.size and steps.warnings.any()):
        bad = int(np.argmax(~np.isfinite(steps.qvel).all(axis=1))) if not np.isfinite(
            steps.qvel).all() else nstep
        raise SimulationError(
            f"{sc.kind}: the simulation went unstable (non-finite state or MuJoCo warning "
            f"near t = {bad * h:.6g} s with timestep {h:.3g} s); reduce the timestep or "
            f"check the stiffness and mass values (omega_max = {built.omega_max:.4g} rad/s)")

    # positions at states 0..N, centred velocities at states 0..N-1 (+ last from qacc)
    qpos = steps.qpos  # [N+1, nv]
    vbar = 0.5 * (steps.qvel[:-1] + steps.qvel[1:])  # [N+1, nv], centred on each state
    qacc = steps.qacc
    masses = np.array([slot.mass for slot in built.masses])

    kinetic = 0.5 * (vbar ** 2) @ masses  # [N+1]
    channels: dict[str, np.ndarray] = {}
    sample = np.arange(0, nstep + 1, stride)
    time = sample * h

    sled_a = np.zeros(nstep + 1)
    if isinstance(sc, SledTest):
        # at MuJoCo's own clock, as the plugin evaluated it (matters at pulse steps)
        sled_a = np.array([laws.pulse_accel(built.pulses[0].params, t) for t in steps.time])
    for slot in built.masses:
        base = channel_name(slot.vehicle, slot.name)
        channels[f"{base}/x"] = qpos[sample, slot.dof]
        channels[f"{base}/v"] = vbar[sample, slot.dof]
        channels[f"{base}/a"] = qacc[sample, slot.dof]
        if isinstance(sc, SledTest):
            # ground frame: the sled decelerates by a_sled, so absolute = relative - a_sled
            v_sled = sc.speed - _trapezoid_cumulative(sled_a, h)
            channels[f"{base}/a_abs"] = qacc[sample, slot.dof] - sled_a[sample]
            channels[f"{base}/v_abs"] = vbar[sample, slot.dof] + v_sled[sample]

    elastic_total = np.zeros(nstep + 1)
    absorbed_total = np.zeros(nstep + 1)
    for slot in built.elements:
        x = steps.ten_length[:, slot.tendon]
        f = element_force(slot, steps)
        xdot = vbar @ slot.coef
        state = (steps.plugin_state[:, slot.state_adr:slot.state_adr + laws.NSTATE]
                 if slot.state_adr >= 0 else np.zeros((nstep + 1, laws.NSTATE)))
        if slot.part:  # one half of a massless junction: its own deflection and energy
            x, elastic, front = _junction_part(built, slot, x, state, qpos)
            work = np.concatenate([[0.0], np.cumsum(0.5 * (f[1:] + f[:-1]) * np.diff(x))])
            channels[channel_name(slot.vehicle, f"{INTERFACE}/x")] = front[sample]
        else:
            work = _trapezoid_cumulative(f * xdot, h)
            elastic = element_elastic(slot, x, state)
        absorbed = work - elastic if slot.dissipative else np.zeros_like(work)
        elastic_total += elastic
        absorbed_total += absorbed
        base = channel_name(slot.vehicle, slot.name) if slot.vehicle else slot.name
        channels[f"{base}/deflection"] = x[sample]
        channels[f"{base}/force"] = f[sample]
        channels[f"{base}/absorbed"] = absorbed[sample]
        channels[f"{base}/elastic"] = elastic[sample]

    external = np.zeros(nstep + 1)
    for pslot in built.pulses:
        fp = pslot.params[1] * sled_a  # m * a_sled(t), forward
        external += _trapezoid_cumulative(fp * vbar[:, pslot.mass.dof], h)
    if isinstance(sc, SledTest):
        channels["sled/a"] = -sled_a[sample]
        channels["sled/v"] = (sc.speed - _trapezoid_cumulative(sled_a, h))[sample]

    balance = kinetic[0] + external - (kinetic + elastic_total + absorbed_total)
    reference = kinetic[0] + float(np.max(np.abs(external)))
    channels["energy/kinetic"] = kinetic[sample]
    channels["energy/elastic"] = elastic_total[sample]
    channels["energy/absorbed"] = absorbed_total[sample]
    channels["energy/external"] = external[sample]
    channels["energy/balance"] = balance[sample]
    error = check_energy(sc.kind, balance, reference, h, built.omega_max, energy_tolerance,
                         what="the reference energy")
    return Result(
        scenario=sc, time=time, channels=channels, timestep=h,
        energy_error=error, omega_max=built.omega_max)


__all__ = ["simulate", "run", "record", "record_many", "reduce", "check_energy",
           "SimulationError", "Steps", "nsteps",
           "element_force", "element_elastic"]
