# The two setup commands: `make book` (build and point at the book) and `make test` (every test).
SHELL := /bin/bash
PYTHON ?= python3.11
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed
REPO_URL ?=
BOOK_FLAGS := -W -n --keep-going

.PHONY: lock practice-pages book book-practice book-pdf test test-book-pdf test-layers test-helpers test-notebooks test-book test-practice test-browser test-live vendor lab execute bench exam exams moodle figures clean

# The virtual environment, made from the lock requirements.txt (every transitive version pinned; remade
# when it changes), then the project's own package on top, without dependencies of its own.
$(STAMP): requirements.txt pyproject.toml
	@test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet -r requirements.txt
	$(BIN)/python -m pip install --quiet --no-deps -e .
	@touch $(STAMP)

# Recompile the lock from the direct pins in requirements.in (kept versions stay unless a pin moves);
# `make lock UPGRADE=1` moves every transitive version to the newest that fits. Commit both files.
lock: $(STAMP)
	$(BIN)/pip-compile --quiet $(if $(UPGRADE),--upgrade) --allow-unsafe --strip-extras --no-emit-find-links \
	  --no-emit-index-url --no-emit-trusted-host --output-file=requirements.txt requirements.in

figures: $(STAMP)
	$(BIN)/python scripts/make_figures.py

# The Practice part (book/practice/) from the seeds of helpers.publish.pages.SEEDS; commit the result.
practice-pages: $(STAMP)
	$(BIN)/python scripts/make_practice_pages.py

# The book's own copies of MathJax, require.js and the widget manager, at the versions pinned in
# assets/package-lock.json, copied into assets/dist/ (the book's html_extra_path): no page needs a CDN.
NPM ?= npm
NODE_STAMP := assets/node_modules/.package-lock.json
VENDOR_STAMP := assets/dist/vendor/VERSIONS.json
$(NODE_STAMP): assets/package.json assets/package-lock.json
	@command -v $(NPM) >/dev/null || { echo "npm is missing: apt-get install nodejs npm"; exit 1; }
	$(NPM) ci --prefix assets --no-audit --no-fund --ignore-scripts --loglevel=error
	@touch $@
$(VENDOR_STAMP): $(NODE_STAMP) scripts/vendor_assets.py $(STAMP)
	$(BIN)/python scripts/vendor_assets.py
vendor: $(VENDOR_STAMP)

# Debian's Chromium for the browser and live tests (Playwright's own browser download fails here).
CHROMIUM := /usr/bin/chromium
SUDO := $(shell [ "$$(id -u)" = 0 ] || echo sudo)
$(CHROMIUM):
	$(SUDO) apt-get update -qq
	DEBIAN_FRONTEND=noninteractive $(SUDO) apt-get install -y -qq chromium

# Debian's poppler-utils: pdftotext reads the generated exams' PDFs back in the tests.
PDFTOTEXT := /usr/bin/pdftotext
$(PDFTOTEXT):
	$(SUDO) apt-get update -qq
	DEBIAN_FRONTEND=noninteractive $(SUDO) apt-get install -y -qq poppler-utils

# Build the HTML book from the stored notebook outputs (never re-executed here).
book: $(STAMP) figures vendor
	@if [ -n "$(REPO_URL)" ]; then \
	  cfg=$$($(BIN)/python scripts/book_config.py --repo-url "$(REPO_URL)"); \
	  $(BIN)/jupyter-book build . $(BOOK_FLAGS) --config $$cfg; \
	else \
	  $(BIN)/jupyter-book build . $(BOOK_FLAGS); \
	fi
	@echo; echo "The book is built. Open: file://$(CURDIR)/_build/html/index.html"

# The book without the solutions, for exam practice: no solution dropdowns, and a table of contents
# without the worked notebooks and the corrections (scripts/book_config.py). PRACTICE_DIR: where to.
PRACTICE_DIR ?= _build/practice
book-practice: $(STAMP) figures vendor
	cfg=$$($(BIN)/python scripts/book_config.py --practice --out $(PRACTICE_DIR)/_config.yml); \
	$(BIN)/jupyter-book build . $(BOOK_FLAGS) --config $$cfg --toc $$(dirname $$cfg)/_toc.yml \
	  --path-output $(PRACTICE_DIR)
	@echo; echo "Practice edition built. Open: file://$(abspath $(PRACTICE_DIR))/_build/html/index.html"

# The whole book as one PDF, printed by the exams' headless Chromium (helpers.publish.pdf), offline: the
# one-page build (--builder singlehtml; scripts/book_config.py --pdf), then scripts/book_pdf.py (panels
# as their stored pictures, print styles, page numbers). EDITION=practice: the practice edition, without
# solutions. PDF_DIR: where to (the build goes in PDF_DIR/EDITION/, the PDF and its formula report beside it).
EDITION ?= full
PDF_DIR ?= _build/pdf
PDF_NAME = robotics2-book$(if $(filter practice,$(EDITION)),-practice)
book-pdf: $(STAMP) figures vendor $(CHROMIUM)
	@case "$(EDITION)" in full|practice) ;; *) echo "EDITION must be full or practice, got '$(EDITION)'"; exit 2;; esac
	cfg=$$($(BIN)/python scripts/book_config.py --pdf $(if $(filter practice,$(EDITION)),--practice) \
	  --out $(PDF_DIR)/$(EDITION)/config/_config.yml); \
	$(BIN)/jupyter-book build . $(BOOK_FLAGS) --builder singlehtml --config $$cfg \
	  $(if $(filter practice,$(EDITION)),--toc $$(dirname $$cfg)/_toc.yml) --path-output $(PDF_DIR)/$(EDITION) >/dev/null
	$(BIN)/python scripts/book_pdf.py --build $(PDF_DIR)/$(EDITION)/_build/singlehtml --out $(PDF_DIR)/$(PDF_NAME).pdf \
	  --report $(PDF_DIR)/$(PDF_NAME).formulas.json

# In this order: the layer contract, helpers, notebooks (nbval), the book build, the practice edition, the
# built book in Chromium, the live panels.
test: test-layers test-helpers test-notebooks test-book test-practice test-book-pdf test-browser test-live

# pytest-xdist: the helpers, browser and live suites in two worker processes, for CI's two cores (a browser
# worker drives its own Chromium and serves the book itself, a live one starts its own JupyterLab; the helpers suite hands out whole files,
# --dist loadfile, so that a module's fixture, fifty verified variants say, is built once). XDIST= runs
# them in one process, as before.
XDIST ?= -n 2

# A lower layer of src/helpers never imports a higher one (.importlinter).
test-layers: $(STAMP)
	$(BIN)/lint-imports --no-cache

# (Chromium, pdftotext and the vendored MathJax: tests/test_practice_exam.py prints an exam to PDF.)
test-helpers: $(STAMP) $(CHROMIUM) $(PDFTOTEXT) vendor
	$(BIN)/python -m pytest -q $(XDIST) $(if $(XDIST),--dist loadfile) tests --ignore=tests/browser --ignore=tests/live --ignore=tests/book --ignore=tests/pdf

test-notebooks: $(STAMP)
	$(BIN)/python scripts/test_notebooks.py

test-book: $(STAMP) figures vendor
	$(BIN)/jupyter-book build . $(BOOK_FLAGS)

# `make book-practice` into a temporary folder: no worked-solution page, link or solution text (tests/book).
test-practice: $(STAMP) figures vendor
	$(BIN)/python -m pytest -q -p no:cacheprovider tests/book

# `make book-pdf`, both editions, into a temporary folder, read back with pdftotext (tests/pdf).
test-book-pdf: $(STAMP) figures vendor $(CHROMIUM) $(PDFTOTEXT)
	$(BIN)/python -m pytest -q -p no:cacheprovider tests/pdf

# Every page of _build/html in Chromium, offline (tests/browser); failing pages: _build/browser-failures/.
test-browser: $(STAMP) $(CHROMIUM) test-book
	$(BIN)/python -m pytest -q -p no:cacheprovider $(XDIST) tests/browser

# JupyterLab on 127.0.0.1: every exercise notebook run, each panel's sliders moved by keyboard (tests/live).
test-live: $(STAMP) $(CHROMIUM)
	$(BIN)/python -m pytest -q -rs -p no:cacheprovider $(XDIST) tests/live

# Re-execute every notebook in place, storing outputs and widget state (commit the result).
execute: $(STAMP)
	$(BIN)/python scripts/execute_notebooks.py $(NOTEBOOKS)

# JupyterLab on the notebooks, for a classroom session, that asks no host but itself: jupyter/ holds its
# settings (no news, no update check, no PyPI, root allowed for root only), first on JUPYTER_CONFIG_PATH.
# LAB_DIR: the folder to open; LAB_ARGS: more flags (the live test: port, token, --no-browser).
LAB_DIR ?= notebooks/
lab: $(STAMP)
	JUPYTER_CONFIG_PATH="$(CURDIR)/jupyter$${JUPYTER_CONFIG_PATH:+:$$JUPYTER_CONFIG_PATH}" \
	  exec $(BIN)/jupyter lab $(LAB_DIR) $(LAB_ARGS)

bench: $(STAMP)
	$(BIN)/python benchmarks/run.py

# A generated four-exercise exam: pages, figures, answers.json and both PDFs in _build/exams/$(SEED)/
# (OUT=dir elsewhere). `python -m helpers.practice variant ex2 --seed 7` does one exercise.
# FAMILIES=ex1,ex5,ex6,ex8: any registered families instead of the June 2024 four; NO_PDF=1: HTML only.
SEED ?= 2025
exam: $(STAMP) vendor $(CHROMIUM)
	$(BIN)/python -m helpers.practice exam --seed $(SEED) $(if $(OUT),--out $(OUT)) \
	  $(if $(FAMILIES),--families $(FAMILIES)) $(if $(NO_PDF),--no-pdf)

# A class set: one exam per seed (in parallel, one worker per core) and its key, key.csv and key.json,
# in _build/exams/set-<first>-<last>/ (OUT=dir elsewhere). `python -m helpers.practice grade` grades it.
SEEDS ?= 2025-2054
exams: $(STAMP) vendor $(CHROMIUM)
	$(BIN)/python -m helpers.practice exams --seeds $(SEEDS) $(if $(OUT),--out $(OUT)) \
	  $(if $(FAMILIES),--families $(FAMILIES)) $(if $(NO_PDF),--no-pdf)

# A Moodle XML question bank (one Cloze question per family and seed, a category per family), in
# _build/moodle/bank-$(SEEDS).xml (OUT=file elsewhere).
moodle: $(STAMP)
	@mkdir -p _build/moodle
	$(BIN)/python -m helpers.practice moodle --seeds $(SEEDS) --out $(or $(OUT),_build/moodle/bank-$(SEEDS).xml) \
	  $(if $(FAMILIES),--families $(FAMILIES))

clean:
	rm -rf _build book/_generated
