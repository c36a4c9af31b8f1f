/* Faults through the library: a stop request ends bd_run after the
 * current step with its files written and the status BD_RUN_INTERRUPTED; the
 * output folder's lock refuses a second claim and names the holder; a claim
 * removes an earlier run's files and nothing else.  Run from the repository
 * root (make unit). */
#include "boomdyn.h"

#include <check.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

static char tmpdir[64];

static bd_model *load(const char *path, const char *const *sets, int nsets) {
  bd_spec s;
  char err[512];
  ck_assert_msg(bd_case_read_set(path, sets, nsets, &s, err, sizeof err) == 0, "%s", err);
  bd_model *m = bd_model_compile(&s, err, sizeof err);
  bd_spec_free(&s);
  ck_assert_msg(m != NULL, "%s", err);
  return m;
}

static int exists(const char *dir, const char *name) {
  char p[512];
  struct stat st;
  snprintf(p, sizeof p, "%s/%s", dir, name);
  return stat(p, &st) == 0;
}

static void slurp(const char *dir, const char *name, char *buf, size_t len) {
  char p[512];
  snprintf(p, sizeof p, "%s/%s", dir, name);
  FILE *f = fopen(p, "r");
  ck_assert_msg(f != NULL, "%s missing", p);
  size_t n = fread(buf, 1, len - 1, f);
  buf[n] = 0;
  fclose(f);
}

/* the stop request, raised from inside the run after a number of rows */
typedef struct {
  volatile sig_atomic_t *stop;
  int rows, at;
  double t_last;
} stopper;

static void on_row(void *ctx, const bd_obs *ob, const double *y) {
  stopper *st = ctx;
  (void)y;
  st->rows++;
  st->t_last = ob->t;
  if (st->rows == st->at) *st->stop = SIGTERM;
}

START_TEST(test_stop_request) {
  const char *sets[] = {"run.t_end=1000"};
  bd_model *m = load("cases/chain20_release.yaml", sets, 1);
  volatile sig_atomic_t flag = 0;
  stopper st = {&flag, 0, 5, 0};
  char dir[128], buf[4096];
  snprintf(dir, sizeof dir, "%s/stop", tmpdir);
  bd_run_opts o;
  memset(&o, 0, sizeof o);
  o.outdir = dir;
  o.on_row = on_row;
  o.ctx = &st;
  o.stop = &flag;
  bd_run_result r;
  int rc = bd_run(m, &o, &r);
  ck_assert_int_eq(rc, BD_RUN_INTERRUPTED);
  ck_assert_int_eq(r.status, BD_RUN_INTERRUPTED);
  /* it stopped one step after the request: a row at the time reached, well before t_end */
  ck_assert_int_eq(st.rows, 6);
  ck_assert(r.t_reached == st.t_last);
  ck_assert(r.t_reached > 0.4 && r.t_reached < 0.5); /* rows every 0.1 s, the 5th at 0.4 s */
  slurp(dir, "summary.json", buf, sizeof buf);
  ck_assert_msg(strstr(buf, "\"exit\": \"interrupted\""), "%s", buf);
  ck_assert(!exists(dir, ".history.csv.tmp") && !exists(dir, ".summary.json.tmp"));
  slurp(dir, "history.csv", buf, sizeof buf);
  int lines = 0;
  for (char *p = buf; *p; p++) lines += *p == '\n';
  ck_assert_int_eq(lines, 7); /* header + 6 rows, the last one complete */
  ck_assert(buf[strlen(buf) - 1] == '\n');
  /* without a request the same run would go on: the flag is what stopped it */
  flag = 0;
  st.rows = 0, st.at = -1;
  const char *sets2[] = {"run.t_end=0.5"};
  bd_model *m2 = load("cases/chain20_release.yaml", sets2, 1);
  o.outdir = NULL;
  ck_assert_int_eq(bd_run(m2, &o, &r), 0);
  ck_assert_int_eq(st.rows, 6);
  bd_model_free(m2);
  bd_model_free(m);
}
END_TEST

START_TEST(test_outdir_lock) {
  char dir[128], err[1024], p[256], want[64];
  snprintf(dir, sizeof dir, "%s/lock", tmpdir);
  bd_outdir a, b;
  ck_assert_int_eq(bd_outdir_claim(dir, "cases/a.yaml", 0, &a, err, sizeof err), 0);
  /* an earlier run's files, and one of the user's */
  static const char *const earlier[] = {"history.csv", "summary.json", "shapes.csv", ".events.csv.tmp", "notes.txt"};
  for (size_t i = 0; i < sizeof earlier / sizeof earlier[0]; i++) {
    snprintf(p, sizeof p, "%s/%s", dir, earlier[i]);
    FILE *f = fopen(p, "w");
    ck_assert_ptr_nonnull(f);
    fputs("x\n", f);
    fclose(f);
  }
  /* held: a second claim (another open file description) is refused, naming the holder */
  ck_assert_int_eq(bd_outdir_claim(dir, "cases/b.yaml", 0, &b, err, sizeof err), 2);
  snprintf(want, sizeof want, "(pid %ld, case cases/a.yaml, since ", (long)getpid());
  ck_assert_msg(strstr(err, "is in use by another run") && strstr(err, want), "%s", err);
  ck_assert(exists(dir, "history.csv")); /* the refused claim removed nothing */
  bd_outdir_release(&a);
  ck_assert(!exists(dir, ".boomdyn.lock"));
  /* free again: the claim takes it and removes the earlier run's files only */
  ck_assert_msg(bd_outdir_claim(dir, "cases/b.yaml", 0, &b, err, sizeof err) == 0, "%s", err);
  ck_assert(!exists(dir, "history.csv") && !exists(dir, "summary.json") && !exists(dir, "shapes.csv") &&
            !exists(dir, ".events.csv.tmp"));
  ck_assert(exists(dir, "notes.txt"));
  bd_outdir_release(&b);
  /* a path too long is an error, not a shorter path */
  char lng[1200];
  memset(lng, 'a', sizeof lng - 1);
  lng[sizeof lng - 1] = 0;
  ck_assert_int_eq(bd_outdir_claim(lng, "x", 0, &a, err, sizeof err), 2);
  ck_assert_msg(strstr(err, "at most 1000 characters"), "%s", err);
}
END_TEST

int main(void) {
  snprintf(tmpdir, sizeof tmpdir, "%s", "/tmp/bd_faults_XXXXXX");
  if (!mkdtemp(tmpdir)) return EXIT_FAILURE;
  Suite *su = suite_create("faults");
  TCase *tc = tcase_create("library");
  tcase_add_test(tc, test_stop_request);
  tcase_add_test(tc, test_outdir_lock);
  tcase_set_timeout(tc, 60);
  suite_add_tcase(su, tc);
  SRunner *sr = srunner_create(su);
  srunner_run_all(sr, CK_NORMAL);
  int nf = srunner_ntests_failed(sr);
  srunner_free(sr);
  char cmd[128];
  snprintf(cmd, sizeof cmd, "rm -rf '%s'", tmpdir);
  if (system(cmd)) nf++;
  return nf == 0 ? EXIT_SUCCESS : EXIT_FAILURE;
}
