# icub-cpg: every target sets up .venv itself when it is missing.
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed
export MUJOCO_GL ?= egl

.PHONY: demo test lint bench figures report clean

$(STAMP): pyproject.toml
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e '.[dev]'
	touch $(STAMP)

demo: $(STAMP)
	mkdir -p out
	$(BIN)/icub-cpg crawl --duration 20 --video out/crawl.mp4 --plot out/crawl_gait.png \
		--log out/crawl.npz --json > out/crawl.json
	@cat out/crawl.json
	@echo "demo outputs are in out/ (crawl.mp4 when a renderer is available, crawl_gait.png, crawl.json)"

lint: $(STAMP)
	$(BIN)/ruff check src tests benchmarks experiments
	$(BIN)/ruff format --check src tests benchmarks experiments

test: lint
	$(BIN)/python -m pytest

bench: $(STAMP)
	$(BIN)/icub-cpg bench

figures: $(STAMP)
	mkdir -p docs/figures out
	for f in primitives swing-stance feedback trot infant-features slope-steering robustness \
		scenario-touch; do \
		$(BIN)/icub-cpg figure $$f --out docs/figures/$$f.png || exit 1; \
	done
	$(BIN)/icub-cpg crawl --duration 20 --plot docs/figures/crawl_gait.png \
		--video out/crawl_docs.mp4 --json > /dev/null
	$(BIN)/python -c "import imageio.v3 as i; f = i.imread('out/crawl_docs.mp4'); \
		i.imwrite('docs/figures/crawl_frame.png', f[len(f) // 2])"
	$(BIN)/icub-cpg drum --score examples/scores/basic.yaml --duration 10 \
		--plot docs/figures/drum.png --json > /dev/null
	$(BIN)/icub-cpg gui --no-vision --port 0 --screenshot docs/figures/gui.png
	$(BIN)/icub-cpg gui --world flat --port 0 --screenshot docs/figures/gui-crawl.png \
		--click start --wait 8

report: $(STAMP)
	$(BIN)/python experiments/crawl_report.py
	$(BIN)/python experiments/drum_report.py

clean:
	rm -rf $(VENV) out .pytest_cache .ruff_cache
