# Two commands for a fresh clone (only Python 3.11 and pip needed):
#   make results   run the default study (quick profile): cases, tables, figures, report
#   make test      run the test suite
# Both create .venv and install the package into it when missing.
PYTHON ?= $(shell command -v python3.11 || command -v python3)
VENV   ?= .venv
BIN     = $(VENV)/bin
STAMP   = $(VENV)/.sphflume-installed
CORES  ?= 2
export NUMBA_CACHE_DIR ?= $(CURDIR)/.numba_cache
# rules call the `sphflume` command: put the venv first on PATH
export PATH := $(CURDIR)/$(BIN):$(PATH)

.PHONY: results test venv lint dryrun benchmark validate clean

venv: $(STAMP)

$(STAMP): pyproject.toml
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --upgrade pip
	$(BIN)/python -m pip install -e '.[test]'
	touch $(STAMP)

results: $(STAMP)
	$(BIN)/snakemake --cores $(CORES) --profile workflow/profiles/local

test: $(STAMP)
	$(BIN)/python -m pytest -n $(CORES) --dist loadfile tests

lint: $(STAMP)
	$(BIN)/snakemake --lint

dryrun: $(STAMP)
	$(BIN)/snakemake -n --cores $(CORES)

benchmark: $(STAMP)
	$(BIN)/python benchmarks/bench_core.py

# wave-generation checks in a flat flume (minutes each; the regular wave at dx = H/5 with
# gauges to 2 wavelengths took 52 min on one thread; numbers in validation/README.md)
validate: $(STAMP)
	$(BIN)/python validation/coupling_bichromatic.py --dx 0.025 --calibrate; a=$$?; \
	$(BIN)/python validation/second_order_harmonics.py --dx 0.02 --sponge 1 --window-periods 6 --threads 2; b=$$?; \
	$(BIN)/python validation/regular_wave.py --dx 0.012 --gauges-to 4.1 --threads 2; c=$$?; \
	$(BIN)/python validation/absorption.py --dx 0.03; d=$$?; \
	$(BIN)/python validation/level_drift.py --dx 0.04; e=$$?; \
	$(BIN)/python validation/toe_corner.py --run --jobs 2; f=$$?; \
	$(BIN)/python validation/lone_particles.py --run; g=$$?; \
	$(BIN)/python validation/face_probes.py --run --jobs 2; h=$$?; \
	$(BIN)/python validation/standing_wave.py --run --jobs 2; i=$$?; \
	$(BIN)/python validation/still_tank_spread.py --run --jobs 2; j=$$?; \
	$(BIN)/python validation/rearrangement_fronts.py --dx 0.025; k=$$?; \
	$(BIN)/python validation/sponge_reflection.py --dx 0.04; l=$$?; \
	exit $$((a || b || c || d || e || f || g || h || i || j || k || l))

clean:
	rm -rf results/study results/cases results/tables results/figures results/logs .snakemake
