/* boomdyn command line (DESIGN.md section 5).  Exit status: 0 success, 1 a run
 * that failed, 2 bad input. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "boomdyn.h"

static void usage(FILE *f) {
  fprintf(f,
          "usage: boomdyn check CASE.yaml [--t T]\n"
          "       boomdyn accel CASE.yaml [--t T] [--method ordern|dense] < STATE\n"
          "       boomdyn --version\n"
          "STATE: 2N numbers q_1..q_N u_1..u_N (tip first); accel prints u'_1..u'_N.\n");
}

static int parse_time(const char *s, double *t) {
  char *end;
  errno = 0;
  *t = strtod(s, &end);
  return (end == s || *end || errno || !isfinite(*t)) ? 1 : 0;
}

typedef struct {
  const char *cmd, *file, *method;
  double t;
} cli;

static int parse_cli(int argc, char **argv, cli *c) {
  memset(c, 0, sizeof *c);
  c->method = "ordern";
  if (argc < 3) { usage(stderr); return 2; }
  c->cmd = argv[1];
  c->file = argv[2];
  for (int i = 3; i < argc; i++) {
    if (!strcmp(argv[i], "--t") && i + 1 < argc) {
      if (parse_time(argv[++i], &c->t)) {
        fprintf(stderr, "boomdyn: --t: expected a finite number, got '%s'\n", argv[i]);
        return 2;
      }
    } else if (!strcmp(argv[i], "--method") && i + 1 < argc && !strcmp(c->cmd, "accel")) {
      c->method = argv[++i];
      if (strcmp(c->method, "ordern") && strcmp(c->method, "dense")) {
        fprintf(stderr, "boomdyn: --method: expected ordern or dense, got '%s'\n", c->method);
        return 2;
      }
    } else {
      fprintf(stderr, "boomdyn: unknown or incomplete option '%s'\n", argv[i]);
      usage(stderr);
      return 2;
    }
  }
  return 0;
}

static bd_model *load(const char *file, char *err, size_t errlen) {
  bd_spec s;
  if (bd_case_read(file, &s, err, errlen)) { bd_spec_free(&s); return NULL; }
  char cerr[512];
  bd_model *m = bd_model_compile(&s, cerr, sizeof cerr);
  if (!m) snprintf(err, errlen, "%s: %s", file, cerr);
  bd_spec_free(&s);
  return m;
}

static int cmd_accel(const bd_model *m, const cli *c) {
  bd_instant in;
  bd_instant_fixed(m, c->t, &in);
  int N = in.N, rc = 0;
  double *y = malloc(2 * (size_t)N * sizeof(double)), *ud = malloc((size_t)N * sizeof(double));
  if (!y || !ud) { fprintf(stderr, "boomdyn: out of memory\n"); free(y); free(ud); return 1; }
  char tok[128];
  int cnt = 0;
  while (scanf("%127s", tok) == 1) {
    char *end;
    double v = strtod(tok, &end);
    if (*end || end == tok || !isfinite(v)) {
      fprintf(stderr, "boomdyn: stdin: value %d: expected a finite number, got '%s'\n", cnt + 1, tok);
      rc = 2;
      goto done;
    }
    if (cnt < 2 * N) y[cnt] = v;
    cnt++;
  }
  if (cnt != 2 * N) {
    fprintf(stderr, "boomdyn: stdin: expected 2N = %d numbers (q_1..q_N u_1..u_N) for N = %d, got %d\n",
            2 * N, N, cnt);
    rc = 2;
    goto done;
  }
  int bad;
  if (!strcmp(c->method, "dense")) {
    bd_dense *dw = bd_dense_alloc(N);
    bad = !dw || bd_dense_accel(m, dw, &in, y, y + N, ud);
    bd_dense_free(dw);
  } else {
    bd_work *ws = bd_work_alloc(N);
    bad = !ws || bd_ordern_accel(m, ws, &in, y, y + N, NULL, ud);
    bd_work_free(ws);
  }
  if (bad) {
    fprintf(stderr, "boomdyn: t = %.9g: singular mass matrix (a hinge axis passes through all outboard mass)\n", c->t);
    rc = 1;
    goto done;
  }
  for (int k = 0; k < N; k++) printf("%.17g\n", ud[k]);
done:
  free(y);
  free(ud);
  return rc;
}

int main(int argc, char **argv) {
  if (argc == 2 && (!strcmp(argv[1], "--version") || !strcmp(argv[1], "version"))) {
    printf("boomdyn %s\n", BD_VERSION);
    return 0;
  }
  if (argc == 2 && (!strcmp(argv[1], "--help") || !strcmp(argv[1], "-h"))) { usage(stdout); return 0; }
  cli c;
  int rc = parse_cli(argc, argv, &c);
  if (rc) return rc;
  if (strcmp(c.cmd, "check") && strcmp(c.cmd, "accel")) {
    fprintf(stderr, "boomdyn: unknown command '%s'\n", c.cmd);
    usage(stderr);
    return 2;
  }
  char err[1024];
  bd_model *m = load(c.file, err, sizeof err);
  if (!m) { fprintf(stderr, "boomdyn: %s\n", err); return 2; }
  if (!strcmp(c.cmd, "check")) {
    bd_instant in;
    bd_instant_fixed(m, c.t, &in);
    printf("%s: ok\n", c.file);
    bd_model_print(m, &in, stdout);
    rc = 0;
  } else {
    rc = cmd_accel(m, &c);
  }
  bd_model_free(m);
  return rc;
}
