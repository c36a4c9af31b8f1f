/* The explicitly coded order-n passes against the general 6x6 ones and the
 * quadruple precision dense judge: the planar passes (ordern_planar.c) with
 * their in-plane and their 3-D kinematics, and the body-axis passes
 * (ordern_axis.c), on random chains, beams and instants: accelerations, the
 * root wrench (also of a pass without accelerations), the armature
 * factor/solve. */
#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "boomdyn.h"
#include "ordern_planar.h"
#include "testutil.h"
#include "judge_quad.h"

/* fast against general: the same equations in another order of operations,
 * so they differ by round-off, TOL_PATHS, or, on an ill-conditioned chain,
 * by no more than PATHS_COND times the general passes' own error; both
 * against the quadruple precision judge within TOL_JUDGE (TOL_ORDERN of
 * test_dense.c) */
#define TOL_PATHS 1e-12
#define PATHS_COND 10.0
#define TOL_JUDGE 1e-10

static int v3_zero(const double *v) { return v[0] == 0 && v[1] == 0 && v[2] == 0; }

typedef struct { double accel, wrench, fast, general; int cases; } path_stats;

/* fast (as dispatched) against force_general and both against the judge (quadruple precision dense) */
static void compare_paths(bd_model *m, const bd_instant *in, const double *q, const double *u, const double *arm,
                          int judge, path_stats *st, const char *what) {
  const int N = in->N;
  double *a = malloc((size_t)N * sizeof *a), *b = malloc((size_t)N * sizeof *b), *d = malloc((size_t)N * sizeof *d);
  /* the fast passes in a work of their arrays alone (the run's) */
  bd_work *w1 = bd_work_alloc_for(m, N, 0), *w2 = bd_work_alloc(N), *w3 = bd_work_alloc(N);
  bd_denseq *jq = bd_denseq_alloc(N);
  ck_assert(a && b && d && w1 && w2 && w3 && jq);
  m->force_general = 1;
  ck_assert_msg(bd_ordern_accel(m, w2, in, q, u, arm, b) == 0, "%s: the general passes failed", what);
  m->force_general = 0;
  ck_assert_msg(bd_ordern_accel(m, w1, in, q, u, arm, a) == 0, "%s: the fast passes failed", what);
  double wa[6], wb[6];
  for (int i = 0; i < 3; i++) {
    wa[i] = w1->root_force[i]; wa[3 + i] = w1->root_moment[i];
    wb[i] = w2->root_force[i]; wb[3 + i] = w2->root_moment[i];
  }
  double e = tu_maxrel(a, b, N), ew = tu_maxrel(wa, wb, 6), ea = 0, eb = 0;
  if (judge && !arm) { /* the dense formulation has no armature */
    ck_assert_msg(bd_denseq_accel(m, jq, in, q, u, d) == 0, "%s: the judge failed", what);
    ea = tu_maxrel(a, d, N);
    eb = tu_maxrel(b, d, N);
  }
  double tol = fmax(TOL_PATHS, PATHS_COND * eb);
  ck_assert_msg(e <= tol && ew <= tol && ea <= TOL_JUDGE,
                "%s: fast vs general %.3g, wrench %.3g (tol %.3g); vs judge fast %.3g, general %.3g", what, e, ew, tol,
                ea, eb);
  st->accel = fmax(st->accel, e);
  st->wrench = fmax(st->wrench, ew);
  st->fast = fmax(st->fast, ea);
  st->general = fmax(st->general, eb);
  st->cases++;
  /* without udot (the observation's passes): the same root wrench and hinge
   * cosines and sines to the bit, on each path */
  for (int general = 0; general < 2; general++) {
    const bd_work *full = general ? w2 : w1;
    m->force_general = general;
    ck_assert_msg(bd_ordern_accel(m, w3, in, q, u, arm, NULL) == 0, "%s: the wrench-only pass failed", what);
    ck_assert_msg(memcmp(w3->root_force, full->root_force, sizeof full->root_force) == 0 &&
                      memcmp(w3->root_moment, full->root_moment, sizeof full->root_moment) == 0 &&
                      memcmp(w3->cs, full->cs, 2 * (size_t)N * sizeof *full->cs) == 0,
                  "%s: the wrench-only pass (%s) differs from the full one", what, general ? "general" : "fast");
  }
  m->force_general = 0;
  free(a); free(b); free(d);
  bd_work_free(w1); bd_work_free(w2); bd_work_free(w3);
  bd_denseq_free(jq);
}

/* random q, u (and armature on odd cases) for N bodies; the caller frees q */
static double *random_state(tu_rng *r, int N, int with_arm, double **u, double **arm) {
  double *q = malloc(3 * (size_t)N * sizeof *q);
  ck_assert_ptr_nonnull(q);
  *u = q + N;
  *arm = with_arm ? q + 2 * N : NULL;
  for (int k = 0; k < N; k++) {
    q[k] = tu_range(r, -1, 1);
    (*u)[k] = tu_range(r, -1, 1);
    q[2 * N + k] = tu_range(r, 0, 2);
  }
  return q;
}

/* ------------------------------------------------------- planar chains --- */
/* A random planar chain (offsets in the plane, inertia without b3 products)
 * or planar beam, nb bodies or links; loads in the plane only, or 3-D. */
static void planar_spec(tu_rng *r, int c, int nb, int inplane_loads, bd_spec *s) {
  bd_spec_init(s);
  if (c % 2) {
    s->kind = BD_BEAM_PLANAR;
    s->beam.links = nb;
    s->beam.L = tu_range(r, 0.5, 5);
    s->beam.rho = tu_range(r, 0.1, 2);
    s->beam.EI = tu_range(r, 0, 1e4);
    s->beam.damping = tu_range(r, 0, 2);
    s->beam.beta = tu_uniform(r) < 0.5 ? 0 : tu_range(r, 0, 0.01);
    s->beam.tip_mass = tu_range(r, 0, 3);
    s->beam.mass_distributed = c % 4 == 1;
    for (int i = 0; i < 3; i++) s->beam.tip_inertia[i] = tu_range(r, 0, 1);
    for (int i = 0; i < (inplane_loads ? 2 : 3); i++) s->beam.tip_force[i] = tu_range(r, -1, 1);
    s->anchor_d = tu_range(r, 0, s->beam.L);
    return;
  }
  s->kind = BD_CHAIN;
  s->nbody = nb;
  s->body = calloc((size_t)nb, sizeof *s->body);
  ck_assert_ptr_nonnull(s->body);
  for (int b = 0; b < nb; b++) {
    bd_body_spec *B = &s->body[b];
    B->mass = tu_range(r, 0.2, 3);
    B->inertia[0] = tu_range(r, 0.1, 1); B->inertia[4] = tu_range(r, 0.1, 1);
    B->inertia[1] = B->inertia[3] = tu_range(r, -0.05, 0.05);
    B->inertia[8] = tu_range(r, 0.1, 1);
    B->r1[0] = tu_range(r, -1, 1); B->r1[1] = tu_range(r, -1, 1);
    B->r2[0] = tu_range(r, -1, 1); B->r2[1] = tu_range(r, -1, 1);
    for (int i = 0; i < 9; i++) B->C0[i] = (i % 4 == 0);
    B->ndof = 1;
    B->axis[0][2] = 1;
    B->stiffness[0] = tu_range(r, 0, 10);
    B->damping[0] = tu_range(r, 0, 1);
    B->rest[0] = tu_range(r, -0.5, 0.5);
    B->force[0] = tu_range(r, -1, 1); B->force[1] = tu_range(r, -1, 1);
    B->torque[2] = tu_range(r, -1, 1);
    if (!inplane_loads) { B->force[2] = tu_range(r, -1, 1); B->torque[0] = tu_range(r, -1, 1); B->torque[1] = tu_range(r, -1, 1); }
  }
  s->anchor_d = tu_range(r, 0, 2);
}

/* Planar chains and beams under base motion in their plane: w_B, alpha_B along
 * b3 (a spin-up), a translation and gravity in the b1-b2 plane, sometimes a
 * tip thrust in the plane.  The instant must take the 2-D kinematics. */
START_TEST(test_planar_inplane) {
  tu_rng r = {2718};
  path_stats st = {0};
  for (int c = 0; c < 80; c++) {
    bd_spec s;
    int nb = 1 + (int)(tu_uniform(&r) * 40);
    planar_spec(&r, c, nb, 1, &s);
    s.rot.kind = BD_ROT_SPINUP; /* about b3: alpha_B != 0 inside the ramp */
    s.rot.omega[0] = s.rot.omega[1] = 0;
    s.rot.omega[2] = 1;
    s.rot.omega0 = tu_range(&r, -1, 1);
    s.rot.omega1 = tu_range(&r, -2, 2);
    s.rot.t0 = 0;
    s.rot.t1 = 2;
    double th = tu_range(&r, 0, 6.28), tg = tu_range(&r, 0, 6.28);
    s.trans.kind = BD_TRANS_SINE;
    s.trans.direction[0] = cos(th);
    s.trans.direction[1] = sin(th);
    s.trans.direction[2] = 0;
    s.trans.amplitude = 0.1;
    s.trans.frequency = 0.5;
    if (s.kind == BD_CHAIN) { s.anchor_dir[0] = cos(tg); s.anchor_dir[1] = sin(tg); s.anchor_dir[2] = 0; }
    s.gravity[0] = tu_range(&r, -10, 10); s.gravity[1] = tu_range(&r, -10, 10); s.gravity[2] = 0;
    char err[256];
    bd_model *m = bd_model_compile(&s, err, sizeof err);
    ck_assert_msg(m != NULL, "%s", err);
    ck_assert_int_eq(m->planar, 1);
    bd_instant in;
    bd_instant_fill(m, tu_range(&r, 0, 2), s.kind == BD_CHAIN ? 0 : nb, s.anchor_d, tu_range(&r, -1, 1),
                    tu_range(&r, -1, 1), &in);
    if (c % 3 == 0) { /* a controller's tip thrust, in the plane */
      in.thrust = 1;
      in.tip_force[0] = tu_range(&r, -1, 1); in.tip_force[1] = tu_range(&r, -1, 1);
      in.tip_torque[2] = tu_range(&r, -1, 1);
    }
    ck_assert_msg(bd_planar_inplane(m, &in), "case %d: the instant is in plane, the 2-D kinematics must apply", c);
    double *u, *arm, *q = random_state(&r, in.N, c % 4 == 3, &u, &arm);
    char what[64];
    snprintf(what, sizeof what, "planar in-plane case %d", c);
    compare_paths(m, &in, q, u, arm, 1, &st, what);
    /* w_B out of the plane: the same model leaves the 2-D kinematics (an
     * instant no base motion gives, so no judge) */
    in.w[0] = 0.1;
    ck_assert(!bd_planar_inplane(m, &in));
    snprintf(what, sizeof what, "planar out-of-plane case %d", c);
    compare_paths(m, &in, q, u, arm, 0, &st, what);
    free(q);
    bd_model_free(m);
    bd_spec_free(&s);
  }
  printf("planar passes vs general 6x6, %d instants (half in plane): accel %.2e, root wrench %.2e; "
         "vs the judge: planar %.2e, general %.2e\n", st.cases, st.accel, st.wrench, st.fast, st.general);
}
END_TEST

/* The planar passes with their three-dimensional kinematics against the
 * general ones on planar chains under 3-D base motion, with 3-D loads:
 * accelerations, the root wrench, and the armature factor/solve. */
START_TEST(test_planar_path) {
  tu_rng r = {99};
  double worst = 0, worstw = 0, worsts = 0;
  for (int c = 0; c < 60; c++) {
    bd_spec s;
    int nb = 1 + (int)(tu_uniform(&r) * 40);
    planar_spec(&r, c, nb, 0, &s);
    s.rot.kind = BD_ROT_CONSTANT; /* out of plane too */
    for (int i = 0; i < 3; i++) s.rot.omega[i] = tu_range(&r, -1, 1);
    s.trans.kind = BD_TRANS_SINE;
    tu_unit(&r, s.trans.direction);
    s.trans.amplitude = 0.1;
    s.trans.frequency = 0.5;
    char err[256];
    bd_model *m = bd_model_compile(&s, err, sizeof err);
    ck_assert_msg(m != NULL, "%s", err);
    ck_assert_int_eq(m->planar, 1);
    bd_instant in;
    bd_instant_fill(m, 0.3, s.kind == BD_CHAIN ? 0 : nb, s.anchor_d, tu_range(&r, -1, 1), tu_range(&r, -1, 1), &in);
    ck_assert(!bd_planar_inplane(m, &in));
    int N = in.N;
    double *q = malloc((size_t)N * sizeof *q), *u = malloc((size_t)N * sizeof *u), *a = malloc((size_t)N * sizeof *a),
           *b = malloc((size_t)N * sizeof *b), *arm = malloc((size_t)N * sizeof *arm), *tau = malloc((size_t)N * sizeof *tau);
    for (int k = 0; k < N; k++) {
      q[k] = tu_range(&r, -1, 1); u[k] = tu_range(&r, -1, 1);
      arm[k] = tu_range(&r, 0, 2); tau[k] = tu_range(&r, -1, 1);
    }
    bd_work *w1 = bd_work_alloc(N), *w2 = bd_work_alloc(N);
    ck_assert_int_eq(bd_ordern_accel(m, w1, &in, q, u, arm, a), 0);
    m->force_general = 1;
    ck_assert_int_eq(bd_ordern_accel(m, w2, &in, q, u, arm, b), 0);
    m->force_general = 0;
    double e = tu_maxrel(a, b, N);
    double wa[6], wb[6];
    for (int i = 0; i < 3; i++) { wa[i] = w1->root_force[i]; wa[3 + i] = w1->root_moment[i]; wb[i] = w2->root_force[i]; wb[3 + i] = w2->root_moment[i]; }
    double ew = tu_maxrel(wa, wb, 6);
    bd_work *wf = bd_work_alloc_for(m, N, 1); /* the preconditioner's arrays alone */
    ck_assert_ptr_nonnull(wf);
    ck_assert_int_eq(bd_ordern_factor(m, wf, &in, q, arm), 0);
    bd_ordern_solve(m, wf, N, tau, a);
    bd_work_free(wf);
    m->force_general = 1;
    ck_assert_int_eq(bd_ordern_factor(m, w2, &in, q, arm), 0);
    bd_ordern_solve(m, w2, N, tau, b);
    m->force_general = 0;
    double es = tu_maxrel(a, b, N);
    ck_assert_msg(e < TOL_PATHS && ew < TOL_PATHS && es < TOL_PATHS, "case %d: accel %.3g wrench %.3g solve %.3g", c, e,
                  ew, es);
    worst = fmax(worst, e); worstw = fmax(worstw, ew); worsts = fmax(worsts, es);
    free(q); free(u); free(a); free(b); free(arm); free(tau);
    bd_work_free(w1); bd_work_free(w2);
    bd_model_free(m);
    bd_spec_free(&s);
  }
  printf("planar 3x3 path vs general 6x6, 60 chains under 3-D base motion: accel %.2e, root wrench %.2e, "
         "armature solve %.2e\n", worst, worstw, worsts);
}
END_TEST

/* The kinematics' in-plane rotations (kinematics.c, m->planar_kin) against
 * the general pass: every position, velocity, angular velocity, orientation,
 * link end and tip to the bit (memcmp: the signs of zeros too), on random
 * planar chains and beams, with angles and rates that are sometimes exactly
 * zero, negative or several turns. */
START_TEST(test_planar_kinematics) {
  tu_rng r = {4242};
  int cases = 0;
  for (int c = 0; c < 60; c++) {
    bd_spec s;
    int nb = 1 + (int)(tu_uniform(&r) * 40);
    planar_spec(&r, c, nb, 1, &s);
    char err[256];
    bd_model *m = bd_model_compile(&s, err, sizeof err);
    ck_assert_msg(m != NULL, "%s", err);
    ck_assert_int_eq(m->planar_kin, 1);
    bd_instant in;
    bd_instant_fill(m, 0.3, s.kind == BD_CHAIN ? 0 : nb, s.anchor_d, tu_range(&r, -1, 1), tu_range(&r, -1, 1), &in);
    const int N = in.N;
    double *q = malloc(2 * (size_t)N * sizeof *q), *u = q + N;
    ck_assert_ptr_nonnull(q);
    for (int k = 0; k < N; k++) {
      double x = tu_uniform(&r);
      q[k] = x < 0.2 ? 0.0 : x < 0.3 ? -0.0 : x < 0.4 ? tu_range(&r, -20, 20) : tu_range(&r, -1, 1);
      u[k] = tu_uniform(&r) < 0.2 ? 0.0 : tu_range(&r, -1, 1);
    }
    /* [0]: the planar pass, [1]: the general one */
    double *buf[2];
    const size_t per = 3 + 3 + 3 + 9 + 3 + 3 + 3; /* pos vel om C ends2 ends vends */
    for (int g = 0; g < 2; g++) {
      buf[g] = calloc(per * (size_t)N + 15, sizeof(double));
      ck_assert_ptr_nonnull(buf[g]);
      double *b = buf[g], *pos = b, *vel = pos + 3 * N, *om = vel + 3 * N, *C = om + 3 * N, *e2 = C + 9 * N,
             *e = e2 + 3 * N, *ve = e + 3 * N, *tip = ve + 3 * N;
      m->force_general = g;
      bd_chain_velocities_ends(m, &in, q, u, pos, vel, om, C, m->dpj ? e2 : NULL);
      if (m->dpj) {
        bd_beam_ends(m, &in, q, u, e, ve);
        bd_beam_tip(m, &in, q, u, tip, tip + 3, tip + 6);
      }
    }
    m->force_general = 0;
    ck_assert_msg(memcmp(buf[0], buf[1], (per * (size_t)N + 15) * sizeof(double)) == 0,
                  "case %d (%s, %d bodies): the planar kinematics differ from the general pass", c,
                  m->dpj ? "beam" : "chain", N);
    cases++;
    free(buf[0]); free(buf[1]); free(q);
    bd_model_free(m);
    bd_spec_free(&s);
  }
  printf("planar kinematics vs general, %d chains and beams: the same bits\n", cases);
}
END_TEST

/* ------------------------------------------------------ body-axis hinges --- */
/* Chains whose hinges all turn about body axes (C0 = I), one to three DOF per
 * body with distinct axes, offsets sometimes zero, some massless bodies, and
 * the spatial beams (lumped and distributed, deploying instants), under a
 * three-dimensional base motion. */
START_TEST(test_axis_path) {
  tu_rng r = {31415};
  path_stats st = {0};
  for (int c = 0; c < 120; c++) {
    bd_spec s;
    bd_spec_init(&s);
    int nb = 1 + (int)(tu_uniform(&r) * 30);
    if (c % 3 == 2) {
      s.kind = BD_BEAM_SPATIAL;
      s.beam.links = nb;
      s.beam.L = tu_range(&r, 0.5, 5);
      s.beam.rho = tu_range(&r, 0.1, 2);
      s.beam.EI = tu_range(&r, 0, 1e4);
      s.beam.damping = tu_range(&r, 0, 2);
      s.beam.tip_mass = tu_range(&r, 0, 3);
      s.beam.mass_distributed = c % 2;
      for (int i = 0; i < 3; i++) {
        s.beam.tip_inertia[i] = tu_range(&r, 0, 1);
        s.beam.tip_force[i] = tu_range(&r, -1, 1);
      }
      s.anchor_d = tu_range(&r, 0, s.beam.L);
    } else {
      s.kind = BD_CHAIN;
      s.nbody = nb;
      s.body = calloc((size_t)nb, sizeof *s.body);
      ck_assert_ptr_nonnull(s.body);
      int prev_massless = 0;
      for (int b = 0; b < nb; b++) {
        bd_body_spec *B = &s.body[b];
        int zero2;
        /* massless only between massive bodies, with at most 5 DOF across it (test_dense.c) */
        int massless = b > 0 && !prev_massless && s.body[b - 1].ndof < 3 && tu_uniform(&r) < 0.15;
        prev_massless = massless;
        zero2 = (massless || c % 4 == 0) && tu_uniform(&r) < 0.6; /* Y = (0 ; b_a) */
        if (!massless) {
          B->mass = tu_range(&r, 0.2, 3);
          for (int i = 0; i < 3; i++) B->inertia[4 * i] = tu_range(&r, 0.05, 1);
          B->inertia[1] = B->inertia[3] = tu_range(&r, -0.02, 0.02);
          B->inertia[5] = B->inertia[7] = tu_range(&r, -0.02, 0.02);
          B->inertia[2] = B->inertia[6] = tu_range(&r, -0.02, 0.02);
        }
        int noshift = !massless && !prev_massless && tu_uniform(&r) < 0.2; /* r1 = r2 = 0: W a rotation */
        /* a massless body's hinges and its outboard neighbour's not all through one point */
        if (massless && zero2 && v3_zero(s.body[b - 1].r1))
          for (int i = 0; i < 3; i++) s.body[b - 1].r1[i] = tu_range(&r, -1, 1);
        for (int i = 0; i < 3; i++) {
          B->r1[i] = noshift ? 0 : tu_range(&r, -1, 1);
          B->r2[i] = zero2 || noshift ? 0 : tu_range(&r, -1, 1);
          B->force[i] = massless ? 0 : tu_range(&r, -2, 2);
          B->torque[i] = massless ? 0 : tu_range(&r, -2, 2);
        }
        for (int i = 0; i < 9; i++) B->C0[i] = (i % 4 == 0);
        B->ndof = 1 + (int)(tu_uniform(&r) * 3);
        if (massless && B->ndof + s.body[b - 1].ndof > 5) B->ndof = 5 - s.body[b - 1].ndof;
        int a0 = (int)(tu_uniform(&r) * 3), step = tu_uniform(&r) < 0.5 ? 1 : 2;
        /* a massless body's outer hinge not about the outboard body's inner one:
         * two hinges about one line through one point would leave it free */
        if (massless && s.body[b - 1].axis[0][(a0 + (B->ndof - 1) * step) % 3] == 1) a0 = (a0 + 1) % 3;
        for (int h = 0; h < B->ndof; h++) {
          B->axis[h][(a0 + h * step) % 3] = 1;
          B->stiffness[h] = tu_uniform(&r) < 0.3 ? 0.0 : tu_range(&r, 0, 20);
          B->damping[h] = tu_range(&r, 0, 2);
          B->rest[h] = tu_range(&r, -0.5, 0.5);
        }
      }
      tu_unit(&r, s.anchor_dir);
      s.anchor_d = tu_range(&r, 0.1, 2);
    }
    s.rot.kind = BD_ROT_SPINUP;
    tu_unit(&r, s.rot.omega);
    s.rot.omega0 = tu_range(&r, -1, 1);
    s.rot.omega1 = tu_range(&r, -2, 2);
    s.rot.t0 = 0;
    s.rot.t1 = 2;
    s.trans.kind = BD_TRANS_SINE;
    tu_unit(&r, s.trans.direction);
    s.trans.amplitude = 0.1;
    s.trans.frequency = 0.5;
    for (int i = 0; i < 3; i++) s.gravity[i] = tu_range(&r, -10, 10);
    char err[256];
    bd_model *m = bd_model_compile(&s, err, sizeof err);
    ck_assert_msg(m != NULL, "%s", err);
    ck_assert_int_eq(m->axes, 1);
    bd_instant in;
    bd_instant_fill(m, tu_range(&r, 0, 2), s.kind == BD_CHAIN ? 0 : nb, s.anchor_d, tu_range(&r, -1, 1),
                    tu_range(&r, -1, 1), &in);
    if (c % 5 == 0) { /* a controller's tip thrust */
      in.thrust = 1;
      for (int i = 0; i < 3; i++) { in.tip_force[i] = tu_range(&r, -1, 1); in.tip_torque[i] = tu_range(&r, -1, 1); }
    }
    double *u, *arm, *q = random_state(&r, in.N, c % 4 == 3, &u, &arm);
    char what[64];
    snprintf(what, sizeof what, "axis case %d", c);
    compare_paths(m, &in, q, u, arm, 1, &st, what);
    free(q);
    bd_model_free(m);
    bd_spec_free(&s);
  }
  printf("body-axis passes vs general 6x6, %d instants: accel %.2e, root wrench %.2e; vs the judge: "
         "body-axis %.2e, general %.2e\n", st.cases, st.accel, st.wrench, st.fast, st.general);
}
END_TEST

static Suite *fastpath_suite(void) {
  Suite *s = suite_create("fastpath");
  TCase *tc = tcase_create("fast_vs_general");
  tcase_set_timeout(tc, 120);
  tcase_add_test(tc, test_planar_inplane);
  tcase_add_test(tc, test_planar_path);
  tcase_add_test(tc, test_planar_kinematics);
  tcase_add_test(tc, test_axis_path);
  suite_add_tcase(s, tc);
  return s;
}

int main(void) {
  SRunner *sr = srunner_create(fastpath_suite());
  srunner_run_all(sr, CK_NORMAL);
  int nf = srunner_ntests_failed(sr);
  srunner_free(sr);
  return nf == 0 ? EXIT_SUCCESS : EXIT_FAILURE;
}
