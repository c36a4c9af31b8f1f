/* Shared by the case reader's unit tests (test_caseio.c, test_caseset.c):
 * the includes, reading a case that must read, a scratch directory for
 * written cases. */
#ifndef BD_CASEIO_UTIL_H
#define BD_CASEIO_UTIL_H
#include "boomdyn.h"
#include "testutil.h"

#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>
#include <yaml.h>

/* From the case reader (src/yamltree.c), not (yet) in boomdyn.h. */
int bd_case_load(const char *path, yaml_document_t *doc, char *err, size_t errlen);
yaml_node_t *bd_case_find(yaml_document_t *doc, const char *dotted);

#define ERRLEN 512
#define EPS 1e-15

static inline void read_ok(const char *path, bd_spec *s) {
  char err[ERRLEN] = "";
  int rc = bd_case_read(path, s, err, sizeof err);
  ck_assert_msg(rc == 0, "%s: status %d: %s", path, rc, err);
}

#define ck_close(a, b) ck_assert_msg(fabs((a) - (b)) <= EPS * (1 + fabs(b)), "%s = %.17g, want %.17g", #a, (double)(a), (double)(b))

/* A scratch directory made by main() (shared by the forked tests), removed at the end. */
static char tmpdir[64];
static const char *const tmpnames[] = {"wisp_case.yaml", "table.yaml", "spin.yml", "num.yaml",
                                       "dep.yaml", "bad.yaml", "noname.yaml", "asrun.yaml",
                                       "asrun2.yaml", "empty.yaml", "alias.yaml", "alias_run.yaml"};

static inline void write_case(const char *name, const char *text, char *path, size_t len) {
  ck_assert_msg(tmpdir[0], "no scratch directory");
  snprintf(path, len, "%s/%s", tmpdir, name);
  FILE *f = fopen(path, "w");
  ck_assert_ptr_nonnull(f);
  fputs(text, f);
  fclose(f);
}

/* the scratch directory: made before the tests, removed after them */
static inline void scratch_open(const char *name) {
  snprintf(tmpdir, sizeof tmpdir, "/tmp/bd_%s_XXXXXX", name);
  if (!mkdtemp(tmpdir)) tmpdir[0] = 0;
}
static inline void scratch_close(void) {
  char p[128];
  if (!tmpdir[0]) return;
  for (size_t i = 0; i < sizeof tmpnames / sizeof tmpnames[0]; i++) {
    snprintf(p, sizeof p, "%s/%s", tmpdir, tmpnames[i]);
    unlink(p);
  }
  rmdir(tmpdir);
}
#endif
