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
  int law;                 /* 0 fixed length (links), +1 extrusion, -1 retraction (constant speed), 2 a
                            * smooth profile from l0 to l1 over [0, t1] (rates and accelerations 0 at both ends) */
  int links;
  double l0, l1, speed, t1; /* m, m, m/s, s */
  double angle;            /* the boom's frame: turned by angle about b3 (planar) or about axis */
  double axis[3];
  double o[3];             /* exit from O, B basis */
  int paper_root;          /* beam.root_segment paper (the smooth root otherwise) */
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
    s->beam.root_paper = d->paper_root;
    if (d->law == 2) {
      s->deploy.law = BD_DEPLOY_PROFILE;
      s->deploy.ntab = 2;
      s->deploy.tab_t = calloc(2, sizeof(double));
      s->deploy.tab_l = calloc(2, sizeof(double));
      s->deploy.tab_ld = calloc(2, sizeof(double));
      s->deploy.tab_ldd = calloc(2, sizeof(double));
      s->deploy.tab_t[1] = d->t1;
      s->deploy.tab_l[0] = d->l0;
      s->deploy.tab_l[1] = d->l1;
      s->deploy.retract = d->l1 < d->l0;
      s->deploy.start_length = d->l0;
      s->deploy.final_length = d->l1;
      s->beam.links = (int)ceil(fmax(d->l0, d->l1) / d->L - 1e-9);
    } else if (d->law) {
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
    for (int i = 0; i < 9; i++) /* a half turn exactly (sin pi is 1.2e-16) */
      if (fabs(T->C[k][i]) < 1e-15) T->C[k][i] = 0;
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

/* ---- rows kept in memory ---- */

#define MAXROWS 4096
typedef struct rows {
  int n, K, nb;            /* rows, booms, B's state components (6 planar, 13 spatial) */
  double t[MAXROWS], xb[MAXROWS][13], len[MAXROWS][BD_TREE_MAX], tip[MAXROWS][BD_TREE_MAX][3];
} rows;

static void keep_row(void *ctx, double t, const bd_obs *ob, const double *xb) {
  rows *r = ctx;
  ck_assert_int_lt(r->n, MAXROWS);
  r->t[r->n] = t;
  if (xb) memcpy(r->xb[r->n], xb, (size_t)r->nb * sizeof(double));
  for (int k = 0; k < r->K; k++) {
    r->len[r->n][k] = ob[k].length;
    memcpy(r->tip[r->n][k], ob[k].tip, sizeof ob[k].tip);
  }
  r->n++;
}

static void diag(double *I, double a, double b, double c) {
  memset(I, 0, 9 * sizeof(double));
  I[0] = a;
  I[4] = b;
  I[8] = c;
}

/* a planar boom of 1 m links, 0.5 kg/m: law 2 from l0 to l1 over [0, v] (a smooth profile), +-1 at speed v */
static void planar_boom(boom_def *d, double EI, double tip, int law, double l0, double l1, double v) {
  d->kind = BD_BEAM_PLANAR;
  d->L = 1;
  d->rho = 0.5;
  d->EI = EI;
  d->tip = tip;
  d->law = law;
  d->l0 = l0;
  d->l1 = l1;
  if (law == 2) d->t1 = v;
  else d->speed = v;
}

/* a pair of planar booms along +b1 from +o b1 and -b1 from -o b1 (a half turn), the same law */
static void pair(tree_case *c, double EI, double tip, double o) {
  memset(c, 0, sizeof *c);
  c->K = 2;
  c->free = 1;
  c->planar = 1;
  for (int k = 0; k < 2; k++) {
    boom_def *d = &c->b[k];
    planar_boom(d, EI, tip, 2, 2, 4, 20);
    d->angle = k ? M_PI : 0;
    d->o[0] = k ? -o : o;
  }
  c->mass = 50;
  diag(c->inertia, 5, 5, 8);
  c->w0[2] = 0.5;
  c->t_end = 24;
  c->rtol = 1e-10;
  c->atol = 1e-12;
  c->dt = 0.25;
}

/* The rigid-boom limit: EI = 1e9, a symmetric pair on a spinning B (its
 * mass centre at O, so the system's stays there): the spin follows
 * H / I(t), I about O of B less the material that left it at +-o, and of
 * the two straight rods from |o| to |o| + l (OA and the links: distributed
 * mass is the rod's exactly) with their tip masses. */
START_TEST(test_treerun_rigid_limit) {
  const double o = 0.5, mt = 0.5, rho = 0.5, l0 = 2;
  tree_case c;
  pair(&c, 1e9, mt, o);
  c.solver = BD_SOLVER_BDF2_PGMRES; /* order 2 (A-stable): BDF 3-5 stall on the stiff modes */
  rows *R = calloc(1, sizeof *R);
  R->K = 2;
  R->nb = 6;
  bd_tree_run_opts op = {0};
  op.on_row = keep_row;
  op.ctx = R;
  bd_tree_run_result r;
  ck_assert_msg(run_tree(&c, &op, &r) == 0, "run: %s", r.reason);
  double worst = 0, H = 0;
  for (int i = 0; i < R->n; i++) {
    double I = 8, w = R->xb[i][3];
    for (int k = 0; k < 2; k++) {
      double l = R->len[i][k], b = o + l;
      I += -rho * (l - l0) * o * o + rho * (b * b * b - o * o * o) / 3.0 + mt * b * b;
    }
    if (i == 0) H = I * w;
    worst = fmax(worst, fabs(H / I - w) / w);
  }
  printf("tree run, rigid-boom limit: H drift %.2e, p drift %.2e\n", r.H_drift, r.p_drift);
  printf("tree run, rigid-boom limit (EI 1e9, a symmetric pair 2 -> 4 m on a free B, bdf2-pgmres rtol 1e-10): spin "
         "%.6f -> %.6f rad/s, max |w - H / I(t)| / w = %.2e (%ld steps)\n", R->xb[0][3], R->xb[R->n - 1][3], worst,
         r.steps);
  ck_assert_msg(worst <= 1e-6, "rigid limit: %.3g", worst);
  ck_assert(R->xb[R->n - 1][3] < 0.6 * R->xb[0][3]);
  free(R);
}
END_TEST

/* A symmetric pair (flexible, extruding, B spinning, its mass centre at O):
 * the half turn about O maps the system onto itself, so O stays at the
 * system's mass centre and does not move. */
START_TEST(test_treerun_symmetric_pair) {
  tree_case c;
  pair(&c, 50, 0.3, 0.5);
  c.solver = BD_SOLVER_ADAMS;
  rows *R = calloc(1, sizeof *R);
  R->K = 2;
  R->nb = 6;
  bd_tree_run_opts op = {0};
  op.on_row = keep_row;
  op.ctx = R;
  bd_tree_run_result r;
  ck_assert_msg(run_tree(&c, &op, &r) == 0, "run: %s", r.reason);
  double dev = 0, tipd = 0;
  for (int i = 0; i < R->n; i++) {
    dev = fmax(dev, fmax(fabs(R->xb[i][1]), fabs(R->xb[i][2])));
    tipd = fmax(tipd, fabs(R->tip[i][0][1]));
  }
  printf("tree run, symmetric pair (EI 50, 2 -> 4 m, B spinning at 0.5 rad/s, %d extrusions each): B's mass centre "
         "moved %.2e m while the tips lag by up to %.3g m\n", r.extrusions[0], dev, tipd);
  ck_assert_int_eq(r.extrusions[0], 2);
  ck_assert_int_eq(r.extrusions[1], 2);
  ck_assert_msg(dev <= 1e-10, "B moved %.3g m", dev); /* round-off, summed over some 10^4 steps */
  ck_assert(tipd > 1e-3);
  free(R);
}
END_TEST

/* The heavy-base limit: one boom on a free B whose mass and inertia grow
 * x 1e3 .. 1e6 (its mass centre at O), against the same boom on a B that
 * spins at the prescribed constant rate: the tips' difference falls as
 * 1 / mass (slope -1 in log-log). */
START_TEST(test_treerun_heavy_base) {
  tree_case c;
  memset(&c, 0, sizeof c);
  c.K = 1;
  c.planar = 1;
  boom_def *d = &c.b[0];
  planar_boom(d, 50, 0.5, 2, 2, 3.5, 10);
  d->o[0] = 0.4;
  d->o[1] = 0.2;
  c.t_end = 12;
  c.rtol = 1e-11;
  c.atol = 1e-13;
  c.dt = 0.25;
  c.solver = BD_SOLVER_ADAMS;
  rows *P = calloc(1, sizeof *P), *F = calloc(1, sizeof *F);
  P->K = F->K = 1;
  P->nb = F->nb = 6;
  bd_tree_run_opts op = {0};
  bd_tree_run_result r;
  op.on_row = keep_row;
  op.ctx = P;
  c.rot_w = 0.5;
  ck_assert_msg(run_tree(&c, &op, &r) == 0, "prescribed: %s", r.reason);
  printf("tree run, prescribed spin: energy balance %.2e (the work of B's motion and the deployer on the boom)\n",
         r.energy_balance);
  ck_assert_msg(r.energy_balance <= 1e-8, "prescribed B: energy balance %.3g", r.energy_balance);
  double lx[4], ly[4];
  const double scale[4] = {1e3, 1e4, 1e5, 1e6};
  for (int j = 0; j < 4; j++) {
    c.free = 1;
    c.rot_w = 0;
    c.mass = 50 * scale[j];
    diag(c.inertia, 5 * scale[j], 5 * scale[j], 8 * scale[j]);
    c.w0[2] = 0.5;
    memset(F, 0, sizeof *F);
    F->K = 1;
    F->nb = 6;
    op.ctx = F;
    ck_assert_msg(run_tree(&c, &op, &r) == 0, "free x %g: %s", scale[j], r.reason);
    ck_assert_int_eq(F->n, P->n);
    double dm = 0;
    for (int i = 0; i < F->n; i++) dm = fmax(dm, fabs(F->tip[i][0][1] - P->tip[i][0][1]));
    lx[j] = log10(scale[j]);
    ly[j] = log10(dm);
    printf("tree run, heavy-base limit: B x %.0e: max |tip_y(free) - tip_y(prescribed)| = %.3e m\n", scale[j], dm);
  }
  double mx = 0, my = 0, sxy = 0, sxx = 0;
  for (int j = 0; j < 4; j++) { mx += lx[j] / 4; my += ly[j] / 4; }
  for (int j = 0; j < 4; j++) { sxy += (lx[j] - mx) * (ly[j] - my); sxx += (lx[j] - mx) * (lx[j] - mx); }
  printf("tree run, heavy-base limit: log-log slope of the difference against B's mass %.4f\n", sxy / sxx);
  ck_assert_msg(fabs(sxy / sxx + 1) < 0.05, "slope %.3f", sxy / sxx);
  free(P);
  free(F);
}
END_TEST

/* One boom at O along b1 as a tree is bd_run's free base (freebase.c, the
 * same accelerations: test_tree.c): the same history to the integrators'
 * tolerance, through the extrusions and the stop. */
typedef struct single_rows {
  int n;
  double t[MAXROWS], w[MAXROWS], tip[MAXROWS][3];
} single_rows;

static void single_row(void *ctx, const bd_obs *ob, const double *y) {
  (void)y;
  single_rows *r = ctx;
  ck_assert_int_lt(r->n, MAXROWS);
  r->t[r->n] = ob->t;
  r->w[r->n] = ob->base_w[2];
  memcpy(r->tip[r->n], ob->tip, sizeof ob->tip);
  r->n++;
}

START_TEST(test_treerun_one_boom_is_bd_run) {
  for (int spatial = 0; spatial < 2; spatial++) {
    bd_spec s;
    bd_spec_init(&s);
    s.kind = spatial ? BD_BEAM_SPATIAL : BD_BEAM_PLANAR;
    s.beam.L = 1;
    s.beam.rho = 0.5;
    s.beam.EI = 300;
    s.beam.links = 5;
    s.deploy.law = BD_DEPLOY_CONSTANT;
    s.deploy.speed = 0.25;
    s.deploy.start_length = 2;
    s.deploy.final_length = 5;
    s.run.hold = 2;
    bd_base_free_spec *f = &s.free_base;
    f->on = 1;
    f->mass = 40;
    double I[9] = {4, 0.3, 0, 0.3, 5, 0.1, 0, 0.1, 7};
    memcpy(f->inertia, I, sizeof I);
    f->com[0] = -0.3;
    f->com[1] = 0.2;
    f->omega0[2] = 0.5;
    f->v0[0] = 0.1;
    if (spatial) { f->omega0[0] = 0.04; f->com[2] = 0.1; }
    s.run.rtol = 1e-10;
    s.run.atol = 1e-12;
    s.run.output_interval = 0.25;
    s.run.solver = BD_SOLVER_ADAMS;
    char err[256];
    bd_model *m = bd_model_compile(&s, err, sizeof err);
    ck_assert_msg(m != NULL, "compile: %s", err);
    m->force_general = 1;
    single_rows *A = calloc(1, sizeof *A);
    rows *B = calloc(1, sizeof *B);
    bd_run_opts o1 = {0};
    o1.on_row = single_row;
    o1.ctx = A;
    bd_run_result r1;
    ck_assert_int_eq(bd_run(m, &o1, &r1), 0);
    bd_tree T;
    memset(&T, 0, sizeof T);
    T.K = 1;
    T.free = 1;
    T.planar = !spatial;
    T.boom[0] = m;
    T.C[0][0] = T.C[0][4] = T.C[0][8] = 1;
    T.mass = f->mass;
    memcpy(T.inertia, f->inertia, sizeof T.inertia);
    memcpy(T.com, f->com, sizeof T.com);
    memcpy(T.C_NB0, m->C_NB0, sizeof T.C_NB0);
    bd_tree_run_opts o2 = {0};
    B->K = 1;
    B->nb = spatial ? 13 : 6;
    o2.on_row = keep_row;
    o2.ctx = B;
    bd_tree_run_result r2;
    ck_assert_msg(bd_tree_run(&T, &o2, &r2) == 0, "tree: %s", r2.reason);
    ck_assert_int_eq(A->n, B->n);
    ck_assert_int_eq(r2.extrusions[0], r1.st.extrusions);
    double dt = 0, dw = 0, st = 0, sw = 0;
    for (int i = 0; i < A->n; i++) {
      ck_assert(fabs(A->t[i] - B->t[i]) <= 1e-12);
      double wb = B->xb[i][spatial ? 9 : 3];
      for (int c = 0; c < 3; c++) {
        dt = fmax(dt, fabs(A->tip[i][c] - B->tip[i][0][c]));
        st = fmax(st, fabs(A->tip[i][c]));
      }
      dw = fmax(dw, fabs(A->w[i] - wb));
      sw = fmax(sw, fabs(A->w[i]));
    }
    printf("tree run of one boom vs bd_run's free base, %s, 2 -> 5 m (%d extrusions, the stop), adams rtol 1e-10: "
           "%d rows, tip %.2e, w_B . b3 %.2e (relative); H drift %.2e / %.2e (bd_run)\n", spatial ? "spatial" : "planar",
           r2.extrusions[0], A->n, dt / st, dw / sw, r2.H_drift, r1.fb_hdrift);
    ck_assert_msg(dt / st <= 1e-7 && dw / sw <= 1e-7, "tip %.3g, w %.3g", dt / st, dw / sw);
    free(A);
    free(B);
    bd_model_free(m);
    bd_spec_free(&s);
  }
}
END_TEST

/* The failures: a retraction whose remap cannot match (a tether with the
 * paper's root, bent by 1.4 rad at its root: the new root link would have
 * to span the two outer particles' 1.97 L across the axis), the step
 * budget, a solver refused, booms whose run: settings differ, a stop request. */
START_TEST(test_treerun_failures) {
  tree_case c;
  memset(&c, 0, sizeof c);
  c.K = 2;
  c.planar = 1;
  c.rot_w = 0.1;
  for (int k = 0; k < 2; k++) {
    boom_def *d = &c.b[k];
    /* the tether's first link goes in at t = 0.1 s, before it unfolds */
    planar_boom(d, k ? 100 : 0, 0, k ? 1 : -1, k ? 2 : 4, k ? 3 : 2, k ? 1 : 10);
    d->paper_root = !k;
    d->angle = k ? M_PI / 2 : 0;
  }
  c.t_end = 3;
  c.rtol = 1e-8;
  c.atol = 1e-10;
  c.dt = 0.1;
  c.solver = BD_SOLVER_ADAMS;
  tree_built B;
  build(&c, &B);
  /* the retracting tether's root joint folded at 1.4 rad: its outer particle 1.97 L off the axis */
  B.m[0]->q0[2] = 1.4; /* n = 3 links out at the start (4 m, d = L): joint 3 is the root */
  bd_tree_run_opts o = {0};
  bd_tree_run_result r;
  char dir[] = "/tmp/treefail_XXXXXX", path[300], buf[4096];
  ck_assert(mkdtemp(dir) != NULL);
  o.outdir = dir;
  int rc = bd_tree_run(&B.T, &o, &r);
  printf("tree run failure (remap): status %d, t_reached %.6g s: %s\n", r.status, r.t_reached, r.reason);
  ck_assert_int_eq(rc, 1);
  ck_assert_int_eq(r.status, 1);
  ck_assert(strstr(r.reason, "retraction") && strstr(r.reason, "boom1"));
  ck_assert(fabs(r.t_reached - 0.1) < 1e-9); /* the first link goes in at t = 0.1 s */
  /* the files say so, complete up to then */
  const char *fin[3] = {"summary.json", "events.csv", "history.csv"}, *want[3] = {"\"status\": \"failed\"",
                                                                                   "boom1,retraction_failed,3,3", "\n0.1,"};
  for (int i = 0; i < 3; i++) {
    snprintf(path, sizeof path, "%s/%s", dir, fin[i]);
    FILE *f = fopen(path, "r");
    ck_assert_msg(f != NULL, "%s", path);
    size_t len = fread(buf, 1, sizeof buf - 1, f);
    buf[len] = 0;
    fclose(f);
    ck_assert_msg(strstr(buf, want[i]) != NULL, "%s lacks %s", fin[i], want[i]);
    unlink(path);
  }
  rmdir(dir);
  o.outdir = NULL;
  /* the step budget */
  for (int k = 0; k < 2; k++) B.m[k]->run.max_steps = 3;
  B.m[0]->q0[2] = 0;
  rc = bd_tree_run(&B.T, &o, &r);
  printf("tree run failure (steps): status %d: %s\n", r.status, r.reason);
  ck_assert_int_eq(rc, 1);
  ck_assert(strstr(r.reason, "run.max_steps") != NULL);
  /* a solver a tree does not take: refused before the start */
  for (int k = 0; k < 2; k++) { B.m[k]->run.max_steps = 100000; B.m[k]->run.solver = BD_SOLVER_ESDIRK3_PGMRES; }
  rc = bd_tree_run(&B.T, &o, &r);
  ck_assert_int_eq(rc, 2);
  ck_assert(strstr(r.reason, "run.solver") != NULL);
  /* booms whose run: settings differ */
  B.m[0]->run.solver = B.m[1]->run.solver = BD_SOLVER_ADAMS;
  B.m[1]->run.rtol = 1e-9;
  rc = bd_tree_run(&B.T, &o, &r);
  ck_assert_int_eq(rc, 2);
  B.m[1]->run.rtol = B.m[0]->run.rtol;
  /* a stop request: interrupted after the first step, with its time */
  volatile sig_atomic_t stop = 1;
  o.stop = &stop;
  rc = bd_tree_run(&B.T, &o, &r);
  ck_assert_int_eq(rc, BD_RUN_INTERRUPTED);
  ck_assert(r.t_reached > 0 && r.t_reached < 3);
  built_free(&B);
}
END_TEST

/* The files: history.csv with B's and each boom's columns and a row every
 * output interval, events.csv with each event, summary.json, no temporaries. */
START_TEST(test_treerun_files) {
  tree_case c;
  three_booms(&c, 1);
  c.t_end = 5;
  c.rtol = 1e-8;
  c.atol = 1e-10;
  char dir[] = "/tmp/treerun_XXXXXX";
  ck_assert(mkdtemp(dir) != NULL);
  bd_tree_run_opts o = {0};
  const char *names[3] = {"mast", "arm_b", "probe"};
  for (int k = 0; k < 3; k++) o.name[k] = names[k];
  o.outdir = dir;
  bd_tree_run_result r;
  ck_assert_msg(run_tree(&c, &o, &r) == 0, "run: %s", r.reason);
  char path[256], line[8192];
  snprintf(path, sizeof path, "%s/history.csv", dir);
  FILE *f = fopen(path, "r");
  ck_assert(f != NULL);
  ck_assert(fgets(line, sizeof line, f) != NULL);
  ck_assert(strstr(line, "t,base_angle,base_rate,base_x,base_y,base_vx,base_vy,spin_rpm,nutation_deg,com_x") == line);
  ck_assert(strstr(line, ",H_z,") && strstr(line, ",energy,energy_balance,"));
  ck_assert(strstr(line, ",arm_b_length,arm_b_n,arm_b_tip_x,arm_b_tip_y,arm_b_tip_z,arm_b_lag_deg,arm_b_root_moment,"
                         "arm_b_axial"));
  int nrow = 0;
  while (fgets(line, sizeof line, f)) nrow++;
  fclose(f);
  ck_assert_int_eq(nrow, 21); /* 0 .. 5 s every 0.25 s */
  snprintf(path, sizeof path, "%s/events.csv", dir);
  f = fopen(path, "r");
  ck_assert(f != NULL);
  int nev = -1, has = 0;
  while (fgets(line, sizeof line, f)) { nev++; has |= strstr(line, ",probe,retraction,4,3,") != NULL; }
  fclose(f);
  ck_assert_int_eq(nev, r.extrusions[0] + r.extrusions[1] + r.retractions[2]);
  ck_assert(has);
  snprintf(path, sizeof path, "%s/summary.json", dir);
  f = fopen(path, "r");
  ck_assert(f != NULL);
  size_t len = fread(line, 1, sizeof line - 1, f);
  line[len] = 0;
  fclose(f);
  ck_assert(strstr(line, "\"status\": \"completed\"") && strstr(line, "\"name\": \"probe\"") &&
            strstr(line, "\"H_drift\""));
  const char *tmp[3] = {".history.csv.tmp", ".events.csv.tmp", ".summary.json.tmp"};
  for (int i = 0; i < 3; i++) {
    snprintf(path, sizeof path, "%s/%s", dir, tmp[i]);
    ck_assert(access(path, F_OK) != 0);
  }
  const char *fin[3] = {"history.csv", "events.csv", "summary.json"};
  for (int i = 0; i < 3; i++) {
    snprintf(path, sizeof path, "%s/%s", dir, fin[i]);
    unlink(path);
  }
  rmdir(dir);
}
END_TEST

int main(void) {
  Suite *s = suite_create("treerun");
  TCase *tc = tcase_create("core");
  tcase_set_timeout(tc, 300);
  tcase_add_test(tc, test_treerun_torque_free_momenta);
  tcase_add_test(tc, test_treerun_rigid_limit);
  tcase_add_test(tc, test_treerun_symmetric_pair);
  tcase_add_test(tc, test_treerun_heavy_base);
  tcase_add_test(tc, test_treerun_one_boom_is_bd_run);
  tcase_add_test(tc, test_treerun_failures);
  tcase_add_test(tc, test_treerun_files);
  suite_add_tcase(s, tc);
  SRunner *sr = srunner_create(s);
  srunner_run_all(sr, CK_NORMAL);
  int nf = srunner_ntests_failed(sr);
  srunner_free(sr);
  return nf ? 1 : 0;
}
