# Two commands set everything up on a fresh machine with Python >= 3.11:
#   make run    install into .venv and start the service (127.0.0.1:8000, prints the docs URL)
#   make test   install into .venv (with the dev extra) and Debian's postgresql when missing
#               (as root; scripts/install-postgresql.sh), and run every test
PYTHON ?= python3
VENV   ?= .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.installed
DEVSTAMP := $(VENV)/.installed-dev

.PHONY: run test check bench openapi clean postgresql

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

# the robot store tests start their own PostgreSQL server; this installs its binaries
postgresql:
	sh scripts/install-postgresql.sh

test: $(DEVSTAMP) postgresql
	$(PY) -m pytest -n 2 -q

check: $(DEVSTAMP) postgresql
	$(PY) -m ruff check pmc_core app tests bench scripts examples
	$(PY) -m ruff format --check pmc_core app tests bench scripts examples
	$(PY) -m mypy pmc_core app
	$(VENV)/bin/lint-imports
	$(PY) -m pytest -n 2 -q -m "not slow"

bench: $(DEVSTAMP)
	for f in bench/bench_*.py; do $(PY) $$f || exit 1; done

clean:
	rm -rf $(VENV) .pytest_cache .mypy_cache .ruff_cache
