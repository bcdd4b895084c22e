# rlnotes — build and test pipeline. Every tool runs from .venv/bin, so no
# activation is needed.  `make book` = set up + build; `make test` = all checks.

SHELL := /bin/bash
.SHELLFLAGS := -eu -o pipefail -c
.DEFAULT_GOAL := book

PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed

NOTEBOOKS := $(sort $(wildcard book/*.ipynb))
LINT_PATHS := src tests book scripts
BUILD := _build

# Determinism for everything that runs notebook code (make execute, nbval):
# fixed hash seed, the venv's own kernelspecs ahead of any user-level ones.
export PYTHONHASHSEED := 0
export JUPYTER_PREFER_ENV_PATH := 1
export PYDEVD_DISABLE_FILE_VALIDATION := 1

JB_FLAGS ?=
STRICT_FLAGS := --warningiserror --nitpick --keep-going --all

# Slide decks, one per notebook. Change this one variable to use a custom
# template (e.g. add `--template rlnotes`).
SLIDES_CMD = $(BIN)/jupyter nbconvert --to slides --output-dir $(BUILD)/slides \
	$(NOTEBOOKS)

EXECUTE_CMD = $(BIN)/jupyter nbconvert --to notebook --execute --inplace \
	--ExecutePreprocessor.kernel_name=python3 \
	--ExecutePreprocessor.timeout=600 \
	--ExecutePreprocessor.record_timing=False

.PHONY: venv env book html slides test lint unit nbval book-strict execute \
	clean distclean lock

## Environment ---------------------------------------------------------------

venv env: $(STAMP)

$(STAMP): requirements.lock pyproject.toml
	@if [ ! -x $(BIN)/python ]; then \
		echo "creating $(VENV) with $$($(PYTHON) --version)"; \
		$(PYTHON) -m venv $(VENV); \
	fi
	$(BIN)/python -m pip install --quiet -r requirements.lock
	$(BIN)/python -m pip install --quiet --no-deps -e .
	$(BIN)/python -m ipykernel install --sys-prefix --name python3 \
		--display-name "Python 3 (ipykernel)" >/dev/null
	touch $@

# Re-resolve the lock (only when dependencies in pyproject.toml change), in a
# throwaway venv so pip-tools never lands in .venv.
LOCKENV := $(BUILD)/lockenv
lock:
	test -x $(LOCKENV)/bin/pip-compile || { $(PYTHON) -m venv $(LOCKENV) && \
		$(LOCKENV)/bin/python -m pip install --quiet pip-tools==7.7.0; }
	$(LOCKENV)/bin/pip-compile --quiet --allow-unsafe --extra dev --strip-extras \
		--no-emit-index-url --no-emit-find-links \
		-o requirements.lock pyproject.toml

## Build ---------------------------------------------------------------------

book: html slides

html: $(STAMP)
	$(BIN)/jupyter-book build . $(JB_FLAGS)
	@echo "book: $(BUILD)/html/index.html"

slides: $(STAMP)
	$(SLIDES_CMD)
	@echo "slides: $(BUILD)/slides/"

## Tests ---------------------------------------------------------------------

test: lint unit nbval book-strict slides

lint: $(STAMP)
	$(BIN)/ruff check $(LINT_PATHS)
	$(BIN)/ruff format --check $(LINT_PATHS)
	$(BIN)/python scripts/nbcheck.py $(NOTEBOOKS)

# pytest exits 5 when it collects no tests; that is not a failure here.
unit: $(STAMP)
	$(BIN)/pytest tests || { rc=$$?; [ $$rc -eq 5 ] && echo "unit: no tests collected"; \
		[ $$rc -eq 5 ]; }

nbval: $(STAMP)
	$(BIN)/pytest --nbval --nbval-current-env -p no:cacheprovider book/

book-strict: $(STAMP)
	$(BIN)/jupyter-book build . $(STRICT_FLAGS)

## Maintenance ---------------------------------------------------------------

# Re-run every notebook in place; stored outputs are then what nbval checks.
execute: $(STAMP)
	$(EXECUTE_CMD) $(NOTEBOOKS)
	$(BIN)/python scripts/nbcheck.py --fix $(NOTEBOOKS)

clean:
	rm -rf $(BUILD)

distclean: clean
	rm -rf $(VENV) .pytest_cache .ruff_cache src/*.egg-info
