# gesture_learning — every command a user needs. Each target installs what is missing first (idempotent).
SHELL := /bin/bash
.DEFAULT_GOAL := help
SETUP := scripts/setup

.PHONY: help setup build test demo bench train clean flakiness-gate
help:
	@echo "make demo    install what is missing, build, run the main job"
	@echo "make test    install what is missing, build, run every test (gtest, rostest, pytest)"
	@echo "make build   install what is missing and build the workspace build/.ws/"
	@echo "make bench   run the benchmarks, write bench/results.json"
	@echo "make train   record datasets in the simulator and train every shipped model (models/)"
	@echo "make clean   remove the workspace and generated outputs"
	@echo "make flakiness-gate [RUNS=5]  make test in RUNS fresh clones of HEAD, one after another; lists every failure"

setup:
	@bash $(SETUP)/install_deps.sh

build: setup
	@bash $(SETUP)/build.sh

test: build
	@bash $(SETUP)/run_tests.sh

demo: build
	@bash $(SETUP)/demo.sh

bench: build
	@bash $(SETUP)/bench.sh

train: build
	@bash $(SETUP)/train.sh

flakiness-gate: setup
	@bash $(SETUP)/flakiness_gate.sh $(or $(RUNS),5)

clean:
	rm -rf build results
