/* make bench: ns per right-hand-side call of the order-n and the dense
 * formulations against N, measured side by side in one run, with fitted growth
 * exponents and the ratio at the paper's case (20 bodies, two-DOF hinges). */
#define _XOPEN_SOURCE 700
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "boomdyn.h"

static double now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

static bd_model *beam(int links, int spatial) {
  bd_spec s;
  bd_spec_init(&s);
  s.kind = spatial ? BD_BEAM_SPATIAL : BD_BEAM_PLANAR;
  s.beam.links = links;
  s.beam.L = 150.0 / links;
  s.beam.rho = 0.3644;
  s.beam.EI = 1.96491e10 * M_PI / 64 * (pow(0.0635, 4) - pow(0.0635 - 2 * 0.00254, 4));
  s.beam.damping = 0.01;
  s.rot.kind = BD_ROT_EQ26;
  s.rot.omega[0] = 0; s.rot.omega[1] = 0; s.rot.omega[2] = 1;
  s.rot.omega1 = 0.0174533; s.rot.t1 = 600; s.rot.bias[0] = 0.001;
  char err[256];
  bd_model *m = bd_model_compile(&s, err, sizeof err);
  if (!m) { fprintf(stderr, "bench: %s\n", err); exit(1); }
  bd_spec_free(&s);
  return m;
}

typedef int (*rhs_fn)(const bd_model *, void *, const bd_instant *, const double *, const double *, double *);
static int call_ordern(const bd_model *m, void *w, const bd_instant *in, const double *q, const double *u, double *ud) {
  return bd_ordern_accel(m, w, in, q, u, NULL, ud);
}
static int call_dense(const bd_model *m, void *w, const bd_instant *in, const double *q, const double *u, double *ud) {
  return bd_dense64_accel(m, w, in, q, u, ud);
}

/* ns per call: repeat until at least min_time seconds, best of BATCHES batches
 * (short batches, many of them: on a shared machine some run unpreempted) */
#define MIN_TIME 0.002
#define BATCHES 25
static double time_call(rhs_fn f, const bd_model *m, void *w, const bd_instant *in, const double *y,
                        double *ud, double min_time) {
  int N = in->N;
  long reps = 1;
  double best = 1e300;
  for (;;) {
    double t0 = now();
    for (long r = 0; r < reps; r++) f(m, w, in, y, y + N, ud);
    double dt = now() - t0;
    if (dt >= min_time) {
      best = dt / reps;
      for (int b = 1; b < BATCHES; b++) {
        t0 = now();
        for (long r = 0; r < reps; r++) f(m, w, in, y, y + N, ud);
        dt = (now() - t0) / reps;
        if (dt < best) best = dt;
      }
      return best * 1e9;
    }
    reps = dt > 0 ? (long)(reps * fmin(100.0, 1.5 * min_time / dt)) + 1 : reps * 10;
  }
}

static double fit_exponent(const double *x, const double *y, int n) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (int i = 0; i < n; i++) {
    double lx = log(x[i]), ly = log(y[i]);
    sx += lx; sy += ly; sxx += lx * lx; sxy += lx * ly;
  }
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

static void random_state(double *y, int N) {
  unsigned s = 12345;
  for (int i = 0; i < 2 * N; i++) {
    s = s * 1103515245u + 12345u;
    y[i] = ((s >> 8) & 0xffff) / 65536.0 * 0.2 - 0.1;
  }
}

static void sweep(int spatial) {
  static const int Ns[] = {10, 20, 50, 100, 200, 500, 1000, 2000, 5000, 10000};
  const int nN = (int)(sizeof Ns / sizeof Ns[0]);
  double xo[16], yo[16], xd[16], yd[16];
  int no = 0, nd = 0, dense_on = 1;
  printf("\n%s beam (%s hinges), ns per right-hand-side call\n", spatial ? "spatial" : "planar",
         spatial ? "two-DOF" : "one-DOF");
  printf("%8s %14s %14s %10s\n", "N (DOF)", "order-n", "dense", "ratio");
  for (int i = 0; i < nN; i++) {
    int N = Ns[i], links = spatial ? N / 2 : N;
    bd_model *m = beam(links, spatial);
    bd_instant in;
    bd_instant_fixed(m, 300.0, &in);
    double *y = malloc(2 * (size_t)N * sizeof *y), *ud = malloc((size_t)N * sizeof *ud);
    random_state(y, N);
    bd_work *w = bd_work_alloc(N);
    double to = time_call(call_ordern, m, w, &in, y, ud, MIN_TIME);
    bd_work_free(w);
    xo[no] = N; yo[no++] = to;
    double td = -1;
    if (dense_on) {
      bd_dense64 *dw = bd_dense64_alloc(N);
      td = time_call(call_dense, m, dw, &in, y, ud, MIN_TIME);
      bd_dense64_free(dw);
      xd[nd] = N; yd[nd++] = td;
      if (td > 0.25e9) dense_on = 0; /* next size would take well over a second */
    }
    if (td > 0) printf("%8d %14.0f %14.0f %10.1f\n", N, to, td, td / to);
    else printf("%8d %14.0f %14s %10s\n", N, to, "(skipped)", "");
    fflush(stdout);
    free(y); free(ud);
    bd_model_free(m);
  }
  printf("fitted growth exponent (ns ~ N^p): order-n p = %.2f (N = %g..%g), dense p = %.2f (N = %g..%g)\n",
         fit_exponent(xo + 3, yo + 3, no - 3), xo[3], xo[no - 1],
         nd > 4 ? fit_exponent(xd + 3, yd + 3, nd - 3) : fit_exponent(xd, yd, nd), nd > 4 ? xd[3] : xd[0], xd[nd - 1]);
}

/* The paper's remark: 20 bodies with two-DOF hinges, order-n 8x faster than a
 * conventional code.  A general chain of 20 bodies (mass, inertia, offsets). */
static void paper_case(void) {
  bd_spec s;
  bd_spec_init(&s);
  s.kind = BD_CHAIN;
  s.nbody = 20;
  s.body = calloc(20, sizeof *s.body);
  for (int b = 0; b < 20; b++) {
    bd_body_spec *p = &s.body[b];
    p->mass = 1.0 + 0.1 * b;
    p->inertia[0] = 0.1; p->inertia[4] = 0.2; p->inertia[8] = 0.25;
    p->r2[0] = -0.5; p->r1[0] = 0.5;
    for (int i = 0; i < 9; i++) p->C0[i] = (i % 4 == 0);
    p->ndof = 2;
    p->axis[0][2] = 1; p->axis[1][1] = 1;
    p->stiffness[0] = p->stiffness[1] = 10;
    p->damping[0] = p->damping[1] = 0.1;
  }
  s.rot.kind = BD_ROT_CONSTANT;
  s.rot.omega[0] = 0.01; s.rot.omega[1] = 0; s.rot.omega[2] = 0.02;
  char err[256];
  bd_model *m = bd_model_compile(&s, err, sizeof err);
  bd_spec_free(&s);
  if (!m) { fprintf(stderr, "bench: %s\n", err); exit(1); }
  bd_instant in;
  bd_instant_fixed(m, 0, &in);
  int N = in.N;
  double *y = malloc(2 * (size_t)N * sizeof *y), *ud = malloc((size_t)N * sizeof *ud);
  random_state(y, N);
  bd_work *w = bd_work_alloc(N);
  bd_dense64 *dw = bd_dense64_alloc(N);
  double to = time_call(call_ordern, m, w, &in, y, ud, MIN_TIME);
  double td = time_call(call_dense, m, dw, &in, y, ud, MIN_TIME);
  printf("\npaper's case: 20 bodies with two-DOF hinges (N = %d): order-n %.0f ns, dense %.0f ns, "
         "order-n %.1f times faster (paper: 8)\n", N, to, td, td / to);
  bd_work_free(w);
  bd_dense64_free(dw);
  free(y); free(ud);
  bd_model_free(m);
}

int main(void) {
  printf("boomdyn %s right-hand-side benchmark (measured in this run; timings vary by machine)\n", BD_VERSION);
  paper_case();
  sweep(0);
  sweep(1);
  return 0;
}
