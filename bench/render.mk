# bench/render.mk - the fog renderer's Table 1: `make bench-render` (QUICK=1: a short path, a
# coarser reference). Writes results/render_table1.md. Included by lib/fog/fog.mk.
.PHONY: bench-render

ifeq ($(WITH_EMBREE),1)
RENDER_BENCH := $(BUILD)/bench/render_bench

$(RENDER_BENCH): $(OBJDIR)/bench/render_bench.o $(RENDER_STATIC_LIB) $(STATIC_LIB)
	@mkdir -p $(dir $@)
	$(CC) $(ALL_LDFLAGS) -o $@ $< $(RENDER_STATIC_LIB) $(STATIC_LIB) $(RENDER_DEPLIBS) $(LIB_DEPLIBS)

bench-render: $(RENDER_BENCH)
	@mkdir -p results
	$(RENDER_BENCH) $(if $(filter 1,$(QUICK)),--quick) | tee results/render_table1.md
else
bench-render:
	@echo "bench-render: skipped: built without Embree (WITH_EMBREE=0)"
endif
