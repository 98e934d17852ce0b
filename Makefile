# beyond — front door. `make demo` and `make test` are the two set-up commands.
BUILD    ?= build
JOBS     ?= $(shell nproc)
BEYOND   := $(BUILD)/bin/beyond
SEED     ?= 1
CMAKE_FLAGS ?=
# Ninja schedules every object file as soon as its own inputs exist; CMake's Makefiles wait for
# each library target to be complete before compiling the targets that link it, which left a
# quarter of the two cores idle in a clean build (issue 18). A tree configured before keeps the
# generator it has.
GENERATOR ?= Ninja

# Debian packages the build needs (headers + libraries + tools); python3 + python3-numpy for the
# external agents' Python client (python/beyond_agent.py) and its tests; libtorch-dev (CPU) for
# lib/learn, with OpenBLAS (OpenMP build) as the BLAS alternative instead of the slow reference
# BLAS; libssl-dev for the models' sha256; libzip-dev and sweethome3d-furniture (real furniture
# models in zip catalogues) for the houses.
DEB_PKGS := cmake g++ make pkg-config zlib1g-dev libeigen3-dev nlohmann-json3-dev libcli11-dev \
            libassimp-dev libcgal-dev libgmp-dev libmpfr-dev libboost-dev librecast-dev \
            libembree-dev libtbb-dev libgtest-dev libbenchmark-dev gnuplot-nox libopencv-dev \
            ninja-build python3 python3-numpy libtorch-dev libopenblas0-openmp libssl-dev \
            assimp-testmodels libzip-dev sweethome3d-furniture

.PHONY: all deps deps-san build test test-slurm demo models bench format clean install sanitize tsan fuzz fuzz-build

all: build

# Installs missing packages only; silent when everything is present.
deps:
	@missing=""; for p in $(DEB_PKGS); do \
	  dpkg-query -W -f='$${Status}\n' $$p 2>/dev/null | grep -q '^install ok installed' || missing="$$missing $$p"; \
	done; \
	if [ -n "$$missing" ]; then \
	  echo "installing:$$missing"; \
	  SUDO=""; [ "$$(id -u)" = 0 ] || SUDO=sudo; \
	  $$SUDO apt-get update -qq && \
	  DEBIAN_FRONTEND=noninteractive $$SUDO apt-get install -y -qq --no-install-recommends $$missing >/dev/null || exit 1; \
	fi

$(BUILD)/CMakeCache.txt:
	cmake -G '$(GENERATOR)' -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release $(CMAKE_FLAGS)

build: deps $(BUILD)/CMakeCache.txt
	cmake --build $(BUILD) -j $(JOBS)

test: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

# beyond slurm on a real one-node Slurm on localhost (installs slurm-wlm + munge when missing;
# needs root to start the daemons, and says so and skips without it).
test-slurm: build
	bash .ci/slurm_test.sh $(BEYOND) $(BUILD)/slurm_test

# What `make demo` evaluates: the baselines on all 512 episodes of each ObjectNav set, the
# map-based pipelines (slower: planning on their own maps; `beyond` runs the shipped goal network,
# models/goalnet-small, and `beyond-potential` the shipped potential head, models/potential) on DEMO_MAP_EPISODES of them, spread evenly over scenes and classes, and
# the PointNav pipelines on the PointNav sets.
DEMO_BASELINES    ?= oracle random forward-only
DEMO_MAPPING      ?= beyond-oracle frontier beyond beyond-potential
DEMO_MAP_EPISODES ?= 128
DEMO_POINTNAV     ?= exchangeable
DEMO_SETS         := set0 set1 set2 set3
# The evaluations run DEMO_JOBS at a time with DEMO_THREADS threads each: one run loads its four
# houses on one core (glTF parsing, the ray tracer's BVH), and two runs side by side keep both
# cores busy. Results do not depend on either number.
DEMO_JOBS         ?= $(JOBS)
DEMO_THREADS      ?= 1
# The demo houses (issue 11): open plans, textures, 1-3 storeys with stairs, real furniture from
# Debian's sweethome3d-furniture catalogues. CI's gate (.ci/gate.sh) reads the same file.
DEMO_HOUSES       := $(shell cat datasets/demo.flags)

demo: build
	$(BEYOND) gen-scenes --out datasets/demo --count 6 --train 2 --seed $(SEED) $(DEMO_HOUSES)
	$(BEYOND) scene-stats --scenes datasets/demo
	$(BEYOND) gen-episodes --scenes datasets/demo --split test --spec episodes/specs/demo.json --out episodes/demo --seed $(SEED)
	$(BEYOND) gen-episodes --task pointnav --per-set 32 --scenes datasets/demo --split test --spec episodes/specs/demo.json --out episodes/demo-pointnav --seed $(SEED)
	$(BEYOND) info episodes/demo/set0
	@rm -rf runs/demo
	@{ for p in $(DEMO_MAPPING) $(DEMO_BASELINES); do for s in $(DEMO_SETS); do \
	    max=0; case " $(DEMO_MAPPING) " in *" $$p "*) max=$(DEMO_MAP_EPISODES);; esac; \
	    echo "$$p $$s $$max demo"; \
	  done; done; \
	  for p in $(DEMO_POINTNAV); do for s in $(DEMO_SETS); do echo "$$p $$s 0 demo-pointnav"; done; done; } | \
	  xargs -P $(DEMO_JOBS) -L 1 sh -c 'echo "eval $$0 $$1 ($$3)"; \
	    $(BEYOND) -q eval --episodes episodes/$$3/$$1 --pipeline $$0 --out runs/demo/$$0-$$1 \
	      --scenes-dir datasets --seed $(SEED) --max-episodes $$2 --threads $(DEMO_THREADS) \
	      --record trajectories >/dev/null' || exit 1
	$(BEYOND) report --runs runs/demo --out reports/demo --thresholds reports/demo-thresholds.json
	@echo "report: reports/demo/index.html"

# The shipped models (models/*, each with model.pt.json and its sha256), trained here from scratch on
# houses of their own, made as the demo's (DEMO_HOUSES; train split, another seed than the
# demo's: never the test houses). Long:
# about an hour on 2 cores. `make demo` and CI never train; they use the committed models.
# Interrupted? The same command with RESUME=--resume continues from the checkpoint.
TRAIN_SEED ?= 1001
RESUME     ?=
models: build
	$(BEYOND) gen-scenes --out datasets/train --count 8 --train 8 --seed $(TRAIN_SEED) $(DEMO_HOUSES)
	$(BEYOND) gen-episodes --scenes datasets/train --split train --spec episodes/specs/demo.json --out episodes/train --seed $(TRAIN_SEED)
	$(BEYOND) train goal-net --config small --episodes episodes/train/set3 --scenes-dir datasets \
	  --out models/goalnet-small --steps 3000 --rounds 2 --max-episodes 0 --record-every 2 \
	  --threads 2 --seed 1 --val-every 250 --checkpoint-every 50 $(RESUME)
	$(BEYOND) train goal-net --config potential --episodes episodes/train/set3 --scenes-dir datasets \
	  --out models/potential --steps 2000 --rounds 1 --max-episodes 0 --record-every 2 \
	  --threads 2 --seed 1 --batch 16 --val-every 250 --checkpoint-every 100 $(RESUME)

# Sanitized and fuzzing builds, with clang (issue 18), each in a tree of its own:
#  - `make sanitize`: every target under ASan + UBSan (any finding aborts, so it fails its test)
#    and with libFuzzer's coverage; runs the suite except SAN_SKIP, and each fuzz target once over
#    its corpus. Lean, to keep CI within its time (every test left out still runs in `make test`):
#    every module's own tests run, and of the end-to-end tests that drive the beyond binary
#    (label cli) the bad-input corpus, the oracle and exchangeable golden results and the external
#    agent's garbage answers. Left out: ci_gate and package_consumer (whole pipelines on more
#    episodes; a consumer built outside the tree), the other cli-label suites (CliEpisodes,
#    CliEval, CliPresets, ExternalAgent, Faults: 10 to 130 s each under ASan, 17 minutes of CPU in
#    all; the code they drive is the libraries' that the module tests run), the other golden
#    results, and three slow module tests whose code the others cover: the exact-geodesic check
#    on the demo houses (4.5 minutes), Detour's links on the welded mesh (100 s) and the
#    constant-potential selector replaying the nearest-frontier one (90 s).
#  - `make tsan`: the eval, episode-generation and report suites under TSan (without lib/learn,
#    which they never reach: BEYOND_LEARN=OFF).
#  - `make fuzz FUZZ_SECONDS=N`: each fuzz target (tests/fuzz) for N seconds, FUZZ_JOBS at a time,
#    from its checked-in corpus; a crash fails it and names the input (tests/fuzz/run.sh).
#    FUZZ_CLOCK=cpu counts N in CPU seconds of each fuzzer; FUZZ_TIMEOUT is the per-input limit.
SAN_BUILD    ?= build-san
TSAN_BUILD   ?= build-tsan
SAN_SKIP     ?= ci_gate|package_consumer|$\
                CliEpisodes\..*|CliEval\..*|CliPresets\..*|Faults\..*|$\
                ExternalAgent\.(Python|KilledRun|Observations|Hanging|Crashing|UsageErrors).*|$\
                GoldenResults\.(Random|ForwardOnly|Frontier|BeyondOracle).*|$\
                DemoHouses.ExactGeodesicMatchesAnIndependentFlatFloorSolver|$\
                DemoHouses.DetourLinksShareAnEdgeOfTheWeldedMesh|$\
                PotentialGoalSelector.AConstantPotentialExploresExactlyAsTheNearestFrontier
FUZZ_SECONDS ?= 60
FUZZ_JOBS    ?= $(JOBS)
FUZZ_CLOCK   ?= wall
FUZZ_TIMEOUT ?= 20
SAN_CMAKE := -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo \
             "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -gline-tables-only" \
             "-DCMAKE_C_FLAGS_RELWITHDEBINFO=-O1 -gline-tables-only" -DBEYOND_BUILD_BENCH=OFF
SAN_ENV := ASAN_OPTIONS=detect_leaks=1:exitcode=86:strict_string_checks=1:detect_stack_use_after_return=1 \
           UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1:exitcode=86 \
           LSAN_OPTIONS=suppressions=$(CURDIR)/tests/sanitizers/lsan.supp
TSAN_ENV := TSAN_OPTIONS=halt_on_error=1:exitcode=86:second_deadlock_stack=1:suppressions=$(CURDIR)/tests/sanitizers/tsan.supp

deps-san: deps
	@dpkg-query -W -f='$${Status}\n' clang 2>/dev/null | grep -q '^install ok installed' || { \
	  SUDO=""; [ "$$(id -u)" = 0 ] || SUDO=sudo; echo "installing: clang"; \
	  $$SUDO apt-get update -qq && \
	  DEBIAN_FRONTEND=noninteractive $$SUDO apt-get install -y -qq --no-install-recommends clang llvm >/dev/null; }

$(SAN_BUILD)/CMakeCache.txt:
	cmake -G '$(GENERATOR)' -S . -B $(SAN_BUILD) $(SAN_CMAKE) -DBEYOND_SANITIZE=address,undefined -DBEYOND_FUZZ=ON

$(TSAN_BUILD)/CMakeCache.txt:
	cmake -G '$(GENERATOR)' -S . -B $(TSAN_BUILD) $(SAN_CMAKE) -DBEYOND_SANITIZE=thread -DBEYOND_LEARN=OFF

sanitize: deps-san $(SAN_BUILD)/CMakeCache.txt
	cmake --build $(SAN_BUILD) -j $(JOBS)
	cd $(SAN_BUILD) && $(SAN_ENV) ctest --output-on-failure -j $(JOBS) -E '^($(SAN_SKIP))$$'

tsan: deps-san $(TSAN_BUILD)/CMakeCache.txt
	cmake --build $(TSAN_BUILD) -j $(JOBS) --target test_eval test_episodes test_report
	cd $(TSAN_BUILD) && $(TSAN_ENV) ctest --output-on-failure -j $(JOBS) -L '^(eval|episodes|report)$$'

FUZZ_TARGETS := $(shell cat tests/fuzz/targets.txt)
fuzz-build: deps-san $(SAN_BUILD)/CMakeCache.txt
	cmake --build $(SAN_BUILD) -j $(JOBS) --target $(addprefix fuzz_,$(FUZZ_TARGETS))

fuzz: fuzz-build
	$(SAN_ENV) FUZZ_CLOCK=$(FUZZ_CLOCK) FUZZ_TIMEOUT=$(FUZZ_TIMEOUT) bash tests/fuzz/run.sh $(SAN_BUILD) $(FUZZ_SECONDS) $(FUZZ_JOBS) $(FUZZ_TARGETS)

# The C++ package (headers, static libraries, lib/cmake/beyond, the beyond binary) under PREFIX.
PREFIX ?= /usr/local
install: build
	cmake --install $(BUILD) --prefix $(PREFIX)

bench: build
	@ls $(BUILD)/bench/bench_* >/dev/null 2>&1 && for b in $(BUILD)/bench/bench_*; do $$b; done || echo "no benchmarks built"

format:
	@find cli lib tests bench -name '*.cpp' -o -name '*.hpp' | xargs -r clang-format -i

clean:
	rm -rf $(BUILD) $(SAN_BUILD) $(TSAN_BUILD)
