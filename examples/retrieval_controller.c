/* A sample boomdyn controller (issue 13; docs/theory.md 12.4): retrieval at a
 * limited rate toward a target length, a tip thruster's PD law with
 * saturation, and a tension ceiling that uses the affine axial force the
 * view gives.  Built by `make` as build/examples/libretrieval.so; a case uses it with
 *
 *   control:
 *     plugin: {path: build/examples/libretrieval.so, symbol: retrieval_control,
 *              params: [target, k_l, k_v, v_max, a_max, kp, kd, F_max, T_max]}
 *
 * With T_max = 0 it is the built-in `control.deployment` rate law plus
 * `control.thruster` (tests/regress/control.sh checks that the two runs agree).
 * Pure function of the view: boomdyn calls it at every right-hand side. */
#include <math.h>
#include <stdio.h>

#include "boomdyn.h"

static double clamp(double x, double lo, double hi) { return x < lo ? lo : x > hi ? hi : x; }

BD_PLUGIN_ABI_EXPORT; /* the plugin interface this library was built for */

int retrieval_control(const bd_control_view *v, bd_control_cmd *cmd) {
  if (v->nparam < 8) {
    snprintf(cmd->message, sizeof cmd->message, "expected 8 or 9 params, got %d", v->nparam);
    return 1;
  }
  const double *p = v->param;
  double target = p[0], kl = p[1], kv = p[2], vmax = p[3], amax = p[4], kp = p[5], kd = p[6], fmax = p[7];
  double tmax = v->nparam > 8 ? p[8] : 0;
  /* l'' = k_v (v_cmd - l'), v_cmd = -k_l (l - target) within +-v_max, |l''| <= a_max */
  double vc = -kl * (v->l - target);
  if (vmax > 0) vc = clamp(vc, -vmax, vmax);
  double a = kv * (vc - v->ld);
  if (amax > 0) a = clamp(a, -amax, amax);
  /* a tension ceiling: T = -(axial0 + axial_per_ldd l'') <= T_max */
  if (tmax > 0 && v->axial_per_ldd != 0) {
    double T = -(v->axial0 + v->axial_per_ldd * a);
    if (T > tmax) a = -(tmax + v->axial0) / v->axial_per_ldd;
  }
  cmd->ldd = a;
  /* the thruster: PD on the tip's motion transverse to the axis b1 */
  double f[3] = {0, 0.0 - kp * v->tip[1] - kd * v->tip_vel[1], 0.0 - kp * v->tip[2] - kd * v->tip_vel[2]};
  double fn = sqrt(f[1] * f[1] + f[2] * f[2]);
  if (fmax > 0 && fn > fmax)
    for (int i = 1; i < 3; i++) f[i] *= fmax / fn;
  for (int i = 0; i < 3; i++) cmd->tip_force[i] = f[i];
  return 0;
}
