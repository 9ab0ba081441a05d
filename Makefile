# parsph: `make run` and `make test` set up what is missing, then run.
VENV := .venv
PY := $(VENV)/bin/python
export OMPI_ALLOW_RUN_AS_ROOT := 1
export OMPI_ALLOW_RUN_AS_ROOT_CONFIRM := 1
export OMPI_MCA_rmaps_base_oversubscribe := 1

.PHONY: setup run test test-fast bench clean

setup:
	@bash scripts/setup.sh

# the main job: the sloshing tank on 2 ranks, one numba thread each
run: setup
	mpirun -n 2 --oversubscribe -x NUMBA_NUM_THREADS=1 $(VENV)/bin/parsph cases/sloshing.yaml --output sloshing.h5

test: setup
	$(PY) -m pytest -q

test-fast: setup
	$(PY) -m pytest -q -m "not slow"

bench: setup
	NUMBA_NUM_THREADS=1 $(PY) scripts/bench.py

clean:
	rm -rf $(VENV) .pytest_cache *.h5
