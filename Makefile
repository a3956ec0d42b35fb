# Two commands set everything up on a fresh machine with Python >= 3.11:
#   make run    install into .venv and start the service (127.0.0.1:8000, prints the docs URL)
#   make test   install into .venv (with the dev extra) and the Debian packages the tests
#               drive when missing (chromium, postgresql; as root: scripts/system-packages.sh),
#               and run every test
PYTHON ?= python3
VENV   ?= .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.installed
DEVSTAMP := $(VENV)/.installed-dev

.PHONY: run test check bench openapi clean system-packages

$(PY):
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip

$(STAMP): pyproject.toml | $(PY)
	$(PY) -m pip install --quiet -e .
	touch $@

$(DEVSTAMP): pyproject.toml | $(PY)
	$(PY) -m pip install --quiet -e ".[dev]"
	touch $@ $(STAMP)

run: $(STAMP)
	$(PY) -m app

openapi: $(STAMP)
	$(PY) -m app.openapi

# Debian packages some tests drive for real (chromium, postgresql), installed when missing
system-packages:
	bash scripts/system-packages.sh

test: $(DEVSTAMP) system-packages
	$(PY) -m pytest -n 2 -q

check: $(DEVSTAMP) system-packages
	$(PY) -m ruff check pmc_core app tests bench scripts examples
	$(PY) -m ruff format --check pmc_core app tests bench scripts examples
	$(PY) -m mypy pmc_core app
	$(VENV)/bin/lint-imports
	$(PY) -m pytest -n 2 -q -m "not slow"

bench: $(DEVSTAMP)
	bash scripts/system-packages.sh --bench
	for f in bench/bench_*.py; do $(PY) $$f || exit 1; done

clean:
	rm -rf $(VENV) .pytest_cache .mypy_cache .ruff_cache
