/* A sample boomdyn controller for a free base (docs/theory.md 13.10): a
 * spin-rate hold.  B's reaction wheels or thrusters give a torque on B about
 * b3 proportional to the spin's error,
 *
 *   T3 = T0 - k_w (w_B . b3 - w_set),   |T3| <= T_max (T_max 0: no limit),
 *
 * and (spatial) a rate damper on the transverse rates, T1,2 = -k_t w1,2.
 * With k_w = 0 it is a constant torque T0 about b3.  Built by `make` as
 * build/examples/libspinhold.so; a case with base.dynamics: free uses it with
 *
 *   control:
 *     plugin: {path: build/examples/libspinhold.so, symbol: spin_hold,
 *              params: [w_set, k_w, T_max, T0, k_t]}
 *
 * (T0 and k_t may be left out: 0).  Pure function of the view: boomdyn calls
 * it at every right-hand side. */
#include <stdio.h>

#include "boomdyn.h"

BD_PLUGIN_ABI_EXPORT; /* the plugin interface this library was built for */

int spin_hold(const bd_control_view *v, bd_control_cmd *cmd) {
  if (!v->free_base) {
    snprintf(cmd->message, sizeof cmd->message, "spin_hold commands B's torque: it needs base.dynamics: free");
    return 1;
  }
  if (v->nparam < 3) {
    snprintf(cmd->message, sizeof cmd->message, "expected 3 to 5 params [w_set, k_w, T_max, T0, k_t], got %d",
             v->nparam);
    return 1;
  }
  const double *p = v->param;
  double wset = p[0], kw = p[1], tmax = p[2], t0 = v->nparam > 3 ? p[3] : 0, kt = v->nparam > 4 ? p[4] : 0;
  double T3 = t0 - kw * (v->w[2] - wset);
  if (tmax > 0 && T3 > tmax) T3 = tmax;
  if (tmax > 0 && T3 < -tmax) T3 = -tmax;
  cmd->base_torque[0] = -kt * v->w[0];
  cmd->base_torque[1] = -kt * v->w[1];
  cmd->base_torque[2] = T3;
  return 0;
}
