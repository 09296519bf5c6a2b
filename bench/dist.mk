# bench/dist.mk - the distributions per core against numpy in the same run: `make bench-dist`
# (part of `make bench`; QUICK=1 fewer repetitions). Writes results/dist_bench.md.
DIST_BENCH := $(BUILD)/bench/dist_bench

$(DIST_BENCH): $(OBJDIR)/bench/dist_bench.o $(STATIC_LIB)
	@mkdir -p $(dir $@)
	$(CC) $(ALL_LDFLAGS) -o $@ $< $(STATIC_LIB) $(LIB_DEPLIBS)

.PHONY: bench-dist
bench-dist: $(DIST_BENCH)
	@mkdir -p results
	@set -o pipefail; $(DIST_BENCH) $(if $(filter 1,$(QUICK)),2,5) | tee results/dist_bench.md

bench: bench-dist

# The distribution kernels on one OpenCL device (a GPU when there is one) against the store and
# stream kernels, profiling events, every byte checked against the C core (docs/BENCHMARKS.md).
ifeq ($(WITH_OPENCL),1)
CL_DIST_BENCH := $(BUILD)/bench/cl_dist_bench
EXTRA_CFLAGS_bench_cl_dist_bench := -Icl
$(CL_DIST_BENCH): $(OBJDIR)/bench/cl_dist_bench.o $(STATIC_LIB)
	@mkdir -p $(dir $@)
	$(CC) $(ALL_LDFLAGS) -o $@ $< $(STATIC_LIB) $(LIB_DEPLIBS)
endif
