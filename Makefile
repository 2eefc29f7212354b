# Shortcuts for machines that have make; the README's two commands need only bash:
# `bash tools/run-app.sh` and `bash tools/run-tests.sh` each set everything up first.
SHELL := /bin/bash
VENV ?= .venv
PY := $(VENV)/bin/python

.PHONY: setup run test lint bench head

setup:
	@bash tools/setup.sh

run:
	@bash tools/run-app.sh

test:
	@bash tools/run-tests.sh

lint: setup
	@$(VENV)/bin/lint-imports
	@$(PY) tools/lint.py

bench: setup
	@$(PY) -m tools.bench

# Rebuild the committed head asset from Debian's assimp-testmodels (not needed to use fapreview).
head: setup
	@$(PY) meshes/build_head.py
