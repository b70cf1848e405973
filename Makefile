# rotordyn quick start: `make run` and `make test` work on a fresh Debian 12 machine.
BUILD ?= build
OUT ?= out
JOBS ?= 2
CMAKE_FLAGS ?=
FULL ?=
# FULL=1: the fine paper reproduction (about 13x the revolutions of the default; README).
RUN_FLAGS = $(if $(FULL),--set sweep_step=5rad/s --set refine=1rad/s --set settle=150rev \
	--set record=50rev --set I_step=0.05A,)

.PHONY: all deps deps-test configure build run test sanitize fuzz bench install clean

all: build

deps:
	@./.ci/deps.sh

# Test-only tools (fuzzing compiler, Python, MPI, browser) come with `make test` only.
deps-test:
	@./.ci/deps.sh test

$(BUILD)/CMakeCache.txt:
	cmake -S . -B $(BUILD) $(CMAKE_FLAGS)

configure: deps $(BUILD)/CMakeCache.txt

build: configure
	cmake --build $(BUILD) -j$(JOBS)

# The reduced control study (docs/control.md; FULL=1: the netlist's 2000 rad/s^2, 40 evaluations, tol 1e-3).
CONTROL_FLAGS = $(if $(FULL),,--set rate=4000rad/s^2 --set evals=16 --set sched_tol=1e-2)

# The flagship example: the seed paper's MRD rotor, with out/paper/REPORT.md (README); its
# section 3 is the semi-active control study, run first into out/paper/control (its own REPORT.md).
run: build
	./$(BUILD)/rotordyn run examples/control/control_mrd.yaml -o $(OUT)/paper/control \
		--report examples/control/REPORT.template.md $(CONTROL_FLAGS)
	./$(BUILD)/rotordyn run examples/paper/rotor_mrd.yaml -o $(OUT)/paper \
		--report examples/paper/REPORT.template.md $(RUN_FLAGS)

# A build configured before `.ci/deps.sh test` installed Open MPI is configured
# again, so that the MPI tests run (RD_MPI=AUTO searches anew).
test: deps-test
	@if grep -q '^RD_MPI_ACTIVE:INTERNAL=OFF' $(BUILD)/CMakeCache.txt 2>/dev/null && \
	    grep -q '^RD_MPI:STRING=AUTO' $(BUILD)/CMakeCache.txt && command -v mpicc >/dev/null; then \
	    cmake -S . -B $(BUILD); fi
	$(MAKE) build
	ctest --test-dir $(BUILD) --output-on-failure -j$(JOBS)

# Tests again under AddressSanitizer + UndefinedBehaviorSanitizer, without the
# label `paper` (the paper-rotor acceptance test, ~90 s CPU in Release: ~15 min
# here; its code paths are the continuation and sweep tests'; docs/testing.md).
sanitize: deps-test
	cmake -S . -B $(BUILD)-asan -DRD_SANITIZE=ON -DCMAKE_BUILD_TYPE=Debug
	cmake --build $(BUILD)-asan -j$(JOBS)
	ctest --test-dir $(BUILD)-asan --output-on-failure -j$(JOBS) -LE paper

# libFuzzer on the netlist, fluid-file, fit-spec and CSV loaders (tests/fuzz,
# clang-14 from PKGS_TEST_FUZZ), FUZZ_TIME seconds each; .ci/run uses 15.
FUZZ_TIME ?= 300
fuzz: deps-test
	@if ! command -v clang-14 >/dev/null 2>&1; then \
		echo "fuzz: clang-14 is not installed (apt-get install clang-14 libclang-rt-14-dev): skipped"; \
		exit 0; fi; \
	CC=clang-14 CXX=clang++-14 cmake -S . -B $(BUILD)-fuzz -DRD_FUZZ=ON \
		-DCMAKE_BUILD_TYPE=RelWithDebInfo && \
	cmake --build $(BUILD)-fuzz -j$(JOBS) --target fuzz_all && \
	tests/fuzz/run.sh $(BUILD)-fuzz $(FUZZ_TIME)

bench: build
	./bench/run $(BUILD)

install: build
	cmake --install $(BUILD)

clean:
	rm -rf $(BUILD) $(BUILD)-asan $(BUILD)-fuzz
