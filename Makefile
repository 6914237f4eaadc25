# Quick start: `make demo` runs the main job on a small embedded default,
# `make test` runs the test suite. Both create .venv on first use.
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed
DOCS_STAMP := $(VENV)/.docs-installed

.PHONY: demo test test-install test-slow bench docs clean

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install -q --upgrade pip
	$(BIN)/python -m pip install -q -e '.[test]'
	touch $(STAMP)

demo: $(STAMP)
	$(BIN)/shock demo

test: $(STAMP)
	$(BIN)/python -m pytest -q

# the wheel in a fresh venv and the demo from an empty folder (not in `make test`)
test-install: $(STAMP)
	$(BIN)/python -m pytest -q -m install

test-slow: $(STAMP)
	$(BIN)/python -m pytest -q -m slow

bench: $(STAMP)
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
