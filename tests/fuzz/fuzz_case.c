/* libFuzzer harness for the case reader (`make fuzz`): the input is a case
 * file.  Every input must be accepted or refused with a one-line message;
 * an accepted one is compiled and checked (bd_model_validate) like `boomdyn
 * check` does; a case of several booms (beams:) goes to the tree's reader,
 * which compiles its booms.  The sanitizers (address, undefined) turn any memory error,
 * leak or undefined behaviour into a crash that libFuzzer keeps. */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "boomdyn.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

/* A chain, or a beam of at most 2000 links (10^6 are legal but slow to build). */
static int small(const bd_spec *s) {
  if (s->kind == BD_CHAIN) return 1;
  double l = s->deploy.law != BD_DEPLOY_NONE ? (s->deploy.start_length > s->deploy.final_length
                                                    ? s->deploy.start_length : s->deploy.final_length)
                                             : 0;
  return s->beam.links <= 2000 && l / s->beam.L <= 2000;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  bd_spec s;
  char err[1024];
  int rc = bd_case_read_buffer("fuzz.yaml", (const char *)data, size, NULL, 0, &s, err, sizeof err);
  if (rc != 0 && rc != 2) abort();
  if (rc == 2 && (!err[0] || strchr(err, '\n'))) abort(); /* one line, never empty */
  if (rc == 0) {
    /* a huge beam (up to 10^6 links) is legal but slow to build: keep the run rate up */
    if (small(&s)) {
      bd_model *m = bd_model_compile(&s, err, sizeof err);
      if (m) {
        if (m->nmax <= 4000) bd_model_validate(m, err, sizeof err, NULL);
        bd_model_free(m);
      }
    }
  }
  bd_spec_free(&s);
  if (rc == 2 && strstr(err, ": beams: a case of several booms")) { /* the tree's reader (casebeams.c) */
    static bd_case_tree ct;
    rc = bd_case_tree_read_buffer("fuzz.yaml", (const char *)data, size, NULL, 0, &ct, err, sizeof err);
    if (rc != 0 && rc != 2) abort();
    if (rc == 2 && (!err[0] || strchr(err, '\n'))) abort();
    if (rc == 0) bd_case_tree_free(&ct);
  }
  return 0;
}
