/* Order-n accelerations for chains of body-axis hinges (internal; see ordern_axis.c). */
#ifndef BD_ORDERN_AXIS_H
#define BD_ORDERN_AXIS_H
#include "boomdyn.h"
/* doubles per body in bd_work.rec (ordern_axis.c; the planar passes use BD_PL of them) */
#define BD_REC 12
int bd_axis_accel(const bd_model *m, bd_work *ws, const bd_instant *in, const double *q, const double *u,
                  const double *armature, double *udot);
#endif
