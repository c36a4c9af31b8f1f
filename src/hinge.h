/* The hinge torque i applies on k (docs/theory.md 1.2), inline for the
 * order-n passes (internal; bd_hinge_torque in model.c is this): a call in
 * the backward pass made the compiler spill its whole state every link. */
#ifndef BD_HINGE_H
#define BD_HINGE_H
#include "boomdyn.h"
static inline double hinge_torque(const bd_model *m, const bd_instant *in, int k, double q, double u) {
  double kk = bd_joint_stiffness(m, in, k);
  return -kk * (q - m->rest[k]) - (m->damp[k] + m->beta * kk) * u;
}
#endif
