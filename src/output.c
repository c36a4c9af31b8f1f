/* Result files of a run: DIR/history.csv, DIR/events.csv, DIR/summary.json.
 * Each is written under a temporary name and renamed into place when the run
 * ends (completed, failed or interrupted), so no truncated file is ever left.
 * Every write is checked: the first that fails (a full disk) is kept in
 * werr/wfile for the driver, which stops the run; the file keeps its
 * complete rows (it is cut after its last newline at the end). */
#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <unistd.h>

#include "boomdyn.h"
#include "output.h"

static int mkdir_p(const char *dir) {
  char buf[1024];
  snprintf(buf, sizeof buf, "%s", dir);
  for (char *p = buf + 1; *p; p++) {
    if (*p != '/') continue;
    *p = 0;
    if (mkdir(buf, 0777) && errno != EEXIST) return -1;
    *p = '/';
  }
  if (mkdir(buf, 0777) && errno != EEXIST) return -1;
  return 0;
}

static void fnum(FILE *f, double v) {
  if (isfinite(v)) fprintf(f, ",%.12g", v);
  else fputc(',', f);
}

/* Remember the first failed write (stdio's error flag on stream f, file i). */
static void note(bd_output *o, int i, FILE *f) {
  if (!o->werr && f && ferror(f)) o->werr = errno ? errno : EIO, o->wfile = i;
}

int bd_output_failed(const bd_output *o, char *err, size_t errlen) {
  if (!o->werr) return 0;
  snprintf(err, errlen, "%s: cannot write: %s", o->final[o->wfile], strerror(o->werr));
  return 1;
}

static FILE *open_tmp(bd_output *o, int i, const char *name, char *err, size_t errlen) {
  char dir[sizeof o->dir];
  memcpy(dir, o->dir, sizeof dir);
  snprintf(o->final[i], sizeof o->final[i], "%s/%s", dir, name);
  snprintf(o->tmp[i], sizeof o->tmp[i], "%s/.%s.tmp", dir, name);
  FILE *f = fopen(o->tmp[i], "w");
  if (!f) snprintf(err, errlen, "%s: cannot write: %s", o->tmp[i], strerror(errno));
  return f;
}

int bd_output_open(bd_output *o, const bd_model *m, const char *dir, char *err, size_t errlen) {
  memset(o, 0, sizeof *o);
  snprintf(o->dir, sizeof o->dir, "%s", dir);
  if (mkdir_p(dir)) { snprintf(err, errlen, "%s: cannot create directory: %s", dir, strerror(errno)); return -1; }
  if (!(o->hist = open_tmp(o, 0, "history.csv", err, errlen))) return -1;
  if (!(o->ev = open_tmp(o, 1, "events.csv", err, errlen))) return -1;
  if (m->dpj) {
    if (!(o->shp = open_tmp(o, 3, "shapes.csv", err, errlen))) return -1;
    o->pos = malloc(3 * (size_t)m->nmax * sizeof(double));
    if (!o->pos) { snprintf(err, errlen, "out of memory"); return -1; }
    fprintf(o->shp, "t,kind,k,s,x,y,z,moment,moment_inplane,moment_outofplane\n");
  }
  if (m->dpj && m->run.frequencies > 0) { /* a Campbell diagram: frequencies along the run */
    if (!(o->frq = open_tmp(o, 5, "frequencies.csv", err, errlen))) return -1;
    o->hz = malloc((size_t)m->run.frequencies * sizeof(double));
    if (!o->hz) { snprintf(err, errlen, "out of memory"); return -1; }
    fprintf(o->frq, "t,length,n,spin_hz,base_hz");
    for (int i = 1; i <= m->run.frequencies; i++) fprintf(o->frq, ",f%d", i);
    fprintf(o->frq, "\n");
  }
  if (m->dpj && m->run.vtk_interval != 0) { /* ParaView: DIR/beam.pvd and DIR/vtk/ */
    char vd[1100];
    snprintf(vd, sizeof vd, "%s/vtk", o->dir);
    if (mkdir(vd, 0777) && errno != EEXIST) {
      snprintf(err, errlen, "%s: cannot create directory: %s", vd, strerror(errno));
      return -1;
    }
    DIR *dd = opendir(vd); /* an earlier run's frames are not this run's */
    if (dd) {
      struct dirent *de;
      char f[1400];
      while ((de = readdir(dd)))
        if (!strncmp(de->d_name, "beam_", 5) || !strncmp(de->d_name, ".beam_", 6)) {
          snprintf(f, sizeof f, "%s/%s", vd, de->d_name);
          remove(f);
        }
      closedir(dd);
    }
    if (!(o->pvd = open_tmp(o, 4, "beam.pvd", err, errlen))) return -1;
    size_t n = (size_t)m->nmax;
    o->vel = malloc(3 * n * sizeof(double));
    o->vtkbuf = malloc(7 * (n + 2) * sizeof(double));
    if (!o->pos) o->pos = malloc(3 * n * sizeof(double));
    if (!o->vel || !o->vtkbuf || !o->pos) { snprintf(err, errlen, "out of memory"); return -1; }
    fprintf(o->pvd, "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n  <Collection>\n");
  }
  fprintf(o->hist, "t,length,n,d,tip_x,tip_y,tip_z");
  for (int i = 0; i < m->run.nprobe; i++) {
    char nm[32];
    snprintf(nm, sizeof nm, "p%g", m->run.probe[i]);
    fprintf(o->hist, ",%s_x,%s_y,%s_z", nm, nm, nm);
  }
  fprintf(o->hist, ",kinetic,spring,gravity,total_energy,jacobi,root_moment,root_stress,axial_force"
                   ",base_fx,base_fy,base_fz,base_mx,base_my,base_mz,tip_deflection"
                   ",work_in,dissipated,energy_jumps,energy_residual");
  if (m->dpj) fprintf(o->hist, ",length_rate,length_accel"); /* l', l'' */
  if (m->ctl.thruster || m->ctl.plugin) fprintf(o->hist, ",thrust_x,thrust_y,thrust_z,thrust,impulse"); /* issue 13 */
  fprintf(o->hist, "\n");
  fprintf(o->ev, "t,kind,n_before,n_after,length,remap_residual_pos,remap_residual_vel,energy_jump\n");
  /* the header lines on disk now: a disk that fills later leaves files with headers */
  if (fflush(o->hist)) note(o, 0, o->hist);
  if (fflush(o->ev)) note(o, 1, o->ev);
  if (o->shp && fflush(o->shp)) note(o, 3, o->shp);
  return 0;
}

void bd_output_row(bd_output *o, const bd_model *m, const bd_obs *ob) {
  if (!o->hist) return;
  FILE *f = o->hist;
  fprintf(f, "%.12g", ob->t);
  if (m->dpj && ob->n < 0) fprintf(f, ",%.12g,,", ob->length); /* modal model: no links */
  else if (m->dpj) fprintf(f, ",%.12g,%d,%.12g", ob->length, ob->n, ob->d);
  else fprintf(f, ",,,");
  for (int c = 0; c < 3; c++) fnum(f, ob->tip[c]);
  for (int i = 0; i < m->run.nprobe; i++)
    for (int c = 0; c < 3; c++) fnum(f, ob->probe_out[i] ? ob->probe[i][c] : NAN);
  fnum(f, ob->kinetic);
  fnum(f, ob->spring);
  fnum(f, ob->gravity);
  fnum(f, ob->total);
  fnum(f, ob->jacobi_ok ? ob->jacobi : NAN);
  fnum(f, ob->root_moment_bending);
  fnum(f, ob->root_stress);
  fnum(f, ob->axial_force);
  for (int c = 0; c < 3; c++) fnum(f, ob->base_force[c]);
  for (int c = 0; c < 3; c++) fnum(f, ob->base_moment[c]);
  fnum(f, ob->tip_deflection);
  fnum(f, ob->work_in);
  fnum(f, ob->dissipated);
  fnum(f, ob->energy_jumps);
  fnum(f, ob->energy_residual);
  if (m->dpj) {
    fnum(f, ob->length_rate);
    fnum(f, ob->length_accel);
  }
  if (m->ctl.thruster || m->ctl.plugin) {
    for (int c = 0; c < 3; c++) fnum(f, ob->thrust[c]);
    fnum(f, ob->thrust_norm);
    fnum(f, ob->impulse);
  }
  fputc('\n', f);
  note(o, 0, f);
}

int bd_output_frequencies(bd_output *o, const bd_model *m, const bd_instant *in, char *err, size_t errlen) {
  if (!o->frq) return 0;
  const int K = m->run.frequencies;
  int nreal = 0;
  double maxre = 0;
  int nf = bd_modes(m, in->t, BD_METHOD_ORDERN, K, o->hz, &nreal, &maxre, err, errlen);
  if (nf < 0) return -1;
  double spin = sqrt(in->w[0] * in->w[0] + in->w[1] * in->w[1] + in->w[2] * in->w[2]) / (2 * M_PI);
  fprintf(o->frq, "%.12g,%.12g,%d,%.12g", in->t, in->n * m->L + in->d, in->n, spin);
  fnum(o->frq, m->trans.kind == BD_TRANS_SINE ? m->trans.frequency : NAN);
  for (int i = 0; i < K; i++) fnum(o->frq, i < nf ? o->hz[i] : NAN);
  fputc('\n', o->frq);
  note(o, 5, o->frq);
  return 0;
}

int bd_output_vtk(bd_output *o, const bd_model *m, const bd_instant *in, const double *y, char *err, size_t errlen) {
  if (!o->pvd) return 0;
  return bd_vtk_frame(o, m, in, y, err, errlen);
}

void bd_output_event(bd_output *o, double t, const char *kind, int nb, int na, double length, double rp,
                     double rv, double energy_jump) {
  if (!o->ev) return;
  fprintf(o->ev, "%.15g,%s,%d,%d,%.12g", t, kind, nb, na, length);
  fnum(o->ev, rp);
  fnum(o->ev, rv);
  fnum(o->ev, energy_jump);
  fputc('\n', o->ev);
  note(o, 1, o->ev);
}

double bd_joint_moment(const bd_model *m, const bd_instant *in, const double *y, int j, double comp[2]) {
  const int dpj = m->dpj, k = (j - 1) * dpj;
  double mo = 0, ma[2] = {0, 0}; /* by hinge: [0] about b2 (out of plane), [1] about b3 (in plane) */
  for (int a = 0; a < dpj; a++) {
    double t = bd_hinge_torque(m, in, k + a, y[k + a], y[in->N + k + a]);
    mo = dpj == 1 ? -t : mo + t * t;
    ma[a] = -t;
  }
  if (comp) { comp[0] = ma[1]; comp[1] = ma[0]; }
  return dpj == 1 ? mo : sqrt(mo);
}

void bd_output_shape(bd_output *o, const bd_model *m, const bd_instant *in, const double *y, const char *kind) {
  if (!o->shp) return;
  const int n = in->n, dpj = m->dpj;
  bd_beam_ends(m, in, y, NULL, o->pos, NULL); /* link outer ends (the lumped model's particles) */
  for (int j = 0; j < n; j++) { /* particle j+1, and the moment at the joint at its link's inner end */
    const double *p = &o->pos[3 * j * dpj];
    double ma[2], mo = bd_joint_moment(m, in, y, j + 1, ma);
    fprintf(o->shp, "%.12g,%s,%d,%.12g,%.12g,%.12g,%.12g,%.12g", in->t, kind, j + 1, j * m->L, p[0], p[1], p[2], mo);
    if (dpj == 2) fprintf(o->shp, ",%.12g,%.12g\n", ma[0], ma[1]);
    else fprintf(o->shp, ",,\n");
  }
  fprintf(o->shp, "%.12g,%s,%d,%.12g,%.12g,0,0,,,\n", in->t, kind, n + 1, n * m->L, in->d * m->anchor_dir[0]);
  fprintf(o->shp, "%.12g,%s,%d,%.12g,0,0,0,,,\n", in->t, kind, n + 2, n * m->L + in->d);
  note(o, 3, o->shp);
}

static void jnum(FILE *f, const char *key, double v, int comma) {
  if (isfinite(v)) fprintf(f, "  \"%s\": %.12g%s\n", key, v, comma ? "," : "");
  else fprintf(f, "  \"%s\": null%s\n", key, comma ? "," : "");
}

static void jstr(FILE *f, const char *s) {
  fputc('"', f);
  for (; *s; s++) {
    if (*s == '"' || *s == '\\') fprintf(f, "\\%c", *s);
    else if ((unsigned char)*s < 0x20) fprintf(f, "\\u%04x", *s);
    else fputc(*s, f);
  }
  fputc('"', f);
}

/* Close data file i; after a failed write, cut it after its last newline so
 * that only complete rows remain (what a failed flush left is dropped). */
static void finish_file(bd_output *o, int i, FILE **fp) {
  FILE *f = *fp;
  if (!f) return;
  if (fflush(f)) note(o, i, f);
  note(o, i, f);
  int e = errno;
  if (fclose(f) && !o->werr) o->werr = errno ? errno : e ? e : EIO, o->wfile = i;
  *fp = NULL;
  if (!(o->werr && o->wfile == i)) return;
  bd_keep_complete_rows(o->tmp[i]);
}

void bd_keep_complete_rows(const char *path) {
  int fd = open(path, O_RDWR | O_CLOEXEC);
  if (fd < 0) return;
  off_t end = lseek(fd, 0, SEEK_END), keep = 0;
  char buf[4096];
  for (off_t at = end; at > 0 && !keep;) {
    off_t from = at > (off_t)sizeof buf ? at - (off_t)sizeof buf : 0;
    ssize_t n = pread(fd, buf, (size_t)(at - from), from);
    if (n <= 0) break;
    for (ssize_t k = n - 1; k >= 0; k--)
      if (buf[k] == '\n') { keep = from + k + 1; break; }
    at = from;
  }
  if (ftruncate(fd, keep)) { /* keep the file as it is: rename still drops the temporary name */ }
  close(fd);
}

int bd_output_close(bd_output *o, const bd_model *m, const bd_run_result *r, char *err, size_t errlen) {
  int rc = 0;
  /* the data files first: a write that fails while they are flushed is a
   * failed run, and summary.json must say so */
  finish_file(o, 0, &o->hist);
  finish_file(o, 1, &o->ev);
  finish_file(o, 3, &o->shp);
  if (o->pvd) {
    fprintf(o->pvd, "  </Collection>\n</VTKFile>\n");
    finish_file(o, 4, &o->pvd);
  }
  finish_file(o, 5, &o->frq);
  free(o->hz);
  o->hz = NULL;
  free(o->pos); free(o->vel); free(o->vtkbuf);
  o->pos = o->vel = o->vtkbuf = NULL;
  char wmsg[1200] = "";
  if (o->werr) bd_output_failed(o, wmsg, sizeof wmsg);
  const char *exitv = o->werr || (r->status != 0 && r->status != BD_RUN_INTERRUPTED) ? "failed"
                      : r->status == BD_RUN_INTERRUPTED ? "interrupted" : "completed";
  char reason[sizeof r->reason + sizeof wmsg + 16];
  if (o->werr && r->status == 1 && !strstr(r->reason, wmsg))
    snprintf(reason, sizeof reason, "%s; %s", r->reason, wmsg);
  else if (o->werr && !strstr(r->reason, wmsg))
    snprintf(reason, sizeof reason, "t = %.9g s: %s", r->t_reached, wmsg);
  else
    snprintf(reason, sizeof reason, "%s", r->reason);
  FILE *s = open_tmp(o, 2, "summary.json", err, errlen);
  if (s) {
    fprintf(s, "{\n  \"case\": ");
    jstr(s, m->name);
    fprintf(s, ",\n  \"boomdyn_version\": \"%s\",\n  \"exit\": \"%s\",\n  \"reason\": ", BD_VERSION, exitv);
    jstr(s, reason);
    fprintf(s, ",\n  \"method\": \"%s\",\n  \"solver\": \"%s\",\n", r->method_modal ? "modal" : r->method_dense ? "dense" : "ordern",
            bd_solver_name(m->run.solver));
    jnum(s, "t_start", m->t_run, 1);
    jnum(s, "t_end", m->t_end, 1);
    jnum(s, "t_reached", r->t_reached, 1);
    fprintf(s, "  \"n_final\": %d,\n", r->n_final);
    jnum(s, "length_final", r->length_final, 1);
    jnum(s, "wall_time_s", r->wall, 1);
    fprintf(s, "  \"solver_stats\": {\"steps\": %ld, \"rhs_evals\": %ld, \"lin_iters\": %ld, "
               "\"jac_evals\": %ld, \"prec_setups\": %ld, \"prec_solves\": %ld, \"nonlin_iters\": %ld, "
               "\"nonlin_conv_fails\": %ld, \"err_test_fails\": %ld, \"reinits\": %d},\n",
            r->st.steps, r->st.rhs_evals, r->st.lin_iters, r->st.jac_evals, r->st.prec_setups,
            r->st.prec_solves, r->st.nonlin_iters, r->st.nonlin_fails, r->st.err_fails, r->st.reinits);
    fprintf(s, "  \"events\": {\"extrusions\": %d, \"retractions\": %d},\n", r->st.extrusions,
            r->st.retractions);
    fprintf(s, "  \"max_tip_deflection\": {\"value\": %.12g, \"t\": %.12g, \"length\": %.12g},\n",
            r->max_tip_defl, r->t_max_tip_defl, r->len_max_tip_defl);
    fprintf(s, "  \"max_root_moment\": {\"value\": %.12g, \"t\": %.12g},\n", r->max_root_moment, r->t_max_root_moment);
    if (isfinite(r->max_root_stress))
      fprintf(s, "  \"max_root_stress\": {\"value\": %.12g, \"t\": %.12g},\n", r->max_root_stress, r->t_max_root_stress);
    else
      fprintf(s, "  \"max_root_stress\": null,\n");
    fprintf(s, "  \"max_axial_force\": {\"value\": %.12g, \"t\": %.12g},\n", r->max_axial, r->t_max_axial);
    fprintf(s, "  \"max_base_force\": {\"value\": %.12g, \"t\": %.12g},\n", r->max_base_force, r->t_max_base_force);
    fprintf(s, "  \"max_base_moment\": {\"value\": %.12g, \"t\": %.12g},\n", r->max_base_moment,
            r->t_max_base_moment);
    jnum(s, "energy_initial", r->E0, 1);
    jnum(s, "energy_final", r->E1, 1);
    jnum(s, "work_in", r->work_in, 1);
    jnum(s, "dissipated", r->dissipated, 1);
    jnum(s, "energy_jumps", r->energy_jumps, 1);
    jnum(s, "energy_balance_rel", r->energy_balance, 1);
    jnum(s, "energy_drift_rel", r->energy_drift, 1);
    jnum(s, "jacobi_drift_rel", r->jacobi_drift, 1);
    jnum(s, "max_remap_residual_pos", r->max_remap_pos, 1);
    jnum(s, "max_remap_residual_vel", r->max_remap_vel, 1);
    if (m->controlled) { /* issue 13: the control inputs */
      static const char *lawn[] = {"none", "rate", "tension"};
      fprintf(s, "  \"control\": {\"deployment\": \"%s\", \"thruster\": %s, \"plugin\": ",
              m->feedback ? (m->ctl.plugin ? "plugin" : lawn[m->ctl.law]) : "prescribed", m->ctl.thruster ? "true" : "false");
      if (m->ctl.plugin) jstr(s, m->ctl.plugin_symbol);
      else fprintf(s, "null");
      fprintf(s, ",\n    \"max_length_accel\": {\"value\": %.12g, \"t\": %.12g}", r->max_ldd, r->t_max_ldd);
      fprintf(s, ",\n    \"max_thrust\": {\"value\": %.12g, \"t\": %.12g}", r->max_thrust, r->t_max_thrust);
      fprintf(s, ",\n    \"impulse\": %.12g, \"min_length\": %.12g, \"max_length\": %.12g},\n", r->impulse,
              r->min_length, r->max_length);
    }
    /* the case's reference values (reference: in the file), one per line */
    fprintf(s, "  \"references\": [");
    static const char *qn[] = {"tip_y", "tip_z", "tip_deflection", "root_moment"};
    for (int i = 0; i < m->nref; i++) {
      const bd_reference *R = &m->ref[i];
      double v = r->ref_value[i], rel = isfinite(v) && R->value != 0 ? (v - R->value) / fabs(R->value) : NAN;
      fprintf(s, "%s\n    {\"quantity\": \"%s\", \"%s\": %.12g, \"value\": %.12g, \"source\": ", i ? "," : "",
              qn[R->quantity], R->at_length ? "at_length" : "at_time", R->at, R->value);
      jstr(s, R->source);
      fprintf(s, ", ");
      if (isfinite(v)) fprintf(s, "\"computed\": %.12g, \"t\": %.12g, \"rel_diff\": %.6g", v, r->ref_t[i], rel);
      else fprintf(s, "\"computed\": null, \"t\": null, \"rel_diff\": null");
      if (R->band > 0 && isfinite(rel)) fprintf(s, ", \"band\": %.6g, \"within\": %s}", R->band, fabs(rel) <= R->band ? "true" : "false");
      else if (R->band > 0) fprintf(s, ", \"band\": %.6g, \"within\": null}", R->band);
      else fprintf(s, "}");
    }
    fprintf(s, "%s],\n", m->nref ? "\n  " : "");
    fprintf(s, "  \"warnings\": [");
    if (m->warning[0]) jstr(s, m->warning); /* the forced solver (bd_model_compile) */
    for (int i = 0; i < r->nwarn; i++) {
      fprintf(s, "%s", i || m->warning[0] ? ", " : "");
      jstr(s, r->warn[i]);
    }
    fprintf(s, "]\n");
    fprintf(s, "}\n");
    int bad = fflush(s) || ferror(s), e = errno;
    if (fclose(s) || bad) {
      if (!o->werr) o->werr = bad ? (e ? e : EIO) : (errno ? errno : EIO), o->wfile = 2;
      remove(o->tmp[2]); /* no truncated summary */
      o->tmp[2][0] = 0;
    }
  } else {
    o->tmp[2][0] = 0;
    rc = -1;
  }
  /* into place: the data files (complete rows) even after a failed write */
  for (int i = 0; i < 6; i++)
    if (o->tmp[i][0] && rename(o->tmp[i], o->final[i])) {
      if (!rc && !o->werr) snprintf(err, errlen, "%s: cannot rename: %s", o->final[i], strerror(errno));
      remove(o->tmp[i]);
      rc = -1;
    }
  if (o->werr) {
    bd_output_failed(o, err, errlen);
    rc = -1;
  }
  return rc;
}

void bd_output_abort(bd_output *o) {
  if (o->hist) fclose(o->hist);
  if (o->ev) fclose(o->ev);
  if (o->shp) fclose(o->shp);
  if (o->pvd) fclose(o->pvd);
  if (o->frq) fclose(o->frq);
  free(o->hz);
  o->hz = NULL;
  o->frq = NULL;
  free(o->pos); free(o->vel); free(o->vtkbuf);
  o->pos = o->vel = o->vtkbuf = NULL;
  o->hist = o->ev = o->shp = o->pvd = NULL;
  for (int i = 0; i < 6; i++) if (o->tmp[i][0]) remove(o->tmp[i]);
}
