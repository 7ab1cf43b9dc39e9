# MicaRL reproduction package. `make help` lists the targets.
#
# Build: C++17, -O3 -march=native (the binary is tuned to the machine that builds it; results
# are deterministic for a given binary). -ffp-contract=off keeps a*b+c as two roundings, as
# NumPy computes it, so the environments match Gymnasium exactly. -fno-math-errno changes no
# value (no code here reads errno); it lets GCC vectorise std::sqrt as the exact vector square root
# (Adam's update, src/optim/adam.hpp). -Wno-maybe-uninitialized:
# GCC 12 reports ~1000 false positives inside its own AVX-512 intrinsics as Eigen inlines them.

SHELL    := /bin/bash
CXX      ?= g++
# ARCH=x86-64-v3 (any -march value) builds for that instruction set instead of this machine's, into
# build-ARCH/: one binary for every node of a cluster (without AVX-512 it has the portable kernels).
# A binary refuses to start, naming what is missing, on a CPU without its instruction set. (These
# settings, like those of the runs below, come from make's command line, never from the
# environment: a shell's ARCH=x86_64 or RESULTS=... must not change what is built or where.)
ARCH     := native
CXXFLAGS ?= -std=c++17 -O3 -march=$(ARCH) -ffp-contract=off -fno-math-errno -DNDEBUG -Wall -Wextra -Wno-unused-parameter \
            -Wno-maybe-uninitialized
CPPFLAGS += -Isrc -Ienvs -isystem /usr/include/eigen3 -MMD -MP
LDLIBS   += -lboost_program_options

# PORTABLE=1 builds (into build-portable/) with the portable kernels of src/micarl/micarl_kernels.hpp
# instead of the AVX-512 ones, as on a machine without AVX-512: `make test PORTABLE=1` tests them.
ARCH_SUFFIX := $(if $(filter-out native,$(ARCH)),-$(ARCH))
ifeq ($(PORTABLE),1)
BUILD    := build-portable$(ARCH_SUFFIX)
CPPFLAGS += -DMICARL_PORTABLE_KERNELS
else
BUILD    := build$(ARCH_SUFFIX)
endif
# The trainer's sources: src/PART/*.{cpp,hpp}, a folder per part (README.md, "What is where"),
# at any depth; and the environments, envs/*.{cpp,hpp}.
SRC_CPP  := $(sort $(shell find src -name '*.cpp'))
SRC_HPP  := $(sort $(shell find src -name '*.hpp'))
LIB_SRC  := $(filter-out src/cli/main.cpp,$(SRC_CPP)) $(wildcard envs/*.cpp)
TEST_SRC := $(wildcard tests/test_*.cpp)
LIB_OBJ  := $(LIB_SRC:%.cpp=$(BUILD)/obj/%.o)
TEST_OBJ := $(TEST_SRC:%.cpp=$(BUILD)/obj/%.o)

# Debian packages the project needs; `make deps` installs the missing ones (sudo if not root).
# poppler-utils: pdftotext, with which the tests measure the figures' text as printed.
DEBIAN_PACKAGES := g++ make libeigen3-dev libboost-program-options-dev doctest-dev gnuplot-nox poppler-utils

.PHONY: all deps test test-portable bench help clean
.DEFAULT_GOAL := all
.SECONDEXPANSION:

all: deps
	@$(MAKE) --no-print-directory $(BUILD)/micarl

help:
	@echo "make               build build/micarl (installs missing Debian packages first)"
	@echo "make test          build and run the test suite (doctest)"
	@echo "make test-portable the numerical tests on the portable (non-AVX-512) kernels (build-portable/, or build/tests where the build has no AVX-512)"
	@echo "make bench         single-thread speed figures, one 'bench: NAME VALUE UNIT' line each"
	@echo "make bench-log     the same stored as results/bench/bench-ISA.log with its provenance (REPRODUCE.md's bench blocks)"
	@echo "make reproduce     every run of the paper (JOBS=$(shell nproc) at once), then every figure"
	@echo "make runs          only the runs (results/runs/CONFIG/seedK.csv); stored runs are kept"
	@echo "make figures       every figure as PNG and PDF, drawn from what is stored (seconds, no training)"
	@echo "make figure-zoom   figures/zoom.png (paper Fig. 3); also figure-4env (Fig. 4), figure-n (Fig. 5),"
	@echo "                   figure-final (each seed's final reward, IQM and interval), figure-seeds (each seed's"
	@echo "                   curve, FIGURE_SEEDS=10 for ten), figure-grid (the grid's heatmaps), figure-cost (seconds per"
	@echo "                   iteration, full cascade against --fan-in), figure-long (the longer runs),"
	@echo "                   figure-authors (each seed of the authors' code against ours); BAND=ci shades the interval"
	@echo "make sweep         the grid of Sec. 4 (120 runs, one seed each; cells that are runs of make runs copied), for claim C5"
	@echo "make ablation-precision  bf16 against fp32 products (the registry's precision_configs, 5 seeds each)"
	@echo "make ablations    the package's own choices against the authors' (--envs 1, --scale-states s, E = 65)"
	@echo "make fan-in       the fixed fan-in cascade (--fan-in n and 4n) against the full one, each paper setting, 5 seeds"
	@echo "make long-runs    3M steps (300 iterations) with the fan-in the registry's rule picked, 5 seeds (beyond the paper)"
	@echo "make claims        results/claims.md: a verdict on each claim and ablation from the stored runs; results/final.csv;"
	@echo "                   and the generated blocks of REPRODUCE.md"
	@echo "make check-report  exit 1 if results/claims.md, a generated block of REPRODUCE.md or paper/generated/ is not what the stored runs give"
	@echo "make provenance    stored runs without a clean provenance file run again; the same bytes get the re-run's"
	@echo "make settings      a settings record (RESULT.settings, micarl train --print-settings) beside each stored run without one"
	@echo "make eval-end      stored runs without the eval_end column run again; the same bytes in every old column: replaced"
	@echo "make test-pipeline runs killed and resumed, figures from a fixture tree, a malformed result (CI)"
	@echo "make test-faults   a hostile probe: damaged checkpoints, outputs over inputs, FIFOs, limits (CI)"
	@echo "make check-results re-run a sample of the stored runs and compare them byte for byte (ALL=1: every run)"
	@echo "make check-refactor the working tree's build against BASE's (default HEAD) on short runs of every config, byte for byte (any CPU)"
	@echo "make paper         paper/article.pdf, the replication article (installs TeX when missing)"
	@echo "make list-runs     the runs still missing, one a line (RUNS=, SELECT='sweep/*'); list-all-runs: all of them"
	@echo "make slurm         the missing runs as one Slurm array (SLURM_MAX=, SBATCH_OPTS=); again: what is still missing"
	@echo "make parallel HOSTS=node1,node2  the runs by GNU parallel over ssh (SHARED=0: no shared folder)"
	@echo "make test-scaleout make slurm and make parallel tested on a one-node Slurm and an sshd of this machine"
	@echo "make ARCH=x86-64-v3  build for that instruction set instead of this machine's (build-x86-64-v3/)"
	@echo "make deps          install the missing Debian packages: $(DEBIAN_PACKAGES)"
	@echo "make clean         remove build/ and build-portable/ (and build-ARCH/ with ARCH=)"

deps:
	@missing=""; for p in $(DEBIAN_PACKAGES); do \
	  dpkg-query -W -f='$${Status}' $$p 2>/dev/null | grep -q 'install ok installed' || missing="$$missing $$p"; \
	done; \
	if [ -n "$$missing" ]; then \
	  echo "installing Debian packages:$$missing"; \
	  if [ "$$(id -u)" -eq 0 ]; then sudo=""; else sudo="sudo"; fi; \
	  $$sudo apt-get update -qq && DEBIAN_FRONTEND=noninteractive $$sudo apt-get install -y -qq --no-install-recommends $$missing; \
	fi

$(BUILD)/micarl: $(BUILD)/obj/src/cli/main.o $(LIB_OBJ)
	$(CXX) $(CXXFLAGS) -o $@ $^ $(LDLIBS)

$(BUILD)/tests: $(TEST_OBJ) $(LIB_OBJ)
	$(CXX) $(CXXFLAGS) -o $@ $^ $(LDLIBS)

BENCH_OBJ := $(patsubst %.cpp,$(BUILD)/obj/%.o,tests/bench.cpp $(wildcard tests/bench_*.cpp))
$(BUILD)/bench: $(BENCH_OBJ) $(LIB_OBJ)
	$(CXX) $(CXXFLAGS) -o $@ $^ $(LDLIBS)

# The provenance of every stored result (src/io/provenance.cpp) names the source this binary was built
# from: the commit, whether src/, envs/ or this Makefile had uncommitted changes, a hash of those
# files, the flags and what -march=native meant. $(BUILD)/source-id holds the first three and is
# rewritten only when they change (a commit, an edit), and its object is rebuilt then: so a binary
# never names a commit older than its source, even when a commit changed no object.
SOURCE_FILES := $(sort $(SRC_CPP) $(SRC_HPP) $(wildcard envs/*.cpp envs/*.hpp)) Makefile
SOURCE_ID = $(shell git rev-parse HEAD 2>/dev/null || echo unknown) \
  $(shell git status --porcelain -- src envs Makefile 2>/dev/null | grep -q . && echo yes || echo no) \
  $(shell cat $(SOURCE_FILES) | sha256sum | cut -c1-64)
.PHONY: FORCE
$(BUILD)/source-id: FORCE
	@mkdir -p $(@D)
	@id='$(SOURCE_ID)'; echo "$$id" | cmp -s - $@ || echo "$$id" > $@
$(BUILD)/obj/src/io/provenance.o: $(BUILD)/source-id
$(BUILD)/obj/src/io/provenance.o: private CPPFLAGS += \
  -DMICARL_SOURCE_COMMIT='"$(word 1,$(file <$(BUILD)/source-id))"' \
  -DMICARL_SOURCE_DIRTY='"$(word 2,$(file <$(BUILD)/source-id))"' \
  -DMICARL_SOURCE_SHA256='"$(word 3,$(file <$(BUILD)/source-id))"' \
  -DMICARL_CXXFLAGS='"$(strip $(CXXFLAGS))"' \
  -DMICARL_MARCH='"$(shell $(CXX) $(CXXFLAGS) -Q --help=target 2>/dev/null | awk '$$1 == "-march=" { print $$2; exit }')"'

$(BUILD)/obj/%.o: %.cpp
	@mkdir -p $(dir $@)
	$(CXX) $(CPPFLAGS) $(CXXFLAGS) -c -o $@ $<

# The suite ends with doctest's summary and a plain "N passed, N failed" line.
test: deps
	@$(MAKE) --no-print-directory -j$(JOBS) $(BUILD)/tests $(BUILD)/micarl
	@set -o pipefail; $(BUILD)/tests | tee $(BUILD)/tests.log; status=$$?; \
	  awk '/test cases:/ { for (i = 1; i <= NF; i++) { if ($$i == "passed") p = $$(i-1); if ($$i == "failed") f = $$(i-1) } } \
	       END { printf "tests: %d passed, %d failed\n", p, f }' $(BUILD)/tests.log; exit $$status

# The portable kernels (as on a machine without AVX-512), tested in-process: the kernels, MicaRL's
# mathematics and the optimizers (the command-line tests exercise build/micarl, not this build), so
# build-portable/ builds only these tests (PORTABLE_TESTS) with the floors below MicaRL they link
# (src/README.md's floors 0-2 and micarl/): not the baselines, results/ or cli/, which have no
# kernel and whose compilation would add about a minute and a half of one core to CI.
PORTABLE_TESTS := kernels kernels_bf16 micarl fan_in optimizers
PORTABLE_LIB_DIRS := src/common src/optim envs src/io src/micarl
PORTABLE_TEST_OBJ := $(patsubst %,$(BUILD)/obj/tests/test_%.o,main $(PORTABLE_TESTS))
PORTABLE_LIB_OBJ := $(filter $(PORTABLE_LIB_DIRS:%=$(BUILD)/obj/%/%),$(LIB_OBJ))
$(BUILD)/tests-portable: $(PORTABLE_TEST_OBJ) $(PORTABLE_LIB_OBJ)
	$(CXX) $(CXXFLAGS) -o $@ $^ $(LDLIBS)
# Where the default build's flags give no AVX-512 (the compiler's own __AVX512F__), that build has
# the portable kernels already: test-portable then runs those suites of $(BUILD)/tests (doctest's
# --source-file) instead of compiling every source a second time for the same code.
comma := ,
space := $(subst ,, )
PORTABLE_FILTER := $(subst $(space),$(comma),$(strip $(PORTABLE_TESTS:%=*/test_%.cpp)))
# Whether the default build's flags give AVX-512: 1 or 0, from the compiler's own macros. (grep -c
# reads all the compiler prints: `grep -q` in a pipeline stopped at the match, the compiler died of
# SIGPIPE, and under pipefail a build with AVX-512 passed for one without, so that test-portable
# tested the AVX-512 kernels twice. Without -MMD no null.d is left behind.)
BUILD_HAS_AVX512 = $(shell $(CXX) $(filter-out -MMD -MP,$(CPPFLAGS)) $(CXXFLAGS) -dM -E -x c++ /dev/null | grep -c '__AVX512F__')
.PHONY: print-build-avx512
print-build-avx512:
	@echo $(BUILD_HAS_AVX512)
test-portable: deps
	@set -o pipefail; \
	if [ "$(BUILD_HAS_AVX512)" != 0 ]; then \
	  $(MAKE) --no-print-directory -j$(JOBS) PORTABLE=1 build-portable/tests-portable || exit 2; \
	  run=build-portable/tests-portable; \
	else \
	  echo "test-portable: this build has no AVX-512 (-march=$(ARCH)), so $(BUILD)/tests has the portable kernels: its suites $(PORTABLE_TESTS)"; \
	  $(MAKE) --no-print-directory -j$(JOBS) $(BUILD)/tests || exit 2; \
	  run="$(BUILD)/tests --source-file=$(PORTABLE_FILTER)"; \
	fi; \
	mkdir -p build-portable; $$run | tee build-portable/tests.log; status=$$?; \
	  awk '/test cases:/ { for (i = 1; i <= NF; i++) { if ($$i == "passed") p = $$(i-1); if ($$i == "failed") f = $$(i-1) } } \
	       END { printf "portable kernels: %d passed, %d failed\n", p, f }' build-portable/tests.log; exit $$status

bench: deps
	@$(MAKE) --no-print-directory $(BUILD)/bench
	@$(BUILD)/bench

# The same, stored as results/bench/bench-ISA.log with its provenance (the build, the CPU, how busy
# the machine was), for REPRODUCE.md's generated `bench` blocks. Take it on a quiet machine.
.PHONY: bench-log
bench-log: deps
	@$(MAKE) --no-print-directory $(BUILD)/bench $(BUILD)/micarl
	@scripts/bench-log $(BUILD)/bench $(BUILD)/micarl $(RESULTS)/bench

# ---------------------------------------------------------------------------------------------
# The paper's experiments. One configuration = one INI file in configs/; one run = one seed of it,
# stored as results/runs/CONFIG/seedK.csv. A stored run is never redone: the binary and the
# config are order-only prerequisites, and a run's file appears only when the run is complete.
# `make -j2 reproduce` runs two at a time.
#
# RESULTS= puts the run and mean rules' files in another tree (the figures and claims read
# results/), CONFIG_DIR= reads the configurations from another folder, MICARL= runs another copy of
# the trainer (one with no rule here is never rebuilt): `make slurm` and `make parallel` use them.
RESULTS    = results
CONFIG_DIR = configs
MICARL     = $(BUILD)/micarl

# What the experiments are (the environments, each one's best setting, the seeds, the grid's axes,
# the ablations) is written once, in the registry $(CONFIG_DIR)/experiments.mk, whose `key = value`
# lines are make variables (lower case); `micarl claims` reads the same file. Every name below is
# composed from them: none is parsed back. Each can be overridden on make's command line
# (SEEDS='1 2', ENVS=CartPole-v1, SWEEP_N=3, as the tests do).
REGISTRY = $(CONFIG_DIR)/experiments.mk
include $(wildcard $(REGISTRY))
SEEDS        := $(seeds)
MORE_SEEDS   := $(more_seeds)
FIGURE_SEEDS := $(figure_seeds)
ENVS         := $(envs)
# The paper's best MicaRL setting per environment (Sec. 4), as a configuration's name has it.
$(foreach e,$(envs),$(eval BEST_$e := n$(best_n.$e)-eta$(best_eta.$e)))

MAIN_CONFIGS := $(foreach e,$(ENVS),micarl-$e-$(BEST_$e) $(foreach b,$(baselines),$b-$e))
N_CONFIGS    := $(foreach e,$(ENVS),$(foreach n,$(figure_n),micarl-$e-n$n-eta$(best_eta.$e)))
# The article's tables of final values (paper/blocks.sh's \finals{NAME}, from FINALS_NAME): zoom,
# the configurations of paper Fig. 3; others, each other environment's paper setting, the
# ablations of it and the baselines; n, those of paper Fig. 5.
FINALS_zoom   = $(foreach e,$(zoom_envs),micarl-$e-$(BEST_$e) $(foreach b,$(baselines),$b-$e))
FINALS_others = $(foreach e,$(filter-out $(zoom_envs),$(ENVS)),micarl-$e-$(BEST_$e) \
                  $(foreach a,$(ABLATIONS),$(if $(filter micarl-$e-$(BEST_$e),$(firstword $(subst :, ,$a))),$(subst :,-,$a))) \
                  $(foreach b,$(baselines),$b-$e))
FINALS_n      = $(N_CONFIGS)
PAPER_BLOCKS_ENV = FINALS_zoom="$(strip $(FINALS_zoom))" FINALS_others="$(strip $(FINALS_others))" FINALS_n="$(strip $(FINALS_n))"
runs_of = $(foreach c,$(1),$(foreach s,$(or $(2),$(SEEDS)),$(RESULTS)/runs/$c/seed$s.csv))
means_of = $(foreach c,$(1),$(RESULTS)/mean/$c.csv)

.PHONY: reproduce runs sweep figures figure-zoom figure-4env figure-n claims
.SECONDARY:
# make never deletes a stored run or mean, even when it is interrupted: such a file appears
# only complete (the trainer renames it at the end), and one that another make completed while
# this one ran must stay. (Without this, SIGTERM or SIGHUP to make deletes a target whose time
# changed during the recipe.) The trainers run with --stop-with-parent: killing make alone, even
# with SIGKILL, stops them too (they resume from their checkpoint next time), and with
# --restart-stale-checkpoint: a run interrupted under an older build of the code starts over.
.PRECIOUS: $(RESULTS)/runs/%.csv $(RESULTS)/mean/%.csv

JOBS ?= $(shell nproc)
reproduce: deps
	@$(MAKE) --no-print-directory $(BUILD)/micarl
	@$(MAKE) --no-print-directory -j$(JOBS) runs
	@$(MAKE) --no-print-directory figures
	@$(MAKE) --no-print-directory claims
	@$(MAKE) --no-print-directory -j$(JOBS) sweep
	@$(MAKE) --no-print-directory -j$(JOBS) authors-pair
	@$(MAKE) --no-print-directory claims

PAPER_RUNS = $(call runs_of,$(sort $(MAIN_CONFIGS) $(N_CONFIGS))) $(call runs_of,$(sort $(MAIN_CONFIGS) $(N_CONFIGS)),$(MORE_SEEDS))
runs:
	$(call planned,make runs,$(PAPER_RUNS))

# A long target's plan first, then its runs with a line of overall progress as each one ends
# (scripts/run-plan): how many of its runs are stored, how many will run and the estimated time
# at make's -j level, from `micarl train --estimate-seconds` (the cost model). $(1): the target's
# name, $(2): its runs.
RUN_PLAN =
# One plan file per make process (its pid): two makes at once (another RESULTS=, the tests) keep
# their own progress.
PLAN_FILE = $(BUILD)/run-plan.$(shell echo $$PPID)
jobs_now = $(or $(patsubst -j%,%,$(filter -j%,$(MAKEFLAGS))),1)
define planned
+@$(MAKE) --no-print-directory $(MICARL)
@set -o pipefail; { $(foreach r,$(filter-out $(wildcard $(2)),$(2)),s=$$($(if $(filter sweep/%,$(call run_name,$r)),\
  scripts/copy-same-run --check $(call copy_args,$r) && echo 0 copy ||) $(MICARL) train --estimate-seconds \
  $(call train_args,$r)) && echo "$r $$s" &&) true; } | scripts/run-plan start $(PLAN_FILE) "$(1)" $(words $(2)) $(jobs_now)
+@$(MAKE) --no-print-directory RUN_PLAN=$(PLAN_FILE) $(2)
@rm -f $(PLAN_FILE)
endef

# The ablation of --precision: bf16 against fp32 (the registry's precision_configs, five seeds
# each; the fp32 side is the paper's configuration itself).
PRECISION_CONFIGS := $(precision_configs)
.PHONY: ablation-precision
ablation-precision: $(call means_of,$(PRECISION_CONFIGS) $(PRECISION_CONFIGS:%=%-bf16))

# The package's own choices against the authors', five seeds each; each pair's verdict
# is in results/claims.md (the registry's ablations, CONFIG:SUFFIX). The default side of each pair
# is a configuration of the paper itself.
ABLATIONS := $(ablations)
ABLATION_CONFIGS := $(foreach a,$(ABLATIONS),$(subst :,-,$a) $(firstword $(subst :, ,$a)))
.PHONY: ablations
ablations:
	$(call planned,make ablations,$(call runs_of,$(ABLATION_CONFIGS)))
	@$(MAKE) --no-print-directory $(call means_of,$(ABLATION_CONFIGS))

# The fixed fan-in cascade against the full one (the registry's fan_in_ablations, CONFIG:SUFFIX):
# only the variants train, the full cascade's side is the paper's configuration, stored.
FAN_IN_CONFIGS := $(foreach a,$(fan_in_ablations),$(subst :,-,$a))
.PHONY: fan-in
fan-in:
	$(call planned,make fan-in,$(call runs_of,$(FAN_IN_CONFIGS)))

# The longer runs (beyond the paper): 3M steps (300 iterations), five seeds, of each environment's
# long_runs (CONFIG:SUFFIX: only CONFIG-SUFFIX trains; the paper's CONFIG is stored).
LONG_PAIRS := $(foreach e,$(ENVS),$(long_runs.$e))
LONG_CONFIGS := $(foreach a,$(LONG_PAIRS),$(subst :,-,$a))
.PHONY: long-runs
long-runs:
	$(call planned,make long-runs,$(call runs_of,$(LONG_CONFIGS)))

# The sweep (Sec. 4): results/runs/sweep/micarl-ENV-nN-etaX-EE/seedK.csv over the registry's axes,
# K its sweep_seed.
# Each cell's settings and its twin (the paper's run of the same n and eta, below) are looked up
# by its name, SWEEP_ARGS_NAME and SWEEP_TWIN_NAME, written here as the grid is enumerated.
SWEEP_N   := $(sweep_n)
SWEEP_ETA := $(sweep_eta)
SWEEP_E   := $(sweep_e)
SWEEP_SEED := $(sweep_seed)
# Without one of these every name composed from it would be silently empty (a grid stored as
# seed.csv, no environments): stop, naming the registry's key. A value given on make's command
# line (SEEDS='1 2') stands in for the key. (VARIABLE:key pairs.)
REGISTRY_NEEDS := ENVS:envs SEEDS:seeds SWEEP_N:sweep_n SWEEP_ETA:sweep_eta SWEEP_E:sweep_e SWEEP_SEED:sweep_seed
$(if $(wildcard $(REGISTRY)),$(foreach p,$(REGISTRY_NEEDS),$(if $(strip $($(word 1,$(subst :, ,$p)))),,\
  $(error $(REGISTRY) has no '$(word 2,$(subst :, ,$p)) = ...' line))))
sweep_cell = sweep/micarl-$(1)-n$(2)-eta$(3)-E$(4)
$(foreach e,$(ENVS),$(foreach n,$(SWEEP_N),$(foreach x,$(SWEEP_ETA),$(foreach E,$(SWEEP_E),\
  $(eval SWEEP_ARGS_$(call sweep_cell,$e,$n,$x,$E) := --env $e --n $n --eta $x --epochs $E)\
  $(eval SWEEP_TWIN_$(call sweep_cell,$e,$n,$x,$E) := micarl-$e-n$n-eta$x)))))
SWEEP_RUNS = $(foreach e,$(ENVS),$(foreach n,$(SWEEP_N),$(foreach x,$(SWEEP_ETA),$(foreach E,$(SWEEP_E),\
               $(RESULTS)/runs/$(call sweep_cell,$e,$n,$x,$E)/seed$(SWEEP_SEED).csv))))
sweep:
	$(call planned,make sweep,$(SWEEP_RUNS))

# The trainer's arguments for the run $(1) = $(RESULTS)/runs/NAME/seedK.csv: NAME is a configuration
# ($(CONFIG_DIR)/NAME.ini) or a cell of the grid ($(CONFIG_DIR)/sweep.ini and the cell's settings).
run_name   = $(patsubst $(RESULTS)/runs/%/,%,$(dir $(1)))
train_args = $(strip $(if $(filter sweep/%,$(call run_name,$(1))),--config $(CONFIG_DIR)/sweep.ini $(SWEEP_ARGS_$(call run_name,$(1))),\
  --config $(CONFIG_DIR)/$(call run_name,$(1)).ini) --seed $(patsubst seed%.csv,%,$(notdir $(1))))
# A grid run's twin: the paper's run of the same n and eta, the same seed. Where both commands have the
# same effective settings (E = 64 at the paper's eta), scripts/copy-same-run copies the stored twin
# instead of training it again.
sweep_twin = $(RESULTS)/runs/$(SWEEP_TWIN_$(call run_name,$(1)))/$(notdir $(1))
copy_args  = $(MICARL) $(1) "$(call train_args,$(1))" $(call sweep_twin,$(1)) "$(call train_args,$(call sweep_twin,$(1)))"

# Every run records its own settings beside it, RESULT.settings: the trainer's --print-settings
# (every option that shapes the results, key=value, n, eta and E among them) for the run's command,
# written before the run, so that a stored result always has its record and no reader has to parse
# a folder's name for them. `make settings` writes the record of a stored run that has none (from
# the command the run rule gives it, the one check-results runs again).
write_settings = { echo "\# The settings of this run: micarl train $(call train_args,$(1)) --print-settings"; \
  $(MICARL) train $(call train_args,$(1)) --print-settings; } > $(1:.csv=.settings).partial && \
  mv $(1:.csv=.settings).partial $(1:.csv=.settings)
.PHONY: settings
settings: $$(patsubst %.csv,%.settings,$$(STORED_RUNS))
$(RESULTS)/runs/%.settings: | $(MICARL)
	@$(call write_settings,$(@:.settings=.csv)) && echo "$@"

$(RESULTS)/runs/%.csv: | $(MICARL)
	@mkdir -p $(@D)
	@$(if $(filter sweep/%,$(*D)),$(if $(SWEEP_ARGS_$(*D)),true,echo "$(*D) is not a cell of the grid in $(REGISTRY)"; exit 2),\
	  test -f $(CONFIG_DIR)/$(*D).ini || { echo "no configuration $(CONFIG_DIR)/$(*D).ini"; exit 2; })
	@$(call write_settings,$@)
	$(if $(filter sweep/%,$(*D)),scripts/copy-same-run $(call copy_args,$@) ||) \
	  $(MICARL) train --stop-with-parent --restart-stale-checkpoint $(call train_args,$@) --out $@
	@$(if $(RUN_PLAN),scripts/run-plan progress $(RUN_PLAN))

# Mean and standard deviation over the five seeds of a configuration.
$(RESULTS)/mean/%.csv: $$(call runs_of,%) | $(MICARL)
	@mkdir -p $(@D)
	$(MICARL) summarize --out $@ $^

# A verdict on each claim of the paper, from whatever runs are stored (missing ones: "not run").
# and the final value of every stored configuration: results/final.csv (mean, median, IQM and
# their 95% intervals over seeds, a row per configuration), results/final_seeds.csv (a
# row per run).
# The generated blocks of REPRODUCE.md (src/results/report.hpp) are rewritten from the same stored runs.
CLAIMS_ARGS = --results results --registry $(REGISTRY)
claims: | $(BUILD)/micarl
	$(BUILD)/micarl claims $(CLAIMS_ARGS) --out results/claims.md --report REPRODUCE.md > /dev/null
	@$(MAKE) --no-print-directory final-values

# Whether results/claims.md and every generated block of REPRODUCE.md are what the stored runs
# give (exit 1 naming each one that is not); writes nothing.
.PHONY: check-report
check-report: deps
	@$(MAKE) --no-print-directory $(BUILD)/micarl
	@$(BUILD)/micarl claims $(CLAIMS_ARGS) --out results/claims.md --latex paper/generated/claims.tex --check-report REPRODUCE.md
	@# The rest of what the article quotes: the final values and paper/blocks.sh's blocks, made
	@# again into $(BUILD)/check-paper and compared with the committed files.
	@rm -rf $(BUILD)/check-paper && mkdir -p $(BUILD)/check-paper
	@$(BUILD)/micarl summarize --final $(BUILD)/check-paper/final.csv --seeds-out $(BUILD)/check-paper/final_seeds.csv \
	  --latex $(BUILD)/check-paper/final.tex --results results --seeds $(SEEDS) > /dev/null
	@$(PAPER_BLOCKS_ENV) BLOCKS_OUT=$(BUILD)/check-paper/blocks.tex paper/blocks.sh > /dev/null
	@stale=0; for f in results/final.csv results/final_seeds.csv paper/generated/final.tex paper/generated/blocks.tex; do \
	  cmp -s $$f $(BUILD)/check-paper/$$(basename $$f) || { echo "$$f: not what the stored results give (run make paper)"; stale=1; }; \
	done; [ $$stale = 0 ] && echo "results/final*.csv, paper/generated/: current"

# Figures are drawn from what is stored, never a run (seconds): figures/stored_means.sh recomputes
# a configuration's mean curve from its stored seeds when they changed (a curve with fewer than
# five says so in its key, and the missing paths go to stderr), then gnuplot draws
# figures/NAME.png and figures/NAME.pdf (vector). Only runs, sweep, ablations and reproduce train.
# BAND=ci shades the 95% t interval of the mean instead of the paper's +-1 std, into
# figures/NAME-ci.{png,pdf} (figures/common.gp).
BAND ?= std
FIGURES := zoom 4env n final seeds grid cost long authors
FIGURE_CONFIGS_zoom := $(MAIN_CONFIGS)
FIGURE_CONFIGS_4env := $(MAIN_CONFIGS)
FIGURE_CONFIGS_n    := $(N_CONFIGS)
FIGURE_CONFIGS_cost := $(foreach e,$(ENVS),micarl-$e-$(BEST_$e)) $(FAN_IN_CONFIGS)
FIGURE_CONFIGS_long := $(foreach a,$(LONG_PAIRS),$(firstword $(subst :, ,$a))) $(LONG_CONFIGS)
# The registry's lists as gnuplot variables (words separated by spaces): envs, each one's best
# setting (bests, and its n and eta: best_n, best_eta), the n of figure-n, the environments and y
# ranges of figure-zoom, the grid's axes; seeds: how many seeds figure-seeds draws.
GNUPLOT_VARS = envs='$(ENVS)'; bests='$(foreach e,$(ENVS),$(BEST_$e))'; best_n='$(foreach e,$(ENVS),$(best_n.$e))'; \
  best_eta='$(foreach e,$(ENVS),$(best_eta.$e))'; figure_n='$(figure_n)'; zoom_envs='$(zoom_envs)'; \
  zoom_bests='$(foreach e,$(zoom_envs),$(BEST_$e))'; zoom_ylow='$(foreach e,$(zoom_envs),$(word 1,$(zoom_y.$e)))'; \
  zoom_yhigh='$(foreach e,$(zoom_envs),$(word 2,$(zoom_y.$e)))'; band='$(BAND)'; seeds=$(FIGURE_SEEDS); \
  paper_seeds=$(words $(SEEDS)); sweep_n='$(SWEEP_N)'; sweep_eta='$(SWEEP_ETA)'; sweep_e='$(SWEEP_E)'; paper_e='$(paper_e)'; grid_seed=$(SWEEP_SEED); \
  fan_pairs='$(fan_in_ablations)'; long_pairs='$(LONG_PAIRS)'; authors_figure='$(authors_figure)'
# Prints the trainer's path after building it (quietly): only called when a mean must be recomputed.
MAKE_BINARY := $(MAKE) --no-print-directory -s $(MICARL) >&2 && echo $(MICARL)
.PHONY: figures $(FIGURES:%=figure-%) final-values
figures: $(FIGURES:%=figure-%)
$(FIGURES:%=figure-%): figure-%: deps
	@figures/stored_means.sh "$(MAKE_BINARY)" "$(SEEDS)" $(FIGURE_CONFIGS_$*)
	@# final and grid read results/final_seeds.csv: brought up to date first.
	@$(if $(filter final grid,$*),$(MAKE) --no-print-directory final-values)
	@for fmt in png pdf; do \
	  gnuplot -e "$(GNUPLOT_VARS); fmt='$$fmt'" figures/$*.gp 2> >(grep -v 'Cannot find or open file' >&2) || exit 2; \
	done
	@# cairo stamps each PDF with the time it was drawn: a fixed date of the same length keeps the
	@# file's offsets, and the same stored results give the same bytes (no spurious diff to commit).
	@for pdf in figures/$**.pdf; do LC_ALL=C sed -i 's|/CreationDate (D:[0-9]\{14\}Z)|/CreationDate (D:20000101000000Z)|' $$pdf; done
	@echo "figures/$*$(if $(filter ci,$(BAND)),$(if $(filter final,$*),,-ci),).png and .pdf"

# results/final.csv and final_seeds.csv (the final values of every stored configuration at the
# registry's seeds, SEEDS: the paper's five, as the figures and the five-seed verdicts), unless
# results/final.sources shows that the stored runs are the ones they were computed from.
final-values:
	@runs=$$(find results/runs -name 'seed*.csv' | LC_ALL=C sort); \
	if [ ! -f results/final.csv ] || scripts/sources changed results/final.sources $$runs; then \
	  micarl=$$($(MAKE_BINARY)) && $$micarl summarize --final results/final.csv --seeds-out results/final_seeds.csv \
	    --results results --seeds $(SEEDS) && scripts/sources record results/final.sources $$runs; \
	fi

# paper/article.pdf, the replication article: its tables are regenerated from results/ into
# paper/generated/ (never typed by hand); its figures are figures/*.pdf as `make figures` drew
# them. Only this target needs TeX: it installs the Debian packages below when they are missing.
TEX_PACKAGES := texlive-latex-recommended texlive-fonts-recommended latexmk
.PHONY: paper
paper: deps
	@$(MAKE) --no-print-directory DEBIAN_PACKAGES="$(TEX_PACKAGES)" deps
	@$(MAKE) --no-print-directory $(BUILD)/micarl
	@mkdir -p paper/generated
	$(BUILD)/micarl claims $(CLAIMS_ARGS) --latex paper/generated/claims.tex > /dev/null
	$(BUILD)/micarl summarize --final results/final.csv --seeds-out results/final_seeds.csv \
	  --latex paper/generated/final.tex --results results --seeds $(SEEDS)
	$(PAPER_BLOCKS_ENV) paper/blocks.sh
	cd paper && latexmk -pdf -interaction=nonstopmode -halt-on-error -quiet article.tex
	@echo "paper/article.pdf"

# Proof that the stored results come from this code: stored runs run again and compared, every
# column but `seconds` (tests/check_results.sh). A cheap sample by default; ALL=1 for every run.
.PHONY: check-results provenance print-train-args
check-results: deps
	@$(MAKE) --no-print-directory $(BUILD)/micarl
	@CONFIG_DIR=$(CONFIG_DIR) RESULTS_DIR=$(RESULTS) tests/check_results.sh $(BUILD)/micarl $(if $(filter 1,$(ALL)),all,sample)

# A change of structure proved to change no arithmetic on this machine, whatever its instruction
# set: the build at BASE (default: the last commit) and the working tree's, on a fixed sample of
# short runs (tests/same_bytes.sh), byte for byte. BASE is built in build/refactor-base/.
BASE ?= HEAD
.PHONY: check-refactor
check-refactor: deps
	@$(MAKE) --no-print-directory $(BUILD)/micarl
	@commit=$$(git rev-parse --verify -q '$(BASE)^{commit}') || { echo "check-refactor: BASE=$(BASE) is not a commit" >&2; exit 2; }; \
	  dir=build/refactor-base; \
	  if [ "$$(git -C $$dir rev-parse HEAD 2>/dev/null)" != "$$commit" ]; then \
	    rm -rf $$dir; git worktree prune; git worktree add --detach --quiet $$dir $$commit || exit 2; fi; \
	  echo "check-refactor: building $(BASE) ($$(git rev-parse --short $$commit)) in $$dir"; \
	  $(MAKE) --no-print-directory -C $$dir $(BUILD)/micarl > $$dir.log 2>&1 || { tail -n 20 $$dir.log >&2; exit 2; }; \
	  tests/same_bytes.sh $(BUILD)/micarl $$dir/$(BUILD)/micarl build/refactor-scratch

# A stored run without its provenance file (stored before they existed), or whose provenance names a
# build with uncommitted changes, is run again in full and compared like check-results; when the
# bytes are the same, the re-run's provenance goes beside it, saying so. One rule per such run, so
# that `make -j2 provenance` runs two at once.
# Those without a file first.
STORED_RUNS   = $(sort $(wildcard $(RESULTS)/runs/*/seed*.csv $(RESULTS)/runs/sweep/*/seed*.csv))
DIRTY_RUNS    = $(patsubst %.provenance,%.csv,$(shell grep -l '^source_uncommitted_changes = yes' /dev/null \
  $(wildcard $(STORED_RUNS:.csv=.provenance))))
UNPROVEN_RUNS = $(foreach r,$(STORED_RUNS),$(if $(wildcard $(r:.csv=.provenance)),,$r)) $(filter $(DIRTY_RUNS),$(STORED_RUNS))
provenance: $(UNPROVEN_RUNS:%=prove/%)
	@echo "provenance: every stored run under $(RESULTS)/runs has the provenance of a committed source"
prove/%: | $(MICARL)
	@CONFIG_DIR=$(CONFIG_DIR) tests/check_results.sh $(MICARL) --write-provenance $*

# The trainer's arguments for the stored run RUN=$(RESULTS)/runs/.../seedK.csv (the run rule's own),
# for tests/check_results.sh.
print-train-args:
	@echo $(call train_args,$(RUN))

# The registry as make reads it, one variable a line (tests/test_registry.cpp compares it with
# what `micarl claims` reads from the same file); compared: the pairs the claims' ablations compare.
.PHONY: print-registry
print-registry:
	@$(foreach v,ENVS SEEDS MORE_SEEDS FIGURE_SEEDS SWEEP_N SWEEP_ETA SWEEP_E SWEEP_SEED $(ENVS:%=BEST_%) MAIN_CONFIGS N_CONFIGS,echo '$v = $($v)';)
	@echo 'compared = $(ABLATIONS) $(PRECISION_CONFIGS:%=%:bf16) $(fan_in_ablations)'

# ---------------------------------------------------------------------------------------------
# Past one machine (REPRODUCE.md, "Running on a cluster"): the same runs by Slurm or by GNU parallel
# over ssh, each made by the rule above (its name, its checkpoint, its atomic write). The binary is
# built here once and copied into $(SCALEOUT_DIR)/bin under its hash: the jobs run that copy, which
# no rule rebuilds, and rebuilding here changes nothing for them.
#
# RUNS: the runs to consider, as result paths (default: `make runs`'s, then the grid's; for the
# ablations RUNS='$(call runs_of,$(ABLATION_CONFIGS))'); SELECT: a shell pattern on their NAME
# (CONFIG, or sweep/NAME in the grid), e.g. SELECT='micarl-*', SELECT='sweep/*|dqn-*'.
RUNS         = $(PAPER_RUNS) $(SWEEP_RUNS)
SELECT       = *
SCALEOUT_DIR = scaleout
selected_runs = $(call uniq,$(shell set -- $(foreach r,$(RUNS),$(call run_name,$r) $r); \
                  while [ -n "$$1" ]; do case $$1 in ($(SELECT)) echo $$2;; esac; shift 2; done))
uniq = $(if $(1),$(firstword $(1)) $(call uniq,$(filter-out $(firstword $(1)),$(1))))
missing_runs = $(foreach r,$(selected_runs),$(if $(wildcard $r),,$r))
print_lines = $(if $(strip $(1)),printf '%s\n' $(1),true)

# The eval_end column (one evaluation protocol for every algorithm, envs/evaluation.hpp):
# every stored run of `make runs` and of the ablations that was stored before it existed is run
# again in full, and replaces the stored one only if every column it had (but seconds) comes back
# byte for byte (tests/check_results.sh --remake). One rule per run, `make -j2 eval-end` two at a
# time, the paper's main configurations first; a run interrupted resumes from its checkpoint under
# build/remake/. Byte equality needs the instruction set the run was stored with: runs stored for
# another are skipped with a note (their provenance says which). The grid keeps its files.
EVAL_END_ORDER = $(call runs_of,$(MAIN_CONFIGS)) $(PAPER_RUNS) $(call runs_of,$(ABLATION_CONFIGS) $(PRECISION_CONFIGS:%=%-bf16))
.PHONY: eval-end
eval-end:
	@runs=$$(for r in $(call uniq,$(EVAL_END_ORDER)); do \
	  [ -f $$r ] && ! head -n 1 $$r | grep -q ',eval_end$$' && echo remake/$$r; done); \
	echo "eval-end: $$(echo $$runs | wc -w) stored runs without the eval_end column to run again"; \
	[ -z "$$runs" ] || $(MAKE) --no-print-directory $$runs
remake/%: | $(MICARL)
	@CONFIG_DIR=$(CONFIG_DIR) tests/check_results.sh $(MICARL) --remake $*

# The pipeline from runs to figures on a tiny set, for real (tests/pipeline/run): make runs killed
# with SIGKILL and run again gives the files of an uninterrupted run; make figures from a fixture
# tree draws without training and names a missing run; a malformed result is refused by name.
.PHONY: test-pipeline
test-pipeline: deps
	@$(MAKE) --no-print-directory $(BUILD)/micarl
	@tests/pipeline/run $(BUILD)/micarl

# A hostile probe as a suite (tests/faults/run), for real in a scratch folder: every
# byte of a checkpoint flipped, outputs over inputs, FIFOs and devices as inputs, unbounded runs, a
# loose command line, failed writes to stdout; each must give exit 2 with a clear message (or the
# uninterrupted bytes) and leave every stored file as it was. About a minute.
.PHONY: test-faults
test-faults: deps
	@$(MAKE) --no-print-directory $(BUILD)/micarl
	@tests/faults/run $(BUILD)/micarl

.PHONY: list-runs list-all-runs slurm parallel test-scaleout
list-runs:
	@$(call print_lines,$(missing_runs))
list-all-runs:
	@$(call print_lines,$(selected_runs))

# make slurm: one Slurm array of the missing runs, less those still queued by an earlier one; its
# task i makes line i of the array's task list. SLURM_MAX: at most so many tasks at once; SBATCH_OPTS:
# sbatch's options (--partition=, --account=, --mem=, --time= to override the estimate); the time
# limit per task is SLURM_TIME_FACTOR times the longest run's `micarl train --estimate-seconds`,
# plus 5 minutes. SLURM_WAIT=1 waits for the array to end and fails if a run is still missing.
SLURM_MAX         =
SBATCH_OPTS       =
SLURM_TIME_FACTOR = 3
SLURM_WAIT        =
slurm:
	@$(MAKE) --no-print-directory $(BUILD)/micarl
	@set -o pipefail; \
	{ $(foreach r,$(missing_runs),s=$$($(BUILD)/micarl train --estimate-seconds $(call train_args,$r)) && echo "$r $$s" &&) true; } | \
	  SLURM_MAX='$(SLURM_MAX)' SBATCH_OPTS='$(SBATCH_OPTS)' SLURM_TIME_FACTOR='$(SLURM_TIME_FACTOR)' \
	  SLURM_WAIT='$(SLURM_WAIT)' scripts/slurm-submit $(SCALEOUT_DIR) $(BUILD)/micarl RESULTS=$(RESULTS) CONFIG_DIR=$(CONFIG_DIR)

# make parallel HOSTS=...: the selected runs by GNU parallel on the machines HOSTS (its --sshlogin
# list: "node1,node2", "8/node1,:", where ":" is this machine; PARALLEL_SSH="ssh -p 2222" is
# parallel's own setting), PARALLEL_JOBS at once on each (default: its cores). SHARED=1: the machines
# see this folder at the same path; SHARED=0: a job gets the Makefile, the configurations and the
# binary in PARALLEL_WORKDIR (an absolute path there) and its result comes back here. Resumable: the
# list is fixed (a stored run is a no-op), and its joblog in $(SCALEOUT_DIR)/parallel skips the
# jobs done, less those whose result has since been removed.
HOSTS            = :
SHARED           = 1
PARALLEL_JOBS    =
PARALLEL_WORKDIR = /tmp/micarl-runs
parallel:
	@$(MAKE) --no-print-directory $(BUILD)/micarl
	@$(call print_lines,$(selected_runs)) | HOSTS='$(HOSTS)' SHARED='$(SHARED)' PARALLEL_JOBS='$(PARALLEL_JOBS)' \
	  PARALLEL_WORKDIR='$(PARALLEL_WORKDIR)' scripts/parallel-runs $(SCALEOUT_DIR) $(BUILD)/micarl $(RESULTS) $(CONFIG_DIR)

# A one-node Slurm and an ssh server on this machine, in a scratch folder, and the checks of
# tests/scaleout/run on a few runs of seconds (installs slurm-wlm, munge, parallel when missing).
test-scaleout: deps
	@$(MAKE) --no-print-directory $(BUILD)/micarl
	@tests/scaleout/run

# The authors' own code, run at the settings where this reproduction disagrees (make authors-runs),
# and make authors-fixture AUTHORS_CODE=DIR (the fixture of tests/test_authors_iteration.cpp). Optional
# includes: `make parallel SHARED=0` sends a machine this Makefile alone, whose run rules need neither.
-include scripts/authors/authors.mk
-include scripts/fixture/fixture.mk

clean:
	rm -rf build build-portable $(BUILD)

-include $(shell find $(BUILD)/obj -name '*.d' 2>/dev/null)
