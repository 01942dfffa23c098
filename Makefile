# Headless reproduction of Zhao & Lv (2020). `make help` lists the targets.
PY      ?= python3
VENV    := .venv
BIN     := $(VENV)/bin
STAMP   := $(VENV)/.installed
LOCK    := requirements.lock
REPRO   := $(BIN)/repro

FIGS    := fig02 fig03 fig04 fig05 fig06 fig07 fig08 fig09 fig10 fig11 fig12 fig13 fig14
TABS    := table4 table5 table6 table7

.DEFAULT_GOAL := help
.PHONY: help install lock test test-all lint reproduce figures tables report calibrate identify urdf bench benchmark benchmark-full benchmark-mbm benchmark-arms sweep clean $(FIGS) $(TABS)

help: ## list the targets
	@grep -E '^[a-zA-Z0-9_-]+:.*## ' $(MAKEFILE_LIST) | \
	  awk 'BEGIN {FS = ":.*## "}; {printf "  %-12s %s\n", $$1, $$2}'

$(STAMP): pyproject.toml $(wildcard $(LOCK))
	$(PY) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	@if [ -f $(LOCK) ]; then \
	  echo "$(BIN)/python -m pip install --quiet --require-hashes -r $(LOCK)"; \
	  $(BIN)/python -m pip install --quiet --require-hashes -r $(LOCK) && \
	  $(BIN)/python -m pip install --quiet --no-deps -e .; \
	else \
	  echo "no $(LOCK): installing the newest versions pyproject.toml allows (make lock writes one)"; \
	  $(BIN)/python -m pip install --quiet -e '.[dev]'; \
	fi
	$(BIN)/python -m pip check
	$(BIN)/python -m repro.runs.warm
	@touch $(STAMP)

install: $(STAMP) ## create .venv, install the locked versions of requirements.lock and the package, and compile its kernels (re-runs when pyproject.toml or the lock changes)

lock: ## rewrite requirements.lock with the versions .venv has, with their hashes (FRESH=1: the newest that pyproject.toml allows), and install it into .venv
	@test -x $(BIN)/python || { echo "make lock reads the versions of .venv: run make install first"; exit 2; }
	$(BIN)/python -m pip install --quiet uv
	$(BIN)/python -m pip freeze --exclude-editable > $(VENV)/freeze.txt
	$(BIN)/uv pip compile pyproject.toml --extra dev --generate-hashes --universal \
	  --python-version 3.11 --no-header --no-annotate --quiet \
	  $(if $(filter 1,$(FRESH)),,--constraint $(VENV)/freeze.txt) -o $(LOCK)
	$(BIN)/python -m pip install --quiet --require-hashes -r $(LOCK)
	$(BIN)/python -m pip install --quiet --no-deps -e .
	@touch $(STAMP)

lint: $(STAMP) ## ruff over the package and the tests
	$(BIN)/ruff check repro tests

test: lint ## ruff, then the fast tier: unit and property tests of under a second each (not the slow tier)
	$(BIN)/pytest -m "not slow"

test-all: lint ## ruff, then every test: the fast tier and the slow one (the wheel, end-to-end reproduction, signals); what CI runs
	$(BIN)/pytest

reproduce: $(STAMP) ## every figure, table, animation and the sweep, then REPORT.md (plans cached in results/)
	$(REPRO) reproduce

figures: $(STAMP) ## Figures 2-14 into figures/
	$(REPRO) figures

tables: $(STAMP) ## Tables 4-7 into figures/
	$(REPRO) tables

report: $(STAMP) ## REPORT.md (plans what it needs)
	$(REPRO) report

fig02: $(STAMP) ## Fig. 2: the arm's path past one obstacle (Sec. 5.1), plus a PyBullet rendering
	$(REPRO) figures $@
fig03: $(STAMP) ## Fig. 3: joint angles against step, Sec. 5.1
	$(REPRO) figures $@
fig04: $(STAMP) ## Fig. 4: the arm's path past three obstacles (Sec. 5.2), plus a PyBullet rendering
	$(REPRO) figures $@
fig05: $(STAMP) ## Fig. 5: joint angles against step, Sec. 5.2
	$(REPRO) figures $@
fig06: $(STAMP) ## Fig. 6: s_sum, one obstacle (Table 5)
	$(REPRO) figures $@
fig07: $(STAMP) ## Fig. 7: delta-theta_sum, one obstacle
	$(REPRO) figures $@
fig08: $(STAMP) ## Fig. 8: delta-X_sum, one obstacle
	$(REPRO) figures $@
fig09: $(STAMP) ## Fig. 9: s_sum, two obstacles (Table 6)
	$(REPRO) figures $@
fig10: $(STAMP) ## Fig. 10: delta-theta_sum, two obstacles
	$(REPRO) figures $@
fig11: $(STAMP) ## Fig. 11: delta-X_sum, two obstacles
	$(REPRO) figures $@
fig12: $(STAMP) ## Fig. 12: s_sum, three or more obstacles (Table 7)
	$(REPRO) figures $@
fig13: $(STAMP) ## Fig. 13: delta-theta_sum, three or more
	$(REPRO) figures $@
fig14: $(STAMP) ## Fig. 14: delta-X_sum, three or more
	$(REPRO) figures $@
table4: $(STAMP) ## Table 4: the 5.2 path's end positions (md + csv)
	$(REPRO) tables $@
table5: $(STAMP) ## Table 5: the methods compared, one obstacle
	$(REPRO) tables $@
table6: $(STAMP) ## Table 6: two obstacles
	$(REPRO) tables $@
table7: $(STAMP) ## Table 7: three or more obstacles
	$(REPRO) tables $@

calibrate: $(STAMP) ## fit the paper's open choices to its published runs (864 readings, about 1 min): figures/calibration.md, .csv
	$(REPRO) calibrate

identify: $(STAMP) ## score 96,432 readings of the paper's open choices (the virtual target on and off, the inflated ball, Jacobian rules) on Table 4's own steps, merge them into behaviours and plan the 10 most likely forward (also part of reproduce): figures/identify.md, .csv, .json, .png
	$(REPRO) identify

urdf: $(STAMP) ## regenerate urdf/puma560.urdf from the DH table
	$(REPRO) urdf

bench: $(STAMP) ## time the hot paths, each speed target beside its value and its floor, into docs/speed.md (with the machine and date); asserts nothing
	$(BIN)/python -m repro.studies.timing --out docs/speed.md

benchmark: $(STAMP) ## every planner on 400 generated scenarios (40 per obstacle count and family, about 4 min): BENCHMARK.md, figures/benchmark_*.png
	$(REPRO) bench obstacles --quick

benchmark-full: $(STAMP) ## the full benchmark (200 scenarios per obstacle count and family, about 20 min)
	$(REPRO) bench obstacles

benchmark-mbm: $(STAMP) ## every arm planner on MotionBenchMaker's UR5 and Panda problems (10 per scene, both wrist readings): BENCHMARK.md's MotionBenchMaker section, results/mbm.jsonl
	$(REPRO) benchmark-mbm

benchmark-arms: $(STAMP) ## the generated suite (20 scenarios per obstacle count and family) posed to the UR5 and the Panda: their BENCHMARK.md sections
	$(REPRO) bench obstacles --robot ur5 --n 20
	$(REPRO) bench obstacles --robot panda --n 20

sweep: $(STAMP) ## sensitivity of success to b and the link radius: figures/sweep.png, sweep.md
	$(REPRO) sweep scenarios/table5 scenarios/table6 scenarios/table7 --param b=0.5,0.75,1,1.5,2 \
	  --param link_radius=0.03,0.05,0.07 --seeds 0-2 --out results/sweep-b-radius.jsonl \
	  --figure figures/sweep --markdown figures/sweep.md

clean: ## remove generated results (the plan cache)
	rm -rf results .pytest_cache .ruff_cache
