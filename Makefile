# Thin wrapper around CMake. The real build lives in CMakeLists.txt.
#
#   make deps       install the Debian packages walkopt needs (root), or print
#                   the apt-get line to run
#   make demo       deps + Release build in build/ + the main job on the
#                   default configuration (configs/table1.yaml)
#   make test       deps + Release build with assertions + every test (ctest)
#   make sanitize   the same tests under ASan + UBSan in build-sanitize/
#   make bench      the micro-benchmarks (tests/benchmarks/) and walkopt bench
#                   on configs/table1.yaml, twice (docs/performance.md)
#   make fuzz       libFuzzer target for the config loader, in build-fuzz/
#   make install PREFIX=/opt/walkopt
#   make format     clang-format every source file
#   make clean      remove the build folders

PREFIX ?= /usr/local
JOBS ?= $(shell nproc 2>/dev/null || echo 2)
BUILD_DIR ?= build
SANITIZE_DIR ?= build-sanitize
FUZZ_DIR ?= build-fuzz
CMAKE ?= cmake
CTEST ?= ctest
FUZZ_SECONDS ?= 60

# Debian (bookworm) packages: build tools, the required libraries, the
# optional IPOPT peer, Chromium for the report test, clang for the fuzzer,
# clang-format for `make format`.
DEB_PACKAGES := cmake g++ make pkg-config \
  libeigen3-dev libceres-dev libsuitesparse-dev libyaml-cpp-dev \
  libcli11-dev libgtest-dev libgmock-dev libbenchmark-dev \
  coinor-libipopt-dev chromium clang libclang-rt-14-dev clang-format

CONFIGURE_FLAGS := -DCMAKE_BUILD_TYPE=Release -DWALKOPT_ASSERTIONS=ON

.PHONY: all deps build demo test sanitize bench fuzz install format clean

all: build

deps:
	@missing=""; \
	for p in $(DEB_PACKAGES); do \
	  dpkg-query -W -f='$${Status}' $$p 2>/dev/null | grep -q "ok installed" \
	    || missing="$$missing $$p"; \
	done; \
	if [ -z "$$missing" ]; then echo "deps: all Debian packages present"; exit 0; fi; \
	if [ "$$(id -u)" = 0 ]; then \
	  echo "deps: installing$$missing"; \
	  export DEBIAN_FRONTEND=noninteractive; \
	  apt-get update -q && apt-get install -y -q $$missing; \
	else \
	  echo "deps: missing Debian packages:$$missing" >&2; \
	  echo "deps: run as root:  apt-get install -y$$missing" >&2; \
	  exit 1; \
	fi

$(BUILD_DIR)/CMakeCache.txt:
	$(CMAKE) -S . -B $(BUILD_DIR) $(CONFIGURE_FLAGS)

build: deps $(BUILD_DIR)/CMakeCache.txt
	$(CMAKE) --build $(BUILD_DIR) -j $(JOBS)

# walkopt exits 0 when every case converged, 1 otherwise (docs/cli.md);
# make turns a failed recipe into its own exit code, 2.
demo: build
	$(BUILD_DIR)/bin/walkopt run configs/table1.yaml

test: build
	cd $(BUILD_DIR) && $(CTEST) --output-on-failure -j $(JOBS)

sanitize: deps
	$(CMAKE) -S . -B $(SANITIZE_DIR) $(CONFIGURE_FLAGS) -DWALKOPT_SANITIZE=ON \
	  -DWALKOPT_BUILD_BENCHMARKS=OFF
	$(CMAKE) --build $(SANITIZE_DIR) -j $(JOBS)
	cd $(SANITIZE_DIR) && \
	  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 \
	  UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
	  $(CTEST) --output-on-failure -j $(JOBS)

# The micro-benchmarks, then walkopt's SQP against IPOPT on Table 1
# (docs/performance.md), and once more on one NLP at a tolerance where
# IPOPT's objective is accurate to 1e-6 (the same-optimum comparison); on
# one thread. walkopt bench exits 1 while some solve does not converge;
# its tables are written either way.
bench: build
	OMP_NUM_THREADS=1 $(BUILD_DIR)/bin/walkopt_benchmarks
	OMP_NUM_THREADS=1 $(BUILD_DIR)/bin/walkopt bench configs/table1.yaml \
	  || [ $$? -eq 1 ]
	OMP_NUM_THREADS=1 $(BUILD_DIR)/bin/walkopt bench configs/table1.yaml \
	  --set continuation.stages=1 --set solver.tolerance=1e-12 \
	  --set solver.ipopt_bound_relax_factor=0 \
	  -o results/table1-same-optimum-bench || [ $$? -eq 1 ]

fuzz: deps
	CXX=clang++ $(CMAKE) -S . -B $(FUZZ_DIR) -DCMAKE_BUILD_TYPE=RelWithDebInfo \
	  -DWALKOPT_FUZZ=ON -DWALKOPT_BUILD_TESTS=OFF -DWALKOPT_BUILD_EXAMPLES=OFF \
	  -DWALKOPT_BUILD_BENCHMARKS=OFF
	$(CMAKE) --build $(FUZZ_DIR) -j $(JOBS) --target config_fuzzer
	mkdir -p $(FUZZ_DIR)/corpus
	$(FUZZ_DIR)/bin/config_fuzzer -max_total_time=$(FUZZ_SECONDS) \
	  $(FUZZ_DIR)/corpus configs

install: build
	$(CMAKE) --install $(BUILD_DIR) --prefix $(PREFIX)

format:
	find include src examples tests -name '*.h' -o -name '*.cc' | \
	  xargs clang-format -i

clean:
	rm -rf $(BUILD_DIR) $(SANITIZE_DIR) $(FUZZ_DIR)
