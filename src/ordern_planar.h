/* Planar fast path of the order-n passes (internal; see ordern_planar.c). */
#ifndef BD_ORDERN_PLANAR_H
#define BD_ORDERN_PLANAR_H
#include "boomdyn.h"
/* doubles per body in bd_work.pl (ordern_planar.c) */
#define BD_PL 8
/* the instant is in plane for the planar passes: w_B, alpha_B along b3, a_A,
 * g and any tip thrust in the b1-b2 plane, a model without out-of-plane loads */
int bd_planar_inplane(const bd_model *m, const bd_instant *in);
int bd_planar_accel(const bd_model *m, bd_work *ws, const bd_instant *in, const double *q, const double *u,
                    const double *armature, double *udot);
int bd_planar_factor(const bd_model *m, bd_work *ws, const bd_instant *in, const double *q, const double *armature);
void bd_planar_solve(const bd_model *m, bd_work *ws, int N, const double *tau, double *x);
#endif
