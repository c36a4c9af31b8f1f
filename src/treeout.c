/* A tree run's observations and files (treerun.h; docs/theory.md 13.9):
 * every boom's bd_observe at its full base motion, B's attitude, rates and
 * the system's momenta, the energy balance of the booms (8.4, summed), and
 * history.csv, events.csv, summary.json and beam.pvd (its frames:
 * treevtk.c), each written under a temporary name in the run folder and
 * renamed when complete. */
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "freebase.h"
#include "linalg.h"
#include "output.h"
#include "treerun.h"
#include "vtk.h"

int bd_trun_observe(trun *R, double t, const double *y, int side, bd_instant *in, bd_obs *ob) {
  bd_trun_instants(R, t, side, in);
  if (R->T->free) { /* B's accelerations into every boom's instant */
    double acc[6];
    if (bd_tree_accel(R->T, R->W, in, y, R->ud, acc)) return -1;
  }
  for (int k = 0, off = 0; k < R->K; off += 2 * R->N[k], k++)
    if (bd_observe(R->T->boom[k], R->W->ws[k], R->ob[k], &in[k], y + off, &ob[k])) return -1;
  return 0;
}

int bd_trun_energy(trun *R, double t, const double *y, int side, double *E) {
  bd_instant in[BD_TREE_MAX];
  bd_obs ob[BD_TREE_MAX];
  if (bd_trun_observe(R, t, y, side, in, ob)) return -1;
  *E = 0;
  for (int k = 0; k < R->K; k++) *E += ob[k].total;
  return 0;
}

void bd_trun_momenta(trun *R, double t, const double *y, int side, double p[3], double H[3], double rG[3]) {
  bd_instant in[BD_TREE_MAX];
  double g[3];
  bd_trun_instants(R, t, side, in);
  bd_tree_momentum(R->T, in, y, R->work, p, H, rG ? rG : g, NULL);
}

void bd_trun_sample(trun *R, const bd_obs *ob) {
  for (int k = 0; k < R->K; k++) {
    R->max_moment[k] = fmax(R->max_moment[k], fabs(ob[k].root_moment_bending));
    R->max_axial[k] = fmax(R->max_axial[k], fabs(ob[k].axial_force));
  }
}

void bd_trun_warn(bd_tree_run_result *res, const char *fmt, double a, double b) {
  if (res->nwarn >= (int)(sizeof res->warn / sizeof res->warn[0])) return;
  snprintf(res->warn[res->nwarn++], sizeof res->warn[0], fmt, a, b);
}

static void fnum(FILE *f, double v) { /* f NULL: no files */
  if (!f) return;
  if (isfinite(v)) fprintf(f, ",%.12g", v);
  else fputc(',', f);
}

/* the unit quaternion (scalar first, e0 >= 0) of the rotation matrix R */
static void quat_of(const double *R, double *e) {
  double tr = R[0] + R[4] + R[8];
  if (tr > 0) {
    double s = 2.0 * sqrt(1.0 + tr);
    e[0] = s / 4; e[1] = (R[7] - R[5]) / s; e[2] = (R[2] - R[6]) / s; e[3] = (R[3] - R[1]) / s;
  } else if (R[0] > R[4] && R[0] > R[8]) {
    double s = 2.0 * sqrt(1.0 + R[0] - R[4] - R[8]);
    e[0] = (R[7] - R[5]) / s; e[1] = s / 4; e[2] = (R[1] + R[3]) / s; e[3] = (R[2] + R[6]) / s;
  } else if (R[4] > R[8]) {
    double s = 2.0 * sqrt(1.0 + R[4] - R[0] - R[8]);
    e[0] = (R[2] - R[6]) / s; e[1] = (R[1] + R[3]) / s; e[2] = s / 4; e[3] = (R[5] + R[7]) / s;
  } else {
    double s = 2.0 * sqrt(1.0 + R[8] - R[0] - R[4]);
    e[0] = (R[3] - R[1]) / s; e[1] = (R[2] + R[6]) / s; e[2] = (R[5] + R[7]) / s; e[3] = s / 4;
  }
  if (e[0] < 0) for (int i = 0; i < 4; i++) e[i] = -e[i];
}

/* B's kinetic energy with its stowed material and every boom's OA, and |p|,
 * |H_O| of B alone (the drifts' scales), at the instants in (docs/theory.md 13.5) */
static double base_energy(const trun *R, const bd_instant *in, const double *w, const double *vO, double *pB,
                          double *hB) {
  double MR, s[3], J[9], t[3], Jw[3], p[3], h[3];
  bd_tree_base_mass(R->T, in, &MR, s, J);
  m3_mulv(Jw, J, w);
  v3_cross(t, w, s);
  double T = 0.5 * (MR * v3_dot(vO, vO) + 2.0 * v3_dot(vO, t) + v3_dot(w, Jw));
  for (int c = 0; c < 3; c++) p[c] = MR * vO[c] + t[c];
  v3_cross(h, s, vO);
  for (int c = 0; c < 3; c++) h[c] += Jw[c];
  *pB = v3_norm(p);
  *hB = v3_norm(h);
  for (int k = 0; k < R->K; k++) { /* OA: (rho/2) int_0^d |v_Ok + d' e + x w x e|^2 dx, boom k's frame */
    const bd_model *m = R->T->boom[k];
    if (!m->smooth) continue;
    const double *e = m->anchor_dir, d = in[k].d;
    double v0[3], we[3];
    v3_cross(we, in[k].w, e);
    for (int c = 0; c < 3; c++) v0[c] = in[k].vO[c] + in[k].dd * e[c];
    T += 0.5 * m->rho * (d * v3_dot(v0, v0) + d * d * v3_dot(v0, we) + d * d * d / 3.0 * v3_dot(we, we));
  }
  return T;
}

/* B's columns of a row and a free B's momenta (the drifts from the first row) */
static void base_columns(trun *R, double t, const double *y, bd_instant *in, FILE *f) {
  const bd_tree *T = R->T;
  double C[9], w[3], vO[3], att[4] = {0}, pos[3] = {NAN, NAN, NAN}, spin, nut = NAN, H[3], p[3], rG[3];
  double com[3] = {NAN, NAN, NAN}, Eb = NAN;
  if (R->nb) {
    const double *xb = y + 2 * R->Nt;
    bd_fb_attitude(T->planar, T->C_NB0, xb, C);
    bd_fb_velocity(T->planar, xb, w, vO);
    bd_fb_pose(T->planar, xb, att, pos);
    double pb, hb;
    Eb = base_energy(R, in, w, vO, &pb, &hb);
    bd_trun_momenta(R, t, y, +1, p, H, rG);
    v3_copy(com, rG);
    double hn = v3_norm(H), Hb[3];
    m3_tmulv(Hb, C, H);
    /* spin: w along H (spatial; b3 when H = 0), w . b3 planar; nutation: b3 from H */
    spin = (T->planar || !(hn > 0) ? w[2] : v3_dot(w, Hb) / hn) * 60.0 / (2.0 * M_PI);
    nut = T->planar ? 0.0 : hn > 0 ? acos(fmax(-1.0, fmin(1.0, Hb[2] / hn))) * 180.0 / M_PI : 0.0;
    if (!R->rows) {
      v3_copy(R->p0, p);
      v3_copy(R->H0, H);
      R->hscale = v3_norm(H);
      R->pscale = v3_norm(p);
      R->rpm0 = spin;
    }
    /* the scales: B's own momenta, and each of |H|, |p| carried over the system's extent r (the
     * largest |o_k| + l_k): a system with p = 0 (a symmetric pair) has |H| / r as its p's scale */
    double r = 0;
    for (int k = 0; k < R->K; k++) r = fmax(r, v3_norm(T->o[k]) + in[k].n * T->boom[k]->L + in[k].d);
    R->hscale = fmax(R->hscale, fmax(hb, v3_norm(p) * r));
    R->pscale = fmax(R->pscale, fmax(pb, r > 0 ? hn / r : 0.0));
    for (int c = 0; c < 3; c++) {
      R->dh = fmax(R->dh, fabs(H[c] - R->H0[c]));
      R->dpm = fmax(R->dpm, fabs(p[c] - R->p0[c]));
    }
    R->nut_max = fmax(R->nut_max, nut);
    R->rpm1 = spin;
  } else { /* a prescribed B: its motion at O (boom 1's), its attitude where closed form */
    bd_instant b;
    bd_instant_at_side(R->m0, t, R->n[0], +1, &b);
    v3_copy(w, b.w);
    v3_copy(vO, b.vO);
    if (bd_base_attitude(R->m0, t, C) == 0) {
      if (T->planar) att[0] = atan2(C[3], C[0]);
      else {
        double Rm[9], C0t[9];
        for (int i = 0; i < 3; i++)
          for (int j = 0; j < 3; j++) C0t[3 * i + j] = R->m0->C_NB0[3 * j + i];
        m3_mul(Rm, C0t, C);
        quat_of(Rm, att);
      }
    } else for (int i = 0; i < 4; i++) att[i] = NAN;
    if (R->m0->trans.kind == BD_TRANS_NONE) v3_set(pos, 0, 0, 0);
    spin = w[2] * 60.0 / (2.0 * M_PI);
    if (T->planar) nut = 0.0;
    if (!R->rows) R->rpm0 = spin;
    R->rpm1 = spin;
  }
  if (T->planar) {
    fnum(f, att[0]); fnum(f, w[2]);
    fnum(f, pos[0]); fnum(f, pos[1]); fnum(f, vO[0]); fnum(f, vO[1]);
  } else {
    for (int i = 0; i < 4; i++) fnum(f, att[i]);
    for (int i = 0; i < 3; i++) fnum(f, w[i]);
    for (int i = 0; i < 3; i++) fnum(f, pos[i]);
    for (int i = 0; i < 3; i++) fnum(f, vO[i]);
  }
  fnum(f, spin);
  fnum(f, nut);
  for (int i = 0; i < 3; i++) fnum(f, com[i]);
  if (R->nb) {
    for (int i = 0; i < 3; i++) fnum(f, H[i]);
    for (int i = 0; i < 3; i++) fnum(f, p[i]);
    fnum(f, Eb);
  }
}

int bd_trun_row(trun *R, double t, const double *y, double W, double D) {
  bd_instant in[BD_TREE_MAX];
  bd_obs ob[BD_TREE_MAX];
  if (bd_trun_observe(R, t, y, +1, in, ob)) return -1;
  bd_trun_sample(R, ob);
  double E = 0;
  for (int k = 0; k < R->K; k++) E += ob[k].total;
  if (!R->rows) R->E0 = E;
  /* the booms' balance (8.4): E - E0 = W_in - D + J */
  const double resid = E - R->E0 - W + D - R->J;
  R->bal_scale = fmax(R->bal_scale, fmax(fabs(E), fmax(fabs(W), fabs(D))));
  R->bal_max = fmax(R->bal_max, fabs(resid));
  FILE *f = R->hist; /* NULL without files: the row's quantities all the same (the drifts) */
  if (f) fprintf(f, "%.12g", t);
  base_columns(R, t, y, in, f);
  fnum(f, E);
  fnum(f, R->bal_scale > 0 ? resid / R->bal_scale : 0.0);
  fnum(f, W);
  for (int k = 0; k < R->K && f; k++) {
    const bd_model *m = R->T->boom[k];
    const double *C = R->T->C[k], *o = R->T->o[k], *e = m->anchor_dir, *tp = ob[k].tip;
    double tip[3], x[3], lag;
    m3_mulv(x, C, tp);
    for (int c = 0; c < 3; c++) tip[c] = o[c] + x[c];
    v3_cross(x, e, tp); /* the lag: e to the line exit -> tip, in the boom's frame (a rotation of B's) */
    lag = R->T->planar ? atan2(x[2], v3_dot(e, tp)) : atan2(v3_norm(x), v3_dot(e, tp));
    fprintf(f, ",%.12g,%d", ob[k].length, ob[k].n);
    for (int c = 0; c < 3; c++) fnum(f, tip[c]);
    fnum(f, lag * 180.0 / M_PI);
    fnum(f, ob[k].root_moment_bending);
    fnum(f, ob[k].axial_force);
  }
  if (f) {
    fputc('\n', f);
    if (ferror(f)) R->werr = errno ? errno : EIO;
  }
  bd_trun_vtk_row(R, t, y, in);
  if (R->o->on_row) R->o->on_row(R->o->ctx, t, ob, R->nb ? y + 2 * R->Nt : NULL);
  R->rows++;
  R->t_row = t;
  return 0;
}

/* ---- files ---- */

static const char *const tname[4] = {".history.csv.tmp", ".events.csv.tmp", ".summary.json.tmp", ".beam.pvd.tmp"};
static const char *const fname[4] = {"history.csv", "events.csv", "summary.json", "beam.pvd"};

static FILE *open_tmp(trun *R, int i, char *err, size_t errlen) {
  int fd = bd_create_at(R->dfd, tname[i]);
  FILE *f = fd < 0 ? NULL : fdopen(fd, "w");
  if (!f) {
    snprintf(err, errlen, "%s/%s: cannot write: %s", R->dir, tname[i], strerror(errno));
    if (fd >= 0) close(fd);
    return NULL;
  }
  R->used[i] = 1;
  return f;
}

int bd_trun_files_open(trun *R, char *err, size_t errlen) {
  const bd_tree_run_opts *o = R->o;
  snprintf(R->dir, sizeof R->dir, "%s", o->outdir);
  if (o->claim) R->dfd = o->claim->dfd;
  else {
    if (mkdir(o->outdir, 0777) && errno != EEXIST) {
      snprintf(err, errlen, "%s: cannot create: %s", o->outdir, strerror(errno));
      return -1;
    }
    R->dfd = open(o->outdir, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    R->own_dfd = 1;
    if (R->dfd < 0) { snprintf(err, errlen, "%s: cannot open: %s", o->outdir, strerror(errno)); return -1; }
  }
  if (!(R->hist = open_tmp(R, 0, err, errlen)) || !(R->ev = open_tmp(R, 1, err, errlen))) return -1;
  if (R->m0->run.vtk_interval != 0) { /* ParaView: DIR/beam.pvd and DIR/vtk/ (treevtk.c) */
    if (bd_trun_vtk_open(R, err, errlen) || !(R->pvd = open_tmp(R, 3, err, errlen))) return -1;
    bd_vtk_pvd_head(R->pvd);
  }
  FILE *f = R->hist;
  fprintf(f, "t");
  if (R->T->planar) fprintf(f, ",base_angle,base_rate,base_x,base_y,base_vx,base_vy");
  else fprintf(f, ",base_q0,base_q1,base_q2,base_q3,base_wx,base_wy,base_wz,base_x,base_y,base_z,base_vx,base_vy,base_vz");
  fprintf(f, ",spin_rpm,nutation_deg,com_x,com_y,com_z");
  if (R->nb) fprintf(f, ",H_x,H_y,H_z,p_x,p_y,p_z,base_energy");
  fprintf(f, ",energy,energy_balance,work_in");
  for (int k = 0; k < R->K; k++) {
    const char *n = R->name[k];
    fprintf(f, ",%s_length,%s_n,%s_tip_x,%s_tip_y,%s_tip_z,%s_lag_deg,%s_root_moment,%s_axial", n, n, n, n, n, n, n, n);
  }
  fputc('\n', f);
  fprintf(R->ev, "t,boom,kind,n_before,n_after,base_dv,base_dw,energy_jump\n");
  return 0;
}

void bd_trun_event_row(trun *R, double t, int k, const char *kind, int nb, int na, double dv, double dw,
                       double jump) {
  if (!R->ev) return;
  fprintf(R->ev, "%.12g,%s,%s,%d,%d", t, R->name[k], kind, nb, na);
  fnum(R->ev, R->nb ? dv : NAN);
  fnum(R->ev, R->nb ? dw : NAN);
  fnum(R->ev, jump);
  fputc('\n', R->ev);
  if (ferror(R->ev)) R->werr = errno ? errno : EIO;
}

static void jnum(FILE *f, const char *key, double v, const char *tail) {
  if (isfinite(v)) fprintf(f, "\"%s\": %.12g%s", key, v, tail);
  else fprintf(f, "\"%s\": null%s", key, tail);
}

static void summary(FILE *f, const trun *R, const bd_tree_run_result *r) {
  const char *st = r->status == 0 ? "completed" : r->status == BD_RUN_INTERRUPTED ? "interrupted" : "failed";
  fprintf(f, "{\n  \"status\": \"%s\",\n  \"reason\": ", st);
  bd_out_jstr(f, r->reason);
  fprintf(f, ",\n  \"solver\": ");
  bd_out_jstr(f, R->solver);
  fprintf(f, ",\n  ");
  jnum(f, "t_start", R->t0, ",\n  ");
  jnum(f, "t_end", R->t1, ",\n  ");
  jnum(f, "t_reached", r->t_reached, ",\n  ");
  fprintf(f, "\"steps\": %ld,\n  \"rhs_evals\": %ld,\n  \"rows\": %ld,\n  \"booms\": [", r->steps, r->rhs_evals, r->rows);
  for (int k = 0; k < R->K; k++) {
    fprintf(f, "%s\n    {\"name\": ", k ? "," : "");
    bd_out_jstr(f, R->name[k]);
    fprintf(f, ", \"n_final\": %d, ", r->n_final[k]);
    jnum(f, "length_final", r->length_final[k], ", ");
    fprintf(f, "\"extrusions\": %d, \"retractions\": %d, ", r->extrusions[k], r->retractions[k]);
    jnum(f, "max_root_moment", R->max_moment[k], ", ");
    jnum(f, "max_axial", R->max_axial[k], "}");
  }
  fprintf(f, "\n  ],\n");
  if (R->nb) {
    fprintf(f, "  \"free_base\": {");
    jnum(f, "H_drift", r->H_drift, ", ");
    jnum(f, "p_drift", r->p_drift, ", ");
    jnum(f, "spin_rpm_start", r->spin_rpm[0], ", ");
    jnum(f, "spin_rpm_end", r->spin_rpm[1], ", ");
    jnum(f, "largest_nutation_deg", R->nut_max, ", ");
    jnum(f, "event_max_dv", R->dv_max[0], ", ");
    jnum(f, "event_max_dw", R->dw_max[0], ", ");
    jnum(f, "stop_dv", R->dv_max[1], ", ");
    jnum(f, "stop_dw", R->dw_max[1], "},\n");
  }
  fprintf(f, "  ");
  jnum(f, "energy_balance", r->energy_balance, ",\n  \"warnings\": [");
  for (int i = 0; i < r->nwarn; i++) {
    fprintf(f, "%s", i ? ", " : "");
    bd_out_jstr(f, r->warn[i]);
  }
  fprintf(f, "]\n}\n");
}

/* close stream i and rename its temporary into place: 0, or an errno; a
 * summary or a collection that could not be written whole is removed */
static int finish(trun *R, int i, FILE **fp) {
  int e = 0;
  if (*fp && i == 3) fputs(bd_vtk_pvd_end, *fp);
  if (*fp) {
    if (fflush(*fp) || ferror(*fp)) e = errno ? errno : EIO;
    if (fclose(*fp) && !e) e = errno ? errno : EIO;
    *fp = NULL;
  }
  if (R->used[i]) {
    if (e && i < 2) bd_keep_complete_rows(R->dfd, tname[i]); /* only complete rows under the final name */
    if (!(e && i >= 2) && renameat(R->dfd, tname[i], R->dfd, fname[i]) && !e) e = errno;
    if (e && i >= 2) unlinkat(R->dfd, tname[i], 0); /* no truncated summary or collection */
    R->used[i] = 0;
  }
  return e;
}

void bd_trun_files_abort(trun *R) {
  FILE **fp[3] = {&R->hist, &R->ev, &R->pvd};
  for (int i = 0; i < 3; i++)
    if (*fp[i]) fclose(*fp[i]), *fp[i] = NULL;
  for (int i = 0; i < 4; i++)
    if (R->used[i] && R->dfd >= 0) unlinkat(R->dfd, tname[i], 0), R->used[i] = 0;
  bd_trun_vtk_free(R);
  if (R->own_dfd && R->dfd >= 0) close(R->dfd);
  R->dfd = -1;
}

int bd_trun_files_close(trun *R, bd_tree_run_result *res, char *err, size_t errlen) {
  int e = R->werr, bad = -1;
  int e0 = finish(R, 0, &R->hist), e1 = finish(R, 1, &R->ev), e3 = finish(R, 3, &R->pvd);
  bd_trun_vtk_free(R);
  if (!e) e = e0 ? e0 : e1 ? e1 : e3;
  if (e) bad = e0 ? 0 : e1 ? 1 : e3 ? 3 : 1;
  if (e && res->status != 1) res->status = 1;
  char keep[sizeof res->reason], what[sizeof R->vtkerr + 64]; /* the file that failed: a frame names itself */
  if (e && R->vtkerr[0] && !e0 && !e1) snprintf(what, sizeof what, "%s", R->vtkerr);
  else if (e) snprintf(what, sizeof what, "%s/%s: cannot write: %s", R->dir, fname[bad], strerror(e));
  if (e) {
    snprintf(keep, sizeof keep, "%s", res->reason);
    snprintf(res->reason, sizeof res->reason, "%.150s; %.190s", keep, what);
  }
  char ierr[300];
  FILE *s = open_tmp(R, 2, ierr, sizeof ierr);
  int es = s ? 0 : errno ? errno : EIO;
  if (s) {
    summary(s, R, res);
    if (fsync(fileno(s)) && errno != EINVAL) es = errno;
    es = finish(R, 2, &s) ? errno ? errno : EIO : es;
  }
  if (R->own_dfd && R->dfd >= 0) close(R->dfd);
  R->dfd = -1;
  if (e || es) {
    if (e) snprintf(err, errlen, "%s", what);
    else snprintf(err, errlen, "%s/%s: cannot write: %s", R->dir, fname[2], strerror(es));
    return -1;
  }
  return 0;
}
