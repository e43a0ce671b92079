"""The struck side's door in the occupant sled's MuJoCo model, and its ledger terms.

:func:`door_specs` adds the :class:`~mjcrash.model.occupant_door.Door` to the spec: a
body ``door`` (mass ``Door.mass``) on a slide ``door/slide`` along the door's normal
(toward the occupant; qpos: the door's inward travel relative to the cabin), whose face
starts at :func:`~mjcrash.model.occupant_door.door_plane`; a site
``door_sphere/<contact>`` on the occupant's segment for every contact and a refsite
``door_surface/<contact>`` on the door, joined by a ``contact`` law (actuator
``contact/door/<contact>``, role ``door``: the penetration of the sphere into the
moving face). Two ``pulse`` laws on the slide drive it (role ``door_drive``):
``door/drive``, the door's mass times the history's acceleration at the engine's steps
(:func:`drive_pulse`: the second difference of the history, linearly interpolated, at
the timestep, so that the semi-implicit Euler steps put the door on the history at
every step, to rounding and its reaction m F / M), and ``door/field``, minus the
door's share of the sled's inertial field (the ``pulse_field`` acts on every body; the
door is held by the structure, so the field must not push it), the same pulse table
with the mass ``-M (n . load direction)``: the two cancel to rounding.

Ledger (:func:`door_terms`): the door is outside the occupant's system. Its kinetic
energy is taken out of the model's, and the work its face does on the contacts,
integral of F_i times the door's rate (the trapezoid rule on the centred rate, as for
every law; each contact's length grows one for one with the door's travel), is
external work. The laws' own work (elastic and absorbed) is counted as for any contact.
"""

from __future__ import annotations

import mujoco
import numpy as np

from mjcrash import laws
from mjcrash.model.occupant_door import Door, door_plane
from mjcrash.model.occupant_sled import OccupantSled
from mjcrash.model.pulses import TablePulse

DOOR_BODY = "door"
DOOR_JOINT = "door/slide"
ZERO = (0.0, 0.0, 0.0)

__all__ = ["DOOR_BODY", "DOOR_DRIVE", "DOOR_JOINT", "door_specs", "door_terms", "drive_pulse"]
#: the actuator that drives the door along its history
DOOR_DRIVE = "door/drive"


def drive_pulse(door: Door, h: float, nsteps: int) -> TablePulse:
    """The door's acceleration (m/s^2) at the steps t_k = k h, k = 0..nsteps: the second
    difference (u_{k+1} - 2 u_k + u_{k-1}) / h^2 of the history u linearly interpolated
    (held at its last value after it; u_{-1} = u_0: the door starts at rest). MuJoCo's
    semi-implicit Euler step from rest then gives qvel_{k+1} = (u_{k+1} - u_k) / h and
    qpos_k = u_k."""
    t = h * np.arange(-1, nsteps + 2)
    u = np.interp(t, door.time, door.intrusion)
    u[0] = u[1]
    a = (u[2:] - 2.0 * u[1:-1] + u[:-2]) / (h * h)
    return TablePulse(time=tuple(float(v) for v in t[1:-1]), accel=tuple(float(v) for v in a))


def _quat_of(r: np.ndarray) -> list[float]:
    q = np.zeros(4)
    mujoco.mju_mat2Quat(q, np.ascontiguousarray(r).ravel())
    return [float(c) for c in q]


def door_specs(spec: mujoco.MjSpec, sc: OccupantSled,
               bodies: dict[str, mujoco.MjsBody], frame: np.ndarray) -> list[tuple]:
    """Add the door's body, slide and sites to ``spec``; return its law specs (role,
    key, params, stiffness, damping, actuator name, force direction), contacts first,
    then the two drive pulses. frame: [3, 3] the surface frame of the door's normal
    (columns t1, t2, n). ``sc.door`` must be set."""
    door = sc.door
    assert door is not None and sc.pulse is not None
    n = np.array(door.normal)
    y0 = door_plane(sc.occupant, door)
    h = np.array(sc.occupant.posture.h_point)
    body = spec.worldbody.add_body(name=DOOR_BODY, pos=[float(h[0]), y0, float(h[2]) + 0.2])
    body.explicitinertial = True
    body.mass = door.mass
    body.inertia = [door.mass * 0.1] * 3
    body.add_joint(name=DOOR_JOINT, type=mujoco.mjtJoint.mjJNT_SLIDE, axis=[float(c) for c in n])
    body.add_geom(name="door/panel", type=mujoco.mjtGeom.mjGEOM_BOX, size=[0.5, 0.01, 0.35],
                  pos=[float(c) for c in -0.01 * n], rgba=[0.55, 0.35, 0.35, 0.5])
    quat = _quat_of(frame)
    law = door.law
    params = laws.pack_contact(law.loading, law.unloading_stiffness, law.unloading_exponent,
                               0.0, law.damping)
    out: list[tuple] = []
    for c in door.contacts:
        bodies[c.segment].add_site(name=f"door_sphere/{c.name}", pos=list(c.pos),
                                   size=[c.radius, 0, 0], type=mujoco.mjtGeom.mjGEOM_SPHERE,
                                   rgba=[0.9, 0.4, 0.3, 0.3])
        body.add_site(name=f"door_surface/{c.name}", pos=[float(v) for v in c.radius * n],
                      quat=quat)
        out.append(("door", ("door", c.name), params, law.max_stiffness(), law.damping,
                    f"contact/door/{c.name}", tuple(float(v) for v in n)))
    drive = drive_pulse(door, 1e-3, 2)  # a placeholder: set at the timestep (build)
    share = float(n @ np.array(sc.load_direction))
    out.append(("door_drive", ("drive",), laws.pack_pulse(drive, door.mass), 0.0, 0.0,
                DOOR_DRIVE, ZERO))
    out.append(("door_drive", ("field",), laws.pack_pulse(sc.pulse, -door.mass * share),
                0.0, 0.0, "door/field", ZERO))
    return out


def _cumtrapz(power: np.ndarray, h: float) -> np.ndarray:
    out = np.zeros(len(power))
    out[1:] = np.cumsum(0.5 * h * (power[1:] + power[:-1]))
    return out


def door_terms(sc: OccupantSled, qpos: np.ndarray, vbar: np.ndarray, dof: int,
               forces: dict[str, np.ndarray], rate: np.ndarray, h: float, sample: np.ndarray
               ) -> tuple[dict[str, np.ndarray], np.ndarray, np.ndarray]:
    """The door's channels, its external work [N+1] (J) and kinetic energy [N+1] (J).

    qpos [N+1, nq], vbar [N+1, nv] (centred velocities); dof: the slide's address;
    forces: contact name -> F [N+1] (N, >= 0 pushing the occupant); rate [N+1]: the
    door's centred rate (m/s, as the reducer takes every law's); sample: the output
    steps. Channels: ``door/intrusion`` (m, the prescribed history at the samples),
    ``door/displacement`` (m, the door's travel as run), ``door/velocity`` (m/s),
    ``door/force`` (N, the sum of its contacts), ``energy/door`` (J, its work).
    """
    door = sc.door
    assert door is not None
    t = sample * h
    total = sum(forces.values()) if forces else np.zeros(len(qpos))
    external = _cumtrapz(total * rate, h)
    kinetic = 0.5 * door.mass * vbar[:, dof] ** 2
    ch = {
        "door/intrusion": np.interp(t, door.time, door.intrusion),
        "door/displacement": qpos[sample, dof],
        "door/velocity": vbar[sample, dof],
        "door/force": np.asarray(total)[sample],
        "energy/door": external[sample],
    }
    return ch, external, kinetic
