// mjcrash.element: the crush-actuator engine plugin (actuator capability).
//
// One instance per plugin actuator. It implements exactly the laws of mjcrash/laws.py
// (force, advance, pulse_accel): same arithmetic in the same order, same branches,
// same exact-exponential update of the inner nodes. The tests hold it to that module.
//
// Parameters: the actuator named A reads, on every call, the model's custom numeric
// "mjcrash/A" laid out by laws.pack / laws.pack_pulse. Nothing parameter-valued is
// kept across calls, so several models (per-case models in mujoco.batch) may share one
// mjData. plugin_data caches only the actuator id and the numeric id of the instance;
// each call checks them against the model it is given (the actuator still points at
// this instance, the numeric still bears the actuator's name) and resolves them again
// when they do not match.
//
// The occupant laws (10 contact, 11 retractor, 12 friction) may also sit on spatial
// tendons and on site transmissions with a refsite; there x1 below is first order in h
// (see length_first_order), elsewhere it is exact. 12 friction reads the force of its
// partner contact (an actuator id in its parameters) at the same state. 13 pulse_field
// is a passive force, on the plugin mjcrash.field (these callbacks with the passive
// capability as well; every other law is on mjcrash.element, actuator only): the uniform
// inertial field of a sled pulse on every body.
//
// State: NSTATE = 2 numbers per instance in plugin_state (state[0] is the law's state,
// state[1] is unused but by series_solid and retractor). compute (start of a step) is a pure function of
// (qpos, qvel, state, time): it writes actuator_force only. advance (after the
// integration) updates the state from x0 = actuator_length (still the value of the
// step's start) and x1 = the transmission length at the new qpos. This holds for the
// Euler, implicit and implicitfast integrators; with RK4, actuator_length at advance
// time comes from the last Runge-Kutta stage.

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <mujoco/mujoco.h>

#define NSTATE 2
#define NUMERIC_PREFIX "mjcrash/"
#define PLUGIN_NAME "mjcrash.element"
// the same callbacks with the passive capability as well, for the pulse_field law only:
// MuJoCo calls every instance of a plugin with the passive capability in each step's
// passive stage, so the other laws stay on the actuator-only plugin
#define FIELD_PLUGIN_NAME "mjcrash.field"

enum { CRUSH = 1, KELVIN_CONTACT = 2, MAXWELL = 3, STANDARD_SOLID = 4, BELT = 5, PULSE = 6,
       SERIES_SOLID = 7, CONTACT = 10, RETRACTOR = 11, FRICTION = 12,
       PULSE_FIELD = 13, HELD_CRUSH = 14 };
#define NKIND_END 15  // 8 and 9 are not laws (tests use 9 as an unknown kind)
enum { PULSE_TESW = 1, PULSE_HALFSINE = 2, PULSE_SINE = 3, PULSE_TABLE = 4 };

// the double nearest pi, as Python's math.pi
static const double PI = 3.141592653589793;

// Python's builtin max(a, b) and min(a, b) for floats: the first argument unless the
// second compares strictly greater (smaller)
static inline double py_max(double a, double b) { return b > a ? b : a; }
static inline double py_min(double a, double b) { return b < a ? b : a; }

//---------------------------------- parameters and layout ---------------------------------------

// number of parameters a packed pulse (laws.pack_pulse layout) needs; 0: bad layout
static int required_size_pulse(const mjtNum* p, int size, char* msg, size_t nmsg) {
  if (size < 7) {
    snprintf(msg, nmsg, "pulse needs at least 7 numbers, has %d", size);
    return 0;
  }
  int shape = (p[2] >= 1 && p[2] < 5) ? (int)p[2] : 0;
  if (shape < PULSE_TESW || shape > PULSE_TABLE) {
    snprintf(msg, nmsg, "unknown pulse shape %g (1 tesw, 2 halfsine, 3 sine, 4 table)",
             p[2]);
    return 0;
  }
  if (shape == PULSE_TABLE) {
    if (!(p[6] >= 2) || p[6] != floor(p[6]) || p[6] > 1e8) {
      snprintf(msg, nmsg, "table pulse needs an integer table length npts >= 2, has %g",
               p[6]);
      return 0;
    }
    return 7 + 2 * (int)p[6];
  }
  return 7;
}

// number of parameters a packed law needs (0: bad layout); message gets the reason
static int required_size(const mjtNum* p, int size, char* msg, size_t nmsg) {
  if (size < 1) {
    snprintf(msg, nmsg, "empty parameter vector");
    return 0;
  }
  if (!(p[0] >= 1 && p[0] < NKIND_END)) {
    snprintf(msg, nmsg, "unknown law kind %g (1 crush, 2 kelvin_contact, 3 maxwell, "
             "4 standard_solid, 5 belt, 6 pulse, 7 series_solid, 10 contact, "
             "11 retractor, 12 friction, 13 pulse_field, 14 held_crush)", p[0]);
    return 0;
  }
  int kind = (int)p[0];
  int need = 0;
  switch (kind) {
    case CRUSH:
    case CONTACT:
    case HELD_CRUSH:
      if (size < 6) {
        snprintf(msg, nmsg, "%s law needs at least 6 numbers, has %d",
                 kind == CRUSH ? "crush" : "contact", size);
        return 0;
      }
      if (!(p[5] >= 2) || p[5] != floor(p[5]) || p[5] > 1e8) {
        snprintf(msg, nmsg, "%s law needs an integer table length npts >= 2, has %g",
                 kind == CRUSH ? "crush" : "contact", p[5]);
        return 0;
      }
      need = 6 + 2 * (int)p[5] + (kind == HELD_CRUSH ? 2 : 0);
      break;
    case RETRACTOR:
      need = 11;
      break;
    case FRICTION:
      need = 5;
      break;
    case KELVIN_CONTACT:
      need = 3;
      break;
    case MAXWELL:
      need = 4;
      break;
    case STANDARD_SOLID:
      need = 6;
      break;
    case BELT:
      need = 4;
      break;
    case SERIES_SOLID:
      need = 9;
      break;
    case PULSE:
      need = required_size_pulse(p, size, msg, nmsg);
      if (!need) {
        return 0;
      }
      break;
    case PULSE_FIELD: {
      // 0 kind, 1..3 direction, then a pulse vector from its shape on (pulse_field_accel)
      if (size < 9) {
        snprintf(msg, nmsg, "pulse field needs at least 9 numbers, has %d", size);
        return 0;
      }
      char why[200];
      int inner = required_size_pulse(p + 2, size - 2, why, sizeof(why));
      if (!inner) {
        snprintf(msg, nmsg, "pulse field: %s", why);
        return 0;
      }
      need = inner + 2;
      break;
    }
    default:
      snprintf(msg, nmsg, "unknown law kind %g (1 crush, 2 kelvin_contact, 3 maxwell, "
               "4 standard_solid, 5 belt, 6 pulse, 7 series_solid, 10 contact, "
               "11 retractor, 12 friction, 13 pulse_field, 14 held_crush)", p[0]);
      return 0;
  }
  if (size < need) {
    snprintf(msg, nmsg, "law kind %d needs %d numbers, has %d", kind, need, size);
    return 0;
  }
  return need;
}

//---------------------------------- instance resolution -----------------------------------------

// plugin_data[instance] points to a Cache: the model it was last verified against and
// the (actuator, numeric) ids found in it. The ids are verified (names, layout,
// transmission) whenever the model differs from the cached one, so several models may
// share one mjData (mujoco.batch, rollout); parameter values are always read from the
// model. A model freed while its mjData lives on is outside the API's contract.
typedef struct {
  const mjModel* m;
  int act;
  int num;
  int pnum;  // friction: the numeric of the normal-force partner; else -1
  int linear;   // 1: the actuator's transmission is linear in qpos (linear_transmission)
  int plinear;  // friction: the same of the partner's; else 0
} Cache;

static int linear_transmission(const mjModel* m, int i);

// actuator of the instance in m, -1 if none
static int find_actuator(const mjModel* m, int instance) {
  for (int i = 0; i < m->nactuator; i++) {
    if (m->actuator_plugin[i] == instance) {
      return i;
    }
  }
  return -1;
}

// resolve (actuator, numeric) of the instance in m without a cache; 0 on success,
// else -1 with the reason in msg
static int resolve(const mjModel* m, int instance, int* act, int* num, char* msg,
                   size_t nmsg) {
  *act = find_actuator(m, instance);
  *num = -1;
  if (*act < 0) {
    snprintf(msg, nmsg, "plugin instance '%s' (id %d) is attached to no actuator",
             m->names + m->name_pluginadr[instance], instance);
    return -1;
  }
  const char* aname = m->names + m->name_actuatoradr[*act];
  if (!aname[0]) {
    snprintf(msg, nmsg, "actuator %d has no name (its parameters are the numeric '"
             NUMERIC_PREFIX "<actuator name>')", *act);
    return -1;
  }
  char name[1024];
  int len = snprintf(name, sizeof(name), NUMERIC_PREFIX "%s", aname);
  if (len < 0 || (size_t)len >= sizeof(name)) {
    snprintf(msg, nmsg, "actuator '%.200s...': name too long", aname);
    return -1;
  }
  *num = mj_name2id(m, mjOBJ_NUMERIC, name);
  if (*num < 0) {
    snprintf(msg, nmsg, "actuator '%s': no custom numeric '%s' holds its parameters",
             aname, name);
    return -1;
  }
  return 0;
}

static const char* transmission_problem(const mjModel* m, int i, int kind);

// verify (actuator, numeric) of the instance in m: names, parameter layout and, for
// stateful kinds, the transmission; 0 on success, else -1 with the reason in msg
static int verify(const mjModel* m, int instance, int* act, int* num, int* pnum, char* msg,
                  size_t nmsg) {
  *pnum = -1;
  if (resolve(m, instance, act, num, msg, nmsg)) {
    return -1;
  }
  const char* aname = m->names + m->name_actuatoradr[*act];
  const mjtNum* p = m->numeric_data + m->numeric_adr[*num];
  char why[256];
  if (!required_size(p, m->numeric_size[*num], why, sizeof(why))) {
    snprintf(msg, nmsg, "actuator '%s', numeric '" NUMERIC_PREFIX "%s': %s", aname, aname, why);
    return -1;
  }
  const mjpPlugin* plugin = mjp_getPluginAtSlot(m->plugin[instance]);
  int on_field = plugin && plugin->name && strcmp(plugin->name, FIELD_PLUGIN_NAME) == 0;
  if (((int)p[0] == PULSE_FIELD) != on_field) {
    snprintf(msg, nmsg, "actuator '%s': law %d belongs on plugin '%s', not '%s'", aname,
             (int)p[0], (int)p[0] == PULSE_FIELD ? FIELD_PLUGIN_NAME : PLUGIN_NAME,
             plugin && plugin->name ? plugin->name : "?");
    return -1;
  }
  if ((int)p[0] != PULSE && (int)p[0] != PULSE_FIELD) {
    const char* problem = transmission_problem(m, *act, (int)p[0]);
    if (problem) {
      snprintf(msg, nmsg, "actuator '%s': %s", aname, problem);
      return -1;
    }
  }
  if ((int)p[0] == FRICTION) {
    // p[1]: the actuator of the contact law whose force presses the surfaces together,
    // p[2]: the actuator of the other tangential direction (-1: none)
    int pa = (int)p[1], tw = (int)p[2];
    if (p[1] != pa || pa < 0 || pa >= m->nu || m->actuator_plugin[pa] < 0) {
      snprintf(msg, nmsg, "actuator '%s': friction partner %g is not a plugin actuator",
               aname, p[1]);
      return -1;
    }
    int a2, n2;
    char why2[1200];
    if (resolve(m, m->actuator_plugin[pa], &a2, &n2, why2, sizeof(why2)) || a2 != pa) {
      snprintf(msg, nmsg, "actuator '%s': friction partner %d: %.1100s", aname, pa,
               a2 != pa ? "its plugin instance drives another actuator" : why2);
      return -1;
    }
    const mjtNum* pp = m->numeric_data + m->numeric_adr[n2];
    if (m->numeric_size[n2] < 6 || (int)pp[0] != CONTACT ||
        !required_size(pp, m->numeric_size[n2], why, sizeof(why))) {
      snprintf(msg, nmsg, "actuator '%s': friction partner %d is not a contact law", aname,
               pa);
      return -1;
    }
    if (p[2] != tw || tw < -1 || tw >= m->nu) {
      snprintf(msg, nmsg, "actuator '%s': friction twin %g is not an actuator", aname, p[2]);
      return -1;
    }
    if (!(p[3] >= 0) || !(p[4] > 0)) {
      snprintf(msg, nmsg, "actuator '%s': friction needs mu >= 0 and v_eps > 0", aname);
      return -1;
    }
    *pnum = n2;
  }
  return 0;
}

// the parameter vector of the instance and its actuator id; NULL (with a warning) if m
// is not the verified model and fails verification
static const mjtNum* instance_params(const mjModel* m, mjData* d, int instance, int* act) {
  Cache* c = (Cache*)d->plugin_data[instance];
  if (!c) {
    return NULL;
  }
  if (c->m != m) {
    char msg[1400];
    int a, n, pn;
    if (verify(m, instance, &a, &n, &pn, msg, sizeof(msg))) {
      c->m = NULL;
      mju_warning(PLUGIN_NAME ": %s", msg);
      return NULL;
    }
    c->m = m;
    c->act = a;
    c->num = n;
    c->pnum = pn;
    c->linear = linear_transmission(m, a);
    c->plinear = pn >= 0 ? linear_transmission(m, (int)m->numeric_data[m->numeric_adr[n] + 1]) : 0;
  }
  *act = c->act;
  return m->numeric_data + m->numeric_adr[c->num];
}

//---------------------------------- laws (laws.py) ----------------------------------------------

// the rest stop of a held crush law (laws.held_stop): k_u x + c_s v out past the
// undeformed place (x < 0), c_s the law's last number
static double held_stop(const mjtNum* p, double x, double v) {
  if (x >= 0.0) {
    return 0.0;
  }
  return p[1] * x + p[7 + 2 * (int)p[5]] * v;
}

// loading curve F(x), x >= 0 beyond the gap; beyond the table its last slope, whatever
// its sign, down to zero force (_crush_load)
static double crush_load(const mjtNum* p, double x) {
  int n = (int)p[5];
  const mjtNum* d = p + 6;
  const mjtNum* f = p + 6 + n;
  if (x >= d[n - 1]) {
    double slope = (f[n - 1] - f[n - 2]) / (d[n - 1] - d[n - 2]);
    return py_max(f[n - 1] + slope * (x - d[n - 1]), 0.0);
  }
  // numpy.searchsorted(d, x, side="right") - 1: the last i with d[i] <= x
  int lo = 0, hi = n;
  while (lo < hi) {
    int mid = lo + (hi - lo) / 2;
    if (x < d[mid]) {
      hi = mid;
    } else {
      lo = mid + 1;
    }
  }
  int i = lo - 1;
  if (i < 0) i = 0;
  if (i > n - 2) i = n - 2;
  double w = (x - d[i]) / (d[i + 1] - d[i]);
  return f[i] + w * (f[i + 1] - f[i]);
}

// unloading / reloading path below the maximum crush dm (_crush_unload)
static double crush_unload(const mjtNum* p, double x, double dm) {
  double ku = p[1], expo = p[2];
  double fm = crush_load(p, dm);
  if (fm <= 0.0) {
    return 0.0;
  }
  double dp = dm - fm / ku;
  if (x <= dp) {
    return 0.0;
  }
  double r = (x - dp) / (dm - dp);
  return fm * (expo == 1.0 ? r : pow(r, expo));
}

// permanent set d_p beyond the gap after a maximum crush dm (_crush_set)
static double crush_set(const mjtNum* p, double dm) {
  double fm = crush_load(p, dm);
  if (fm <= 0.0) {
    return dm;
  }
  return dm - fm / p[1];
}

// numpy.interp(t, tt, aa) for tt[0] <= t <= tt[n-1] (numpy's arithmetic)
static double interp(double t, const mjtNum* tt, const mjtNum* aa, int n) {
  if (t == tt[n - 1]) {
    return aa[n - 1];
  }
  // the last j with tt[j] <= t
  int lo = 0, hi = n;
  while (lo < hi) {
    int mid = lo + (hi - lo) / 2;
    if (t < tt[mid]) {
      hi = mid;
    } else {
      lo = mid + 1;
    }
  }
  int j = lo - 1;
  if (j < 0) j = 0;
  if (j > n - 2) j = n - 2;
  if (tt[j] == t) {
    return aa[j];
  }
  double slope = (aa[j + 1] - aa[j]) / (tt[j + 1] - tt[j]);
  double a = slope * (t - tt[j]) + aa[j];
  if (isnan(a)) {
    a = slope * (t - tt[j + 1]) + aa[j + 1];
    if (isnan(a) && aa[j] == aa[j + 1]) {
      a = aa[j];
    }
  }
  return a;
}

// sled deceleration a(t) of a packed pulse (pulse_accel)
static double pulse_accel(const mjtNum* p, double t) {
  int shape = (int)p[2];
  double p1 = p[3], p2 = p[4], p3 = p[5];
  if (t < 0.0) {
    return 0.0;
  }
  switch (shape) {
    case PULSE_TESW:
      return t <= p3 ? p1 + p2 * t : 0.0;
    case PULSE_HALFSINE:
      return t <= p2 ? p1 * sin(PI * t / p2) : 0.0;
    case PULSE_SINE:
      return t <= p3 ? p1 * sin(2.0 * PI * p2 * t) : 0.0;
    case PULSE_TABLE: {
      int n = (int)p[6];
      const mjtNum* tt = p + 7;
      const mjtNum* aa = p + 7 + n;
      if (t < tt[0] || t > tt[n - 1]) {
        return 0.0;
      }
      return interp(t, tt, aa, n);
    }
    default:
      return 0.0;  // rejected by required_size
  }
}

// element force F (>= 0 resists engagement) at deflection x, rate v (force)
// (K, G, H) of a standard solid: F = K y - G s, c ds/dt = G y - H s (laws._solid)
static void solid_kgh(double k1, double k2, double form, double* K, double* G, double* H) {
  if (form == 1.0) {
    *K = k1 + k2;
    *G = k2;
    *H = k2;
  } else {
    *K = k2;
    *G = k2;
    *H = k1 + k2;
  }
}

// front (f) and rear (r) solids of a series_solid law and K_f + K_r (laws._series)
typedef struct {
  double kf, gf, hf, cf, kr, gr, hr, cr, ks;
} Series;

static Series series_of(const mjtNum* p) {
  Series q;
  solid_kgh(p[1], p[2], p[4], &q.kf, &q.gf, &q.hf);
  solid_kgh(p[5], p[6], p[8], &q.kr, &q.gr, &q.hr);
  q.cf = p[3];
  q.cr = p[7];
  q.ks = q.kf + q.kr;
  return q;
}

// regularised Coulomb friction (friction_force): normal force fn, sliding rate v along this
// tangent and w along the other one: mu fn tanh(|s| / v_eps) v / |s|, |s| = hypot(v, w)
static double friction_force(const mjtNum* p, double fn, double v, double w) {
  double speed = sqrt(v * v + w * w);
  if (speed == 0.0 || fn <= 0.0) {
    return 0.0;
  }
  return p[3] * fn * tanh(speed / p[4]) * v / speed;
}

// load limit of a retractor at payout pay (retractor_limit)
static double retractor_limit(const mjtNum* p, double pay) {
  return pay < p[8] ? p[7] : p[9];
}

// force of a law at length x, rate v, state, time t; tol (m): how far below its largest
// crush d_m a crush-type law still counts as loading (its loading damper on): 0 on
// transmissions linear in qpos, where d_m is the exact length; h v (v > 0) on site and
// spatial transmissions, whose d_m is the first-order length after the step, which
// the next step's exact length misses by rounding or O(h^2) (loading_tolerance)
static double law_force(const mjtNum* p, double x, double v, const mjtNum* state, double t,
                        double tol) {
  int kind = (int)p[0];
  switch (kind) {
    case CRUSH:
    case CONTACT:
    case HELD_CRUSH: {
      double xe = x - p[3];
      double dm = state[0];
      if (kind == HELD_CRUSH) {
        double dp = crush_set(p, dm);
        if (xe < dp) {
          double pull = p[6 + 2 * (int)p[5]] * crush_load(p, dm);
          return py_max(p[1] * (xe - dp), -pull) + held_stop(p, x, v);
        }
      } else if (xe < 0.0) {
        return 0.0;
      }
      double f;
      if (xe >= dm) {
        f = crush_load(p, xe);
        if (v > 0.0) {
          f += p[4] * v;
        }
      } else {
        f = crush_unload(p, xe, dm);
        if (v > 0.0 && xe >= dm - tol) {  // on the envelope within the state's error
          f += p[4] * v;
        }
      }
      if (kind == HELD_CRUSH) {
        f += held_stop(p, x, v);
      }
      return f;
    }
    case KELVIN_CONTACT:
      if (x < 0.0) {  // in contact from x = 0: a closing impact starts at F = c v
        return 0.0;
      }
      return py_max(0.0, p[1] * x + p[2] * v);
    case MAXWELL: {
      double e = x - state[0];
      if (p[3] != 0.0 && e < 0.0) {
        return 0.0;
      }
      return p[1] * e;
    }
    case STANDARD_SOLID: {
      double k1 = p[1], k2 = p[2], form = p[4], contact = p[5];
      double s = state[0];
      if (form == 1.0) {
        double f1 = k1 * x;
        double f2 = k2 * (x - s);
        if (contact != 0.0) {
          f1 = py_max(f1, 0.0);
          f2 = py_max(f2, 0.0);
        }
        return f1 + f2;
      }
      double e = x - s;
      if (contact != 0.0 && e < 0.0) {
        return 0.0;
      }
      return k2 * e;
    }
    case BELT: {
      double e = x - p[2] - state[0];
      if (e <= 0.0) {
        return 0.0;
      }
      return py_min(p[1] * e, p[3]);
    }
    case PULSE:
      return p[1] * pulse_accel(p, t);
    case SERIES_SOLID: {
      Series q = series_of(p);
      double y = (q.kr * x + q.gf * state[0] - q.gr * state[1]) / q.ks;
      return q.kf * y - q.gf * state[0];
    }
    case RETRACTOR: {
      double e = x - p[2] + state[1] - state[0];
      if (e <= 0.0) {
        return 0.0;
      }
      return py_max(py_min(p[1] * e + p[10] * v, retractor_limit(p, state[0])), 0.0);
    }
    default:
      return 0.0;  // rejected by required_size
  }
}

// exact s(h) of tau ds/dt = beta x(t) - s with x linear from x0 to x1 (_relax)
static double relax(double s0, double x0, double x1, double h, double tau, double beta) {
  double r = (x1 - x0) / h;
  double decay = exp(-h / tau);
  return beta * x1 - beta * r * tau + (s0 - beta * x0 + beta * r * tau) * decay;
}

// state after a step of h in which x went linearly from x0 to x1 (advance)
static void law_advance(const mjtNum* p, double x0, double x1, double h, double t1,
                        mjtNum* s) {
  int kind = (int)p[0];
  if (kind == CRUSH || kind == CONTACT || kind == HELD_CRUSH) {
    s[0] = py_max(s[0], x1 - p[3]);
  } else if (kind == RETRACTOR) {
    // retractor: s[0] payout of the load limiter, s[1] pretensioner pull-in (laws.py)
    double k = p[1], rest = p[2], fire = p[3], stroke = p[4], dur = p[5], fpre = p[6];
    double f1 = p[7], sw = p[8], f2 = p[9];
    double pay = s[0], pull = s[1];
    if (stroke > 0.0 && t1 > fire && t1 - h < fire + dur) {  // steps touching (fire, fire+dur]
      double target = dur > 0.0 ? stroke * py_min((t1 - fire) / dur, 1.0) : stroke;
      double allowed = fpre / k - (x1 - rest - pay);
      pull = py_max(pull, py_min(target, allowed));
    }
    double e1 = x1 - rest + pull;
    if (pay >= sw) {
      pay = py_max(pay, e1 - f2 / k);
    } else {
      double p1 = e1 - f1 / k;
      if (p1 <= sw) {
        pay = py_max(pay, p1);
      } else {
        pay = py_max(sw, e1 - f2 / k);
      }
    }
    s[0] = pay;
    s[1] = pull;
  } else if (kind == MAXWELL) {
    double k = p[1], c = p[2], contact = p[3];
    if (!(contact != 0.0 && x0 - s[0] < 0.0)) {
      s[0] = relax(s[0], x0, x1, h, c / k, 1.0);
    }
  } else if (kind == STANDARD_SOLID) {
    double k1 = p[1], k2 = p[2], c = p[3], form = p[4], contact = p[5];
    int engaged = !(contact != 0.0 && x0 - s[0] < 0.0);
    if (form == 1.0) {
      if (engaged) {
        s[0] = relax(s[0], x0, x1, h, c / k2, 1.0);
      }
    } else if (engaged) {
      s[0] = relax(s[0], x0, x1, h, c / (k1 + k2), k2 / (k1 + k2));
    } else {  // Kelvin unit relaxes freely: c ds/dt = -k1 s
      s[0] = s[0] * exp(-h * k1 / c);
    }
  } else if (kind == BELT) {
    double k = p[1], slack = p[2], limit = p[3];
    if (k * (x1 - slack - s[0]) > limit) {
      s[0] = x1 - slack - limit / k;
    }
  } else if (kind == SERIES_SOLID) {
    // ds/dt = A s + b x, junction eliminated; trapezoidal rule, x linear over the step
    Series q = series_of(p);
    double a00 = (q.gf * q.gf / q.ks - q.hf) / q.cf;
    double a01 = -q.gf * q.gr / (q.ks * q.cf);
    double a10 = -q.gf * q.gr / (q.ks * q.cr);
    double a11 = (q.gr * q.gr / q.ks - q.hr) / q.cr;
    double b0 = q.gf * q.kr / (q.ks * q.cf);
    double b1 = q.gr * q.kf / (q.ks * q.cr);
    double hq = 0.5 * h;
    double xm = 0.5 * (x0 + x1);
    double r0 = s[0] + hq * (a00 * s[0] + a01 * s[1]) + h * b0 * xm;
    double r1 = s[1] + hq * (a10 * s[0] + a11 * s[1]) + h * b1 * xm;
    double m00 = 1.0 - hq * a00, m01 = -hq * a01, m10 = -hq * a10, m11 = 1.0 - hq * a11;
    double det = m00 * m11 - m01 * m10;
    double s0 = (m11 * r0 - m01 * r1) / det;
    double s1 = (m00 * r1 - m10 * r0) / det;
    s[0] = s0;
    s[1] = s1;
  }
}

//---------------------------------- transmission ------------------------------------------------

// why the transmission of actuator i cannot carry a stateful law (NULL: it can)
static const char* transmission_problem(const mjModel* m, int i, int kind) {
  int trntype = m->actuator_trntype[i];
  int id = m->actuator_trnid[2 * i];
  if (m->actuator_outnum[i] != 1) {
    return "the actuator must have exactly one force output";
  }
  if (kind == CONTACT || kind == RETRACTOR || kind == FRICTION) {
    // occupant laws: also spatial tendons (belts through sites) and site transmissions
    // measured from a reference site (a point against an interior surface)
    if (trntype == mjTRN_JOINT) {
      int jt = m->jnt_type[id];
      if (jt != mjJNT_SLIDE && jt != mjJNT_HINGE) {
        return "a joint transmission must act on a slide or hinge joint";
      }
      return NULL;
    }
    if (trntype == mjTRN_TENDON) {
      return NULL;
    }
    if (trntype == mjTRN_SITE && m->actuator_trnid[2 * i + 1] >= 0) {
      return NULL;
    }
    return "a contact, retractor or friction law needs a tendon, a slide/hinge joint, or a "
           "site transmission with a refsite";
  }
  if (trntype == mjTRN_JOINT) {
    int jt = m->jnt_type[id];
    if (jt != mjJNT_SLIDE && jt != mjJNT_HINGE) {
      return "a joint transmission must act on a slide or hinge joint";
    }
    return NULL;
  }
  if (trntype == mjTRN_TENDON) {
    int adr = m->tendon_adr[id], num = m->tendon_num[id];
    for (int w = adr; w < adr + num; w++) {
      if (m->wrap_type[w] != mjWRAP_JOINT) {
        return "the tendon must be a fixed tendon (joint coefficients only)";
      }
    }
    return NULL;
  }
  return "the transmission must be a fixed tendon or a slide/hinge joint";
}

// 1 if the transmission length of actuator i is linear in qpos (a slide/hinge joint or
// a fixed tendon): length_now gives it exactly at the new qpos
static int linear_transmission(const mjModel* m, int i) {
  if (m->actuator_trntype[i] == mjTRN_JOINT) {
    return 1;
  }
  if (m->actuator_trntype[i] != mjTRN_TENDON) {
    return 0;
  }
  int id = m->actuator_trnid[2 * i];
  int adr = m->tendon_adr[id], num = m->tendon_num[id];
  for (int w = adr; w < adr + num; w++) {
    if (m->wrap_type[w] != mjWRAP_JOINT) {
      return 0;
    }
  }
  return 1;
}

// tol of law_force at rate v on a transmission (linear: linear_transmission; see there)
static double loading_tolerance(const mjModel* m, int linear, double v) {
  return v > 0.0 && !linear ? m->opt.timestep * v : 0.0;
}

// transmission length of actuator i after the step for a transmission that is not linear
// in qpos (spatial tendon, site): first order, x0 + h * (moment at the step's start) .
// (new qvel), the displacement semi-implicit Euler gives to first order
static double length_first_order(const mjModel* m, const mjData* d, int i, double x0) {
  int out = m->actuator_outadr[i];
  int adr = d->moment_rowadr[out], nnz = d->moment_rownnz[out];
  double rate = 0;
  for (int j = adr; j < adr + nnz; j++) {
    rate += d->actuator_moment[j] * d->qvel[d->moment_colind[j]];
  }
  return x0 + m->opt.timestep * rate;
}

// transmission length of actuator i at the current qpos, as mj_tendon and
// mj_transmission compute it
static double length_now(const mjModel* m, const mjData* d, int i) {
  int id = m->actuator_trnid[2 * i];
  double gear = m->actuator_gear[6 * m->actuator_outadr[i]];
  if (m->actuator_trntype[i] == mjTRN_JOINT) {
    return d->qpos[m->jnt_qposadr[id]] * gear;
  }
  double len = 0;
  int adr = m->tendon_adr[id], num = m->tendon_num[id];
  for (int w = adr; w < adr + num; w++) {
    len += m->wrap_prm[w] * d->qpos[m->jnt_qposadr[m->wrap_objid[w]]];
  }
  return len * gear;
}

//---------------------------------- plugin callbacks --------------------------------------------

static int element_nstate(const mjModel* m, int instance) {
  return NSTATE;
}

static int element_init(const mjModel* m, mjData* d, int instance) {
  d->plugin_data[instance] = 0;
  char msg[1400];
  int act, num, pnum;
  if (verify(m, instance, &act, &num, &pnum, msg, sizeof(msg))) {
    mju_warning(PLUGIN_NAME ": %s", msg);
    return -1;
  }
  Cache* c = (Cache*)malloc(sizeof(Cache));
  if (!c) {
    mju_warning(PLUGIN_NAME ": out of memory");
    return -1;
  }
  c->m = m;
  c->act = act;
  c->num = num;
  c->pnum = pnum;
  c->linear = linear_transmission(m, act);
  c->plinear = pnum >= 0 ? linear_transmission(m, (int)m->numeric_data[m->numeric_adr[num] + 1])
                         : 0;
  d->plugin_data[instance] = (uintptr_t)c;
  return 0;
}

static void element_destroy(mjData* d, int instance) {
  free((void*)d->plugin_data[instance]);
  d->plugin_data[instance] = 0;
}

static void element_copy(mjData* dest, const mjModel* m, const mjData* src, int instance) {
  const Cache* from = (const Cache*)src->plugin_data[instance];
  Cache* c = (Cache*)malloc(sizeof(Cache));
  if (c && from) {
    *c = *from;
  } else if (c) {
    c->m = NULL;  // verified on first use
    c->act = c->num = c->pnum = -1;
    c->linear = c->plinear = 0;
  }
  dest->plugin_data[instance] = (uintptr_t)c;
}

static void element_reset(const mjModel* m, mjtNum* plugin_state, void* plugin_data,
                          int instance) {
  for (int j = 0; j < NSTATE; j++) {
    plugin_state[j] = 0;
  }
}

// the uniform inertial field of a pulse_field law: qfrc_passive += a(t) M J_com^T dir,
// J_com the Jacobian of the whole model's centre of mass and M its mass (the force
// m_b a(t) dir on every body's centre of mass)
static void pulse_field(const mjModel* m, mjData* d, const mjtNum* p) {
  double a = pulse_accel(p + 2, d->time);
  if (a == 0.0) {
    return;
  }
  int nv = m->nv;
  mj_markStack(d);
  mjtNum* jac = mj_stackAllocNum(d, 3 * nv);
  mj_jacSubtreeCom(m, d, jac, 0);
  double scale = a * m->body_subtreemass[0];
  for (int j = 0; j < nv; j++) {
    d->qfrc_passive[j] += scale * (p[1] * jac[j] + p[2] * jac[nv + j] + p[3] * jac[2 * nv + j]);
  }
  mj_freeStack(d);
}

static void element_compute(const mjModel* m, mjData* d, int instance, int capability_bit) {
  if (!(capability_bit & (mjPLUGIN_ACTUATOR | mjPLUGIN_PASSIVE))) {
    return;
  }
  int i;
  const mjtNum* p = instance_params(m, d, instance, &i);
  if (!p) {
    return;
  }
  if ((int)p[0] == PULSE_FIELD) {
    if (capability_bit & mjPLUGIN_PASSIVE) {
      pulse_field(m, d, p);
    }
    if (capability_bit & mjPLUGIN_ACTUATOR) {  // its actuator (gear 0) shows a(t)
      d->actuator_force[m->actuator_outadr[i]] = pulse_accel(p + 2, d->time);
    }
    return;
  }
  if (!(capability_bit & mjPLUGIN_ACTUATOR)) {
    return;
  }
  int out = m->actuator_outadr[i];
  if ((int)p[0] == FRICTION) {
    // the partner's contact force at this state, as its own compute evaluates it
    const Cache* c = (const Cache*)d->plugin_data[instance];
    int pa = (int)p[1], pinst = m->actuator_plugin[pa], pout = m->actuator_outadr[pa];
    const mjtNum* pp = m->numeric_data + m->numeric_adr[c->pnum];
    double vn = d->actuator_velocity[pout];
    double fn = law_force(pp, d->actuator_length[pout], vn,
                          d->plugin_state + m->plugin_stateadr[pinst], d->time,
                          loading_tolerance(m, c->plinear, vn));
    double w = p[2] >= 0 ? d->actuator_velocity[m->actuator_outadr[(int)p[2]]] : 0.0;
    d->actuator_force[out] = -friction_force(p, fn, d->actuator_velocity[out], w);
    return;
  }
  const mjtNum* state = d->plugin_state + m->plugin_stateadr[instance];
  double v = d->actuator_velocity[out];
  const Cache* cache = (const Cache*)d->plugin_data[instance];
  double f = law_force(p, d->actuator_length[out], v, state, d->time,
                       loading_tolerance(m, cache->linear, v));
  d->actuator_force[out] = (int)p[0] == PULSE ? f : -f;
}

static void element_advance(const mjModel* m, mjData* d, int instance) {
  int i;
  const mjtNum* p = instance_params(m, d, instance, &i);
  if (!p) {
    return;
  }
  int kind = (int)p[0];
  if (kind == KELVIN_CONTACT || kind == PULSE || kind == FRICTION || kind == PULSE_FIELD) {
    return;  // stateless
  }
  double x0 = d->actuator_length[m->actuator_outadr[i]];
  const Cache* cache = (const Cache*)d->plugin_data[instance];
  double x1 = cache->linear ? length_now(m, d, i) : length_first_order(m, d, i, x0);
  law_advance(p, x0, x1, m->opt.timestep, d->time, d->plugin_state + m->plugin_stateadr[instance]);
}

mjPLUGIN_LIB_INIT(mjcrash_element) {
  mjpPlugin plugin;
  mjp_defaultPlugin(&plugin);
  plugin.name = PLUGIN_NAME;
  plugin.capabilityflags |= mjPLUGIN_ACTUATOR;
  plugin.nattribute = 0;
  plugin.attributes = NULL;
  plugin.nstate = element_nstate;
  plugin.init = element_init;
  plugin.destroy = element_destroy;
  plugin.copy = element_copy;
  plugin.reset = element_reset;
  plugin.compute = element_compute;
  plugin.advance = element_advance;
  mjp_registerPlugin(&plugin);
  plugin.name = FIELD_PLUGIN_NAME;
  plugin.capabilityflags |= mjPLUGIN_PASSIVE;
  mjp_registerPlugin(&plugin);
}
