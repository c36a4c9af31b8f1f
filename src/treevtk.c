/* ParaView frames of a tree (docs/user-guide.md, "Several booms"; the format:
 * vtk.c).  Every row due at run.vtk_interval (as a single beam's, vtk.c's
 * bd_vtk_period) writes DIR/vtk/beam_NNNNN.vtp, listed in DIR/beam.pvd, with
 * K + 1 pieces in one common frame: N for a free B (X = r_O + C_NB x, from
 * xb as bd_fb_attitude gives B's attitude), B's frame for a prescribed B.
 * Piece k (k = 1..K, the case's order) is boom k as a single beam's frame
 * draws it (its exit O_k, its anchor, its link ends to the tip) carried
 * through its frame (x = o_k + C_B,k x_k); the last piece is B as a box.
 * Point data: moment and velocity (relative to B, the common frame's
 * components) as a beam's, and boom, the piece's boom index (0 for B). */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "freebase.h"
#include "linalg.h"
#include "treerun.h"
#include "vtk.h"

/* Jacobi rotations: A = E diag(lam) E^T for a symmetric 3x3 A */
static void sym3_eig(const double *A, double *lam, double *E) {
  double a[9];
  memcpy(a, A, sizeof a);
  for (int i = 0; i < 9; i++) E[i] = i % 4 == 0;
  static const int pq[3][2] = {{0, 1}, {0, 2}, {1, 2}};
  for (int sweep = 0; sweep < 60; sweep++) {
    double off = a[1] * a[1] + a[2] * a[2] + a[5] * a[5];
    if (!(off > 1e-32 * (a[0] * a[0] + a[4] * a[4] + a[8] * a[8]))) break;
    for (int r = 0; r < 3; r++) {
      const int p = pq[r][0], q = pq[r][1];
      const double apq = a[3 * p + q];
      if (apq == 0) continue;
      const double th = (a[3 * q + q] - a[3 * p + p]) / (2 * apq);
      const double t = (th >= 0 ? 1.0 : -1.0) / (fabs(th) + sqrt(th * th + 1)), c = 1 / sqrt(t * t + 1), s = t * c;
      for (int k = 0; k < 3; k++) { /* a <- a P, then P^T a, E <- E P */
        double x = a[3 * k + p], y = a[3 * k + q];
        a[3 * k + p] = c * x - s * y, a[3 * k + q] = s * x + c * y;
      }
      for (int k = 0; k < 3; k++) {
        double x = a[3 * p + k], y = a[3 * q + k];
        a[3 * p + k] = c * x - s * y, a[3 * q + k] = s * x + c * y;
      }
      for (int k = 0; k < 3; k++) {
        double x = E[3 * k + p], y = E[3 * k + q];
        E[3 * k + p] = c * x - s * y, E[3 * k + q] = s * x + c * y;
      }
    }
  }
  for (int i = 0; i < 3; i++) lam[i] = a[4 * i];
}

/* B's box, its 8 corners in B from O (corner v: + or - half side along axis
 * i by bit i of v).  A free B: the uniform box of B's mass and central
 * inertia, m (s_j^2 + s_k^2) / 12 = I_i about its principal axes, so
 * s_i^2 = 6 (I_j + I_k - I_i) / m, centred at B's mass centre.  A prescribed
 * B (no mass): the box along B's axes around O and every exit, padded by 5%
 * of the longest boom at its longest. */
static void base_box(const bd_tree *T, double *X) {
  double c[3] = {0, 0, 0}, E[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1}, h[3];
  if (T->free) {
    double lam[3];
    sym3_eig(T->inertia, lam, E);
    const double tr = lam[0] + lam[1] + lam[2];
    for (int i = 0; i < 3; i++) h[i] = 0.5 * sqrt(fmax(0.0, 6.0 * (tr - 2 * lam[i]) / T->mass));
    v3_copy(c, T->com);
  } else {
    double lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0}, pad = 0;
    for (int k = 0; k < T->K; k++) {
      pad = fmax(pad, 0.05 * T->boom[k]->nmax * T->boom[k]->L / T->boom[k]->dpj);
      for (int i = 0; i < 3; i++) lo[i] = fmin(lo[i], T->o[k][i]), hi[i] = fmax(hi[i], T->o[k][i]);
    }
    for (int i = 0; i < 3; i++) c[i] = 0.5 * (lo[i] + hi[i]), h[i] = 0.5 * (hi[i] - lo[i]) + pad;
  }
  for (int v = 0; v < 8; v++)
    for (int r = 0; r < 3; r++) {
      X[3 * v + r] = c[r];
      for (int i = 0; i < 3; i++) X[3 * v + r] += ((v >> i) & 1 ? h[i] : -h[i]) * E[3 * r + i];
    }
}

int bd_trun_vtk_open(trun *R, char *err, size_t errlen) {
  size_t nmx = 1;
  for (int k = 0; k < R->K; k++) nmx = R->T->boom[k]->nmax > (int)nmx ? (size_t)R->T->boom[k]->nmax : nmx;
  if ((R->vfd = bd_vtk_dir(R->dfd, R->dir, R->vdir, sizeof R->vdir, err, errlen)) < 0) return -1;
  bd_vtk_clear(R->vfd, 0); /* a folder not claimed (the library without bd_outdir_claim): no earlier frames */
  if (!(R->vtkbuf = malloc(bd_vtk_scratch((int)nmx) * sizeof(double)))) {
    snprintf(err, errlen, "out of memory");
    return -1;
  }
  R->vtkoff = 6 * nmx;
  base_box(R->T, R->box);
  R->dtvtk = bd_vtk_period(R->m0, R->t0);
  R->tvtk = R->t0;
  return 0;
}

void bd_trun_vtk_free(trun *R) {
  if (R->vfd >= 0) close(R->vfd);
  R->vfd = -1;
  free(R->vtkbuf);
  R->vtkbuf = NULL;
}

/* x <- r + C x for np points (V: C v) */
static void to_frame(const double *r, const double *C, int np, double *P, double *V) {
  for (int i = 0; i < np; i++) {
    double x[3];
    m3_mulv(x, C, P + 3 * i);
    for (int c = 0; c < 3; c++) P[3 * i + c] = r[c] + x[c];
    if (V) m3_mulv(x, C, V + 3 * i), v3_copy(V + 3 * i, x);
  }
}

/* the frame of the row at t (y, the instants in), when one is due: 0, or -1 (R->werr, R->vtkerr set) */
static int frame(trun *R, double t, const double *y, const bd_instant *in) {
  static const int quad[24] = {0, 4, 6, 2, 1, 3, 7, 5, 0, 1, 5, 4, 2, 6, 7, 3, 0, 2, 3, 1, 4, 5, 7, 6};
  const bd_tree *T = R->T;
  double C[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1}, r[3] = {0, 0, 0}, zero[24] = {0}, box[24];
  if (R->nb) { /* N: B's attitude and O's position from xb */
    const double *xb = y + 2 * R->Nt;
    bd_fb_attitude(T->planar, T->C_NB0, xb, C);
    if (T->planar) v3_set(r, xb[1], xb[2], 0);
    else v3_copy(r, xb + 4);
  }
  FILE *f = bd_vtk_open(R->vfd, R->vdir, R->nvtk, R->vtkerr, sizeof R->vtkerr);
  if (!f) return -1;
  for (int k = 0, off = 0; k < R->K; off += 2 * R->N[k], k++) {
    const bd_model *m = T->boom[k];
    const int np = in[k].n + 2;
    double *P = R->vtkbuf + R->vtkoff, *V = P + 3 * (size_t)np, *M = V + 3 * (size_t)np;
    bd_vtk_link_ends(m, &in[k], y + off, R->vtkbuf, P, V, M);
    to_frame(T->o[k], T->C[k], np, P, V); /* boom k's frame into B's */
    to_frame(r, C, np, P, V);
    bd_vtk_piece(f, np, P, V, M, k + 1, 0, NULL);
  }
  memcpy(box, R->box, sizeof box);
  to_frame(r, C, 8, box, NULL);
  bd_vtk_piece(f, 8, box, zero, zero, 0, 6, quad);
  if (bd_vtk_close(f, R->vfd, R->vdir, R->nvtk, R->vtkerr, sizeof R->vtkerr)) return -1;
  bd_vtk_pvd_entry(R->pvd, t, R->nvtk);
  R->nvtk++;
  return 0;
}

void bd_trun_vtk_row(trun *R, double t, const double *y, const bd_instant *in) {
  if (!R->pvd || R->werr || !(t >= R->tvtk - 1e-9 * fmax(R->dtvtk, R->m0->run.output_interval))) return;
  if (frame(R, t, y, in)) {
    R->werr = errno ? errno : EIO;
    return;
  }
  R->kvtk++;
  R->tvtk = R->dtvtk > 0 ? R->t0 + R->kvtk * R->dtvtk : t;
}
