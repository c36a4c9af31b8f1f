/* number.c: the case reader's one number rule (bd_parse_number, boomdyn.h).
 *
 * Every number of a case file and of a --set override goes through here:
 * decimal notation only, the whole text, finite and within double's range.
 * It knows nothing of YAML; casevalue.c applies it to plain scalars
 * (bd_node_number), and the key's sign rule and range (its entry in
 * caseschema.c) come after it. */
#include "boomdyn.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

int bd_parse_number(const char *text, size_t len, double *x) {
  char buf[BD_NUMBER_MAXLEN + 1], *end;
  if (!text || len == 0 || len > BD_NUMBER_MAXLEN) return -1;
  for (size_t i = 0; i < len; i++)
    if (!text[i] || !strchr("0123456789+-.eE", text[i])) return -1; /* no hex, inf, nan */
  memcpy(buf, text, len);
  buf[len] = 0;
  errno = 0;
  double d = strtod(buf, &end);
  if (end != buf + len) return -1;
  if (!isfinite(d) || errno == ERANGE) return -2;
  *x = d;
  return 0;
}
