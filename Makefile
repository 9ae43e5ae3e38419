# Two commands do all set-up on a fresh machine: `make demo` and `make test`.
# Both create .venv/ when it is missing and install the project into it.

VENV   ?= .venv
PYTHON ?= python3
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.installed-stamp

.PHONY: setup demo test soak bench clean

$(PY):
	$(PYTHON) -m venv $(VENV)

$(STAMP): pyproject.toml | $(PY)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet -e ".[test]"
	touch $(STAMP)

setup: $(STAMP)

demo: $(STAMP)
	$(VENV)/bin/pelea run rehabilitation --set sim_robot.command_duration=0.3 \
	    --inject-after correct-pose "patient-left p1"

test: $(STAMP)
	$(PY) -m pytest

bench: $(STAMP)
	$(PY) -m bench

soak: $(STAMP)
	$(PY) -m pytest -m soak -o addopts=""

clean:
	rm -rf out runs .pytest_cache
