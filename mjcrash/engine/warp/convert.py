"""A built 1-D model -> the same model with USER actuators in place of the C plugin.

MJWarp refuses actuator plugins. :func:`user_model` copies the built model's spec and
turns every ``mjcrash.element`` plugin actuator into a general actuator with gain and
bias type USER (the force comes from the bias callback, :mod:`.kernels`) and, for the
stateful laws, dyntype USER with ``actdim`` = :data:`~.kernels.ACTDIM` (the law's
state in ``act``); a sled pulse has no state (dyntype NONE). Actuator order, names,
transmissions, bodies, tendons and the timestep stay as built, so the built model's
slots (:class:`mjcrash.engine.slots.ElementSlot`, ``PulseSlot``) index the new model alike.
The packed law of each actuator is read from the built model's numeric
``mjcrash/<actuator>``, as the plugin reads it.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from ... import laws
from ..build_lumped import BuiltModel

#: act numbers per stateful law actuator (kept equal to kernels.ACTDIM, which needs warp)
ACTDIM = 4
#: law kinds with a Warp kernel (mjcrash.laws)
KINDS = (laws.CRUSH, laws.KELVIN_CONTACT, laws.MAXWELL, laws.STANDARD_SOLID, laws.BELT,
         laws.PULSE, laws.SERIES_SOLID, laws.HELD_CRUSH)


@dataclass(frozen=True)
class UserModel:
    """A built model with USER actuators for MJWarp.

    model: the converted MjModel (no plugins). actuators: [nlaw] actuator ids of the
    laws. params: the packed law of each (float64 vectors, :func:`mjcrash.laws.pack`).
    state_index: [npluginstate] for each plugin-state number of the built model, the
    ``act`` number that holds it in the converted model (-1: a pulse's unused state).
    """

    built: BuiltModel
    model: mujoco.MjModel
    actuators: np.ndarray
    params: tuple[np.ndarray, ...]
    state_index: np.ndarray

    @property
    def kinds(self) -> tuple[int, ...]:
        """The law kind of each law actuator."""
        return tuple(int(p[0]) for p in self.params)

    def initial_act(self) -> np.ndarray:
        """[na] act at the impact keyframe: law states zero, last advanced at the
        keyframe's time (so the first step starts from the zero state)."""
        m = self.model
        act = np.zeros(m.na)
        for u in self.actuators:
            adr = int(m.actuator_actadr[u])
            if adr >= 0:
                act[adr + ACTDIM - 1] = m.key_time[0]
        return act


def has_constraints(m: mujoco.MjModel) -> str:
    """What in m could make a constraint row (empty: nothing)."""
    reasons = []
    if not m.opt.disableflags & mujoco.mjtDisableBit.mjDSBL_CONTACT and m.ngeom:
        reasons.append("contact is enabled")
    if m.neq:
        reasons.append(f"{m.neq} equality constraints")
    if m.njnt and np.any(m.jnt_limited):
        reasons.append("limited joints")
    if m.ntendon and np.any(m.tendon_limited):
        reasons.append("limited tendons")
    if (m.nv and np.any(m.dof_frictionloss)) or (m.ntendon and np.any(m.tendon_frictionloss)):
        reasons.append("friction loss")
    return ", ".join(reasons)


def user_model(built: BuiltModel, *, constraints: bool = False) -> UserModel:
    """Convert a built 1-D model (see the module docstring).

    constraints: also convert a model with contact or constraints (a 3D model,
    :class:`mjcrash.engine.build_planar.BuiltModel3D`), which the engine's recorder does not run
    yet; ``analysis/warp_3d_check.py`` steps such models to compare MJWarp's contact
    with MuJoCo's.

    Raises:
        ValueError: the model is not one the Warp engine runs (a 3D model with contact
            or constraints, or a law kind without a Warp kernel).
    """
    src = built.model
    if not constraints:
        if not isinstance(built, BuiltModel):
            raise ValueError(f"{type(built).__name__}: the Warp engine runs 1-D built "
                             "models (mjcrash.engine.BuiltModel) only")
        why = has_constraints(src)
        if why:
            raise ValueError(f"{built.scenario.kind}: the Warp engine runs models without "
                             f"constraints; this one has {why}")
    if src.na:
        raise ValueError(f"{built.scenario.kind}: the built model already has actuator "
                         f"activations (na = {src.na}); the Warp engine cannot map them")
    spec = built.spec.copy()
    actuators: list[int] = []
    params: list[np.ndarray] = []
    for u, act in enumerate(spec.actuators):
        if not act.plugin.plugin_name:
            continue
        if act.plugin.plugin_name not in (laws.PLUGIN_NAME, laws.FIELD_PLUGIN_NAME):
            raise ValueError(f"actuator {act.name!r}: plugin {act.plugin.plugin_name!r} has "
                             "no Warp kernel")
        nid = mujoco.mj_name2id(src, mujoco.mjtObj.mjOBJ_NUMERIC, laws.NUMERIC_PREFIX + act.name)
        if nid < 0:
            raise ValueError(f"actuator {act.name!r}: no numeric "
                             f"{laws.NUMERIC_PREFIX + act.name!r} holds its law")
        adr, size = src.numeric_adr[nid], src.numeric_size[nid]
        p = np.array(src.numeric_data[adr:adr + size], dtype=float)
        if int(p[0]) not in KINDS:
            raise ValueError(f"actuator {act.name!r}: law kind {p[0]:g} has no Warp kernel "
                             f"(kernels exist for kinds {KINDS})")
        act.plugin.plugin_name = ""
        act.plugin.name = ""
        act.plugin.active = False
        act.gaintype = mujoco.mjtGain.mjGAIN_USER
        act.biastype = mujoco.mjtBias.mjBIAS_USER
        if int(p[0]) == laws.PULSE:
            act.dyntype = mujoco.mjtDyn.mjDYN_NONE
            act.actdim = 0
        else:
            act.dyntype = mujoco.mjtDyn.mjDYN_USER
            act.actdim = ACTDIM
        actuators.append(u)
        params.append(p)
    for plugin in list(spec.plugins):
        spec.delete(plugin)
    model = spec.compile()
    assert model.nplugin == 0 and model.nu == src.nu and model.opt.timestep == src.opt.timestep

    state_index = np.full(src.npluginstate, -1, dtype=int)
    for u in actuators:
        instance = src.actuator_plugin[u]
        sadr = int(src.plugin_stateadr[instance])
        aadr = int(model.actuator_actadr[u])
        if aadr >= 0:
            state_index[sadr:sadr + laws.NSTATE] = np.arange(aadr, aadr + laws.NSTATE)
    return UserModel(built=built, model=model, actuators=np.array(actuators, dtype=int),
                     params=tuple(params), state_index=state_index)
