# stats/stats.mk - statistical quality checks: programs tn_stats (stream batteries, --stdin,
# --table), tn_spectrum (FFTW spectra, flatness), tn_aniso (every noise kind's anisotropy) and
# tn_figures (the paper's Figures 5-7), their self-test tests/test_stats, and the targets
#   make stats            the results table, spectra and controls into results/stats (~2-3 min)
#   make stats-dieharder  teagen raw | dieharder for chosen rounds and keys (long; see QUALITY.md)
#   make figures          docs/img/fig5_*, fig6_*, fig7_*, the spectrum profiles and kinds_*
#                         (every noise kind's spectrum and anisotropy)
STATS_SRCS := stats/pvalue.c stats/rngtests.c stats/gen.c stats/battery.c stats/opts.c \
              stats/table.c stats/spectrum.c stats/canvas.c stats/font.c stats/plot.c \
              stats/noisefig.c
# teagen's number parsers (cli/cli_util.c, library calls only), so both tools parse alike.
STATS_SRCS += cli/cli_util.c
STATS_OBJS := $(patsubst %.c,$(OBJDIR)/%.o,$(STATS_SRCS))
STATS_PROGS := stats/tn_stats stats/tn_spectrum stats/tn_figures stats/tn_aniso
STATS_OUT ?= results/stats

# Not part of `make` or `make install` (they need FFTW): `make stats-progs`, and make check
# builds them for its self-test.
.PHONY: stats-progs
stats-progs: $(STATS_PROGS)

# The static library by its name: $(STATIC_LIB) is defined after the fragments are read.
$(STATS_PROGS): stats/%: $(OBJDIR)/stats/%.o $(STATS_OBJS) lib/libteanoise.a
	$(CC) $(ALL_LDFLAGS) -o $@ $< $(STATS_OBJS) lib/libteanoise.a $(FFTW_LIBS) $(LIB_DEPLIBS)

TEST_PROGS += tests/test_stats
# The objects come after the library on the link line, so the library is named again.
TEST_LIBS_test_stats = $(STATS_OBJS) lib/libteanoise.a $(FFTW_LIBS)
tests/test_stats: $(STATS_OBJS) lib/libteanoise.a $(STATS_PROGS)

.PHONY: stats stats-dieharder figures
stats: $(STATS_PROGS) $(TEAGEN)
	bash stats/run_stats.sh $(STATS_OUT)

stats-dieharder: $(TEAGEN)
	bash stats/dieharder.sh $(STATS_OUT)

figures: stats/tn_figures
	@mkdir -p docs/img
	stats/tn_figures --out docs/img

EXTRA_CLEAN += $(STATS_PROGS)

# Distributions (stats/dist_*.c, tn_dist_*.c): tn_dist_stats (KS, Anderson-Darling, moments,
# tails, chi-square at 10^8 values) and tn_dist_accuracy (log, sqrt, sin, cos, normals against
# libm), run by `make stats-dist` (part of `make stats`); test_dist links the objects.
DIST_STATS_SRCS := stats/dist_tests.c stats/dist_accuracy.c
DIST_STATS_OBJS := $(patsubst %.c,$(OBJDIR)/%.o,$(DIST_STATS_SRCS))
DIST_STATS_PROGS := stats/tn_dist_stats stats/tn_dist_accuracy
$(DIST_STATS_PROGS): stats/%: $(OBJDIR)/stats/%.o $(DIST_STATS_OBJS) $(STATS_OBJS) lib/libteanoise.a
	$(CC) $(ALL_LDFLAGS) -o $@ $< $(DIST_STATS_OBJS) $(STATS_OBJS) lib/libteanoise.a $(FFTW_LIBS) $(LIB_DEPLIBS)
stats-progs: $(DIST_STATS_PROGS)
tests/test_stats: $(DIST_STATS_PROGS) # its usage cases run them too
.PHONY: stats-dist
stats-dist: $(DIST_STATS_PROGS)
	bash stats/run_dist_stats.sh $(STATS_OUT)
stats: stats-dist
EXTRA_CLEAN += $(DIST_STATS_PROGS)
