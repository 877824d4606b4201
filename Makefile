# Two entry points do all the set-up on a fresh machine: `make demo` and `make test`.
SHELL := /bin/bash
PYTHON ?= python3
VENV := .venv
PY := $(VENV)/bin/python
APT_PACKAGES := libeigen3-dev libopencv-dev libgtest-dev
CPP_BUILD := build/cpp
JOBS ?= 2
SUDO := $(shell [ "$$(id -u)" = 0 ] || echo sudo)

.PHONY: all demo test test-cpp test-python install system-deps bench clean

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

## The Python package (and its C++ core) with the test extras, into .venv.
install: system-deps $(PY)
	$(PY) -m pip install -q "scikit-build-core>=0.10" "pybind11>=2.12"
	$(PY) -m pip install -q --no-build-isolation ".[test]"

demo: install
	$(VENV)/bin/bevplan demo --scenario a --out out/demo
	$(VENV)/bin/bevplan demo --scenario haul --out out/demo

## C++ library, gtest suites and the find_package consumer, through ctest.
test-cpp: system-deps
	cmake -S . -B $(CPP_BUILD) -DBEVPLAN_BUILD_TESTS=ON -DCMAKE_BUILD_TYPE=Release >/dev/null
	cmake --build $(CPP_BUILD) -j $(JOBS)
	cd $(CPP_BUILD) && ctest --output-on-failure -j $(JOBS)

test-python: install
	$(PY) -m pytest

test: test-cpp test-python

## Benchmarks against peers (installs the bench extra: pyastar2d, tcod, scikit-image, OpenCV).
bench: install
	$(PY) -m pip install -q --no-build-isolation ".[test,bench]"
	$(PY) benchmarks/stage_timing.py
	$(PY) benchmarks/peers.py --out out/bench/peers.md

clean:
	rm -rf build out $(VENV)
