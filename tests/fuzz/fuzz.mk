# tests/fuzz/fuzz.mk - `make fuzz`: libFuzzer harnesses (clang) for teagen's number, size and
# key parsers and tn_key_parse, each run for FUZZ_TIME seconds (default 60) from the corpus in
# tests/fuzz/corpus/NAME. New inputs go to build/fuzz/corpus-NAME, not into the repository; a
# failure leaves crash-* in the current folder (run build/fuzz/fuzz_NAME on it to see the
# message). Not part of `make check`.
FUZZ_CC ?= clang
FUZZ_TIME ?= 60
FUZZ_NAMES := numbers key
FUZZ_PROGS := $(patsubst %,$(BUILD)/fuzz/fuzz_%,$(FUZZ_NAMES))
# Only what the parsers need; built apart from the library, with clang's instrumentation.
FUZZ_SRCS := cli/cli_util.c lib/key_text.c lib/tea.c lib/status.c
FUZZ_CFLAGS := $(WARNFLAGS) -g -O1 -fsanitize=fuzzer,address,undefined \
               -fno-sanitize-recover=undefined -Iinclude -Ilib -Icli

.PHONY: fuzz
$(BUILD)/fuzz/fuzz_%: tests/fuzz/fuzz_%.c $(FUZZ_SRCS) include/teanoise.h cli/cli.h
	@mkdir -p $(dir $@)
	$(FUZZ_CC) $(FUZZ_CFLAGS) -o $@ $< $(FUZZ_SRCS) -lm -pthread

# -close_fd_mask=2: rejected keys print teagen's usage line; libFuzzer keeps its own output.
fuzz: $(FUZZ_PROGS)
	@for n in $(FUZZ_NAMES); do \
	    mkdir -p $(BUILD)/fuzz/corpus-$$n || exit 1; \
	    echo "== fuzz_$$n ($(FUZZ_TIME) s)"; \
	    $(BUILD)/fuzz/fuzz_$$n -max_total_time=$(FUZZ_TIME) -max_len=128 -close_fd_mask=2 \
	        -print_final_stats=1 $(BUILD)/fuzz/corpus-$$n tests/fuzz/corpus/$$n || exit 1; \
	done
