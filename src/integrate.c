/* The CVODE driver (docs/theory.md, "Deployment" and "Integration"): the
 * order-n routine is the right-hand side; link extrusion and retraction are
 * root-finding events on d(t), each followed by a rebuild of the solver for
 * the new state size (SUNDIALS 6 cannot resize); the prescribed motion's
 * corners (rate-law ends, table knots, spin-up ends) are stop times followed
 * by a re-init.  CVODE runs in one-step mode: after every internal step the
 * run observes the state (maxima over every step, refined between steps by the
 * interpolant), output rows are interpolated at their exact times, and the
 * work done on the beam and the energy dissipated are integrated with the
 * state as two extra components (energy balance; CVODE has no quadratures,
 * and these have no error control of their own: they follow the state's steps). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include <arkode/arkode_arkstep.h>
#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunlinsol/sunlinsol_spgmr.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include "boomdyn.h"
#include "linalg.h"
#include "nvfast.h"
#include "output.h"

/* quantities whose maximum is tracked over every step */
enum { PK_TIP, PK_MOMENT, PK_AXIAL, PK_BFORCE, PK_BMOMENT, PK_THRUST, PK_LDD, PK_COUNT };

/* The solver's vector: q, u (N each), W_in and D since the build, then with
 * control (issue 13) the thrust's impulse since the build, then for a
 * feedback deployment l and l'.  NX_MAX: the most components after q, u. */
#define NX_MAX 5
#define X_IMP 2 /* offsets after 2N */
#define X_LEN 3

typedef struct peak {
  double best, t_best, len_best;
  double f[3];             /* the samples of the last three step ends (ring order) */
} peak;

/* A stretch of rows over which a quantity is conserved: its first value, the
 * largest deviation from it and the energy scale so far; drift NaN until a
 * span has been seen. */
typedef struct span {
  int open;
  double x0, dev, scale, drift;
} span;

typedef struct sim {
  const bd_model *m;
  const bd_run_opts *o;
  bd_work *ws, *wp;      /* right-hand side; preconditioner factors */
  bd_dense *dw;
  bd_remap *rm;
  bd_observer *ob;
  bd_modal *modal;       /* modal hook: --method modal, its own rhs and observations; NULL otherwise */
  bd_control *ctl;       /* control (issue 13): NULL when the model has none */
  double lx[2];          /* feedback: l, l' at the last step end (or event) */
  int ctlfail;           /* the controller failed (at ctlfail_t): ctlerr says why */
  double ctlfail_t;
  char ctlerr[600];
  int n, N, nfinal;      /* links out, bodies, links of the final phase */
  double *y, *ynew, *arm, *tmp, *tmp2; /* [2 nmax] and [nmax] scratch */
  double gamma;
  double tseg_end;       /* the stop time ahead: the motion's left-hand limits there */
  SUNContext ctx;
  void *cv;              /* the integrator: CVODE's memory, or ARKStep's when ark */
  int ark;               /* run.solver esdirk3-pgmres: ARKStep ESDIRK3(2) */
  N_Vector yv, vtmp, vtmp2;   /* [2N + 2]: q, u, then W_in, D since the build */
  N_Vector atol;
  bd_observer *obr;      /* kinematics scratch of the right-hand side (applied loads) */
  SUNMatrix A;
  SUNLinearSolver LS;
  SUNNonlinearSolver NLS;
  char cverr[300];
  bd_run_stats st;
  /* the solver's last right-hand side: its time, chain, instant and state, and
   * what a step-end observation takes from its order-n pass (step_end_loads) */
  struct { double t, F[3], M[3], *y, *cs; int N, ok; bd_instant in; } lf;
  /* the last three step ends of this segment: t, y, y' (ring) */
  double rt[3], *ry[3], *ryd[3];
  int rydok[3];
  int nring, iring;
  peak pk[PK_COUNT];
  /* energy bookkeeping: work and dissipation before this solver build,
   * event jumps so far, the balance and the drift spans */
  double W0, D0, I0, J, E0, bal_max, bal_scale;
  double wscale;         /* the energy scale of the work integrals' error test (J) */
  int qvalid;            /* the solver's quadrature counts from W0, D0 (0 once folded) */
  span espan, jspan;     /* the energy's and the Jacobi integral's conserved spans */
  /* shapes: evenly spaced snapshots, and the state at the largest root moment */
  int nsnap, isnap;
  double tsnap0, dtsnap;
  double *yworst, tworst, worst_moment, lworst[2];
  int nworst, worst_q;   /* the shape kept: at the largest root moment, or tension for a tether */
  /* ParaView frames: the next frame's time, the interval (0: every row) */
  double tvtk, dtvtk;
  long kvtk;
  char ferr[512];        /* an output file that could not be written */
  double t_row;          /* time of the last history row written */
  long nrows;            /* output rows so far */
  int skip_row;          /* a continued run: its first row is the earlier run's last, already written */
  /* the case's reference values: the previous row, to interpolate between rows */
  int have_prev;
  double prev_t, prev_len, prev_q[BD_MAXREF];
} sim;

static double now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

/* components after q, u in the solver's vector: the integrals outside the
 * error test (W_in, D, the impulse), then l, l'; and the vector's length */
static int nquad_of(const sim *s) { return 2 + (s->m->controlled ? 1 : 0); }
static int nx_of(const sim *s) { return nquad_of(s) + (s->m->feedback ? 2 : 0); }
static int ny_of(const sim *s) { return 2 * s->N + nx_of(s); }
/* l, l' in a state of the solver's layout (feedback), else NULL */
static const double *xlen(const sim *s, const double *y) { return s->m->feedback ? y + 2 * s->N + X_LEN : NULL; }
/* s->y's l, l' from s->lx (after an event changed N, or at a start) */
static void put_lx(sim *s) {
  if (s->m->feedback) { s->y[2 * s->N + X_LEN] = s->lx[0]; s->y[2 * s->N + X_LEN + 1] = s->lx[1]; }
}
/* The solver's vector from s->y and s->lx, the integrals from zero (a build
 * or re-init: they count from W0, D0, I0) */
static void load_solver_vector(sim *s) {
  double *yv = N_VGetArrayPointer(s->yv);
  put_lx(s);
  memcpy(yv, s->y, (size_t)ny_of(s) * sizeof(double));
  for (int i = 2 * s->N; i < 2 * s->N + nquad_of(s); i++) yv[i] = 0.0;
}
static int side_at(const sim *s, double t) { return t >= s->tseg_end ? -1 : +1; }

/* The instant the dynamics sees at t: at the stop time ahead the left-hand
 * limits of the prescribed motion (the interval being integrated ends there). */
static void instant(const sim *s, double t, bd_instant *in) {
  bd_instant_at_side(s->m, t, s->n, side_at(s, t), in);
}

/* The configuration at t of a chain of n links without the control's l''
 * and thrust: d, d' from x = (l, l') of a feedback deployment, else from the
 * prescribed law (x unused).  Positions, velocities, energies, the remap. */
static void kin_instant(const sim *s, double t, int n, const double *x, int side, bd_instant *in) {
  bd_instant_of_state(s->m, t, n, side, x, 0.0, in);
}

/* The deployed length at t: the state's (feedback), else the law's. */
static double cur_length(const sim *s, double t) {
  double l = s->lx[0];
  if (!s->m->feedback) bd_deploy_length(s->m, t, &l, NULL, NULL);
  return l;
}

/* The full instant at t for state y: with control (control.c) l'' of the law
 * and the tip thrust.  udot (may be NULL): the order-n accelerations there.
 * 0; -1 a pivot not positive; -2 the controller failed (s->ctlerr). */
static int sim_instant(sim *s, double t, const double *y, int side, bd_instant *in, double *udot,
                       bd_control_out *co) {
  if (!s->m->controlled) {
    bd_instant_at_side(s->m, t, s->n, side, in);
    if (co) { memset(co, 0, sizeof *co); co->ldd = in->ddd; }
    return udot && bd_ordern_accel(s->m, s->ws, in, y, y + s->N, NULL, udot) ? -1 : 0;
  }
  bd_control_out tmp;
  int rc = bd_control_instant(s->m, s->ctl, s->ws, t, s->n, side, y, y + s->N, xlen(s, y), in, udot,
                              co ? co : &tmp, s->ctlerr, sizeof s->ctlerr);
  if (rc == -2 && !s->ctlfail) { s->ctlfail = 1; s->ctlfail_t = t; }
  return rc;
}

/* modal hook: the modal model's observation at t, the same sides */
static int modal_observe(const sim *s, double t, const double *y, bd_obs *ob) {
  bd_modal_instant mi;
  bd_modal_instant_at(s->m, t, t >= s->tseg_end ? -1 : +1, &mi);
  int rc = bd_modal_observe(s->modal, &mi, y, ob);
  ob->length_rate = mi.ld;
  ob->length_accel = mi.ldd;
  return rc;
}

/* the loads at a step end: order-n, or the modal model (the modal hook) */
static int observe_loads(sim *s, double t, const double *y, bd_obs *ob) {
  if (s->modal) return modal_observe(s, t, y, ob);
  bd_instant in;
  if (!s->m->controlled) {
    instant(s, t, &in);
    return bd_observe_loads(s->m, s->ws, s->ob, &in, y, ob);
  }
  bd_control_out co;
  if (sim_instant(s, t, y, side_at(s, t), &in, NULL, &co)) return -1;
  if (bd_observe_loads(s->m, s->ws, s->ob, &in, y, ob)) return -1;
  memcpy(ob->thrust, co.thrust, sizeof ob->thrust);
  ob->thrust_norm = v3_norm(co.thrust);
  return 0;
}

/* ---- CVODE callbacks ------------------------------------------------------ */

static int rhs(double t, N_Vector yv, N_Vector ydot, void *ud) {
  sim *s = ud;
  const double *y = N_VGetArrayPointer(yv);
  double *yd = N_VGetArrayPointer(ydot);
  const int N = s->N;
  if (s->modal) { /* modal hook: z', z''; no work/dissipation quadrature */
    bd_modal_instant mi;
    bd_modal_instant_at(s->m, t, t >= s->tseg_end ? -1 : +1, &mi);
    memcpy(yd, y + N, (size_t)N * sizeof(double));
    yd[2 * N] = yd[2 * N + 1] = 0.0;
    return bd_modal_accel(s->modal, &mi, y, y + N, yd + N) ? 1 : 0;
  }
  bd_instant in;
  if (s->m->controlled) { /* control (issue 13): l'' and the thrust from the state */
    bd_control_out co;
    int rc = sim_instant(s, t, y, side_at(s, t), &in, s->dw ? s->tmp : yd + N, &co);
    /* a controller that fails (rc -2) at a trial point: recoverable, CVODE
     * tries a shorter step; the run loop ends the run when it fails at a step
     * end, or keeps failing just ahead of one */
    if (rc || (s->dw && bd_dense_accel(s->m, s->dw, &in, y, y + N, yd + N))) return 1;
    memcpy(yd, y + N, (size_t)N * sizeof(double));
    bd_power(s->m, s->ws, s->obr, &in, y, &yd[2 * N], &yd[2 * N + 1]);
    yd[2 * N] += co.power;
    yd[2 * N + X_IMP] = v3_norm(co.thrust);
    if (s->m->feedback) { yd[2 * N + X_LEN] = y[2 * N + X_LEN + 1]; yd[2 * N + X_LEN + 1] = co.ldd; }
    return 0;
  }
  instant(s, t, &in);
  memcpy(yd, y + N, (size_t)N * sizeof(double)); /* q' = u */
  int rc = s->dw ? bd_dense_accel(s->m, s->dw, &in, y, y + N, yd + N) ||
                       bd_ordern_accel(s->m, s->ws, &in, y, y + N, NULL, s->tmp) /* root wrench */
                 : bd_ordern_accel(s->m, s->ws, &in, y, y + N, NULL, yd + N);
  if (rc) { s->lf.ok = 0; return 1; } /* recoverable: CVODE retries with a smaller step */
  /* W_in' and D' (docs/theory.md, Energy) from the root wrench of this pass */
  bd_power(s->m, s->ws, s->obr, &in, y, &yd[2 * N], &yd[2 * N + 1]);
  /* kept for the observation at the step end (step_end_loads) */
  s->lf.t = t;
  s->lf.N = N;
  s->lf.in = in;
  memcpy(s->lf.y, y, 2 * (size_t)N * sizeof(double));
  memcpy(s->lf.cs, s->ws->cs, 2 * (size_t)N * sizeof(double));
  v3_copy(s->lf.F, s->ws->root_force);
  v3_copy(s->lf.M, s->ws->root_moment);
  s->lf.ok = 1;
  return 0;
}

/* d(t) - L (extrusion: a link comes out) or d(t) (retraction: one goes in) */
static int roots(double t, N_Vector yv, double *g, void *ud) {
  sim *s = ud;
  double l;
  if (s->m->feedback) { /* both ways: d - L rising (a link comes out), d falling (one goes in) */
    double d = N_VGetArrayPointer(yv)[2 * s->N + X_LEN] - s->n * s->m->L;
    g[0] = d - s->m->L;
    g[1] = d;
    return 0;
  }
  bd_deploy_length(s->m, t, &l, NULL, NULL);
  double d = l - s->n * s->m->L;
  g[0] = s->m->dep.retract ? d : d - s->m->L;
  return 0;
}

/* Preconditioner (docs/theory.md, Integration): J ~ [[0, I], [-M^-1 K, -M^-1 C]];
 * (I - gamma J)^-1 by one articulated-body factorization with armature
 * D = gamma C + gamma^2 K, O(N). */
static int psetup(double t, N_Vector yv, N_Vector fy, int jok, int *jcur, double gamma, void *ud) {
  (void)fy; (void)jok;
  sim *s = ud;
  const double *y = N_VGetArrayPointer(yv);
  bd_instant in;
  kin_instant(s, t, s->n, xlen(s, y), side_at(s, t), &in); /* the mass matrix: no l'', no thrust */
  for (int k = 0; k < s->N; k++) {
    double kk = bd_joint_stiffness(s->m, &in, k);
    s->tmp2[k] = kk;
    s->arm[k] = gamma * (s->m->damp[k] + s->m->beta * kk) + gamma * gamma * kk;
  }
  s->gamma = gamma;
  *jcur = 1;
  return bd_ordern_factor(s->m, s->wp, &in, y, s->arm) ? 1 : 0;
}

static int psolve(double t, N_Vector yv, N_Vector fy, N_Vector rv, N_Vector zv, double gamma, double delta,
                  int lr, void *ud) {
  (void)t; (void)yv; (void)fy; (void)delta; (void)lr;
  sim *s = ud;
  const int N = s->N;
  const double *b = N_VGetArrayPointer(rv);
  double *z = N_VGetArrayPointer(zv);
  double g = s->gamma;
  (void)gamma; /* the factors were built for s->gamma */
  /* x_u = b_u - (M + D)^-1 (D b_u + gamma K b_q),  x_q = b_q + gamma x_u */
  for (int k = 0; k < N; k++) s->tmp[k] = s->arm[k] * b[N + k] + g * s->tmp2[k] * b[k];
  bd_ordern_solve(s->m, s->wp, N, s->tmp, z + N);
  for (int k = 0; k < N; k++) {
    z[N + k] = b[N + k] - z[N + k];
    z[k] = b[k] + g * z[N + k];
  }
  for (int i = 2 * N; i < 2 * N + nx_of(s); i++) z[i] = b[i]; /* W_in, D, impulse, l, l': identity */
  return 0;
}

static void errh(int code, const char *module, const char *function, char *msg, void *ud) {
  sim *s = ud;
  if (code < 0) snprintf(s->cverr, sizeof s->cverr, "%s: %s: %s", module, function, msg);
}

/* ---- one interface over CVODE and ARKStep ---------------------------------
 * The two share the callbacks (rhs, roots, psetup, psolve have the same
 * signatures and the same I - gamma J), the return codes of a step (0, 1 at
 * the stop time, 2 at a root) and the dense output in the last step. */

static int ode_dky(const sim *s, double t, int k, N_Vector v) {
  return s->ark ? ARKStepGetDky(s->cv, t, k, v) : CVodeGetDky(s->cv, t, k, v);
}
static long ode_nsteps(const sim *s) {
  long v = 0;
  if (s->cv && (s->ark ? ARKStepGetNumSteps(s->cv, &v) : CVodeGetNumSteps(s->cv, &v))) v = 0;
  return v;
}
static int ode_step(sim *s, double tstop, double *tret) {
  if (s->ark) {
    ARKStepSetStopTime(s->cv, tstop);
    return ARKStepEvolve(s->cv, tstop, s->yv, tret, ARK_ONE_STEP);
  }
  CVodeSetStopTime(s->cv, tstop);
  return CVode(s->cv, tstop, s->yv, tret, CV_ONE_STEP);
}
static int ode_rootinfo(const sim *s, int *found) {
  return s->ark ? ARKStepGetRootInfo(s->cv, found) : CVodeGetRootInfo(s->cv, found);
}
static int ode_reinit(sim *s, double t) {
  return s->ark ? ARKStepReInit(s->cv, NULL, rhs, t, s->yv) : CVodeReInit(s->cv, t, s->yv);
}

/* ---- solver lifetime ------------------------------------------------------ */

static void collect_stats_ark(sim *s) {
  long v = 0, w = 0;
  if (ARKStepGetNumSteps(s->cv, &v) == ARK_SUCCESS) s->st.steps += v;
  if (ARKStepGetNumRhsEvals(s->cv, &w, &v) == ARK_SUCCESS) s->st.rhs_evals += v + w;
  if (ARKStepGetNumNonlinSolvIters(s->cv, &v) == ARK_SUCCESS) s->st.nonlin_iters += v;
  if (ARKStepGetNumNonlinSolvConvFails(s->cv, &v) == ARK_SUCCESS) s->st.nonlin_fails += v;
  if (ARKStepGetNumErrTestFails(s->cv, &v) == ARK_SUCCESS) s->st.err_fails += v;
  if (ARKStepGetNumLinIters(s->cv, &v) == ARK_SUCCESS) s->st.lin_iters += v;
  if (ARKStepGetNumJacEvals(s->cv, &v) == ARK_SUCCESS) s->st.jac_evals += v;
  if (ARKStepGetNumPrecEvals(s->cv, &v) == ARK_SUCCESS) s->st.prec_setups += v;
  if (ARKStepGetNumPrecSolves(s->cv, &v) == ARK_SUCCESS) s->st.prec_solves += v;
  if (ARKStepGetNumLinRhsEvals(s->cv, &v) == ARK_SUCCESS) s->st.rhs_evals += v;
}

static void collect_stats(sim *s) {
  if (!s->cv) return;
  if (s->ark) { collect_stats_ark(s); return; }
  long v = 0;
  if (CVodeGetNumSteps(s->cv, &v) == CV_SUCCESS) s->st.steps += v;
  if (CVodeGetNumRhsEvals(s->cv, &v) == CV_SUCCESS) s->st.rhs_evals += v;
  if (CVodeGetNumNonlinSolvIters(s->cv, &v) == CV_SUCCESS) s->st.nonlin_iters += v;
  if (CVodeGetNumNonlinSolvConvFails(s->cv, &v) == CV_SUCCESS) s->st.nonlin_fails += v;
  if (CVodeGetNumErrTestFails(s->cv, &v) == CV_SUCCESS) s->st.err_fails += v;
  if (s->LS) {
    if (CVodeGetNumLinIters(s->cv, &v) == CV_SUCCESS) s->st.lin_iters += v;
    if (CVodeGetNumJacEvals(s->cv, &v) == CV_SUCCESS) s->st.jac_evals += v;
    if (CVodeGetNumPrecEvals(s->cv, &v) == CV_SUCCESS) s->st.prec_setups += v;
    if (CVodeGetNumPrecSolves(s->cv, &v) == CV_SUCCESS) s->st.prec_solves += v;
    if (CVodeGetNumLinRhsEvals(s->cv, &v) == CV_SUCCESS) s->st.rhs_evals += v;
  }
}

static void solver_free(sim *s) {
  collect_stats(s);
  if (s->cv) { if (s->ark) ARKStepFree(&s->cv); else CVodeFree(&s->cv); }
  if (s->LS) SUNLinSolFree(s->LS);
  if (s->A) SUNMatDestroy(s->A);
  if (s->NLS) SUNNonlinSolFree(s->NLS);
  if (s->yv) N_VDestroy(s->yv);
  if (s->vtmp) N_VDestroy(s->vtmp);
  if (s->vtmp2) N_VDestroy(s->vtmp2);
  if (s->atol) N_VDestroy(s->atol);
  s->cv = NULL;
  s->LS = NULL;
  s->A = NULL;
  s->NLS = NULL;
  s->yv = s->vtmp = s->vtmp2 = s->atol = NULL;
}

/* Does the current phase end in an event the root function finds?  Not in
 * the final phase, nor before an extrusion's last link, which comes out at
 * t_stop (the root function only touches zero there). */
static int phase_has_root(const sim *s) {
  const bd_model *m = s->m;
  if (!m->deploying || s->modal) return 0; /* modal hook: l(t) is continuous, no events */
  if (m->feedback) return 2; /* both ways, as the law moves l */
  if (m->dep.retract) return s->n > s->nfinal;
  return s->n < s->nfinal - (m->end_event ? 1 : 0);
}

/* The energy scale of the work integrals' error test, from the model alone
 * (so a restart, or a plugin that is the built-in law, steps the same): what
 * the prescribed motion can give the beam, 1/2 m V^2 + m |g| l, V the largest
 * |w_B| l + |l'| + |v_O| at 64 instants from the deployment's start to the
 * end (a feedback deployment: at its longest length).  0 where nothing moves
 * the beam (a free release): the integrals then stay outside the error test. */
static double energy_scale(const bd_model *m) {
  double mt = 0, ext = 0, V = 0, g = v3_norm(m->gravity);
  for (int k = 0; k < m->nmax; k++) {
    mt += m->mass[k];
    if (!m->dpj) ext += v3_norm(&m->r1[3 * k]) + v3_norm(&m->r2[3 * k]);
  }
  if (m->dpj) ext = m->feedback ? m->dep.max_length : m->nlinks * m->L;
  double t0 = m->t_start, t1 = m->t_end >= t0 ? m->t_end : t0;
  for (int i = 0; i <= 64; i++) {
    double t = t0 + (t1 - t0) * i / 64.0, l = ext, ld = 0;
    bd_instant in;
    if (m->feedback) {
      bd_instant_fill(m, t, m->nlinks, 0.0, 0.0, 0.0, &in);
    } else {
      bd_instant_at(m, t, m->deploying ? bd_deploy_links_at(m, t) : m->nlinks, &in);
      if (m->dpj) l = in.n * m->L + in.d;
      ld = fabs(in.dd);
    }
    double v = v3_norm(in.w) * l + ld + v3_norm(in.vO);
    if (v > V) V = v;
  }
  return 0.5 * mt * V * V + mt * g * ext;
}

/* The solver's error weights: the state's 1/(rtol |y| + atol); W_in and D
 * with the absolute part rtol times the energy scale alone, so their test
 * does not depend on what they have summed since the solver was built; the
 * thrust's impulse (and W_in, D where no energy scale) a vanishing weight. */
static int ewt_fn(N_Vector y, N_Vector w, void *ud) {
  const sim *s = ud;
  const double *yy = N_VGetArrayPointer(y), *at = N_VGetArrayPointer(s->atol), rt = s->m->run.rtol;
  double *ww = N_VGetArrayPointer(w);
  const int n2 = 2 * s->N, nq = nquad_of(s), ny = ny_of(s);
  for (int i = 0; i < ny; i++) {
    if (i >= n2 && i < n2 + nq) /* outside the test: a vanishing weight (GMRES scales by the weights: not 0) */
      ww[i] = (i < n2 + 2 && s->wscale > 0) ? 1.0 / (rt * s->wscale) : 1.0 / (rt * fabs(yy[i]) + 1e300);
    else ww[i] = 1.0 / (rt * fabs(yy[i]) + at[i]);
  }
  return 0;
}

/* (Re)build CVODE for the current size at time t from s->y. */
static int solver_build(sim *s, double t) {
  const bd_model *m = s->m;
  const bd_run_spec *r = &m->run;
  solver_free(s);
  int n2 = 2 * s->N, ny = ny_of(s);
  s->yv = N_VNew_Serial(ny, s->ctx);
  s->vtmp = N_VNew_Serial(ny, s->ctx);
  s->vtmp2 = N_VNew_Serial(ny, s->ctx);
  s->atol = N_VNew_Serial(ny, s->ctx);
  if (!s->yv || !s->vtmp || !s->vtmp2 || !s->atol) return -1;
  double *at = N_VGetArrayPointer(s->atol);
  load_solver_vector(s);
  for (int i = 0; i < ny; i++) at[i] = r->atol; /* q, u; l, l' of a feedback deployment */
  /* the state's absolute tolerances; W_in and D are error-tested through
   * ewt_fn on the energy scale (docs/theory.md 8.4), so their error follows
   * the tolerance, not the step count; 1e300 here marks them */
  for (int i = n2; i < n2 + nquad_of(s); i++) at[i] = 1e300;
  /* fused vector operations: CVODE's linear combinations in one pass (its
   * work vectors are cloned from yv) */
  if (N_VEnableFusedOps_Serial(s->yv, SUNTRUE)) return -1;
  /* and the library's hot vector operations compiled optimized (nvfast.c) */
  if (bd_nvector_fast_ops(s->yv) || bd_nvector_fast_ops(s->vtmp) || bd_nvector_fast_ops(s->vtmp2) ||
      bd_nvector_fast_ops(s->atol))
    return -1;
  s->ark = r->solver == BD_SOLVER_ESDIRK3_PGMRES;
  if (s->ark) { /* ARKStep, the whole right-hand side implicit */
    s->cv = ARKStepCreate(NULL, rhs, t, s->yv, s->ctx);
    if (!s->cv) return -1;
    ARKStepSetErrHandlerFn(s->cv, errh, s);
    ARKStepSetUserData(s->cv, s);
    if (ARKStepSetTableNum(s->cv, ARKODE_ESDIRK324L2SA_4_2_3, ARKODE_ERK_NONE) != ARK_SUCCESS) return -1;
    if (ARKStepWFtolerances(s->cv, ewt_fn) != ARK_SUCCESS) return -1;
    ARKStepSetMaxNumSteps(s->cv, r->max_steps);
    if (r->max_step > 0) ARKStepSetMaxStep(s->cv, r->max_step);
    /* modal hook: no order-n preconditioner for the modal coordinates */
    s->LS = SUNLinSol_SPGMR(s->yv, s->modal ? SUN_PREC_NONE : SUN_PREC_LEFT, 30, s->ctx);
    if (!s->LS || ARKStepSetLinearSolver(s->cv, s->LS, NULL) != ARK_SUCCESS) return -1;
    if (!s->modal && ARKStepSetPreconditioner(s->cv, psetup, psolve) != ARK_SUCCESS) return -1;
    if (phase_has_root(s)) {
      int nr = phase_has_root(s), dir[2] = {m->dep.retract ? -1 : 1, -1};
      if (ARKStepRootInit(s->cv, nr, roots) != ARK_SUCCESS) return -1;
      ARKStepSetRootDirection(s->cv, dir);
      ARKStepSetNoInactiveRootWarn(s->cv);
    }
    s->qvalid = 1;
    s->st.reinits++;
    return 0;
  }
  s->cv = CVodeCreate(r->solver == BD_SOLVER_ADAMS ? CV_ADAMS : CV_BDF, s->ctx);
  if (!s->cv) return -1;
  CVodeSetErrHandlerFn(s->cv, errh, s);
  if (CVodeInit(s->cv, rhs, t, s->yv) != CV_SUCCESS) return -1;
  CVodeSetUserData(s->cv, s);
  if (CVodeWFtolerances(s->cv, ewt_fn) != CV_SUCCESS) return -1;
  CVodeSetMaxNumSteps(s->cv, r->max_steps);
  if (r->max_step > 0) CVodeSetMaxStep(s->cv, r->max_step);
  bd_solver_kind sk = r->solver;
  if (s->modal && sk == BD_SOLVER_BDF_PGMRES) sk = BD_SOLVER_BDF_DENSE; /* modal hook: no order-n preconditioner */
  switch (sk) {
  case BD_SOLVER_BDF_DENSE:
    s->A = SUNDenseMatrix(ny, ny, s->ctx);
    s->LS = SUNLinSol_Dense(s->yv, s->A, s->ctx);
    if (!s->A || !s->LS || CVodeSetLinearSolver(s->cv, s->LS, s->A) != CV_SUCCESS) return -1;
    break;
  case BD_SOLVER_BDF_GMRES:
  case BD_SOLVER_BDF2_PGMRES:
  case BD_SOLVER_BDF_PGMRES: {
    /* modal hook: no order-n preconditioner for the modal coordinates */
    int pre = sk != BD_SOLVER_BDF_GMRES && !s->modal;
    /* order <= 2: A-stable on the undamped joint modes (issue 9) */
    if (sk == BD_SOLVER_BDF2_PGMRES && CVodeSetMaxOrd(s->cv, 2) != CV_SUCCESS) return -1;
    s->LS = SUNLinSol_SPGMR(s->yv, pre ? SUN_PREC_LEFT : SUN_PREC_NONE, 30, s->ctx);
    if (!s->LS || CVodeSetLinearSolver(s->cv, s->LS, NULL) != CV_SUCCESS) return -1;
    if (pre && CVodeSetPreconditioner(s->cv, psetup, psolve) != CV_SUCCESS) return -1;
    break;
  }
  case BD_SOLVER_AUTO: /* resolved by bd_model_compile */
  case BD_SOLVER_ESDIRK3_PGMRES: /* ARKStep, above */
  case BD_SOLVER_ADAMS:
    s->NLS = SUNNonlinSol_FixedPoint(s->yv, 0, s->ctx);
    if (!s->NLS || CVodeSetNonlinearSolver(s->cv, s->NLS) != CV_SUCCESS) return -1;
    break;
  }
  if (phase_has_root(s)) {
    int nr = phase_has_root(s), dir[2] = {m->dep.retract ? -1 : 1, -1};
    if (CVodeRootInit(s->cv, nr, roots) != CV_SUCCESS) return -1;
    CVodeSetRootDirection(s->cv, dir);
    CVodeSetNoInactiveRootWarn(s->cv);
  }
  s->qvalid = 1;
  s->st.reinits++;
  return 0;
}

/* A corner of the prescribed motion with the same chain: restart CVODE's
 * history there (state and work carried over). */
static int solver_restart(sim *s, double t) {
  load_solver_vector(s);
  collect_stats(s); /* a re-init zeroes the solver's counters */
  if (ode_reinit(s, t) != CV_SUCCESS) return -1;
  s->qvalid = 1;
  s->st.reinits++;
  return 0;
}

/* Work and dissipation at t: from the solver's last step end (interp = 0) or
 * its interpolant at t (interp = 1). */
static void quad_at(sim *s, double t, int interp, double *W, double *D, double *I) {
  *W = s->W0;
  *D = s->D0;
  *I = s->I0;
  if (!s->qvalid || !s->cv) return;
  const double *v;
  if (interp) {
    if (ode_dky(s, t, 0, s->vtmp) != CV_SUCCESS) return;
    v = N_VGetArrayPointer(s->vtmp);
  } else {
    v = N_VGetArrayPointer(s->yv);
  }
  *W += v[2 * s->N];
  *D += v[2 * s->N + 1];
  if (s->m->controlled) *I += v[2 * s->N + X_IMP];
}

/* Before a rebuild or re-init at t: fold the quadrature into W0, D0. */
static void quad_fold(sim *s, double t) {
  double W, D, I;
  quad_at(s, t, 0, &W, &D, &I);
  s->W0 = W;
  s->D0 = D;
  s->I0 = I;
  s->qvalid = 0;
}

/* ---- invariants and maxima ------------------------------------------------ */

static double quantity(const bd_obs *ob, int i) {
  switch (i) {
  case PK_TIP: return ob->tip_deflection;
  case PK_MOMENT: return ob->root_moment_bending;
  case PK_AXIAL: return fabs(ob->axial_force);
  case PK_BFORCE: return sqrt(ob->base_force[0] * ob->base_force[0] + ob->base_force[1] * ob->base_force[1] +
                              ob->base_force[2] * ob->base_force[2]);
  case PK_THRUST: return ob->thrust_norm;
  case PK_LDD: return fabs(ob->length_accel);
  default: return sqrt(ob->base_moment[0] * ob->base_moment[0] + ob->base_moment[1] * ob->base_moment[1] +
                       ob->base_moment[2] * ob->base_moment[2]);
  }
}

/* a candidate maximum of quantity i at t, from state y (n links) */
static void peak_offer(sim *s, int i, double f, const bd_obs *ob, const double *y) {
  peak *p = &s->pk[i];
  if (!(f > p->best)) return;
  p->best = f;
  p->t_best = ob->t;
  p->len_best = ob->length;
  if (i == s->worst_q && s->m->dpj && !s->modal) { /* modal hook: no chain shape */
    s->worst_moment = f;
    s->tworst = ob->t;
    s->nworst = s->n;
    memcpy(s->yworst, y, 2 * (size_t)s->N * sizeof(double));
    if (s->m->feedback) { const double *x = xlen(s, y); s->lworst[0] = x[0]; s->lworst[1] = x[1]; }
  }
}

/* one row of a conserved span: x while ok, of energy scale sc; a row where
 * the quantity is not conserved closes the span */
static void span_row(span *sp, int ok, double x, double sc) {
  if (!ok) { sp->open = 0; return; }
  if (!sp->open) { sp->open = 1; sp->x0 = x; sp->dev = 0; sp->scale = 0; }
  sp->dev = fmax(sp->dev, fabs(x - sp->x0));
  sp->scale = fmax(sp->scale, sc);
  double d = sp->scale > 0 ? sp->dev / sp->scale : 0;
  if (!(d <= sp->drift)) sp->drift = d;
}

/* The energy balance and the conserved-quantity drifts at one observation
 * (ob->work_in etc. already filled). */
static void invariants(sim *s, bd_obs *ob) {
  ob->energy_residual = ob->total - s->E0 - ob->work_in + ob->dissipated - ob->energy_jumps;
  double sc = fmax(fmax(fabs(ob->total), fabs(ob->work_in)), fabs(ob->dissipated));
  if (sc > s->bal_scale) s->bal_scale = sc;
  if (fabs(ob->energy_residual) > s->bal_max) s->bal_max = fabs(ob->energy_residual);
  /* energy: conserved while B is inertial, the length fixed, nothing applied */
  double esc = fmax(fabs(ob->total), ob->kinetic + fabs(ob->spring) + fabs(ob->gravity));
  span_row(&s->espan, ob->energy_ok, ob->total, esc);
  /* Jacobi integral: conserved while B spins steadily, the length fixed, nothing applied */
  span_row(&s->jspan, ob->jacobi_ok && ob->conservative, ob->jacobi,
           fmax(fabs(ob->jacobi), esc + fabs(ob->total - ob->jacobi)));
}

/* y' at ring entry i from the right-hand side, once */
static void ring_yd(sim *s, int i) {
  if (s->rydok[i]) return;
  const int n2 = ny_of(s);
  memcpy(N_VGetArrayPointer(s->vtmp2), s->ry[i], (size_t)n2 * sizeof(double));
  if (rhs(s->rt[i], s->vtmp2, s->vtmp, s) == 0)
    memcpy(s->ryd[i], N_VGetArrayPointer(s->vtmp), (size_t)n2 * sizeof(double));
  else
    memset(s->ryd[i], 0, (size_t)n2 * sizeof(double));
  s->rydok[i] = 1;
}

/* State at tau in [t_a, t_c] of the last two steps: the solver's interpolant
 * in the current step [t_b, t_c], cubic Hermite in the previous one. */
static void state_at(sim *s, double tau, double *y) {
  int a = (s->iring + 1) % 3, b = (s->iring + 2) % 3; /* oldest, middle (iring: newest) */
  const int n2 = ny_of(s); /* with l, l' of a feedback deployment */
  if (tau >= s->rt[b]) {
    if (ode_dky(s, tau, 0, s->vtmp) == CV_SUCCESS) {
      memcpy(y, N_VGetArrayPointer(s->vtmp), (size_t)n2 * sizeof(double));
      return;
    }
    tau = s->rt[b];
  }
  ring_yd(s, a);
  ring_yd(s, b);
  double h = s->rt[b] - s->rt[a], x = h > 0 ? (tau - s->rt[a]) / h : 0, x2 = x * x, x3 = x2 * x;
  double h00 = 2 * x3 - 3 * x2 + 1, h10 = x3 - 2 * x2 + x, h01 = -2 * x3 + 3 * x2, h11 = x3 - x2;
  for (int i = 0; i < n2; i++)
    y[i] = h00 * s->ry[a][i] + h10 * h * s->ryd[a][i] + h01 * s->ry[b][i] + h11 * h * s->ryd[b][i];
}

/* The maximum of quantity i on [t_a, t_c] by Brent's search (golden section
 * with parabolic steps) on the interpolated state (the sampled peak is at
 * t_b): its time to 1e-7 of the two steps, so the value to far below the
 * solver's error, in about a third of the evaluations golden section alone
 * took (24 iterations). */
static void peak_refine(sim *s, int i) {
  int a = (s->iring + 1) % 3, c = s->iring;
  const double cg = 0.5 * (3.0 - sqrt(5.0)); /* 1 - golden ratio */
  double lo = s->rt[a], hi = s->rt[c];
  const double tol = 1e-7 * (hi - lo) + 1e-15 * fabs(hi);
  double *y = s->ynew; /* scratch of 2 nmax, free between events */
  bd_obs ob;
  /* minimize g = -f: x the best point, w the second best, v the previous w */
  double x = lo + cg * (hi - lo), w = x, v = x, gx, gw, gv, d = 0, e = 0;
#define EVAL(t, g)                                                         \
  do {                                                                     \
    state_at(s, (t), y);                                                   \
    if (observe_loads(s, (t), y, &ob)) return;                             \
    double f_ = quantity(&ob, i);                                          \
    peak_offer(s, i, f_, &ob, y);                                          \
    (g) = -f_;                                                             \
  } while (0)
  EVAL(x, gx);
  gw = gv = gx;
  for (int it = 0; it < 40; it++) {
    double xm = 0.5 * (lo + hi), t2 = 2 * tol;
    if (fabs(x - xm) <= t2 - 0.5 * (hi - lo)) break;
    int golden = 1;
    if (fabs(e) > tol) { /* a parabola through x, w, v */
      double r = (x - w) * (gx - gv), q = (x - v) * (gx - gw), p = (x - v) * q - (x - w) * r;
      q = 2 * (q - r);
      if (q > 0) p = -p;
      else q = -q;
      if (fabs(p) < fabs(0.5 * q * e) && p > q * (lo - x) && p < q * (hi - x)) {
        e = d;
        d = p / q;
        double u = x + d;
        if (u - lo < t2 || hi - u < t2) d = xm >= x ? tol : -tol;
        golden = 0;
      }
    }
    if (golden) {
      e = x >= xm ? lo - x : hi - x;
      d = cg * e;
    }
    double u = fabs(d) >= tol ? x + d : x + (d > 0 ? tol : -tol), gu;
    EVAL(u, gu);
    if (gu <= gx) {
      if (u >= x) lo = x; else hi = x;
      v = w; gv = gw;
      w = x; gw = gx;
      x = u; gx = gu;
    } else {
      if (u < x) lo = u; else hi = u;
      if (gu <= gw || w == x) { v = w; gv = gw; w = u; gw = gu; }
      else if (gu <= gv || v == x || v == w) { v = u; gv = gu; }
    }
  }
#undef EVAL
}

/* Is a within the solver's tolerance of b, in its error norm (WRMS <= 1)? */
static int within_tolerance(const sim *s, const double *a, const double *b) {
  const double rt = s->m->run.rtol, at = s->m->run.atol;
  double sum = 0;
  for (int i = 0; i < 2 * s->N; i++) {
    double r = (a[i] - b[i]) / (rt * fabs(b[i]) + at);
    sum += r * r;
  }
  return sum <= 2 * s->N;
}

/* The loads at a step end (t, y).  The solver's last right-hand side of the
 * step was at the same t and usually at a state within its tolerance of y
 * (the fixed-point or Newton iterate before the accepted one; the last stage
 * of an ESDIRK step): then the observation is that evaluated state's, from
 * its order-n pass, and costs no pass of its own (issue 9).  Otherwise (a
 * root or stop time inside the step, a rebuild, a difference-quotient call
 * last) one order-n pass at y. */
static int step_end_loads(sim *s, double t, const double *y, bd_obs *ob) {
  if (!s->modal && s->lf.ok && s->lf.t == t && s->lf.N == s->N && within_tolerance(s, s->lf.y, y)) {
    return bd_observe_loads_of(s->m, s->lf.F, s->lf.M, s->lf.cs, s->ob, &s->lf.in, s->lf.y, ob);
  }
  return observe_loads(s, t, y, ob);
}

/* One observation of the solution at a step end or a segment start: maxima
 * (refined when the last three step ends bracket a peak), invariants. */
static int sample(sim *s, double t, const double *y, int segment_start) {
  bd_obs obl, *ob = &obl;
  if (step_end_loads(s, t, y, ob)) return -1;
  /* ring of (t, y, y') */
  const int n2 = ny_of(s);
  s->iring = (s->iring + 1) % 3;
  s->nring = segment_start ? 1 : s->nring + 1;
  s->rt[s->iring] = t;
  memcpy(s->ry[s->iring], y, (size_t)n2 * sizeof(double));
  s->rydok[s->iring] = 0; /* y' only when a refinement needs it */
  int a = (s->iring + 1) % 3, b = (s->iring + 2) % 3, c = s->iring;
  for (int i = 0; i < PK_COUNT; i++) {
    peak *p = &s->pk[i];
    double f = quantity(ob, i);
    p->f[c] = f;
    peak_offer(s, i, f, ob, y);
    if (s->nring >= 3 && p->f[b] >= p->f[a] && p->f[b] > f && p->f[b] > p->best * (1 - 1e-3)) peak_refine(s, i);
  }
  return 0;
}

/* The run's value at each reference of the case (reference: in the file):
 * linear between the two rows around the instant (the first crossing of the
 * length, or the time). */
static double ref_quantity(const bd_obs *ob, bd_ref_quantity q) {
  switch (q) {
  case BD_REF_TIP_Y: return ob->tip[1];
  case BD_REF_TIP_Z: return ob->tip[2];
  case BD_REF_TIP_DEFLECTION: return ob->tip_deflection;
  default: return ob->root_moment_bending;
  }
}
static void references(sim *s, bd_run_result *r, const bd_obs *ob) {
  const bd_model *m = s->m;
  for (int i = 0; i < m->nref; i++) {
    const bd_reference *R = &m->ref[i];
    double q = ref_quantity(ob, R->quantity), x0 = R->at_length ? s->prev_len : s->prev_t;
    double x1 = R->at_length ? ob->length : ob->t;
    if (s->have_prev && !isfinite(r->ref_value[i]) && (x0 - R->at) * (x1 - R->at) <= 0 && x1 != x0) {
      double f = (R->at - x0) / (x1 - x0);
      r->ref_value[i] = s->prev_q[i] + f * (q - s->prev_q[i]);
      r->ref_t[i] = s->prev_t + f * (ob->t - s->prev_t);
    }
    s->prev_q[i] = q;
  }
  s->prev_t = ob->t;
  s->prev_len = ob->length;
  s->have_prev = 1;
}

/* An output row at t: the state given, or interpolated in the current step. */
static int output_row(sim *s, bd_output *out, bd_run_result *r, double t, const double *y_or_null) {
  const double *y = y_or_null;
  if (!y) {
    if (ode_dky(s, t, 0, s->vtmp) != CV_SUCCESS) return -1;
    y = N_VGetArrayPointer(s->vtmp);
  }
  bd_instant in;
  bd_obs ob;
  bd_control_out co;
  if (!s->modal && sim_instant(s, t, y, +1, &in, NULL, &co)) return -1;
  if (s->modal ? modal_observe(s, t, y, &ob) : bd_observe(s->m, s->ws, s->ob, &in, y, &ob)) return -1;
  double W, D, I;
  quad_at(s, t, !y_or_null, &W, &D, &I);
  ob.work_in = W;
  ob.dissipated = D;
  ob.energy_jumps = s->J;
  if (!s->modal) {
    memcpy(ob.thrust, co.thrust, sizeof ob.thrust);
    ob.thrust_norm = v3_norm(co.thrust);
  }
  ob.impulse = I;
  if (s->m->dpj && !s->modal) {
    if (!(ob.length >= r->min_length)) r->min_length = ob.length;
    if (!(ob.length <= r->max_length)) r->max_length = ob.length;
  }
  if (s->modal) ob.work_in = ob.dissipated = ob.energy_jumps = NAN; /* the modal model: no energy balance */
  if (!s->nrows++ && !s->o->prior) s->E0 = r->E0 = ob.total; /* the balance counts from the first row */
  invariants(s, &ob);
  int skip = s->skip_row; /* a continued run's first row: the earlier run's last, on disk */
  s->skip_row = 0;
  if (!skip) bd_output_row(out, s->m, &ob);
  if (s->m->dpj && !s->modal && s->isnap < s->nsnap && t >= s->tsnap0 + s->isnap * s->dtsnap - 1e-9 * s->dtsnap) {
    if (!skip) bd_output_shape(out, s->m, &in, y, "snapshot");
    s->isnap++;
  }
  if (out->frq && !s->modal && !skip && bd_output_frequencies(out, s->m, &in, s->ferr, sizeof s->ferr)) return -2;
  if (out->pvd && !s->modal && !skip && t >= s->tvtk - 1e-9 * fmax(s->dtvtk, s->m->run.output_interval)) { /* modal: no chain */
    if (bd_output_vtk(out, s->m, &in, y, s->ferr, sizeof s->ferr)) return -2;
    s->kvtk++;
    s->tvtk = s->dtvtk > 0 ? s->tsnap0 + s->kvtk * s->dtvtk : t;
  }
  r->E1 = ob.total;
  r->work_in = W;
  r->dissipated = D;
  r->energy_jumps = s->J;
  r->length_final = ob.length;
  references(s, r, &ob);
  r->t_last_row = t;
  r->n_last_row = s->n;
  r->N_last_row = s->N;
  r->l_last_row = ob.length;
  r->ld_last_row = ob.length_rate;
  r->impulse = I;
  if (s->o->y_last) memcpy(s->o->y_last, y, 2 * (size_t)s->N * sizeof(double));
  if (s->o->on_row) s->o->on_row(s->o->ctx, &ob, y);
  s->t_row = t;
  return 0;
}

/* The run's maxima (over every step) and energy invariants so far, into res. */
static void result_maxima(const sim *s, bd_run_result *res) {
  const bd_model *m = s->m;
  res->max_tip_defl = fmax(s->pk[PK_TIP].best, 0);
  res->t_max_tip_defl = s->pk[PK_TIP].t_best;
  res->len_max_tip_defl = s->pk[PK_TIP].len_best;
  res->max_root_moment = fmax(s->pk[PK_MOMENT].best, 0);
  res->t_max_root_moment = s->pk[PK_MOMENT].t_best;
  if (m->dpj && m->I_section > 0) {
    res->max_root_stress = res->max_root_moment * m->c_section / m->I_section;
    res->t_max_root_stress = res->t_max_root_moment;
  }
  res->max_axial = fmax(s->pk[PK_AXIAL].best, 0);
  res->t_max_axial = s->pk[PK_AXIAL].t_best;
  res->max_base_force = fmax(s->pk[PK_BFORCE].best, 0);
  res->t_max_base_force = s->pk[PK_BFORCE].t_best;
  res->max_base_moment = fmax(s->pk[PK_BMOMENT].best, 0);
  res->t_max_base_moment = s->pk[PK_BMOMENT].t_best;
  res->max_thrust = fmax(s->pk[PK_THRUST].best, 0);
  res->t_max_thrust = s->pk[PK_THRUST].t_best;
  res->max_ldd = fmax(s->pk[PK_LDD].best, 0);
  res->t_max_ldd = s->pk[PK_LDD].t_best;
  res->energy_balance = s->bal_scale > 0 ? s->bal_max / s->bal_scale : 0.0;
  if (s->modal) res->energy_balance = res->work_in = res->dissipated = res->energy_jumps = NAN; /* modal hook */
  res->energy_drift = s->espan.drift;
  res->jacobi_drift = s->jspan.drift;
  const bd_run_result *p = s->o->prior; /* a continued run: over the whole run */
  if (p) {
    if (!(res->energy_balance >= p->energy_balance)) res->energy_balance = p->energy_balance;
    if (!(res->energy_drift >= p->energy_drift)) res->energy_drift = p->energy_drift;
    if (!(res->jacobi_drift >= p->jacobi_drift)) res->jacobi_drift = p->jacobi_drift;
  }
}

/* The counts of a continued run are the whole run's. */
static void whole_run(const sim *s, bd_run_result *res) {
  const bd_run_result *p = s->o->prior;
  res->t_begin = p ? p->t_begin : s->m->t_run;
  res->segments = p ? p->segments + 1 : 1;
  if (!p) return;
  bd_run_stats *a = &res->st;
  const bd_run_stats *b = &p->st;
  a->steps += b->steps, a->rhs_evals += b->rhs_evals, a->lin_iters += b->lin_iters, a->jac_evals += b->jac_evals;
  a->prec_setups += b->prec_setups, a->prec_solves += b->prec_solves, a->nonlin_iters += b->nonlin_iters;
  a->nonlin_fails += b->nonlin_fails, a->err_fails += b->err_fails, a->reinits += b->reinits;
  a->extrusions += b->extrusions, a->retractions += b->retractions;
}

/* A continued run (bd_run_opts.prior) starts from what the earlier segments
 * reached: the integrals at t_run, the energy reference, the maxima, the
 * references already read off, the lengths. */
static void continue_from(sim *s, const bd_run_result *p, bd_run_result *res) {
  s->W0 = p->work_in;
  s->D0 = p->dissipated;
  s->I0 = p->impulse;
  s->J = p->energy_jumps;
  s->E0 = res->E0 = p->E0;
  s->skip_row = 1;
  const double best[PK_COUNT][3] = {
      [PK_TIP] = {p->max_tip_defl, p->t_max_tip_defl, p->len_max_tip_defl},
      [PK_MOMENT] = {p->max_root_moment, p->t_max_root_moment, NAN},
      [PK_AXIAL] = {p->max_axial, p->t_max_axial, NAN},
      [PK_BFORCE] = {p->max_base_force, p->t_max_base_force, NAN},
      [PK_BMOMENT] = {p->max_base_moment, p->t_max_base_moment, NAN},
      [PK_THRUST] = {p->max_thrust, p->t_max_thrust, NAN},
      [PK_LDD] = {p->max_ldd, p->t_max_ldd, NAN},
  };
  for (int i = 0; i < PK_COUNT; i++)
    if (isfinite(best[i][0]) && best[i][0] > 0) {
      s->pk[i].best = best[i][0];
      s->pk[i].t_best = best[i][1];
      s->pk[i].len_best = best[i][2];
    }
  memcpy(res->ref_value, p->ref_value, sizeof res->ref_value);
  memcpy(res->ref_t, p->ref_t, sizeof res->ref_t);
  res->min_length = p->min_length;
  res->max_length = p->max_length;
  res->max_remap_pos = p->max_remap_pos;
  res->max_remap_vel = p->max_remap_vel;
}

/* A checkpoint after the row at s->t_row (bd_run_opts.checkpoint_interval):
 * the files so far under their final names, summary.json "running", then the
 * caller's restart file.  0, or -1 (a failed write, in out's werr). */
static int checkpoint(sim *s, bd_output *out, bd_run_result *res, double wall0) {
  bd_run_stats keep = s->st;
  collect_stats(s); /* the counts so far (collect_stats adds the current solver's) */
  res->st = s->st;
  s->st = keep;
  whole_run(s, res);
  res->status = 0;
  res->t_reached = res->t_last_row;
  res->n_final = res->n_last_row;
  res->wall = now() - wall0;
  result_maxima(s, res);
  char err[1200];
  if (bd_output_checkpoint(out, s->m, res, err, sizeof err)) return -1;
  if (s->o->on_checkpoint) s->o->on_checkpoint(s->o->ctx, res, s->o->y_last);
  return 0;
}

/* why an output row failed: -1 a singular mass matrix, -2 a file not written */
static void row_failed(sim *s, bd_run_result *r, double t, int orc) {
  if (orc == -2) snprintf(r->reason, sizeof r->reason, "t = %.9g s: %.900s", t, s->ferr);
  else snprintf(r->reason, sizeof r->reason, "t = %.9g s: singular mass matrix", t);
}

/* Energy of the state s->y with n links at t, on one side of a jump. */
static int energy(sim *s, double t, int side, double *E) {
  bd_instant in;
  bd_obs ob;
  kin_instant(s, t, s->n, s->lx, side, &in); /* the energy needs no l'' nor thrust */
  if (bd_observe(s->m, s->ws, s->ob, &in, s->y, &ob)) return -1;
  *E = ob.total;
  return 0;
}

static void progress(const sim *s, double t, double t0, double t1, double wall0, int force) {
  if (!s->o->progress) return;
  double l = cur_length(s, t);
  long cur = ode_nsteps(s); /* steps of the solver since its last rebuild */
  double el = now() - wall0, frac = (t - t0) / (t1 - t0 > 0 ? t1 - t0 : 1);
  double left = frac > 0 ? el * (1 - frac) / frac : 0;
  fprintf(stderr, "\r  t %9.2f / %.2f s  length %8.3f m  n %4d  events %4d  steps %8ld  left %6.1f s%s",
          t, t1, s->m->dpj ? l : 0.0, s->n, s->st.extrusions + s->st.retractions, s->st.steps + cur, left,
          force ? "\n" : "");
  fflush(stderr);
}

static void warn(bd_run_result *r, const char *fmt, double a, double b) {
  if (r->nwarn >= (int)(sizeof r->warn / sizeof r->warn[0])) return;
  snprintf(r->warn[r->nwarn++], sizeof r->warn[0], fmt, a, b);
}

/* ---- the run ---------------------------------------------------------------- */

/* The smooth root (docs/theory.md 5.4): the joint born at the exit takes the
 * moment the exit held the beam with, at its (stiff) birth stiffness: its
 * angle q = -M_O . lambda / k, and joint n's angle gives it back, so every
 * link but the new one keeps its direction (the old links move by L q, at
 * most eps L^2 |M_O| / EI: the born compliance is eps L / EI).  s->y holds the state before the event (nb
 * links, Nb bodies), s->ynew the state after it. */
static void birth(sim *s, double t, int nb, int Nb) {
  const bd_model *m = s->m;
  bd_instant in;
  s->n = nb; /* the instant and pass of the chain before the event */
  s->N = Nb;
  int rc = sim_instant(s, t, s->y, +1, &in, s->tmp, NULL);
  s->n = nb + 1;
  s->N = s->n * m->dpj;
  double k = bd_beam_joint_stiffness_d(m, s->n, 0.0, 0, NULL);
  if (rc || !(k > 0)) return; /* a tether, or no pass: the paper's q = 0 */
  double FO[3], MO[3];
  bd_exit_wrench(m, &in, s->ws->root_force, s->ws->root_moment, FO, MO);
  for (int a = 0; a < m->dpj; a++) { /* the new root hinges, axes in B at zero angles */
    int kn = s->N - 1 - a, ko = Nb - 1 - a;
    double qb = -v3_dot(MO, &m->axis[3 * kn]) / k;
    s->ynew[kn] = qb;
    s->ynew[ko] -= qb;
  }
}

/* Extrusion at t: a link comes out (n -> n + 1, new root link at q = u = 0). */
static void extrude(sim *s, bd_output *out, double t) {
  int nb = s->n, Nb = s->N;
  double l = cur_length(s, t), E0 = 0, E1 = 0;
  int ok = !energy(s, t, +1, &E0);
  s->n++;
  s->N = s->n * s->m->dpj;
  bd_extrude_state(Nb, s->y, s->N, s->ynew);
  if (s->m->smooth) birth(s, t, nb, Nb);
  memcpy(s->y, s->ynew, 2 * (size_t)s->N * sizeof(double));
  put_lx(s);
  ok = ok && !energy(s, t, +1, &E1);
  s->J += ok ? E1 - E0 : 0.0;
  s->st.extrusions++;
  bd_output_event(out, t, "extrusion", nb, s->n, l, NAN, NAN, ok ? E1 - E0 : NAN);
  if (s->o->on_event) s->o->on_event(s->o->ctx, t, +1, nb, s->n, NAN, NAN);
}

/* Retraction at t: a link goes in (n -> n - 1, the remap of Eqs. 22-25).
 * 0, or -1 with the reason in res (the remap cannot match). */
static int retract(sim *s, bd_output *out, bd_run_result *res, double t) {
  const bd_model *m = s->m;
  const bd_run_opts *o = s->o;
  int nb = s->n;
  double l = cur_length(s, t), E0 = 0, E1 = 0;
  if (nb <= 1) { /* feedback: a law that pulls the last link in */
    snprintf(res->reason, sizeof res->reason, "t = %.9g s, length %.6g m: the last link would go in (the law "
             "retracts below one link; deployment.min_length is %.6g m)", t, l, m->dep.min_length);
    return -1;
  }
  bd_instant in_old, in_new;
  kin_instant(s, t, nb, s->lx, +1, &in_old);
  kin_instant(s, t, nb - 1, s->lx, +1, &in_new); /* the chain after: d = l - (n - 1) L = L */
  double rp, rv;
  char msg[256];
  int eok = !energy(s, t, +1, &E0);
  if (bd_remap_retract(m, s->rm, &in_old, &in_new, s->y, s->ynew, &rp, &rv, msg, sizeof msg)) {
    snprintf(res->reason, sizeof res->reason, "t = %.9g s, length %.6g m, retraction n = %d -> %d: %s", t, l, nb,
             nb - 1, msg);
    bd_output_event(out, t, "retraction_failed", nb, nb, l, NAN, NAN, NAN);
    return -1;
  }
  s->n--;
  s->N = s->n * m->dpj;
  memcpy(s->y, s->ynew, 2 * (size_t)s->N * sizeof(double));
  put_lx(s);
  eok = eok && !energy(s, t, +1, &E1);
  s->J += eok ? E1 - E0 : 0.0;
  s->st.retractions++;
  if (!(rp <= res->max_remap_pos)) res->max_remap_pos = rp;
  if (!(rv <= res->max_remap_vel)) res->max_remap_vel = rv;
  bd_output_event(out, t, "retraction", nb, s->n, l, rp, rv, eok ? E1 - E0 : NAN);
  if (o->on_event) o->on_event(o->ctx, t, -1, nb, s->n, rp, rv);
  return 0;
}

/* Why a step or an observation failed at t: the controller's reason, or what
 * (a singular mass matrix) the caller names. */
static void fail_at(sim *s, bd_run_result *res, double t, const char *what) {
  if (s->ctlfail && s->ctlfail_t == t) snprintf(res->reason, sizeof res->reason, "t = %.9g s: %.900s", t, s->ctlerr);
  else if (s->ctlfail)
    snprintf(res->reason, sizeof res->reason, "t = %.9g s: the controller fails just ahead, at t = %.9g s: %.850s", t,
             s->ctlfail_t, s->ctlerr);
  else snprintf(res->reason, sizeof res->reason, "t = %.9g s: %s", t, what);
}

int bd_run(const bd_model *m, const bd_run_opts *o, bd_run_result *res) {
  memset(res, 0, sizeof *res);
  res->max_root_stress = NAN;
  res->jacobi_drift = NAN;
  res->energy_drift = NAN;
  res->max_remap_pos = res->max_remap_vel = NAN;
  res->min_length = res->max_length = NAN;
  for (int i = 0; i < BD_MAXREF; i++) res->ref_value[i] = res->ref_t[i] = NAN;
  res->method_dense = o->method_dense;
  res->method_modal = o->method_modal;
  double wall0 = now(), *bp = NULL;
  sim S, *s = &S;
  memset(s, 0, sizeof S);
  s->m = m;
  s->o = o;
  s->espan.drift = s->jspan.drift = NAN;
  int nmax = m->nmax, rc = 2, orc;
  bd_output out;
  memset(&out, 0, sizeof out);
  char err[1024] = "";
  if (!(m->t_end > m->t_run)) {
    snprintf(res->reason, sizeof res->reason, "run.t_end (%g s) must be after the start (%g s)", m->t_end, m->t_run);
    return 2;
  }
  if (SUNContext_Create(NULL, &s->ctx)) { snprintf(res->reason, sizeof res->reason, "cannot create a SUNDIALS context"); return 2; }
  size_t n2 = 2 * (size_t)nmax, nyx = n2 + NX_MAX; /* the solver's layout at its longest */
  s->ws = bd_work_alloc(nmax);
  s->wp = bd_work_alloc(nmax);
  s->ob = bd_observer_alloc(nmax);
  s->rm = m->dpj ? bd_remap_alloc(m) : NULL;
  s->dw = o->method_dense ? bd_dense_alloc(nmax) : NULL;
  s->y = calloc(nyx, sizeof(double));
  s->ynew = calloc(nyx, sizeof(double));
  s->arm = calloc((size_t)nmax, sizeof(double));
  s->tmp = calloc((size_t)nmax, sizeof(double));
  s->tmp2 = calloc((size_t)nmax, sizeof(double));
  s->yworst = calloc(n2, sizeof(double));
  s->obr = bd_observer_alloc(nmax);
  int ring_ok = 1;
  for (int i = 0; i < 3; i++) {
    s->ry[i] = calloc(nyx, sizeof(double));
    s->ryd[i] = calloc(nyx, sizeof(double));
    ring_ok &= s->ry[i] && s->ryd[i];
  }
  s->lf.y = calloc(n2, sizeof(double));
  s->lf.cs = calloc(n2, sizeof(double));
  ring_ok &= s->lf.y && s->lf.cs;
  /* the snapshots and ParaView frames are on the whole run's grid (from the
   * first segment's start, for a continued run: those up to t_run are on disk) */
  const double t_first = o->prior ? o->prior->t_begin : m->t_run;
  s->nsnap = 9;
  s->tsnap0 = t_first;
  s->dtsnap = (m->t_end - t_first) / (s->nsnap - 1);
  s->worst_moment = -1;
  s->worst_q = m->dpj && !(m->EI > 0) ? PK_AXIAL : PK_MOMENT; /* a tether does not bend */
  for (int i = 0; i < PK_COUNT; i++) s->pk[i].best = -1;
  if (o->prior) continue_from(s, o->prior, res);
  /* ParaView frames: every vtk_interval s, or by default at every k-th output
   * row so that a run writes at most about 200 of them */
  s->dtvtk = m->run.vtk_interval > 0 ? m->run.vtk_interval : 0;
  if (m->run.vtk_interval < 0 && m->t_end > t_first)
    s->dtvtk = m->run.output_interval * ceil((m->t_end - t_first) / (200 * m->run.output_interval) - 1e-9);
  s->tvtk = t_first;
  if (o->prior) { /* the first of each after t_run */
    while (s->isnap < s->nsnap && s->tsnap0 + s->isnap * s->dtsnap <= m->t_run + 1e-9 * s->dtsnap) s->isnap++;
    if (s->dtvtk > 0) {
      while (t_first + s->kvtk * s->dtvtk <= m->t_run + 1e-9 * s->dtvtk) s->kvtk++;
      s->tvtk = t_first + s->kvtk * s->dtvtk;
    }
  }
  if (!s->ws || !s->wp || !s->ob || (m->dpj && !s->rm) || (o->method_dense && !s->dw) || !s->y || !s->ynew ||
      !s->arm || !s->tmp || !s->tmp2 || !s->yworst || !s->obr || !ring_ok) {
    snprintf(res->reason, sizeof res->reason, "out of memory");
    goto cleanup;
  }
  if (o->method_modal && !(s->modal = bd_modal_alloc(m, err, sizeof err))) { /* modal hook */
    snprintf(res->reason, sizeof res->reason, "%s", err);
    goto cleanup;
  }
  if (o->method_modal && m->controlled) {
    snprintf(res->reason, sizeof res->reason, "--method modal: the modal model takes no control (control, "
             "deployment.law feedback); use --method ordern");
    goto cleanup;
  }

  if (o->outdir && bd_output_open(&out, m, o->outdir, o->claim ? o->claim->dfd : -1, o->prior ? m->t_run : NAN, err, sizeof err)) {
    snprintf(res->reason, sizeof res->reason, "%s", err);
    bd_output_abort(&out);
    goto cleanup;
  }

  /* every corner of the prescribed motion: rate-law ends, table and profile knots, spin-up ends */
  const int dep_knots = m->deploying && (m->dep.law == BD_DEPLOY_TABLE || m->dep.law == BD_DEPLOY_PROFILE);
  int capbp = 8 + (m->rot.kind == BD_ROT_TABLE ? m->rot.ntab : 0) + (dep_knots ? m->dep.ntab : 0);
  bp = malloc((size_t)capbp * sizeof *bp);
  if (!bp) { snprintf(res->reason, sizeof res->reason, "out of memory"); goto cleanup; }

  /* initial state */
  double t = m->t_run;
  const double tend = m->t_end;
  int nbp = bd_motion_breakpoints(m, t, tend, bp, capbp), ibp = 0;
  /* a restart starts with the chain the run has at t_run (the event convention) */
  s->n = m->dpj ? bd_deploy_links_at(m, m->t_run) : 0;
  s->nfinal = m->dpj ? bd_deploy_final_links(m) : 0;
  s->N = m->dpj ? s->n * m->dpj : nmax;
  for (int k = 0; k < s->N; k++) { s->y[k] = m->q0[k]; s->y[s->N + k] = m->u0[k]; }
  s->lx[0] = m->dep.start_length; /* feedback (issue 13): the state's l, l' */
  s->lx[1] = m->dep.start_rate;
  put_lx(s);
  if (s->modal) { /* modal hook: undeformed, at rest */
    s->N = bd_modal_nz(s->modal);
    memset(s->y, 0, 2 * (size_t)s->N * sizeof(double));
  }
  rc = 1;
  s->tseg_end = nbp > 0 && bp[0] < tend ? bp[0] : tend;
  if (m->controlled && !(s->ctl = bd_control_alloc(m, err, sizeof err))) { /* issue 13: a plugin that does not load */
    snprintf(res->reason, sizeof res->reason, "t = %.9g s: %s", t, err);
    goto finish;
  }
  if (m->feedback && !s->modal && s->n > 1 && fabs(s->lx[0] - s->n * m->L) <= 1e-12 * m->L) {
    /* on a link boundary (d = 0) with the law moving inward: the retraction
     * convention's chain (n - 1 links, d = L) from the start, so that the
     * root function sees d fall from L (it cannot see a zero at the start) */
    bd_instant i0;
    bd_control_out c0;
    if (sim_instant(s, t, s->y, +1, &i0, NULL, &c0)) { fail_at(s, res, t, "singular mass matrix at the initial state"); goto finish; }
    if (s->lx[1] < 0 || (s->lx[1] == 0 && c0.ldd < 0)) {
      if (retract(s, &out, res, t)) goto finish;
      /* the balance counts from the first row, which follows this (events.csv keeps its jump) */
      s->J = o->prior ? o->prior->energy_jumps : 0;
    }
  }
  s->wscale = s->modal ? 0.0 : energy_scale(m);
  if (solver_build(s, t)) { snprintf(res->reason, sizeof res->reason, "t = %.9g s: cannot set up CVODE: %.250s", t, s->cverr); goto finish; }
  if ((orc = output_row(s, &out, res, t, s->y))) { /* the first row: E0 */
    if (orc == -1) fail_at(s, res, t, "singular mass matrix at the initial state");
    else row_failed(s, res, t, orc);
    goto finish;
  }
  if (sample(s, t, s->y, 1)) {
    fail_at(s, res, t, "singular mass matrix at the initial state");
    goto finish;
  }

  const double dt = m->run.output_interval, t0 = t;
  long kout = 1, steps_since_row = 0;
  double tout_next = fmin(t0 + dt, tend), last_prog = now(), t_ckpt = NAN, wall_ckpt = now();
  for (;;) {
    while (ibp < nbp && bp[ibp] <= t) ibp++;
    double tstop = ibp < nbp && bp[ibp] < tend ? bp[ibp] : tend;
    s->tseg_end = tstop;
    double tret = t, tprev = t;
    int flag = ode_step(s, tstop, &tret);
    if (flag < 0) {
      if (s->ctlfail) fail_at(s, res, t, "");
      else
        snprintf(res->reason, sizeof res->reason, "t = %.9g s, n = %d: solver failure (%d): %.250s", t, s->n, flag,
                 s->cverr);
      s->ctlfail = 0; /* the last row may still be observed */
      output_row(s, &out, res, t, s->y);
      goto finish;
    }
    /* rows strictly before tret, from the interpolant of this step */
    while (tout_next < tret * (1 - 1e-15) - 1e-300) {
      if ((orc = output_row(s, &out, res, tout_next, NULL))) {
        row_failed(s, res, tout_next, orc);
        goto finish;
      }
      kout++;
      steps_since_row = 0;
      tout_next = fmin(t0 + kout * dt, tend);
    }
    memcpy(s->y, N_VGetArrayPointer(s->yv), (size_t)ny_of(s) * sizeof(double));
    t = tret;
    if (m->feedback) { /* issue 13: l, l' of the step; the stroke; no missed boundary */
      const double *x = xlen(s, s->y), tol = 1e-9 * m->L;
      s->lx[0] = x[0];
      s->lx[1] = x[1];
      double d = x[0] - s->n * m->L;
      const char *why = NULL;
      if (x[0] < m->dep.min_length - tol) why = "below deployment.min_length";
      else if (x[0] > m->dep.max_length + tol) why = "above deployment.max_length";
      else if (flag != CV_ROOT_RETURN && (d < -1e-6 * m->L || d > (1 + 1e-6) * m->L)) why = "off its link (a boundary crossing was missed)";
      if (why) {
        snprintf(res->reason, sizeof res->reason, "t = %.9g s: the deployed length %.9g m is %s (stroke [%g, %g] m)", t,
                 x[0], why, m->dep.min_length, m->dep.max_length);
        output_row(s, &out, res, t, s->y);
        goto finish;
      }
    }
    if (++steps_since_row > m->run.max_steps) {
      snprintf(res->reason, sizeof res->reason,
               "t = %.9g s, n = %d: more than run.max_steps = %ld solver steps in one output interval", t, s->n,
               m->run.max_steps);
      output_row(s, &out, res, t, s->y);
      goto finish;
    }
    /* the step end: maxima, invariants */
    if (sample(s, t, s->y, 0)) { /* a controller failing at the step end fails here (fail_at says so) */
      fail_at(s, res, t, "singular mass matrix");
      goto finish;
    }
    if (s->ctlfail) { /* it failed only at trial points ahead: fatal when the steps stall there */
      if (tret - tprev <= 1e-9 * fmax(1.0, fabs(t))) {
        fail_at(s, res, t, "");
        output_row(s, &out, res, t, s->y);
        goto finish;
      }
      s->ctlfail = 0;
    }
    int rebuild = 0, restart = 0;
    if (flag == CV_ROOT_RETURN) { /* a link comes out or goes in at t */
      int found[2] = {0, 0}, out_ev = !m->dep.retract;
      if (m->feedback) { /* which boundary: d = L rising, or d = 0 falling */
        if (ode_rootinfo(s, found)) found[0] = found[1] = 0;
        out_ev = found[0] != 0;
        if (out_ev && s->n >= m->nlinks) {
          snprintf(res->reason, sizeof res->reason, "t = %.9g s: a link would come out beyond the %d the model holds "
                   "(deployment.max_length %g m)", t, m->nlinks, m->dep.max_length);
          output_row(s, &out, res, t, s->y);
          goto finish;
        }
      }
      quad_fold(s, t);
      if (out_ev) {
        extrude(s, &out, t);
      } else if (retract(s, &out, res, t)) {
        output_row(s, &out, res, t, s->y);
        goto finish;
      }
      rebuild = 1;
    } else if (t >= tstop) { /* a corner of the prescribed motion */
      quad_fold(s, t);
      if (m->deploying && !m->feedback && t == m->t_stop && !s->modal) { /* modal hook: no chain, no jump bookkeeping */
        /* the deployment speed may jump to zero here: an impulsive change of
         * the particles' absolute velocities, an energy jump of its own */
        double ldl, ldr, El, Er;
        bd_deploy_state(m, t, -1, NULL, &ldl, NULL);
        bd_deploy_state(m, t, +1, NULL, &ldr, NULL);
        if (ldl != ldr && !energy(s, t, -1, &El) && !energy(s, t, +1, &Er)) {
          double l;
          bd_deploy_length(m, t, &l, NULL, NULL);
          s->J += Er - El;
          bd_output_event(&out, t, "stop", s->n, s->n, l, NAN, NAN, Er - El);
        }
        /* an extrusion that stops on a link boundary: the last link comes out now */
        if (m->end_event && s->n == s->nfinal - 1) {
          extrude(s, &out, t);
          rebuild = 1;
        }
      }
      restart = !rebuild;
    }
    if (rebuild || restart) {
      while (ibp < nbp && bp[ibp] <= t) ibp++;
      s->tseg_end = ibp < nbp && bp[ibp] < tend ? bp[ibp] : tend;
      if (t < tend) {
        if (rebuild ? solver_build(s, t) : solver_restart(s, t)) {
          snprintf(res->reason, sizeof res->reason, "t = %.9g s: cannot %s CVODE for n = %d: %.250s", t,
                   rebuild ? "rebuild" : "restart", s->n, s->cverr);
          goto finish;
        }
      }
      if (t < tend && sample(s, t, s->y, 1)) {
        fail_at(s, res, t, "singular mass matrix");
        goto finish;
      }
    }
    /* a row at tret itself (after any event there: the new chain is reported) */
    if (tout_next <= t * (1 + 1e-15) + 1e-300) {
      if ((orc = output_row(s, &out, res, t, s->y))) {
        row_failed(s, res, t, orc);
        goto finish;
      }
      kout++;
      steps_since_row = 0;
      tout_next = fmin(t0 + kout * dt, tend);
    }
    if (t >= tend) break;
    /* faults (issue 11): a write that failed (a full disk) ends the run here,
     * keeping the complete rows; a stop request (SIGINT, SIGTERM, SIGHUP in the
     * CLI) ends it after this step, with a row at the time reached */
    if (bd_output_failed(&out, err, sizeof err)) {
      snprintf(res->reason, sizeof res->reason, "t = %.9g s: %s", t, err);
      goto finish;
    }
    if (o->outdir && o->checkpoint_interval > 0 && s->nrows > 0 && s->t_row != t_ckpt &&
        (isnan(t_ckpt) || now() - wall_ckpt >= o->checkpoint_interval)) {
      if (checkpoint(s, &out, res, wall0) && bd_output_failed(&out, err, sizeof err)) {
        snprintf(res->reason, sizeof res->reason, "t = %.9g s: %s", t, err);
        goto finish;
      }
      t_ckpt = s->t_row;
      wall_ckpt = now();
    }
    if (o->stop && *o->stop) {
      snprintf(res->reason, sizeof res->reason, "interrupted at t = %.9g s (a stop request, e.g. a signal)", t);
      if (s->t_row != t) output_row(s, &out, res, t, s->y);
      rc = BD_RUN_INTERRUPTED;
      goto finish;
    }
    if (o->progress && now() - last_prog > 0.2) { progress(s, t, t0, tend, wall0, 0); last_prog = now(); }
  }
  rc = 0;
  snprintf(res->reason, sizeof res->reason, "completed at t = %.9g s", t);
finish:
  collect_stats(s);
  if (s->cv) { if (s->ark) ARKStepFree(&s->cv); else CVodeFree(&s->cv); s->cv = NULL; }
  res->st = s->st;
  whole_run(s, res);
  res->status = rc;
  res->t_reached = t;
  res->n_final = s->n;
  res->wall = now() - wall0;
  result_maxima(s, res);
  /* invariants that broke say so (summary.json and stderr) */
  if (rc == 0 && !s->modal && !(res->energy_balance <= 1e-4))
    warn(res, "energy balance off: |E - E0 - W_in + D - J| reaches %.3g of the energy scale (over %.0e), the "
              "solver's error in the energy: what depends on the fast joint modes (energies, root moments) is not "
              "accurate (a stiff solver at a loose tolerance damps the modes it steps over); tighten run.rtol/atol "
              "for those", res->energy_balance, 1e-4);
  /* the modal model of Ref. 10 is linear in the deflection: far outside its
   * range it still runs, and its answer is not the beam's */
  if (s->modal && res->max_tip_defl > 0.2 * res->len_max_tip_defl)
    warn(res, "--method modal: the tip deflects by %.3g of the length (over 0.2): the modal model's small-"
              "deflection assumption does not hold here and its answer is not the beam's; use --method ordern",
         res->max_tip_defl / res->len_max_tip_defl, 0);
  if (isfinite(res->max_remap_pos) && res->max_remap_pos > 1e-3 * m->L)
    warn(res, "retraction remap moved a particle by %.3g m (over %.3g m)", res->max_remap_pos, 1e-3 * m->L);
  if (o->progress) progress(s, t, m->t_run, m->t_end, wall0, 1);
  if (m->dpj && s->worst_moment >= 0) {
    bd_instant iw;
    kin_instant(s, s->tworst, s->nworst, s->lworst, +1, &iw);
    bd_output_shape(&out, m, &iw, s->yworst, s->worst_q == PK_AXIAL ? "tension" : "worst");
  }
  if (m->dpj && rc == 1) { /* the shape where the run failed */
    bd_instant ifl;
    kin_instant(s, t, s->n, s->lx, +1, &ifl);
    bd_output_shape(&out, m, &ifl, s->y, "failure");
  }
  if (o->outdir && bd_output_close(&out, m, res, err, sizeof err)) {
    /* a write, close or rename that failed: a failed run (exit 1) that says why */
    if (rc != 1) snprintf(res->reason, sizeof res->reason, "t = %.9g s: %s", t, err);
    else if (!strstr(res->reason, err)) {
      size_t l = strlen(res->reason);
      snprintf(res->reason + l, sizeof res->reason - l, "; %s", err);
    }
    rc = 1;
  }
cleanup:
  solver_free(s);
  if (s->ctx) SUNContext_Free(&s->ctx);
  bd_work_free(s->ws);
  bd_work_free(s->wp);
  bd_observer_free(s->ob);
  bd_modal_free(s->modal);
  bd_control_free(s->ctl);
  bd_remap_free(s->rm);
  bd_dense_free(s->dw);
  free(s->y); free(s->ynew); free(s->arm); free(s->tmp); free(s->tmp2); free(s->yworst);
  bd_observer_free(s->obr);
  for (int i = 0; i < 3; i++) { free(s->ry[i]); free(s->ryd[i]); }
  free(s->lf.y); free(s->lf.cs);
  free(bp);
  res->status = rc;
  return rc;
}
