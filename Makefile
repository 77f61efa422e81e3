# odibr: the commands of the README.
#   make demo   installs what is missing, builds, renders the embedded sample and evaluates it
#   make demo-video  the same for the embedded video sample, frame by frame along a pose trace
#   make test   installs what is missing, builds and runs the test suite
#   make test-asan  builds the test suite with AddressSanitizer + UndefinedBehaviorSanitizer
#                   (gcc) in build-asan/ and runs it
#   make test-tsan  builds the suite with ThreadSanitizer in build-tsan/ and runs the tests
#                   of the parallel code (TSAN_TESTS)
#   make fuzz   builds the libFuzzer targets (clang) in build-fuzz/ and runs each for
#               FUZZ_SECONDS (default 60)
#   make bench  builds and runs the quick benchmarks on the embedded sample (about a minute)
#   make bench-results  regenerates the reference results in bench/results/ (15-30 minutes)
BUILD ?= build
ASAN_BUILD ?= build-asan
TSAN_BUILD ?= build-tsan
FUZZ_BUILD ?= build-fuzz
FUZZ_SECONDS ?= 60
JOBS ?= $(shell nproc)
# Tests the sanitizer run leaves out (a ctest regular expression). The mpirun test is left out
# by default: LeakSanitizer reports Open MPI's own allocations (made in plugins it unloads
# before exit, so no suppression can name them).
ASAN_EXCLUDE ?= MpiRanks
# The tests ThreadSanitizer runs (a ctest regular expression): those of the code that runs in
# parallel over tiles, rows and pixels (surfels, both renderers, the gather, the scene cache,
# the view-dependent analysis, determinism).
TSAN_TESTS ?= Surfels|RayRenderer|Renderers|ForwardWarper|Gather|SceneCache|Determinism|HardCases/BothRenderers|ViewDependent
# Left out of it: the largest scenes (42 inputs of 256²), which run the same code for minutes.
TSAN_EXCLUDE ?= ThinStructures|Classroom

.PHONY: all deps configure configure-demo build test test-asan test-tsan fuzz demo demo-video bench bench-results format clean

all: build

deps:
	@./scripts/install-deps.sh

# Everything: the library, odibr, the tests, the benchmarks and the Python module.
configure: deps
	@cmake -S . -B $(BUILD) -G Ninja -DCMAKE_BUILD_TYPE=Release -DODIBR_BUILD_TESTS=ON \
	  -DODIBR_BUILD_BENCH=ON -DODIBR_BUILD_PYTHON=ON > /dev/null

# The demo needs the odibr binary alone: neither the packages of the tests, benchmarks and
# Python module (Blender among them) nor their configuration. `make test` turns them back on.
configure-demo:
	@./scripts/install-deps.sh demo
	@cmake -S . -B $(BUILD) -G Ninja -DCMAKE_BUILD_TYPE=Release -DODIBR_BUILD_TESTS=OFF \
	  -DODIBR_BUILD_BENCH=OFF -DODIBR_BUILD_PYTHON=OFF > /dev/null

build: configure
	@cmake --build $(BUILD) -j $(JOBS)

test: build
	@ctest --test-dir $(BUILD) --output-on-failure -j $(JOBS)

# -O1 with the sanitizers (CMakeLists.txt); benchmarks are left out.
test-asan: deps
	@cmake -S . -B $(ASAN_BUILD) -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DODIBR_SANITIZE=ON \
	  -DODIBR_BUILD_BENCH=OFF > /dev/null
	@cmake --build $(ASAN_BUILD) -j $(JOBS)
	@ctest --test-dir $(ASAN_BUILD) --output-on-failure -j $(JOBS) -E '$(ASAN_EXCLUDE)'

# Against oneTBB built with ThreadSanitizer too (scripts/tsan-tbb.sh says why).
test-tsan: deps
	@./scripts/tsan-tbb.sh $(CURDIR)/$(TSAN_BUILD)/tbb
	@cmake -S . -B $(TSAN_BUILD) -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DODIBR_TSAN=ON \
	  -DODIBR_BUILD_BENCH=OFF -DCMAKE_PREFIX_PATH=$(CURDIR)/$(TSAN_BUILD)/tbb > /dev/null
	@cmake --build $(TSAN_BUILD) -j $(JOBS) --target odibr odibr_tests
	@ctest --test-dir $(TSAN_BUILD) --output-on-failure -j $(JOBS) -R '$(TSAN_TESTS)' \
	  -E '$(TSAN_EXCLUDE)'

fuzz:
	@./scripts/install-deps.sh fuzz
	@CC=clang CXX=clang++ cmake -S . -B $(FUZZ_BUILD) -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
	  -DODIBR_FUZZ=ON -DODIBR_BUILD_TESTS=OFF -DODIBR_BUILD_BENCH=OFF > /dev/null
	@cmake --build $(FUZZ_BUILD) -j $(JOBS) --target odibr_fuzz_targets
	@./fuzz/run.sh $(FUZZ_BUILD) $(FUZZ_SECONDS)

demo: configure-demo
	@echo "odibr: building the odibr binary ($(BUILD)/odibr; make test builds the rest)"
	@cmake --build $(BUILD) -j $(JOBS) --target odibr
	@./scripts/demo.sh $(BUILD)

demo-video: configure-demo
	@echo "odibr: building the odibr binary ($(BUILD)/odibr; make test builds the rest)"
	@cmake --build $(BUILD) -j $(JOBS) --target odibr
	@./scripts/demo_video.sh $(BUILD)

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
	@rm -rf $(BUILD) $(ASAN_BUILD) $(TSAN_BUILD) $(FUZZ_BUILD)
