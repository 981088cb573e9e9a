# runpattern — every target creates .venv first if needed. `make help` lists them.
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed

.DEFAULT_GOAL := help
.PHONY: help venv run run-robots figure8 sweep reference check-reference test lint format bench clean

# The reproduction: Table 1 running and the 0.5 m/s walking baseline on the HRP1-class robot.
RUN_SPEC := configs/hrp1_run.yaml
WALK_SPEC := configs/hrp1_walk.yaml
HOP_SPEC := configs/hrp1_hop.yaml
REPORT := reports/hrp1
RUNS := runs
# The speed sweep: 1.0–3.5 m/s with and without the drives' torque limits, 16 held steps.
SWEEP_VARY := --vary gait.speed=1.0,1.5,2.0,2.5,3.0,3.5 --vary sim.torque_limits=false,true
SWEEP_SET := --set pattern.hold_steps=16 --set sim.snapshots=0 --set sim.gif_frames=0

help:  ## List the targets
	@grep -E '^[a-z-]+:.*## ' $(MAKEFILE_LIST) | awk -F':.*## ' '{printf "  make %-16s %s\n", $$1, $$2}'

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e '.[dev]'
	touch $(STAMP)

venv: $(STAMP)  ## Create .venv and install runpattern with its dev tools

run: $(STAMP)  ## The paper's reproduction: solve, simulate run and walk, report into reports/hrp1/
	$(BIN)/runpattern solve $(RUN_SPEC) --out $(RUNS)/hrp1_pattern
	$(BIN)/runpattern simulate $(RUN_SPEC) --out $(RUNS)/hrp1_run
	$(BIN)/runpattern simulate $(WALK_SPEC) --out $(RUNS)/hrp1_walk
	$(BIN)/runpattern report $(RUNS)/hrp1_run --baseline $(RUNS)/hrp1_walk --out $(REPORT)
	$(MAKE) --no-print-directory figure8

# Robots nobody tuned for: each runs (stabilised) and walks with only its robot.yaml
# and specs; reports go to reports/<robot>/ (the walk is the report's baseline).
# A run or walk that falls keeps its log and the report says so (--allow-fallen).
THIRD_PARTY_ROBOTS := talos jvrc1 icub g1 romeo

run-robots: $(STAMP)  ## Run, walk and report each third-party robot into reports/<robot>/
	@for robot in $(THIRD_PARTY_ROBOTS); do \
		$(BIN)/runpattern simulate configs/$${robot}_run.yaml --out $(RUNS)/$${robot}_run --quiet; \
		$(BIN)/runpattern simulate configs/$${robot}_walk.yaml --out $(RUNS)/$${robot}_walk --quiet; \
		$(BIN)/runpattern report $(RUNS)/$${robot}_run --baseline $(RUNS)/$${robot}_walk \
			--out reports/$${robot} --allow-fallen || exit $$?; \
	done

figure8: $(STAMP)  ## Figure 8 analog: paper-mode hopping with and without the landing modification
	$(BIN)/runpattern simulate $(HOP_SPEC) --out $(RUNS)/hrp1_hop --quiet
	$(BIN)/runpattern simulate $(HOP_SPEC) --set sim.landing_modification=false \
		--out $(RUNS)/hrp1_hop_no_landing --quiet
	$(BIN)/runpattern figure8 $(RUNS)/hrp1_hop $(RUNS)/hrp1_hop_no_landing --out $(REPORT)/figure8.png

sweep: $(STAMP)  ## Speed sweep of HRP1 (1.0–3.5 m/s, torque limits off/on) into reports/hrp1/sweep/
	$(BIN)/runpattern sweep $(RUN_SPEC) --simulate $(SWEEP_VARY) $(SWEEP_SET) \
		--workers 2 --out $(RUNS)/hrp1_sweep
	mkdir -p $(REPORT)/sweep
	cp $(RUNS)/hrp1_sweep/*.csv $(RUNS)/hrp1_sweep/*.png $(REPORT)/sweep/

reference: run  ## Regenerate the committed reference report (say why in the commit)
	@echo "reference regenerated in $(REPORT)/: review git diff, commit with the reason"

check-reference: $(STAMP)  ## Rerun the reproduction and compare it with the committed reference
	$(BIN)/runpattern simulate $(RUN_SPEC) --out $(RUNS)/check_run --quiet
	$(BIN)/runpattern simulate $(WALK_SPEC) --out $(RUNS)/check_walk --quiet
	$(BIN)/runpattern report $(RUNS)/check_run --baseline $(RUNS)/check_walk \
		--out $(RUNS)/check_report --check $(REPORT)/requirements.csv --rtol 0.05

test: $(STAMP)  ## Run the test suite
	$(BIN)/python -m pytest -q

lint: $(STAMP)  ## ruff (lint + format check) and mypy
	$(BIN)/ruff check runpattern tests benchmarks robots
	$(BIN)/ruff format --check runpattern tests benchmarks robots
	$(BIN)/mypy

format: $(STAMP)  ## Apply ruff's formatter and autofixes
	$(BIN)/ruff format runpattern tests benchmarks robots
	$(BIN)/ruff check --fix runpattern tests benchmarks robots

bench: $(STAMP)  ## Benchmarks: pattern, IK, engine vs simulate (ratios in one process), make run's total
	$(BIN)/python benchmarks/bench_pattern.py
	$(BIN)/python benchmarks/bench_ik.py
	$(BIN)/python benchmarks/bench_solve.py
	$(BIN)/python benchmarks/bench_csv.py
	$(BIN)/python benchmarks/bench_sim.py
	$(BIN)/python benchmarks/bench_sweep.py
	$(BIN)/python benchmarks/bench_run.py

clean:  ## Remove the virtual environment and caches
	rm -rf $(VENV) .pytest_cache .mypy_cache .ruff_cache .hypothesis
