# Two commands do all set-up on a fresh machine: `make demo` and `make test`.
# Both create .venv/ when it is missing and install the project into it.

VENV   ?= .venv
PYTHON ?= python3
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.installed-stamp

.PHONY: setup browser demo lint test test-loaded soak bench clean

# The editor's browser tests drive Debian's own Chromium (nothing downloads a browser).
SUDO := $(shell [ "$$(id -u)" = 0 ] || echo sudo)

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

browser:
	@if [ ! -x /usr/bin/chromium ] || [ ! -x /usr/bin/chromedriver ]; then \
	    echo "installing Debian's chromium and chromium-driver for the editor's browser tests"; \
	    $(SUDO) apt-get update -q && DEBIAN_FRONTEND=noninteractive $(SUDO) apt-get install -y -q chromium chromium-driver; \
	fi

# Static checks first (seconds), then the whole suite.
lint: $(STAMP)
	$(VENV)/bin/ruff check compiler pelea_py sim_robot bench tests scripts
	$(VENV)/bin/mypy
	$(PY) scripts/check_imports.py

test: $(STAMP) browser lint
	$(PY) -m pytest

# The same suite with both cores kept busy by another process: it must pass there too.
test-loaded: $(STAMP) browser lint
	$(PY) scripts/with_load.py $(PY) -m pytest

bench: $(STAMP)
	$(PY) -m bench.many_sessions
	$(PY) -m bench

soak: $(STAMP)
	$(PY) -m pytest -m soak -o addopts=""

clean:
	rm -rf out runs .pytest_cache test-output
