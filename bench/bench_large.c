/* make bench, part 6 (docs/performance.md, Large chains): a deploying boom
 * of n = 1e2 .. 1e5 links, planar and spatial, each run in a child process
 * of its own.  Per run: the CPU time per solver step (the machine may be
 * shared: the process's own time, best of BENCH_LARGE_REPS), the peak resident memory
 * (VmHWM of /proc/self/status) and the heap the run holds (mallinfo2, at
 * its output rows), and for the library's own per-link workspaces the heap
 * each takes.  The bytes per link are slopes fitted over n (least squares
 * over n >= 1e3), so that fixed overheads (the program, the libraries, the
 * SUNDIALS context) drop out; the time per step is fitted as a power of n.
 *
 * The boom: links of L = 1 m of the WISP tube (rho = 0.3644 kg/m, EI =
 * 4441 N m^2), extruding at 0.01 m/s to n m (the last 10 m, over 1000 s) from a
 * base spinning at 1 deg/s (spatial: with 0.002 rad/s along the boom), from
 * rest; every buffer is sized for the n + 1 links the deployment reaches.
 * The run covers the first 0.05 s with a link event (a rebuild of the
 * solver) at 0.01 s.  BENCH_LARGE_MAX caps n (default 1e5; 1e6 adds a point);
 * BENCH_LARGE_MIN the smallest; BENCH_LARGE_REPS the repetitions per point
 * below 3e4 links (best of, default 2; one above); BENCH_LARGE_SERIES a
 * subset of "pqst" (planar auto, planar bdf2-pgmres, spatial auto, spatial
 * bdf2-pgmres; default all). */
#define _GNU_SOURCE
#include <malloc.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "boomdyn.h"

typedef struct {
  double wall, cpu, us_step, tip, hwm, heap_run, heap_model, heap_work, heap_obs, heap_remap;
  long steps;
  int status, N;
} point;

static double heap_now(void) {
  struct mallinfo2 mi = mallinfo2();
  return (double)mi.uordblks + (double)mi.hblkhd;
}

/* the process's CPU time, s: with the machine shared, steadier than the wall clock */
static double cpu_now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

/* a size line of /proc/self/status ("VmHWM:", the peak resident set;
 * "VmRSS:", the resident set now), bytes */
static double proc_status_bytes(const char *key) {
  FILE *f = fopen("/proc/self/status", "r");
  char line[256];
  const size_t n = strlen(key);
  double kb = NAN;
  if (!f) return NAN;
  while (fgets(line, sizeof line, f))
    if (!strncmp(line, key, n)) kb = atof(line + n);
  fclose(f);
  return 1024.0 * kb;
}
static double vm_hwm(void) { return proc_status_bytes("VmHWM:"); }
static double vm_rss(void) { return proc_status_bytes("VmRSS:"); }

static bd_model *boom(int n, int spatial, bd_solver_kind sv) {
  bd_spec s;
  char err[1024];
  bd_spec_init(&s);
  s.kind = spatial ? BD_BEAM_SPATIAL : BD_BEAM_PLANAR;
  s.beam.L = 1.0;
  s.beam.rho = 0.3644;
  s.beam.EI = 4441.0;
  s.rot.kind = BD_ROT_CONSTANT;
  s.rot.omega[0] = spatial ? 0.002 : 0.0;
  s.rot.omega[2] = 0.0174533;
  s.deploy.law = BD_DEPLOY_CONSTANT;
  /* 10 m more over 1000 s, to n m: the model (every buffer of the run) is
   * sized for the n + 1 links it reaches; a link comes out at 0.01 s */
  s.deploy.speed = 0.01;
  s.deploy.start_length = n - 9.0 - 0.01 * s.deploy.speed;
  s.deploy.final_length = n;
  s.run.t_end = 0.05;
  s.run.output_interval = 0.01;
  s.run.snapshots = 0;
  s.run.solver = sv;
  bd_model *m = bd_model_compile(&s, err, sizeof err);
  bd_spec_free(&s);
  if (!m) { fprintf(stderr, "bench_large: %s\n", err); exit(2); }
  return m;
}

static double heap_peak;
static int nmin; /* BENCH_LARGE_MIN: the smallest n run */
static double tip_last; /* the tip's b2 at the last row */
static void on_row(void *ctx, const bd_obs *ob, const double *y) {
  (void)ctx; (void)y;
  tip_last = ob->tip[1];
  double h = heap_now();
  if (h > heap_peak) heap_peak = h;
}

/* one run of n links in a child: the point through a pipe */
static point measure(int n, int spatial, bd_solver_kind sv) {
  point p;
  memset(&p, 0, sizeof p);
  p.status = -1;
  int fd[2];
  if (pipe(fd)) return p;
  fflush(stdout);
  pid_t pid = fork();
  if (pid == 0) {
    close(fd[0]);
    double h0 = heap_now();
    bd_model *m = boom(n, spatial, sv);
    p.heap_model = heap_now() - h0;
    p.N = m->nmax;
    /* the library's per-link workspaces, each alone (the run makes the
     * right-hand side's bd_work, with a preconditioner its factors', two
     * observers and, for a deploying beam, a remap) */
    h0 = heap_now();
    bd_work *w = bd_work_alloc_for(m, m->nmax, 0);
    p.heap_work = heap_now() - h0;
    bd_work_free(w);
    h0 = heap_now();
    bd_observer *ob = bd_observer_alloc(m->nmax);
    p.heap_obs = heap_now() - h0;
    bd_observer_free(ob);
    h0 = heap_now();
    bd_remap *rm = bd_remap_alloc(m);
    p.heap_remap = heap_now() - h0;
    bd_remap_free(rm);
    bd_run_opts o;
    memset(&o, 0, sizeof o);
    o.on_row = on_row;
    bd_run_result r;
    heap_peak = 0;
    double hm = heap_now(), c0 = cpu_now();
    p.status = bd_run(m, &o, &r);
    p.cpu = cpu_now() - c0;
    p.tip = tip_last;
    p.heap_run = heap_peak - hm;
    p.hwm = vm_hwm();
    p.wall = r.wall;
    p.steps = r.st.steps;
    p.us_step = 1e6 * p.cpu / (r.st.steps > 0 ? r.st.steps : 1);
    bd_model_free(m);
    ssize_t k = write(fd[1], &p, sizeof p);
    _exit(k == (ssize_t)sizeof p ? 0 : 1);
  }
  close(fd[1]);
  if (pid < 0 || read(fd[0], &p, sizeof p) != (ssize_t)sizeof p) p.status = -1;
  close(fd[0]);
  if (pid > 0) waitpid(pid, NULL, 0);
  return p;
}

/* The resident memory each per-link piece takes as the run uses it, in a
 * child of its own (nothing freed before the end, so that no page is
 * reused): the model; one bd_work through the right-hand side's pass, and
 * one through the preconditioner's factor and solve; the observer through
 * a full observation.  Bytes, through a pipe. */
enum { RC_MODEL, RC_WORK_RHS, RC_WORK_PRE, RC_OBS, RC_COUNT };
static int resident_parts(int n, int spatial, double *part) {
  int fd[2];
  if (pipe(fd)) return -1;
  fflush(stdout);
  pid_t pid = fork();
  if (pid == 0) {
    close(fd[0]);
    double v[RC_COUNT], r0 = vm_rss();
    bd_model *m = boom(n, spatial, BD_SOLVER_AUTO);
    v[RC_MODEL] = vm_rss() - r0;
    bd_instant in;
    bd_instant_fixed(m, m->t_run, &in);
    double *y = calloc(2 * (size_t)in.N, sizeof(double)), *x = calloc((size_t)in.N, sizeof(double));
    for (int k = 0; k < in.N; k++) { y[k] = 1e-4; x[k] = 1.0; }
    r0 = vm_rss();
    bd_work *w = bd_work_alloc_for(m, m->nmax, 0);
    bd_ordern_accel(m, w, &in, y, y + in.N, NULL, x);
    v[RC_WORK_RHS] = vm_rss() - r0;
    r0 = vm_rss();
    bd_work *wp = bd_work_alloc_for(m, m->nmax, 1);
    bd_ordern_factor(m, wp, &in, y, x);
    bd_ordern_solve(m, wp, in.N, y, x);
    v[RC_WORK_PRE] = vm_rss() - r0;
    r0 = vm_rss();
    bd_observer *ob = bd_observer_alloc(m->nmax);
    bd_obs o;
    bd_observe(m, w, ob, &in, y, &o);
    v[RC_OBS] = vm_rss() - r0;
    ssize_t k = write(fd[1], v, sizeof v);
    _exit(k == (ssize_t)sizeof v ? 0 : 1);
  }
  close(fd[1]);
  int ok = pid > 0 && read(fd[0], part, RC_COUNT * sizeof(double)) == (ssize_t)(RC_COUNT * sizeof(double));
  close(fd[0]);
  if (pid > 0) waitpid(pid, NULL, 0);
  return ok ? 0 : -1;
}

/* least-squares slope of y over x, and of log y over log x */
static double slope(const double *x, const double *y, int k) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (int i = 0; i < k; i++) { sx += x[i]; sy += y[i]; sxx += x[i] * x[i]; sxy += x[i] * y[i]; }
  return (k * sxy - sx * sy) / (k * sxx - sx * sx);
}
static double exponent(const double *x, const double *y, int k) {
  double lx[16], ly[16];
  for (int i = 0; i < k; i++) { lx[i] = log(x[i]); ly[i] = log(y[i]); }
  return slope(lx, ly, k);
}

static void series(int spatial, bd_solver_kind sv, int nmax_links, int reps) {
  static const int ns[] = {100, 300, 1000, 3000, 10000, 30000, 100000, 1000000};
  double x[16], hwm[16], heap[16], us[16], mod[16], wk[16], obs[16], rmp[16];
  int k = 0, kfit0 = -1;
  printf("\n%s boom, %s: n links (N DOF), steps in 0.05 s, CPU us per step (best of %d), peak RSS, heap of the run\n",
         spatial ? "spatial" : "planar", bd_solver_name(sv), reps);
  printf("  %7s %7s %6s %10s %10s %11s %11s %16s\n", "n", "N", "steps", "us/step", "us/step/N", "VmHWM MiB",
         "run heap MiB", "tip b2 at end");
  for (size_t i = 0; i < sizeof ns / sizeof ns[0] && ns[i] <= nmax_links; i++) {
    if (ns[i] < nmin) continue;
    point best;
    memset(&best, 0, sizeof best);
    for (int r = 0; r < (ns[i] < 30000 ? reps : 1); r++) {
      point p = measure(ns[i], spatial, sv);
      if (p.status != 0) { printf("  %7d  run failed (status %d)\n", ns[i], p.status); return; }
      if (r == 0 || p.us_step < best.us_step) { double h = fmax(best.hwm, p.hwm); best = p; best.hwm = h; }
    }
    x[k] = ns[i];
    hwm[k] = best.hwm;
    heap[k] = best.heap_run;
    us[k] = best.us_step;
    mod[k] = best.heap_model;
    wk[k] = best.heap_work;
    obs[k] = best.heap_obs;
    rmp[k] = best.heap_remap;
    if (kfit0 < 0 && ns[i] >= 1000) kfit0 = k;
    printf("  %7d %7d %6ld %10.1f %10.4f %11.1f %11.1f %16.9e\n", ns[i], best.N, best.steps, best.us_step,
           best.us_step / best.N, best.hwm / 1048576.0, best.heap_run / 1048576.0, best.tip);
    fflush(stdout);
    k++;
  }
  if (kfit0 < 0 || k - kfit0 < 2) return;
  int kf = k - kfit0;
  const double *xf = x + kfit0;
  printf("  time per step ~ n^%.2f (n = %g .. %g), ~ n^%.2f (n >= 1e3)\n", exponent(x, us, k), x[0], x[k - 1],
         exponent(xf, us + kfit0, kf));
  printf("  bytes per link (slopes over n >= 1e3): peak RSS %.0f, heap of the run %.0f; allocated: the model %.0f, "
         "the right-hand side's bd_work %.0f, an observer %.0f, a remap %.0f\n",
         slope(xf, hwm + kfit0, kf), slope(xf, heap + kfit0, kf), slope(xf, mod + kfit0, kf),
         slope(xf, wk + kfit0, kf), slope(xf, obs + kfit0, kf), slope(xf, rmp + kfit0, kf));
  double a[RC_COUNT], b[RC_COUNT];
  int n1 = (int)x[k - 2], n2 = (int)x[k - 1];
  if (resident_parts(n1, spatial, a) || resident_parts(n2, spatial, b)) return;
  printf("  resident bytes per link as the run touches them (n = %d -> %d): the model %.0f, a bd_work through the "
         "right-hand side %.0f, through the preconditioner %.0f, the observer %.0f\n", n1, n2,
         (b[RC_MODEL] - a[RC_MODEL]) / (n2 - n1), (b[RC_WORK_RHS] - a[RC_WORK_RHS]) / (n2 - n1),
         (b[RC_WORK_PRE] - a[RC_WORK_PRE]) / (n2 - n1), (b[RC_OBS] - a[RC_OBS]) / (n2 - n1));
}

int main(void) {
  const char *e = getenv("BENCH_LARGE_MAX"), *r = getenv("BENCH_LARGE_REPS"), *mn = getenv("BENCH_LARGE_MIN");
  const char *which = getenv("BENCH_LARGE_SERIES"); /* a subset of "pqst", default all */
  int nmax = e ? atoi(e) : 100000, reps = r ? atoi(r) : 2;
  if (reps < 1) reps = 1;
  nmin = mn ? atoi(mn) : 0;
  if (!which) which = "pqst";
  printf("boomdyn %s large-chain benchmark (docs/performance.md, Large chains; timings vary with the machine's load)\n",
         BD_VERSION);
  if (strchr(which, 'p')) series(0, BD_SOLVER_AUTO, nmax, reps);
  if (strchr(which, 'q')) series(0, BD_SOLVER_BDF2_PGMRES, nmax, reps);
  if (strchr(which, 's')) series(1, BD_SOLVER_AUTO, nmax, reps);
  if (strchr(which, 't')) series(1, BD_SOLVER_BDF2_PGMRES, nmax, reps);
  return 0;
}
