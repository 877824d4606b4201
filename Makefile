# Two entry points do all the set-up on a fresh machine: `make demo` and `make test`.
SHELL := /bin/bash
PYTHON ?= python3
VENV := .venv
PY := $(VENV)/bin/python
APT_PACKAGES := libeigen3-dev libopencv-dev libgtest-dev
CPP_BUILD := build/cpp
# CMake and ctest come from PyPI into the venv, so nothing beyond a compiler and Python is assumed.
CMAKE := $(VENV)/bin/cmake
CTEST := $(abspath $(VENV)/bin/ctest)
JOBS ?= 2
SUDO := $(shell [ "$$(id -u)" = 0 ] || echo sudo)

.PHONY: all demo test test-cpp test-python install tools system-deps bench sanitize stress lint clean

all: test

## System packages from Debian, installed only when missing.
system-deps:
	@dpkg -s $(APT_PACKAGES) >/dev/null 2>&1 || { \
	  echo "Installing $(APT_PACKAGES)"; \
	  $(SUDO) apt-get update -qq && \
	  DEBIAN_FRONTEND=noninteractive $(SUDO) apt-get install -y -qq --no-install-recommends $(APT_PACKAGES); }

$(PY):
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install -q --upgrade pip

## Build tools into .venv: CMake (with ctest), scikit-build-core, pybind11.
tools: $(PY)
	$(PY) -m pip install -q "cmake>=3.18" "scikit-build-core>=0.10" "pybind11>=2.12"

## The Python package (and its C++ core) with the test extras, into .venv.
install: system-deps tools
	$(PY) -m pip install -q --no-build-isolation ".[test]"

demo: install
	$(VENV)/bin/bevplan demo --scenario a --out out/demo
	$(VENV)/bin/bevplan demo --scenario haul --out out/demo
	$(VENV)/bin/bevplan demo --scenario pocket --out out/demo

## C++ library, gtest suites and the find_package consumer, through ctest.
test-cpp: system-deps tools
	$(CMAKE) -S . -B $(CPP_BUILD) -DBEVPLAN_BUILD_TESTS=ON -DCMAKE_BUILD_TYPE=Release >/dev/null
	$(CMAKE) --build $(CPP_BUILD) -j $(JOBS)
	cd $(CPP_BUILD) && $(CTEST) --output-on-failure -j $(JOBS)

test-python: install
	$(PY) -m pytest

test: test-cpp test-python

## Benchmarks against peers (installs the bench extra: pyastar2d, tcod, scikit-image, OpenCV,
## OMPL); each script writes its dated tables into docs/benchmarks/.
bench: install
	$(PY) -m pip install -q --no-build-isolation ".[test,bench]"
	$(CMAKE) -S . -B $(CPP_BUILD) -DBEVPLAN_BUILD_TESTS=ON -DBEVPLAN_BUILD_BENCHMARKS=ON >/dev/null
	$(CMAKE) --build $(CPP_BUILD) -j $(JOBS) --target field_bench
	$(PY) benchmarks/stage_timing.py --repeats 9 --out docs/benchmarks/stages.md
	$(PY) benchmarks/peers.py --repeats 9 --out docs/benchmarks/peers.md
	$(PY) benchmarks/tight_manoeuvres.py --repeats 3 --out docs/benchmarks/tight-manoeuvres.md
	$(PY) benchmarks/tight_manoeuvres.py --scenes yards --repeats 3 --out docs/benchmarks/open-yards.md
	$(PY) benchmarks/targets.py --repeats 5 --out docs/benchmarks/targets.md
	$(PY) benchmarks/closed_loop.py --seeds 10 --out docs/benchmarks/closed-loop.md
	$(PY) benchmarks/cancel_latency.py --repeats 3 --out docs/benchmarks/cancel-latency.md

## The C++ tests under AddressSanitizer + UndefinedBehaviorSanitizer, then the threaded ones under
## ThreadSanitizer, then valgrind memcheck. valgrind runs one thread at a time, and without
## --fair-sched a thread that sleeps (the cancellation test's) waits for the busy one to finish.
sanitize: system-deps tools
	@command -v valgrind >/dev/null || { $(SUDO) apt-get update -qq && DEBIAN_FRONTEND=noninteractive $(SUDO) apt-get install -y -qq --no-install-recommends valgrind; }
	$(CMAKE) -S . -B build/sanitize -DBEVPLAN_BUILD_TESTS=ON -DBEVPLAN_SANITIZE=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
	$(CMAKE) --build build/sanitize -j $(JOBS)
	cd build/sanitize && BEVPLAN_TIME_SCALE=3 ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 $(CTEST) --output-on-failure -j $(JOBS)
	$(CMAKE) -S . -B build/tsan -DBEVPLAN_BUILD_TESTS=ON -DBEVPLAN_SANITIZE_THREAD=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
	$(CMAKE) --build build/tsan -j $(JOBS) --target test_heading_astar test_planner test_path_clearance
	BEVPLAN_TIME_SCALE=3 TSAN_OPTIONS="halt_on_error=1 suppressions=$(CURDIR)/tests/cpp/tsan.supp" build/tsan/tests/cpp/test_heading_astar --gtest_brief=1
	BEVPLAN_TIME_SCALE=3 TSAN_OPTIONS="halt_on_error=1 suppressions=$(CURDIR)/tests/cpp/tsan.supp" build/tsan/tests/cpp/test_planner --gtest_brief=1
	TSAN_OPTIONS="halt_on_error=1 suppressions=$(CURDIR)/tests/cpp/tsan.supp" build/tsan/tests/cpp/test_path_clearance --gtest_brief=1
	$(CMAKE) -S . -B $(CPP_BUILD) -DBEVPLAN_BUILD_TESTS=ON -DCMAKE_BUILD_TYPE=Release >/dev/null
	$(CMAKE) --build $(CPP_BUILD) -j $(JOBS)
	for t in $$(find $(CPP_BUILD)/tests/cpp -maxdepth 1 -type f -executable -name 'test_*'); do \
	  echo "valgrind $$t"; \
	  BEVPLAN_SWEEP_COUNT=20 BEVPLAN_TIME_SCALE=50 valgrind --quiet --fair-sched=yes --error-exitcode=1 --leak-check=full --errors-for-leak-kinds=definite --show-possibly-lost=no $$t --gtest_brief=1 || exit 1; done

## Linters and formatters: ruff (lint, format check) and mypy (strict) on the Python,
## clang-format and clang-tidy (.clang-format, .clang-tidy) on the C++, and no function over
## 80 lines in the library, the binding or the package (lizard).
LINT_APT := clang-format clang-tidy
LINT_PIP := "ruff>=0.6" "mypy>=1.10" "lizard>=1.17"
CPP_FILES = $(shell git ls-files 'cpp/*.cpp' 'cpp/*.hpp' 'bindings/*.cpp' 'tests/cpp/*.cpp' \
              'tests/cpp/*.hpp' 'examples/cpp/*.cpp' 'benchmarks/cpp/*.cpp')
PY_DIRS := python tests/python benchmarks
lint: install
	@dpkg -s $(LINT_APT) >/dev/null 2>&1 || { $(SUDO) apt-get update -qq && \
	  DEBIAN_FRONTEND=noninteractive $(SUDO) apt-get install -y -qq --no-install-recommends $(LINT_APT); }
	$(PY) -m pip install -q $(LINT_PIP)
	$(VENV)/bin/ruff check $(PY_DIRS)
	$(VENV)/bin/ruff format --check $(PY_DIRS)
	$(VENV)/bin/mypy
	$(PY) -m mypy.stubtest bevplan._core --allowlist tests/stubtest/allowlist.txt
	$(VENV)/bin/lizard --length 80 --CCN 25 --warnings_only cpp/src bindings python/bevplan
	clang-format --dry-run --Werror $(CPP_FILES)
	$(CMAKE) -S . -B $(CPP_BUILD) -DBEVPLAN_BUILD_TESTS=ON -DCMAKE_BUILD_TYPE=Release \
	  -DCMAKE_EXPORT_COMPILE_COMMANDS=ON >/dev/null
	ls cpp/src/*.cpp | xargs -P $(JOBS) -n 2 clang-tidy -p $(CPP_BUILD) --quiet --extra-arg=-std=c++17

## Long runs: the seeded C++ sweep, many property cases, 100,000 plans with memory watched.
stress: install test-cpp
	BEVPLAN_SWEEP_COUNT=20000 BEVPLAN_SWEEP_MAX_SIDE=500 $(CPP_BUILD)/tests/cpp/test_random_sweep --gtest_brief=1
	BEVPLAN_SWEEP_COUNT=50000 $(CPP_BUILD)/tests/cpp/test_jump_point_search --gtest_brief=1
	BEVPLAN_HYPOTHESIS_EXAMPLES=2000 BEVPLAN_HYPOTHESIS_MAX_SIDE=500 $(PY) -m pytest -q tests/python/test_properties.py
	$(PY) benchmarks/stress.py --queries 100000

clean:
	rm -rf build out $(VENV)
