# rotordyn quick start: `make run` and `make test` work on a fresh Debian 12 machine.
BUILD ?= build
OUT ?= out
JOBS ?= 2
CMAKE_FLAGS ?=
FULL ?=
RUN_FLAGS = $(if $(FULL),--set full=1,)

.PHONY: all deps configure build run test sanitize bench install clean

all: build

deps:
	@./.ci/deps.sh

$(BUILD)/CMakeCache.txt:
	cmake -S . -B $(BUILD) $(CMAKE_FLAGS)

configure: deps $(BUILD)/CMakeCache.txt

build: configure
	cmake --build $(BUILD) -j$(JOBS)

# The flagship example: the seed paper's rotor (see README).
run: build
	./$(BUILD)/rotordyn run examples/linear/paper_rotor_linear.yaml -o $(OUT)/paper_linear $(RUN_FLAGS)

test: build
	ctest --test-dir $(BUILD) --output-on-failure -j$(JOBS)

# Tests again under AddressSanitizer + UndefinedBehaviorSanitizer.
sanitize: deps
	cmake -S . -B $(BUILD)-asan -DRD_SANITIZE=ON -DCMAKE_BUILD_TYPE=Debug
	cmake --build $(BUILD)-asan -j$(JOBS)
	ctest --test-dir $(BUILD)-asan --output-on-failure -j$(JOBS)

bench: build
	./bench/run $(BUILD)

install: build
	cmake --install $(BUILD)

clean:
	rm -rf $(BUILD) $(BUILD)-asan
