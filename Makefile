# Numerical wave–current flume: top-level entry points.
#   make demo   set up, run the default case end to end (gencase → engine → postproc), print where results are
#   make test   set up, build the engine (CPU; CUDA too when nvcc is present), run every test
# Set-up is part of both: Debian packages (apt-get, only if something is missing), a .venv with pinned
# Python packages from PyPI, and the engine built with CMake in Release with OpenMP.

SHELL      := /bin/bash
PYTHON     ?= python3
VENV       := .venv
VPY        := $(VENV)/bin/python
BUILD      := build/engine
ENGINE     := $(BUILD)/wcf-engine
JOBS       ?= $(shell nproc)
DEMO_CASE  ?= cases/dam_break.xml
DEMO_DIR   ?= demo-output
PYTEST_ARGS ?=

.PHONY: all setup deps venv engine test test-engine test-python test-fuzz fuzz demo bench-cpu clean

all: engine

setup: deps venv engine

# Debian packages the build needs; installed only when missing (root on this kind of machine).
deps:
	@bash scripts/install-deps

$(VENV)/.stamp: requirements.lock gencase/pyproject.toml postproc/pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(VPY) -m pip install -q --upgrade pip
	$(VPY) -m pip install -q -r requirements.lock
	$(VPY) -m pip install -q --no-deps --config-settings editable_mode=compat -e gencase -e postproc
	touch $@

venv: $(VENV)/.stamp

$(BUILD)/CMakeCache.txt:
	cmake -S engine -B $(BUILD) -DCMAKE_BUILD_TYPE=Release

engine: deps $(BUILD)/CMakeCache.txt
	cmake --build $(BUILD) -j $(JOBS)

test-engine: engine
	ctest --test-dir $(BUILD) --output-on-failure -j $(JOBS)

test-python: venv engine
	@bash scripts/install-test-deps
	WCF_ENGINE=$(abspath $(ENGINE)) $(VPY) -m pytest -q tests $(PYTEST_ARGS)

# Coverage-guided fuzzing of the input readers, bounded in time (docs/fuzzing.md); longer by hand:
# make fuzz FUZZ_SECONDS=600
FUZZ_SECONDS ?= 10
test-fuzz fuzz: venv
	JOBS=$(JOBS) bash scripts/fuzz --seconds $(FUZZ_SECONDS)

test: test-engine test-python test-fuzz

demo: venv engine
	@bash scripts/demo $(DEMO_CASE) $(DEMO_DIR)

bench-cpu: venv engine
	@bash scripts/bench-cpu

clean:
	rm -rf build $(DEMO_DIR)
