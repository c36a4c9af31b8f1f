/* The run of a tree (bd_tree_run, docs/theory.md 13.9): several booms on
 * one B under CVODE with every boom's link events.  Torque-free momenta
 * through the events, the rigid-boom limit (spin = H / I(t)), the heavy-base
 * limit against a prescribed B, a symmetric pair, one boom against bd_run's
 * free base, the files, and the failures. */
#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "boomdyn.h"
#include "testutil.h"

/* ---- building trees ---- */

typedef struct boom_def {
  bd_kind kind;
  double L, rho, EI, tip;  /* m, kg/m, N m^2, tip mass kg */
  int law;                 /* 0 fixed length (links), +1 extrusion, -1 retraction */
  int links;
  double l0, l1, speed;    /* m, m, m/s */
  double angle;            /* the boom's frame: turned by angle about b3 (planar) or about axis */
  double axis[3];
  double o[3];             /* exit from O, B basis */
} boom_def;

typedef struct tree_case {
  int K, free, planar;
  boom_def b[BD_TREE_MAX];
  double mass, inertia[9], com[3];
  double w0[3], v0[3];     /* a free B's initial rates (B basis) */
  double rot_w;            /* a prescribed B: its constant spin about b3 */
  double t_end, rtol, atol, dt;
  bd_solver_kind solver;
} tree_case;

typedef struct tree_built {
  bd_spec s[BD_TREE_MAX];
  bd_model *m[BD_TREE_MAX];
  bd_tree T;
  double xb[13];
} tree_built;

static void rot(double *R, const double *a, double q) {
  double c = cos(q), s = sin(q), v = 1 - c;
  R[0] = c + a[0] * a[0] * v;        R[1] = a[0] * a[1] * v - a[2] * s; R[2] = a[0] * a[2] * v + a[1] * s;
  R[3] = a[1] * a[0] * v + a[2] * s; R[4] = c + a[1] * a[1] * v;        R[5] = a[1] * a[2] * v - a[0] * s;
  R[6] = a[2] * a[0] * v - a[1] * s; R[7] = a[2] * a[1] * v + a[0] * s; R[8] = c + a[2] * a[2] * v;
}

static void build(const tree_case *c, tree_built *B) {
  memset(B, 0, sizeof *B);
  bd_tree *T = &B->T;
  T->K = c->K;
  T->free = c->free;
  T->planar = c->planar;
  for (int k = 0; k < c->K; k++) {
    const boom_def *d = &c->b[k];
    bd_spec *s = &B->s[k];
    bd_spec_init(s);
    s->kind = d->kind;
    s->beam.L = d->L;
    s->beam.rho = d->rho;
    s->beam.EI = d->EI;
    s->beam.tip_mass = d->tip;
    s->beam.links = d->links;
    if (d->law) {
      s->deploy.law = BD_DEPLOY_CONSTANT;
      s->deploy.speed = d->speed;
      s->deploy.retract = d->law < 0;
      s->deploy.start_length = d->l0;
      s->deploy.final_length = d->l1;
      s->beam.links = (int)ceil(fmax(d->l0, d->l1) / d->L - 1e-9);
    }
    if (!c->free && c->rot_w != 0) {
      s->rot.kind = BD_ROT_CONSTANT;
      s->rot.omega[2] = c->rot_w;
    }
    s->run.t_end = c->t_end;
    s->run.rtol = c->rtol;
    s->run.atol = c->atol;
    s->run.output_interval = c->dt;
    s->run.solver = c->solver;
    char err[256];
    B->m[k] = bd_model_compile(s, err, sizeof err);
    ck_assert_msg(B->m[k] != NULL, "compile boom %d: %s", k, err);
    B->m[k]->force_general = c->free; /* a free B takes the general passes (tree.c) */
    T->boom[k] = B->m[k];
    const double b3[3] = {0, 0, 1};
    rot(T->C[k], c->planar ? b3 : d->axis, d->angle);
    memcpy(T->o[k], d->o, sizeof d->o);
  }
  T->mass = c->mass;
  memcpy(T->inertia, c->inertia, sizeof T->inertia);
  memcpy(T->com, c->com, sizeof T->com);
  memset(T->C_NB0, 0, sizeof T->C_NB0);
  T->C_NB0[0] = T->C_NB0[4] = T->C_NB0[8] = 1;
  if (c->planar) { B->xb[3] = c->w0[2]; B->xb[4] = c->v0[0]; B->xb[5] = c->v0[1]; }
  else {
    B->xb[0] = 1;
    for (int i = 0; i < 3; i++) { B->xb[7 + i] = c->w0[i]; B->xb[10 + i] = c->v0[i]; }
  }
}

static void built_free(tree_built *B) {
  for (int k = 0; k < B->T.K; k++) {
    bd_model_free(B->m[k]);
    bd_spec_free(&B->s[k]);
  }
}

static int run_tree(const tree_case *c, bd_tree_run_opts *o, bd_tree_run_result *r) {
  tree_built B;
  build(c, &B);
  char err[256];
  ck_assert_msg(bd_tree_check(&B.T, err, sizeof err) == 0, "%s", err);
  o->xb0 = c->free ? B.xb : NULL;
  int rc = bd_tree_run(&B.T, o, r);
  built_free(&B);
  return rc;
}

/* ---- torque-free momenta through every event ---- */

static int nevents;
static void count_event(void *ctx, double t, int k, int kind, int nb, int na) {
  (void)ctx; (void)t; (void)k;
  ck_assert_int_eq(na - nb, kind);
  nevents++;
}

/* three booms on a free B: two extruding 2 -> 5 m at different rates, one
 * retracting 5 -> 2 m; B spinning and drifting, a product of inertia, its
 * mass centre off O */
static void three_booms(tree_case *c, int planar) {
  memset(c, 0, sizeof *c);
  c->K = 3;
  c->free = 1;
  c->planar = planar;
  const bd_kind kind = planar ? BD_BEAM_PLANAR : BD_BEAM_SPATIAL;
  const double sp[3] = {0.25, 0.3, 0.25}, ang[3] = {0.3, 2.4, -1.9};
  const double ax[3][3] = {{0, 0, 1}, {0.6, 0, 0.8}, {0, 0.8, -0.6}};
  for (int k = 0; k < 3; k++) {
    boom_def *d = &c->b[k];
    d->kind = kind;
    d->L = 1;
    d->rho = 0.5;
    d->EI = 300;
    d->tip = 0.1 * k;
    d->law = k == 2 ? -1 : 1;
    d->l0 = k == 2 ? 5 : 2;
    d->l1 = k == 2 ? 2 : 5;
    d->speed = sp[k];
    d->angle = ang[k];
    memcpy(d->axis, ax[k], sizeof d->axis);
    d->o[0] = 0.5 * cos(ang[k]);
    d->o[1] = 0.5 * sin(ang[k]);
    d->o[2] = planar ? 0 : 0.1 * (k - 1);
  }
  c->mass = 40;
  double I[9] = {4, 0.3, 0, 0.3, 5, 0.1, 0, 0.1, 7};
  memcpy(c->inertia, I, sizeof I);
  c->com[0] = -0.3;
  c->com[1] = 0.2;
  c->com[2] = planar ? 0 : 0.1;
  c->w0[2] = 0.5;
  c->v0[0] = 0.1;
  c->v0[1] = -0.2;
  if (!planar) { c->w0[0] = 0.04; c->w0[1] = -0.02; c->v0[2] = 0.05; }
  c->t_end = 14;
  c->rtol = 1e-10;
  c->atol = 1e-12;
  c->dt = 0.25;
  c->solver = BD_SOLVER_ADAMS;
}

START_TEST(test_treerun_torque_free_momenta) {
  for (int planar = 1; planar >= 0; planar--) {
    tree_case c;
    three_booms(&c, planar);
    bd_tree_run_opts o = {0};
    bd_tree_run_result r;
    nevents = 0;
    o.on_event = count_event;
    int rc = run_tree(&c, &o, &r);
    ck_assert_msg(rc == 0, "run: %s", r.reason);
    printf("tree run, torque-free, %s, 3 booms (2 extruding, 1 retracting), rtol 1e-10 adams: %d link events "
           "(%d + %d out, %d in), H about the mass centre %.2e, p %.2e (relative drift), spin %.4f -> %.4f rpm, "
           "energy balance %.2e; %ld steps\n", planar ? "planar" : "spatial", nevents, r.extrusions[0],
           r.extrusions[1], r.retractions[2], r.H_drift, r.p_drift, r.spin_rpm[0], r.spin_rpm[1], r.energy_balance,
           r.steps);
    ck_assert_int_eq(r.extrusions[0], 3);
    ck_assert_int_eq(r.extrusions[1], 3);
    ck_assert_int_eq(r.retractions[2], 2);
    ck_assert_int_eq(r.n_final[0], 5);
    ck_assert_int_eq(r.n_final[2], 2);
    ck_assert_msg(r.H_drift <= 1e-9 && r.p_drift <= 1e-9, "H drift %.3g, p drift %.3g", r.H_drift, r.p_drift);
    ck_assert_msg(r.energy_balance <= 1e-6, "energy balance %.3g", r.energy_balance);
  }
}
END_TEST

int main(void) {
  Suite *s = suite_create("treerun");
  TCase *tc = tcase_create("core");
  tcase_set_timeout(tc, 300);
  tcase_add_test(tc, test_treerun_torque_free_momenta);
  suite_add_tcase(s, tc);
  SRunner *sr = srunner_create(s);
  srunner_run_all(sr, CK_NORMAL);
  int nf = srunner_ntests_failed(sr);
  srunner_free(sr);
  return nf ? 1 : 0;
}
