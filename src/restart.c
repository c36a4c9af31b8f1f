/* The state of a restart held beside its restart.yaml (README, Outputs):
 * DIR/restart_state.csv, for a chain too large to write as initial.q and
 * initial.u in the case file (whose reader caps its size and nodes).
 *
 *   # boomdyn restart state: t = T s, N = N
 *   q,u
 *   q_1,u_1          (N rows, tip first, %.17g: the state read back exactly)
 *
 * The case names it with `initial: {state_file: restart_state.csv}`.  Read
 * as untrusted input: a plain file name beside the case file, not a link,
 * at most BD_STATE_MAXBYTES, every number by the case reader's number rule,
 * the instant equal to the case's run.t_start. */
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "boomdyn.h"
#include "output.h"

int bd_state_write(int dfd, const char *dir, const char *name, double t, int N, const double *y, char *err,
                   size_t errlen) {
  char tmp[300];
  snprintf(tmp, sizeof tmp, ".%s.tmp", name);
  int fd = bd_create_at(dfd, tmp);
  FILE *f = fd < 0 ? NULL : fdopen(fd, "w");
  if (!f) {
    if (fd >= 0) close(fd);
    snprintf(err, errlen, "%s/%s: cannot write: %s", dir, tmp, strerror(errno));
    return -1;
  }
  fprintf(f, "# boomdyn restart state: t = %.17g s, N = %d\nq,u\n", t, N);
  for (int k = 0; k < N; k++) fprintf(f, "%.17g,%.17g\n", y[k], y[N + k]);
  int bad = fflush(f) || ferror(f) || fsync(fileno(f));
  if (fclose(f) || bad || renameat(dfd, tmp, dfd, name)) {
    snprintf(err, errlen, "%s/%s: cannot write: %s", dir, name, strerror(errno ? errno : EIO));
    unlinkat(dfd, tmp, 0);
    return -1;
  }
  return 0;
}

/* one number of the file at line k: the text up to the next ',' or '\n' */
static int field(const char **p, double *x) {
  size_t n = strcspn(*p, ",\n");
  if (!n || bd_parse_number(*p, n, x)) return -1;
  *p += n;
  return 0;
}

int bd_state_read(const char *case_path, const char *name, double t_start, double **q, double **u, int *n,
                  char *err, size_t errlen) {
  *q = *u = NULL;
  *n = 0;
  if (!*name || strchr(name, '/') || !strcmp(name, ".") || !strcmp(name, "..") || strlen(name) > 255) {
    snprintf(err, errlen, "expected the name of a file beside the case file (no '/'), got '%.80s'", name);
    return -1;
  }
  char path[4096];
  const char *slash = strrchr(case_path, '/');
  if (slash) snprintf(path, sizeof path, "%.*s/%s", (int)(slash - case_path), case_path, name);
  else snprintf(path, sizeof path, "%s", name);
  int fd = open(path, O_RDONLY | O_NOFOLLOW | O_CLOEXEC);
  struct stat st;
  if (fd < 0 || fstat(fd, &st) || !S_ISREG(st.st_mode) || st.st_size > BD_STATE_MAXBYTES) {
    snprintf(err, errlen, "%s: %s", path,
             fd < 0 ? (errno == ELOOP ? "a symbolic link: not followed" : strerror(errno))
             : !S_ISREG(st.st_mode) ? "not a plain file"
                                    : "larger than a restart state (BD_STATE_MAXBYTES)");
    if (fd >= 0) close(fd);
    return -1;
  }
  char *buf = malloc((size_t)st.st_size + 1);
  ssize_t got = buf ? read(fd, buf, (size_t)st.st_size) : -1;
  close(fd);
  if (got != (ssize_t)st.st_size) {
    snprintf(err, errlen, "%s: %s", path, buf ? "cannot read it" : "out of memory");
    free(buf);
    return -1;
  }
  buf[got] = 0;
  double t = NAN, dn = -1;
  const char *p = buf, *h = "# boomdyn restart state: t = ";
  int rc = -1;
  if (strncmp(p, h, strlen(h))) { snprintf(err, errlen, "%s:1: expected '%s...'", path, h); goto done; }
  p += strlen(h);
  size_t k = strcspn(p, " ");
  if (!k || bd_parse_number(p, k, &t)) { snprintf(err, errlen, "%s:1: t: expected a number", path); goto done; }
  p += k;
  if (strncmp(p, " s, N = ", 8)) { snprintf(err, errlen, "%s:1: expected ' s, N = '", path); goto done; }
  p += 8;
  k = strcspn(p, "\n");
  if (!k || bd_parse_number(p, k, &dn) || dn != floor(dn) || dn < 1 || dn > 4e6) {
    snprintf(err, errlen, "%s:1: N: expected a count from 1 to 4000000", path);
    goto done;
  }
  p += k;
  if (!(fabs(t - t_start) <= 1e-12 * fmax(1.0, fabs(t_start)))) {
    snprintf(err, errlen, "%s: the state is of t = %.17g s, the case starts at run.t_start = %.17g s (a state file "
             "of another restart?)", path, t, t_start);
    goto done;
  }
  if (strncmp(p, "\nq,u\n", 5)) { snprintf(err, errlen, "%s:2: expected the header 'q,u'", path); goto done; }
  p += 5;
  const int N = (int)dn;
  *q = malloc((size_t)N * sizeof(double));
  *u = malloc((size_t)N * sizeof(double));
  if (!*q || !*u) { snprintf(err, errlen, "out of memory"); goto done; }
  for (int i = 0; i < N; i++) {
    if (field(&p, &(*q)[i]) || *p++ != ',' || field(&p, &(*u)[i]) || *p++ != '\n') {
      snprintf(err, errlen, "%s:%d: expected two numbers 'q,u' (the row of hinge DOF %d of %d)", path, i + 3, i + 1,
               N);
      goto done;
    }
  }
  if (*p) { snprintf(err, errlen, "%s:%d: more rows than N = %d", path, N + 3, N); goto done; }
  *n = N;
  rc = 0;
done:
  free(buf);
  if (rc) {
    free(*q); free(*u);
    *q = *u = NULL;
  }
  return rc;
}
