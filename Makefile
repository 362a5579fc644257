# Two commands on a fresh machine: `make demo` and `make test`.
BUILD_DIR ?= build
JOBS ?= $(shell nproc)
PYTHON := /usr/bin/python3

.PHONY: deps build test demo bench paper sanitize fuzz clean

deps:
	@bash deploy/install-deps.sh

build: deps
	@cmake -S . -B $(BUILD_DIR) -DCMAKE_BUILD_TYPE=Release >/dev/null
	@cmake --build $(BUILD_DIR) -j $(JOBS)

test: build
	cd $(BUILD_DIR) && ctest --output-on-failure -j $(JOBS)
	@if [ -d tests/python ]; then \
	  PYTHONPATH=client/python CRATER_BIN=$(CURDIR)/$(BUILD_DIR)/bin $(PYTHON) -m pytest -q tests/python; \
	fi

demo: build
	@bash deploy/demo.sh $(BUILD_DIR)

# Every figure also as one JSON line tagged with the commit; BENCH_JSON=F appends
# those lines to F, for comparing commits.
BENCH_COMMIT := $(shell git rev-parse --short HEAD 2>/dev/null)$(shell git diff --quiet HEAD 2>/dev/null || echo +dirty)
bench: build
	@status=0; for b in $(BUILD_DIR)/bin/bench_*; do echo "== $$b"; \
	  CRATER_COMMIT=$(BENCH_COMMIT) $$b > $(BUILD_DIR)/bench.out || status=1; cat $(BUILD_DIR)/bench.out; \
	  $(if $(BENCH_JSON),grep '^{' $(BUILD_DIR)/bench.out >> $(BENCH_JSON);) done; exit $$status

# The paper's evidence as campaigns on a local daemon (tests/paper/make_paper.py):
# docs/paper-reproduction.md at the default mesh (hours); QUICK=1 a coarse mesh in a
# few minutes into out/paper-quick (PAPER_OUT overrides either). Resumes when run again.
ifeq ($(QUICK),1)
PAPER_OUT ?= out/paper-quick
PAPER_FLAGS := --quick
else
PAPER_OUT ?= docs
PAPER_FLAGS :=
endif
paper: build
	CRATER_BIN=$(CURDIR)/$(BUILD_DIR)/bin $(PYTHON) tests/paper/make_paper.py $(PAPER_FLAGS) --out $(PAPER_OUT)
	$(PYTHON) tests/paper/check_paper.py $(PAPER_OUT)

# ASan+UBSan (build-asan) and TSan (build-tsan) builds and their tests;
# SANITIZE_SUBSET=all adds the long verification runs (tests/sanitize/run.sh).
sanitize: deps
	@JOBS=$(JOBS) bash tests/sanitize/run.sh

# Each libFuzzer harness of tests/fuzz for FUZZ_SECONDS (clang, build-fuzz).
FUZZ_SECONDS ?= 60
fuzz: deps
	@JOBS=$(JOBS) bash tests/fuzz/run.sh $(FUZZ_SECONDS)

clean:
	rm -rf $(BUILD_DIR) build-asan build-tsan build-fuzz
