# bench/bench.mk - `make bench` (QUICK=1 for a run under a minute): teagen's speed tables for the
# C core and every OpenCL device, then the fog renderer's Table 1. Results go to results/ (not
# committed): bench.txt (the tables), bench.csv (machine-readable), render_table1.md.
.PHONY: bench bench-core

bench-core: $(TEAGEN)
	@mkdir -p results
	@echo "== teagen bench$(if $(filter 1,$(QUICK)), --quick) (results/bench.txt, results/bench.csv)"
	@set -o pipefail; start=$$(date +%s); \
	./$(TEAGEN) bench $(if $(filter 1,$(QUICK)),--quick) --csv results/bench.csv | tee results/bench.txt; \
	echo "bench: core tables took $$(( $$(date +%s) - start )) s"

bench: bench-core
	@$(MAKE) --no-print-directory bench-render QUICK=$(QUICK)
-include bench/dist.mk
