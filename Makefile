# The two setup commands: `make book` (build and point at the book) and `make test` (every test).
SHELL := /bin/bash
PYTHON ?= python3.11
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed
REPO_URL ?=
BOOK_FLAGS := -W -n --keep-going

.PHONY: book book-practice test test-helpers test-notebooks test-book lab execute bench figures clean

# The virtual environment, made from requirements.txt (and remade when it changes).
$(STAMP): requirements.txt pyproject.toml
	@test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -r requirements.txt
	@touch $(STAMP)

figures: $(STAMP)
	$(BIN)/python scripts/make_figures.py

# Build the HTML book from the stored notebook outputs (never re-executed here).
book: $(STAMP) figures
	@if [ -n "$(REPO_URL)" ]; then \
	  cfg=$$($(BIN)/python scripts/book_config.py --repo-url "$(REPO_URL)"); \
	  $(BIN)/jupyter-book build . $(BOOK_FLAGS) --config $$cfg; \
	else \
	  $(BIN)/jupyter-book build . $(BOOK_FLAGS); \
	fi
	@echo; echo "The book is built. Open: file://$(CURDIR)/_build/html/index.html"

# The same book without the solutions, for exam practice.
book-practice: $(STAMP) figures
	cfg=$$($(BIN)/python scripts/book_config.py --practice --out _build/practice/_config.yml); \
	$(BIN)/jupyter-book build . $(BOOK_FLAGS) --config $$cfg --path-output _build/practice
	@echo; echo "Practice edition built. Open: file://$(CURDIR)/_build/practice/_build/html/index.html"

test: test-helpers test-notebooks test-book

test-helpers: $(STAMP)
	$(BIN)/python -m pytest -q tests

test-notebooks: $(STAMP)
	$(BIN)/python scripts/test_notebooks.py

test-book: $(STAMP) figures
	$(BIN)/jupyter-book build . $(BOOK_FLAGS)

# Re-execute every notebook in place, storing outputs and widget state (commit the result).
execute: $(STAMP)
	$(BIN)/python scripts/execute_notebooks.py $(NOTEBOOKS)

# JupyterLab on the notebooks, for a classroom session.
lab: $(STAMP)
	$(BIN)/jupyter lab notebooks/

bench: $(STAMP)
	$(BIN)/python benchmarks/run.py

clean:
	rm -rf _build book/_generated
