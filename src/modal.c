/* The time-varying modal model of the paper's Ref. 10 (Creamer 1990), as the
 * paper describes it (section "Deployment of a Beam from an Oscillating Base",
 * Eqs. 17a, 17b): a planar beam clamped at O, extruded along b1 with length
 * l(t), its material moving out at l'; transverse deflection v(x,t) and, with
 * shear (Timoshenko), section rotation alpha(x,t) expanded in monomials of
 * xi = x/l(t); linear in the deformation ("premature linearization": the axial
 * motion is prescribed, no foreshortening, no geometric stiffening).  Kane's
 * (Galerkin) equations of the material inside [0, l]:
 *   M z'' + (G + C) z' + (K + H) z = f_applied - f_base
 * with every shape-function integral by Gauss-Legendre quadrature, exact for
 * the monomials.  The derivation and every assumption: docs/theory.md 11.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <lapacke.h>

#include "boomdyn.h"

#define NGMAX (BD_MAXMODES + 4)

/* one generalized coordinate: its share of v = cv xi^ev l^0 and of
 * alpha = ca xi^ea l^-pa (cv = 0 or ca = 0: not in that field) */
typedef struct {
  double cv, ca;
  int ev, ea, pa;
} coord;

struct bd_modal {
  const bd_model *m;
  int n, nz, shear;
  double mu, muI;         /* rho, rho I/A (rotary inertia of the section per length) */
  double Mt, Jt, ft;      /* tip mass, its rotary inertia about b3, tip force along b2 */
  double EI, kGA, eta;    /* bending, shear rigidity; Kelvin-Voigt bending damping */
  int ng;
  double xg[NGMAX], wg[NGMAX];
  coord c[2 * BD_MAXMODES];
  /* workspace: matrices nz x nz (column-major), vectors nz */
  double *M, *B, *rhs;
  /* at one point, per coordinate: P, Q, G, H for v and alpha, strains */
  double *Pv, *Qv, *Gv, *Hv, *Pa, *Qa, *Ga, *Ha, *Vx, *A, *Ax;
};

int bd_modal_nz(const bd_modal *md) { return md->nz; }

/* Gauss-Legendre nodes and weights on [0, 1] (Newton on P_n) */
static void gauss01(int n, double *x, double *w) {
  for (int i = 0; i < n; i++) {
    double z = cos(M_PI * (i + 0.75) / (n + 0.5)), pp = 1;
    for (int it = 0; it < 100; it++) {
      double p1 = 1, p2 = 0;
      for (int j = 1; j <= n; j++) {
        double p3 = p2;
        p2 = p1;
        p1 = ((2.0 * j - 1) * z * p2 - (j - 1.0) * p3) / j;
      }
      pp = n * (z * p1 - p2) / (z * z - 1);
      double dz = p1 / pp;
      z -= dz;
      if (fabs(dz) < 1e-16) break;
    }
    x[i] = 0.5 * (1 - z);
    w[i] = 1.0 / ((1 - z * z) * pp * pp);
  }
}

void bd_modal_free(bd_modal *md) {
  if (!md) return;
  free(md->M);
  free(md);
}

bd_modal *bd_modal_alloc(const bd_model *m, char *err, size_t errlen) {
  if (m->kind != BD_BEAM_PLANAR) {
    snprintf(err, errlen, "--method modal: needs a planar beam (beam.model: planar)");
    return NULL;
  }
  if (!(m->rot.kind == BD_ROT_NONE ||
        (m->rot_fixed_axis && m->rot_axis[0] == 0 && m->rot_axis[1] == 0))) {
    snprintf(err, errlen, "--method modal: the base must rotate about b3 (the beam's plane is b1-b2)");
    return NULL;
  }
  for (int k = 0; k < m->nmax; k++)
    if (m->q0[k] != 0 || m->u0[k] != 0) {
      snprintf(err, errlen, "--method modal: starts undeformed at rest: no initial state");
      return NULL;
    }
  if (m->shear_flex > 0 && !(m->A_section > 0 && m->I_section > 0)) {
    snprintf(err, errlen, "--method modal: a Timoshenko beam (beam.shear) needs beam.section for its rotary inertia rho I/A");
    return NULL;
  }
  bd_modal *md = calloc(1, sizeof *md);
  if (!md) { snprintf(err, errlen, "out of memory"); return NULL; }
  md->m = m;
  md->n = m->modes;
  md->shear = m->shear_flex > 0;
  md->nz = md->shear ? 2 * md->n : md->n;
  md->mu = m->rho;
  md->muI = m->A_section > 0 ? m->rho * m->I_section / m->A_section : 0.0;
  md->Mt = m->tip_mass; /* the tip body (beam.tip) */
  if (md->Mt < 0) md->Mt = 0;
  md->Jt = m->tip_inertia[2];
  md->ft = m->force[1];
  md->EI = m->EI;
  md->kGA = md->shear ? 1.0 / m->shear_flex : 0.0;
  /* hinge damping c every L ~ a bending moment c L kappa' (Kelvin-Voigt);
   * Rayleigh beta k_j = beta EI / L ~ beta EI */
  md->eta = m->damp[0] * m->L + m->beta * m->EI;
  for (int i = 0; i < md->n; i++) {
    coord *q = &md->c[i], *s = &md->c[md->n + i];
    memset(q, 0, sizeof *q);
    if (md->shear) { /* Eqs. 17a, 17b: v ~ xi^i q_i, alpha ~ xi^i s_i */
      q->cv = 1; q->ev = i + 1;
      memset(s, 0, sizeof *s);
      s->ca = 1; s->ea = i + 1;
    } else { /* Euler-Bernoulli: v ~ xi^(i+1) q_i (clamped: v = v_x = 0), alpha = v_x */
      q->cv = 1; q->ev = i + 2;
      q->ca = i + 2; q->ea = i + 1; q->pa = 1;
    }
  }
  md->ng = md->n + 4; /* exact for polynomial degree 2 ng - 1 >= 2 n + 7 */
  gauss01(md->ng, md->xg, md->wg);
  size_t nz = (size_t)md->nz, G = nz;
  md->M = calloc(2 * nz * nz + nz + 11 * G, sizeof(double));
  if (!md->M) { free(md); snprintf(err, errlen, "out of memory"); return NULL; }
  md->B = md->M + nz * nz;
  md->rhs = md->B + nz * nz;
  double *p = md->rhs + nz;
  double **arr[] = {&md->Pv, &md->Qv, &md->Gv, &md->Hv, &md->Pa, &md->Qa, &md->Ga, &md->Ha, &md->Vx, &md->A, &md->Ax};
  for (int k = 0; k < 11; k++) { *arr[k] = p; p += G; }
  return md;
}

void bd_modal_instant_at(const bd_model *m, double t, int side, bd_modal_instant *mi) {
  memset(mi, 0, sizeof *mi);
  mi->t = t;
  if (m->deploying) bd_deploy_state(m, t, side, &mi->l, &mi->ld, &mi->ldd);
  else mi->l = m->nlinks * m->L + m->anchor_d;
  bd_instant in; /* base motion, translation of O, gravity in B (n, d unused here) */
  bd_instant_fill(m, t, 1, 0.0, 0.0, 0.0, &in);
  mi->w = in.w[2];
  mi->alpha = in.alpha[2];
  for (int i = 0; i < 2; i++) { mi->vO[i] = in.vO[i]; mi->aO[i] = in.aO[i]; mi->g[i] = in.g[i]; }
}

/* c xi^e and its first two xi-derivatives */
static void mono(double c, int e, double x, double *f, double *f1, double *f2) {
  if (c == 0) { *f = *f1 = *f2 = 0; return; }
  double pe = pow(x, e), pe1 = e >= 1 ? pow(x, e - 1) : 0, pe2 = e >= 2 ? pow(x, e - 2) : 0;
  *f = c * pe;
  *f1 = c * e * pe1;
  *f2 = c * e * (e - 1) * pe2;
}

/* Kinematics of one field f = l^-p psi(xi(t)) z at a material point, with
 * xi' = c (1 - xi), xi'' = (1 - xi)(c' - c^2), c = l'/l (docs/theory.md 11):
 *   Df  = P z' + Q z
 *   D2f = P z'' + G z' + H z                                                   */
static void field(double cf, int e, int p, double x, double l, double c, double cd, double *P, double *Q,
                  double *Gq, double *Hq, double *fx) {
  double f, f1, f2;
  mono(cf, e, x, &f, &f1, &f2);
  double lp = pow(l, -p), xd = c * (1 - x), xdd = (1 - x) * (cd - c * c);
  *P = lp * f;
  *Q = lp * (f1 * xd - p * c * f);
  *Gq = lp * (2 * f1 * xd - 2 * p * c * f);
  *Hq = lp * (f2 * xd * xd + f1 * xdd - 2 * p * c * f1 * xd + (p * p * c * c - p * cd) * f);
  *fx = lp * f1 / l; /* d/dx at fixed t */
}

/* Fill the tables of every coordinate at xi = x. */
static void tables(bd_modal *md, const bd_modal_instant *mi, double x, double *P, double *Q, double *Gq,
                   double *Hq, double *Pa, double *Qa, double *Ga, double *Ha, double *Vx, double *A, double *Ax) {
  double l = mi->l, c = mi->ld / l, cd = mi->ldd / l - c * c;
  for (int j = 0; j < md->nz; j++) {
    const coord *k = &md->c[j];
    int i = j;
    field(k->cv, k->ev, 0, x, l, c, cd, &P[i], &Q[i], &Gq[i], &Hq[i], &Vx[i]);
    field(k->ca, k->ea, k->pa, x, l, c, cd, &Pa[i], &Qa[i], &Ga[i], &Ha[i], &Ax[i]);
    A[i] = Pa[i];
  }
}

/* Assemble M (in md->M), the velocity matrix (md->B: G + C), the
 * displacement matrix K + H into K (may be md->M-sized scratch) and the
 * state-independent force fz = f_applied - f_base. */
static void assemble(bd_modal *md, const bd_modal_instant *mi, double *K, double *fz) {
  const int nz = md->nz, ng = md->ng;
  const double l = mi->l, w = mi->w, al = mi->alpha;
  double *M = md->M, *B = md->B;
  memset(M, 0, sizeof(double) * nz * nz);
  memset(B, 0, sizeof(double) * nz * nz);
  memset(K, 0, sizeof(double) * nz * nz);
  memset(fz, 0, sizeof(double) * nz);
  for (int g = 0; g <= ng; g++) {
    double x = g < ng ? md->xg[g] : 1.0;
    tables(md, mi, x, md->Pv, md->Qv, md->Gv, md->Hv, md->Pa, md->Qa, md->Ga, md->Ha, md->Vx,
           md->A, md->Ax);
    const double *Pv = md->Pv, *Gv = md->Gv, *Hv = md->Hv, *Pa = md->Pa, *Ga = md->Ga, *Ha = md->Ha;
    const double *Vx = md->Vx, *A = md->A, *Ax = md->Ax;
    /* line density (times the quadrature weight and dx = l dxi) or the tip */
    double mu = g < ng ? md->wg[g] * l * md->mu : md->Mt;
    double muI = g < ng ? md->wg[g] * l * md->muI : md->Jt;
    double wl = g < ng ? md->wg[g] * l : 0.0;
    /* transverse base acceleration of the material point (Eq. 19c planar):
     * a_O2 + alpha_B x + 2 w l' (the -w^2 v part is in K below) */
    double ab = mi->aO[1] + al * l * x + 2 * w * mi->ld;
    for (int i = 0; i < nz; i++) {
      fz[i] += mu * Pv[i] * (mi->g[1] - ab) - muI * Pa[i] * al;
      if (g == ng) fz[i] += md->ft * Pv[i];
      for (int j = 0; j < nz; j++) {
        size_t ij = (size_t)j * nz + i;
        M[ij] += mu * Pv[i] * Pv[j] + muI * Pa[i] * Pa[j];
        B[ij] += mu * Pv[i] * Gv[j] + muI * Pa[i] * Ga[j];
        K[ij] += mu * Pv[i] * (Hv[j] - w * w * Pv[j]) + muI * Pa[i] * Ha[j];
        if (wl > 0) {
          double gi = Vx[i] - A[i], gj = Vx[j] - A[j];
          K[ij] += wl * (md->EI * Ax[i] * Ax[j] + md->kGA * gi * gj);
          B[ij] += wl * md->eta * Ax[i] * Ax[j];
        }
      }
    }
  }
}

int bd_modal_accel(bd_modal *md, const bd_modal_instant *mi, const double *z, const double *zd, double *zdd) {
  const int nz = md->nz;
  double K[4 * BD_MAXMODES * BD_MAXMODES], fz[2 * BD_MAXMODES];
  assemble(md, mi, K, fz);
  for (int i = 0; i < nz; i++) {
    double r = fz[i];
    for (int j = 0; j < nz; j++) r -= md->B[(size_t)j * nz + i] * zd[j] + K[(size_t)j * nz + i] * z[j];
    zdd[i] = r;
  }
  /* M SPD: Cholesky solve (LAPACK dposv, column-major: no allocation) */
  lapack_int info = LAPACKE_dposv_work(LAPACK_COL_MAJOR, 'L', nz, 1, md->M, nz, zdd, nz);
  return info == 0 ? 0 : -1;
}

int bd_modal_observe(bd_modal *md, const bd_modal_instant *mi, const double *y, bd_obs *ob) {
  const bd_model *m = md->m;
  const int nz = md->nz, ng = md->ng;
  const double *z = y, *zd = y + nz, l = mi->l, w = mi->w;
  double zdd[2 * BD_MAXMODES];
  memset(ob, 0, sizeof *ob);
  if (bd_modal_accel(md, mi, z, zd, zdd)) return -1;
  ob->t = mi->t;
  ob->n = -1; /* no links: left empty in history.csv */
  ob->N = nz;
  ob->d = NAN;
  ob->length = l;
  double T = 0, H = 0, Vg = 0, Fax = 0, F2 = 0, MO = 0;
  for (int g = 0; g <= ng; g++) {
    double x = g < ng ? md->xg[g] : 1.0;
    tables(md, mi, x, md->Pv, md->Qv, md->Gv, md->Hv, md->Pa, md->Qa, md->Ga, md->Ha, md->Vx, md->A, md->Ax);
    double v = 0, Dv = 0, Da = 0, D2v = 0, D2a = 0;
    for (int j = 0; j < nz; j++) {
      v += md->Pv[j] * z[j];
      Dv += md->Pv[j] * zd[j] + md->Qv[j] * z[j];
      Da += md->Pa[j] * zd[j] + md->Qa[j] * z[j];
      D2v += md->Pv[j] * zdd[j] + md->Gv[j] * zd[j] + md->Hv[j] * z[j];
      D2a += md->Pa[j] * zdd[j] + md->Ga[j] * zd[j] + md->Ha[j] * z[j];
    }
    double mu = g < ng ? md->wg[g] * l * md->mu : md->Mt;
    double muI = g < ng ? md->wg[g] * l * md->muI : md->Jt;
    double X = l * x;
    /* velocity in N, B basis: v_O + (l', Dv) + w b3 x (X, v) */
    double V1 = mi->vO[0] + mi->ld - w * v, V2 = mi->vO[1] + Dv + w * X;
    T += 0.5 * mu * (V1 * V1 + V2 * V2) + 0.5 * muI * (w + Da) * (w + Da);
    H += mu * (X * V2 - v * V1) + muI * (w + Da);
    Vg -= mu * (mi->g[0] * X + mi->g[1] * v);
    /* axial: a_1 = a_O1 + l'' - alpha_B v - w^2 X - 2 w Dv; force on the beam along b1 */
    double a1 = mi->aO[0] + mi->ldd - mi->alpha * v - w * w * X - 2 * w * Dv;
    double a2 = mi->aO[1] + D2v + mi->alpha * X - w * w * v + 2 * w * mi->ld;
    Fax += mu * (a1 - mi->g[0]);
    /* B's force on the beam minus the tip force = sum m (a - g); its moment about O */
    F2 += mu * (a2 - mi->g[1]);
    MO += mu * (X * (a2 - mi->g[1]) - v * (a1 - mi->g[0])) + muI * (mi->alpha + D2a);
    if (g == ng) {
      ob->tip[0] = X;
      ob->tip[1] = v;
      ob->tip[2] = 0;
    }
  }
  /* strain energy 1/2 z^T K_elastic z, root bending moment EI alpha_x(0) */
  double U = 0, Mroot = 0;
  bd_modal_instant frozen = *mi;
  frozen.ld = frozen.ldd = 0;
  for (int g = 0; g < ng; g++) {
    tables(md, &frozen, md->xg[g], md->Pv, md->Qv, md->Gv, md->Hv, md->Pa, md->Qa, md->Ga, md->Ha, md->Vx, md->A,
           md->Ax);
    double ax = 0, ga = 0;
    for (int j = 0; j < nz; j++) { ax += md->Ax[j] * z[j]; ga += (md->Vx[j] - md->A[j]) * z[j]; }
    U += 0.5 * md->wg[g] * l * (md->EI * ax * ax + md->kGA * ga * ga);
  }
  tables(md, &frozen, 0.0, md->Pv, md->Qv, md->Gv, md->Hv, md->Pa, md->Qa, md->Ga, md->Ha, md->Vx, md->A, md->Ax);
  for (int j = 0; j < nz; j++) Mroot += md->EI * md->Ax[j] * z[j];
  for (int i = 0; i < m->run.nprobe && i < BD_MAXPROBE; i++) {
    double s = m->run.probe[i];
    ob->probe_out[i] = s <= l;
    if (!ob->probe_out[i]) continue;
    double x = (l - s) / l, v = 0;
    for (int j = 0; j < nz; j++) {
      const coord *k = &md->c[j];
      v += k->cv * pow(x, k->ev) * z[j];
    }
    ob->probe[i][0] = l - s;
    ob->probe[i][1] = v;
    ob->probe[i][2] = 0;
  }
  ob->kinetic = T;
  ob->spring = U;
  ob->gravity = Vg;
  ob->total = T + U + Vg;
  ob->jacobi_ok = mi->alpha == 0 && mi->aO[0] == 0 && mi->aO[1] == 0 && mi->vO[0] == 0 && mi->vO[1] == 0 &&
                  mi->ld == 0 && mi->ldd == 0 && (w == 0 || (mi->g[0] == 0 && mi->g[1] == 0));
  ob->jacobi = ob->total - w * H;
  ob->root_moment[2] = Mroot;
  ob->root_moment_bending = fabs(Mroot);
  ob->root_stress = m->I_section > 0 ? ob->root_moment_bending * m->c_section / m->I_section : NAN;
  F2 -= md->ft; /* the tip force (b2 in the linear theory) at (l, v(l)) */
  MO -= l * md->ft;
  ob->root_force[0] = Fax;
  ob->root_force[1] = F2;
  ob->root_force[2] = 0;
  ob->axial_force = Fax;
  /* what the beam applies to B: the opposite, about O */
  ob->base_force[0] = -Fax;
  ob->base_force[1] = -F2;
  ob->base_moment[2] = -MO;
  ob->tip_deflection = fabs(ob->tip[1]);
  ob->power_in = ob->dissipation = NAN;
  ob->conservative = md->eta == 0 && md->ft == 0;
  ob->energy_ok = ob->conservative && w == 0 && mi->alpha == 0 && mi->aO[0] == 0 && mi->aO[1] == 0 &&
                  mi->vO[0] == 0 && mi->vO[1] == 0 && mi->ld == 0 && mi->ldd == 0;
  return 0;
}
