/* The discretized beam against beam theory: static tip-load deflection at every
 * joint (Bernoulli-Euler and Timoshenko), stiffness table, and independence of
 * two models in one process. */
#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "boomdyn.h"
#include "testutil.h"
#include "statics.h"

static bd_model *make_beam(int n, double L, double EI, double P, double kappa, double G, double area) {
  bd_spec s;
  bd_spec_init(&s);
  s.kind = BD_BEAM_PLANAR;
  s.beam.links = n;
  s.beam.L = L;
  s.beam.rho = 0.7;
  s.beam.EI = EI;
  s.beam.kappa = kappa;
  s.beam.G = G;
  s.beam.area = area;
  s.beam.mass_distributed = 0; /* the load on particle 1 is a tip load (statics: any mass model) */
  char err[256];
  bd_model *m = bd_model_compile(&s, err, sizeof err);
  ck_assert_msg(m != NULL, "%s", err);
  m->force[1] = P; /* transverse tip load on particle 1, along link 1's b2 */
  bd_spec_free(&s);
  return m;
}

/* Deflection of every particle against y(x) = P x^2 (3l - x) / (6 EI) + P x / (kappa A G). */
static double static_error(int n, double kappa, double G, double area) {
  const double L = 0.8, EI = 250.0, l = n * L;
  const double P = 1e-5 * 3 * EI / (l * l); /* tip deflection ~ 1e-5 l: nonlinearity ~ 1e-10 */
  bd_model *m = make_beam(n, L, EI, P, kappa, G, area);
  bd_instant in;
  bd_instant_fixed(m, 0.0, &in); /* d = 0: root spring k2 */
  double *q = calloc((size_t)n, sizeof *q), *pos = calloc(3 * (size_t)n, sizeof *pos);
  tu_equilibrium(m, &in, q);
  bd_chain_positions(m, &in, q, pos, NULL, NULL);
  double worst = 0, sflex = kappa > 0 ? 1.0 / (kappa * area * G) : 0.0;
  for (int k = 0; k < n; k++) {
    double x = (n - k) * L; /* particle k+1 sits (n-k) L from the root */
    double yb = P * x * x * (3 * l - x) / (6 * EI) + P * x * sflex;
    double e = fabs(pos[3 * k + 1] - yb) / fabs(yb);
    if (e > worst) worst = e;
  }
  free(q); free(pos);
  bd_model_free(m);
  return worst;
}

START_TEST(static_bernoulli_euler) {
  static const int ns[] = {1, 2, 5, 30};
  for (size_t i = 0; i < sizeof ns / sizeof ns[0]; i++) {
    double e = static_error(ns[i], 0, 0, 0);
    printf("static Bernoulli-Euler n = %2d: max relative deflection error %.2e\n", ns[i], e);
    ck_assert_msg(e < 1e-6, "n = %d: max relative deflection error %.3g", ns[i], e);
  }
}
END_TEST

START_TEST(static_timoshenko) {
  static const int ns[] = {1, 2, 5, 30};
  for (size_t i = 0; i < sizeof ns / sizeof ns[0]; i++) {
    /* shear flexibility comparable to bending: kappa A G l^2 / EI ~ 3 */
    double l = ns[i] * 0.8, kAG = 3 * 250.0 / (l * l);
    double e = static_error(ns[i], 0.5, kAG / (0.5 * 1e-3), 1e-3);
    printf("static Timoshenko n = %2d: max relative deflection error %.2e\n", ns[i], e);
    ck_assert_msg(e < 1e-6, "n = %d: max relative deflection error %.3g", ns[i], e);
  }
}
END_TEST

/* The printed Eq. (2b) misses the tip-load match; the derived k2 must not. */
START_TEST(k2_values) {
  bd_model *m = make_beam(4, 2.0, 10.0, 0, 0, 0, 0);
  ck_assert_double_eq_tol(bd_beam_k2(m, 1), 3 * 10.0 / 2.0, 1e-12);           /* n = 1: 3EI/L */
  ck_assert_double_eq_tol(bd_beam_k2(m, 2), 12 * 10.0 / (5 * 2.0), 1e-12);    /* 6nEI/((3n-1)L) */
  ck_assert_double_eq_tol(bd_beam_root_stiffness(m, 3, 0.0), bd_beam_k2(m, 3), 1e-12);
  ck_assert_double_eq_tol(bd_beam_root_stiffness(m, 3, 2.0), 10.0 / 2.0, 1e-12); /* d = L: k1 */
  ck_assert_double_eq_tol(bd_beam_root_stiffness(m, 3, 1.0), 0.5 * (bd_beam_k2(m, 3) + 5.0), 1e-12);
  bd_model_free(m);
}
END_TEST

/* A planar beam (rho 0.7 kg/m) deploying at a constant rate from l0 to l1,
 * compiled; the run's end 1 s. */
static bd_model *deploying_beam(double L, double EI, double speed, int mass_distributed, int paper, double l0,
                                double l1) {
  bd_spec s;
  bd_spec_init(&s);
  s.kind = BD_BEAM_PLANAR;
  s.beam.L = L;
  s.beam.rho = 0.7;
  s.beam.EI = EI;
  s.beam.mass_distributed = mass_distributed;
  s.beam.root_paper = paper;
  s.deploy.law = BD_DEPLOY_CONSTANT;
  s.deploy.speed = speed;
  s.deploy.retract = l1 < l0;
  s.deploy.start_length = l0;
  s.deploy.final_length = l1;
  s.run.t_end = 1.0;
  char err[256];
  bd_model *m = bd_model_compile(&s, err, sizeof err);
  ck_assert_msg(m != NULL, "%s", err);
  bd_spec_free(&s);
  return m;
}

/* The smooth root (docs/theory.md 5.4) on a deploying beam: n links out and a
 * rigid segment OA of length d, under a tip load, against Bernoulli-Euler for
 * the whole length l = n L + d.  Worst relative deflection error over the
 * particles and over d = 0, L/4, ..., L.  It must fall as 1/n^2; the paper's
 * Eq. 2d root (massless OA, k_n from k2 to k1) falls as 1/n, its error being
 * largest at d = L where OA's compliance is missing. */
static double deploying_static_error(int n, int paper, double *worst_d) {
  const double L = 0.8, EI = 250.0;
  bd_model *m = deploying_beam(L, EI, 0.01, 0, paper, n * L, (n + 2) * L);
  double worst = 0;
  for (int i = 0; i <= 4; i++) {
    double d = 0.25 * i * L, l = n * L + d, P = 1e-5 * 3 * EI / (l * l);
    m->force[1] = P;
    bd_instant in;
    bd_instant_fill(m, 0.0, n, d, 0.0, 0.0, &in);
    double *q = calloc((size_t)n, sizeof *q), *pos = calloc(3 * (size_t)n, sizeof *pos);
    tu_equilibrium(m, &in, q);
    bd_chain_positions(m, &in, q, pos, NULL, NULL);
    double tipb = P * l * l * l / (3 * EI);
    for (int k = 0; k < n; k++) {
      double x = d + (n - k) * L, yb = P * x * x * (3 * l - x) / (6 * EI);
      double e = fabs(pos[3 * k + 1] - yb) / tipb; /* relative to the tip's deflection */
      if (e > worst) { worst = e; *worst_d = d / L; }
    }
    free(q); free(pos);
  }
  bd_model_free(m);
  return worst;
}

START_TEST(static_deploying_second_order) {
  static const int ns[] = {4, 8, 16, 32};
  double es[4], ep[4];
  for (int i = 0; i < 4; i++) {
    double ds, dp;
    es[i] = deploying_static_error(ns[i], 0, &ds);
    ep[i] = deploying_static_error(ns[i], 1, &dp);
    printf("static tip load, deploying, n = %2d: smooth root %.3e (worst at d = %.2f L), paper Eq. 2d %.3e "
           "(at d = %.2f L)\n", ns[i], es[i], ds, ep[i], dp);
  }
  double ps = log2(es[2] / es[3]), pp = log2(ep[2] / ep[3]);
  printf("observed order (n = 16, 32): smooth %.2f, paper %.2f\n", ps, pp);
  ck_assert_msg(ps > 1.8, "smooth root: observed order %.2f, expected 2", ps);
  ck_assert_msg(pp < 1.2, "paper root: observed order %.2f, expected 1", pp);
  ck_assert_msg(es[3] < 0.2 * ep[3], "smooth %.3g against paper %.3g at n = 32", es[3], ep[3]);
}
END_TEST

/* The smooth root's springs across a link event: joint n of n links at d = L
 * is joint n - 1 of n + 1 links at d = 0, and gives the born joint its
 * compliance eps L/EI (its compliance drops by exactly that, with the same
 * d-slope on both sides: birth() moves the angle that goes with it), joint
 * n - 1 becomes an interior joint (k1, C1), and the root's two compliances
 * add up to (d + 1.5 L + eps L)/EI at every d: the total is continuous
 * across an event. */
START_TEST(smooth_root_continuity) {
  bd_model *m = deploying_beam(2.0, 10.0, 0.1, 1, 0, 2.0, 20.0);
  const double L = 2.0, EI = 10.0, k1 = EI / L;
  for (int n = 1; n <= 5; n++) {
    double kd0, kd1, kdn0, kdn1;
    double kr = bd_beam_joint_stiffness_d(m, n, L, 0, &kd0);      /* joint n before the event */
    double kb = bd_beam_joint_stiffness_d(m, n + 1, 0.0, 1, &kd1); /* the same joint after it */
    ck_assert_double_eq_tol(1 / kr - 1 / kb, BD_BIRTH_EPS * L / EI, 1e-12 / kr);
    ck_assert_double_eq_tol(kd0 / (kr * kr), kd1 / (kb * kb), 1e-12 * fabs(kd0) / (kr * kr)); /* compliance slope */
    double kn = bd_beam_joint_stiffness_d(m, n, L, 1, &kdn0);     /* joint n - 1 hands over to k1 */
    ck_assert_double_eq_tol(kn, k1, 1e-12 * k1);
    ck_assert(fabs(kdn0) <= 1e-12 * k1);
    double knew = bd_beam_joint_stiffness_d(m, n + 1, 0.0, 0, &kdn1); /* born stiff, at rest */
    ck_assert_double_eq_tol(knew, EI / (BD_BIRTH_EPS * L), 1e-9 * knew);
    ck_assert(fabs(kdn1) <= 1e-12 * knew);
    if (n >= 2)
      for (int i = 1; i < 8; i++) {
        double d = i * L / 8, c = 1 / bd_beam_joint_stiffness_d(m, n, d, 0, NULL) +
                                  1 / bd_beam_joint_stiffness_d(m, n, d, 1, NULL);
        double want = (d + 1.5 * L + BD_BIRTH_EPS * L) / EI;
        ck_assert_double_eq_tol(c, want, 1e-12 * want);
      }
  }
  bd_model_free(m);
}
END_TEST

/* The prescribed retraction's law (docs/theory.md 5.4, "The retraction law"):
 * continuous at the events (the dying joint hands its eps back), the same
 * total compliance as the birth law, and under a uniform moment M every
 * particle outboard of joint n sits the same distance from the continuum's
 * deflection M s^2 / (2 EI) at every d: the link cycle moves the chain by
 * nothing that a mode could feel.  The birth law's offset varies by
 * 0.19 M L^2 / EI over a cycle, which is what forces the modes. */
START_TEST(retraction_law_follows_continuum) {
  const double L = 2.0, EI = 10.0, k1 = EI / L, e = BD_DEATH_EPS, Mu = 3.0;
  double var[2];
  for (int retract = 0; retract < 2; retract++) {
    bd_model *m = deploying_beam(L, EI, 0.1, 1, 0, retract ? 20.0 : 2.0, retract ? 2.0 : 20.0);
    ck_assert_int_eq(m->retract_law, retract);
    double lo = INFINITY, hi = -INFINITY;
    for (int n = 2; n <= 5; n++) {
      if (retract) {
        double kd0, kd1;
        double kdie = bd_beam_joint_stiffness_d(m, n, 0.0, 0, &kd0); /* the dying joint */
        ck_assert_double_eq_tol(kdie, EI / (e * L), 1e-9 * kdie);
        double cb = 1 / bd_beam_joint_stiffness_d(m, n, 0.0, 1, NULL);      /* joint n - 1 before the event */
        double ca = 1 / bd_beam_joint_stiffness_d(m, n - 1, L, 0, &kd1);    /* the same joint after it */
        ck_assert_double_eq_tol(ca, cb + 1 / kdie, 1e-12 * ca);
        ck_assert_double_eq_tol(bd_beam_joint_stiffness_d(m, n, L, 1, NULL), k1, 1e-12 * k1);
      }
      for (int i = 0; i <= 16; i++) {
        double d = i * L / 16, cn = 1 / bd_beam_joint_stiffness_d(m, n, d, 0, NULL),
               cm = 1 / bd_beam_joint_stiffness_d(m, n, d, 1, NULL);
        double eps = retract ? e : BD_BIRTH_EPS, want = (d + 1.5 * L + eps * L) / EI;
        ck_assert_double_eq_tol(cn + cm, want, 1e-12 * want);
        /* small angles: link n turns by M c_n, link n - 1 by M (c_n + c_{n-1}) */
        double yn = L * Mu * cn, ym = yn + L * Mu * (cn + cm);
        double off_n = Mu * (d + L) * (d + L) / (2 * EI) - yn, off_m = Mu * (d + 2 * L) * (d + 2 * L) / (2 * EI) - ym;
        if (retract) /* link n - 1 parallel to the continuum's chord, but for the born eps */
          ck_assert_double_eq_tol(off_m - off_n, -e * Mu * L * L / EI, 1e-12 * fabs(off_n));
        lo = fmin(lo, off_n), hi = fmax(hi, off_n);
      }
    }
    var[retract] = (hi - lo) / (Mu * L * L / EI);
    bd_model_free(m);
  }
  printf("offset from the continuum under a uniform moment, over a link cycle: birth law %.3f M L^2/EI, "
         "retraction law %.1e M L^2/EI\n", var[0], var[1]);
  ck_assert(var[1] <= 1e-12);
  ck_assert(var[0] > 0.1);
}
END_TEST

/* Two models and workspaces used alternately give what each gives alone. */
START_TEST(no_shared_state) {
  bd_model *a = make_beam(7, 1.0, 50.0, 0.3, 0, 0, 0), *b = make_beam(3, 2.0, 5.0, -1.0, 0, 0, 0);
  bd_instant ia, ib;
  bd_instant_fixed(a, 0, &ia);
  bd_instant_fixed(b, 0, &ib);
  bd_work *wa = bd_work_alloc(7), *wb = bd_work_alloc(3);
  double qa[7], ua[7], qb[3], ub[3], ra1[7], ra2[7], rb1[3], rb2[3];
  tu_rng r = {11};
  for (int k = 0; k < 7; k++) { qa[k] = tu_range(&r, -1, 1); ua[k] = tu_range(&r, -1, 1); }
  for (int k = 0; k < 3; k++) { qb[k] = tu_range(&r, -1, 1); ub[k] = tu_range(&r, -1, 1); }
  bd_ordern_accel(a, wa, &ia, qa, ua, NULL, ra1);
  bd_ordern_accel(b, wb, &ib, qb, ub, NULL, rb1);
  bd_ordern_accel(a, wa, &ia, qa, ua, NULL, ra2);
  bd_ordern_accel(b, wb, &ib, qb, ub, NULL, rb2);
  ck_assert(memcmp(ra1, ra2, sizeof ra1) == 0);
  ck_assert(memcmp(rb1, rb2, sizeof rb1) == 0);
  bd_work_free(wa); bd_work_free(wb);
  bd_model_free(a); bd_model_free(b);
}
END_TEST

/* beam.mass_model distributed: a rigid rod per link, mass centre at
 * mid-link, inertia rho L^3/12 about it.  One link on its root spring obeys
 * I u' = -k q with I = rho L^3/3 about the hinge (lumped: rho L^3); two links
 * have the rods' kinetic energy and put the tip at the outer end of link 1. */
static bd_model *rods(int n, int distributed) {
  bd_spec s;
  bd_spec_init(&s);
  s.kind = BD_BEAM_PLANAR;
  s.beam.links = n;
  s.beam.L = 1.5;
  s.beam.rho = 0.7;
  s.beam.EI = 20;
  s.beam.mass_distributed = distributed;
  s.rot.kind = BD_ROT_NONE;
  char err[256];
  bd_model *m = bd_model_compile(&s, err, sizeof err);
  ck_assert_msg(m != NULL, "%s", err);
  bd_spec_free(&s);
  return m;
}

START_TEST(distributed_mass) {
  const double L = 1.5, rho = 0.7;
  for (int dist = 0; dist <= 1; dist++) {
    bd_model *m = rods(1, dist);
    bd_instant in;
    bd_instant_fixed(m, 0, &in);
    bd_work *ws = bd_work_alloc(1);
    double q = 1e-3, u = 0, ud;
    ck_assert_int_eq(bd_ordern_accel(m, ws, &in, &q, &u, NULL, &ud), 0);
    double I = dist ? rho * L * L * L / 3 : rho * L * L * L;
    ck_assert_double_eq_tol(ud, -in.kroot * q / I, 1e-12 * fabs(ud));
    bd_work_free(ws);
    bd_model_free(m);
  }
  bd_model *m = rods(2, 1);
  bd_instant in;
  bd_instant_fixed(m, 0, &in);
  bd_work *ws = bd_work_alloc(2);
  bd_observer *o = bd_observer_alloc(2);
  double y[4] = {0.3, -0.2, 0.7, 1.1}, q1 = y[0], q2 = y[1], u1 = y[2], u2 = y[3]; /* body 0: link 1 (tip) */
  bd_obs ob;
  ck_assert_int_eq(bd_observe(m, ws, o, &in, y, &ob), 0);
  double tip[2] = {L * cos(q2) + L * cos(q1 + q2), L * sin(q2) + L * sin(q1 + q2)};
  ck_assert_double_eq_tol(ob.tip[0], tip[0], 1e-13);
  ck_assert_double_eq_tol(ob.tip[1], tip[1], 1e-13);
  /* rod 2 about its hinge; rod 1: its centre's velocity and its spin */
  double vx = -L * sin(q2) * u2 - 0.5 * L * sin(q1 + q2) * (u1 + u2);
  double vy = L * cos(q2) * u2 + 0.5 * L * cos(q1 + q2) * (u1 + u2);
  double T = 0.5 * rho * L * L * L / 3 * u2 * u2 + 0.5 * rho * L * (vx * vx + vy * vy) +
             0.5 * rho * L * L * L / 12 * (u1 + u2) * (u1 + u2);
  ck_assert_double_eq_tol(ob.kinetic, T, 1e-13 * T);
  bd_observer_free(o);
  bd_work_free(ws);
  bd_model_free(m);
}
END_TEST

/* The work and dissipation rates (bd_power) against the energy they change:
 * dE/dt = P - D along the motion (central difference over +-h along y' at
 * fixed n), on deploying beams (the root joints' springs change with d),
 * either root, with and without damping and a tip load, planar and spatial;
 * an undamped beam without loads dissipates nothing.  The run's observer
 * knows once (bd_observer_bind) whether a model is such and then skips the
 * zero terms: the same numbers.  A row's kinematics in one chain pass are
 * the two passes' numbers. */
START_TEST(power_against_energy_rate) {
  static const char *cases[] = {
      "beam: {model: planar, segment_length: 2, rho: 0.5, EI: 300}\n",
      "beam: {model: planar, segment_length: 2, rho: 0.5, EI: 300, root_segment: paper, mass_model: lumped}\n",
      "beam: {model: planar, segment_length: 2, rho: 0.5, EI: 300, damping: 0.2, tip: {force: [0, 0.5, 0]}}\n",
      "beam: {model: spatial, segment_length: 2, rho: 0.5, EI: 300, rayleigh_beta: 0.01}\n",
      "beam: {model: spatial, segment_length: 2, rho: 0.5, EI: 300, root_segment: paper}\n"};
  const char *rest = "base: {rotation: {type: constant, omega: [0.1, 0.05, 0.3]}}\n"
                     "deployment: {law: constant, mode: extrude, speed: 0.3, start_length: 3, final_length: 17}\n"
                     "run: {t_end: 50}\n";
  for (int ci = 0; ci < 5; ci++) {
    char yaml[1024], err[1024];
    snprintf(yaml, sizeof yaml, "%s%s", cases[ci], rest);
    bd_spec sp;
    ck_assert_msg(bd_case_read_buffer("bind.yaml", yaml, strlen(yaml), NULL, 0, &sp, err, sizeof err) == 0, "%s", err);
    bd_model *m = bd_model_compile(&sp, err, sizeof err);
    ck_assert_msg(m != NULL, "%s", err);
    bd_spec_free(&sp);
    const int plain = ci != 2 && ci != 3;
    bd_work *ws = bd_work_alloc(m->nmax);
    bd_observer *o = bd_observer_alloc(m->nmax), *ob = bd_observer_alloc(m->nmax);
    bd_observer_bind(ob, m);
    double *y = calloc(2 * (size_t)m->nmax, sizeof *y), *ud = calloc((size_t)m->nmax, sizeof *ud);
    double *p1 = calloc(3 * (size_t)m->nmax, sizeof *p1), *v1 = calloc(3 * (size_t)m->nmax, sizeof *v1);
    double *w1 = calloc(3 * (size_t)m->nmax, sizeof *w1), *C1 = calloc(9 * (size_t)m->nmax, sizeof *C1);
    double *e1 = calloc(3 * (size_t)m->nmax, sizeof *e1), *p2 = calloc(3 * (size_t)m->nmax, sizeof *p2);
    double *v2 = calloc(3 * (size_t)m->nmax, sizeof *v2), *w2 = calloc(3 * (size_t)m->nmax, sizeof *w2);
    double *C2 = calloc(9 * (size_t)m->nmax, sizeof *C2), *e2 = calloc(3 * (size_t)m->nmax, sizeof *e2);
    tu_rng rng = {11u + (unsigned)ci};
    double worst = 0;
    for (double t = 1.0; t < 45.0; t += 3.7) {
      bd_instant in;
      int n;
      double l;
      bd_deploy_length(m, t, &l, NULL, NULL);
      n = (int)floor(l / m->L);
      bd_instant_at_side(m, t, n, +1, &in);
      const int N = in.N;
      for (int k = 0; k < N; k++) { y[k] = tu_range(&rng, -0.3, 0.3); y[N + k] = tu_range(&rng, -0.2, 0.2); }
      ck_assert_int_eq(bd_ordern_accel(m, ws, &in, y, y + N, NULL, ud), 0);
      double P1, D1, P2, D2;
      bd_power(m, ws, o, &in, y, &P1, &D1);
      bd_power(m, ws, ob, &in, y, &P2, &D2);
      ck_assert_msg(memcmp(&P1, &P2, sizeof P1) == 0 && memcmp(&D1, &D2, sizeof D1) == 0,
                    "case %d t %g: power %.17g against %.17g, dissipation %.17g against %.17g", ci, t, P1, P2, D1, D2);
      ck_assert_msg(plain ? D1 == 0 : D1 > 0, "case %d: dissipation %g", ci, D1);
      ck_assert_msg(isfinite(P1) && P1 != 0, "case %d: power %g", ci, P1);
      const double h = 2e-5;
      double E[2], *yh = p2; /* scratch of 3 nmax >= 2 N */
      for (int sgn = 0; sgn < 2; sgn++) {
        bd_instant ih;
        double sg = sgn ? 1.0 : -1.0;
        bd_instant_at_side(m, t + sg * h, n, +1, &ih);
        for (int k = 0; k < N; k++) { yh[k] = y[k] + sg * h * y[N + k]; yh[N + k] = y[N + k] + sg * h * ud[k]; }
        bd_obs oh;
        ck_assert_int_eq(bd_observe(m, ws, o, &ih, yh, &oh), 0);
        E[sgn] = oh.total;
      }
      ck_assert_int_eq(bd_ordern_accel(m, ws, &in, y, y + N, NULL, ud), 0); /* ws: the wrench at (t, y) again */
      double dE = (E[1] - E[0]) / (2 * h), err = fabs(dE - (P1 - D1)) / (fabs(P1) + fabs(D1));
      if (err > worst) worst = err;
      ck_assert_msg(err <= 1e-6, "case %d t %g: dE/dt %.12g, P - D %.12g (rel %.2e)", ci, t, dE, P1 - D1, err);
      bd_obs a, b;
      ck_assert_int_eq(bd_observe(m, ws, o, &in, y, &a), 0);
      ck_assert_int_eq(bd_observe(m, ws, ob, &in, y, &b), 0);
      ck_assert_msg(memcmp(&a, &b, sizeof a) == 0, "case %d t %g: the observations differ", ci, t);
      bd_chain_velocities(m, &in, y, y + N, p1, v1, w1, C1);
      bd_beam_ends(m, &in, y, NULL, e1, NULL);
      bd_chain_velocities_ends(m, &in, y, y + N, p2, v2, w2, C2, e2);
      ck_assert(memcmp(p1, p2, 3 * (size_t)N * sizeof *p1) == 0 && memcmp(v1, v2, 3 * (size_t)N * sizeof *v1) == 0 &&
                memcmp(w1, w2, 3 * (size_t)N * sizeof *w1) == 0 && memcmp(C1, C2, 9 * (size_t)N * sizeof *C1) == 0 &&
                memcmp(e1, e2, 3 * (size_t)N * sizeof *e1) == 0);
    }
    printf("bd_power case %d: dE/dt against P - D within %.1e (relative)\n", ci, worst);
    free(y); free(ud); free(p1); free(v1); free(w1); free(C1); free(e1); free(p2); free(v2); free(w2); free(C2); free(e2);
    bd_observer_free(o);
    bd_observer_free(ob);
    bd_work_free(ws);
    bd_model_free(m);
  }
}
END_TEST

int main(void) {
  Suite *s = suite_create("beam");
  TCase *tc = tcase_create("statics");
  tcase_set_timeout(tc, 60);
  tcase_add_test(tc, static_bernoulli_euler);
  tcase_add_test(tc, static_timoshenko);
  tcase_add_test(tc, k2_values);
  tcase_add_test(tc, static_deploying_second_order);
  tcase_add_test(tc, smooth_root_continuity);
  tcase_add_test(tc, retraction_law_follows_continuum);
  tcase_add_test(tc, no_shared_state);
  tcase_add_test(tc, distributed_mass);
  tcase_add_test(tc, power_against_energy_rate);
  suite_add_tcase(s, tc);
  SRunner *sr = srunner_create(s);
  srunner_run_all(sr, CK_NORMAL);
  int nf = srunner_ntests_failed(sr);
  srunner_free(sr);
  return nf != 0;
}
