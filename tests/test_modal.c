/* The modal model (docs/theory.md 11) against its definition, by an
 * independent route: the z'' that bd_modal_accel returns must satisfy Kane's
 * equations  int (dV/dz'_i) . (a - g) dm + d U / d z_i - F_i = 0  where the
 * inertial acceleration a of every material point (and the angular
 * acceleration of every section) is a finite difference in time of its
 * position in N along its own path x(t) = x0 + l(t) - l(t0), with
 * z(t) = z0 + z'0 (t - t0) + z''0 (t - t0)^2 / 2.  That tests the dl/dt terms of
 * the time-varying shape functions, the base-motion forcing and the tip body,
 * none of which this file forms.  U's gradient is a central difference of
 * the strain energy; the integrals are composite Simpson on 400 intervals. */
#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "boomdyn.h"
#include "testutil.h"

#define NSIMP 400
#define TOL_KANE 1e-7 /* |residual| / (largest inertia or elastic term) */

typedef struct {
  const bd_model *m;
  int n, nz, shear;
  double l0, t0, x0;      /* material point: axial coordinate at t0 */
  double z0[16], zd0[16], zdd0[16];
  double muI;
} ctx;

static double len(const bd_model *m, double t) {
  double l;
  bd_deploy_length(m, t, &l, NULL, NULL);
  return l;
}

/* v and alpha at xi, length l, coordinates z (docs: Eqs. 17a, 17b; the
 * Euler-Bernoulli variant v = sum xi^(i+1) q_i, alpha = v_x) */
static void fields(const ctx *c, double xi, double l, const double *z, double *v, double *al) {
  *v = *al = 0;
  for (int i = 0; i < c->n; i++) {
    if (c->shear) {
      *v += pow(xi, i + 1) * z[i];
      *al += pow(xi, i + 1) * z[c->n + i];
    } else {
      *v += pow(xi, i + 2) * z[i];
      *al += (i + 2) * pow(xi, i + 1) * z[i] / l;
    }
  }
}

/* partial velocities of coordinate j at xi: transverse, and of the section rotation */
static void partials(const ctx *c, int j, double xi, double l, double *pv, double *pa) {
  *pv = *pa = 0;
  if (c->shear) {
    if (j < c->n) *pv = pow(xi, j + 1);
    else *pa = pow(xi, j - c->n + 1);
  } else {
    *pv = pow(xi, j + 2);
    *pa = (j + 2) * pow(xi, j + 1) / l;
  }
}

/* position in N (x, y) and absolute section angle of the material point x0 at time t */
static void point(const ctx *c, double t, double *X, double *Y, double *ang) {
  const bd_model *m = c->m;
  double l = len(m, t), x = c->x0 + l - c->l0, z[16], dt = t - c->t0;
  for (int i = 0; i < c->nz; i++) z[i] = c->z0[i] + c->zd0[i] * dt + 0.5 * c->zdd0[i] * dt * dt;
  double v, al;
  fields(c, x / l, l, z, &v, &al);
  double C[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  if (m->rot.kind != BD_ROT_NONE) ck_assert(bd_base_attitude(m, t, C) == 0);
  double rO[2] = {0, 0};
  if (m->trans.kind == BD_TRANS_SINE) { /* no rotation with translation here: N = B */
    double s = m->trans.amplitude * sin(2 * M_PI * m->trans.frequency * t + m->trans.phase);
    rO[0] = s * m->trans.direction[0];
    rO[1] = s * m->trans.direction[1];
  }
  *X = rO[0] + C[0] * x + C[1] * v;
  *Y = rO[1] + C[3] * x + C[4] * v;
  *ang = atan2(C[3], C[0]) + al;
}

/* second time derivative, 5-point stencil */
static void accel_fd(ctx *c, double x0, double *a2, double *aang) {
  const double h = 1e-2, w[5] = {-1, 16, -30, 16, -1};
  double ax = 0, ay = 0, aa = 0;
  c->x0 = x0;
  for (int k = 0; k < 5; k++) {
    double X, Y, A;
    point(c, c->t0 + (k - 2) * h, &X, &Y, &A);
    ax += w[k] * X;
    ay += w[k] * Y;
    aa += w[k] * A;
  }
  ax /= 12 * h * h;
  ay /= 12 * h * h;
  *aang = aa / (12 * h * h);
  double C[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  if (c->m->rot.kind != BD_ROT_NONE) bd_base_attitude(c->m, c->t0, C);
  *a2 = C[1] * ax + C[4] * ay; /* b2 component: (C^T a)_2 */
}

static double strain(const ctx *c, const double *z) {
  const bd_model *m = c->m;
  double l = c->l0, U = 0, kGA = c->shear ? 1.0 / m->shear_flex : 0;
  for (int k = 0; k <= NSIMP; k++) {
    double xi = (double)k / NSIMP, wk = (k == 0 || k == NSIMP) ? 1 : (k % 2 ? 4 : 2);
    double vx = 0, al = 0, alx = 0;
    for (int i = 0; i < c->n; i++) {
      if (c->shear) {
        vx += (i + 1) * pow(xi, i) * z[i] / l;
        al += pow(xi, i + 1) * z[c->n + i];
        alx += (i + 1) * pow(xi, i) * z[c->n + i] / l;
      } else {
        alx += (i + 2) * (i + 1) * pow(xi, i) * z[i] / (l * l);
      }
    }
    U += wk / (3.0 * NSIMP) * l * (0.5 * m->EI * alx * alx + 0.5 * kGA * (vx - al) * (vx - al));
  }
  return U;
}

static double kane_residual(const bd_model *m, double t0, unsigned seed) {
  char err[256];
  bd_modal *md = bd_modal_alloc(m, err, sizeof err);
  ck_assert_msg(md != NULL, "%s", err);
  ctx c;
  memset(&c, 0, sizeof c);
  c.m = m;
  c.n = m->modes;
  c.shear = m->shear_flex > 0;
  c.nz = bd_modal_nz(md);
  c.t0 = t0;
  c.l0 = len(m, t0);
  c.muI = m->A_section > 0 ? m->rho * m->I_section / m->A_section : 0;
  tu_rng r = {seed};
  for (int i = 0; i < c.nz; i++) { c.z0[i] = tu_range(&r, -0.02, 0.02); c.zd0[i] = tu_range(&r, -0.05, 0.05); }
  bd_modal_instant mi;
  bd_modal_instant_at(m, t0, +1, &mi);
  ck_assert_int_eq(bd_modal_accel(md, &mi, c.z0, c.zd0, c.zdd0), 0);
  double Mt = m->tip_mass, Jt = m->tip_inertia[2], Ft = m->force[1], g2 = mi.g[1];
  double worst = 0;
  for (int i = 0; i < c.nz; i++) {
    double inert = 0, scale = 0;
    for (int k = 0; k <= NSIMP; k++) {
      double xi = (double)k / NSIMP, wk = (k == 0 || k == NSIMP) ? 1 : (k % 2 ? 4 : 2), a2, aa, pv, pa;
      accel_fd(&c, xi * c.l0, &a2, &aa);
      partials(&c, i, xi, c.l0, &pv, &pa);
      double dm = wk / (3.0 * NSIMP) * c.l0;
      double term = dm * (m->rho * pv * (a2 - g2) + c.muI * pa * aa);
      inert += term;
      scale += fabs(term);
      if (k == NSIMP) { inert += Mt * pv * (a2 - g2) + Jt * pa * aa - Ft * pv; scale += fabs(Mt * pv * a2) + fabs(Jt * pa * aa); }
    }
    double zp[16], zm[16], h = 1e-3;
    memcpy(zp, c.z0, sizeof zp);
    memcpy(zm, c.z0, sizeof zm);
    zp[i] += h;
    zm[i] -= h;
    double dU = (strain(&c, zp) - strain(&c, zm)) / (2 * h);
    double res = fabs(inert + dU) / (scale + fabs(dU));
    if (res > worst) worst = res;
  }
  bd_modal_free(md);
  return worst;
}

static bd_model *compile(bd_spec *s) {
  char err[256];
  bd_model *m = bd_model_compile(s, err, sizeof err);
  ck_assert_msg(m != NULL, "%s", err);
  bd_spec_free(s);
  return m;
}

static void base_spec(bd_spec *s) {
  bd_spec_init(s);
  s->kind = BD_BEAM_PLANAR;
  s->beam.L = 0.1;
  s->beam.rho = 0.5;
  s->beam.EI = 50;
  s->beam.tip_mass = 0.5;
  for (int i = 0; i < 3; i++) s->beam.tip_inertia[i] = 0.02;
  s->beam.tip_force[1] = 0.3;
  s->beam.modes = 3;
}

/* Euler-Bernoulli; Eq. 20 extrusion (l'' != 0); a spin-up ramp (w, alpha_B != 0) */
START_TEST(kane_euler_bernoulli_spinning_extrusion) {
  bd_spec s;
  base_spec(&s);
  s.deploy.law = BD_DEPLOY_EQ20;
  s.deploy.start_length = 1.0;
  s.deploy.final_length = 3.0;
  s.deploy.v_max = 0.2;
  s.deploy.t_max = 20;
  s.rot.kind = BD_ROT_SPINUP;
  s.rot.omega0 = 0.5;
  s.rot.omega1 = 1.5;
  s.rot.t0 = 0;
  s.rot.t1 = 30;
  bd_model *m = compile(&s);
  for (int k = 0; k < 3; k++) {
    double t0 = 2.0 + 4.0 * k, res = kane_residual(m, t0, 11u + (unsigned)k);
    printf("modal Kane residual, Euler-Bernoulli, Eq. 20 extrusion under spin-up, t = %g s: %.2e\n", t0, res);
    ck_assert_msg(res < TOL_KANE, "residual %.3e at t = %g", res, t0);
  }
  bd_model_free(m);
}
END_TEST

/* Timoshenko (shear, rotary inertia of the section); constant-rate extrusion;
 * the base translating obliquely (axial and transverse) */
START_TEST(kane_timoshenko_translating_base) {
  bd_spec s;
  base_spec(&s);
  s.beam.section = BD_SECTION_SOLID;
  s.beam.diameter = 0.05;
  s.beam.kappa = 0.8;
  s.beam.G = 2000;
  s.beam.area = 1;
  s.beam.root_paper = 1; /* the chain's root with shear: Eq. 18 (the modal model has its own) */
  s.deploy.law = BD_DEPLOY_CONSTANT;
  s.deploy.speed = 0.1;
  s.deploy.start_length = 1.0;
  s.deploy.final_length = 3.0;
  s.trans.kind = BD_TRANS_SINE;
  s.trans.direction[0] = 0.6;
  s.trans.direction[1] = 0.8;
  s.trans.amplitude = 0.01;
  s.trans.frequency = 0.7;
  s.trans.phase = 0.3;
  bd_model *m = compile(&s);
  for (int k = 0; k < 3; k++) {
    double t0 = 1.0 + 5.0 * k, res = kane_residual(m, t0, 23u + (unsigned)k);
    printf("modal Kane residual, Timoshenko, constant-rate extrusion, translating base, t = %g s: %.2e\n", t0, res);
    ck_assert_msg(res < TOL_KANE, "residual %.3e at t = %g", res, t0);
  }
  bd_model_free(m);
}
END_TEST

/* the model refuses what it does not describe */
START_TEST(refuses_outside_the_model) {
  bd_spec s;
  base_spec(&s);
  s.kind = BD_BEAM_SPATIAL;
  s.beam.links = 5;
  bd_model *m = compile(&s);
  char err[256];
  ck_assert(bd_modal_alloc(m, err, sizeof err) == NULL);
  ck_assert(strstr(err, "planar") != NULL);
  bd_model_free(m);
  base_spec(&s);
  s.beam.links = 5;
  s.beam.kappa = 1;
  s.beam.G = 1e3;
  s.beam.area = 1; /* shear without a section: no rotary inertia */
  m = compile(&s);
  ck_assert(bd_modal_alloc(m, err, sizeof err) == NULL);
  ck_assert(strstr(err, "section") != NULL);
  bd_model_free(m);
}
END_TEST

int main(void) {
  Suite *s = suite_create("modal");
  TCase *tc = tcase_create("kane");
  tcase_set_timeout(tc, 120);
  tcase_add_test(tc, kane_euler_bernoulli_spinning_extrusion);
  tcase_add_test(tc, kane_timoshenko_translating_base);
  tcase_add_test(tc, refuses_outside_the_model);
  suite_add_tcase(s, tc);
  SRunner *sr = srunner_create(s);
  srunner_run_all(sr, CK_NORMAL);
  int nf = srunner_ntests_failed(sr);
  srunner_free(sr);
  return nf != 0;
}
