# Two entry points for a fresh machine: `make run` and `make test`. Both create .venv and install the
# pinned dependencies first (idempotent: a second run installs nothing new).
PYTHON ?= python3
VENV ?= .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed
KERNELS := $(VENV)/.kernels
# the modules that compile kernels, found as `oraclenet.kernels.kernel_modules` finds them
KERNEL_SOURCES := $(shell grep -rl --include='*.py' 'from numba import njit' oraclenet)

.PHONY: run test setup lint typecheck openapi clean

$(STAMP): requirements.txt requirements-dev.txt pyproject.toml
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install -q --upgrade pip
	$(BIN)/python -m pip install -q -r requirements-dev.txt
	$(BIN)/python -m pip install -q --no-deps --no-build-isolation -e .
	touch $(STAMP)

# The compiled kernels, into numba's cache (else the first check of each robot kind waits ~20 s), made
# again from scratch whenever a module that compiles kernels changes: numba's cache of a kernel does not
# notice a change to another module's kernel it compiles in (`oraclenet.kernels.clear_kernel_caches`).
$(KERNELS): $(STAMP) $(KERNEL_SOURCES)
	$(BIN)/python -c "from oraclenet.kernels import clear_kernel_caches, compile_kernels; clear_kernel_caches(); compile_kernels()"
	touch $(KERNELS)

setup: $(KERNELS)

run: $(KERNELS)
	$(BIN)/oraclenet up

test: $(KERNELS)
	$(BIN)/python -m pytest -p no:cacheprovider

lint: $(STAMP)
	$(BIN)/ruff check oraclenet runtime service workers tests benchmarks scripts

typecheck: $(STAMP)
	$(BIN)/mypy oraclenet runtime service workers tests benchmarks scripts

openapi: $(STAMP)
	$(BIN)/python scripts/export_openapi.py

clean:
	rm -rf $(VENV) .pytest_cache .mypy_cache
