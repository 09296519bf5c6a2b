# tests/tests.mk - the Check test programs and `make check`.
# A part adds its program with `TEST_PROGS += tests/test_NAME` (source tests/test_NAME.c) and may
# set TEST_LIBS_test_NAME for extra libraries. Every program links the static library.
TEST_PROGS += tests/test_tea tests/test_stream tests/test_noise tests/test_cli tests/test_cli_io
TEST_PROGS += tests/test_dist tests/test_noise_sc
-include tests/io.mk
-include tests/python.mk

$(TEST_PROGS): tests/%: $(OBJDIR)/tests/%.o $(OBJDIR)/tests/tn_test.o $(STATIC_LIB)
	$(CC) $(ALL_LDFLAGS) -o $@ $< $(OBJDIR)/tests/tn_test.o $(STATIC_LIB) $(TEST_LIBS_$*) \
	    $(CHECK_LIBS) $(LIB_DEPLIBS)

$(OBJDIR)/tests/%.o: ALL_CFLAGS += $(CHECK_CFLAGS)

# Each program runs in turn; the run fails if any of them fails, after all have run.
check: all $(TEST_PROGS)
	@export LSAN_OPTIONS=suppressions=$(CURDIR)/tests/lsan.supp; \
	fail=0; for t in $(TEST_PROGS); do \
	    echo "== $$t"; TN_TEAGEN=$(CURDIR)/$(TEAGEN) TN_SRCDIR=$(CURDIR) ./$$t || fail=1; \
	done; \
	echo "== tests/public_api_test.sh"; \
	bash tests/public_api_test.sh $(CURDIR) $(CLI_OBJS) $(STATS_OBJS) \
	    $(patsubst %,$(OBJDIR)/%.o,$(STATS_PROGS)) || fail=1; \
	echo "== tests/deps_test.sh"; \
	bash tests/deps_test.sh $(CURDIR) || fail=1; \
	echo "== tests/man_test.sh"; \
	bash tests/man_test.sh $(CURDIR) $(CURDIR)/$(TEAGEN) || fail=1; \
	echo "== tests/install_test.sh"; \
	MAKEFLAGS= TN_WITH_OPENCL=$(WITH_OPENCL) TN_WITH_EMBREE=$(WITH_EMBREE) TN_SRCDIR=$(CURDIR) TN_CC_FLAGS="$(SANFLAGS)" bash tests/install_test.sh || fail=1; \
	echo "== MPI (cli/mpi.mk)"; \
	$(MAKE) --no-print-directory check-mpi-if-available || fail=1; \
	echo "== python (tests/python.mk)"; \
	$(MAKE) --no-print-directory check-python-if-available || fail=1; \
	if [ $$fail = 0 ]; then echo "make check: all test programs passed"; \
	else echo "make check: FAILED"; exit 1; fi

# The core suites cross-built for AArch64 and run under qemu (needs bash .ci/deps-arm64.sh).
.PHONY: check-arm64
check-arm64:
	bash tests/check_arm64.sh

# The avx512 variant's 16-lane code compiled for AVX2 and compared like the others, on a CPU
# without AVX-512 (tests/check_wide.sh).
.PHONY: check-wide
check-wide:
	bash tests/check_wide.sh

# Distributions: test_dist links the statistics it uses (stats/dist_*.c, pvalue.c); the objects
# come after the library on the link line, so the library is named again.
EXTRA_CFLAGS_tests_test_dist := -Istats
TEST_LIBS_test_dist = $(DIST_STATS_OBJS) $(OBJDIR)/stats/pvalue.o lib/libteanoise.a
tests/test_dist: $(DIST_STATS_OBJS) $(OBJDIR)/stats/pvalue.o
-include tests/fuzz/fuzz.mk
