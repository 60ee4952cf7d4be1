# Two commands for a fresh clone: `make run` (set up, then the main job) and
# `make test` (set up, then the test suite; `make test-fast` leaves out the
# tests marked slow, those that run LAMMPS or Snakemake, in under a minute).
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
CORES ?= 2

.PHONY: setup run test test-fast test-cluster lint config-docs benchmark benchmark-throughput benchmark-msa clean

$(BIN)/powderbed: pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/pip install --quiet --upgrade pip
	$(BIN)/pip install --quiet -e ".[dev]"
	touch $@

setup: $(BIN)/powderbed

run: setup
	$(BIN)/snakemake --cores $(CORES)

# a test file per worker, so that a module fixture (the finished run of
# tests/test_workflow.py) runs once
test: setup
	$(BIN)/pytest -q -n $(CORES) --dist loadfile -m "not cluster"

test-fast: setup
	$(BIN)/pytest -q -n $(CORES) --dist loadfile -m "not slow and not cluster"

# a one-node Slurm on this machine (as root: it installs Debian's slurm-wlm,
# slurmdbd, munge and mariadb-server if missing), the tests marked cluster
# through workflow/profiles/slurm, then Slurm stopped, also on a failure
test-cluster: setup
	trap 'tests/cluster/slurm.sh stop' EXIT; \
	tests/cluster/slurm.sh start && $(BIN)/pytest -q -m cluster -s tests/test_cluster.py

lint: setup
	$(BIN)/ruff check src tests workflow/scripts benchmarks
	$(BIN)/snakefmt --check Snakefile workflow/rules
	$(BIN)/snakemake --lint

# config/README.md's tables, from the schema and the config files
config-docs: setup
	$(BIN)/python -m powderbed.config_reference > config/README.md

benchmark: setup
	$(BIN)/python benchmarks/bench_spreading.py

# a spreading run's throughput: the reference, before and after each speed-up (about 30 min, alone)
benchmark-throughput: setup
	$(BIN)/python benchmarks/bench_throughput.py

benchmark-msa: setup
	$(BIN)/pip install --quiet -e ".[bench]"
	$(BIN)/python benchmarks/bench_msa_vs_clump.py

clean:
	rm -rf results .snakemake
