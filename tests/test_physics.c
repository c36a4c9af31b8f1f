/* Physics checks: Eq. 26 against the paper's print, the deployment end
 * rule against Bernoulli-Euler, the base reaction against statics and the
 * momentum balance, the deployment rates at the first instant. */
#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "boomdyn.h"
#include "statics.h"
#include "testutil.h"

static bd_model *compile(bd_spec *s) {
  char err[512];
  bd_model *m = bd_model_compile(s, err, sizeof err);
  ck_assert_msg(m != NULL, "%s", err);
  bd_spec_free(s);
  return m;
}

/* ---- Eq. 26: w3 = (0.0174533/600) [t - (300/pi) sin(pi t / 300)], t <= 600 s */

START_TEST(eq26_matches_the_paper) {
  bd_spec s;
  bd_spec_init(&s);
  s.kind = BD_BEAM_SPATIAL;
  s.beam.links = 2;
  s.beam.L = 5;
  s.beam.rho = 0.3644;
  s.beam.EI = 4447;
  s.rot.kind = BD_ROT_EQ26;
  s.rot.omega1 = 0.0174533;
  s.rot.t1 = 600;
  s.run.t_end = 700;
  bd_model *m = compile(&s);
  const double ts[] = {150, 300, 450, 600, 601};
  double worst = 0;
  for (int i = 0; i < 5; i++) {
    double t = ts[i], w[3], a[3];
    bd_base_motion(m, t, w, a);
    /* the paper's print, with its own constants */
    double wp = t <= 600 ? 0.0174533 / 600 * (t - 300 / M_PI * sin(M_PI * t / 300)) : 0.0174533;
    double ap = t <= 600 ? 0.0174533 / 600 * (1 - cos(M_PI * t / 300)) : 0.0;
    double ew = fabs(w[2] - wp) / fabs(wp), ea = ap != 0 ? fabs(a[2] - ap) / fabs(ap) : fabs(a[2]);
    printf("Eq. 26 at t = %5.0f s: w3 %.15e (paper %.15e), alpha3 %.15e (paper %.15e)\n", t, w[2], wp, a[2], ap);
    ck_assert_msg(ew <= 1e-12 && ea <= 1e-12, "t = %g: w3 rel err %.3g, alpha3 %.3g", t, ew, ea);
    ck_assert(w[0] == 0 && w[1] == 0 && a[0] == 0 && a[1] == 0);
    worst = fmax(worst, fmax(ew, ea));
  }
  /* alpha goes smoothly to zero at 600 s: no jump */
  double w[3], a1[3], a2[3];
  bd_base_motion(m, 600 - 1e-6, w, a1);
  bd_base_motion(m, 600 + 1e-6, w, a2);
  ck_assert_msg(fabs(a1[2] - a2[2]) < 1e-15, "alpha3 jumps at 600 s: %.3g -> %.3g", a1[2], a2[2]);
  /* the closed-form angle against Simpson's rule on the rate */
  for (int i = 0; i < 5; i++) {
    double t = ts[i], C[9], sum = 0;
    int n = 20000;
    for (int k = 0; k <= n; k++) {
      double tk = t * k / n, wk[3], ak[3];
      bd_base_motion(m, tk, wk, ak);
      sum += wk[2] * (k == 0 || k == n ? 1 : (k % 2 ? 4 : 2));
    }
    double ang = sum * t / n / 3;
    ck_assert_int_eq(bd_base_attitude(m, t, C), 0);
    /* rotation about b3: C_NB = R(b3, angle) */
    ck_assert_msg(fabs(C[0] - cos(ang)) <= 1e-12 && fabs(C[3] - sin(ang)) <= 1e-12,
                  "angle at %g s: cos %.15g sin %.15g vs Simpson's %.15g rad", t, C[0], C[3], ang);
  }
  printf("Eq. 26: largest relative difference from the print %.2e\n", worst);
  bd_model_free(m);
}
END_TEST

/* ---- the end rule: an extrusion stopped at kL ends with k links, d = 0 ----- */

static void wisp_beam(bd_spec *s, double L) {
  bd_spec_init(s);
  s->kind = BD_BEAM_PLANAR;
  s->beam.L = L;
  s->beam.rho = 0.3644;
  s->beam.EI = 4447.0;
}

START_TEST(extrusion_to_a_boundary_ends_flexible) {
  bd_spec s;
  wisp_beam(&s, 5.0);
  /* the paper's model: its root spring k2 at d = 0 matches a tip load exactly
   * (the smooth root is second order: tests/test_beam.c) */
  s.beam.mass_distributed = 0;
  s.beam.root_paper = 1;
  s.deploy.law = BD_DEPLOY_CONSTANT;
  s.deploy.start_length = 5;
  s.deploy.final_length = 20;
  s.deploy.speed = 0.1;
  s.run.hold = 20;
  bd_model *m = compile(&s);
  ck_assert_int_eq(m->end_event, 1);
  ck_assert_int_eq(bd_deploy_final_links(m), 4);
  ck_assert_int_eq(bd_deploy_links_at(m, m->t_stop - 1e-6), 3);
  ck_assert_int_eq(bd_deploy_links_at(m, m->t_stop + 1), 4);
  bd_instant in;
  bd_instant_fixed(m, m->t_stop + 1, &in);
  ck_assert_int_eq(in.n, 4);
  ck_assert_msg(fabs(in.d) <= 1e-12, "d = %.3g", in.d);
  /* the run: the last link comes out at the stop */
  bd_run_opts o;
  memset(&o, 0, sizeof o);
  bd_run_result r;
  ck_assert_int_eq(bd_run(m, &o, &r), 0);
  ck_assert_int_eq(r.n_final, 4);
  ck_assert_int_eq(r.st.extrusions, 3);
  /* the held chain under a tip load against Bernoulli-Euler at every particle */
  const double l = 20, EI = 4447, P = 1e-5 * 3 * EI / (l * l);
  m->force[1] = P;
  int N = in.N;
  double *q = calloc((size_t)N, sizeof *q), *pos = calloc(3 * (size_t)N, sizeof *pos);
  tu_equilibrium(m, &in, q);
  bd_chain_positions(m, &in, q, pos, NULL, NULL);
  double worst = 0;
  for (int k = 0; k < N; k++) {
    double x = (N - k) * 5.0, yb = P * x * x * (3 * l - x) / (6 * EI);
    worst = fmax(worst, fabs(pos[3 * k + 1] - yb) / yb);
  }
  printf("extrusion 5 -> 20 m, L = 5 m: %d links, d = %.1e at the end; static tip load vs Bernoulli-Euler: %.2e\n",
         in.n, in.d, worst);
  ck_assert_msg(worst <= 1e-8, "static deflection off Bernoulli-Euler by %.3g", worst);

  /* the base reaction at that static state: the load, and its moment about O */
  bd_work *ws = bd_work_alloc(N);
  bd_observer *ob = bd_observer_alloc(N);
  double *y = calloc(2 * (size_t)N, sizeof *y);
  memcpy(y, q, (size_t)N * sizeof *q);
  bd_obs o1;
  ck_assert_int_eq(bd_observe(m, ws, ob, &in, y, &o1), 0);
  double C[9 * 4], Fb[3], Mo[3];
  bd_chain_positions(m, &in, q, pos, NULL, C);
  for (int i = 0; i < 3; i++) Fb[i] = C[3 * i + 0] * m->force[0] + C[3 * i + 1] * m->force[1] + C[3 * i + 2] * m->force[2];
  const double *p1 = &pos[0];
  Mo[0] = p1[1] * Fb[2] - p1[2] * Fb[1];
  Mo[1] = p1[2] * Fb[0] - p1[0] * Fb[2];
  Mo[2] = p1[0] * Fb[1] - p1[1] * Fb[0];
  double ef = 0, em = 0;
  for (int i = 0; i < 3; i++) {
    ef = fmax(ef, fabs(o1.base_force[i] - Fb[i]) / P);
    em = fmax(em, fabs(o1.base_moment[i] - Mo[i]) / (P * l));
  }
  printf("base reaction at the static state: force %.3e, %.3e N (load %.3e, %.3e), moment %.6e N m (P l %.6e); "
         "rel err %.2e, %.2e\n",
         o1.base_force[0], o1.base_force[1], Fb[0], Fb[1], o1.base_moment[2], Mo[2], ef, em);
  ck_assert_msg(ef <= 1e-6 && em <= 1e-6, "base reaction off the static load: %.3g, %.3g", ef, em);
  free(q); free(pos); free(y);
  bd_work_free(ws);
  bd_observer_free(ob);
  bd_model_free(m);
}
END_TEST

/* ---- momentum balance: dP/dt = -F_base + loads + m g, dH_O/dt likewise ----- */

/* linear and angular momentum (about O) in N, B components */
static void momenta(const bd_model *m, const bd_instant *in, const double *q, const double *u, double *P,
                    double *H, double *pos, double *vel, double *om, double *C) {
  bd_chain_velocities(m, in, q, u, pos, vel, om, C);
  for (int i = 0; i < 3; i++) P[i] = H[i] = 0;
  for (int k = 0; k < in->N; k++) {
    const double *p = &pos[3 * k], *Ck = &C[9 * k], *I = &m->inertia[9 * k];
    double v[3], w[3], Iw[3], CtW[3];
    for (int i = 0; i < 3; i++) { v[i] = vel[3 * k + i]; w[i] = in->w[i] + om[3 * k + i]; }
    v[0] += in->w[1] * p[2] - in->w[2] * p[1];
    v[1] += in->w[2] * p[0] - in->w[0] * p[2];
    v[2] += in->w[0] * p[1] - in->w[1] * p[0];
    for (int i = 0; i < 3; i++) CtW[i] = Ck[i] * w[0] + Ck[3 + i] * w[1] + Ck[6 + i] * w[2];
    for (int i = 0; i < 3; i++) Iw[i] = I[3 * i] * CtW[0] + I[3 * i + 1] * CtW[1] + I[3 * i + 2] * CtW[2];
    double mk = m->mass[k];
    for (int i = 0; i < 3; i++) {
      P[i] += mk * v[i];
      H[i] += Ck[3 * i] * Iw[0] + Ck[3 * i + 1] * Iw[1] + Ck[3 * i + 2] * Iw[2];
    }
    H[0] += mk * (p[1] * v[2] - p[2] * v[1]);
    H[1] += mk * (p[2] * v[0] - p[0] * v[2]);
    H[2] += mk * (p[0] * v[1] - p[1] * v[0]);
  }
}

/* The external loads besides the base's on the chain: gravity and the body
 * forces and torques (the tip force; with distributed mass, its offset from
 * link 1's mass centre is the body torque), with pos, C from momenta(). */
static void body_loads(const bd_model *m, const bd_instant *in, const double *pos, const double *C, double F[3],
                       double M[3]) {
  for (int i = 0; i < 3; i++) F[i] = M[i] = 0;
  for (int k = 0; k < in->N; k++) {
    const double *p = &pos[3 * k], *Ck = &C[9 * k], mk = m->mass[k], *fk = &m->force[3 * k], *tk = &m->torque[3 * k];
    double f[3];
    for (int i = 0; i < 3; i++) {
      f[i] = mk * in->g[i] + Ck[3 * i] * fk[0] + Ck[3 * i + 1] * fk[1] + Ck[3 * i + 2] * fk[2];
      F[i] += f[i];
      M[i] += Ck[3 * i] * tk[0] + Ck[3 * i + 1] * tk[1] + Ck[3 * i + 2] * tk[2];
    }
    M[0] += p[1] * f[2] - p[2] * f[1];
    M[1] += p[2] * f[0] - p[0] * f[2];
    M[2] += p[0] * f[1] - p[1] * f[0];
  }
}

/* The balance dP/dt = -F_base + F, dH_O/dt = -M_base + M (N-derivatives in B
 * components: central differences of P, H at t -+ h, plus w x): the largest
 * residual, and in *scale the largest rate. */
static double balance(const double w[3], const double *Pm, const double *P0, const double *Pp, const double *Hm,
                      const double *H0, const double *Hp, double h, const bd_obs *o, const double F[3],
                      const double M[3], double *scale) {
  double e = 0, sc = 0;
  for (int i = 0; i < 3; i++) {
    int j = (i + 1) % 3, k = (i + 2) % 3;
    double dP = (Pp[i] - Pm[i]) / (2 * h) + w[j] * P0[k] - w[k] * P0[j];
    double dH = (Hp[i] - Hm[i]) / (2 * h) + w[j] * H0[k] - w[k] * H0[j];
    e = fmax(e, fmax(fabs(dP - (-o->base_force[i] + F[i])), fabs(dH - (-o->base_moment[i] + M[i]))));
    sc = fmax(sc, fmax(fabs(dP), fabs(dH)));
  }
  *scale = sc;
  return e;
}

/* A random state of a model at an instant with its accelerations and its
 * observation (the base reaction), and the buffers the momenta need. */
typedef struct mstate {
  int N;
  double *q, *u, *a, *qp, *up, *pos, *vel, *om, *C, *y;
  bd_work *ws;
  bd_observer *ob;
  bd_obs o;
} mstate;

static void mstate_init(mstate *st, const bd_model *m, const bd_instant *in, tu_rng *rng) {
  const int N = st->N = in->N;
  size_t n = (size_t)N;
  st->q = calloc(n, sizeof(double)), st->u = calloc(n, sizeof(double)), st->a = calloc(n, sizeof(double));
  st->qp = calloc(n, sizeof(double)), st->up = calloc(n, sizeof(double)), st->y = calloc(2 * n, sizeof(double));
  st->pos = calloc(3 * n, sizeof(double)), st->vel = calloc(3 * n, sizeof(double));
  st->om = calloc(3 * n, sizeof(double)), st->C = calloc(9 * n, sizeof(double));
  for (int k = 0; k < N; k++) { st->q[k] = tu_range(rng, -0.4, 0.4); st->u[k] = tu_range(rng, -0.5, 0.5); }
  st->ws = bd_work_alloc(N);
  st->ob = bd_observer_alloc(N);
  ck_assert_int_eq(bd_ordern_accel(m, st->ws, in, st->q, st->u, NULL, st->a), 0);
  memcpy(st->y, st->q, n * sizeof(double));
  memcpy(st->y + N, st->u, n * sizeof(double));
  ck_assert_int_eq(bd_observe(m, st->ws, st->ob, in, st->y, &st->o), 0);
}

/* the state a time sg h along the motion (second order): qp, up */
static void mstate_shift(mstate *st, int sg, double h) {
  for (int k = 0; k < st->N; k++) {
    st->qp[k] = st->q[k] + sg * h * st->u[k] + 0.5 * h * h * st->a[k];
    st->up[k] = st->u[k] + sg * h * st->a[k];
  }
}

static void mstate_free(mstate *st) {
  free(st->q); free(st->u); free(st->a); free(st->qp); free(st->up); free(st->pos); free(st->vel); free(st->om);
  free(st->C); free(st->y);
  bd_work_free(st->ws);
  bd_observer_free(st->ob);
}

START_TEST(base_reaction_momentum_balance) {
  tu_rng rng = {2718};
  double worst = 0;
  for (int trial = 0; trial < 6; trial++) {
    bd_spec s;
    bd_spec_init(&s);
    s.kind = trial % 2 ? BD_BEAM_SPATIAL : BD_BEAM_PLANAR;
    s.beam.links = 5;
    s.beam.L = 0.7;
    s.beam.rho = 0.9;
    s.beam.EI = 3.0;
    s.beam.damping = 0.05;
    s.beam.tip_mass = 0.4;
    s.beam.tip_inertia[0] = 0.01; s.beam.tip_inertia[1] = 0.02; s.beam.tip_inertia[2] = 0.03;
    s.beam.tip_force[1] = 0.3; s.beam.tip_force[2] = trial % 2 ? -0.2 : 0;
    s.anchor_d = 0.4;
    s.rot.kind = BD_ROT_CONSTANT;
    s.rot.omega[0] = 0; s.rot.omega[1] = 0; s.rot.omega[2] = 0.8;
    s.gravity[0] = 0.3; s.gravity[1] = -1.1; s.gravity[2] = trial % 2 ? 0.5 : 0;
    s.run.t_end = 1;
    bd_model *m = compile(&s);
    double t = tu_range(&rng, 0, 3);
    bd_instant in;
    bd_instant_at(m, t, 0, &in);
    mstate st;
    mstate_init(&st, m, &in, &rng);
    /* d/dt of the momenta along the motion, by central differences */
    const double h = 3e-6; /* the difference error is O(h^2), its round-off ~1e-16/h: both ~1e-9 here */
    double Pp[3], Hp[3], Pm[3], Hm[3], P0[3], H0[3];
    for (int sg = -1; sg <= 1; sg += 2) {
      mstate_shift(&st, sg, h);
      momenta(m, &in, st.qp, st.up, sg > 0 ? Pp : Pm, sg > 0 ? Hp : Hm, st.pos, st.vel, st.om, st.C);
    }
    momenta(m, &in, st.q, st.u, P0, H0, st.pos, st.vel, st.om, st.C);
    double F[3], M[3], sc;
    body_loads(m, &in, st.pos, st.C, F, M);
    double e = balance(in.w, Pm, P0, Pp, Hm, H0, Hp, h, &st.o, F, M, &sc);
    printf("momentum balance, %s beam with tip body, spin, gravity, tip load: residual %.2e of %.3e\n",
           trial % 2 ? "spatial" : "planar", e, sc);
    worst = fmax(worst, e / sc);
    mstate_free(&st);
    bd_model_free(m);
  }
  ck_assert_msg(worst <= 1e-7, "momentum balance residual %.3g", worst);
}
END_TEST

/* ---- the smooth root's loads at the exit O: the momentum of beam and OA ----
 * A deploying beam (Eq. 20: d' and d'' nonzero) with the smooth root: the
 * wrench the base applies at O (bd_observe: base_force = -F_O, base_moment =
 * -M_O) changes the momenta of the chain and of the segment OA, whose
 * material (rho d) moves rigidly with B and outward at d' along e:
 *   P_OA = rho d (w x (d/2) e + d' e),  H_OA,O = rho (d^3/3) e x (w x e),
 * both along the motion, d(t) from the law; gravity acts on both.  The beam
 * outside O gains mass at the rate rho d' with the exit velocity d' e: its
 * momentum grows by rho d'^2 e more than the forces on it give (without that
 * term the axial component is off by exactly rho d'^2). */
static void oa_momenta(const bd_model *m, const bd_instant *in, const double *q, const double *u, double *P,
                       double *H, double *pos, double *vel, double *om, double *C) {
  momenta(m, in, q, u, P, H, pos, vel, om, C);
  /* OA along e = b1, w = w3 b3: w x (x e) = w3 x b2, e x (w x e) = w3 b3 */
  P[0] += m->rho * in->d * in->dd;
  P[1] += m->rho * in->d * in->w[2] * in->d / 2;
  H[2] += m->rho * in->d * in->d * in->d / 3 * in->w[2];
}

START_TEST(exit_wrench_momentum_balance) {
  tu_rng rng = {31415};
  double worst = 0;
  for (int trial = 0; trial < 4; trial++) {
    bd_spec s;
    bd_spec_init(&s); /* distributed mass, smooth root */
    s.kind = trial % 2 ? BD_BEAM_SPATIAL : BD_BEAM_PLANAR;
    s.beam.L = 0.7;
    s.beam.rho = 0.9;
    s.beam.EI = 3.0;
    s.beam.damping = 0.05;
    s.beam.tip_mass = 0.4;
    s.beam.tip_force[1] = 0.3;
    s.rot.kind = BD_ROT_CONSTANT;
    s.rot.omega[0] = 0; s.rot.omega[1] = 0; s.rot.omega[2] = 0.8;
    s.gravity[2] = trial % 2 ? 0.5 : 0; /* along the spin: steady in B */
    s.gravity[0] = 0.3;
    s.deploy.law = BD_DEPLOY_EQ20;
    s.deploy.v_max = 0.3;
    s.deploy.t_max = 20;
    s.deploy.start_length = 2.1;
    s.deploy.final_length = 6;
    s.run.hold = 1;
    bd_model *m = compile(&s);
    ck_assert(m->smooth && m->distributed);
    double t = tu_range(&rng, 1, 10);
    int n = bd_deploy_links_at(m, t);
    bd_instant in, ip, im;
    bd_instant_at(m, t, n, &in);
    ck_assert(in.d > 0.01 && in.d < 0.69 && in.ddd != 0);
    const double h = 3e-6;
    bd_instant_at(m, t + h, n, &ip);
    bd_instant_at(m, t - h, n, &im);
    mstate st;
    mstate_init(&st, m, &in, &rng);
    double Pp[3], Hp[3], Pm[3], Hm[3], Pc[3], Hc[3];
    for (int sg = -1; sg <= 1; sg += 2) {
      mstate_shift(&st, sg, h);
      oa_momenta(m, sg > 0 ? &ip : &im, st.qp, st.up, sg > 0 ? Pp : Pm, sg > 0 ? Hp : Hm, st.pos, st.vel, st.om,
                 st.C);
    }
    oa_momenta(m, &in, st.q, st.u, Pc, Hc, st.pos, st.vel, st.om, st.C); /* last: pos, C at t for the loads below */
    /* besides the chain's: OA's weight (rho d g, rho d^2/2 e x g about O) and
     * the momentum the mass flow brings in, rho d' (d' e) */
    double F[3], M[3], sc, w = m->rho * in.d, r2 = m->rho * in.d * in.d / 2;
    body_loads(m, &in, st.pos, st.C, F, M);
    for (int i = 0; i < 3; i++) F[i] += w * in.g[i];
    M[1] += -r2 * in.g[2];
    M[2] += r2 * in.g[1];
    F[0] += m->rho * in.dd * in.dd;
    double e = balance(in.w, Pm, Pc, Pp, Hm, Hc, Hp, h, &st.o, F, M, &sc);
    printf("exit wrench: momentum balance of chain and OA, %s smooth root, n = %d, d = %.3f m, d' = %.3f, "
           "d'' = %.3g: residual %.2e of %.3e\n", trial % 2 ? "spatial" : "planar", n, in.d, in.dd, in.ddd, e, sc);
    worst = fmax(worst, e / sc);
    mstate_free(&st);
    bd_model_free(m);
  }
  ck_assert_msg(worst <= 1e-7, "momentum balance residual %.3g", worst);
}
END_TEST

/* ---- the deployment's rates at its first instant: the right-hand limit ---- */

START_TEST(rates_at_the_first_instant) {
  bd_spec s;
  wisp_beam(&s, 5.0);
  s.deploy.law = BD_DEPLOY_CONSTANT;
  s.deploy.start_length = 7;
  s.deploy.final_length = 22;
  s.deploy.speed = 0.25;
  s.run.hold = 1;
  bd_model *m = compile(&s);
  bd_instant in;
  bd_instant_at(m, m->t_start, 1, &in);
  ck_assert_msg(in.dd == 0.25 && in.ddd == 0, "d' %.17g, d'' %.17g at t_start", in.dd, in.ddd);
  /* the anchor's Coriolis term needs d': a_A = 2 w x d' e + ... (none here: no spin) */
  double l, ld, ldd;
  bd_deploy_state(m, m->t_stop, -1, &l, &ld, &ldd);
  ck_assert_msg(ld == 0.25 && fabs(l - 22) < 1e-12, "left limit at the stop: l %.17g, l' %.17g", l, ld);
  bd_deploy_state(m, m->t_stop, +1, &l, &ld, &ldd);
  ck_assert_msg(ld == 0 && l == m->l_stop, "right limit at the stop: l %.17g, l' %.17g", l, ld);
  bd_model_free(m);
  /* a table law that moves at once */
  wisp_beam(&s, 5.0);
  s.deploy.law = BD_DEPLOY_TABLE;
  s.deploy.start_length = 5;
  s.deploy.final_length = 30;
  s.deploy.ntab = 2;
  s.deploy.tab_t = malloc(2 * sizeof(double));
  s.deploy.tab_v = malloc(2 * sizeof(double));
  s.deploy.tab_t[0] = 0; s.deploy.tab_t[1] = 100;
  s.deploy.tab_v[0] = 0.2; s.deploy.tab_v[1] = 0.4;
  s.rot.kind = BD_ROT_CONSTANT;
  s.rot.omega[2] = 0.1;
  s.run.hold = 1;
  m = compile(&s);
  bd_instant_at(m, m->t_start, 1, &in);
  ck_assert_msg(fabs(in.dd - 0.2) < 1e-15 && fabs(in.ddd - 0.002) < 1e-15, "table: d' %.17g, d'' %.17g", in.dd,
                in.ddd);
  /* Coriolis: 2 w x (d' e) = 2 * 0.1 * 0.2 b2 in a_A */
  ck_assert_msg(fabs(in.aA[1] - 2 * 0.1 * 0.2) < 1e-15, "a_A[1] = %.17g", in.aA[1]);
  bd_model_free(m);
}
END_TEST

int main(void) {
  Suite *s = suite_create("physics");
  TCase *tc = tcase_create("issue8");
  tcase_set_timeout(tc, 120);
  tcase_add_test(tc, eq26_matches_the_paper);
  tcase_add_test(tc, extrusion_to_a_boundary_ends_flexible);
  tcase_add_test(tc, base_reaction_momentum_balance);
  tcase_add_test(tc, exit_wrench_momentum_balance);
  tcase_add_test(tc, rates_at_the_first_instant);
  suite_add_tcase(s, tc);
  SRunner *sr = srunner_create(s);
  srunner_run_all(sr, CK_NORMAL);
  int nf = srunner_ntests_failed(sr);
  srunner_free(sr);
  return nf ? 1 : 0;
}
