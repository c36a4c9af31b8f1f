/* The writer of a run's result files: DIR/history.csv, events.csv,
 * shapes.csv, frequencies.csv, beam.pvd with vtk/beam_NNNNN.vtp (vtk.c), and
 * summary.json.
 *
 * Every file is made relative to the folder's descriptor (openat, renameat,
 * unlinkat), fresh (O_CREAT | O_EXCL after removing what had the name) and
 * never through a symbolic link (O_NOFOLLOW): a link or another's file
 * planted in the folder is neither followed nor written (docs/user-guide.md, Faults and limits).
 * Rows go to hidden temporaries (.NAME.tmp) while the run goes on.  At a
 * checkpoint (bd_output_checkpoint) the complete rows so far are copied under
 * the final names, each through its own temporary and a rename, with a
 * summary.json that says "running"; at the end the temporaries are renamed
 * into place.  So whatever ends the process, SIGKILL included, every file
 * under a final name is complete: the last checkpoint's, or the run's.
 * Every write is checked: the first that fails (a full disk) is kept in
 * werr/wfile for the driver, which stops the run; the file keeps its
 * complete rows (it is cut after its last newline at the end). */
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
#include "vtk.h"

static const char *const fname[BD_NOUT] = {"history.csv", "events.csv",  "summary.json",
                                           "shapes.csv",  "beam.pvd",    "frequencies.csv"};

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

static FILE **stream(bd_output *o, int i) {
  switch (i) {
  case BD_OUT_HIST: return &o->hist;
  case BD_OUT_EV: return &o->ev;
  case BD_OUT_SHP: return &o->shp;
  case BD_OUT_PVD: return &o->pvd;
  case BD_OUT_FRQ: return &o->frq;
  default: return NULL;
  }
}

/* Remember the first failed write (stdio's error flag on stream f, file i). */
static void note(bd_output *o, int i, FILE *f) {
  if (!o->werr && f && ferror(f)) o->werr = errno ? errno : EIO, o->wfile = i;
}

int bd_output_failed(const bd_output *o, char *err, size_t errlen) {
  if (!o->werr) return 0;
  snprintf(err, errlen, "%s/%s: cannot write: %s", o->dir, fname[o->wfile], strerror(o->werr));
  return 1;
}

int bd_create_at(int dfd, const char *name) {
  struct stat st;
  if (fstatat(dfd, name, &st, AT_SYMLINK_NOFOLLOW) == 0 && S_ISLNK(st.st_mode)) return errno = ELOOP, -1;
  if (unlinkat(dfd, name, 0) && errno != ENOENT) return -1;
  return openat(dfd, name, O_RDWR | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644); /* read too: a continued run reads back its headers */
}

/* "DIR/.NAME.tmp" style names: kind 't' the rows as they come, 'c' a checkpoint's copy */
static void hidden(char *buf, size_t len, int i, int kind) {
  snprintf(buf, len, ".%s.%s", fname[i], kind == 't' ? "tmp" : "ckpt");
}

static FILE *open_tmp(bd_output *o, int i, char *err, size_t errlen) {
  char t[64];
  hidden(t, sizeof t, i, 't');
  int fd = bd_create_at(o->dfd, t);
  FILE *f = fd < 0 ? NULL : fdopen(fd, "w");
  if (!f) {
    snprintf(err, errlen, "%s/%s: cannot write: %s%s", o->dir, t, strerror(errno),
             errno == EEXIST || errno == ELOOP ? " (a link or another file in the way: boomdyn does not follow links "
                                                 "in its run folder)" : "");
    if (fd >= 0) close(fd);
    return NULL;
  }
  o->used[i] = 1;
  return f;
}

/* The rows of the earlier run's file i with t <= cont_t, after the header
 * this run has written (which the old file's must equal), into this run's
 * temporary; shapes.csv's worst/tension rows go to o->oldworst instead, its
 * failure rows nowhere.  0, or -1 with err. */
static int copy_prior(bd_output *o, int i, double cont_t, char *err, size_t errlen) {
  FILE *f = *stream(o, i);
  if (fflush(f)) { snprintf(err, errlen, "%s/.%s.tmp: cannot write: %s", o->dir, fname[i], strerror(errno)); return -1; }
  char head[8192];
  ssize_t hn = pread(fileno(f), head, sizeof head - 1, 0);
  head[hn > 0 ? hn : 0] = 0;
  char *nl = strchr(head, '\n'); /* its first line */
  if (nl) nl[1] = 0;
  int fd = openat(o->dfd, fname[i], O_RDONLY | O_NOFOLLOW | O_CLOEXEC);
  FILE *in = fd < 0 ? NULL : fdopen(fd, "r");
  if (!in) {
    if (fd >= 0) close(fd);
    if (errno == ENOENT && i != BD_OUT_HIST) return 0; /* written by this run only */
    snprintf(err, errlen, "%s/%s: cannot continue it: %s", o->dir, fname[i], strerror(errno));
    return -1;
  }
  char *line = NULL;
  size_t cap = 0, nold = 0, capold = 0;
  ssize_t n = getline(&line, &cap, in);
  int rc = 0;
  if (n <= 0 || (size_t)n != strlen(head) || memcmp(line, head, (size_t)n)) {
    snprintf(err, errlen, "%s/%s: its columns are not those of the continued run (an override that changes the "
             "outputs, such as run.probes?)", o->dir, fname[i]);
    rc = -1;
  }
  int skip_header = i == BD_OUT_PVD; /* the collection's own header lines are written fresh */
  while (!rc && (n = getline(&line, &cap, in)) > 0) {
    if (line[n - 1] != '\n') break; /* a row cut short: not a row */
    if (i == BD_OUT_PVD) {
      const char *ts = strstr(line, "timestep=\"");
      if (skip_header && !ts) continue;
      skip_header = 0;
      if (!ts) break; /* the closing lines */
      if (!(strtod(ts + 10, NULL) <= cont_t * (1 + 1e-12) + 1e-300)) break;
      fputs(line, f);
      o->nvtk++;
      continue;
    }
    char *end;
    double t = strtod(line, &end);
    if (end == line || *end != ',' || !(t <= cont_t + 1e-12 * fmax(1.0, fabs(cont_t)))) continue;
    if (i == BD_OUT_SHP) {
      if (strstr(line, ",failure,")) continue;
      if (strstr(line, ",worst,") || strstr(line, ",tension,")) {
        if (nold + (size_t)n + 1 > capold) {
          capold = 2 * (nold + (size_t)n + 1);
          char *b = realloc(o->oldworst, capold);
          if (!b) { snprintf(err, errlen, "out of memory"); rc = -1; break; }
          o->oldworst = b;
        }
        memcpy(o->oldworst + nold, line, (size_t)n + 1);
        nold += (size_t)n;
        continue;
      }
    }
    fputs(line, f);
  }
  free(line);
  fclose(in);
  if (!rc && ferror(f)) {
    snprintf(err, errlen, "%s/.%s.tmp: cannot write: %s", o->dir, fname[i], strerror(errno ? errno : EIO));
    rc = -1;
  }
  return rc;
}

int bd_output_open(bd_output *o, const bd_model *m, const char *dir, int dfd, double cont_t, char *err,
                   size_t errlen) {
  memset(o, 0, sizeof *o);
  o->dfd = o->vfd = -1;
  snprintf(o->dir, sizeof o->dir, "%s", dir);
  if (dfd >= 0) {
    o->dfd = dfd;
  } else {
    if (mkdir_p(dir)) { snprintf(err, errlen, "%s: cannot create directory: %s", dir, strerror(errno)); return -1; }
    o->dfd = open(dir, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (o->dfd < 0) { snprintf(err, errlen, "%s: cannot open directory: %s", dir, strerror(errno)); return -1; }
    o->own_dfd = 1;
  }
  if (!(o->hist = open_tmp(o, BD_OUT_HIST, err, errlen))) return -1;
  if (!(o->ev = open_tmp(o, BD_OUT_EV, err, errlen))) return -1;
  if (m->dpj) {
    if (!(o->shp = open_tmp(o, BD_OUT_SHP, err, errlen))) return -1;
    o->pos = malloc(3 * (size_t)m->nmax * sizeof(double));
    if (!o->pos) { snprintf(err, errlen, "out of memory"); return -1; }
    bd_output_header(o->shp, m, BD_OUT_SHP);
  }
  if (m->dpj && m->run.frequencies > 0) { /* a Campbell diagram: frequencies along the run */
    if (!(o->frq = open_tmp(o, BD_OUT_FRQ, err, errlen))) return -1;
    o->hz = malloc((size_t)m->run.frequencies * sizeof(double));
    if (!o->hz) { snprintf(err, errlen, "out of memory"); return -1; }
    bd_output_header(o->frq, m, BD_OUT_FRQ);
  }
  if (m->dpj && m->run.vtk_interval != 0) { /* ParaView: DIR/beam.pvd and DIR/vtk/ */
    if ((o->vfd = bd_vtk_dir(o->dfd, o->dir, o->vdir, sizeof o->vdir, err, errlen)) < 0) return -1;
    if (!(o->pvd = open_tmp(o, BD_OUT_PVD, err, errlen))) return -1;
    o->vtkbuf = malloc(bd_vtk_scratch(m->nmax) * sizeof(double));
    if (!o->vtkbuf) { snprintf(err, errlen, "out of memory"); return -1; }
    bd_vtk_pvd_head(o->pvd);
    if (!isnan(cont_t) && copy_prior(o, BD_OUT_PVD, cont_t, err, errlen)) return -1;
    bd_vtk_clear(o->vfd, o->nvtk); /* an earlier run's frames are not this run's (a continued run's: those after cont_t) */
  }
  bd_output_header(o->hist, m, BD_OUT_HIST); /* the columns and their units: units.c */
  bd_output_header(o->ev, m, BD_OUT_EV);
  if (!isnan(cont_t)) { /* a continued run: the earlier rows first */
    static const int cont[] = {BD_OUT_HIST, BD_OUT_EV, BD_OUT_SHP, BD_OUT_FRQ};
    for (size_t k = 0; k < sizeof cont / sizeof cont[0]; k++)
      if (*stream(o, cont[k]) && copy_prior(o, cont[k], cont_t, err, errlen)) return -1;
  }
  if (bd_write_units(o->dfd, o->dir, m, err, errlen)) return -1; /* units.csv (units.c) */
  /* the header lines on disk now: a disk that fills later leaves files with headers */
  if (fflush(o->hist)) note(o, BD_OUT_HIST, o->hist);
  if (fflush(o->ev)) note(o, BD_OUT_EV, o->ev);
  if (o->shp && fflush(o->shp)) note(o, BD_OUT_SHP, o->shp);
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
  if (m->nbase == 6) { /* a free base, planar (units.c: hist_fb_planar) */
    fnum(f, ob->base_att[0]);
    fnum(f, ob->base_w[2]);
    fnum(f, ob->spin_rpm);
    for (int c = 0; c < 2; c++) fnum(f, ob->base_pos[c]);
    for (int c = 0; c < 2; c++) fnum(f, ob->com[c]);
    for (int c = 0; c < 2; c++) fnum(f, ob->momentum[c]);
    fnum(f, ob->angmom[2]);
    fnum(f, ob->base_energy);
  } else if (m->nbase) { /* spatial (hist_fb_spatial) */
    for (int c = 0; c < 4; c++) fnum(f, ob->base_att[c]);
    for (int c = 0; c < 3; c++) fnum(f, ob->base_w[c]);
    fnum(f, ob->spin_rpm);
    fnum(f, ob->nutation);
    for (int c = 0; c < 3; c++) fnum(f, ob->base_pos[c]);
    for (int c = 0; c < 3; c++) fnum(f, ob->com[c]);
    for (int c = 0; c < 3; c++) fnum(f, ob->momentum[c]);
    for (int c = 0; c < 3; c++) fnum(f, ob->angmom[c]);
    fnum(f, ob->base_energy);
  }
  if (m->nbase && m->controlled) { /* units.c: hist_fb_ctl */
    for (int c = 0; c < 3; c++) fnum(f, ob->cmd_torque[c]);
    for (int c = 0; c < 3; c++) fnum(f, ob->cmd_force[c]);
    fnum(f, ob->base_work);
  }
  fputc('\n', f);
  note(o, BD_OUT_HIST, f);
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
  note(o, BD_OUT_FRQ, o->frq);
  return 0;
}

int bd_output_vtk(bd_output *o, const bd_model *m, const bd_instant *in, const double *y, char *err, size_t errlen) {
  if (!o->pvd) return 0;
  if (bd_vtk_write(o->vfd, o->vdir, o->nvtk, m, in, y, o->vtkbuf, err, errlen)) return -1;
  bd_vtk_pvd_entry(o->pvd, in->t, o->nvtk);
  note(o, BD_OUT_PVD, o->pvd);
  o->nvtk++;
  return 0;
}

void bd_output_event(bd_output *o, double t, const char *kind, int nb, int na, double length, double rp,
                     double rv, double energy_jump) {
  if (!o->ev) return;
  fprintf(o->ev, "%.15g,%s,%d,%d,%.12g", t, kind, nb, na, length);
  fnum(o->ev, rp);
  fnum(o->ev, rv);
  fnum(o->ev, energy_jump);
  fputc('\n', o->ev);
  note(o, BD_OUT_EV, o->ev);
}

void bd_output_shape(bd_output *o, const bd_model *m, const bd_instant *in, const double *y, const char *kind) {
  if (!o->shp) return;
  if (!strcmp(kind, "worst") || !strcmp(kind, "tension")) o->wrote_worst = 1;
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
  note(o, BD_OUT_SHP, o->shp);
}


/* The end of the complete rows of the open file fd: after its last newline. */
static off_t complete_end(int fd) {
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
  return keep;
}

void bd_keep_complete_rows(int dfd, const char *name) {
  int fd = openat(dfd, name, O_RDWR | O_NOFOLLOW | O_CLOEXEC);
  if (fd < 0) return;
  if (ftruncate(fd, complete_end(fd))) { /* keep the file as it is: rename still drops the temporary name */ }
  close(fd);
}

/* Close data file i; after a failed write, cut it after its last newline so
 * that only complete rows remain (what a failed flush left is dropped). */
static void finish_file(bd_output *o, int i) {
  FILE **fp = stream(o, i), *f = fp ? *fp : NULL;
  if (!f) return;
  if (fflush(f)) note(o, i, f);
  note(o, i, f);
  int e = errno;
  if (fclose(f) && !o->werr) o->werr = errno ? errno : e ? e : EIO, o->wfile = i;
  *fp = NULL;
  if (!(o->werr && o->wfile == i)) return;
  char t[64];
  hidden(t, sizeof t, i, 't');
  bd_keep_complete_rows(o->dfd, t);
}

/* A copy of file i's complete rows so far, and then tail, under its final
 * name: written as .NAME.ckpt, synced, renamed.  0, or an errno. */
static int copy_complete(bd_output *o, int i, const char *tail) {
  char t[64], c[64];
  hidden(t, sizeof t, i, 't');
  hidden(c, sizeof c, i, 'c');
  int in = openat(o->dfd, t, O_RDONLY | O_NOFOLLOW | O_CLOEXEC);
  if (in < 0) return errno;
  off_t keep = complete_end(in), at = 0;
  int out = bd_create_at(o->dfd, c), e = out < 0 ? errno : 0;
  char buf[1 << 16];
  while (!e && at < keep) {
    size_t want = keep - at < (off_t)sizeof buf ? (size_t)(keep - at) : sizeof buf;
    ssize_t n = pread(in, buf, want, at);
    if (n <= 0) { e = n < 0 ? errno : EIO; break; }
    for (ssize_t w = 0; w < n && !e;) {
      ssize_t k = write(out, buf + w, (size_t)(n - w));
      if (k < 0) e = errno;
      else w += k;
    }
    at += n;
  }
  size_t tl = tail ? strlen(tail) : 0;
  if (!e && tl && write(out, tail, tl) != (ssize_t)tl) e = errno ? errno : EIO;
  if (!e && fsync(out)) e = errno;
  close(in);
  if (out >= 0 && close(out) && !e) e = errno;
  if (!e && renameat(o->dfd, c, o->dfd, fname[i])) e = errno;
  if (e && out >= 0) unlinkat(o->dfd, c, 0);
  return e;
}

static void jnum(FILE *f, const char *key, double v, int comma) {
  if (isfinite(v)) fprintf(f, "  \"%s\": %.12g%s\n", key, v, comma ? "," : "");
  else fprintf(f, "  \"%s\": null%s\n", key, comma ? "," : "");
}

void bd_out_jstr(FILE *f, const char *s) {
  fputc('"', f);
  for (; *s; s++) {
    if (*s == '"' || *s == '\\') fprintf(f, "\\%c", *s);
    else if ((unsigned char)*s < 0x20) fprintf(f, "\\u%04x", *s);
    else fputc(*s, f);
  }
  fputc('"', f);
}

static void summary_body(FILE *s, const bd_model *m, const bd_run_result *r, const char *exitv, const char *reason) {
  fprintf(s, "{\n  \"case\": ");
  bd_out_jstr(s, m->name);
  fprintf(s, ",\n  \"boomdyn_version\": \"%s\",\n  \"exit\": \"%s\",\n  \"reason\": ", BD_VERSION, exitv);
  bd_out_jstr(s, reason);
  fprintf(s, ",\n  \"method\": \"%s\",\n  \"solver\": \"%s\",\n", r->method_modal ? "modal" : r->method_dense ? "dense" : "ordern",
          bd_solver_name(m->run.solver));
  jnum(s, "t_start", r->segments ? r->t_begin : m->t_run, 1);
  jnum(s, "t_end", m->t_end, 1);
  jnum(s, "t_reached", r->t_reached, 1);
  if (r->segments > 1) fprintf(s, "  \"segments\": %d,\n", r->segments); /* a continued run (segments.csv) */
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
  if (m->deploying && !m->feedback) /* how the prescribed deployment really ends (bd_deploy_setup) */
    fprintf(s, "  \"deployment\": {\"t_start\": %.12g, \"start_rate\": %.12g, \"t_stop\": %.12g, "
               "\"end_length\": %.12g, \"stop_rate\": %.12g, \"final_length\": %.12g},\n",
            m->t_start, fabs(m->ld_start), m->t_stop, m->l_stop, fabs(m->ld_stop), m->dep.final_length);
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
  if (m->nbase) /* a free base (docs/theory.md 13.5) */
    /* the first row's momenta, the scales and largest deviations %.17g: a
     * continued run (continue.c) goes on with them exactly */
    fprintf(s, "  \"free_base\": {\"spin_rpm_initial\": %.17g, \"spin_rpm_final\": %.12g, \"angle_final\": %.12g, "
               "\"angmom_initial\": [%.17g, %.17g, %.17g], \"angmom_drift_rel\": %.6g, "
               "\"momentum_initial\": [%.17g, %.17g, %.17g], \"momentum_drift_rel\": %.6g, "
               "\"event_max_dv\": %.17g, \"event_max_dw\": %.17g, \"stop_dv\": %.17g, \"stop_dw\": %.17g, "
               "\"angmom_scale\": %.17g, \"angmom_dev\": %.17g, \"momentum_scale\": %.17g, \"momentum_dev\": %.17g},\n",
            r->fb_rpm0, r->fb_rpm1, r->fb_angle1, r->fb_H0[0], r->fb_H0[1], r->fb_H0[2], r->fb_hdrift, r->fb_p0[0],
            r->fb_p0[1], r->fb_p0[2], r->fb_pdrift, r->fb_event_dv, r->fb_event_dw,
            r->fb_stop_dv, r->fb_stop_dw, r->fb_hscale, r->fb_dh, r->fb_pscale, r->fb_dpm);
  if (m->controlled) { /* the control inputs (docs/theory.md 12) */
    static const char *lawn[] = {"none", "rate", "tension"};
    fprintf(s, "  \"control\": {\"deployment\": \"%s\", \"thruster\": %s, \"plugin\": ",
            m->feedback ? (m->ctl.plugin ? "plugin" : lawn[m->ctl.law]) : "prescribed", m->ctl.thruster ? "true" : "false");
    if (m->ctl.plugin) bd_out_jstr(s, m->ctl.plugin_symbol);
    else fprintf(s, "null");
    if (m->feedback && !m->ctl.plugin && m->ctl.law) /* the built-in laws' length command */
      fprintf(s, ",\n    \"target_length\": %.12g", m->ctl.target_length);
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
    bd_out_jstr(s, R->source);
    fprintf(s, ", ");
    if (isfinite(v)) fprintf(s, "\"computed\": %.12g, \"t\": %.12g, \"rel_diff\": %.6g", v, r->ref_t[i], rel);
    else fprintf(s, "\"computed\": null, \"t\": null, \"rel_diff\": null");
    if (R->band > 0 && isfinite(rel)) fprintf(s, ", \"band\": %.6g, \"within\": %s}", R->band, fabs(rel) <= R->band ? "true" : "false");
    else if (R->band > 0) fprintf(s, ", \"band\": %.6g, \"within\": null}", R->band);
    else fprintf(s, "}");
  }
  fprintf(s, "%s],\n", m->nref ? "\n  " : "");
  fprintf(s, "  \"warnings\": [");
  int nw = 0;
  if (m->warning[0]) bd_out_jstr(s, m->warning), nw++; /* the forced solver (bd_model_compile) */
  if (m->dep_warning[0]) fprintf(s, "%s", nw ? ", " : ""), bd_out_jstr(s, m->dep_warning), nw++; /* bd_deploy_setup */
  for (int i = 0; i < r->nwarn; i++) {
    fprintf(s, "%s", i || nw ? ", " : "");
    bd_out_jstr(s, r->warn[i]);
  }
  fprintf(s, "]\n");
  fprintf(s, "}\n");
}

/* summary.json through .summary.json.tmp and a rename (never truncated): 0,
 * or -1 with the failure in werr (a write) or err (the file not made) */
static int write_summary(bd_output *o, const bd_model *m, const bd_run_result *r, const char *exitv,
                         const char *reason, char *err, size_t errlen) {
  char t[64];
  hidden(t, sizeof t, BD_OUT_SUM, 't');
  FILE *s = open_tmp(o, BD_OUT_SUM, err, errlen);
  if (!s) return -1;
  summary_body(s, m, r, exitv, reason);
  int bad = fflush(s) || ferror(s) || fsync(fileno(s)), e = errno;
  if (fclose(s) || bad) {
    if (!o->werr) o->werr = bad ? (e ? e : EIO) : (errno ? errno : EIO), o->wfile = BD_OUT_SUM;
    unlinkat(o->dfd, t, 0); /* no truncated summary */
    return -1;
  }
  if (renameat(o->dfd, t, o->dfd, fname[BD_OUT_SUM])) {
    if (!o->werr) o->werr = errno ? errno : EIO, o->wfile = BD_OUT_SUM;
    unlinkat(o->dfd, t, 0);
    return -1;
  }
  o->used[BD_OUT_SUM] = 0;
  return 0;
}

int bd_output_checkpoint(bd_output *o, const bd_model *m, const bd_run_result *r, char *err, size_t errlen) {
  if (bd_output_failed(o, err, errlen)) return -1;
  for (int i = 0; i < BD_NOUT; i++) {
    FILE **fp = stream(o, i);
    if (!fp || !*fp) continue;
    if (fflush(*fp)) { note(o, i, *fp); break; }
    int e = copy_complete(o, i, i == BD_OUT_PVD ? bd_vtk_pvd_end : i == BD_OUT_SHP && !o->wrote_worst ? o->oldworst : NULL);
    if (e) { o->werr = e, o->wfile = i; break; }
  }
  if (!o->werr) {
    char reason[256];
    snprintf(reason, sizeof reason, "running: the files hold the rows up to t = %.9g s (a checkpoint)", r->t_reached);
    write_summary(o, m, r, "running", reason, err, errlen);
  }
  if (!o->werr && fsync(o->dfd) && errno != EINVAL) o->werr = errno, o->wfile = BD_OUT_SUM;
  if (o->werr) { bd_output_failed(o, err, errlen); return -1; }
  return 0;
}

static void release(bd_output *o) {
  free(o->hz); free(o->pos); free(o->vtkbuf); free(o->oldworst);
  o->hz = o->pos = o->vtkbuf = NULL;
  o->oldworst = NULL;
  if (o->vfd >= 0) close(o->vfd);
  if (o->own_dfd && o->dfd >= 0) close(o->dfd);
  o->vfd = o->dfd = -1;
}

int bd_output_close_data(bd_output *o) {
  if (o->data_closed) return o->data_rc;
  o->data_closed = 1;
  /* a write that fails while they are flushed is a failed run, and
   * summary.json must say so */
  if (o->pvd) fputs(bd_vtk_pvd_end, o->pvd);
  if (o->shp && o->oldworst && !o->wrote_worst) fputs(o->oldworst, o->shp); /* the earlier segment's was worse */
  for (int i = 0; i < BD_NOUT; i++) finish_file(o, i);
  /* into place: the data files (complete rows) even after a failed write;
   * before the summary, so that the checkpoint copies they replace free
   * their space for it on a full disk */
  for (int i = 0; i < BD_NOUT; i++) {
    if (!o->used[i] || i == BD_OUT_SUM) continue;
    char t[64];
    hidden(t, sizeof t, i, 't');
    if (renameat(o->dfd, t, o->dfd, fname[i])) {
      if (!o->data_rc && !o->werr)
        snprintf(o->data_err, sizeof o->data_err, "%s/%s: cannot rename: %s", o->dir, fname[i], strerror(errno));
      unlinkat(o->dfd, t, 0);
      o->data_rc = -1;
    }
    o->used[i] = 0;
  }
  return o->data_rc;
}

int bd_output_close(bd_output *o, const bd_model *m, const bd_run_result *r, char *err, size_t errlen) {
  int rc = bd_output_close_data(o);
  if (rc && o->data_err[0]) snprintf(err, errlen, "%s", o->data_err);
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
  int keep = o->werr, kf = o->wfile; /* the run's own first failure, if any */
  if (write_summary(o, m, r, exitv, reason, err, errlen)) {
    /* a full disk: the checkpoint's "running" summary must not outlive the
     * run; removed, its space may take the final one */
    unlinkat(o->dfd, fname[BD_OUT_SUM], 0);
    o->werr = 0;
    if (write_summary(o, m, r, exitv, reason, err, errlen) && !keep && !o->werr) rc = -1;
    if (keep) o->werr = keep, o->wfile = kf;
  }
  if (o->werr) {
    bd_output_failed(o, err, errlen);
    rc = -1;
  }
  release(o);
  return rc;
}

void bd_output_abort(bd_output *o) {
  for (int i = 0; i < BD_NOUT; i++) {
    FILE **fp = stream(o, i);
    if (fp && *fp) fclose(*fp), *fp = NULL;
  }
  for (int i = 0; i < BD_NOUT; i++)
    if (o->used[i] && o->dfd >= 0) {
      char t[64];
      hidden(t, sizeof t, i, 't');
      unlinkat(o->dfd, t, 0);
      o->used[i] = 0;
    }
  release(o);
}
