"""Reference (numpy) implementation of the crush-actuator laws and their packing.

The C engine plugin (``mjcrash/plugin/elements.c``, plugin name ``mjcrash.element``)
implements exactly these laws; the tests hold it to this module. Each plugin
actuator reads its parameters, on every call, from the model's custom numeric field
``mjcrash/<actuator name>`` laid out by :func:`pack` (so that per-case models in
``mujoco.batch`` and the written ``model.xml`` carry their own parameters).

Variables: ``x`` (m) is the element's engagement deflection (compression for
structural elements, elongation for belts), ``v`` (m/s) its rate. The actuator's
tendon length is ``x``; the plugin writes ``actuator_force = -F`` so that F >= 0
resists engagement. State: two numbers per element in ``plugin_state``:

=============== ======================================================================
kind            state[0]
=============== ======================================================================
crush           d_m, maximum engaged crush reached so far (m, beyond the gap)
held_crush      d_m, as crush (a crush law that holds its permanent set, below)
kelvin_contact  unused
maxwell         s, damper deflection (inner node) (m)
standard_solid  s, inner node: damper deflection of the Maxwell branch (hybrid1) or
                deflection of the Kelvin unit (hybrid2) (m)
belt            p, load-limiter payout (m)
pulse           unused
series_solid    s_front, inner node of the front solid (m); state[1]: s_rear
contact         d_m, as crush (a force-deflection contact of the occupant)
retractor       p, load-limiter payout (m); state[1]: r, pretensioner pull-in (m)
friction        unused (the normal force is its partner contact's, at the same state)
pulse_field     unused
=============== ======================================================================

``pulse_field`` is not a force on its actuator (gear 0: the actuator shows a(t)): as a
passive force it adds the uniform inertial field a(t) m_b along a direction to every
body's centre of mass, qfrc_passive += a(t) M J_com^T dir (the whole model's centre of
mass Jacobian and mass).

The occupant laws (contact, retractor, friction) may also sit on spatial tendons (belts through
sites) and on site transmissions with a reference site (a point against an interior
surface): there x1, the length after the step, is first order, x0 + h * (moment at the
step's start) . (new qvel), as the plugin computes it.

``force`` is a pure function of (x, v, state, t) and is what the plugin's compute
evaluates at the start of a step; ``advance`` updates the state after the step,
given x at the start (x0) and at the end (x1) of the step of length h, integrating
inner nodes exactly for x linear in time over the step.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from .model import (
    Belt,
    Crush,
    Element,
    HalfSinePulse,
    Kelvin,
    Maxwell,
    Pulse,
    SeriesSolid,
    SinePulse,
    StandardSolid,
    TablePulse,
    TeswPulse,
)

CRUSH, KELVIN_CONTACT, MAXWELL, STANDARD_SOLID, BELT, PULSE, SERIES_SOLID = 1, 2, 3, 4, 5, 6, 7
CONTACT, RETRACTOR, FRICTION, PULSE_FIELD = 10, 11, 12, 13  # 8, 9: no laws (9: unknown in tests)
#: a crush law that holds its permanent set: below d_p it pulls back elastically with
#: k_u, F = max(k_u (x - d_p), -hold F_m) < 0, instead of falling to zero, so a dent
#: stays a dent against small forces (inertia) but is pulled out by large ones; an
#: element whose class has ``holds_set = True`` (the 3D outline's cells) packs as it,
#: with its ``hold`` fraction and stop damping appended. Out past its undeformed place
#: (x < 0) it also pushes back in, F += k_u x + c_s v (:func:`held_stop`): the cell's
#: elastic rest stop, in place of a rigid joint limit
HELD_CRUSH = 14
PULSE_TESW, PULSE_HALFSINE, PULSE_SINE, PULSE_TABLE = 1, 2, 3, 4
NSTATE = 2
PLUGIN_NAME = "mjcrash.element"
#: the plugin of the pulse_field law: the same library's callbacks with the passive
#: capability too (MuJoCo calls every instance of such a plugin in each step's passive
#: stage, so the other laws stay on the actuator-only PLUGIN_NAME)
FIELD_PLUGIN_NAME = "mjcrash.field"
NUMERIC_PREFIX = "mjcrash/"

# A pure-Python float "no limit" that survives XML: durations of always-on pulses.
FOREVER = 1e30


def pack(element: Element) -> np.ndarray:
    """Parameters of a stateful element as the plugin reads them (float64 vector).

    Layouts (index: meaning):
      crush:          0 kind, 1 k_u, 2 n, 3 gap, 4 loading damping, 5 npts,
                      6.. d[npts], then F[npts]
      held_crush:     as crush (kind 14), then hold, stop damping c_s
      kelvin_contact: 0 kind, 1 k, 2 c
      maxwell:        0 kind, 1 k, 2 c, 3 contact (0/1)
      standard_solid: 0 kind, 1 k1, 2 k2, 3 c, 4 form (1/2), 5 contact (0/1)
      belt:           0 kind, 1 k, 2 slack, 3 load limit
      series_solid:   0 kind, 1 k1, 2 k2, 3 c, 4 form (1/2) of the front solid,
                      5 k1, 6 k2, 7 c, 8 form of the rear solid
    """
    if isinstance(element, Crush):
        d = [p[0] for p in element.loading]
        f = [p[1] for p in element.loading]
        held = bool(getattr(element, "holds_set", False))
        tail = [float(element.hold), float(element.stop_damping)] if held else []
        return np.array(
            [HELD_CRUSH if held else CRUSH, element.unloading_stiffness,
             element.unloading_exponent, element.gap, element.loading_damping, len(d), *d, *f,
             *tail], dtype=float)
    if isinstance(element, Kelvin) and element.contact:
        return np.array([KELVIN_CONTACT, element.k, element.c], dtype=float)
    if isinstance(element, Maxwell):
        return np.array([MAXWELL, element.k, element.c, float(element.contact)])
    if isinstance(element, StandardSolid):
        form = 1.0 if element.form == "hybrid1" else 2.0
        return np.array([STANDARD_SOLID, element.k1, element.k2, element.c, form,
                         float(element.contact)])
    if isinstance(element, Belt) and element.load_limit is not None:
        return np.array([BELT, element.k, element.slack, element.load_limit])
    if isinstance(element, SeriesSolid):
        ff = 1.0 if element.form_front == "hybrid1" else 2.0
        fr = 1.0 if element.form_rear == "hybrid1" else 2.0
        return np.array([SERIES_SOLID, element.k1_front, element.k2_front, element.c_front, ff,
                         element.k1_rear, element.k2_rear, element.c_rear, fr])
    raise ValueError(f"{element.owner}: not a crush-actuator element (it is a tendon)")


def pack_contact(loading: Sequence[tuple[float, float]], unloading_stiffness: float,
                 unloading_exponent: float = 1.0, gap: float = 0.0,
                 loading_damping: float = 0.0) -> np.ndarray:
    """Parameters of a force-deflection contact (law ``contact``): the crush law's
    arithmetic (loading table F(d) (m, N) beyond ``gap``, unloading down to the
    permanent set with stiffness k_u (N/m) or a power curve, reloading along the
    unloading path, rate damping (N s/m) while loading), on any transmission the plugin
    accepts for occupant laws (see the module docstring).

    Layout: 0 kind (10), 1 k_u, 2 n, 3 gap, 4 loading damping, 5 npts, 6.. d[npts], F[npts]
    """
    d = [float(q[0]) for q in loading]
    f = [float(q[1]) for q in loading]
    return np.array([CONTACT, unloading_stiffness, unloading_exponent, gap, loading_damping,
                     len(d), *d, *f], dtype=float)


def pack_retractor(stiffness: float, rest_length: float, *, fire_time: float = FOREVER,
                   stroke: float = 0.0, stroke_time: float = 0.0,
                   pretension_force: float = FOREVER, limit: float = FOREVER,
                   switch_payout: float = FOREVER, limit2: float = FOREVER,
                   damping: float = 0.0) -> np.ndarray:
    """Parameters of a belt with its retractor spool (law ``retractor``).

    The belt (a tendon of length x, rate v) pulls with F = max(min(k e + c v, limit(p)),
    0) for e > 0 (c: the webbing's ``damping``, N s/m), where
    e = x - rest_length + r - p: rest_length (m) is the tendon's length at which the
    webbing comes tight (its initial length plus the slack), r (state[1]) the webbing
    the pretensioner has pulled in, p (state[0]) the webbing the load limiter has paid
    out. Pretensioner: from ``fire_time`` (s) it pulls in up to ``stroke`` (m), linearly
    over ``stroke_time`` (s; 0: at once), never so far that the belt force would pass
    ``pretension_force`` (N); it acts in the steps that touch (fire_time, fire_time +
    stroke_time] only, and the spool keeps what it has pulled in. Load limiter: the
    spool pays out at ``limit`` (N) until p reaches ``switch_payout`` (m), then at
    ``limit2`` (N) (a two-stage limiter; FOREVER: none).

    The load limiter pays out on the spring force k e alone.

    Layout: 0 kind (11), 1 k, 2 rest length, 3 fire time, 4 stroke, 5 stroke time,
    6 pretension force, 7 limit, 8 switch payout, 9 limit2, 10 damping
    """
    return np.array([RETRACTOR, stiffness, rest_length, fire_time, stroke, stroke_time,
                     pretension_force, limit, switch_payout, limit2, damping], dtype=float)


def pack_friction(normal_actuator: int, twin_actuator: int, mu: float, v_eps: float
                  ) -> np.ndarray:
    """Parameters of a regularised Coulomb friction (law ``friction``) along one tangent
    of a contact: F = mu F_n tanh(|s| / v_eps) v / |s|, resisting the sliding rate v of
    its own transmission, |s| = hypot(v, w) with w the rate of the ``twin_actuator`` (the
    other tangent; -1: none). F_n is the force of the contact law on
    ``normal_actuator`` (an actuator id of the same model) at the same state.

    Layout: 0 kind (12), 1 normal actuator, 2 twin actuator, 3 mu, 4 v_eps (m/s)
    """
    return np.array([FRICTION, normal_actuator, twin_actuator, mu, v_eps], dtype=float)


def friction_force(p: np.ndarray, normal_force: float, v: float, w: float = 0.0) -> float:
    """Friction force F (N, >= 0 resists v > 0) of a packed friction law."""
    speed = math.sqrt(v * v + w * w)
    if speed == 0.0 or normal_force <= 0.0:
        return 0.0
    return float(p[3] * normal_force * math.tanh(speed / p[4]) * v / speed)


def plugin_name(p: np.ndarray) -> str:
    """The plugin a packed law's actuator runs on: FIELD_PLUGIN_NAME for pulse_field,
    else PLUGIN_NAME (the plugin refuses a law on the other one)."""
    return FIELD_PLUGIN_NAME if int(p[0]) == PULSE_FIELD else PLUGIN_NAME


def pack_pulse_field(pulse: Pulse, direction: Sequence[float]) -> np.ndarray:
    """Parameters of the uniform inertial field of a sled pulse (law ``pulse_field``):
    every body feels m a(t) along the unit vector ``direction``.

    Layout: 0 kind (13), 1..3 direction, then :func:`pack_pulse` from its index 2 on
    (4 shape, 5 p1, 6 p2, 7 p3, 8 npts, 9.. t[npts], a[npts]).
    """
    return np.concatenate([[PULSE_FIELD, *map(float, direction)], pack_pulse(pulse, 0.0)[2:]])


def pulse_field_accel(p: np.ndarray, t: float) -> float:
    """a(t) (m/s^2) of a packed pulse field."""
    return pulse_accel(p[2:], t)


def pack_pulse(pulse: Pulse, mass: float) -> np.ndarray:
    """Parameters of the sled-pulse actuator on one mass (kg).

    Layout: 0 kind (6), 1 mass, 2 shape, 3 p1, 4 p2, 5 p3, 6 npts, 7.. t[npts], a[npts]
    shape 1 TESW (e, j, duration); 2 half-sine (peak, duration, -);
    3 sine (amplitude, frequency, duration or FOREVER); 4 table (-, -, -).
    """
    head = [PULSE, mass]
    if isinstance(pulse, TeswPulse):
        return np.array(head + [PULSE_TESW, pulse.e, pulse.j, pulse.duration, 0])
    if isinstance(pulse, HalfSinePulse):
        return np.array(head + [PULSE_HALFSINE, pulse.peak, pulse.duration, 0.0, 0])
    if isinstance(pulse, SinePulse):
        dur = FOREVER if pulse.duration is None else pulse.duration
        return np.array(head + [PULSE_SINE, pulse.amplitude, pulse.frequency, dur, 0])
    if isinstance(pulse, TablePulse):
        n = len(pulse.time)
        return np.array(head + [PULSE_TABLE, 0.0, 0.0, 0.0, n, *pulse.time, *pulse.accel])
    raise ValueError(f"pulse {pulse!r}: unknown pulse type")


# ---------------------------------------------------------------------------------
# scalar laws (the plugin's arithmetic, step by step)


def _crush_load(p: np.ndarray, x: float) -> float:
    """Loading curve F(x) (N), x >= 0 beyond the gap; beyond the table its last slope,
    whatever its sign, down to zero force (Crush.loading)."""
    n = int(p[5])
    d = p[6:6 + n]
    f = p[6 + n:6 + 2 * n]
    if x >= d[n - 1]:
        slope = (f[n - 1] - f[n - 2]) / (d[n - 1] - d[n - 2])
        return float(max(f[n - 1] + slope * (x - d[n - 1]), 0.0))
    # linear interpolation in the bracketing segment
    i = int(np.searchsorted(d, x, side="right")) - 1
    i = min(max(i, 0), n - 2)
    w = (x - d[i]) / (d[i + 1] - d[i])
    return float(f[i] + w * (f[i + 1] - f[i]))


def crush_loading(p: np.ndarray, x: np.ndarray) -> np.ndarray:
    """Vectorised loading curve F(x) (N) of a packed crush law, x >= 0 beyond the gap."""
    n = int(p[5])
    d = p[6:6 + n]
    f = p[6 + n:6 + 2 * n]
    slope = (f[n - 1] - f[n - 2]) / (d[n - 1] - d[n - 2])
    x = np.asarray(x, dtype=float)
    beyond = np.maximum(f[n - 1] + slope * (x - d[n - 1]), 0.0)
    return np.where(x >= d[n - 1], beyond, np.interp(x, d, f))


def _crush_unload(p: np.ndarray, x: float, dm: float) -> float:
    ku, expo = p[1], p[2]
    fm = _crush_load(p, dm)
    if fm <= 0.0:
        return 0.0
    dp = dm - fm / ku
    if x <= dp:
        return 0.0
    r = (x - dp) / (dm - dp)
    return float(fm * (r if expo == 1.0 else r ** expo))


def retractor_limit(p: np.ndarray, payout: float) -> float:
    """Load limit (N) of a packed retractor at load-limiter payout p (m)."""
    return float(p[7] if payout < p[8] else p[9])
def _crush_hold(p: np.ndarray, dm: float) -> float:
    """Largest pull (N) of a held crush law below its set: hold * F_m."""
    n = int(p[5])
    return p[6 + 2 * n] * _crush_load(p, dm)


def held_stop(p: np.ndarray, x: float, v: float) -> float:
    """The rest stop of a held crush law (N): k_u x + c_s v out past the undeformed place
    (x < 0; c_s the law's last number), else 0. The structure round a cell is as stiff
    pulled out as it is unloading, so a cell that its inertia presses outward stands off
    its place by F / k_u instead of resting on a rigid limit, whose constraint row every
    such cell would add to every step's solve; c_s settles the ringing the impact sets
    off on the stop."""
    if x >= 0.0:
        return 0.0
    return float(p[1] * x + p[7 + 2 * int(p[5])] * v)


def _crush_set(p: np.ndarray, dm: float) -> float:
    """Permanent set d_p (m, beyond the gap) of a crush law after a maximum crush dm."""
    fm = _crush_load(p, dm)
    if fm <= 0.0:
        return dm
    return dm - fm / p[1]


def force(p: np.ndarray, x: float, v: float, state: Sequence[float], t: float = 0.0,
          tol: float = 0.0) -> float:
    """Element force F (N; >= 0 resists engagement) at deflection x, rate v.

    tol (m): how far below its largest crush d_m a crush, contact or held_crush law
    still counts as loading, its loading damper on. The plugin passes 0 on transmissions
    linear in qpos (joints, fixed tendons: d_m is the exact length) and h v for v > 0 on
    site and spatial ones, whose d_m is the first-order length after the step, which
    the next step's exact length misses by rounding (or O(h^2)): without it the damper
    flickered off on about half the loading steps of an occupant's contact."""
    kind = int(p[0])
    if kind == FRICTION:
        raise ValueError("friction: the force needs the partner's normal force; use "
                         "friction_force")
    if kind == PULSE_FIELD:
        return pulse_field_accel(p, t)
    if kind == RETRACTOR:
        e = x - p[2] + state[1] - state[0]
        if e <= 0.0:
            return 0.0
        return float(max(min(p[1] * e + p[10] * v, retractor_limit(p, state[0])), 0.0))
    if kind == CRUSH or kind == CONTACT or kind == HELD_CRUSH:
        xe = x - p[3]
        dm = state[0]
        if kind == HELD_CRUSH:
            dp = _crush_set(p, dm)
            if xe < dp:
                return float(max(p[1] * (xe - dp), -_crush_hold(p, dm))) + held_stop(p, x, v)
        elif xe < 0.0:
            return 0.0
        if xe >= dm:
            f = _crush_load(p, xe)
            if v > 0.0:
                f += p[4] * v
        else:
            f = _crush_unload(p, xe, dm)
            if v > 0.0 and xe >= dm - tol:  # on the envelope within the state's error
                f += p[4] * v
        if kind == HELD_CRUSH:
            f += held_stop(p, x, v)
        return f
    if kind == KELVIN_CONTACT:
        if x < 0.0:  # in contact from x = 0: a closing impact starts at F = c v
            return 0.0
        return max(0.0, p[1] * x + p[2] * v)
    if kind == MAXWELL:
        e = x - state[0]
        if p[3] and e < 0.0:
            return 0.0
        return float(p[1] * e)
    if kind == STANDARD_SOLID:
        k1, k2, form, contact = p[1], p[2], p[4], p[5]
        s = state[0]
        if form == 1.0:
            f1 = k1 * x
            f2 = k2 * (x - s)
            if contact:
                f1, f2 = max(f1, 0.0), max(f2, 0.0)
            return float(f1 + f2)
        e = x - s
        if contact and e < 0.0:
            return 0.0
        return float(k2 * e)
    if kind == BELT:
        e = x - p[2] - state[0]
        if e <= 0.0:
            return 0.0
        return float(min(p[1] * e, p[3]))
    if kind == PULSE:
        return float(p[1] * pulse_accel(p, t))
    if kind == SERIES_SOLID:
        kf, gf, _hf, _cf, kr, gr, _hr, _cr, ks = _series(p)
        y = (kr * x + gf * state[0] - gr * state[1]) / ks
        return float(kf * y - gf * state[0])
    raise ValueError(f"unknown law kind {kind}")


def _solid(k1: float, k2: float, form: float) -> tuple[float, float, float]:
    """(K, G, H) of a standard solid: F = K y - G s and c ds/dt = G y - H s."""
    if form == 1.0:  # k1 parallel (k2 series c)
        return k1 + k2, k2, k2
    return k2, k2, k1 + k2  # k2 series (k1 parallel c)


def _series(p: np.ndarray) -> tuple[float, ...]:
    """(K, G, H, c) of the front and of the rear solid, and K_front + K_rear."""
    kf, gf, hf = _solid(p[1], p[2], p[4])
    kr, gr, hr = _solid(p[5], p[6], p[8])
    return kf, gf, hf, p[3], kr, gr, hr, p[7], kf + kr


def series_junction(p: np.ndarray, x: np.ndarray, s_front: np.ndarray,
                    s_rear: np.ndarray) -> np.ndarray:
    """Deflection (m) of the front solid of a series_solid law: the massless junction
    carries one force, K_f y - G_f s_f = K_r (x - y) - G_r s_r."""
    kf, gf, _hf, _cf, kr, gr, _hr, _cr, ks = _series(p)
    return (kr * np.asarray(x) + gf * np.asarray(s_front) - gr * np.asarray(s_rear)) / ks


def pulse_accel(p: np.ndarray, t: float) -> float:
    """Sled deceleration a(t) (m/s^2) of a packed pulse."""
    shape, p1, p2, p3 = int(p[2]), p[3], p[4], p[5]
    if t < 0.0:
        return 0.0
    if shape == PULSE_TESW:
        return float(p1 + p2 * t) if t <= p3 else 0.0
    if shape == PULSE_HALFSINE:
        return float(p1 * math.sin(math.pi * t / p2)) if t <= p2 else 0.0
    if shape == PULSE_SINE:
        return float(p1 * math.sin(2.0 * math.pi * p2 * t)) if t <= p3 else 0.0
    if shape == PULSE_TABLE:
        n = int(p[6])
        tt = p[7:7 + n]
        aa = p[7 + n:7 + 2 * n]
        if t < tt[0] or t > tt[n - 1]:
            return 0.0
        return float(np.interp(t, tt, aa))
    raise ValueError(f"unknown pulse shape {shape}")


def _relax(s0: float, x0: float, x1: float, h: float, tau: float, beta: float) -> float:
    """Exact s(h) of tau ds/dt = beta x(t) - s with x linear from x0 to x1."""
    r = (x1 - x0) / h
    decay = math.exp(-h / tau)
    return beta * x1 - beta * r * tau + (s0 - beta * x0 + beta * r * tau) * decay


def advance(p: np.ndarray, x0: float, x1: float, h: float, state: Sequence[float],
            t1: float = 0.0) -> list[float]:
    """State after a step of h (s) in which x went linearly from x0 to x1 (m); t1 (s)
    is the time at the step's end (MuJoCo's clock when the plugin advances).

    Regime changes of contact-type elements inside a step are taken at the step's
    end (first-order accurate at the switch, exact elsewhere).
    """
    kind = int(p[0])
    s = list(state)
    if kind == RETRACTOR:
        return _retractor_advance(p, x1, h, t1, s)
    if kind == CRUSH or kind == CONTACT or kind == HELD_CRUSH:
        s[0] = max(s[0], x1 - p[3])
    elif kind == MAXWELL:
        k, c, contact = p[1], p[2], p[3]
        if not (contact and x0 - s[0] < 0.0):
            s[0] = _relax(s[0], x0, x1, h, c / k, 1.0)
    elif kind == STANDARD_SOLID:
        k1, k2, c, form, contact = p[1], p[2], p[3], p[4], p[5]
        engaged = not (contact and x0 - s[0] < 0.0)
        if form == 1.0:
            if engaged:
                s[0] = _relax(s[0], x0, x1, h, c / k2, 1.0)
        elif engaged:
            s[0] = _relax(s[0], x0, x1, h, c / (k1 + k2), k2 / (k1 + k2))
        else:  # Kelvin unit relaxes freely: c ds/dt = -k1 s
            s[0] = s[0] * math.exp(-h * k1 / c)
    elif kind == BELT:
        k, slack, limit = p[1], p[2], p[3]
        if k * (x1 - slack - s[0]) > limit:
            s[0] = x1 - slack - limit / k
    elif kind == SERIES_SOLID:
        # ds/dt = A s + b x with the junction eliminated; trapezoidal rule (A-stable,
        # second order), x linear over the step
        kf, gf, hf, cf, kr, gr, hr, cr, ks = _series(p)
        a00 = (gf * gf / ks - hf) / cf
        a01 = -gf * gr / (ks * cf)
        a10 = -gf * gr / (ks * cr)
        a11 = (gr * gr / ks - hr) / cr
        b0 = gf * kr / (ks * cf)
        b1 = gr * kf / (ks * cr)
        q = 0.5 * h
        xm = 0.5 * (x0 + x1)
        r0 = s[0] + q * (a00 * s[0] + a01 * s[1]) + h * b0 * xm
        r1 = s[1] + q * (a10 * s[0] + a11 * s[1]) + h * b1 * xm
        m00, m01, m10, m11 = 1.0 - q * a00, -q * a01, -q * a10, 1.0 - q * a11
        det = m00 * m11 - m01 * m10
        s[0] = (m11 * r0 - m01 * r1) / det
        s[1] = (m00 * r1 - m10 * r0) / det
    return s


def _retractor_advance(p: np.ndarray, x1: float, h: float, t1: float, s: list[float]
                       ) -> list[float]:
    """Pretensioner pull-in, then load-limiter payout, at the step's end."""
    k, rest, fire, stroke, dur, fpre = p[1], p[2], p[3], p[4], p[5], p[6]
    f1, sw, f2 = p[7], p[8], p[9]
    pay, pull = s[0], s[1]
    if stroke > 0.0 and t1 > fire and t1 - h < fire + dur:  # steps touching (fire, fire + dur]
        target = stroke * min((t1 - fire) / dur, 1.0) if dur > 0.0 else stroke
        allowed = fpre / k - (x1 - rest - pay)
        pull = max(pull, min(target, allowed))
    e1 = x1 - rest + pull
    if pay >= sw:
        pay = max(pay, e1 - f2 / k)
    else:
        p1 = e1 - f1 / k
        pay = max(pay, p1) if p1 <= sw else max(sw, e1 - f2 / k)
    return [float(pay), float(pull)]


def retractor_elastic_energy(p: np.ndarray, x: np.ndarray, payout: np.ndarray,
                             pull: np.ndarray) -> np.ndarray:
    """Energy (J) stored in the webbing of a packed retractor: F^2 / (2 k)."""
    e = np.asarray(x, dtype=float) - p[2] + np.asarray(pull) - np.asarray(payout)
    limit = np.where(np.asarray(payout) < p[8], p[7], p[9])
    f = np.minimum(p[1] * np.maximum(e, 0.0), limit)
    return 0.5 * f ** 2 / p[1]


def elastic_energy(p: np.ndarray, x: np.ndarray, s: np.ndarray) -> np.ndarray:
    """Recoverable energy (J) stored in the element at deflection x and state s.

    Vectorised over samples: x and s (state[0]) of equal shape.
    """
    x = np.asarray(x, dtype=float)
    s = np.asarray(s, dtype=float)
    kind = int(p[0])
    if kind == CRUSH or kind == CONTACT or kind == HELD_CRUSH:
        xe = x - p[3]
        dm = np.maximum(s, xe)
        fm = crush_loading(p, dm)
        dp = dm - fm / p[1]
        span = np.where(dm > dp, dm - dp, 1.0)
        r = np.clip((xe - dp) / span, 0.0, 1.0)
        energy = np.where(fm > 0, fm * span / (p[2] + 1.0) * r ** (p[2] + 1.0), 0.0)
        if kind == HELD_CRUSH:  # below the set: k_u up to the pull hold F_m, then flat
            dp = np.where(fm > 0, dp, dm)
            pull = p[6 + 2 * int(p[5])] * fm
            u = np.maximum(dp - xe, 0.0)
            ue = np.minimum(u, pull / p[1])
            energy = energy + 0.5 * p[1] * ue ** 2 + pull * (u - ue) + \
                0.5 * p[1] * np.minimum(x, 0.0) ** 2  # and its rest stop (held_stop)
        return energy
    if kind == KELVIN_CONTACT:
        return 0.5 * p[1] * np.maximum(x, 0.0) ** 2
    if kind == MAXWELL:
        e = x - s
        if p[3]:
            e = np.maximum(e, 0.0)
        return 0.5 * p[1] * e ** 2
    if kind == STANDARD_SOLID:
        k1, k2, form, contact = p[1], p[2], p[4], p[5]
        e = x - s
        if form == 1.0:
            x1 = np.maximum(x, 0.0) if contact else x
            e = np.maximum(e, 0.0) if contact else e
            return 0.5 * k1 * x1 ** 2 + 0.5 * k2 * e ** 2
        e = np.maximum(e, 0.0) if contact else e
        return 0.5 * k2 * e ** 2 + 0.5 * k1 * s ** 2
    if kind == BELT:
        f = np.minimum(p[1] * np.maximum(x - p[2] - s, 0.0), p[3])
        return 0.5 * f ** 2 / p[1]
    if kind in (PULSE, FRICTION, PULSE_FIELD):
        return np.zeros_like(x)
    if kind == SERIES_SOLID:
        raise ValueError("series_solid: use series_elastic_energy (two states)")
    if kind == RETRACTOR:
        raise ValueError("retractor: use retractor_elastic_energy (two states)")
    raise ValueError(f"unknown law kind {kind}")


def series_elastic_energy(p: np.ndarray, x: np.ndarray, s_front: np.ndarray,
                          s_rear: np.ndarray) -> np.ndarray:
    """Recoverable energy (J) of a series_solid law: both solids' springs."""
    y = series_junction(p, x, s_front, s_rear)
    return (solid_energy(p[1], p[2], p[4], y, np.asarray(s_front))
            + solid_energy(p[5], p[6], p[8], np.asarray(x) - y, np.asarray(s_rear)))


def solid_energy(k1: float, k2: float, form: float, y: np.ndarray, s: np.ndarray) -> np.ndarray:
    if form == 1.0:
        return 0.5 * k1 * y ** 2 + 0.5 * k2 * (y - s) ** 2
    return 0.5 * k2 * (y - s) ** 2 + 0.5 * k1 * s ** 2


def run_history(
    p: np.ndarray, x: np.ndarray, h: float, t0: float = 0.0
) -> tuple[np.ndarray, np.ndarray]:
    """Drive one law through a deflection history x[n] (m) sampled every h (s).

    Returns (F[n], state[n, NSTATE]) with F[i] evaluated at x[i] with the rate
    (x[i] - x[i-1]) / h and the state reached before step i, as the plugin does
    when its tendon follows x.
    """
    n = len(x)
    f = np.zeros(n)
    st = np.zeros((n, NSTATE))
    s = [0.0] * NSTATE
    for i in range(n):
        v = 0.0 if i == 0 else (x[i] - x[i - 1]) / h
        st[i] = s
        f[i] = force(p, float(x[i]), v, s, t0 + i * h)
        if i + 1 < n:
            s = advance(p, float(x[i]), float(x[i + 1]), h, s, t0 + (i + 1) * h)
    return f, st
