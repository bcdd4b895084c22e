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

# Slide decks, one per notebook chapter in _toc.yml, rendered with the
# templates/rlnotes_reveal nbconvert template into $(BUILD)/html/slides/ (next
# to the book, so the links between them are relative), with reveal.js and
# MathJax copied from node_modules: no network needed to view them.
SLIDES_CMD = $(BIN)/python scripts/slides.py build

# Web assets (reveal.js, MathJax) pinned in package-lock.json.
NODE_STAMP := node_modules/.package-lock.json

EXECUTE_CMD = $(BIN)/jupyter nbconvert --to notebook --execute --inplace \
	--ExecutePreprocessor.kernel_name=python3 \
	--ExecutePreprocessor.timeout=600 \
	--ExecutePreprocessor.record_timing=False

.PHONY: venv env web-assets book html slides slides-pdf test lint unit nbval \
	book-strict browser execute clean distclean lock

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

web-assets: $(NODE_STAMP)

$(NODE_STAMP): package.json package-lock.json
	npm ci --ignore-scripts --no-audit --no-fund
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
	$(LOCKENV)/bin/pip-compile --quiet --allow-unsafe --extra bench --strip-extras \
		--no-emit-index-url --no-emit-find-links -c requirements.lock \
		-o requirements-bench.lock pyproject.toml

## Build ---------------------------------------------------------------------

book: html slides slides-pdf

html: $(STAMP) $(NODE_STAMP)
	$(BIN)/jupyter-book build . $(JB_FLAGS)
	@echo "book: $(BUILD)/html/index.html"

slides: $(STAMP) $(NODE_STAMP)
	$(SLIDES_CMD)
	@echo "slides: $(BUILD)/html/slides/"

# PDF handouts: headless Chromium prints each deck's ?print-pdf view. Without
# /usr/bin/chromium this says so and skips (fails if RLNOTES_REQUIRE_BROWSER=1).
slides-pdf: slides
	$(BIN)/python scripts/slides.py pdf

## Tests ---------------------------------------------------------------------

test: lint unit nbval book-strict slides slides-pdf browser

lint: $(STAMP)
	$(BIN)/ruff check $(LINT_PATHS)
	$(BIN)/ruff format --check $(LINT_PATHS)
	$(BIN)/python scripts/nbcheck.py $(NOTEBOOKS)

# pytest exits 5 when it collects no tests; that is not a failure here.
unit: $(STAMP)
	$(BIN)/pytest tests --ignore=tests/browser || { rc=$$?; [ $$rc -eq 5 ] && echo "unit: no tests collected"; \
		[ $$rc -eq 5 ]; }

nbval: $(STAMP)
	$(BIN)/pytest --nbval --nbval-current-env -p no:cacheprovider book/

book-strict: $(STAMP) $(NODE_STAMP)
	$(BIN)/jupyter-book build . $(STRICT_FLAGS)

# Every page and deck in headless Chromium with the network cut off (needs
# the built book). Skipped with a message when /usr/bin/chromium is missing,
# unless RLNOTES_REQUIRE_BROWSER=1 (as in .ci/run). Screenshots go to
# $(BUILD)/screenshots/.
browser: $(STAMP)
	$(BIN)/pytest tests/browser

## Mutation testing (not part of `make test`) --------------------------------

# How many small code changes (mutants) the unit tests catch, per core module:
# scripts/mutate.py forks one child per mutant and runs only the tests that call
# the mutated function. Equivalent mutants, with reasons, are listed in
# scripts/mutate_equivalent.txt. MUTATE_MODULES=policies,dp runs some modules only.
MUTATE_MODULES ?=
MUTATE_JOBS ?= 2
.PHONY: mutate
mutate: $(STAMP)
	$(BIN)/python scripts/mutate.py --jobs $(MUTATE_JOBS) \
		$(if $(MUTATE_MODULES),--modules $(MUTATE_MODULES))

## Maintenance ---------------------------------------------------------------

# Re-run every notebook in place; stored outputs are then what nbval checks.
execute: $(STAMP)
	$(EXECUTE_CMD) $(NOTEBOOKS)
	$(BIN)/python scripts/nbcheck.py --fix $(NOTEBOOKS)

clean:
	rm -rf $(BUILD)

distclean: clean
	rm -rf $(VENV) node_modules .pytest_cache .ruff_cache src/*.egg-info
