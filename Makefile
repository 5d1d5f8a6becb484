# The two commands of the README: `make book` and `make test`.
# Both create .venv (if missing) and install requirements.txt into it first.

PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed
export PATH := $(abspath $(BIN)):$(PATH)
export MPLBACKEND := Agg

.PHONY: book test bench clean help

help:
	@echo "make book   build the HTML site into _build/html (warnings are errors)"
	@echo "make test   unit tests, doctests and every notebook of _toc.yml (nbval)"
	@echo "make bench  timings of the library's hot paths"
	@echo "make clean  remove _build (keeps .venv)"

$(BIN)/python:
	$(PYTHON) -m venv $(VENV)

$(STAMP): requirements.txt pyproject.toml | $(BIN)/python
	$(BIN)/python -m pip install --upgrade pip
	$(BIN)/python -m pip install -r requirements.txt
	touch $(STAMP)

book: $(STAMP)
	$(BIN)/jupyter-book build . -W -n --keep-going

test: $(STAMP)
	$(BIN)/python -m pytest -rs

bench: $(STAMP)
	$(BIN)/python benchmarks/bench.py

clean:
	rm -rf _build
