# mjcrash: two commands do all the set-up on a fresh machine.
#   make demo   installs mjcrash into .venv and runs the default scene
#   make test   installs mjcrash with its test extras and runs the tests
PYTHON ?= python3
VENV ?= .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed

.PHONY: demo test install bench clean

$(BIN)/python:
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip

$(STAMP): $(BIN)/python pyproject.toml setup.py mjcrash/plugin/elements.c
	$(BIN)/python -m pip install --quiet -e ".[test]"
	touch $(STAMP)

install: $(STAMP)

demo: $(STAMP)
	$(BIN)/mjcrash demo --out out/demo

test: $(STAMP)
	$(BIN)/python -m pytest -q

bench: $(STAMP)
	$(BIN)/python analysis/bench_core.py

clean:
	rm -rf $(VENV) build out *.egg-info mjcrash/_elements*.so
