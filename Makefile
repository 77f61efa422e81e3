# odibr: the commands of the README.
#   make demo   installs what is missing, builds, renders the embedded sample and evaluates it
#   make test   installs what is missing, builds and runs the test suite
#   make bench  builds and runs the quick benchmarks on the embedded sample (about a minute)
#   make bench-results  regenerates the reference results in bench/results/ (15-30 minutes)
BUILD ?= build
JOBS ?= $(shell nproc)

.PHONY: all deps configure build test demo bench bench-results format clean

all: build

deps:
	@./scripts/install-deps.sh

configure: deps
	@cmake -S . -B $(BUILD) -G Ninja -DCMAKE_BUILD_TYPE=Release > /dev/null

build: configure
	@cmake --build $(BUILD) -j $(JOBS)

test: build
	@ctest --test-dir $(BUILD) --output-on-failure -j $(JOBS)

demo: build
	@./scripts/demo.sh $(BUILD)

bench: configure
	@cmake --build $(BUILD) -j $(JOBS) --target odibr_bench odibr_render_bench
	@ODIBR_BENCH_LIGHTFIELD=data/classroom_front $(BUILD)/odibr_bench
	@$(BUILD)/odibr_render_bench table --lf data/classroom_front --repeats 2 \
	  --out $(BUILD)/bench-results

bench-results: configure
	@./bench/regenerate.sh $(BUILD)

format:
	@clang-format -i $$(git ls-files '*.cpp' '*.h')

clean:
	@rm -rf $(BUILD)
