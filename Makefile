# The two set-up commands: `make demo` and `make test`. Both install missing Debian packages,
# configure and build in Release, then run.
BUILD ?= build
JOBS ?= $(shell nproc)
SAMPLE ?= data/ct-head.nii.gz
FATHOM = $(BUILD)/fathom

.PHONY: all deps configure build test demo bench clean

all: build

deps:
	@./scripts/install-deps.sh

configure: deps
	@cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release > $(BUILD).configure.log 2>&1 || (cat $(BUILD).configure.log; exit 1)

build: configure
	@cmake --build $(BUILD) -j $(JOBS)

test: build
	@cd $(BUILD) && ctest --output-on-failure -j $(JOBS) --timeout 900

demo: build
	./scripts/demo.sh $(FATHOM) $(SAMPLE) demo-output

# Benchmarks (not part of the tests): each compares with its peers in the same run and prints ratios.
bench: build
	$(BUILD)/bench/bench_engine
	$(BUILD)/bench/bench_serve
	./scripts/bench-first-image.sh
	./scripts/bench-ops.sh
	./scripts/bench-render.sh

clean:
	rm -rf $(BUILD) $(BUILD).configure.log
