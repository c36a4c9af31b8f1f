/* Shared by the deployment unit tests (test_deploy.c, test_remap.c): the
 * WISP antenna's numbers, a run recorder (rows and events) and the models. */
#ifndef BD_DEPLOY_UTIL_H
#define BD_DEPLOY_UTIL_H
#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "boomdyn.h"
#include "testutil.h"

/* WISP antenna (README, the paper's cases) */
#define WISP_L 5.0
#define WISP_RHO 0.3644
#define WISP_EI 4447.6
#define WISP_SPIN 0.0174533
#define VMAX 0.26666
#define TMAX 750.0
#define DEG (3.14159265358979323846 / 180.0)

#define TOL_EVENT 1e-8    /* s */
#define TOL_REMAP_RUN 1e-10 /* m, m/s */
#define TOL_CLOSED 1e-12

/* ------------------------------------------------------------ recording --- */

typedef struct { double t; int kind, nb, na; double rp, rv; } ev_rec;
typedef struct {
  double t, length, d, tip[3], total, jacobi, ymax, kinetic, spring, gravity;
  int n, N, jacobi_ok;
} row_rec;

typedef struct {
  ev_rec *ev;
  int nev, cev;
  row_rec *row;
  int nrow, crow;
} rec;

static inline void on_event(void *ctx, double t, int kind, int nb, int na, double rp, double rv) {
  rec *r = ctx;
  if (r->nev == r->cev) {
    r->cev = r->cev ? 2 * r->cev : 64;
    r->ev = realloc(r->ev, (size_t)r->cev * sizeof *r->ev);
    ck_assert_ptr_nonnull(r->ev);
  }
  r->ev[r->nev++] = (ev_rec){t, kind, nb, na, rp, rv};
}

static inline void on_row(void *ctx, const bd_obs *ob, const double *y) {
  rec *r = ctx;
  if (r->nrow == r->crow) {
    r->crow = r->crow ? 2 * r->crow : 1024;
    r->row = realloc(r->row, (size_t)r->crow * sizeof *r->row);
    ck_assert_ptr_nonnull(r->row);
  }
  row_rec *w = &r->row[r->nrow++];
  w->t = ob->t;
  w->length = ob->length;
  w->d = ob->d;
  for (int c = 0; c < 3; c++) w->tip[c] = ob->tip[c];
  w->total = ob->total;
  w->jacobi = ob->jacobi;
  w->kinetic = ob->kinetic;
  w->spring = ob->spring;
  w->gravity = ob->gravity;
  w->jacobi_ok = ob->jacobi_ok;
  w->n = ob->n;
  w->N = ob->N;
  double a = 0;
  for (int i = 0; i < 2 * ob->N; i++) a = fmax(a, fabs(y[i]));
  w->ymax = a;
}

static inline void rec_free(rec *r) {
  free(r->ev);
  free(r->row);
  memset(r, 0, sizeof *r);
}

/* Run m to its end; the run must complete.  Returns the wall time. */
static inline double run_model(const bd_model *m, rec *r, bd_run_result *res) {
  bd_run_opts o;
  memset(&o, 0, sizeof o);
  o.outdir = NULL;
  o.on_row = on_row;
  o.on_event = on_event;
  o.ctx = r;
  int rc = bd_run(m, &o, res);
  ck_assert_msg(rc == 0 && res->status == 0, "run failed (%d): %s", rc, res->reason);
  return res->wall;
}

/* ---------------------------------------------------------------- models --- */

static inline void wisp_spec(bd_spec *s, bd_kind kind) {
  bd_spec_init(s);
  s->kind = kind;
  s->beam.L = WISP_L;
  s->beam.rho = WISP_RHO;
  s->beam.EI = WISP_EI;
  s->beam.mass_distributed = 0; /* the paper's model: particles (the closed forms below use them) */
  s->beam.root_paper = 1;
  s->rot.kind = BD_ROT_CONSTANT;
  s->rot.omega[0] = s->rot.omega[1] = 0;
  s->rot.omega[2] = WISP_SPIN;
}

static inline void set_eq20_extrusion(bd_spec *s, double l0, double l1) {
  s->deploy.law = BD_DEPLOY_EQ20;
  s->deploy.retract = 0;
  s->deploy.start_length = l0;
  s->deploy.final_length = l1;
  s->deploy.v_max = VMAX;
  s->deploy.t_max = TMAX;
  s->deploy.has_clock_zero = 1;
  s->deploy.clock_zero_length = 0.0;
}

static inline void set_eq21_retraction(bd_spec *s, double l0, double l1) {
  s->deploy.law = BD_DEPLOY_EQ21;
  s->deploy.retract = 1;
  s->deploy.start_length = l0;
  s->deploy.final_length = l1;
  s->deploy.v_max = VMAX;
  s->deploy.t_max = TMAX;
}

static inline void set_constant(bd_spec *s, int retract, double l0, double l1, double v) {
  s->deploy.law = BD_DEPLOY_CONSTANT;
  s->deploy.retract = retract;
  s->deploy.start_length = l0;
  s->deploy.final_length = l1;
  s->deploy.speed = v;
}

/* Compile and free the spec. */
static inline bd_model *compile(bd_spec *s) {
  char err[512];
  bd_model *m = bd_model_compile(s, err, sizeof err);
  ck_assert_msg(m != NULL, "compile: %s", err);
  bd_spec_free(s);
  return m;
}
#endif
