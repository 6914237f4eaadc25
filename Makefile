# Quick start: `make demo` runs the main job on a small embedded default,
# `make test` runs the test suite. Both create .venv on first use.
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed
DOCS_STAMP := $(VENV)/.docs-installed
TSTAMP := $(VENV)/.installed-test

.PHONY: demo test test-install test-slow bench docs clean

# Python 3.11's own pip installs a pyproject project in editable mode (no upgrade needed).
# --no-compile: the first import writes the bytecode of the modules it loads, instead of pip
# compiling every module of every dependency (docs/engine-benchmarks.md, "first run")
$(STAMP): pyproject.toml
	@echo "make: installing granular-shock and its dependencies into $(VENV) (first use only)"
	$(PYTHON) -m venv $(VENV)
	@echo "$(BIN)/python -m pip install --no-compile --progress-bar off --disable-pip-version-check -e ."
	@$(BIN)/python -m pip install --no-compile --progress-bar off --disable-pip-version-check -e . & pid=$$!; \
	  s=0; while kill -0 $$pid 2>/dev/null; do sleep 1; s=$$((s + 1)); \
	    if [ $$((s % 8)) -eq 0 ] && kill -0 $$pid 2>/dev/null; then \
	      echo "make: still installing ($$s s)"; fi; done; \
	  wait $$pid
	touch $(STAMP)

# the test extra (pytest, hypothesis, mpmath, dask, ase) only for the targets that test
# (and bench: mpmath): the demo's venv has 24 distributions instead of 50, 640 MB of 732
# (2026-12-21, pip 26.3 on Python 3.11)
$(TSTAMP): $(STAMP)
	$(BIN)/python -m pip install -q --no-compile -e '.[test]'
	touch $(TSTAMP)

demo: $(STAMP)
	$(BIN)/shock demo

test: $(TSTAMP)
	$(BIN)/python -m pytest -q

# the wheel in a fresh venv and the demo from an empty folder (not in `make test`)
test-install: $(TSTAMP)
	$(BIN)/python -m pytest -q -m install

test-slow: $(TSTAMP)
	$(BIN)/python -m pytest -q -m slow

bench: $(TSTAMP)
	$(BIN)/python benchmarks/theory_inversion.py
	$(BIN)/python benchmarks/fitting_errors.py
	$(BIN)/python benchmarks/engine.py
	$(BIN)/python benchmarks/effects.py

# the guide, the reference, the API and the executed example gallery as HTML in
# build/docs/html (installs the docs extra: sphinx, myst-parser); not part of `make test`
$(DOCS_STAMP): $(STAMP)
	$(BIN)/python -m pip install -q -e '.[docs]'
	touch $(DOCS_STAMP)

docs: $(DOCS_STAMP)
	$(BIN)/python docs/build_docs.py

clean:
	rm -rf $(VENV) build *.egg-info
