"""The crush-actuator laws of :mod:`mjcrash.laws` as Warp kernels, over all worlds.

Same arithmetic and branches as the numpy reference and the C plugin
(``mjcrash/plugin/elements.c``), in float32 as MJWarp runs. Two kernels, launched by
MJWarp's actuator callbacks (:class:`mujoco_warp.Model` ``callback``) in every step's
``fwd_actuation``:

* :func:`law_dynamics` (``act_dyn``): the law's state lives in the actuator's
  ``act``. MJWarp leaves the ``act`` of a USER actuator as it is (it does not
  integrate ``act_dot`` for dyntype USER), so the law writes its own state: the
  advance over the last step, from the deflection x0 the previous step started at to
  the deflection x1 of this one, as the plugin's advance does after its step.
* :func:`law_forces` (``act_bias``): the element force from (x, v, state, t).

Actuator ``act`` layout (:data:`ACTDIM` numbers per law actuator):
``[s0, s1, x_prev, t_prev]``: the law's two states, the deflection (m) and the time
(s) they were last advanced to. A call at the time already advanced to (the first
step, or forward run twice at one state) leaves the state as it is, so the state
step k starts with is exactly the plugin's.

Parameters: ``params[row, offset[j]:]`` holds law j packed by :func:`mjcrash.laws.pack`
(or :func:`~mjcrash.laws.pack_pulse`), one row per world (``row = world % rows``).
"""

from __future__ import annotations

import warp as wp

from ... import laws
from .convert import ACTDIM

CRUSH = wp.constant(laws.CRUSH)
HELD_CRUSH = wp.constant(laws.HELD_CRUSH)
KELVIN_CONTACT = wp.constant(laws.KELVIN_CONTACT)
MAXWELL = wp.constant(laws.MAXWELL)
STANDARD_SOLID = wp.constant(laws.STANDARD_SOLID)
BELT = wp.constant(laws.BELT)
PULSE = wp.constant(laws.PULSE)
SERIES_SOLID = wp.constant(laws.SERIES_SOLID)
PULSE_TESW = wp.constant(laws.PULSE_TESW)
PULSE_HALFSINE = wp.constant(laws.PULSE_HALFSINE)
PULSE_SINE = wp.constant(laws.PULSE_SINE)
PULSE_TABLE = wp.constant(laws.PULSE_TABLE)
PI = wp.constant(3.141592653589793)


@wp.func
def crush_load(p: wp.array2d[float], r: int, o: int, x: float) -> float:
    """Loading curve F(x) (N), x >= 0 beyond the gap; beyond the table its last slope,
    whatever its sign, down to zero force (the rule of ``laws.crush_load``)."""
    n = int(p[r, o + 5])
    d0 = o + 6
    f0 = o + 6 + n
    if x >= p[r, d0 + n - 1]:
        slope = (p[r, f0 + n - 1] - p[r, f0 + n - 2]) / (p[r, d0 + n - 1] - p[r, d0 + n - 2])
        return wp.max(p[r, f0 + n - 1] + slope * (x - p[r, d0 + n - 1]), 0.0)
    # the last i with d[i] <= x (numpy.searchsorted(d, x, side="right") - 1)
    lo = int(0)  # noqa: UP018 (Warp: int() declares a dynamic loop variable)
    hi = int(n)
    while lo < hi:
        mid = lo + (hi - lo) // 2
        if x < p[r, d0 + mid]:
            hi = mid
        else:
            lo = mid + 1
    i = wp.clamp(lo - 1, 0, n - 2)
    w = (x - p[r, d0 + i]) / (p[r, d0 + i + 1] - p[r, d0 + i])
    return p[r, f0 + i] + w * (p[r, f0 + i + 1] - p[r, f0 + i])


@wp.func
def crush_unload(p: wp.array2d[float], r: int, o: int, x: float, dm: float) -> float:
    """Unloading / reloading path below the maximum crush dm."""
    ku = p[r, o + 1]
    expo = p[r, o + 2]
    fm = crush_load(p, r, o, dm)
    if fm <= 0.0:
        return 0.0
    dp = dm - fm / ku
    if x <= dp:
        return 0.0
    q = (x - dp) / (dm - dp)
    if expo == 1.0:
        return fm * q
    return fm * wp.pow(q, expo)


@wp.func
def crush_set(p: wp.array2d[float], r: int, o: int, dm: float) -> float:
    """Permanent set d_p (m, beyond the gap) after a maximum crush dm (``laws._crush_set``)."""
    fm = crush_load(p, r, o, dm)
    if fm <= 0.0:
        return dm
    return dm - fm / p[r, o + 1]


@wp.func
def held_stop(p: wp.array2d[float], r: int, o: int, x: float, v: float) -> float:
    """The rest stop of a held crush law (``laws.held_stop``): k_u x + c_s v for x < 0."""
    if x >= 0.0:
        return 0.0
    n = int(p[r, o + 5])
    return p[r, o + 1] * x + p[r, o + 7 + 2 * n] * v


@wp.func
def table_accel(p: wp.array2d[float], r: int, o: int, t: float) -> float:
    """numpy.interp(t, tt, aa) of a table pulse (tt[0] <= t <= tt[n-1])."""
    n = int(p[r, o + 6])
    t0 = o + 7
    a0 = o + 7 + n
    if t == p[r, t0 + n - 1]:
        return p[r, a0 + n - 1]
    lo = int(0)  # noqa: UP018 (Warp: int() declares a dynamic loop variable)
    hi = int(n)
    while lo < hi:
        mid = lo + (hi - lo) // 2
        if t < p[r, t0 + mid]:
            hi = mid
        else:
            lo = mid + 1
    j = wp.clamp(lo - 1, 0, n - 2)
    if p[r, t0 + j] == t:
        return p[r, a0 + j]
    slope = (p[r, a0 + j + 1] - p[r, a0 + j]) / (p[r, t0 + j + 1] - p[r, t0 + j])
    return slope * (t - p[r, t0 + j]) + p[r, a0 + j]


@wp.func
def pulse_accel(p: wp.array2d[float], r: int, o: int, t: float) -> float:
    """Sled deceleration a(t) (m/s^2) of a packed pulse."""
    shape = int(p[r, o + 2])
    p1 = p[r, o + 3]
    p2 = p[r, o + 4]
    p3 = p[r, o + 5]
    if t < 0.0:
        return 0.0
    if shape == PULSE_TESW:
        if t <= p3:
            return p1 + p2 * t
        return 0.0
    if shape == PULSE_HALFSINE:
        if t <= p2:
            return p1 * wp.sin(PI * t / p2)
        return 0.0
    if shape == PULSE_SINE:
        if t <= p3:
            return p1 * wp.sin(2.0 * PI * p2 * t)
        return 0.0
    if shape == PULSE_TABLE:
        n = int(p[r, o + 6])
        if t < p[r, o + 7] or t > p[r, o + 7 + n - 1]:
            return 0.0
        return table_accel(p, r, o, t)
    return 0.0


@wp.func
def solid_kgh(k1: float, k2: float, form: float) -> wp.vec3:
    """(K, G, H) of a standard solid: F = K y - G s and c ds/dt = G y - H s."""
    if form == 1.0:
        return wp.vec3(k1 + k2, k2, k2)
    return wp.vec3(k2, k2, k1 + k2)


@wp.func
def law_force(p: wp.array2d[float], r: int, o: int, x: float, v: float, s0: float,
              s1: float) -> float:
    """Element force F (N, >= 0 resists engagement) at deflection x, rate v."""
    kind = int(p[r, o])
    if kind == CRUSH:
        xe = x - p[r, o + 3]
        if xe < 0.0:
            return 0.0
        if xe >= s0:
            f = crush_load(p, r, o, xe)
            if v > 0.0:
                f += p[r, o + 4] * v
            return f
        return crush_unload(p, r, o, xe, s0)
    if kind == HELD_CRUSH:
        xe = x - p[r, o + 3]
        dp = crush_set(p, r, o, s0)
        if xe < dp:
            pull = p[r, o + 6 + 2 * int(p[r, o + 5])] * crush_load(p, r, o, s0)
            return wp.max(p[r, o + 1] * (xe - dp), -pull) + held_stop(p, r, o, x, v)
        if xe >= s0:
            f = crush_load(p, r, o, xe)
            if v > 0.0:
                f += p[r, o + 4] * v
            return f + held_stop(p, r, o, x, v)
        return crush_unload(p, r, o, xe, s0) + held_stop(p, r, o, x, v)
    if kind == KELVIN_CONTACT:
        if x < 0.0:  # in contact from x = 0: a closing impact starts at F = c v
            return 0.0
        return wp.max(0.0, p[r, o + 1] * x + p[r, o + 2] * v)
    if kind == MAXWELL:
        e = x - s0
        if p[r, o + 3] != 0.0 and e < 0.0:
            return 0.0
        return p[r, o + 1] * e
    if kind == STANDARD_SOLID:
        k1 = p[r, o + 1]
        k2 = p[r, o + 2]
        contact = p[r, o + 5] != 0.0
        if p[r, o + 4] == 1.0:
            f1 = k1 * x
            f2 = k2 * (x - s0)
            if contact:
                f1 = wp.max(f1, 0.0)
                f2 = wp.max(f2, 0.0)
            return f1 + f2
        e = x - s0
        if contact and e < 0.0:
            return 0.0
        return k2 * e
    if kind == BELT:
        e = x - p[r, o + 2] - s0
        if e <= 0.0:
            return 0.0
        return wp.min(p[r, o + 1] * e, p[r, o + 3])
    if kind == SERIES_SOLID:
        qf = solid_kgh(p[r, o + 1], p[r, o + 2], p[r, o + 4])
        qr = solid_kgh(p[r, o + 5], p[r, o + 6], p[r, o + 8])
        y = (qr[0] * x + qf[1] * s0 - qr[1] * s1) / (qf[0] + qr[0])
        return qf[0] * y - qf[1] * s0
    return 0.0


@wp.func
def relax(s0: float, x0: float, x1: float, h: float, tau: float, beta: float) -> float:
    """Exact s(h) of tau ds/dt = beta x(t) - s with x linear from x0 to x1."""
    rate = (x1 - x0) / h
    decay = wp.exp(-h / tau)
    return beta * x1 - beta * rate * tau + (s0 - beta * x0 + beta * rate * tau) * decay


@wp.func
def law_advance(p: wp.array2d[float], r: int, o: int, x0: float, x1: float, h: float,
                s0: float, s1: float) -> wp.vec2:
    """The states after a step of h (s) in which x went linearly from x0 to x1 (m)."""
    kind = int(p[r, o])
    if kind == CRUSH or kind == HELD_CRUSH:
        return wp.vec2(wp.max(s0, x1 - p[r, o + 3]), s1)
    if kind == MAXWELL:
        k = p[r, o + 1]
        c = p[r, o + 2]
        if not (p[r, o + 3] != 0.0 and x0 - s0 < 0.0):
            return wp.vec2(relax(s0, x0, x1, h, c / k, 1.0), s1)
        return wp.vec2(s0, s1)
    if kind == STANDARD_SOLID:
        k1 = p[r, o + 1]
        k2 = p[r, o + 2]
        c = p[r, o + 3]
        engaged = not (p[r, o + 5] != 0.0 and x0 - s0 < 0.0)
        if p[r, o + 4] == 1.0:
            if engaged:
                return wp.vec2(relax(s0, x0, x1, h, c / k2, 1.0), s1)
            return wp.vec2(s0, s1)
        if engaged:
            return wp.vec2(relax(s0, x0, x1, h, c / (k1 + k2), k2 / (k1 + k2)), s1)
        return wp.vec2(s0 * wp.exp(-h * k1 / c), s1)  # Kelvin unit relaxes freely
    if kind == BELT:
        k = p[r, o + 1]
        slack = p[r, o + 2]
        limit = p[r, o + 3]
        if k * (x1 - slack - s0) > limit:
            return wp.vec2(x1 - slack - limit / k, s1)
        return wp.vec2(s0, s1)
    if kind == SERIES_SOLID:
        # ds/dt = A s + b x with the junction eliminated; trapezoidal rule, x linear
        qf = solid_kgh(p[r, o + 1], p[r, o + 2], p[r, o + 4])
        qr = solid_kgh(p[r, o + 5], p[r, o + 6], p[r, o + 8])
        cf = p[r, o + 3]
        cr = p[r, o + 7]
        ks = qf[0] + qr[0]
        a00 = (qf[1] * qf[1] / ks - qf[2]) / cf
        a01 = -qf[1] * qr[1] / (ks * cf)
        a10 = -qf[1] * qr[1] / (ks * cr)
        a11 = (qr[1] * qr[1] / ks - qr[2]) / cr
        b0 = qf[1] * qr[0] / (ks * cf)
        b1 = qr[1] * qf[0] / (ks * cr)
        hq = 0.5 * h
        xm = 0.5 * (x0 + x1)
        r0 = s0 + hq * (a00 * s0 + a01 * s1) + h * b0 * xm
        r1 = s1 + hq * (a10 * s0 + a11 * s1) + h * b1 * xm
        m00 = 1.0 - hq * a00
        m01 = -hq * a01
        m10 = -hq * a10
        m11 = 1.0 - hq * a11
        det = m00 * m11 - m01 * m10
        return wp.vec2((m11 * r0 - m01 * r1) / det, (m00 * r1 - m10 * r0) / det)
    return wp.vec2(s0, s1)  # kelvin_contact: stateless


@wp.kernel
def law_dynamics(
    law_actuator: wp.array[int],
    law_offset: wp.array[int],
    actuator_actadr: wp.array[int],
    params: wp.array2d[float],
    opt_timestep: wp.array[float],
    time_in: wp.array[float],
    actuator_length_in: wp.array2d[float],
    act_out: wp.array2d[float],
    act_dot_out: wp.array2d[float],
):
    """Advance law j of world w to the current deflection (see the module doc)."""
    w, j = wp.tid()
    u = law_actuator[j]
    adr = actuator_actadr[u]
    if adr < 0:
        return  # a pulse: no state
    r = w % params.shape[0]
    o = law_offset[j]
    for i in range(wp.static(ACTDIM)):
        act_dot_out[w, adr + i] = 0.0
    t = time_in[w]
    x1 = actuator_length_in[w, u]
    if act_out[w, adr + 3] != t:
        h = opt_timestep[w % opt_timestep.shape[0]]
        s = law_advance(params, r, o, act_out[w, adr + 2], x1, h, act_out[w, adr],
                        act_out[w, adr + 1])
        act_out[w, adr] = s[0]
        act_out[w, adr + 1] = s[1]
        act_out[w, adr + 3] = t
    act_out[w, adr + 2] = x1


@wp.kernel
def law_forces(
    law_actuator: wp.array[int],
    law_offset: wp.array[int],
    actuator_actadr: wp.array[int],
    params: wp.array2d[float],
    time_in: wp.array[float],
    actuator_length_in: wp.array2d[float],
    actuator_velocity_in: wp.array2d[float],
    act_in: wp.array2d[float],
    actuator_force_out: wp.array2d[float],
):
    """Actuator force of law j in world w: -F for elements, +m a(t) for a pulse."""
    w, j = wp.tid()
    u = law_actuator[j]
    r = w % params.shape[0]
    o = law_offset[j]
    if int(params[r, o]) == PULSE:
        actuator_force_out[w, u] = params[r, o + 1] * pulse_accel(params, r, o, time_in[w])
        return
    adr = actuator_actadr[u]
    f = law_force(params, r, o, actuator_length_in[w, u], actuator_velocity_in[w, u],
                  act_in[w, adr], act_in[w, adr + 1])
    actuator_force_out[w, u] = -f


# -- recording -------------------------------------------------------------------------


@wp.kernel
def record_initial(
    qpos_in: wp.array2d[float],
    qvel_in: wp.array2d[float],
    time_in: wp.array[float],
    qpos_out: wp.array3d[float],
    qvel_out: wp.array3d[float],
    time_out: wp.array2d[float],
):
    """Record the state step 0 starts with (qpos, qvel and time of state 0)."""
    w = wp.tid()
    for i in range(qpos_in.shape[1]):
        qpos_out[w, 0, i] = qpos_in[w, i]
    for i in range(qvel_in.shape[1]):
        qvel_out[w, 0, i] = qvel_in[w, i]
    time_out[w, 0] = time_in[w]


@wp.kernel
def record_step(
    counter: wp.array[int],
    nstep: int,
    qpos_in: wp.array2d[float],
    qvel_in: wp.array2d[float],
    qacc_in: wp.array2d[float],
    ten_length_in: wp.array2d[float],
    actuator_force_in: wp.array2d[float],
    act_in: wp.array2d[float],
    time_in: wp.array[float],
    qpos_out: wp.array3d[float],
    qvel_out: wp.array3d[float],
    qacc_out: wp.array3d[float],
    ten_length_out: wp.array3d[float],
    actuator_force_out: wp.array3d[float],
    act_out: wp.array3d[float],
    time_out: wp.array2d[float],
):
    """After step k (counter[0]): what step k evaluated at its start (qacc, tendon
    lengths, actuator forces, the law states it started with) at k, the state it
    reached (qpos, qvel, time) at k + 1. Steps beyond nstep are not recorded."""
    w = wp.tid()
    k = counter[0]
    if k > nstep:
        return
    if k < nstep:
        for i in range(qpos_in.shape[1]):
            qpos_out[w, k + 1, i] = qpos_in[w, i]
    for i in range(qvel_in.shape[1]):
        qvel_out[w, k + 1, i] = qvel_in[w, i]
        qacc_out[w, k, i] = qacc_in[w, i]
    for i in range(ten_length_in.shape[1]):
        ten_length_out[w, k, i] = ten_length_in[w, i]
    for i in range(actuator_force_in.shape[1]):
        actuator_force_out[w, k, i] = actuator_force_in[w, i]
    for i in range(act_in.shape[1]):
        act_out[w, k, i] = act_in[w, i]
    time_out[w, k + 1] = time_in[w]


@wp.kernel
def count(counter: wp.array[int]):
    """Advance the step counter of the recording."""
    counter[0] = counter[0] + 1
