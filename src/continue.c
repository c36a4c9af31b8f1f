/* Continuing a run in its own folder (boomdyn continue; docs/user-guide.md, Outputs,
 * restart.yaml): what the earlier segments reached, read back from the folder's
 * summary.json and history.csv, for bd_run_opts.prior, and the record of the
 * segments, DIR/segments.csv.
 *
 * The folder is untrusted input: both files are read through its descriptor
 * without following links, at most BD_PRIOR_MAXBYTES of the summary, every
 * number by the case reader's number rule, and a value that is missing or
 * not a number refuses the continuation (exit 2) with the file and key. */
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "boomdyn.h"
#include "output.h"

#define BD_PRIOR_MAXBYTES (1 << 20)

/* the number (or null: NaN) after "key": at or after from; 0, or -1 */
static int jnum_at(const char *from, const char *key, double *x, const char **after) {
  char pat[80];
  snprintf(pat, sizeof pat, "\"%s\": ", key);
  const char *p = strstr(from, pat);
  if (!p) return -1;
  p += strlen(pat);
  if (!strncmp(p, "null", 4)) {
    *x = NAN;
    if (after) *after = p + 4;
    return 0;
  }
  size_t n = strspn(p, "+-0123456789.eE");
  if (!n || bd_parse_number(p, n, x)) return -1;
  if (after) *after = p + n;
  return 0;
}

typedef struct rd {
  const char *buf, *dir;
  char *err;
  size_t errlen;
  int bad;
} rd;

static double num(rd *r, const char *from, const char *key, int required) {
  double x = NAN;
  if (jnum_at(from ? from : r->buf, key, &x, NULL) && required && !r->bad) {
    snprintf(r->err, r->errlen, "%s/summary.json: %s: expected a number", r->dir, key);
    r->bad = 1;
  }
  return x;
}

/* "key": {"value": V, "t": T[, "length": L]} */
static void maxof(rd *r, const char *key, double *v, double *t, double *len) {
  char pat[80];
  snprintf(pat, sizeof pat, "\"%s\": {", key);
  const char *p = strstr(r->buf, pat);
  if (!p) {
    if (!r->bad) snprintf(r->err, r->errlen, "%s/summary.json: %s: missing", r->dir, key);
    r->bad = 1;
    return;
  }
  *v = num(r, p, "value", 1);
  *t = num(r, p, "t", 1);
  if (len) *len = num(r, p, "length", 1);
}

/* "key": [a, b, c] at or after from */
static void vec3(rd *r, const char *from, const char *key, double *v) {
  char pat[80];
  snprintf(pat, sizeof pat, "\"%s\": [", key);
  const char *p = strstr(from, pat);
  for (int i = 0; i < 3; i++) {
    size_t n = 0;
    if (p) {
      p += i ? 2 : strlen(pat);
      n = strspn(p, "+-0123456789.eE");
    }
    if (!p || !n || bd_parse_number(p, n, &v[i]) || p[n] != (i < 2 ? ',' : ']')) {
      if (!r->bad) snprintf(r->err, r->errlen, "%s/summary.json: %s: expected [x, y, z]", r->dir, key);
      r->bad = 1;
      return;
    }
    p += n;
  }
}

/* The folder's summary.json into p (maxima, energies, counts, references). */
static int read_summary(int dfd, const char *dir, const bd_model *m, bd_run_result *p, char *err, size_t errlen) {
  int fd = openat(dfd, "summary.json", O_RDONLY | O_NOFOLLOW | O_CLOEXEC);
  if (fd < 0) {
    snprintf(err, errlen, "%s/summary.json: cannot read it: %s (not a run's folder?)", dir, strerror(errno));
    return 2;
  }
  char *buf = malloc(BD_PRIOR_MAXBYTES + 1);
  if (!buf) { close(fd); snprintf(err, errlen, "out of memory"); return 1; }
  ssize_t n = read(fd, buf, BD_PRIOR_MAXBYTES);
  close(fd);
  if (n <= 0 || n == BD_PRIOR_MAXBYTES) {
    snprintf(err, errlen, "%s/summary.json: %s", dir, n <= 0 ? "empty or unreadable" : "larger than a summary");
    free(buf);
    return 2;
  }
  buf[n] = 0;
  rd r = {buf, dir, err, errlen, 0};
  static const char *const exits[] = {"completed", "failed", "", "interrupted", "running"};
  const char *e = strstr(buf, "\"exit\": \"");
  p->status = -1;
  for (int i = 0; e && i < 5; i++)
    if (exits[i][0] && !strncmp(e + 9, exits[i], strlen(exits[i])) && e[9 + strlen(exits[i])] == '"') p->status = i;
  if (p->status < 0) {
    snprintf(err, errlen, "%s/summary.json: exit: expected completed, failed, interrupted or running", dir);
    free(buf);
    return 2;
  }
  p->t_begin = num(&r, NULL, "t_start", 1);
  double seg = NAN;
  p->segments = jnum_at(buf, "segments", &seg, NULL) ? 1 : (int)seg;
  if (!(p->segments >= 1 && p->segments < 1000000)) p->segments = 1;
  maxof(&r, "max_tip_deflection", &p->max_tip_defl, &p->t_max_tip_defl, &p->len_max_tip_defl);
  maxof(&r, "max_root_moment", &p->max_root_moment, &p->t_max_root_moment, NULL);
  maxof(&r, "max_axial_force", &p->max_axial, &p->t_max_axial, NULL);
  maxof(&r, "max_base_force", &p->max_base_force, &p->t_max_base_force, NULL);
  maxof(&r, "max_base_moment", &p->max_base_moment, &p->t_max_base_moment, NULL);
  p->E0 = num(&r, NULL, "energy_initial", 1);
  p->energy_balance = num(&r, NULL, "energy_balance_rel", 1);
  p->energy_drift = num(&r, NULL, "energy_drift_rel", 0);
  p->jacobi_drift = num(&r, NULL, "jacobi_drift_rel", 0);
  p->max_remap_pos = num(&r, NULL, "max_remap_residual_pos", 0);
  p->max_remap_vel = num(&r, NULL, "max_remap_residual_vel", 0);
  static const char *const sk[] = {"steps", "rhs_evals", "lin_iters", "jac_evals", "prec_setups", "prec_solves",
                                   "nonlin_iters", "nonlin_conv_fails", "err_test_fails"};
  long *const sv[] = {&p->st.steps,       &p->st.rhs_evals,   &p->st.lin_iters,
                      &p->st.jac_evals,   &p->st.prec_setups, &p->st.prec_solves,
                      &p->st.nonlin_iters, &p->st.nonlin_fails, &p->st.err_fails};
  for (size_t i = 0; i < sizeof sk / sizeof sk[0]; i++) {
    double x = num(&r, NULL, sk[i], 1);
    *sv[i] = isfinite(x) ? (long)x : 0;
  }
  double x = num(&r, NULL, "reinits", 1);
  p->st.reinits = isfinite(x) ? (int)x : 0;
  x = num(&r, NULL, "extrusions", 1);
  p->st.extrusions = isfinite(x) ? (int)x : 0;
  x = num(&r, NULL, "retractions", 1);
  p->st.retractions = isfinite(x) ? (int)x : 0;
  for (int i = 0; i < BD_MAXREF; i++) p->ref_value[i] = p->ref_t[i] = NAN;
  const char *q = strstr(buf, "\"references\": [");
  for (int i = 0; q && i < m->nref; i++) { /* in the case's order: "computed": V (or null), "t": T */
    const char *a;
    if (jnum_at(q, "computed", &p->ref_value[i], &a)) break;
    if (isfinite(p->ref_value[i]) && jnum_at(a, "t", &p->ref_t[i], &a)) p->ref_value[i] = NAN;
    q = a;
  }
  const char *fb = m->nbase ? strstr(buf, "\"free_base\": {") : NULL;
  if (m->nbase && !fb && !r.bad) {
    snprintf(err, errlen, "%s/summary.json: free_base: missing (the run of another case?)", dir);
    r.bad = 1;
  }
  if (fb) { /* a free base: what the drifts and the event maxima count from */
    static const char *const vk[] = {"angmom_initial", "momentum_initial"};
    double *const vv[] = {p->fb_H0, p->fb_p0};
    for (int i = 0; i < 2; i++) vec3(&r, fb, vk[i], vv[i]);
    p->fb_rpm0 = num(&r, fb, "spin_rpm_initial", 1);
    p->fb_event_dv = num(&r, fb, "event_max_dv", 1);
    p->fb_event_dw = num(&r, fb, "event_max_dw", 1);
    p->fb_stop_dv = num(&r, fb, "stop_dv", 1);
    p->fb_stop_dw = num(&r, fb, "stop_dw", 1);
    p->fb_hscale = num(&r, fb, "angmom_scale", 1);
    p->fb_dh = num(&r, fb, "angmom_dev", 1);
    p->fb_pscale = num(&r, fb, "momentum_scale", 1);
    p->fb_dpm = num(&r, fb, "momentum_dev", 1);
  }
  p->min_length = p->max_length = NAN;
  if (m->controlled) {
    maxof(&r, "max_length_accel", &p->max_ldd, &p->t_max_ldd, NULL);
    maxof(&r, "max_thrust", &p->max_thrust, &p->t_max_thrust, NULL);
    p->min_length = num(&r, NULL, "min_length", 1);
    p->max_length = num(&r, NULL, "max_length", 1);
  }
  free(buf);
  return r.bad ? 2 : 0;
}

/* The integrals at the row of history.csv at t (the restart instant). */
static int read_row(int dfd, const char *dir, const bd_model *m, double t, bd_run_result *p, char *err,
                    size_t errlen) {
  int fd = openat(dfd, "history.csv", O_RDONLY | O_NOFOLLOW | O_CLOEXEC);
  FILE *f = fd < 0 ? NULL : fdopen(fd, "r");
  if (!f) {
    if (fd >= 0) close(fd);
    snprintf(err, errlen, "%s/history.csv: cannot read it: %s", dir, strerror(errno));
    return 2;
  }
  static const char *const want[] = {"work_in", "dissipated", "energy_jumps", "impulse"};
  int col[4] = {-1, -1, -1, -1}, found = 0;
  char *line = NULL;
  size_t cap = 0;
  ssize_t n = getline(&line, &cap, f);
  if (n > 0) {
    int k = 0;
    for (char *tok = strtok(line, ",\n"); tok; tok = strtok(NULL, ",\n"), k++)
      for (int i = 0; i < 4; i++)
        if (!strcmp(tok, want[i])) col[i] = k;
  }
  double v[4] = {0, 0, 0, 0};
  const double tol = 1e-10 * fmax(1.0, fabs(t));
  while ((n = getline(&line, &cap, f)) > 0) {
    if (line[n - 1] != '\n') break;
    char *end;
    double tr = strtod(line, &end);
    if (end == line || !(fabs(tr - t) <= tol)) continue;
    int k = 0;
    double got[4] = {NAN, NAN, NAN, NAN};
    for (char *c = line; c; c = strchr(c, ','), c = c ? c + 1 : NULL, k++)
      for (int i = 0; i < 4; i++)
        if (k == col[i]) {
          size_t len = strcspn(c, ",\n");
          if (!len || bd_parse_number(c, len, &got[i])) got[i] = NAN;
        }
    memcpy(v, got, sizeof v);
    found = 1;
  }
  free(line);
  fclose(f);
  if (!found) {
    snprintf(err, errlen, "%s/history.csv: no row at t = %.17g s, where restart.yaml starts (a restart.yaml of "
             "another run?)", dir, t);
    return 2;
  }
  for (int i = 0; i < 3; i++)
    if (col[i] < 0 || !isfinite(v[i])) {
      snprintf(err, errlen, "%s/history.csv: %s at t = %.17g s: expected a number", dir, want[i], t);
      return 2;
    }
  p->work_in = v[0];
  p->dissipated = v[1];
  p->energy_jumps = v[2];
  p->impulse = m->controlled && col[3] >= 0 && isfinite(v[3]) ? v[3] : 0;
  return 0;
}

int bd_run_prior_read(int dfd, const char *dir, const bd_model *m, bd_run_result *p, char *err, size_t errlen) {
  memset(p, 0, sizeof *p);
  int rc = read_summary(dfd, dir, m, p, err, errlen);
  if (!rc) rc = read_row(dfd, dir, m, m->t_run, p, err, errlen);
  p->t_reached = m->t_run;
  return rc;
}

int bd_segments_record(int dfd, const char *dir, const bd_run_result *prior, const bd_run_result *r,
                       const char *from, char *err, size_t errlen) {
  static const char head[] = "segment,t_start,t_end,exit,continued_utc,from\n";
  char when[32] = "";
  time_t now = time(NULL);
  struct tm tmv;
  if (gmtime_r(&now, &tmv)) strftime(when, sizeof when, "%Y-%m-%dT%H:%M:%SZ", &tmv);
  int out = bd_create_at(dfd, ".segments.csv.tmp");
  FILE *f = out < 0 ? NULL : fdopen(out, "w");
  if (!f) {
    if (out >= 0) close(out);
    snprintf(err, errlen, "%s/.segments.csv.tmp: cannot write: %s", dir, strerror(errno));
    return -1;
  }
  int fd = openat(dfd, "segments.csv", O_RDONLY | O_NOFOLLOW | O_CLOEXEC);
  FILE *in = fd < 0 ? NULL : fdopen(fd, "r");
  static const char *const ex[] = {"completed", "failed", "not started", "interrupted",
                                   "killed (went on from its checkpoint)"};
  int kept = 0;
  if (in) { /* the earlier segments' lines, each a complete row */
    char *line = NULL;
    size_t cap = 0;
    ssize_t n;
    while ((n = getline(&line, &cap, in)) > 0)
      if (line[n - 1] == '\n' && (kept || !strcmp(line, head))) fputs(line, f), kept++;
    free(line);
    fclose(in);
  } else if (fd >= 0) {
    close(fd);
  }
  if (!kept) { /* the first continuation: the first segment is the run it continues */
    fputs(head, f);
    fprintf(f, "1,%.12g,%.12g,%s,,\n", prior->t_begin, prior->t_reached,
            prior->status >= 0 && prior->status <= 4 ? ex[prior->status] : "?");
  }
  char fr[300];
  size_t k = 0;
  for (const char *c = from; *c && k + 1 < sizeof fr; c++) fr[k++] = *c == ',' || *c == '\n' || *c == '"' ? ' ' : *c;
  fr[k] = 0;
  fprintf(f, "%d,%.12g,%.12g,%s,%s,%s\n", r->segments, prior->t_reached, r->t_reached,
          r->status >= 0 && r->status <= 3 ? ex[r->status] : "?", when, fr);
  int bad = fflush(f) || ferror(f) || fsync(fileno(f));
  if (fclose(f) || bad || renameat(dfd, ".segments.csv.tmp", dfd, "segments.csv")) {
    snprintf(err, errlen, "%s/segments.csv: cannot write: %s", dir, strerror(errno ? errno : EIO));
    unlinkat(dfd, ".segments.csv.tmp", 0);
    return -1;
  }
  return 0;
}
