/* make bench, part 2 and 4: whole runs of the WISP extrusion case for each
 * solver choice at L = 5, 1, 0.25 m, side by side in one run (wall time,
 * steps, right-hand-side calls, linear iterations, the tip deflection at the
 * end against a tight-tolerance reference); the per-step cost of
 * preconditioned GMRES against n; the peak memory of a 10,000-link run. */
#define _XOPEN_SOURCE 700
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include "boomdyn.h"


typedef struct { double tip; } last_row;
static void on_row(void *ctx, const bd_obs *ob, const double *y) {
  (void)y;
  ((last_row *)ctx)->tip = ob->tip[1];
}

static bd_model *wisp(const char *casefile, double L, double beta, int solver, double tol, double t_end) {
  bd_spec s;
  char err[1024];
  if (bd_case_read(casefile, &s, err, sizeof err)) { fprintf(stderr, "%s\n", err); exit(2); }
  s.beam.L = L;
  s.beam.links = 0;
  s.beam.beta = beta;
  s.run.solver = (bd_solver_kind)solver;
  s.run.rtol = tol;
  s.run.atol = tol;
  s.run.nprobe = 0;
  s.run.output_interval = 10.0;
  if (t_end > 0) { s.run.t_end = t_end; s.run.hold = 0; }
  bd_model *m = bd_model_compile(&s, err, sizeof err);
  bd_spec_free(&s);
  if (!m) { fprintf(stderr, "bench: %s\n", err); exit(2); }
  return m;
}

static int run(bd_model *m, bd_run_result *r, double *tip) {
  last_row lr = {NAN};
  bd_run_opts o;
  memset(&o, 0, sizeof o);
  o.on_row = on_row;
  o.ctx = &lr;
  int rc = bd_run(m, &o, r);
  *tip = lr.tip;
  return rc;
}

static void table(const char *casefile, double L, double beta, double t_end, int skip_dense) {
  double tip_ref, tol = 1e-6;
  bd_run_result r;
  /* reference at a tight tolerance, with the solver that stays cheap there:
   * Adams without damping, preconditioned BDF with it */
  int refsv = beta > 0 ? BD_SOLVER_BDF_PGMRES : BD_SOLVER_ADAMS;
  double reftol = beta > 0 ? 1e-9 : 1e-10;
  bd_model *m = wisp(casefile, L, beta, refsv, reftol, t_end);
  int n_end = (int)ceil(149.99625 / L);
  printf("\nextrusion, L = %g m (n up to %d), %s, %s; rtol = atol = %g; reference: %s at %g\n", L,
         n_end, beta > 0 ? "stiffness-proportional damping beta" : "undamped (the paper's model)",
         t_end > 0 ? "first part of the run" : "whole run", tol, bd_solver_name((bd_solver_kind)refsv), reftol);
  if (beta > 0) printf("  beta = %g s (zeta = beta w / 2: %.2g at the highest joint mode)\n", beta,
                       beta * 2 * sqrt(m->k1 / (m->rho * L * L * L)) / 2);
  run(m, &r, &tip_ref);
  printf("  reference: t = %.6g s, tip_y %.9f m, %ld steps, %.2f s wall\n", r.t_reached, tip_ref, r.st.steps, r.wall);
  bd_model_free(m);
  printf("  %-11s %10s %10s %11s %11s %14s %12s\n", "solver", "wall s", "steps", "rhs calls", "lin iters",
         "tip_y m", "|err| m");
  for (int sv = 0; sv < 4; sv++) {
    if (sv == BD_SOLVER_BDF_DENSE && skip_dense) {
      printf("  %-11s %10s   (skipped: dense 2N x 2N LU and finite-difference Jacobian at N = %d)\n", bd_solver_name((bd_solver_kind)sv), "-", n_end);
      continue;
    }
    m = wisp(casefile, L, beta, sv, tol, t_end);
    double tip;
    int rc = run(m, &r, &tip);
    printf("  %-11s %10.2f %10ld %11ld %11ld %14.9f %12.3e%s\n", bd_solver_name((bd_solver_kind)sv), r.wall, r.st.steps, r.st.rhs_evals,
           r.st.lin_iters, tip, fabs(tip - tip_ref), rc ? "  (failed)" : "");
    fflush(stdout);
    bd_model_free(m);
  }
}

/* per-step cost of preconditioned GMRES against n (fixed length, 20 s) */
static void per_step(const char *casefile) {
  static const int ns[] = {150, 300, 600};
  double x[3], y[3];
  printf("\nper-step cost of bdf-pgmres at fixed length (beta = 1e-3 s, rtol = atol = 1e-6, 20 s from a bent state)\n");
  printf("  %6s %10s %10s %12s %14s\n", "n", "steps", "lin iters", "wall s", "us per step");
  for (int i = 0; i < 3; i++) {
    bd_spec s;
    char err[1024];
    if (bd_case_read(casefile, &s, err, sizeof err)) { fprintf(stderr, "%s\n", err); exit(2); }
    s.deploy.law = BD_DEPLOY_NONE;
    s.beam.links = ns[i];
    s.beam.L = 150.0 / ns[i];
    s.beam.beta = 1e-3;
    s.run.solver = BD_SOLVER_BDF_PGMRES;
    s.run.rtol = s.run.atol = 1e-6;
    s.run.t_end = 20;
    s.run.hold = 0;
    s.run.nprobe = 0;
    s.nq0 = ns[i];
    s.q0 = calloc((size_t)ns[i], sizeof(double));
    for (int k = 0; k < ns[i]; k++) s.q0[k] = 0.02 / ns[i] * 30;
    bd_model *m = bd_model_compile(&s, err, sizeof err);
    bd_spec_free(&s);
    if (!m) { fprintf(stderr, "bench: %s\n", err); exit(2); }
    bd_run_result r;
    double tip;
    run(m, &r, &tip);
    x[i] = ns[i];
    y[i] = r.wall / (double)r.st.steps;
    printf("  %6d %10ld %10ld %12.3f %14.2f\n", ns[i], r.st.steps, r.st.lin_iters, r.wall, 1e6 * y[i]);
    bd_model_free(m);
  }
  printf("  growth exponent of the per-step cost, n = 150 -> 600: %.2f\n", log(y[2] / y[0]) / log(x[2] / x[0]));
}

/* peak memory of a 10,000-link planar run, in a child process */
static void peak_memory(const char *casefile) {
  fflush(stdout);
  pid_t pid = fork();
  if (pid == 0) {
    bd_spec s;
    char err[1024];
    if (bd_case_read(casefile, &s, err, sizeof err)) _exit(2);
    s.deploy.law = BD_DEPLOY_NONE;
    s.beam.links = 10000;
    s.beam.L = 0.015;
    s.beam.beta = 1e-3;
    s.run.solver = BD_SOLVER_BDF_PGMRES;
    s.run.rtol = s.run.atol = 1e-6;
    s.run.t_end = 2.0;
    s.run.nprobe = 0;
    s.rot.kind = BD_ROT_CONSTANT;
    s.nq0 = 10000;
    s.q0 = calloc(10000, sizeof(double));
    for (int k = 0; k < 10000; k++) s.q0[k] = 1e-5; /* bent: something to integrate */
    bd_model *m = bd_model_compile(&s, err, sizeof err);
    bd_spec_free(&s);
    if (!m) _exit(2);
    bd_run_result r;
    double tip;
    int rc = run(m, &r, &tip);
    printf("\n10,000-link planar run (bdf-pgmres, 2 s simulated): %ld steps, %.2f s wall, status %d\n",
           r.st.steps, r.wall, rc);
    fflush(stdout);
    bd_model_free(m);
    _exit(rc);
  }
  int st;
  waitpid(pid, &st, 0);
  struct rusage ru;
  getrusage(RUSAGE_CHILDREN, &ru);
  printf("  peak resident memory of that process: %.1f MiB\n", ru.ru_maxrss / 1024.0);
}

int main(int argc, char **argv) {
  const char *casefile = argc > 1 ? argv[1] : "cases/wisp_extrusion.yaml";
  int full = getenv("BENCH_FULL") != NULL;
  const char *part = getenv("BENCH_PART"); /* a, b, c: one part only */
  printf("boomdyn %s whole-run benchmark on %s (measured in this run; timings vary by machine)\n", BD_VERSION, casefile);
  if (!part || strchr(part, 'a')) {
    table(casefile, 5.0, 0.0, -1, 0);
    table(casefile, 1.0, 0.0, full ? -1 : 150, 0);
    table(casefile, 0.25, 0.0, full ? -1 : 40, 1);
  }
  if (!part || strchr(part, 'b')) {
    table(casefile, 5.0, 1e-3, -1, 0);
    table(casefile, 1.0, 1e-3, -1, 0);
    table(casefile, 0.25, 1e-3, full ? -1 : 100, 1);
  }
  if (!part || strchr(part, 'c')) {
    per_step(casefile);
    peak_memory(casefile);
  }
  return 0;
}
