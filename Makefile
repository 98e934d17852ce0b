# beyond — front door. `make demo` and `make test` are the two set-up commands.
BUILD    ?= build
JOBS     ?= $(shell nproc)
BEYOND   := $(BUILD)/bin/beyond
SEED     ?= 1
CMAKE_FLAGS ?=

# Debian packages the build needs (headers + libraries + tools); python3 + python3-numpy for the
# external agents' Python client (python/beyond_agent.py) and its tests; libtorch-dev (CPU) for
# lib/learn, with OpenBLAS (OpenMP build) as the BLAS alternative instead of the slow reference
# BLAS; libssl-dev for the models' sha256.
DEB_PKGS := cmake g++ make pkg-config zlib1g-dev libeigen3-dev nlohmann-json3-dev libcli11-dev \
            libassimp-dev libcgal-dev libgmp-dev libmpfr-dev libboost-dev librecast-dev \
            libembree-dev libtbb-dev libgtest-dev libbenchmark-dev gnuplot-nox libopencv-dev \
            python3 python3-numpy libtorch-dev libopenblas0-openmp libssl-dev

.PHONY: all deps build test test-slurm demo models bench format clean install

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
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release $(CMAKE_FLAGS)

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

demo: build
	$(BEYOND) gen-scenes --out datasets/demo --count 6 --train 2 --seed $(SEED)
	$(BEYOND) scene-stats --scenes datasets/demo
	$(BEYOND) gen-episodes --scenes datasets/demo --split test --spec episodes/specs/demo.json --out episodes/demo --seed $(SEED)
	$(BEYOND) gen-episodes --task pointnav --per-set 32 --scenes datasets/demo --split test --spec episodes/specs/demo.json --out episodes/demo-pointnav --seed $(SEED)
	$(BEYOND) info episodes/demo/set0
	@rm -rf runs/demo
	@for p in $(DEMO_BASELINES) $(DEMO_MAPPING); do for s in $(DEMO_SETS); do \
	  max=0; case " $(DEMO_MAPPING) " in *" $$p "*) max=$(DEMO_MAP_EPISODES);; esac; \
	  echo "eval $$p $$s"; \
	  $(BEYOND) -q eval --episodes episodes/demo/$$s --pipeline $$p --out runs/demo/$$p-$$s --scenes-dir datasets --seed $(SEED) --max-episodes $$max --record trajectories || exit 1; \
	done; done
	@for p in $(DEMO_POINTNAV); do for s in $(DEMO_SETS); do \
	  echo "eval $$p $$s (pointnav)"; \
	  $(BEYOND) -q eval --episodes episodes/demo-pointnav/$$s --pipeline $$p --out runs/demo/$$p-$$s --scenes-dir datasets --seed $(SEED) --record trajectories || exit 1; \
	done; done
	$(BEYOND) report --runs runs/demo --out reports/demo --thresholds reports/demo-thresholds.json
	@echo "report: reports/demo/index.html"

# The shipped models (models/*, each with card.json and its sha256), trained here from scratch on
# houses of their own (train split, another seed than the demo's: never the test houses). Long:
# about an hour on 2 cores. `make demo` and CI never train; they use the committed models.
# Interrupted? The same command with RESUME=--resume continues from the checkpoint.
TRAIN_SEED ?= 1001
RESUME     ?=
models: build
	$(BEYOND) gen-scenes --out datasets/train --count 8 --train 8 --seed $(TRAIN_SEED)
	$(BEYOND) gen-episodes --scenes datasets/train --split train --spec episodes/specs/demo.json --out episodes/train --seed $(TRAIN_SEED)
	$(BEYOND) train goal-net --config small --episodes episodes/train/set3 --scenes-dir datasets \
	  --out models/goalnet-small --steps 1400 --rounds 2 --max-episodes 0 --record-every 2 \
	  --threads 2 --seed 1 --val-every 200 --checkpoint-every 50 $(RESUME)
	$(BEYOND) train goal-net --config potential --episodes episodes/train/set3 --scenes-dir datasets \
	  --out models/potential --steps 2000 --rounds 1 --max-episodes 0 --record-every 2 \
	  --threads 2 --seed 1 --batch 16 --val-every 250 --checkpoint-every 100 $(RESUME)

# The C++ package (headers, static libraries, lib/cmake/beyond, the beyond binary) under PREFIX.
PREFIX ?= /usr/local
install: build
	cmake --install $(BUILD) --prefix $(PREFIX)

bench: build
	@ls $(BUILD)/bench/bench_* >/dev/null 2>&1 && for b in $(BUILD)/bench/bench_*; do $$b; done || echo "no benchmarks built"

format:
	@find cli lib tests bench -name '*.cpp' -o -name '*.hpp' | xargs -r clang-format -i

clean:
	rm -rf $(BUILD)
