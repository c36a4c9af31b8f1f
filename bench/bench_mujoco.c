/* make bench, part 3: boomdyn's order-n accelerations against MuJoCo's
 * mj_forward on the same hinge chain, measured side by side in one run.
 *
 * The chain: N rigid links of length L, a point mass m (and a small rotary
 * inertia I, which MuJoCo needs for a moving body) at the OUTER end of each
 * link, hinges at the inner ends with rotational springs k (rest angle 0), no
 * damping, a fixed base, uniform gravity.  Planar: one hinge about z per joint,
 * gravity -y.  Spatial: two hinges per joint, z then y (inboard first), gravity
 * with a z component so the motion is 3-D.  Zero angles: straight along +x.
 *
 * MuJoCo gets the chain as MJCF text written into a virtual file system (no
 * files on disk).  tinyxml2 refuses elements nested deeper than 100, so a long
 * chain is split into files of at most CHUNK nested bodies, each ending with an
 * <include> of the next one inside its innermost body (an include is replaced
 * by the children of the included file's top-level element, and may sit
 * anywhere an element may, nested includes included).
 *
 * State order: MuJoCo's qpos/qvel/qacc run root first (and within a joint in
 * the order the joints are listed, z then y); boomdyn's run tip first (and
 * within a joint the outboard hinge first), so the one is the other reversed.
 *
 * Before anything is timed the two codes must agree on the accelerations to
 * REL_TOL relative to the largest component, or the program exits with 1: an
 * answer to a different problem is not timed as if it were the same.  One
 * exception, and it is measured, not assumed: a hinge chain's mass matrix has
 * cond(M) ~ N^3..N^4 (1e11 at N = 1000), so no double precision dense
 * formulation (MuJoCo's, or boomdyn's own bd_dense64) reaches REL_TOL for long
 * chains.  There the test is that boomdyn agrees with a long double dense judge
 * (bd_dense_accel) to REL_TOL and that MuJoCo's own M a = f, re-solved to full
 * accuracy, is no further from boomdyn than bd_dense64 is from the judge.  See
 * the verdict in sweep(). */
#define _XOPEN_SOURCE 700
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <mujoco/mujoco.h>

#include "boomdyn.h"

#define REL_TOL 1e-8
#define CHUNK 50           /* nested bodies per MJCF file */
#define MJ_SLOW 0.2        /* s: stop timing MuJoCo after a call this slow */
#define MIN_TIME 0.002     /* s per batch */
#define BATCHES 25         /* best of: short batches, many of them, so that on a shared machine
                            * some run without being preempted */
/* every mj_forward stage this model does not use (passive forces and gravity stay) */
#define LEAN_FLAGS (mjDSBL_CONSTRAINT | mjDSBL_EQUALITY | mjDSBL_FRICTIONLOSS | mjDSBL_LIMIT | mjDSBL_CONTACT | \
                    mjDSBL_CLAMPCTRL | mjDSBL_WARMSTART | mjDSBL_FILTERPARENT | mjDSBL_ACTUATION | mjDSBL_SENSOR)

/* the chain's data */
static const double LINK = 0.5;     /* m */
static const double MASS = 1.0;     /* kg */
static const double STIFF = 100.0;  /* N m/rad */
static const double G_PLANAR[3] = {0.0, -9.81, 0.0};
static const double G_SPATIAL[3] = {0.0, -9.81, 3.0};
static double rot_inertia(void) { return 1e-4 * MASS * LINK * LINK; }

static double now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

/* ------------------------------------------------------ growable text --- */
typedef struct { char *s; size_t n, cap; } sbuf;

static void sb_printf(sbuf *b, const char *fmt, ...) {
  for (;;) {
    va_list ap;
    va_start(ap, fmt);
    int k = vsnprintf(b->s ? b->s + b->n : NULL, b->s ? b->cap - b->n : 0, fmt, ap);
    va_end(ap);
    if (k < 0) { fprintf(stderr, "bench_mujoco: formatting failed\n"); exit(1); }
    if (b->s && b->n + (size_t)k < b->cap) { b->n += (size_t)k; return; }
    size_t cap = b->cap ? 2 * b->cap : 4096;
    while (cap < b->n + (size_t)k + 1) cap *= 2;
    char *s = realloc(b->s, cap);
    if (!s) { fprintf(stderr, "bench_mujoco: out of memory\n"); exit(1); }
    b->s = s;
    b->cap = cap;
  }
}

static void vfs_add(mjVFS *vfs, const char *name, const sbuf *b) {
  /* the terminating NUL goes along: harmless whether the parser reads a length or a string */
  int size = (int)b->n + 1;
  if (mj_makeEmptyFileVFS(vfs, name, size) != 0) {
    fprintf(stderr, "bench_mujoco: cannot add %s to the VFS\n", name);
    exit(1);
  }
  int i = mj_findFileVFS(vfs, name);
  if (i < 0) { fprintf(stderr, "bench_mujoco: %s not found in the VFS\n", name); exit(1); }
  memcpy(vfs->filedata[i], b->s, (size_t)size);
}

/* ------------------------------------------------------- MuJoCo model --- */
/* The chain as MJCF in a VFS: chain.xml holds the options and the world body,
 * part0.xml ... the nested bodies, root first. */
static mjModel *mujoco_chain(int links, int dpj, const double g[3], int *nfiles) {
  mjVFS *vfs = malloc(sizeof *vfs); /* ~2 MB: not on the stack */
  if (!vfs) { fprintf(stderr, "bench_mujoco: out of memory\n"); exit(1); }
  mj_defaultVFS(vfs);
  double I = rot_inertia();
  sbuf b = {0};
  sb_printf(&b,
            "<mujoco model=\"boomdyn_chain\">\n"
            "  <option gravity=\"%.17g %.17g %.17g\">\n"
            "    <flag contact=\"disable\"/>\n"
            "  </option>\n"
            "  <worldbody>\n"
            "    <include file=\"part0.xml\"/>\n"
            "  </worldbody>\n"
            "</mujoco>\n",
            g[0], g[1], g[2]);
  vfs_add(vfs, "chain.xml", &b);
  int parts = (links + CHUNK - 1) / CHUNK;
  for (int p = 0; p < parts; p++) {
    int j0 = p * CHUNK, j1 = j0 + CHUNK < links ? j0 + CHUNK : links;
    b.n = 0;
    sb_printf(&b, "<mujoco>\n");
    for (int j = j0; j < j1; j++) { /* j = 0 is the root link */
      sb_printf(&b, "<body pos=\"%.17g 0 0\">\n", j == 0 ? 0.0 : LINK);
      sb_printf(&b, " <joint type=\"hinge\" axis=\"0 0 1\" stiffness=\"%.17g\" springref=\"0\""
                    " damping=\"0\" armature=\"0\"/>\n", STIFF);
      if (dpj == 2)
        sb_printf(&b, " <joint type=\"hinge\" axis=\"0 1 0\" stiffness=\"%.17g\" springref=\"0\""
                      " damping=\"0\" armature=\"0\"/>\n", STIFF);
      sb_printf(&b, " <inertial pos=\"%.17g 0 0\" mass=\"%.17g\" diaginertia=\"%.17g %.17g %.17g\"/>\n",
                LINK, MASS, I, I, I);
    }
    if (p + 1 < parts) sb_printf(&b, "<include file=\"part%d.xml\"/>\n", p + 1);
    for (int j = j0; j < j1; j++) sb_printf(&b, "</body>\n");
    sb_printf(&b, "</mujoco>\n");
    char name[32];
    snprintf(name, sizeof name, "part%d.xml", p);
    vfs_add(vfs, name, &b);
  }
  free(b.s);
  char err[1000] = "";
  mjModel *m = mj_loadXML("chain.xml", vfs, err, sizeof err);
  mj_deleteVFS(vfs);
  free(vfs);
  if (!m) { fprintf(stderr, "bench_mujoco: mj_loadXML: %s\n", err); exit(1); }
  if (err[0]) fprintf(stderr, "bench_mujoco: mj_loadXML warning: %s\n", err);
  if (m->nv != dpj * links || m->nbody != links + 1 || m->njnt != dpj * links) {
    fprintf(stderr, "bench_mujoco: MuJoCo compiled nv = %d, nbody = %d, njnt = %d (expected %d, %d, %d)\n",
            m->nv, m->nbody, m->njnt, dpj * links, links + 1, dpj * links);
    exit(1);
  }
  *nfiles = parts + 1;
  return m;
}

/* ------------------------------------------------------ boomdyn model --- */
static bd_model *boomdyn_chain(int links, int dpj, const double g[3]) {
  bd_spec s;
  bd_spec_init(&s);
  s.kind = BD_CHAIN;
  s.nbody = links;
  s.body = calloc((size_t)links, sizeof *s.body);
  if (!s.body) { fprintf(stderr, "bench_mujoco: out of memory\n"); exit(1); }
  double I = rot_inertia();
  for (int b = 0; b < links; b++) { /* tip first */
    bd_body_spec *p = &s.body[b];
    p->mass = MASS;
    p->inertia[0] = p->inertia[4] = p->inertia[8] = I;
    p->r2[0] = -LINK; /* mass centre (outer end) -> own hinge (inner end) */
    /* r1 = 0: hinge k sits at the inboard link's outer end, its mass centre;
     * the root's hinge sits at the anchor A = O (anchor_d = 0) */
    for (int i = 0; i < 9; i++) p->C0[i] = (i % 4 == 0);
    p->ndof = dpj;
    p->axis[0][2] = 1;                     /* z, inboard */
    if (dpj == 2) p->axis[1][1] = 1;       /* then y */
    for (int h = 0; h < dpj; h++) p->stiffness[h] = STIFF;
  }
  s.rot.kind = BD_ROT_NONE;
  s.anchor_d = 0;
  for (int i = 0; i < 3; i++) s.gravity[i] = g[i];
  char err[256];
  bd_model *m = bd_model_compile(&s, err, sizeof err);
  bd_spec_free(&s);
  if (!m) { fprintf(stderr, "bench_mujoco: %s\n", err); exit(1); }
  return m;
}

/* ---------------------------------------------------------------- timing --- */
typedef void (*call_fn)(void *ctx);

typedef struct { const bd_model *m; bd_work *w; const bd_instant *in; const double *q, *u; double *ud; } bd_ctx;
static void call_boomdyn(void *c) {
  bd_ctx *x = c;
  bd_ordern_accel(x->m, x->w, x->in, x->q, x->u, NULL, x->ud);
}
typedef struct { const mjModel *m; mjData *d; } mj_ctx;
static void call_forward(void *c) { mj_ctx *x = c; mj_forward(x->m, x->d); }
static void call_factorM(void *c) { mj_ctx *x = c; mj_factorM(x->m, x->d); }

/* ns per call: repeat until at least min_time seconds, best of BATCHES batches */
static double time_call(call_fn f, void *ctx, double min_time) {
  long reps = 1;
  for (;;) {
    double t0 = now();
    for (long r = 0; r < reps; r++) f(ctx);
    double dt = now() - t0;
    if (dt >= min_time) {
      double best = dt / reps;
      for (int b = 1; b < BATCHES; b++) {
        t0 = now();
        for (long r = 0; r < reps; r++) f(ctx);
        double t = (now() - t0) / reps;
        if (t < best) best = t;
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

static unsigned long long rng; /* xorshift64, seeded per chain: every row reproducible alone */
static double uniform(double a) { /* in [-a, a) */
  rng ^= rng << 13; rng ^= rng >> 7; rng ^= rng << 17;
  return a * (2.0 * (double)(rng >> 11) / 9007199254740992.0 - 1.0);
}

static double max_rel(const double *a, const double *ref, int n) {
  double e = 0, s = 0;
  for (int i = 0; i < n; i++) {
    e = fmax(e, fabs(a[i] - ref[i]));
    s = fmax(s, fabs(ref[i]));
  }
  return e / s;
}

/* MuJoCo's own equations of motion M a = f (f = qfrc_smooth: passive - bias,
 * nothing else acts here) solved to full accuracy: its answer a, corrected by
 * mixed-precision iterative refinement, r = f - M a in long double from MuJoCo's
 * M (mj_fullM), a += M^-1 r through MuJoCo's own LDL factor (mj_solveM).  This
 * removes the round-off of the solve, which a chain's ill-conditioned (dense)
 * mass matrix amplifies beyond REL_TOL for long chains, and leaves any
 * difference in the problem (M and f as MuJoCo forms them) intact. */
static void refine(const mjModel *mm, mjData *md, double *a, double *Mfull, double *r, double *dx) {
  int n = mm->nv;
  mj_fullM(mm, Mfull, md->qM);
  for (int it = 0; it < 3; it++) {
    for (int i = 0; i < n; i++) {
      long double t = md->qfrc_smooth[i];
      for (int j = 0; j < n; j++) t -= (long double)Mfull[(size_t)i * n + j] * a[j];
      r[i] = (double)t;
    }
    mj_solveM(mm, md, dx, r, 1);
    for (int i = 0; i < n; i++) a[i] += dx[i];
  }
}

/* cond_2(M) of MuJoCo's mass matrix, estimated by power iteration on M and on
 * M^-1 (mj_mulM, mj_solveM): a lower bound, close for these well-separated ends. */
static double cond_estimate(const mjModel *mm, mjData *md, double *x, double *y) {
  int n = mm->nv;
  double lam[2] = {0, 0};
  for (int pass = 0; pass < 2; pass++) {
    for (int i = 0; i < n; i++) x[i] = 1.0 + 0.5 * sin(1.0 + i);
    for (int it = 0; it < 200; it++) {
      double nx = 0;
      for (int i = 0; i < n; i++) nx += x[i] * x[i];
      nx = sqrt(nx);
      for (int i = 0; i < n; i++) x[i] /= nx;
      if (pass == 0) mj_mulM(mm, md, y, x);
      else mj_solveM(mm, md, y, x, 1);
      double r = 0;
      for (int i = 0; i < n; i++) r += x[i] * y[i];
      lam[pass] = r; /* Rayleigh quotient */
      memcpy(x, y, (size_t)n * sizeof *x);
    }
  }
  return lam[0] * lam[1];
}

/* ----------------------------------------------------------------- sweep --- */
typedef struct {
  int links, N, nfiles, verdict; /* 0 agree, 1 condition-limited, 2 disagree */
  double tb, tm, tf, tl, diff, diff_ref, ebd, emj, ed64, cond;
} row;

static int sweep(int dpj, const int *sizes, int nsizes) {
  const double *g = dpj == 2 ? G_SPATIAL : G_PLANAR;
  double xb[16], yb[16], xm[16], ym[16];
  row rows[16];
  int nb = 0, nm = 0, mj_on = 1, bad = 0;
  for (int i = 0; i < nsizes; i++) {
    row *R = &rows[i];
    int N = sizes[i], links = N / dpj, nfiles = 0;
    mjModel *mm = mujoco_chain(links, dpj, g, &nfiles);
    mjData *md = mj_makeData(mm);
    if (!md) { fprintf(stderr, "bench_mujoco: mj_makeData failed\n"); exit(1); }
    bd_model *bm = boomdyn_chain(links, dpj, g);
    bd_instant in;
    bd_instant_fixed(bm, 0, &in);
    if (in.N != N) { fprintf(stderr, "bench_mujoco: boomdyn chain has %d DOF, expected %d\n", in.N, N); exit(1); }
    double *q = malloc(9 * (size_t)N * sizeof *q), *Mfull = malloc((size_t)N * N * sizeof *Mfull);
    if (!q || !Mfull) { fprintf(stderr, "bench_mujoco: out of memory\n"); exit(1); }
    double *u = q + N, *ud = u + N, *ref = ud + N, *mjacc = ref + N, *d64 = mjacc + N, *mjr = d64 + N, *r = mjr + N,
           *dx = r + N;
    rng = 0x9E3779B97F4A7C15ull ^ (2654435761ull * (unsigned long long)(N + 7919 * dpj));
    for (int k = 0; k < N; k++) { q[k] = uniform(0.3); u[k] = uniform(0.5); }
    for (int k = 0; k < N; k++) { /* MuJoCo root first = boomdyn reversed */
      md->qpos[k] = q[N - 1 - k];
      md->qvel[k] = u[N - 1 - k];
    }
    bd_work *w = bd_work_alloc(N);
    bd_dense *dw = bd_dense_alloc(N);
    bd_dense64 *dw64 = bd_dense64_alloc(N);
    if (!w || !dw || !dw64) { fprintf(stderr, "bench_mujoco: out of memory\n"); exit(1); }
    mj_forward(mm, md);
    if (md->nefc != 0 || md->ncon != 0) {
      fprintf(stderr, "bench_mujoco: MuJoCo has %d constraint rows, %d contacts (expected none)\n", md->nefc,
              md->ncon);
      exit(1);
    }
    for (int k = 0; k < N; k++) mjacc[k] = md->qacc[N - 1 - k];
    if (bd_ordern_accel(bm, w, &in, q, u, NULL, ud) != 0 || bd_dense_accel(bm, dw, &in, q, u, ref) != 0 ||
        bd_dense64_accel(bm, dw64, &in, q, u, d64) != 0) {
      fprintf(stderr, "bench_mujoco: boomdyn failed at N = %d\n", N);
      exit(1);
    }
    memcpy(mjr, md->qacc, (size_t)N * sizeof *mjr);
    refine(mm, md, mjr, Mfull, r, dx);
    for (int k = 0; k < N; k++) r[k] = mjr[N - 1 - k];
    R->links = links; R->N = N; R->nfiles = nfiles;
    R->diff = max_rel(mjacc, ud, N);
    R->diff_ref = max_rel(r, ud, N);
    R->cond = cond_estimate(mm, md, r, dx);
    R->ebd = max_rel(ud, ref, N);
    R->emj = max_rel(mjacc, ref, N);
    R->ed64 = max_rel(d64, ref, N);
    /* The same problem: the answers agree to REL_TOL, or, where the mass matrix
     * is too ill-conditioned for any double precision dense formulation to reach
     * REL_TOL (cond(M) grows like N^3..N^4 for a hinge chain): boomdyn matches
     * the long double judge to REL_TOL, and MuJoCo's own M a = f, re-solved to
     * full accuracy, is no further from boomdyn than boomdyn's own double dense
     * formulation of the same chain is from the judge (the round-off of forming
     * M and f in double, which no re-solve removes).  A different problem (0.1%
     * off in gravity: 1e-5 at every N) fails at every size, N = 1000 included,
     * and mistakes in the file splitting fail at N = 100 (3 files), which must
     * pass the strict test. */
    R->verdict = R->diff <= REL_TOL ? 0 : (R->ebd <= REL_TOL && R->diff_ref <= fmax(R->ed64, REL_TOL)) ? 1 : 2;
    R->tb = R->tm = R->tf = R->tl = -1;
    if (R->verdict == 2) {
      bad = 1;
    } else {
      bd_ctx bc = {bm, w, &in, q, u, ud};
      mj_ctx mc = {mm, md};
      R->tb = time_call(call_boomdyn, &bc, MIN_TIME);
      xb[nb] = N; yb[nb++] = R->tb;
      if (mj_on) {
        R->tm = time_call(call_forward, &mc, MIN_TIME);
        R->tf = time_call(call_factorM, &mc, MIN_TIME);
        /* the same call with every stage this model does not use switched off */
        int flags = mm->opt.disableflags;
        mm->opt.disableflags |= LEAN_FLAGS;
        mj_forward(mm, md);
        for (int k = 0; k < N; k++)
          if (md->qacc[k] != mjacc[N - 1 - k]) {
            fprintf(stderr, "bench_mujoco: the disable flags changed MuJoCo's accelerations\n");
            exit(1);
          }
        R->tl = time_call(call_forward, &mc, MIN_TIME);
        mm->opt.disableflags = flags;
        xm[nm] = N; ym[nm++] = R->tm;
        if (R->tm > MJ_SLOW * 1e9) mj_on = 0;
      }
    }
    free(q);
    free(Mfull);
    bd_work_free(w);
    bd_dense_free(dw);
    bd_dense64_free(dw64);
    bd_model_free(bm);
    mj_deleteData(md);
    mj_deleteModel(mm);
  }
  static const char *vname[] = {"agree", "MuJoCo's round-off exceeds 1e-8: see accuracy", "DISAGREE: not timed"};
  printf("\n%s chain (%s hinges, gravity %g %g %g m/s^2), ns per call\n", dpj == 2 ? "spatial" : "planar",
         dpj == 2 ? "two-DOF z,y" : "one-DOF z", g[0], g[1], g[2]);
  printf("%6s %6s %12s %12s %9s %12s %13s  %s\n", "links", "DOF", "boomdyn", "MuJoCo", "MJ/bd", "MuJoCo lean",
         "max rel diff", "same problem?");
  for (int i = 0; i < nsizes; i++) {
    const row *R = &rows[i];
    char tb[32] = "-", tm[32] = "-", ra[32] = "-", tl[32] = "-";
    if (R->tb > 0) snprintf(tb, sizeof tb, "%.0f", R->tb);
    if (R->tl > 0) snprintf(tl, sizeof tl, "%.0f", R->tl);
    if (R->tm > 0) snprintf(tm, sizeof tm, "%.0f", R->tm), snprintf(ra, sizeof ra, "%.1f", R->tm / R->tb);
    else if (R->tb > 0) snprintf(tm, sizeof tm, "(skipped)");
    printf("%6d %6d %12s %12s %9s %12s %13.2e  %s\n", R->links, R->N, tb, tm, ra, tl, R->diff,
           vname[R->verdict]);
  }
  if (nb >= 2 && nm >= 2) {
    printf("fitted growth exponent (ns ~ DOF^p, all sizes): boomdyn p = %.2f (DOF %g..%g), "
           "MuJoCo p = %.2f (DOF %g..%g)\n",
           fit_exponent(xb, yb, nb), xb[0], xb[nb - 1], fit_exponent(xm, ym, nm), xm[0], xm[nm - 1]);
    if (nb >= 4 && nm >= 4)
      printf("                         largest three sizes: boomdyn p = %.2f (DOF %g..%g), "
             "MuJoCo p = %.2f (DOF %g..%g)\n",
             fit_exponent(xb + nb - 3, yb + nb - 3, 3), xb[nb - 3], xb[nb - 1],
             fit_exponent(xm + nm - 3, ym + nm - 3, 3), xm[nm - 3], xm[nm - 1]);
  }
  printf("accuracy: MJCF files in the VFS; cond(M) of MuJoCo's mass matrix; max rel error against the\n"
         "  long double judge (ref) of boomdyn, MuJoCo and boomdyn's own double precision dense formulation\n"
         "  (dense64); MuJoCo's M a = f re-solved to full accuracy (refined, see refine()) against boomdyn\n");
  printf("%6s %5s %10s %10s %11s %11s %14s %11s %12s %6s\n", "DOF", "files", "cond(M)", "eps*cond", "bd vs ref", "MJ vs ref",
         "dense64 vs ref", "MJ refined", "MJ factorM", "MJ %");
  for (int i = 0; i < nsizes; i++) {
    const row *R = &rows[i];
    char tf[32] = "-", sh[32] = "-";
    if (R->tf > 0) snprintf(tf, sizeof tf, "%.0f", R->tf), snprintf(sh, sizeof sh, "%.0f", 100 * R->tf / R->tm);
    printf("%6d %5d %10.2e %10.2e %11.2e %11.2e %14.2e %11.2e %12s %6s\n", R->N, R->nfiles, R->cond, R->cond * 2.220446e-16,
           R->ebd, R->emj, R->ed64, R->diff_ref, tf, sh);
  }
  fflush(stdout);
  return bad;
}

static void machine(void) {
  char line[512], model[256] = "unknown";
  int ncpu = 0;
  FILE *f = fopen("/proc/cpuinfo", "r");
  if (f) {
    while (fgets(line, sizeof line, f)) {
      if (!strncmp(line, "model name", 10)) {
        ncpu++;
        if (ncpu == 1) {
          char *c = strchr(line, ':');
          if (c) {
            c++;
            while (*c == ' ' || *c == '\t') c++;
            snprintf(model, sizeof model, "%s", c);
            model[strcspn(model, "\n")] = 0;
          }
        }
      }
    }
    fclose(f);
  }
  printf("boomdyn %s vs MuJoCo %s (mj_version() = %d, header %d), measured in this run; "
         "timings vary by machine\n", BD_VERSION, mj_versionString(), mj_version(), mjVERSION_HEADER);
  printf("machine: %s, %d logical CPUs; compiler: %s%s; mjtNum is %s; single thread\n", model, ncpu,
         __VERSION__,
#ifdef __OPTIMIZE__
         ", optimised",
#else
         ", NOT optimised",
#endif
         sizeof(mjtNum) == 8 ? "double" : "float");
  printf("chain: link L = %g m, point mass m = %g kg at each link's outer end (+ rotary inertia %g kg m^2),\n"
         "  hinge springs k = %g N m/rad (rest 0), no damping, fixed base; state: angles U(-0.3, 0.3) rad,\n"
         "  speeds U(-0.5, 0.5) rad/s; MJCF built in memory (mjVFS), at most %d nested bodies per file,\n"
         "  the files chained by <include> inside the innermost body\n",
         LINK, MASS, rot_inertia(), STIFF, CHUNK);
  printf("timed: boomdyn bd_ordern_accel (accelerations only) against MuJoCo mj_forward with contacts\n"
         "  disabled (<flag contact=\"disable\"/>) and every other flag at its default ('MuJoCo'), and with\n"
         "  every stage the model does not use disabled as well (constraint, equality, frictionloss, limit,\n"
         "  clampctrl, warmstart, filterparent, actuation, sensor: 'MuJoCo lean', same accelerations bit for\n"
         "  bit).  mj_forward also computes world poses of every body and joint axis, subtree centres of\n"
         "  mass, composite inertias, the mass matrix M (CRB, O(N^2) for a chain) and its LDL factor\n"
         "  (O(N^3): a chain's M is dense; 'MJ factorM' is mj_factorM alone), bias forces (RNE), passive\n"
         "  forces, and passes over the (absent) tendons, actuators, sensors, constraints (nefc = 0; energy\n"
         "  is off by default).  Best of %d batches of >= %g s each; MuJoCo is no longer timed after a call\n"
         "  slower than %g s.\n", BATCHES, MIN_TIME, MJ_SLOW);
  printf("same problem?  max |a_MJ - a_bd| / max |a_bd| <= %g ('agree'); or, where cond(M) puts that\n"
         "  out of reach of any double precision dense formulation: boomdyn within %g of a long double\n"
         "  dense judge (bd_dense_accel), and MuJoCo's M a = f re-solved to full accuracy (iterative\n"
         "  refinement with a long double residual) no further from boomdyn than boomdyn's own double\n"
         "  dense formulation (bd_dense64_accel) is from the judge; otherwise not timed, exit 1\n",
         REL_TOL, REL_TOL);
}

int main(void) {
  static const int planar[] = {10, 30, 100, 300, 1000};
  static const int spatial[] = {20, 60, 200, 600};
  double t0 = now();
  machine();
  int bad = sweep(1, planar, (int)(sizeof planar / sizeof planar[0]));
  bad |= sweep(2, spatial, (int)(sizeof spatial / sizeof spatial[0]));
  printf("\nwall time %.1f s\n", now() - t0);
  if (bad) {
    printf("bench_mujoco: the codes DISAGREE beyond %g for some chain (see above)\n", REL_TOL);
    return 1;
  }
  return 0;
}
