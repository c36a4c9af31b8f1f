/* Planar fast path of the order-n passes (internal; see ordern_planar.c). */
#ifndef BD_ORDERN_PLANAR_H
#define BD_ORDERN_PLANAR_H
#include "boomdyn.h"
int bd_planar_accel(const bd_model *m, bd_work *ws, const bd_instant *in, const double *q, const double *u,
                    const double *armature, double *udot);
int bd_planar_factor(const bd_model *m, bd_work *ws, const bd_instant *in, const double *q, const double *armature);
void bd_planar_solve(const bd_model *m, bd_work *ws, int N, const double *tau, double *x);
#endif
