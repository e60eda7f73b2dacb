# icub-cpg: every target sets up .venv itself when it is missing.
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed
export MUJOCO_GL ?= egl

.PHONY: demo test lint bench figures clean

$(STAMP): pyproject.toml
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e '.[dev]'
	touch $(STAMP)

demo: $(STAMP)
	mkdir -p out
	for f in primitives swing-stance feedback trot; do \
		$(BIN)/icub-cpg figure $$f --out out/$$f.png || exit 1; \
	done
	@echo "demo outputs are in out/"

lint: $(STAMP)
	$(BIN)/ruff check src tests benchmarks
	$(BIN)/ruff format --check src tests benchmarks

test: lint
	$(BIN)/python -m pytest

bench: $(STAMP)
	$(BIN)/icub-cpg bench

figures: $(STAMP)
	mkdir -p docs/figures
	for f in primitives swing-stance feedback trot; do \
		$(BIN)/icub-cpg figure $$f --out docs/figures/$$f.png || exit 1; \
	done

clean:
	rm -rf $(VENV) out .pytest_cache .ruff_cache
