# Thin wrapper over CMake. `make demo` and `make test` are the two commands of the README.
BUILD ?= build
JOBS ?= $(shell nproc)
DEMO_CASE ?= examples/channel_T1.0_h0.5.yaml
# The hybrid channel for 6 s on 2 threads: a few minutes; the waves reach mid-tank.
DEMO_ARGS ?= --end-time 6 --threads 2
CMAKE_FLAGS ?=
# make sanitize: its own build folder, the unit and regression tests under ASan + UBSan.
SAN_BUILD ?= build-asan
SAN_LABELS ?= unit|regression
# make fuzz: minutes per libFuzzer harness (scripts/fuzz.sh, clang).
FUZZ_MINUTES ?= 2
DEPS := cmake g++ make libeigen3-dev libyaml-cpp-dev libfmt-dev libcli11-dev libgtest-dev \
        libgmock-dev libbenchmark-dev libhypre-dev libopenmpi-dev python3-numpy python3-matplotlib python3-yaml python3-scipy zlib1g-dev
FUZZ_DEPS := clang libomp-dev

.PHONY: deps build demo test sanitize fuzz bench validate clean

deps:
	@missing=""; for p in $(DEPS); do dpkg -s $$p >/dev/null 2>&1 || missing="$$missing $$p"; done; \
	if [ -n "$$missing" ]; then \
	  echo "installing:$$missing"; \
	  apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq $$missing; \
	fi

build: deps
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release $(CMAKE_FLAGS)
	cmake --build $(BUILD) -j $(JOBS)

demo: build
	$(BUILD)/hywave run $(DEMO_CASE) -o out/demo $(DEMO_ARGS)

test: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS) -LE heavy

# AddressSanitizer and UndefinedBehaviorSanitizer: any report fails its test (UB is not
# recovered from). tests/lsan.supp names the only leaks ignored: those of OpenMPI's start-up,
# which hypre's MPI initialisation triggers and the library cannot free; to attribute them,
# malloc stacks are unwound fully and OpenMPI keeps its plugins loaded until exit.
sanitize: deps
	cmake -S . -B $(SAN_BUILD) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DHYWAVE_SANITIZE=address,undefined $(CMAKE_FLAGS)
	cmake --build $(SAN_BUILD) -j $(JOBS)
	cd $(SAN_BUILD) && \
	  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:detect_stack_use_after_return=1:fast_unwind_on_malloc=0 \
	  OMPI_MCA_mca_base_component_disable_dlclose=1 \
	  LSAN_OPTIONS=suppressions=$(CURDIR)/tests/lsan.supp:print_suppressions=0 \
	  UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
	  ctest --output-on-failure -j $(JOBS) -L '$(SAN_LABELS)' -LE heavy

fuzz:
	@missing=""; for p in $(FUZZ_DEPS); do dpkg -s $$p >/dev/null 2>&1 || missing="$$missing $$p"; done; \
	if [ -n "$$missing" ]; then \
	  echo "installing:$$missing"; \
	  apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq $$missing; \
	fi
	$(MAKE) deps
	JOBS=$(JOBS) scripts/fuzz.sh $(FUZZ_MINUTES)

validate: build
	/usr/bin/python3 scripts/validate.py --build $(BUILD)

bench: deps
	@dpkg -s linux-perf >/dev/null 2>&1 || (apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq linux-perf)
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release -DHYWAVE_BUILD_BENCH=ON $(CMAKE_FLAGS)
	cmake --build $(BUILD) -j $(JOBS)
	/usr/bin/python3 scripts/bench.py --build $(BUILD)

clean:
	rm -rf $(BUILD)
