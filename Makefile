# MicaRL reproduction package. `make help` lists the targets.
#
# Build: C++17, -O3 -march=native (the binary is tuned to the machine that builds it; results
# are deterministic for a given binary). -ffp-contract=off keeps a*b+c as two roundings, as
# NumPy computes it, so the environments match Gymnasium exactly.

SHELL    := /bin/bash
CXX      ?= g++
CXXFLAGS ?= -std=c++17 -O3 -march=native -ffp-contract=off -DNDEBUG -Wall -Wextra -Wno-unused-parameter
CPPFLAGS += -Isrc -Ienvs -isystem /usr/include/eigen3 -MMD -MP
LDLIBS   += -lboost_program_options

BUILD    := build
LIB_SRC  := $(filter-out src/main.cpp,$(wildcard src/*.cpp)) $(wildcard envs/*.cpp)
TEST_SRC := $(wildcard tests/test_*.cpp)
LIB_OBJ  := $(LIB_SRC:%.cpp=$(BUILD)/obj/%.o)
TEST_OBJ := $(TEST_SRC:%.cpp=$(BUILD)/obj/%.o)

# Debian packages the project needs; `make deps` installs the missing ones (sudo if not root).
DEBIAN_PACKAGES := g++ make libeigen3-dev libboost-program-options-dev doctest-dev gnuplot-nox

.PHONY: all deps test bench help clean
.DEFAULT_GOAL := all

all: deps
	@$(MAKE) --no-print-directory $(BUILD)/micarl

help:
	@echo "make               build build/micarl (installs missing Debian packages first)"
	@echo "make test          build and run the test suite (doctest)"
	@echo "make bench         single-thread speed figures, one 'bench: NAME VALUE UNIT' line each"
	@echo "make deps          install the missing Debian packages: $(DEBIAN_PACKAGES)"
	@echo "make clean         remove build/"

deps:
	@missing=""; for p in $(DEBIAN_PACKAGES); do \
	  dpkg-query -W -f='$${Status}' $$p 2>/dev/null | grep -q 'install ok installed' || missing="$$missing $$p"; \
	done; \
	if [ -n "$$missing" ]; then \
	  echo "installing Debian packages:$$missing"; \
	  if [ "$$(id -u)" -eq 0 ]; then sudo=""; else sudo="sudo"; fi; \
	  $$sudo apt-get update -qq && DEBIAN_FRONTEND=noninteractive $$sudo apt-get install -y -qq --no-install-recommends $$missing; \
	fi

$(BUILD)/micarl: $(BUILD)/obj/src/main.o $(LIB_OBJ)
	$(CXX) $(CXXFLAGS) -o $@ $^ $(LDLIBS)

$(BUILD)/tests: $(TEST_OBJ) $(LIB_OBJ)
	$(CXX) $(CXXFLAGS) -o $@ $^ $(LDLIBS)

BENCH_OBJ := $(patsubst %.cpp,$(BUILD)/obj/%.o,tests/bench.cpp $(wildcard tests/bench_*.cpp))
$(BUILD)/bench: $(BENCH_OBJ) $(LIB_OBJ)
	$(CXX) $(CXXFLAGS) -o $@ $^ $(LDLIBS)

$(BUILD)/obj/%.o: %.cpp
	@mkdir -p $(dir $@)
	$(CXX) $(CPPFLAGS) $(CXXFLAGS) -c -o $@ $<

# The suite ends with doctest's summary and a plain "N passed, N failed" line.
test: deps
	@$(MAKE) --no-print-directory $(BUILD)/tests $(BUILD)/micarl
	@set -o pipefail; $(BUILD)/tests | tee $(BUILD)/tests.log; status=$$?; \
	  awk '/test cases:/ { for (i = 1; i <= NF; i++) { if ($$i == "passed") p = $$(i-1); if ($$i == "failed") f = $$(i-1) } } \
	       END { printf "tests: %d passed, %d failed\n", p, f }' $(BUILD)/tests.log; exit $$status

bench: deps
	@$(MAKE) --no-print-directory $(BUILD)/bench
	@$(BUILD)/bench

clean:
	rm -rf $(BUILD)

-include $(shell find $(BUILD)/obj -name '*.d' 2>/dev/null)
