# `make run` and `make test` each set everything up first (tools/setup.sh is idempotent).
SHELL := /bin/bash
VENV ?= .venv
PY := $(VENV)/bin/python

.PHONY: setup run test lint bench head

setup:
	@bash tools/setup.sh

run: setup
	@bash tools/run-app.sh

test: setup
	@bash tools/run-tests.sh

lint: setup
	@$(VENV)/bin/lint-imports

bench: setup
	@$(PY) -m tools.bench

# Rebuild the committed head asset from Debian's assimp-testmodels (not needed to use fapreview).
head: setup
	@$(PY) meshes/build_head.py
