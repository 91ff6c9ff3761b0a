# hexlib — two commands on a fresh machine: `make reproduce` and `make test`.
# Each creates .venv from environment.lock when it is missing (or older than the lock).

PYTHON ?= python3
VENV   := .venv
PY     := $(VENV)/bin/python
BUDGET ?= paper
export MUJOCO_GL ?= egl
# Jupyter refuses to start as root unless told; containers and CI run as root.
LAB_ROOT := $(if $(filter 0,$(shell id -u)),--allow-root)
LAB_ARGS ?=
# e.g. make reproduce ARGS='--profile all' (both profiles and notebook 08), ARGS=--fresh (recompute all)
ARGS ?=

.PHONY: reproduce test bench lab lock clean

# Everything installed is pinned and hash-checked: first pip and the build backend (bootstrap.lock),
# then the environment, then hexlib itself, built by that backend without fetching another one.
$(VENV)/.installed: bootstrap.lock environment.lock pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --require-hashes --no-deps -r bootstrap.lock
	$(PY) -m pip install --quiet --require-hashes --no-deps -r environment.lock
	$(PY) -m pip install --quiet --no-deps --no-build-isolation -e .
	touch $@

reproduce: $(VENV)/.installed
	$(PY) -m hexlib reproduce --budget $(BUDGET) $(ARGS)

test: $(VENV)/.installed
	HEXLIB_BUDGET=smoke $(PY) -m pytest -q --durations=25 --nbval-lax -p no:cacheprovider

# The BO benchmark's peers (scikit-optimize, BoTorch) are the `bench` extra, not in the lock;
# torch==2.13.0 takes the CPU build that lies on these machines.
bench: $(VENV)/.installed
	$(PY) -m hexlib.bench sim
	$(PY) -m pip install --quiet torch==2.13.0 botorch scikit-optimize
	$(PY) -m hexlib.bench bo --suite full

# Kernels over IPC (Unix sockets), as hexlib reproduce runs them: over TCP every kernel warns that its
# traffic is unencrypted.
lab: $(VENV)/.installed
	$(VENV)/bin/jupyter lab notebooks/ $(LAB_ROOT) --KernelManager.transport=ipc $(LAB_ARGS)

# Regenerate the lock after editing pyproject.toml (needs uv: `pip install uv`). The lock holds the
# runtime, the test tools and the optional `cluster` extra (its test runs in `make test`).
lock:
	uv pip compile pyproject.toml --extra cluster --python-version 3.11 --generate-hashes \
	    --custom-compile-command "make lock" -o environment.lock
	printf 'pip\nsetuptools>=77\n' | uv pip compile - --python-version 3.11 --generate-hashes \
	    --custom-compile-command "make lock" -o bootstrap.lock

clean:
	rm -rf build .pytest_cache
