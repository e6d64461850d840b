# One-command entry points (Debian 12). `make demo` and `make test` install what is missing,
# configure, build and run.
BUILD   ?= build
JOBS    ?= $(shell nproc)
CMAKE_FLAGS ?=

# Debian packages the build, the tests and the demo need (clang, clang-format: the lint tests;
# chromium: the bridge console test, headless).
APT_PACKAGES := cmake g++ make pkg-config libeigen3-dev libyaml-cpp-dev libcli11-dev \
  libspdlog-dev libfmt-dev libgtest-dev libgmock-dev libbenchmark-dev libzstd-dev \
  libfastrtps-dev libfastcdr-dev fastddsgen fastdds-tools python3 python3-matplotlib \
  iproute2 procps faketime tcpdump docker-compose nlohmann-json3-dev cyclonedds-dev cyclonedds-tools \
  clang clang-format libboost-dev chromium

SUDO := $(shell [ "$$(id -u)" = 0 ] || echo sudo)

.PHONY: all deps configure build test demo bench paper deploy-check clean

all: build

deps:
	@missing=$$(for p in $(APT_PACKAGES); do \
	    dpkg-query -W -f='$${Status}\n' $$p 2>/dev/null | grep -q "install ok installed" || echo $$p; \
	  done); \
	if [ -n "$$missing" ]; then \
	  echo "Installing missing Debian packages:" $$missing; \
	  $(SUDO) apt-get update -qq && \
	  DEBIAN_FRONTEND=noninteractive $(SUDO) apt-get install -y -qq --no-install-recommends $$missing; \
	else echo "All Debian packages present."; fi
	@# Node.js runs the independent MCAP check (@mcap/core); Debian's nodejs/npm if none.
	@if ! command -v node >/dev/null 2>&1 || ! command -v npm >/dev/null 2>&1; then \
	  echo "Installing nodejs npm (independent MCAP verification)"; \
	  $(SUDO) apt-get update -qq && DEBIAN_FRONTEND=noninteractive $(SUDO) apt-get install -y -qq --no-install-recommends nodejs npm; fi
	@if [ ! -d tests/mcap/verify/node_modules/@mcap/core ]; then \
	  (cd tests/mcap/verify && npm ci --no-audit --no-fund --loglevel=error) || \
	  echo "warning: npm ci failed: the @mcap/core check will be skipped"; fi
	@# uuv_bridge: Foxglove's client + CDR decoder (tests/bridge/node), uPlot for the console.
	@for d in tests/bridge/node services/bridge/www; do \
	  [ -f $$d/node_modules/.package-lock.json ] || (cd $$d && npm ci --no-audit --no-fund --loglevel=error) || \
	  echo "warning: npm ci failed in $$d: the bridge tests are skipped / the console has no plot"; done

configure: deps
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=RelWithDebInfo $(CMAKE_FLAGS)

build: configure
	cmake --build $(BUILD) -j$(JOBS)

# ctest slots: 2 per core (cmake/UuvTestIsolation.cmake: a real-time stack takes 1, a CPU-bound
# test 3): a CPU-bound test runs beside one real-time stack, or four stacks run at once. Three
# per core was faster but loaded the real-time stacks enough to miss deadlines, and a deadline
# miss is what the controller's intermittent freeze follows. The 10 slowest tests are printed
# at the end, whatever the outcome.
TEST_SLOTS ?= $(shell echo $$((2 * $$(nproc))))
test: build
	@rc=0; ctest --test-dir $(BUILD) --output-on-failure -j$(TEST_SLOTS) --timeout 600 \
	  --output-junit $(abspath $(BUILD))/Testing/ctest.xml || rc=$$?; \
	python3 tools/slowest_tests.py $(BUILD)/Testing/ctest.xml -n 10; exit $$rc

# Only the security label (tests/security: rogue participants, capture, hot standby, ...);
# `make test` runs it too.
.PHONY: test-security
test-security: build
	ctest --test-dir $(BUILD) --output-on-failure -L security --timeout 900

paper: build
	$(BUILD)/bin/uuv_design paper

# What `make demo` runs (configs/launch/sim.yaml: the recorder and five services; uuv_plot,
# generated at configure time, calls uuv_bag) and the data files the programs read by default
# (uuv_share): only these are built, not the test targets.
DEMO_TARGETS := uuv_launch uuv_bag uuv_mission_planner uuv_trajectory_generator uuv_controller \
  uuv_thruster_driver uuv_plant_simulator uuv_share

# The whole stack with the simulator, the demo mission, a live status line and the per-leg
# table at the end.
demo: configure
	cmake --build $(BUILD) -j$(JOBS) --target $(DEMO_TARGETS)
	$(BUILD)/bin/uuv_launch configs/launch/sim.yaml
	@echo "recording: recordings/latest.mcap"
	@$(BUILD)/bin/uuv_bag info recordings/latest.mcap | head -8
	@$(BUILD)/bin/uuv_plot recordings/latest.mcap -o $(BUILD)/figures && echo "figures: $(BUILD)/figures/leg_*.png"

# The demo mission secured with DDS-Security (every service authenticates with its own
# identity, permissions from configs/security/policy.yaml, RTPS protection ENCRYPT), on the
# demo's domain. The keystore (never committed) is created on first use.
.PHONY: demo-secure
KEYSTORE ?= $(BUILD)/keystore
demo-secure: configure
	cmake --build $(BUILD) -j$(JOBS) --target $(DEMO_TARGETS)
	@[ -f $(KEYSTORE)/governance.p7s ] || { $(BUILD)/bin/uuv_keys init $(KEYSTORE) && $(BUILD)/bin/uuv_keys add $(KEYSTORE) --all; }
	$(BUILD)/bin/uuv_keys check $(KEYSTORE) >/dev/null
	UUV_SECURITY=$(abspath $(KEYSTORE)) $(BUILD)/bin/uuv_launch configs/launch/sim.yaml
	@echo "recording: recordings/latest.mcap (secured run)"

# The Release build the benchmarks and `make results` run (no tests).
.PHONY: bench-build
bench-build: deps
	cmake -S . -B $(BUILD)-bench -DCMAKE_BUILD_TYPE=Release -DUUV_BUILD_BENCH=ON -DUUV_BUILD_TESTS=OFF -DUUV_BUILD_DDS=ON $(CMAKE_FLAGS)
	cmake --build $(BUILD)-bench -j$(JOBS)

bench: bench-build
	$(BUILD)-bench/bin/bench_core --benchmark_color=false
	python3 bench/loop_bench.py --bin $(BUILD)-bench/bin --repo . --json $(BUILD)-bench/loop_bench.json
	python3 bench/record_bench.py --bin $(BUILD)-bench/bin --repo . --json $(BUILD)-bench/record_bench.json
	python3 bench/lockstep_bench.py --bin $(BUILD)-bench/bin --json $(BUILD)-bench/lockstep_bench.json
	$(BUILD)-bench/bin/bench_ident --benchmark_color=false
	python3 bench/secure_bench.py --bin $(BUILD)-bench/bin --repo . --json $(BUILD)-bench/secure_bench.json

# The results page (tools/results/results.py): measures the sections of the default set, or
# ONLY=paper,demo,... (`python3 tools/results/results.py --list`; soak, secure and faults are
# slow and run only when named), on the Release build, and writes docs/results.json (the data,
# committed), docs/results.md, docs/figures/*.png and the marker blocks of README.md and
# docs/*.md. A subset keeps the other sections. NETNS=NAME runs every measurement in that
# network namespace (ip netns exec: isolated from other DDS traffic on a shared machine);
# GENERATOR_BEFORE=DIR/bin compares the generator's CPU with another build (described on the page
# by GENERATOR_BEFORE_LABEL, e.g. its commit).
.PHONY: results results-render
ONLY ?=
NETNS ?=
GENERATOR_BEFORE ?=
GENERATOR_BEFORE_LABEL ?=
FAULT_TRIALS ?= 1
RESULTS_ARGS ?=
results: bench-build
	python3 tools/results/results.py --run --bin $(BUILD)-bench/bin --raw $(BUILD)-bench/results \
	  $(if $(ONLY),--only $(ONLY)) $(if $(NETNS),--netns $(NETNS)) \
	  $(if $(GENERATOR_BEFORE),--generator-before $(GENERATOR_BEFORE)) \
	  $(if $(GENERATOR_BEFORE_LABEL),--generator-before-label "$(GENERATOR_BEFORE_LABEL)") \
	  --fault-trials $(FAULT_TRIALS) --soak-seconds $(SOAK_SECONDS) $(RESULTS_ARGS)

# Only the rendering: docs/results.md and the marker blocks, from docs/results.json.
results-render:
	python3 tools/results/results.py --render

# docker-compose config for every profile, paths and runtime libraries, launch splits.
deploy-check: build
	ctest --test-dir $(BUILD) -L deploy --output-on-failure

clean:
	rm -rf $(BUILD)

# The images under test (tests/docker/compose_test.py, ctest label `docker`): builds the image
# from a clean copy of the tree, runs the compose profiles sim and hil to mission completion,
# validates the recordings, tears everything down. Needs a Docker engine
# (../shared/tools/docker-engine start); without one it prints SKIPPED and exits 77.
.PHONY: compose-test
compose-test:
	@mkdir -p $(BUILD)
	python3 tests/docker/compose_test.py --repo . --json $(BUILD)/compose_test.json
# Fuzzing (tests/fuzz, README: Fuzzing): libFuzzer targets of every parser of outside bytes,
# built with clang in their own tree (-fsanitize=fuzzer,address,undefined), each run for
# FUZZ_SECONDS (nice 10, one after the other). Needs Debian's clang (installed here if
# missing; not needed by `make test`, which replays the corpus with the normal compiler).
FUZZ_BUILD   ?= build-fuzz
FUZZ_SECONDS ?= 120
FUZZ_TARGETS ?=
FUZZ_SAN     := -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer
FUZZ_EXES    := fuzz_vehicle_yaml fuzz_mission_yaml fuzz_launch_yaml fuzz_driver_config fuzz_sensor_config \
  fuzz_line_protocol fuzz_mcap_reader fuzz_idl_cdr fuzz_cdr_stack
.PHONY: fuzz fuzz-deps soak
fuzz-deps:
	@command -v clang++ >/dev/null 2>&1 || { echo "Installing clang (libFuzzer)"; \
	  $(SUDO) apt-get update -qq && DEBIAN_FRONTEND=noninteractive $(SUDO) apt-get install -y -qq --no-install-recommends clang; }
fuzz: deps fuzz-deps
	cmake -S . -B $(FUZZ_BUILD) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
	  -DUUV_BUILD_DDS=OFF -DUUV_FUZZ=ON "-DCMAKE_CXX_FLAGS=$(FUZZ_SAN)" $(CMAKE_FLAGS)
	cmake --build $(FUZZ_BUILD) -j$(JOBS) --target $(FUZZ_EXES)
	python3 tests/fuzz/run_fuzz.py --bin $(FUZZ_BUILD)/fuzz --seconds $(FUZZ_SECONDS) \
	  $(if $(FUZZ_TARGETS),--targets $(FUZZ_TARGETS)) --json $(FUZZ_BUILD)/fuzz_runs.jsonl

# Soak (bench/soak.py, not in ctest): the simulated stack at 100 Hz in real time for
# SOAK_SECONDS with a looping mission and the recorder on, the timer floor beside it.
SOAK_SECONDS ?= 3600
soak: configure
	cmake -S . -B $(BUILD) -DUUV_BUILD_BENCH=ON
	cmake --build $(BUILD) -j$(JOBS) --target $(DEMO_TARGETS) bench_timer_jitter
	python3 bench/soak.py --bin $(BUILD)/bin --duration $(SOAK_SECONDS) --json $(BUILD)/soak.json
