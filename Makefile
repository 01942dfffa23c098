# Headless reproduction of Zhao & Lv (2020). `make help` lists the targets.
PY      ?= python3
VENV    := .venv
BIN     := $(VENV)/bin
STAMP   := $(VENV)/.installed

.DEFAULT_GOAL := help
.PHONY: help install test lint reproduce urdf bench clean

help: ## list the targets
	@grep -E '^[a-zA-Z0-9_-]+:.*## ' $(MAKEFILE_LIST) | \
	  awk 'BEGIN {FS = ":.*## "}; {printf "  %-12s %s\n", $$1, $$2}'

$(STAMP): pyproject.toml
	$(PY) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e '.[dev]'
	@touch $(STAMP)

install: $(STAMP) ## create .venv and install the package with its dev extra (re-runs only when pyproject.toml changes)

lint: $(STAMP) ## ruff over the package and the tests
	$(BIN)/ruff check repro tests

test: lint ## ruff, then the test suite
	$(BIN)/pytest

urdf: $(STAMP) ## regenerate urdf/puma560.urdf from the DH table
	$(BIN)/repro urdf

reproduce: $(STAMP) ## regenerate the paper's results
	$(BIN)/repro check paper-5.1
	$(BIN)/repro check paper-5.2

bench: $(STAMP) ## time the hot paths (27-candidate step, whole plans); asserts nothing
	$(BIN)/python -m repro.bench

clean: ## remove generated results
	rm -rf results .pytest_cache .ruff_cache
