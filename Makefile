# boomdyn: `make` builds build/libboomdyn.a and build/boomdyn.
# `make demo` / `make check` first install missing Debian packages (scripts/deps.sh).
# `make check SAN=1` builds with AddressSanitizer + UndefinedBehaviorSanitizer
# into build-san/ and runs the unit tests there.

CC      ?= cc
OPT     ?= -O2
CFLAGS  ?= $(OPT) -g
WARN     = -std=c11 -Wall -Wextra -Wpedantic
CPPFLAGS = -D_XOPEN_SOURCE=700 -Iinclude -I/usr/include/suitesparse

ifeq ($(SAN),1)
BUILD   ?= build-san
CFLAGS  += -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined
LDFLAGS += -fsanitize=address,undefined
else
BUILD   ?= build
endif

CHECK_LIBS := $(shell pkg-config --libs check 2>/dev/null || echo -lcheck -lsubunit -lrt -lm -lpthread)
LIBS = -lsundials_cvode -lsundials_arkode -lsundials_nvecserial -lsundials_sunlinsolspgmr \
       -lsundials_sunlinsoldense -lsundials_sunmatrixdense \
       -lsundials_sunlinsolklu -lsundials_sunmatrixsparse -lklu -lyaml \
       -llapacke -llapack -lblas -lm

LIB_SRC  = $(filter-out src/main.c src/cli_%.c,$(wildcard src/*.c))
CLI_SRC  = src/main.c $(wildcard src/cli_*.c)
LIB_OBJ  = $(patsubst src/%.c,$(BUILD)/obj/%.o,$(LIB_SRC))
TEST_SRC = $(wildcard tests/test_*.c)
TEST_BIN = $(patsubst tests/%.c,$(BUILD)/%,$(TEST_SRC))
BENCH_SRC = $(wildcard bench/*.c)

PREFIX  ?= /usr/local
DESTDIR ?=

.PHONY: all deps demo check unit regress bench fuzz clean install uninstall
PLUGINS = $(BUILD)/examples/libretrieval.so $(BUILD)/examples/libspinhold.so $(BUILD)/tests/libbad_controller.so \
          $(BUILD)/tests/libprobe_controller.so
all: $(BUILD)/boomdyn $(BUILD)/libboomdyn.a $(PLUGINS)

# user controllers (control.plugin): a sample, and failing ones for the tests
$(BUILD)/examples/libretrieval.so: examples/retrieval_controller.c include/boomdyn.h
	@mkdir -p $(dir $@)
	$(CC) $(CPPFLAGS) $(WARN) $(CFLAGS) -fPIC -shared $< -lm -o $@
$(BUILD)/examples/libspinhold.so: examples/spinhold_controller.c include/boomdyn.h
	@mkdir -p $(dir $@)
	$(CC) $(CPPFLAGS) $(WARN) $(CFLAGS) -fPIC -shared $< -lm -o $@
$(BUILD)/tests/libbad_controller.so: tests/plugins/bad_controller.c include/boomdyn.h
	@mkdir -p $(dir $@)
	$(CC) $(CPPFLAGS) $(WARN) $(CFLAGS) -fPIC -shared $< -lm -o $@
$(BUILD)/tests/libprobe_controller.so: tests/plugins/probe_controller.c include/boomdyn.h
	@mkdir -p $(dir $@)
	$(CC) $(CPPFLAGS) $(WARN) $(CFLAGS) -fPIC -shared $< -lm -o $@

$(BUILD)/obj/%.o: src/%.c include/boomdyn.h $(wildcard src/*.h)
	@mkdir -p $(dir $@)
	$(CC) $(CPPFLAGS) $(WARN) $(CFLAGS) -Isrc -c $< -o $@

# The run's inner loops at -O3: the order-n passes, the step-end observation
# and the serial vector operations (nvfast.c), their small fixed loops
# unrolled and vectorized.  No reassociation, so the results stay bit for bit
# those of -O2 (history.csv byte-identical); the converged retraction about
# 15% faster.
HOT_OBJ = $(addprefix $(BUILD)/obj/,nvfast.o ordern_planar.o ordern_axis.o ordern.o observe.o)
$(HOT_OBJ): CFLAGS += -O3

$(BUILD)/libboomdyn.a: $(LIB_OBJ)
	@mkdir -p $(dir $@)
	rm -f $@
	ar rcs $@ $^

$(BUILD)/boomdyn: $(CLI_SRC) src/cli.h $(BUILD)/libboomdyn.a
	$(CC) $(CPPFLAGS) $(WARN) $(CFLAGS) -Isrc $(CLI_SRC) $(BUILD)/libboomdyn.a $(LDFLAGS) $(LIBS) -o $@

$(BUILD)/test_%: tests/test_%.c $(wildcard tests/*.h) src/dense.c $(BUILD)/libboomdyn.a
	$(CC) $(CPPFLAGS) $(WARN) $(CFLAGS) -Isrc -Itests $< $(BUILD)/libboomdyn.a $(LDFLAGS) $(LIBS) $(CHECK_LIBS) -lquadmath -o $@

# count allocations inside the library while the right-hand side runs
$(BUILD)/test_alloc: LDFLAGS += -Wl,--wrap=malloc -Wl,--wrap=calloc -Wl,--wrap=realloc

deps:
	./scripts/deps.sh

demo: deps
	$(MAKE) all
	./scripts/demo.sh $(BUILD)

# Unit tests (Check), then the CTest regression suite; under SAN=1 the unit tests only.
# The sweep-on-Slurm regression test starts a single-node Slurm of its own:
# `make check` also installs Debian's slurm-wlm and munge for it.
check: deps
	./scripts/deps.sh slurm-wlm munge
	$(MAKE) unit
ifneq ($(SAN),1)
	$(MAKE) regress
endif

# the fuzz harnesses' smoke test: each seed and fixture once, no crash
REPLAY_BIN = $(BUILD)/replay_case $(BUILD)/replay_set
unit: all $(TEST_BIN) $(REPLAY_BIN)
	@set -e; for t in $(TEST_BIN); do echo "== $$t"; BD_BIN=$(BUILD)/boomdyn $$t; done
	$(BUILD)/replay_case cases/*.yaml tests/bad/*.yaml
	$(BUILD)/replay_set tests/fuzz/set_seeds/*

$(BUILD)/replay_%: tests/fuzz/fuzz_%.c tests/fuzz/replay.c $(BUILD)/libboomdyn.a
	$(CC) $(CPPFLAGS) $(WARN) $(CFLAGS) tests/fuzz/replay.c $< $(BUILD)/libboomdyn.a $(LDFLAGS) $(LIBS) -o $@

regress: all
	cd tests && BD_BIN=$(abspath $(BUILD)/boomdyn) ctest --output-on-failure

# Benchmarks: timings measured side by side in one run, never pass/fail.
# MuJoCo (Debian's libmujoco-dev) is needed by the benchmark only.
bench: all
	./scripts/deps.sh libmujoco-dev
	$(MAKE) $(BUILD)/bench_rhs $(BUILD)/bench_mujoco $(BUILD)/bench_runs $(BUILD)/bench_solvers $(BUILD)/bench_large
	$(BUILD)/bench_rhs
	$(BUILD)/bench_mujoco
	$(BUILD)/bench_runs
	./bench/workprec.sh $(BUILD)
	$(BUILD)/bench_large
	./bench/timeacc.sh $(BUILD)

$(BUILD)/bench_mujoco: bench/bench_mujoco.c $(BUILD)/libboomdyn.a
	$(CC) $(CPPFLAGS) $(WARN) $(CFLAGS) -Isrc $< $(BUILD)/libboomdyn.a $(LDFLAGS) $(LIBS) -lmujoco -o $@

# ARKStep experiments: the only program that links ARKODE
$(BUILD)/bench_solvers: bench/bench_solvers.c $(BUILD)/libboomdyn.a
	$(CC) $(CPPFLAGS) $(WARN) $(CFLAGS) -Isrc $< $(BUILD)/libboomdyn.a $(LDFLAGS) $(LIBS) -o $@

$(BUILD)/bench_%: bench/bench_%.c $(BUILD)/libboomdyn.a
	$(CC) $(CPPFLAGS) $(WARN) $(CFLAGS) -Isrc $< $(BUILD)/libboomdyn.a $(LDFLAGS) $(LIBS) -o $@

# Fuzzing (libFuzzer, clang 14; Debian's clang and libclang-rt-14-dev, for
# `make fuzz` only): the case reader and the override parser, each for
# FUZZ_SECONDS, seeded from cases/, tests/bad/ and tests/fuzz/set_seeds/, the
# corpora kept in build-fuzz/.  A crash stops it and leaves
# build-fuzz/crash-* (make it a fixture in tests/bad/).
FUZZ_SECONDS ?= 300
FUZZ_CC ?= clang
FUZZ_DIR = build-fuzz
FUZZ_SAN = -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer
FUZZ_OBJ = $(patsubst src/%.c,$(FUZZ_DIR)/obj/%.o,$(LIB_SRC))

$(FUZZ_DIR)/obj/%.o: src/%.c include/boomdyn.h $(wildcard src/*.h)
	@mkdir -p $(dir $@)
	$(FUZZ_CC) $(CPPFLAGS) $(WARN) -O1 -g $(FUZZ_SAN) -fsanitize=fuzzer-no-link -Isrc -c $< -o $@

$(FUZZ_DIR)/fuzz_%: tests/fuzz/fuzz_%.c $(FUZZ_OBJ)
	$(FUZZ_CC) $(CPPFLAGS) $(WARN) -O1 -g $(FUZZ_SAN) -fsanitize=fuzzer $< $(FUZZ_OBJ) $(LIBS) -o $@

fuzz:
	./scripts/deps.sh clang libclang-rt-14-dev
	$(MAKE) $(FUZZ_DIR)/fuzz_case $(FUZZ_DIR)/fuzz_set
	mkdir -p $(FUZZ_DIR)/corpus_case $(FUZZ_DIR)/corpus_set
	cp cases/*.yaml tests/bad/*.yaml $(FUZZ_DIR)/corpus_case/
	cp tests/fuzz/set_seeds/* $(FUZZ_DIR)/corpus_set/
	$(FUZZ_DIR)/fuzz_case -max_total_time=$$(( $(FUZZ_SECONDS) / 2 )) -max_len=8192 -timeout=10 -rss_limit_mb=2048 \
	  -dict=tests/fuzz/case.dict -artifact_prefix=$(FUZZ_DIR)/crash-case- -print_final_stats=1 $(FUZZ_DIR)/corpus_case
	$(FUZZ_DIR)/fuzz_set -max_total_time=$$(( $(FUZZ_SECONDS) / 2 )) -max_len=4096 -timeout=10 -rss_limit_mb=2048 \
	  -dict=tests/fuzz/case.dict -artifact_prefix=$(FUZZ_DIR)/crash-set- -print_final_stats=1 $(FUZZ_DIR)/corpus_set

# make install PREFIX=...: the binary, the library, the header, the man page,
# the scripts `boomdyn plot` runs, and boomdyn.pc for pkg-config.
install: all
	install -d $(DESTDIR)$(PREFIX)/bin $(DESTDIR)$(PREFIX)/lib/pkgconfig $(DESTDIR)$(PREFIX)/include \
	  $(DESTDIR)$(PREFIX)/share/man/man1 $(DESTDIR)$(PREFIX)/share/boomdyn/scripts \
	  $(DESTDIR)$(PREFIX)/share/boomdyn/cases $(DESTDIR)$(PREFIX)/share/boomdyn/examples
	install -m 755 $(BUILD)/boomdyn $(DESTDIR)$(PREFIX)/bin/boomdyn
	install -m 644 $(BUILD)/libboomdyn.a $(DESTDIR)$(PREFIX)/lib/libboomdyn.a
	install -m 644 include/boomdyn.h $(DESTDIR)$(PREFIX)/include/boomdyn.h
	install -m 644 boomdyn.1 $(DESTDIR)$(PREFIX)/share/man/man1/boomdyn.1
	install -m 755 scripts/plot.sh scripts/converge scripts/fig3.sh scripts/sweep scripts/sweep.sbatch \
	  scripts/retrieval.sh $(DESTDIR)$(PREFIX)/share/boomdyn/scripts/
	install -m 644 scripts/bdlib.sh scripts/plot_tree.sh $(DESTDIR)$(PREFIX)/share/boomdyn/scripts/
	install -m 644 cases/*.yaml $(DESTDIR)$(PREFIX)/share/boomdyn/cases/
	install -m 644 examples/*.c $(DESTDIR)$(PREFIX)/share/boomdyn/examples/
	sed -e 's|@PREFIX@|$(PREFIX)|' -e 's|@VERSION@|$(shell sed -n 's/^#define BD_VERSION "\(.*\)"/\1/p' include/boomdyn.h)|' \
	  -e 's|@LIBS@|$(LIBS)|' boomdyn.pc.in > $(DESTDIR)$(PREFIX)/lib/pkgconfig/boomdyn.pc

uninstall:
	rm -f $(DESTDIR)$(PREFIX)/bin/boomdyn $(DESTDIR)$(PREFIX)/lib/libboomdyn.a \
	  $(DESTDIR)$(PREFIX)/include/boomdyn.h $(DESTDIR)$(PREFIX)/share/man/man1/boomdyn.1 \
	  $(DESTDIR)$(PREFIX)/lib/pkgconfig/boomdyn.pc
	rm -rf $(DESTDIR)$(PREFIX)/share/boomdyn

clean:
	rm -rf build build-san build-fuzz
