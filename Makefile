# The README's two commands: `make demo` and `make test`. Both set themselves up on a fresh clone.
PYTHON ?= python3
VENV   := .venv
PY     := $(VENV)/bin/python
PIP    := $(PY) -m pip
DEMO_OUT ?= demo-out
# pytest workers: two cores here; `make test JOBS=1` runs serially.
JOBS   ?= 2

.PHONY: demo test lint bench clean venv

$(VENV)/bin/python:
	$(PYTHON) -m venv $(VENV)
	$(PIP) install --quiet --upgrade pip

# `make demo` needs the simulators' env and plots; `make test` every extra (the cluster one too: tests/cluster).
$(VENV)/.installed: pyproject.toml | $(VENV)/bin/python
	$(PIP) install --quiet -e '.[sim,plots]'
	touch $@

$(VENV)/.installed-dev: pyproject.toml | $(VENV)/bin/python
	$(PIP) install --quiet -e '.[dev,sim,web,plots,mujoco,cluster]'
	touch $@ $(VENV)/.installed

venv: $(VENV)/.installed

demo: $(VENV)/.installed
	$(VENV)/bin/soccerdecide --help > /dev/null
	$(VENV)/bin/soccerdecide demo --out $(DEMO_OUT)

lint: $(VENV)/.installed-dev
	$(VENV)/bin/ruff check src tests benchmarks

test: $(VENV)/.installed-dev lint
	$(PY) -m pytest -n $(JOBS) --durations=15

bench: $(VENV)/.installed-dev
	$(PY) benchmarks/run.py $(ONLY)

clean:
	rm -rf $(VENV) $(DEMO_OUT) .pytest_cache .ruff_cache
