"""One recorder: run built models in ``mujoco.batch`` C threads, recording every step.

Each simulation starts from its model's impact keyframe with all law states at zero.
Several models of one structure and step count run in one batch, each on its own
model; the records are bit for bit those of a model run alone.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import mujoco
import mujoco.batch
import numpy as np

from ..errors import SimulationError
from .slots import Built
from .timer import timer_off

#: bytes the records of a run may take at their peak unless the caller allows more (2 GB)
MEMORY_BUDGET = 2e9

TIME = int(mujoco.mjtState.mjSTATE_TIME)
PLUGIN_STATE = int(mujoco.mjtState.mjSTATE_PLUGIN)
#: what every run records at each step
RECORD = ("qpos", "qvel", "qacc", "ten_length", "actuator_force", TIME, PLUGIN_STATE)


@dataclass(frozen=True)
class Steps:
    """Raw per-step records of one run of N steps (states 0..N).

    qpos: [N+1, nv] positions of states 0..N.
    qvel: [N+2, nv] velocities; qvel[k] is the velocity state k starts with (reached
        by step k-1), qvel[N+1] the one step N reaches.
    qacc, ten_length, actuator_force: [N+1, ...] as evaluated at the start of step k.
    plugin_state: [N+1, nstate] the law states that step k starts with.
    time: [N+1] s, MuJoCo's clock at the start of step k.
    warnings: [mjNWARNING] counters after the run.
    qfrc_constraint: [N+1, nv] constraint forces at the start of step k (contact
        scenes; None where not recorded). plastic: [N+1, nplastic] the tendons'
        plastic ranges step k starts with (None where not recorded).
    """

    qpos: np.ndarray
    qvel: np.ndarray
    qacc: np.ndarray
    ten_length: np.ndarray
    actuator_force: np.ndarray
    plugin_state: np.ndarray
    time: np.ndarray
    warnings: np.ndarray
    qfrc_constraint: np.ndarray | None = None
    plastic: np.ndarray | None = None
    #: further MuJoCo fields a family asked for (name -> [N+1, size] as evaluated at the
    #: start of step k), e.g. body poses for the occupant
    extra: dict[str, np.ndarray] = field(default_factory=dict)


def record_bytes(built: Built, *, constraint: bool = False, extra: Sequence[str] = ()) -> int:
    """Peak bytes of the per-step records of one run (float64): the rollout's arrays and
    the copy the recorder makes of them, before any reduction."""
    m = built.model
    per_step = 2 * m.nq + 2 * m.nv + m.ntendon + m.nu + m.npluginstate + 2
    if constraint:
        per_step += m.nv + m.nplastic
    if extra:
        data = mujoco.MjData(m)
        per_step += sum(np.asarray(getattr(data, name)).size for name in extra)
    return 2 * 8 * per_step * (built.nsteps + 2)


def check_budget(builts: Sequence[Built], budget: float | None, *,
                 constraint: bool = False, extra: Sequence[str] = ()) -> None:
    """Refuse, before anything runs, records that would exceed ``budget`` bytes (None:
    :data:`MEMORY_BUDGET`), naming what it would take and what to change."""
    limit = MEMORY_BUDGET if budget is None else budget
    need = len(builts) * record_bytes(builts[0], constraint=constraint, extra=extra)
    if need > limit:
        b = builts[0]
        sc = b.scenario
        raise SimulationError(
            f"{sc.kind}: the run would record {need / 1e9:.3g} GB ({b.nsteps} steps of "
            f"{b.timestep:.3g} s over duration = {sc.duration:g} s, {len(builts)} case(s)), "
            f"more than the memory budget of {limit / 1e9:.3g} GB; shorten the duration, "
            f"lower the output rate or the stiffness that sets the timestep, or raise the "
            f"budget (memory_budget=..., mjcrash --memory-budget GB)")


def record(built: Built, *, constraint: bool = False, extra: Sequence[str] = (),
           memory_budget: float | None = None) -> Steps:
    """Run one model from its impact keyframe and record every step."""
    return record_many([built], nthread=1, constraint=constraint, extra=extra,
                       memory_budget=memory_budget)[0]


def record_many(builts: Sequence[Built], *, nthread: int = 0, constraint: bool = False,
                extra: Sequence[str] = (), memory_budget: float | None = None
                ) -> list[Steps]:
    """Run several built models of one structure and step count in mujoco.batch C
    threads (each simulation on its own model), recording every step of each.

    nthread: threads including the caller's; 0: one per CPU. constraint: also record
    the constraint forces and the tendons' plastic ranges (contact scenes). extra:
    further MuJoCo data fields to record (``Steps.extra``).
    memory_budget: bytes the records may take (None: :data:`MEMORY_BUDGET`); a run that
    would need more is refused before it starts (SimulationError).
    """
    first = builts[0]
    n = first.nsteps
    for b in builts[1:]:
        if b.nsteps != n or b.model.nq != first.model.nq or b.model.nu != first.model.nu \
                or b.model.npluginstate != first.model.npluginstate:
            raise ValueError("record_many: the models differ in structure or step count")
    check_budget(builts, memory_budget, constraint=constraint, extra=extra)
    fields: list = list(RECORD)
    if constraint:
        fields[5:5] = ["qfrc_constraint"]
        if first.model.nplastic:
            fields.append("plastic")
    fields += [name for name in extra if name not in fields]
    nsim = len(builts)
    batch = mujoco.batch.Batch(first.model, nsim=nsim, nthread=min(nthread or nsim, nsim))
    if nsim > 1:
        batch.set_models([b.model for b in builts])
    batch.reset(keyframe=[0] * nsim)
    with timer_off():  # MuJoCo's profiling clock: a fifth of a 1-D step (engine.timer)
        out = batch.rollout(n + 1, record=tuple(fields))
    result = []
    for i, b in enumerate(builts):
        m = b.model
        qfrc = plastic = None
        if constraint:
            qfrc = out["qfrc_constraint"][i]
            d0 = mujoco.MjData(m)
            mujoco.mj_resetDataKeyframe(m, d0, 0)
            plastic = (np.vstack([np.array(d0.plastic)[None, :], out["plastic"][i, :n]])
                       if m.nplastic else np.zeros((n + 1, 0)))
        result.append(Steps(
            qpos=np.vstack([m.key_qpos[0][None, :], out["qpos"][i, :n]]),
            qvel=np.vstack([m.key_qvel[0][None, :], out["qvel"][i]]),
            qacc=out["qacc"][i],
            ten_length=out["ten_length"][i],
            actuator_force=out["actuator_force"][i],
            plugin_state=np.vstack([np.zeros((1, m.npluginstate)), out[PLUGIN_STATE][i, :n]]),
            time=np.concatenate([[m.key_time[0]], out[TIME][i, :n, 0]]),
            warnings=np.array(batch.warning[i, :, 1]),  # (lastinfo, number) per kind
            qfrc_constraint=qfrc, plastic=plastic,
            extra={name: out[name][i] for name in extra},
        ))
    return result
