# Thin wrapper over CMake. `make demo` and `make test` are the two commands of the README.
BUILD ?= build
JOBS ?= $(shell nproc)
DEMO_CASE ?= examples/channel_T1.0_h0.5.yaml
# The hybrid channel for 6 s on 2 threads: a few minutes; the waves reach mid-tank.
DEMO_ARGS ?= --end-time 6 --threads 2
CMAKE_FLAGS ?=
DEPS := cmake g++ make libeigen3-dev libyaml-cpp-dev libfmt-dev libcli11-dev libgtest-dev \
        libgmock-dev libbenchmark-dev libhypre-dev libopenmpi-dev python3-numpy python3-matplotlib python3-yaml python3-scipy

.PHONY: deps build demo test bench validate clean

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

validate: build
	/usr/bin/python3 scripts/validate.py --build $(BUILD)

bench: deps
	@dpkg -s linux-perf >/dev/null 2>&1 || (apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq linux-perf)
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release -DHYWAVE_BUILD_BENCH=ON $(CMAKE_FLAGS)
	cmake --build $(BUILD) -j $(JOBS)
	/usr/bin/python3 scripts/bench.py --build $(BUILD)

clean:
	rm -rf $(BUILD)
