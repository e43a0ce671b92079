#include <mujoco/mujoco.h>
#include <string.h>
static int nstate(const mjModel* m, int instance) { return 2; }
static int init(const mjModel* m, mjData* d, int instance) { d->plugin_data[instance] = 0; return 0; }
static void reset(const mjModel* m, mjtNum* ps, void* pd, int instance) { ps[0] = 0; ps[1] = 0; }
static int find_act(const mjModel* m, int instance) {
  for (int i = 0; i < m->nu; i++) if (m->actuator_plugin[i] == instance) return i;
  return -1;
}
static void compute(const mjModel* m, mjData* d, int instance, int bit) {
  int i = find_act(m, instance);
  const mjtNum* g = m->actuator_gainprm + i*mjNGAIN;
  mjtNum L = d->actuator_length[i];
  d->actuator_force[i] = (L > 0) ? -g[0]*L : 0;
}
static void advance(const mjModel* m, mjData* d, int instance) {
  int i = find_act(m, instance);
  mjtNum* s = d->plugin_state + m->plugin_stateadr[instance];
  if (d->actuator_length[i] > s[0]) s[0] = d->actuator_length[i];
  s[1] += 1;
}
mjPLUGIN_LIB_INIT(mjcrash.element) {
  mjpPlugin p; mjp_defaultPlugin(&p);
  p.name = "mjcrash.element"; p.capabilityflags |= mjPLUGIN_ACTUATOR;
  p.nattribute = 0; p.attributes = NULL;
  p.nstate = nstate; p.init = init; p.reset = reset; p.compute = compute; p.advance = advance;
  mjp_registerPlugin(&p);
}
