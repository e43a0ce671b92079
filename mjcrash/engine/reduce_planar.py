"""Reduce the recorded steps of a 3D run to a Result.

As in 1-D (:mod:`mjcrash.engine.reduce_lumped`), from one ``mujoco.batch`` rollout
recording every step: positions at the sample times, velocities centred on them,
accelerations and forces as MuJoCo evaluated them at the start of the step.

**Axes.** Every vehicle-axis channel is in SAE J211 vehicle axes: x forward, y to the
right, z down, so a yaw angle or rate is positive when the nose turns right (clockwise
seen from above) and a moment about z likewise. World positions (``px``, ``py``,
``heading``) are in the scene's frame (x, y to the left, counter-clockwise), the frame
of the inputs and of :func:`mjcrash.model.layout.layout`, for drawing.

Channels (SI, rad) added to the 1-D ones:

* ``<veh>/body/x``, ``/y``: displacement of the vehicle's centre of mass (the body
  frame origin) in its initial J211 frame (m); ``/px``, ``/py``, ``/heading``: its
  scene pose; ``/yaw`` (change since t = 0), ``/yaw_rate``, ``/yaw_acc``; ``/v_x``,
  ``/v_y`` (m/s) and ``/a_x``, ``/a_y`` (m/s^2) in the vehicle's J211 axes;
  ``/delta_v_x``, ``/delta_v_y``: the integrals of a_x, a_y from t = 0 (m/s, what an
  accelerometer at the centre of mass integrates to: negative x while a vehicle is
  slowed by a frontal impact, positive y while it is pushed to its right).
* The 1-D channels of every mass: ``<veh>/<mass>/x`` (the body: ``body/x``; a rider:
  ``body/x`` plus its slide), ``/v`` and ``/a`` (forward components of the point's
  velocity and acceleration in the vehicle frame).
* Outline cells (:mod:`mjcrash.model.outline`; rows ``front``, ``left``, ``right``, ``rear``,
  cells numbered as :attr:`mjcrash.model.planar.Vehicle3D.cells`): ``<veh>/<row><j>/crush``
  (m, the cell's inward displacement relative to the body: the dent the outline shows,
  >= 0), ``/crush_rate`` (m/s) and ``/set`` (m, the permanent set of the cell's law to
  the body: the residual crush it holds once unloaded); their laws ``<veh>/<row><j>/<law>/deflection|force|
  absorbed|elastic`` (front cells: the shares of the front elements; other rows:
  ``structure``, the CRASH3 law); per row ``<veh>/<row>/intrusion`` (m, the deepest
  cell's crush) and ``/intrusion_velocity`` (m/s, that cell's crush rate: for a side,
  the struck side's intrusion), ``<veh>/<row>/structure/force|absorbed|elastic`` (side
  and rear rows, summed) and the sums of the front elements' copies
  ``<veh>/<element>/force|absorbed|elastic`` (deflection: share-weighted mean), so the
  1-D metrics apply; beams ``<veh>/beam<j>/...`` (between front cells j, j+1), and
  ``beam_rear<j>``, ``beam_left<j>``, ``beam_right<j>`` along those rows.
* Front wheel lumps (:mod:`mjcrash.model.wheel`; ``wheel0`` left, ``wheel1`` right, only
  with an enabled wheel): ``<veh>/wheel<j>/travel`` (m, its rearward displacement
  relative to the body, >= 0), ``/travel_rate`` (m/s) and ``/set`` (m, its law's
  permanent set: how far it stays driven back); its law
  ``<veh>/wheel<j>/stop/deflection|force|absorbed|elastic``, in the ledger like every law.
* ``<veh>/contact/f_x``, ``/f_y`` (N), ``/m_z`` (N m about the centre of mass) and
  ``/force`` (N, magnitude): the contact on the vehicle, J211 axes; likewise
  ``<veh>/tyres/f_x|f_y|m_z``.
* Deformable barrier: ``barrier/face<j>/deflection|force|absorbed|elastic`` (its
  crush) and the sums ``barrier/face/force|absorbed|elastic``.
* ``momentum/p_x``, ``/p_y`` (kg m/s) and ``momentum/l_z`` (kg m^2/s, about the
  scene origin) of everything that moves, in the scene frame.

Energy ledger: ``energy/kinetic`` (centred velocities, every body), ``/elastic`` and
``/absorbed`` (elements, beams, barrier face), ``/contact`` (energy taken by the
contact constraints and the cells' rigid stops: minus the trapezoid quadrature of
qfrc_constraint . v; a cell's elastic rest stop is part of its law, in ``/elastic`` and
``/absorbed``), ``/tyres`` (energy taken by tyre friction, likewise),
``/external`` = -(contact + tyres) (the work of the forces from outside the
structures) and ``/balance`` = initial kinetic + external - (kinetic + elastic +
absorbed); ``/lag`` the work of the dampers' half-step velocity lag (every 3D damper
acts at the start of the step: :func:`mjcrash.engine.ledger.damper_lag`). A largest
|balance| + |lag| beyond ``energy_tolerance`` of the initial kinetic energy fails the
run with the terms at the worst instant.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .. import laws
from ..model.outline import ROWS
from ..result import Result
from .build_planar import BuiltModel3D, VehicleSlot
from .crush_ledger import crush_ledger, is_crush
from .ledger import (
    ENERGY_TOLERANCE,
    check_energy,
    check_stable,
    damper_lag,
    element_terms,
    trapezoid_cumulative,
)
from .record import Steps

__all__ = ["reduce3d", "vehicle_kinematics", "vehicle_totals", "Kinematics"]

#: an element's ledger channels, in the order they are kept
TERMS = ("deflection", "force", "absorbed", "elastic")


@dataclass(frozen=True)
class Kinematics:
    """Scene-frame kinematics of one vehicle's bodies over the recorded states.

    pos, vel: [n, parts, 2] centres of mass (m, m/s); omega [n] (rad/s,
    counter-clockwise); mass, izz: [parts] (kg, kg m^2); heading [n] (rad)."""

    pos: np.ndarray
    vel: np.ndarray
    omega: np.ndarray
    heading: np.ndarray
    mass: np.ndarray
    izz: np.ndarray

    @property
    def kinetic(self) -> np.ndarray:
        return 0.5 * np.einsum("p,npk->n", self.mass, self.vel ** 2) + \
            0.5 * self.izz.sum() * self.omega ** 2

    @property
    def momentum(self) -> np.ndarray:
        """[n, 2] linear momentum (kg m/s)."""
        return np.einsum("p,npk->nk", self.mass, self.vel)

    @property
    def angular_momentum(self) -> np.ndarray:
        """[n] about the scene origin (kg m^2/s, counter-clockwise)."""
        cross = self.pos[..., 0] * self.vel[..., 1] - self.pos[..., 1] * self.vel[..., 0]
        return cross @ self.mass + self.izz.sum() * self.omega


def vehicle_kinematics(vs: VehicleSlot, qpos: np.ndarray, qvel: np.ndarray) -> Kinematics:
    """Kinematics of a vehicle's bodies (root, riders, cells, wheels) from joint
    positions and velocities [n, nv] (planar rigid-body kinematics, the model's tree)."""
    ws = vs.wheels
    anchors = [vs.body_com] + [(r.station, 0.0) for r in vs.riders] + \
        [c.anchor for c in vs.cells] + [w.anchor for w in ws]
    axes = [(0.0, 0.0)] + [(1.0, 0.0)] * len(vs.riders) + [c.axis for c in vs.cells] + \
        [w.axis for w in ws]
    carried = [(0.0, 0.0)] * (1 + len(vs.riders)) + [c.carrier_axis for c in vs.cells] + \
        [(0.0, 0.0)] * len(ws)
    dofs = [-1] + [r.dof for r in vs.riders] + [c.dof for c in vs.cells] + [w.dof for w in ws]
    carriers = [-1] * (1 + len(vs.riders)) + [c.carrier_dof for c in vs.cells] + [-1] * len(ws)
    mass = np.array([vs.body_mass] + [r.mass for r in vs.riders] + [c.mass for c in vs.cells] +
                    [w.mass for w in ws])
    izz = np.array([vs.body_izz] + [r.izz for r in vs.riders] + [c.izz for c in vs.cells] +
                   [w.izz for w in ws])
    n = len(qpos)

    def coords(which: list[int]) -> tuple[np.ndarray, np.ndarray]:
        s = np.zeros((n, len(which)))
        sd = np.zeros((n, len(which)))
        for j, d in enumerate(which):
            if d >= 0:
                s[:, j] = qpos[:, d]
                sd[:, j] = qvel[:, d]
        return s, sd

    s, sd = coords(dofs)
    t, td = coords(carriers)
    ax, cax = np.array(axes), np.array(carried)
    r = np.array(anchors)[None, :, :] + s[..., None] * ax[None, :, :] + \
        t[..., None] * cax[None, :, :]
    rd = sd[..., None] * ax[None, :, :] + td[..., None] * cax[None, :, :]
    psi = vs.heading0 + qpos[:, vs.dof_yaw]
    c, sn = np.cos(psi)[:, None], np.sin(psi)[:, None]
    rx = c * r[..., 0] - sn * r[..., 1]
    ry = sn * r[..., 0] + c * r[..., 1]
    rdx = c * rd[..., 0] - sn * rd[..., 1]
    rdy = sn * rd[..., 0] + c * rd[..., 1]
    origin = np.stack([vs.x0 + qpos[:, vs.dof_x], vs.y0 + qpos[:, vs.dof_y]], axis=-1)
    w = qvel[:, vs.dof_yaw][:, None]
    pos = origin[:, None, :] + np.stack([rx, ry], axis=-1)
    vx = qvel[:, vs.dof_x][:, None] - w * ry + rdx
    vy = qvel[:, vs.dof_y][:, None] + w * rx + rdy
    return Kinematics(pos=pos, vel=np.stack([vx, vy], axis=-1), omega=qvel[:, vs.dof_yaw],
                      heading=psi, mass=mass, izz=izz)


def vehicle_totals(vs: VehicleSlot, qpos: np.ndarray, qvel: np.ndarray
                   ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(kinetic energy [n] J, linear momentum [n, 2] kg m/s, angular momentum about the
    scene origin [n] kg m^2/s) of a vehicle's bodies: :class:`Kinematics`' totals, from
    sums over the parts taken in the body frame before any rotation (a part at
    r = anchor + s a + t c moving at u = s' a + t' c in the body frame, the root at x0,
    v0 turning at w)."""
    cells, ws = vs.cells, vs.wheels  # a wheel is a part on a slide with no carrier
    mass = np.array([vs.body_mass] + [r.mass for r in vs.riders] + [c.mass for c in cells] +
                    [w.mass for w in ws])
    izz = float(vs.body_izz + sum(r.izz for r in vs.riders) + sum(c.izz for c in cells) +
                sum(w.izz for w in ws))
    anchor = np.array([vs.body_com] + [(r.station, 0.0) for r in vs.riders] +
                      [c.anchor for c in cells] + [w.anchor for w in ws])
    a = np.array([(0.0, 0.0)] + [(1.0, 0.0)] * len(vs.riders) + [c.axis for c in cells] +
                 [w.axis for w in ws])
    c = np.array([(0.0, 0.0)] * (1 + len(vs.riders)) + [c.carrier_axis for c in cells] +
                 [(0.0, 0.0)] * len(ws))
    dofs = np.array([-1] + [r.dof for r in vs.riders] + [x.dof for x in cells] +
                    [w.dof for w in ws])
    carriers = np.array([-1] * (1 + len(vs.riders)) + [x.carrier_dof for x in cells] +
                        [-1] * len(ws))

    def coords(which: np.ndarray, q: np.ndarray) -> np.ndarray:
        out = np.zeros((len(q), len(which)))
        used = which >= 0
        out[:, used] = q[:, which[used]]
        return out

    s, sd = coords(dofs, qpos), coords(dofs, qvel)
    t, td = coords(carriers, qpos), coords(carriers, qvel)
    cross = lambda p, q: p[:, 0] * q[:, 1] - p[:, 1] * q[:, 0]  # noqa: E731
    total = mass.sum()
    sm, tm, sdm, tdm = s * mass, t * mass, sd * mass, td * mass
    big_s = mass @ anchor + sm @ a + tm @ c  # [n, 2] sum of m r (body frame)
    big_u = sdm @ a + tdm @ c  # sum of m u
    aa, cc, ac = (a * a).sum(1), (c * c).sum(1), (a * c).sum(1)
    la, lc = (anchor * a).sum(1), (anchor * c).sum(1)
    q2 = mass @ (anchor * anchor).sum(1) + (sm * s) @ aa + (tm * t) @ cc + \
        2.0 * (sm @ la + tm @ lc + (sm * t) @ ac)  # sum of m |r|^2
    k2 = (sdm * sd) @ aa + (tdm * td) @ cc + 2.0 * (sdm * td) @ ac  # sum of m |u|^2
    x_ = sdm @ cross(anchor, a) + tdm @ cross(anchor, c) + (sm * td - tm * sd) @ cross(a, c)
    psi = vs.heading0 + qpos[:, vs.dof_yaw]
    w = qvel[:, vs.dof_yaw]
    cs, sn = np.cos(psi), np.sin(psi)
    rot = lambda v: np.stack([cs * v[:, 0] - sn * v[:, 1], sn * v[:, 0] + cs * v[:, 1]], 1)  # noqa: E731
    rs, ru = rot(big_s), rot(big_u)
    v0 = np.stack([qvel[:, vs.dof_x], qvel[:, vs.dof_y]], axis=1)
    x0 = np.stack([vs.x0 + qpos[:, vs.dof_x], vs.y0 + qpos[:, vs.dof_y]], axis=1)
    zs = np.stack([-w * rs[:, 1], w * rs[:, 0]], axis=1)  # w z x (R S)
    momentum = total * v0 + zs + ru
    kinetic = 0.5 * total * (v0 * v0).sum(1) + 0.5 * w * w * q2 + 0.5 * k2 + \
        (v0 * zs).sum(1) + (v0 * ru).sum(1) + w * x_ + 0.5 * izz * w * w
    angular = total * cross(x0, v0) + cross(x0, zs + ru) + cross(rs, v0) + w * q2 + x_ + izz * w
    return kinetic, momentum, angular


def _to_vehicle(psi: np.ndarray, fx: np.ndarray, fy: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Scene-frame vectors into J211 vehicle axes (x forward, y right)."""
    c, s = np.cos(psi), np.sin(psi)
    return c * fx + s * fy, s * fx - c * fy


def reduce3d(built: BuiltModel3D, steps: Steps, *,
             energy_tolerance: float = ENERGY_TOLERANCE) -> Result:
    """Turn the recorded steps of a 3D run into a Result (raises SimulationError)."""
    sc = built.scenario
    h = built.timestep
    nstep = built.nsteps
    stride = built.output_stride
    check_stable(built, steps)
    qpos = steps.qpos
    vbar = 0.5 * (steps.qvel[:-1] + steps.qvel[1:])
    sample = np.arange(0, nstep + 1, stride)
    time = sample * h
    ch: dict[str, np.ndarray] = {}

    kinetic = np.zeros(nstep + 1)
    momentum = np.zeros((nstep + 1, 2))
    angular = np.zeros(nstep + 1)
    tyre_work = np.zeros(nstep + 1)
    for vs in built.vehicles:
        ke, p, lz = vehicle_totals(vs, qpos, vbar)
        kinetic += ke
        momentum += p
        angular += lz
        tyre_work += _vehicle_channels(ch, vs, steps, vbar, h, sample)
    for f in built.faces:
        m, v = f.mass, vbar[:, f.dof]
        kinetic += 0.5 * m * v ** 2
        momentum[:, 0] += m * v
        angular += -m * f.y * v

    # elements: the crush laws together (rows), the others one by one
    elastic_total = np.zeros(nstep + 1)
    absorbed_total = np.zeros(nstep + 1)
    crush = [s for s in built.elements if is_crush(s)]
    ledger = crush_ledger(crush, steps, vbar, h)
    row = {id(s): int(i) for s, i in zip(crush, ledger.index, strict=True)}
    every = len(sample) == nstep + 1  # every step is a sample: no copies needed
    at = (lambda a: a) if every else (lambda a: a[..., sample])  # noqa: E731
    sampled = [at(a) for a in (ledger.deflection, ledger.force, ledger.absorbed,
                               ledger.elastic)]
    held_set = {row[id(s)]: at(ledger.permanent_set[row[id(s)]]) for s in crush
                if int(s.params[0]) == laws.HELD_CRUSH}
    lag_total = ledger.lag.sum(axis=0)  # every 3D damper is explicit
    sums: dict[str, list[np.ndarray]] = {}
    for slot in built.elements:
        j = row.get(id(slot))
        if j is None:
            terms = element_terms(slot, steps, vbar, h)
            lag_total += damper_lag(slot, steps, vbar, h)
            elastic, absorbed = terms.elastic, terms.absorbed
            out = [terms.deflection[sample], terms.force[sample], absorbed[sample],
                   elastic[sample]]
        else:
            elastic, absorbed = ledger.elastic[j], ledger.absorbed[j]
            out = [a[j] for a in sampled]
        elastic_total += elastic
        absorbed_total += absorbed
        base = slot.channel
        for k, values in zip(TERMS, out, strict=True):
            ch[f"{base}/{k}"] = values
        if j in held_set:  # the cell's permanent set (its law's), the dent it holds
            cell = base.rsplit("/", 1)[0]
            ch[f"{cell}/set"] = np.maximum(ch.get(f"{cell}/set", held_set[j]), held_set[j])
        if slot.source:
            key = f"{slot.vehicle}/{slot.source}"
            agg = sums.get(key)
            if agg is None:
                agg = sums[key] = [np.zeros(len(sample)) for _ in TERMS]
            agg[0] += slot.share * out[0]
            for a, values in zip(agg[1:], out[1:], strict=True):
                a += values
    for key, agg in sums.items():
        for k, values in zip(TERMS, agg, strict=True):
            if k == "deflection" and key.endswith("/structure"):
                continue  # a sum of CRASH3 cells' deflections means nothing
            ch[f"{key}/{k}"] = values

    contact_work = trapezoid_cumulative(np.einsum("nk,nk->n", steps.qfrc_constraint, vbar), h)
    external = contact_work + tyre_work
    balance = kinetic[0] + external - (kinetic + elastic_total + absorbed_total)
    ch["momentum/p_x"] = momentum[sample, 0]
    ch["momentum/p_y"] = momentum[sample, 1]
    ch["momentum/l_z"] = angular[sample]
    ch["energy/kinetic"] = kinetic[sample]
    ch["energy/elastic"] = elastic_total[sample]
    ch["energy/absorbed"] = absorbed_total[sample]
    ch["energy/contact"] = -contact_work[sample]
    ch["energy/tyres"] = -tyre_work[sample]
    ch["energy/external"] = external[sample]
    ch["energy/balance"] = balance[sample]
    ch["energy/lag"] = lag_total[sample]
    error = check_energy(
        sc.kind, np.abs(balance) + np.abs(lag_total), float(kinetic[0]), h, built.omega_max,
        energy_tolerance, what="the initial kinetic energy",
        detail=lambda k: (f"balance {balance[k]:.6g} J, damper lag {lag_total[k]:.6g} J; "
                          f"kinetic {kinetic[k]:.6g}, elastic {elastic_total[k]:.6g}, "
                          f"absorbed {absorbed_total[k]:.6g}, contact {-contact_work[k]:.6g}, "
                          f"tyres {-tyre_work[k]:.6g} J"))
    return Result(scenario=sc, time=time, channels=ch, timestep=h, energy_error=error,
                  omega_max=built.omega_max)


def _vehicle_channels(ch: dict[str, np.ndarray], vs: VehicleSlot, steps: Steps,
                      vbar: np.ndarray, h: float, sample: np.ndarray) -> np.ndarray:
    """Write one vehicle's motion, cell, contact and tyre channels; return the tyres'
    work [N+1] (J)."""
    n = vs.name
    qpos, qacc = steps.qpos, steps.qacc
    psi = vs.heading0 + qpos[:, vs.dof_yaw]
    yaw = qpos[:, vs.dof_yaw]
    omega = vbar[:, vs.dof_yaw]
    alpha = qacc[:, vs.dof_yaw]
    dx, dy = qpos[:, vs.dof_x], qpos[:, vs.dof_y]
    x_init, y_init = _to_vehicle(np.full_like(dx, vs.heading0), dx, dy)
    v_x, v_y = _to_vehicle(psi, vbar[:, vs.dof_x], vbar[:, vs.dof_y])
    a_x, a_y = _to_vehicle(psi, qacc[:, vs.dof_x], qacc[:, vs.dof_y])
    dv_x = np.concatenate([[0.0], np.cumsum(h * a_x[:-1])])
    dv_y = np.concatenate([[0.0], np.cumsum(h * a_y[:-1])])
    body = {
        "x": x_init, "y": y_init, "px": vs.x0 + dx, "py": vs.y0 + dy, "heading": psi,
        "yaw": -yaw, "yaw_rate": -omega, "yaw_acc": -alpha, "v_x": v_x, "v_y": v_y,
        "a_x": a_x, "a_y": a_y, "delta_v_x": dv_x, "delta_v_y": dv_y,
    }
    for k, values in body.items():
        ch[f"{n}/body/{k}"] = values[sample]
    # 1-D channels of the masses (forward components in the vehicle frame)
    bname = vs.vehicle.body_mass
    ch[f"{n}/{bname}/x"] = x_init[sample]
    ch[f"{n}/{bname}/v"] = v_x[sample]
    ch[f"{n}/{bname}/a"] = a_x[sample]
    for r in vs.riders:
        s, sd, sdd = qpos[:, r.dof], vbar[:, r.dof], qacc[:, r.dof]
        ch[f"{n}/{r.name}/x"] = (x_init + s)[sample]
        ch[f"{n}/{r.name}/v"] = (v_x + sd)[sample]
        ch[f"{n}/{r.name}/a"] = (a_x - omega ** 2 * (r.station + s) + sdd)[sample]
    # outline cells
    every = len(sample) == len(qpos)
    k = np.arange(len(sample))
    for row in ROWS:
        cells = [c for c in vs.cells if c.cell.row == row]
        if not cells:
            continue
        dofs = [c.dof for c in cells]
        crush, rate = np.take(qpos, dofs, axis=1), np.take(vbar, dofs, axis=1)
        if not every:
            crush, rate = crush[sample], rate[sample]
        for j, c in enumerate(cells):
            ch[f"{n}/{c.cell.name}/crush"] = crush[:, j]
            ch[f"{n}/{c.cell.name}/crush_rate"] = rate[:, j]
        deepest = np.argmax(crush, axis=1)
        ch[f"{n}/{row}/intrusion"] = crush[k, deepest]
        ch[f"{n}/{row}/intrusion_velocity"] = rate[k, deepest]
    # front wheel lumps: their rearward travel relative to the body and its rate
    for w in vs.wheels:
        ch[f"{n}/{w.wheel.name}/travel"] = qpos[sample, w.dof]
        ch[f"{n}/{w.wheel.name}/travel_rate"] = vbar[sample, w.dof]
    # contact on the vehicle: the constraint forces on its planar dofs
    fc = steps.qfrc_constraint
    cfx, cfy = _to_vehicle(psi, fc[:, vs.dof_x], fc[:, vs.dof_y])
    ch[f"{n}/contact/f_x"] = cfx[sample]
    ch[f"{n}/contact/f_y"] = cfy[sample]
    ch[f"{n}/contact/m_z"] = -fc[sample, vs.dof_yaw]
    ch[f"{n}/contact/force"] = np.hypot(cfx, cfy)[sample]
    # tyres: forces along the vehicle axes at their sites, power at centred velocities
    tfx = np.zeros(len(psi))
    tfy = np.zeros(len(psi))
    tmz = np.zeros(len(psi))
    power = np.zeros(len(psi))
    vl_x, vl_y = np.cos(psi) * vbar[:, vs.dof_x] + np.sin(psi) * vbar[:, vs.dof_y], \
        -np.sin(psi) * vbar[:, vs.dof_x] + np.cos(psi) * vbar[:, vs.dof_y]
    for t in vs.tyres:
        f_long = steps.actuator_force[:, t.act_long] if t.act_long >= 0 else 0.0
        f_lat = steps.actuator_force[:, t.act_lat] if t.act_lat >= 0 else 0.0  # + left
        tfx = tfx + f_long
        tfy = tfy - f_lat
        tmz = tmz - (t.x * f_lat - t.y * f_long)
        power = power + f_long * (vl_x - omega * t.y) + f_lat * (vl_y + omega * t.x)
    ch[f"{n}/tyres/f_x"] = tfx[sample]
    ch[f"{n}/tyres/f_y"] = tfy[sample]
    ch[f"{n}/tyres/m_z"] = tmz[sample]
    return trapezoid_cumulative(power, h)
