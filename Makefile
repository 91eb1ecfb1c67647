# robotschemas: every target sets up .venv (idempotently) before it runs.
PYTHON ?= $(shell command -v python3.11 || command -v python3)
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed-stamp
SYSSTAMP := $(VENV)/.system-stamp

.PHONY: demo test bench lint setup system clean

setup: $(STAMP) $(SYSSTAMP)

$(STAMP): pyproject.toml
	@test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	@$(BIN)/python -m pip install --quiet --disable-pip-version-check -e '.[dev]'
	@touch $(STAMP)

# System tools (graphviz `dot` for SVG pictures, headless chromium and its driver for the
# browser view's tests and screenshots, `spin` for the benchmark peer).
# Installed through apt where we are root and apt exists; otherwise a note is printed
# and the features that need them say so clearly when used.
$(SYSSTAMP): $(STAMP)
	@$(BIN)/python tools/system_deps.py graphviz:dot chromium:chromium chromium-driver:chromedriver
	@touch $(SYSSTAMP)

demo: setup
	@$(BIN)/python -m robotschemas.demo

test: setup
	$(BIN)/ruff check src tests bench
	$(BIN)/mypy
	$(BIN)/python -m pytest

lint: setup
	$(BIN)/ruff check src tests bench
	$(BIN)/mypy

bench: setup
	@$(BIN)/python tools/system_deps.py spin:spin
	@$(BIN)/python -m bench

clean:
	rm -rf $(VENV) build *.egg-info src/*.egg-info .pytest_cache .mypy_cache .ruff_cache
