/* Solver experiments outside bd_run: one small event loop that
 * drives either CVODE or ARKODE's ARKStep (DIRK/ESDIRK tables) on the
 * library's right-hand side (bd_instant_at + bd_ordern_accel) with the
 * order-n preconditioner (bd_ordern_factor / bd_ordern_solve), extrusion and
 * retraction as root-finding events (bd_extrude_state, bd_remap_retract),
 * and reports the tip deflection y at the case's read-off length, the wall
 * time and the step count.  Timings are wall clock: compare rows of one run.
 *
 *   bench_solvers CASE READOFF_LENGTH METHOD[,METHOD...] RTOL [--set k=v ...]
 *
 * METHOD: adams | adamsK (max order K) | amK-pgmres (Adams-Moulton up to order K
 * with Newton and the preconditioned GMRES; K = 2: the trapezoidal rule) | bdfK-pgmres (K = max order 1..5) | bdfK-sld (stability-limit
 * detection) | bdfK-wq (velocity tolerance x100) | ark-<table> with table one of
 * esdirk324, esdirk325, esdirk436, esdirk437, esdirk547, sdirk534, ark436,
 * sdirk212, billington, trbdf2, kvaerno437, cash534. */
#define _XOPEN_SOURCE 700
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <arkode/arkode_arkstep.h>
#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_spgmr.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include "boomdyn.h"

typedef struct {
  const char *name;
  int ark;        /* 0 CVODE, 1 ARKStep */
  int adams, maxord, sld, wq, newton; /* newton: Adams with Newton + preconditioned GMRES */
  ARKODE_DIRKTableID dirk;
} method;

typedef struct {
  const bd_model *m;
  bd_work *ws, *wp;
  int n, N;
  double *arm, *kk, *tmp, gamma;
} sim;

static double now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

static int rhs(double t, N_Vector yv, N_Vector ydot, void *ud) {
  sim *s = ud;
  const double *y = N_VGetArrayPointer(yv);
  double *yd = N_VGetArrayPointer(ydot);
  bd_instant in;
  bd_instant_at(s->m, t, s->n, &in);
  memcpy(yd, y + s->N, (size_t)s->N * sizeof(double));
  return bd_ordern_accel(s->m, s->ws, &in, y, y + s->N, NULL, yd + s->N) ? 1 : 0;
}

static int roots(double t, N_Vector yv, double *g, void *ud) {
  (void)yv;
  sim *s = ud;
  double l;
  bd_deploy_length(s->m, t, &l, NULL, NULL);
  double d = l - s->n * s->m->L;
  g[0] = s->m->dep.retract ? d : d - s->m->L;
  return 0;
}

static int psetup(double t, N_Vector yv, N_Vector fy, int jok, int *jcur, double gamma, void *ud) {
  (void)fy; (void)jok;
  sim *s = ud;
  bd_instant in;
  bd_instant_at(s->m, t, s->n, &in);
  for (int k = 0; k < s->N; k++) {
    double kk = bd_joint_stiffness(s->m, &in, k);
    s->kk[k] = kk;
    s->arm[k] = gamma * (s->m->damp[k] + s->m->beta * kk) + gamma * gamma * kk;
  }
  s->gamma = gamma;
  *jcur = 1;
  return bd_ordern_factor(s->m, s->wp, &in, N_VGetArrayPointer(yv), s->arm) ? 1 : 0;
}

static int psolve(double t, N_Vector yv, N_Vector fy, N_Vector rv, N_Vector zv, double gamma, double delta,
                  int lr, void *ud) {
  (void)t; (void)yv; (void)fy; (void)delta; (void)lr; (void)gamma;
  sim *s = ud;
  const int N = s->N;
  const double *b = N_VGetArrayPointer(rv);
  double *z = N_VGetArrayPointer(zv), g = s->gamma;
  for (int k = 0; k < N; k++) s->tmp[k] = s->arm[k] * b[N + k] + g * s->kk[k] * b[k];
  bd_ordern_solve(s->m, s->wp, N, s->tmp, z + N);
  for (int k = 0; k < N; k++) {
    z[N + k] = b[N + k] - z[N + k];
    z[k] = b[k] + g * z[N + k];
  }
  return 0;
}

/* error weights: positions at rtol/atol, velocities 100x looser */
typedef struct { double rtol, atol; int N; } wtol;
static wtol g_wt; /* bench only: one run at a time */
static int ewt(N_Vector yv, N_Vector wv, void *ud) {
  (void)ud;
  const double *y = N_VGetArrayPointer(yv);
  double *w = N_VGetArrayPointer(wv);
  int n2 = (int)N_VGetLength(yv), N = n2 / 2;
  for (int i = 0; i < n2; i++) {
    double f = i >= N ? 100.0 : 1.0;
    w[i] = 1.0 / (f * (g_wt.rtol * fabs(y[i]) + g_wt.atol));
  }
  return 0;
}

static const struct { const char *name; ARKODE_DIRKTableID id; } tables[] = {
  {"esdirk324", ARKODE_ESDIRK324L2SA_4_2_3}, {"esdirk325", ARKODE_ESDIRK325L2SA_5_2_3},
  {"esdirk436", ARKODE_ESDIRK436L2SA_6_3_4}, {"esdirk437", ARKODE_ESDIRK437L2SA_7_3_4},
  {"esdirk547", ARKODE_ESDIRK547L2SA_7_4_5}, {"sdirk534", ARKODE_SDIRK_5_3_4},
  {"ark436", ARKODE_ARK436L2SA_DIRK_6_3_4}, {"sdirk212", ARKODE_SDIRK_2_1_2},
  {"billington", ARKODE_BILLINGTON_3_3_2}, {"trbdf2", ARKODE_TRBDF2_3_3_2},
  {"kvaerno437", ARKODE_KVAERNO_7_4_5}, {"cash534", ARKODE_CASH_5_3_4},
};

static int parse_method(const char *s, method *me) {
  memset(me, 0, sizeof *me);
  me->name = s;
  me->maxord = 5;
  if (!strcmp(s, "adams")) { me->adams = 1; me->maxord = 12; return 0; }
  if (!strncmp(s, "am", 2) && s[2] >= '1' && s[2] <= '9' && !strcmp(s + 3, "-pgmres")) {
    me->adams = me->newton = 1; me->maxord = s[2] - '0'; return 0;
  }
  if (!strncmp(s, "adams", 5) && atoi(s + 5) >= 1 && atoi(s + 5) <= 12) { me->adams = 1; me->maxord = atoi(s + 5); return 0; }
  if (!strncmp(s, "ark-", 4)) {
    for (size_t i = 0; i < sizeof tables / sizeof tables[0]; i++)
      if (!strcmp(s + 4, tables[i].name)) { me->ark = 1; me->dirk = tables[i].id; return 0; }
    return -1;
  }
  if (!strncmp(s, "bdf", 3) && s[3] >= '1' && s[3] <= '5' && s[4] == '-') {
    me->maxord = s[3] - '0';
    if (!strcmp(s + 5, "pgmres")) return 0;
    if (!strcmp(s + 5, "sld")) { me->sld = 1; return 0; }
    if (!strcmp(s + 5, "wq")) { me->wq = 1; return 0; }
  }
  return -1;
}

typedef struct { void *mem; N_Vector y; SUNLinearSolver LS; SUNNonlinearSolver NLS; } integ;

static void integ_free(const method *me, integ *I) {
  if (me->ark) ARKStepFree(&I->mem); else CVodeFree(&I->mem);
  if (I->LS) SUNLinSolFree(I->LS);
  if (I->NLS) SUNNonlinSolFree(I->NLS);
  N_VDestroy(I->y);
  memset(I, 0, sizeof *I);
}

static int integ_build(const method *me, integ *I, sim *s, SUNContext ctx, double t, const double *y,
                       double rtol, double atol) {
  int n2 = 2 * s->N, dir = s->m->dep.retract ? -1 : 1;
  I->y = N_VNew_Serial(n2, ctx);
  memcpy(N_VGetArrayPointer(I->y), y, (size_t)n2 * sizeof(double));
  g_wt.rtol = rtol;
  g_wt.atol = atol;
  if (me->ark) {
    I->mem = ARKStepCreate(NULL, rhs, t, I->y, ctx);
    ARKStepSetTableNum(I->mem, me->dirk, ARKODE_ERK_NONE);
    ARKStepSetUserData(I->mem, s);
    ARKStepSStolerances(I->mem, rtol, atol);
    ARKStepSetMaxNumSteps(I->mem, 10000000);
    I->LS = SUNLinSol_SPGMR(I->y, SUN_PREC_LEFT, 30, ctx);
    ARKStepSetLinearSolver(I->mem, I->LS, NULL);
    ARKStepSetPreconditioner(I->mem, psetup, psolve);
    ARKStepRootInit(I->mem, 1, roots);
    ARKStepSetRootDirection(I->mem, &dir);
    ARKStepSetNoInactiveRootWarn(I->mem);
    return 0;
  }
  I->mem = CVodeCreate(me->adams ? CV_ADAMS : CV_BDF, ctx);
  CVodeInit(I->mem, rhs, t, I->y);
  CVodeSetUserData(I->mem, s);
  if (me->wq) CVodeWFtolerances(I->mem, ewt); else CVodeSStolerances(I->mem, rtol, atol);
  CVodeSetMaxNumSteps(I->mem, 10000000);
  CVodeSetMaxOrd(I->mem, me->maxord);
  if (me->sld) CVodeSetStabLimDet(I->mem, SUNTRUE);
  if (me->adams && !me->newton) {
    I->NLS = SUNNonlinSol_FixedPoint(I->y, 0, ctx);
    CVodeSetNonlinearSolver(I->mem, I->NLS);
  } else {
    I->LS = SUNLinSol_SPGMR(I->y, SUN_PREC_LEFT, 30, ctx);
    CVodeSetLinearSolver(I->mem, I->LS, NULL);
    CVodeSetPreconditioner(I->mem, psetup, psolve);
  }
  CVodeRootInit(I->mem, 1, roots);
  CVodeSetRootDirection(I->mem, &dir);
  CVodeSetNoInactiveRootWarn(I->mem);
  return 0;
}

static long integ_steps(const method *me, integ *I) {
  long v = 0;
  if (me->ark) ARKStepGetNumSteps(I->mem, &v); else CVodeGetNumSteps(I->mem, &v);
  return v;
}

/* time at which the deployed length is lr (bisection over the motion) */
static double time_at_length(const bd_model *m, double lr) {
  double a = m->t_start, b = m->t_stop, la, l;
  bd_deploy_length(m, a, &la, NULL, NULL);
  for (int i = 0; i < 200; i++) {
    double c = 0.5 * (a + b);
    bd_deploy_length(m, c, &l, NULL, NULL);
    if ((l - lr) * (la - lr) > 0) { a = c; la = l; } else b = c;
  }
  return 0.5 * (a + b);
}

/* one run to the read-off instant; returns 0 and the tip y there */
static int run(const bd_model *m, const method *me, double rtol, double lread, double *tip, long *steps,
               double *wall) {
  SUNContext ctx;
  SUNContext_Create(NULL, &ctx);
  sim S = {0}, *s = &S;
  s->m = m;
  s->ws = bd_work_alloc(m->nmax);
  s->wp = bd_work_alloc(m->nmax);
  s->arm = calloc((size_t)m->nmax, sizeof(double));
  s->kk = calloc((size_t)m->nmax, sizeof(double));
  s->tmp = calloc((size_t)m->nmax, sizeof(double));
  double *y = calloc(2 * (size_t)m->nmax, sizeof(double)), *yn = calloc(2 * (size_t)m->nmax, sizeof(double));
  bd_remap *rm = bd_remap_alloc(m);
  bd_observer *ob = bd_observer_alloc(m->nmax);
  double bp[64];
  double tread = time_at_length(m, lread), t = m->t_start, w0 = now();
  int nbp = bd_motion_breakpoints(m, t, tread, bp, 60), ibp = 0, rc = 0;
  s->n = bd_deploy_initial_links(m);
  s->N = s->n * m->dpj;
  integ I = {0};
  *steps = 0;
  integ_build(me, &I, s, ctx, t, y, rtol, rtol);
  while (t < tread) {
    while (ibp < nbp && bp[ibp] <= t) ibp++;
    double tstop = ibp < nbp && bp[ibp] < tread ? bp[ibp] : tread, tret = t;
    int flag;
    if (me->ark) { ARKStepSetStopTime(I.mem, tstop); flag = ARKStepEvolve(I.mem, tstop, I.y, &tret, ARK_NORMAL); }
    else { CVodeSetStopTime(I.mem, tstop); flag = CVode(I.mem, tstop, I.y, &tret, CV_NORMAL); }
    t = tret;
    memcpy(y, N_VGetArrayPointer(I.y), 2 * (size_t)s->N * sizeof(double));
    if (flag < 0) { fprintf(stderr, "%s: failure %d at t = %g\n", me->name, flag, t); rc = 1; break; }
    int rebuild = t >= tstop && t < tread;
    if (flag == 2) { /* CV_ROOT_RETURN == ARK_ROOT_RETURN */
      int Nb = s->N;
      if (!m->dep.retract) {
        s->n++;
        s->N = s->n * m->dpj;
        bd_extrude_state(Nb, y, s->N, yn);
      } else {
        bd_instant a, b;
        bd_instant_at(m, t, s->n, &a);
        bd_instant_at(m, t, s->n - 1, &b);
        double rp, rv;
        char msg[256];
        if (bd_remap_retract(m, rm, &a, &b, y, yn, &rp, &rv, msg, sizeof msg)) { fprintf(stderr, "%s\n", msg); rc = 1; break; }
        s->n--;
        s->N = s->n * m->dpj;
      }
      memcpy(y, yn, 2 * (size_t)s->N * sizeof(double));
      rebuild = 1;
    }
    if (rebuild) {
      *steps += integ_steps(me, &I);
      integ_free(me, &I);
      integ_build(me, &I, s, ctx, t, y, rtol, rtol);
    }
  }
  *steps += integ_steps(me, &I);
  *wall = now() - w0;
  bd_instant in;
  bd_obs o;
  bd_instant_at(m, t, s->n, &in);
  bd_observe(m, s->ws, ob, &in, y, &o);
  *tip = o.tip[1];
  integ_free(me, &I);
  bd_work_free(s->ws); bd_work_free(s->wp); free(s->arm); free(s->kk); free(s->tmp); free(y); free(yn);
  bd_remap_free(rm); bd_observer_free(ob);
  SUNContext_Free(&ctx);
  return rc;
}

int main(int argc, char **argv) {
  if (argc < 5) {
    fprintf(stderr, "usage: bench_solvers CASE READOFF_LENGTH METHOD[,METHOD...] RTOL [--set k=v ...]\n");
    return 2;
  }
  const char *sets[32];
  int nsets = 0;
  for (int i = 5; i + 1 < argc && nsets < 32; i += 2)
    if (!strcmp(argv[i], "--set")) sets[nsets++] = argv[i + 1];
  bd_spec sp;
  char err[1024];
  if (bd_case_read_set(argv[1], sets, nsets, &sp, err, sizeof err)) { fprintf(stderr, "%s\n", err); return 2; }
  bd_model *m = bd_model_compile(&sp, err, sizeof err);
  bd_spec_free(&sp);
  if (!m) { fprintf(stderr, "%s\n", err); return 2; }
  double lread = atof(argv[2]), rtol = atof(argv[4]);
  char list[1024];
  snprintf(list, sizeof list, "%s", argv[3]);
  for (char *tok = strtok(list, ","); tok; tok = strtok(NULL, ",")) {
    method me;
    if (parse_method(tok, &me)) { fprintf(stderr, "unknown method %s\n", tok); return 2; }
    double tip = NAN, wall = 0;
    long steps = 0;
    int rc = run(m, &me, rtol, lread, &tip, &steps, &wall);
    printf("%-16s L %-7g rtol %-7.1e tip_y %12.6f  wall %8.3f s  steps %9ld%s\n", tok, m->L, rtol, tip, wall, steps,
           rc ? "  FAILED" : "");
    fflush(stdout);
  }
  bd_model_free(m);
  return 0;
}
