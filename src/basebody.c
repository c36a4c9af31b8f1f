/* A free base's rigid body (base.dynamics: free; docs/theory.md 13.1): its
 * compile and checks, its mass as material leaves or returns at O, its
 * first moment and inertia about O, its applied loads.  Calls nothing of the
 * project's: the model, the dense judge and freebase.c use it. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "boomdyn.h"
#include "linalg.h"

static int copy_table(int n, const double *t, const double *v, double **tt, double **vv) {
  if (n <= 0) return 0;
  *tt = malloc((size_t)n * sizeof(double));
  *vv = malloc(3 * (size_t)n * sizeof(double));
  if (!*tt || !*vv) return -1;
  memcpy(*tt, t, (size_t)n * sizeof(double));
  memcpy(*vv, v, 3 * (size_t)n * sizeof(double));
  return 0;
}

int bd_freebase_compile(bd_model *m, const bd_spec *s, char *err, size_t errlen) {
  const bd_base_free_spec *f = &s->free_base;
  m->fb = *f;
  m->fb.force_t = m->fb.force_v = m->fb.torque_t = m->fb.torque_v = NULL;
  if (copy_table(f->nforce, f->force_t, f->force_v, &m->fb.force_t, &m->fb.force_v) ||
      copy_table(f->ntorque, f->torque_t, f->torque_v, &m->fb.torque_t, &m->fb.torque_v)) {
    snprintf(err, errlen, "out of memory");
    return -1;
  }
  m->nbase = m->kind == BD_BEAM_PLANAR ? 6 : 13;
  /* the general passes: they leave Z_k, 1/m_kk, f_k, the rotations and the
   * root body's P, X (bd_work.root_P) that the base's solve and outward pass
   * read; the planar and body-axis passes keep records of their own */
  m->force_general = 1;
  const char *why = NULL;
  if (s->rot.kind != BD_ROT_NONE || s->trans.kind != BD_TRANS_NONE)
    why = "base.rotation: a free base moves as the beam and its loads make it (give base.initial.omega)";
  else if (m->gravity_on) why = "gravity: not with a free base (a uniform field does not deform a free system)";
  else if (m->feedback) /* the laws' instant is a prescribed base's (control.c); docs/theory.md 13.10 */
    why = "deployment.law feedback: not with a free base yet (the l'' laws and a plugin's l'' run on a prescribed "
          "base's motion; on a free base a control.plugin commands B's torque and force, the deployment prescribed)";
  else if (s->control.thruster)
    why = "control.thruster: not with a free base yet (the thruster's law runs on a prescribed base's motion; on a "
          "free base a control.plugin commands B's torque and force)";
  else if (m->deploying && !m->smooth)
    why = "beam.root_segment: a free base needs the smooth root (paper: mass appears at A at each event)";
  else if (m->deploying && !m->distributed)
    why = "beam.mass_model: a free base needs distributed mass (lumped: OA's rod becomes a particle at an event)";
  else if (!(f->mass > 0)) why = "base.mass: expected a number > 0 with base.dynamics: free";
  if (!why && m->smooth) {
    double lmax = fmax(m->dep.start_length, m->dep.final_length);
    if (!(f->mass - m->rho * (lmax - m->dep.start_length) > 0))
      why = "base.mass: must exceed the mass of the beam it extrudes (rho (final_length - start_length))";
  }
  if (!why) { /* the inertia about the mass centre: symmetric positive definite */
    const double *I = f->inertia;
    double d1 = I[0], d2 = I[0] * I[4] - I[1] * I[3];
    double d3 = I[0] * (I[4] * I[8] - I[5] * I[7]) - I[1] * (I[3] * I[8] - I[5] * I[6]) + I[2] * (I[3] * I[7] - I[4] * I[6]);
    if (!(d1 > 0 && d2 > 0 && d3 > 0) || I[1] != I[3] || I[2] != I[6] || I[5] != I[7])
      why = "base.inertia: expected a symmetric positive definite inertia with base.dynamics: free";
  }
  if (why) { snprintf(err, errlen, "%s", why); return -1; }
  return 0;
}

double bd_freebase_mass(const bd_model *m, const bd_instant *in) {
  if (!m->smooth) return m->fb.mass;
  return m->fb.mass - m->rho * (in->n * m->L + in->d - m->dep.start_length);
}

/* piecewise linear in t, held outside the samples */
static void table3(int n, const double *tt, const double *v, double t, double *out) {
  if (t <= tt[0]) { v3_copy(out, v); return; }
  if (t >= tt[n - 1]) { v3_copy(out, v + 3 * (n - 1)); return; }
  int i = 0;
  while (i + 1 < n && tt[i + 1] <= t) i++;
  double s = (t - tt[i]) / (tt[i + 1] - tt[i]);
  for (int c = 0; c < 3; c++) out[c] = v[3 * i + c] + s * (v[3 * (i + 1) + c] - v[3 * i + c]);
}

void bd_freebase_load(const bd_model *m, double t, double F[3], double T[3]) {
  const bd_base_free_spec *f = &m->fb;
  if (f->nforce > 0) table3(f->nforce, f->force_t, f->force_v, t, F);
  else v3_copy(F, f->force);
  if (f->ntorque > 0) table3(f->ntorque, f->torque_t, f->torque_v, t, T);
  else v3_copy(T, f->torque);
}

/* B's first moment s = M c and inertia J about O (its stowed material sits at O) */
void bd_freebase_moments(const bd_model *m, double s[3], double J[9]) {
  const double M = m->fb.mass, *c = m->fb.com;
  double cc = v3_dot(c, c);
  for (int i = 0; i < 3; i++) {
    s[i] = M * c[i];
    for (int j = 0; j < 3; j++) J[3 * i + j] = m->fb.inertia[3 * i + j] + M * ((i == j ? cc : 0.0) - c[i] * c[j]);
  }
}

