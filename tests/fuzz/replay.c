/* Runs a libFuzzer harness once on each file named on the command line (the
 * seed corpus, the fixtures found by fuzzing): the smoke test of `make unit`,
 * built with the ordinary compiler and, under SAN=1, its sanitizers. */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int main(int argc, char **argv) {
  int n = 0;
  for (int i = 1; i < argc; i++) {
    FILE *f = fopen(argv[i], "rb");
    if (!f) { fprintf(stderr, "replay: %s: cannot open\n", argv[i]); return 1; }
    static uint8_t buf[1 << 21];
    size_t len = fread(buf, 1, sizeof buf, f);
    fclose(f);
    LLVMFuzzerTestOneInput(buf, len);
    n++;
  }
  printf("replay: %d inputs, no crash\n", n);
  return 0;
}
