/* The retraction remap (paper Eqs. 22-25, docs/theory.md 6): when link n goes in,
 * find the n-1 link state whose particles keep their transverse positions
 * (Eq. 22) and transverse velocities relative to B (Eq. 23); with the smooth
 * root, whose links keep their directions and rotation rates (the particles
 * all move by the old link n's transverse offset and velocity: the time
 * reverse of a birth, docs/theory.md 5.4, 6.1); with the retraction law of
 * a prescribed retraction, the directions (the offset) and the particles'
 * velocities (Eq. 23).
 *
 * Written per link j with the link vector v_j = p_j - p_{j+1} and the link's
 * rotation Omega_j relative to B, both matches are block bidiagonal:
 *   P (Omega_j x v_j)                           = rhs_j   (transverse rows)
 *   Omega_j - Omega_{j+1} - sum_{k in joint j} h_k x_k = 0 (kinematic rows)
 * with x the hinge increments (Newton on Eq. 22, the Jacobian of Eq. 24) or
 * the hinge speeds (Eq. 23, the same matrix).  P keeps the components
 * normal to the extrusion axis b1 (planar: b2; spatial: b2, b3).  The sparse
 * system goes through KLU; everything is O(n). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <klu.h>

#include "boomdyn.h"
#include "linalg.h"

struct bd_remap {
  int nmax;                /* links */
  int *Ap, *Ai;            /* CSC pattern */
  double *Ax, *x;          /* values, right side / solution */
  double *v, *h, *tv, *tw; /* [3 n] link vectors, [3 N] hinge axes, targets */
  double *q, *pos, *vel, *pos2, *vel2; /* scratch */
  klu_common common;
};

bd_remap *bd_remap_alloc(const bd_model *m) {
  bd_remap *r = calloc(1, sizeof *r);
  if (!r) return NULL;
  int n = m->nlinks > 0 ? m->nlinks : 1, N = m->nmax > 0 ? m->nmax : 1;
  /* per link (assemble): dpj hinge columns of nw entries, nw Omega columns
   * of at most 1 + nt + 1: planar (nt = nw = 1) 2 columns, 4 entries;
   * spatial (nt = 2, nw = 3) 5 columns, 6 + 12 = 18 entries */
  const int nt = m->dpj == 1 ? 1 : 2, nw = m->dpj == 1 ? 1 : 3, dpj = m->dpj > 0 ? m->dpj : 1;
  size_t D = (size_t)(dpj + nw) * n, nnz = (size_t)(dpj * nw + nw * (2 + nt)) * n;
  r->nmax = n;
  r->Ap = malloc((D + 1) * sizeof(int));
  r->Ai = malloc(nnz * sizeof(int));
  r->Ax = malloc(nnz * sizeof(double));
  r->x = malloc(D * sizeof(double));
  r->v = malloc(3 * (size_t)n * sizeof(double));
  r->h = malloc(3 * (size_t)N * sizeof(double));
  r->tv = malloc(3 * (size_t)n * sizeof(double));
  r->tw = malloc(3 * (size_t)n * sizeof(double));
  r->q = malloc(2 * (size_t)N * sizeof(double));
  r->pos = malloc(3 * (size_t)N * sizeof(double));
  r->vel = malloc(3 * (size_t)N * sizeof(double));
  r->pos2 = malloc(3 * (size_t)N * sizeof(double));
  r->vel2 = malloc(3 * (size_t)N * sizeof(double));
  if (!r->Ap || !r->Ai || !r->Ax || !r->x || !r->v || !r->h || !r->tv || !r->tw || !r->q ||
      !r->pos || !r->vel || !r->pos2 || !r->vel2) {
    bd_remap_free(r);
    return NULL;
  }
  klu_defaults(&r->common);
  r->common.tol = 1.0; /* true partial pivoting: the default threshold (0.001) loses digits in the velocity solve */
  return r;
}

void bd_remap_free(bd_remap *r) {
  if (!r) return;
  free(r->Ap); free(r->Ai); free(r->Ax); free(r->x); free(r->v); free(r->h);
  free(r->tv); free(r->tw); free(r->q); free(r->pos); free(r->vel); free(r->pos2);
  free(r->vel2);
  free(r);
}

/* Geometry of the chain of nl links with angles q: hinge axes h (B basis) and
 * link vectors v_j = L C_B,link b1 (B basis; -C r2 in the lumped model), root to tip. */
static void link_geometry(const bd_model *m, int nl, const double *q, double *h, double *v) {
  double C[9], R[9], T[9];
  m3_identity(C);
  int dpj = m->dpj;
  for (int j = nl - 1; j >= 0; j--) {     /* link j+1, bodies b .. b+dpj-1 */
    int b = j * dpj;
    for (int k = b + dpj - 1; k >= b; k--) { /* inboard hinge first */
      m3_mulv(&h[3 * k], C, &m->axis[3 * k]);
      m3_rot(R, &m->axis[3 * k], q[k]);
      m3_mul(T, C, R);
      memcpy(C, T, sizeof T);
    }
    for (int c = 0; c < 3; c++) v[3 * j + c] = m->L * C[3 * c];
  }
}

/* Assemble the block-bidiagonal matrix for nl links (see the file comment). */
static int assemble(const bd_model *m, bd_remap *r, int nl) {
  const int planar = m->dpj == 1, nt = planar ? 1 : 2, nw = planar ? 1 : 3, b = m->dpj + nw;
  static const int trow[2] = {1, 2};           /* transverse components kept */
  const int wc_planar[1] = {2}, wc_spatial[3] = {0, 1, 2};
  const int *wc = planar ? wc_planar : wc_spatial; /* components of Omega */
  int col = 0, nz = 0;
  for (int j = 0; j < nl; j++) {
    const double *v = &r->v[3 * j];
    /* hinge-increment columns: kinematic rows of this block, -h_k[c] */
    for (int a = 0; a < m->dpj; a++, col++) {
      r->Ap[col] = nz;
      const double *h = &r->h[3 * (j * m->dpj + a)];
      for (int c = 0; c < nw; c++) { r->Ai[nz] = j * b + nt + c; r->Ax[nz++] = -h[wc[c]]; }
    }
    /* Omega columns */
    for (int c = 0; c < nw; c++, col++) {
      r->Ap[col] = nz;
      if (j > 0) { r->Ai[nz] = (j - 1) * b + nt + c; r->Ax[nz++] = -1.0; } /* outboard block's kinematics */
      double e[3] = {0, 0, 0}, ev[3];
      e[wc[c]] = 1.0;
      v3_cross(ev, e, v); /* d(Omega x v)/d Omega_c */
      for (int t = 0; t < nt; t++) { r->Ai[nz] = j * b + t; r->Ax[nz++] = ev[trow[t]]; }
      r->Ai[nz] = j * b + nt + c;
      r->Ax[nz++] = 1.0;
    }
  }
  r->Ap[col] = nz;
  return col;
}

/* Transverse parts of the right side: rhs rows of every block. */
static void set_rhs(const bd_model *m, bd_remap *r, int nl, const double *tr, double sign) {
  const int planar = m->dpj == 1, nt = planar ? 1 : 2, nw = planar ? 1 : 3, b = m->dpj + nw;
  for (int j = 0; j < nl; j++) {
    for (int t = 0; t < nt; t++) r->x[j * b + t] = sign * tr[3 * j + 1 + t];
    for (int c = 0; c < nw; c++) r->x[j * b + nt + c] = 0.0;
  }
}

/* the largest transverse |a - (b - sh)| over the particles of nl links */
static double max_transverse(const bd_model *m, const double *a, const double *b, const double *sh, int nl) {
  double e = 0;
  for (int j = 0; j < nl; j++) {
    int k = j * m->dpj;
    for (int c = 1; c < 3; c++) e = fmax(e, fabs(a[3 * k + c] - (b[3 * k + c] - sh[c])));
  }
  return e;
}

int bd_remap_retract(const bd_model *m, bd_remap *r, const bd_instant *old_in, const bd_instant *new_in,
                     const double *y_old, double *y_new, double *res_pos, double *res_vel, char *msg,
                     size_t msglen) {
  const int n = old_in->n, nl = n - 1, dpj = m->dpj, N = old_in->N, Nn = new_in->N;
  const double L = m->L;
  const double *q = y_old, *u = y_old + N;
  klu_symbolic *sym = NULL;
  klu_numeric *num = NULL;
  int rc = -1;
  *res_pos = *res_vel = NAN;
  if (nl < 1 || Nn != nl * dpj) { snprintf(msg, msglen, "cannot retract the last link"); return -1; }

  /* old particles, velocities relative to B, link rotation rates (Eq. 22-23 right sides) */
  /* the points matched are the link ends (the lumped model's particles) */
  bd_beam_ends(m, old_in, q, u, r->pos, r->vel);
  for (int j = 0; j < n; j++) {
    int k = j * dpj;
    double p1[3], w1[3];
    if (j + 1 < n) {
      for (int c = 0; c < 3; c++) { p1[c] = r->pos[3 * (k + dpj) + c]; w1[c] = r->vel[3 * (k + dpj) + c]; }
    } else { /* the old root link: its inner end is A_old on the axis */
      for (int c = 0; c < 3; c++) { p1[c] = old_in->d * m->anchor_dir[c]; w1[c] = old_in->dd * m->anchor_dir[c]; }
    }
    for (int c = 0; c < 3; c++) {
      r->tv[3 * j + c] = r->pos[3 * k + c] - p1[c];
      r->tw[3 * j + c] = r->vel[3 * k + c] - w1[c];
    }
  }
  /* The paper's remap keeps the remaining particles' transverse positions
   * and velocities: link n-1 of the new chain spans from A_new (on the axis)
   * to particle n-1, and takes the old link n's transverse offset.  With the
   * smooth root (docs/theory.md 5.4, 6.1) the remaining links keep their
   * directions and rotation rates instead: the chain moves as a whole by the
   * old link n's transverse offset and velocity (shift), the time reverse of
   * a birth.  The retraction law's dying joint has the exit's rate: there the
   * particles keep their velocities and the new root link takes link n's
   * (docs/theory.md 6.1). */
  double shp[3] = {0, 0, 0}, shv[3] = {0, 0, 0};
  for (int c = 1; c < 3; c++) {
    if (m->retract_law) {
      shp[c] = r->tv[3 * nl + c];
      r->tw[3 * (nl - 1) + c] += r->tw[3 * nl + c];
    } else if (m->smooth) {
      shp[c] = r->tv[3 * nl + c];
      shv[c] = r->tw[3 * nl + c];
    } else {
      r->tv[3 * (nl - 1) + c] += r->tv[3 * nl + c];
      r->tw[3 * (nl - 1) + c] += r->tw[3 * nl + c];
    }
  }
  for (int j = 0; j < nl; j++) {
    double t2 = 0;
    for (int c = 1; c < 3; c++) t2 += r->tv[3 * j + c] * r->tv[3 * j + c];
    if (sqrt(t2) >= L * (1 - 1e-12)) {
      snprintf(msg, msglen,
               "remap cannot match: link %d would have to span a transverse offset of %.6g m > L = %.6g m", j + 1,
               sqrt(t2), L);
      return -1;
    }
  }

  /* Newton on Eq. (22) from the old relative angles; the new root joint takes
   * the old root link's absolute direction. */
  double *qn = r->q;
  memcpy(qn, q, (size_t)Nn * sizeof(double));
  if (dpj == 1) { /* the new root link's closed form, pointing out of the base */
    double th_old = q[nl - 1] + q[nl];
    qn[nl - 1] = asin(r->tv[3 * (nl - 1) + 1] / L);
    if (nl >= 2) qn[nl - 2] += th_old - qn[nl - 1]; /* the outboard links keep their directions */
  } else { /* a direction with the target's transverse part, pointing outward */
    double ty = r->tv[3 * (nl - 1) + 1] / L, tz = r->tv[3 * (nl - 1) + 2] / L;
    double ex = sqrt(fmax(1.0 - ty * ty - tz * tz, 0.0));
    qn[Nn - 1] = atan2(ty, ex); /* intermediate, about b3 */
    qn[Nn - 2] = -asin(tz);     /* link, about b2 (turns b1 toward -b3) */
  }
  const int D = (dpj + (dpj == 1 ? 1 : 3)) * nl, bsz = D / nl;
  double fmax_ = 0;
  int it;
  for (it = 0; it < 60; it++) {
    link_geometry(m, nl, qn, r->h, r->v);
    fmax_ = 0;
    for (int j = 0; j < nl; j++)
      for (int c = 1; c <= (dpj == 1 ? 1 : 2); c++) fmax_ = fmax(fmax_, fabs(r->v[3 * j + c] - r->tv[3 * j + c]));
    if (fmax_ <= 1e-14 * L && it > 0) break;
    assemble(m, r, nl);
    /* right side: -(P v_j - t_j) */
    double *res = r->pos2; /* scratch [3 nl] */
    for (int j = 0; j < nl; j++)
      for (int c = 0; c < 3; c++) res[3 * j + c] = r->v[3 * j + c] - r->tv[3 * j + c];
    set_rhs(m, r, nl, res, -1.0);
    if (!sym) {
      sym = klu_analyze(D, r->Ap, r->Ai, &r->common);
      if (!sym) { snprintf(msg, msglen, "remap: KLU analysis failed (status %d)", r->common.status); goto done; }
    }
    if (num) klu_refactor(r->Ap, r->Ai, r->Ax, sym, num, &r->common);
    else num = klu_factor(r->Ap, r->Ai, r->Ax, sym, &r->common);
    if (!num || r->common.status != KLU_OK) {
      snprintf(msg, msglen, "remap: singular Jacobian (a link normal to the axis?)");
      goto done;
    }
    klu_solve(sym, num, D, 1, r->x, &r->common);
    double step = 0;
    for (int j = 0; j < nl; j++)
      for (int a = 0; a < dpj; a++) {
        double dx = r->x[j * bsz + a];
        qn[j * dpj + a] += dx;
        step = fmax(step, fabs(dx));
      }
    if (!(step < 10)) { snprintf(msg, msglen, "remap: Newton diverged"); goto done; }
  }
  if (!(fmax_ <= 1e-14 * L)) {
    snprintf(msg, msglen, "remap: Newton on Eq. (22) did not converge (residual %.3g m after %d iterations)", fmax_, it);
    goto done;
  }
  /* Eq. (23): the same matrix at the solution, velocity targets on the right */
  link_geometry(m, nl, qn, r->h, r->v);
  assemble(m, r, nl);
  set_rhs(m, r, nl, r->tw, 1.0);
  if (num) { klu_free_numeric(&num, &r->common); num = NULL; }
  num = klu_factor(r->Ap, r->Ai, r->Ax, sym, &r->common);
  if (!num || r->common.status != KLU_OK) { snprintf(msg, msglen, "remap: singular velocity system"); goto done; }
  klu_solve(sym, num, D, 1, r->x, &r->common);
  for (int k = 0; k < Nn; k++) y_new[k] = qn[k];
  for (int j = 0; j < nl; j++)
    for (int a = 0; a < dpj; a++) y_new[Nn + j * dpj + a] = r->x[j * bsz + a];

  /* independent check with the model's own kinematics: transverse positions
   * and velocities of the remaining particles before and after */
  bd_beam_ends(m, new_in, y_new, y_new + Nn, r->pos2, r->vel2);
  *res_pos = max_transverse(m, r->pos2, r->pos, shp, nl);
  *res_vel = max_transverse(m, r->vel2, r->vel, shv, nl);
  rc = 0;
done:
  if (num) klu_free_numeric(&num, &r->common);
  if (sym) klu_free_symbolic(&sym, &r->common);
  return rc;
}

void bd_extrude_state(int N_old, const double *y_old, int N_new, double *y_new) {
  /* the new root link enters along the axis at rest: q = u = 0 (paper,
   * "Deployment Step"); the old hinges keep their relative angles. */
  for (int k = 0; k < N_new; k++) {
    y_new[k] = k < N_old ? y_old[k] : 0.0;
    y_new[N_new + k] = k < N_old ? y_old[N_old + k] : 0.0;
  }
}
