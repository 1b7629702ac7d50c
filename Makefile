# gaitfractal: one-command set-up and runs. Every target bootstraps .venv from
# environment.lock (hash-pinned) when it is missing or older than the lock: pip installs
# the lock's uv (its hashes checked), and uv installs the rest of the lock, hash-checked
# too (about 5 s where pip takes 35: docs/method.md §6.2); INSTALLER=pip, or a machine
# with no uv wheel, installs the rest of the lock with pip. Any failed step stops the
# install with its error and leaves no stamp (the next target starts again from an empty
# .venv). The packages are byte-compiled at install, on every core (compileall -j0; the
# installers' own compile is serial or includes the packages' test suites, a third of the
# files, which no job imports): where PYTHONDONTWRITEBYTECODE is set (this project's CI)
# nothing is cached later, so without it every Snakemake job would compile its imports
# anew (about 5 s a job instead of 1).
# Third-party warnings while compiling (MFDFA's docstring escapes) are not shown.
PYTHON ?= python3.11
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed
# How .venv is installed from environment.lock: uv (falls back to pip) or pip
INSTALLER ?= uv
PIP    := $(BIN)/python -m pip install --quiet --disable-pip-version-check --no-compile
UV     := $(BIN)/uv pip install --quiet --python $(BIN)/python
JOBS   ?= 2
# Extra config overrides, e.g. make reproduce CONFIG="mirror=/srv/physionet/files"
CONFIG ?=
SMK    := $(BIN)/snakemake -j$(JOBS)
# The environment the Snakefile gives its jobs (glibc's allocator keeps large freed
# blocks: docs/method.md §6.1), for what the Makefile runs without Snakemake
JOBENV  = env $$($(BIN)/python -m gaitfractal._jobenv)
# The database of a run (the report is written beside its results): from CONFIG, or umwdb
DB     := $(or $(patsubst database=%,%,$(filter database=%,$(CONFIG))),umwdb)
# The report covers the default targets plus the optional analyses already run for DB
EXTRAS = $(strip $(if $(wildcard results/$(1)/tables/multifractality.tsv),multifractality) \
  $(if $(wildcard results/$(1)/sensitivity/sensitivity.tsv),sensitivity) \
  $(if $(wildcard results/model/calibration/coverage.tsv),calibrate))
REPORT = $(SMK) --report results/$(1)/report.html all $(call EXTRAS,$(1))
# Where `make readme` pastes the generated blocks (gaitfractal readme FILE BLOCKFILE --block NAME)
PASTE      = $(BIN)/gaitfractal readme
RESULTS_MD := docs/results.md
CLUSTER_MD := docs/cluster.md
# Wall time of a target's recipe, written to results/timings/<name>.s for `make readme`
TIMINGS := results/timings
T0      := t0=$$(date +%s)
TSAVE    = rc=$$?; mkdir -p $(TIMINGS); [ $$rc -ne 0 ] || echo $$(( $$(date +%s) - t0 )) > $(TIMINGS)/$(or $(TNAME),$@).s; exit $$rc

.PHONY: all help reproduce demo demo-study time-demo calibrate calibrate-shared calibrate-shared-f0n test test-slurm bench levels report refresh readme config lint lock clean

all: reproduce

## List the targets (this text); variables: CONFIG="key=value ...", JOBS=2, PYTHON=python3.11,
## INSTALLER=uv (or pip)
help:
	@awk '/^## /{doc = doc ? doc " " substr($$0, 4) : substr($$0, 4); next} /^# /{next} \
	  /^[a-z][a-z0-9-]*:/{if (doc) {split($$0, t, ":"); \
	  printf "  make %-10s %s\n", t[1], doc}; doc=""; next} {doc=""}' $(MAKEFILE_LIST)

$(STAMP): environment.lock pyproject.toml
	@command -v $(PYTHON) >/dev/null || { echo "error: $(PYTHON) not found; install Python 3.11 or run 'make PYTHON=/path/to/python3.11 ...'" >&2; exit 1; }
	@case "$(INSTALLER)" in uv|pip) ;; *) echo "error: INSTALLER=$(INSTALLER); use uv or pip" >&2; exit 1;; esac
	@$(T0); set -e; rm -rf $(VENV); $(PYTHON) -m venv $(VENV); \
	awk '/^uv==/ {u = 1} {print > (u ? "$(VENV)/uv.lock" : "$(VENV)/pip.lock")} \
	  u && !/\\$$/ {u = 0}' environment.lock; \
	if [ "$(INSTALLER)" = uv ] && $(PIP) --require-hashes --no-deps -r $(VENV)/uv.lock && [ -x $(BIN)/uv ]; then \
	  $(UV) --require-hashes -r environment.lock; \
	  $(UV) --no-deps --no-build-isolation -e .; \
	else \
	  if [ "$(INSTALLER)" = uv ]; then echo "note: uv could not be installed here; installing with pip (slower)" >&2; fi; \
	  $(PIP) --require-hashes -r $(VENV)/pip.lock; \
	  $(PIP) --no-deps --no-build-isolation -e .; \
	fi; \
	$(BIN)/python -W ignore -m compileall -q -j0 -x '/tests?/' $$($(BIN)/python -c 'import sysconfig; print(sysconfig.get_path("purelib"))'); \
	mkdir -p $(TIMINGS); echo $$(( $$(date +%s) - t0 )) > $(TIMINGS)/install.s
	@touch $(STAMP)

.PHONY: venv
## The environment alone: .venv from environment.lock (hash-checked), the package editable
venv: $(STAMP)

## The paper, from PhysioNet (needs network, or CONFIG="mirror=DIR"), then its report
reproduce: TNAME = reproduce-$(DB)
reproduce: $(STAMP)
	@$(T0); $(SMK) $(if $(CONFIG),--config $(CONFIG)) && \
	$(call REPORT,$(DB)) $(if $(CONFIG),--config $(CONFIG)); $(TSAVE)

## The whole pipeline offline, on the synthetic cohort (with the shared fit), then its report
demo: $(STAMP)
	@$(T0); $(SMK) --config database=synthetic fit_shared=true $(CONFIG) && \
	$(call REPORT,synthetic) --config database=synthetic fit_shared=true $(CONFIG); $(TSAVE)

.PHONY: sensitivity multifractality
## One-at-a-time sensitivity of h0, sigma and verdicts to estimator and cleaning choices
sensitivity: TNAME = sensitivity-$(DB)
sensitivity: $(STAMP)
	@$(T0); $(SMK) sensitivity $(if $(CONFIG),--config $(CONFIG)); $(TSAVE)

## The multifractality check (wavelet leaders, MFDFA, Struzik vs surrogates; pass CONFIG)
multifractality: TNAME = multifractality-$(DB)
multifractality: $(STAMP)
	@$(T0); $(SMK) multifractality $(if $(CONFIG),--config $(CONFIG)) && \
	$(call REPORT,$(DB)) multifractality $(if $(CONFIG),--config $(CONFIG)); $(TSAVE)

## Coverage of the engine's intervals on cohorts of known truth (about 20 min on 2 cores; results/model/calibration/)
calibrate: $(STAMP)
	@$(T0); $(SMK) calibrate $(if $(CONFIG),--config $(CONFIG)); $(TSAVE)

## Re-read SHA256SUMS.txt and re-fetch only missing or changed files (pass the same CONFIG)
refresh: $(STAMP)
	$(SMK) refresh $(if $(CONFIG),--config $(CONFIG))

## The HTML report of a run, results/<database>/report.html (pass the same CONFIG)
report: $(STAMP)
	$(call REPORT,$(DB)) $(if $(CONFIG),--config $(CONFIG))

## Write the config schema and config/config.yaml from the settings (src/gaitfractal/settings/)
config: $(STAMP)
	$(BIN)/python -m gaitfractal._config_files

## Paste the last runs' numbers into docs/results.md (and cluster.md; timings: README.md)
readme: $(STAMP)
	$(PASTE) $(RESULTS_MD) $(firstword $(wildcard results/umwdb/tables/headline.md) results/synthetic/tables/headline.md)
	@if [ -f results/gait-maturation-db/tables/headline.md ]; then \
	  $(PASTE) $(RESULTS_MD) results/gait-maturation-db/tables/headline.md --block maturation; fi
	@if [ -f results/model/paper_model.md ]; then \
	  $(PASTE) $(RESULTS_MD) results/model/paper_model.md --block paper_model; fi
	@if [ -f results/model/lyapunov.md ]; then \
	  $(PASTE) $(RESULTS_MD) results/model/lyapunov.md --block chaos; fi
	@if [ -f results/model/estimator_fgn.md ]; then \
	  $(PASTE) $(RESULTS_MD) results/model/estimator_fgn.md --block estimator; fi
	@{ for d in gait-maturation-db synthetic umwdb; do f=results/$$d/tables/multifractality.md; \
	  [ -f $$f ] && { cat $$f; echo; }; done; true; } > results/multifractality.md
	@if [ -s results/multifractality.md ]; then \
	  $(PASTE) $(RESULTS_MD) results/multifractality.md --block multifractality; fi
	@if [ -f results/bench/summary.md ]; then \
	  $(PASTE) $(RESULTS_MD) results/bench/summary.md --block bench; fi
	@if [ -f results/levels.md ]; then \
	  $(PASTE) $(RESULTS_MD) results/levels.md --block levels; fi
	@if [ -f results/model/c2_coverage.md ]; then \
	  $(PASTE) $(RESULTS_MD) results/model/c2_coverage.md --block c2_coverage; fi
	@if [ -f $(TIMINGS)/slurm.md ]; then \
	  $(PASTE) $(CLUSTER_MD) $(TIMINGS)/slurm.md --block slurm; fi
	@if [ -f $(TIMINGS)/sweep.md ]; then \
	  $(PASTE) $(CLUSTER_MD) $(TIMINGS)/sweep.md --block sweep; fi
	@f=$(firstword $(wildcard results/umwdb/tables/fit_shared.md results/synthetic/tables/fit_shared.md)); \
	  if [ -n "$$f" ]; then $(PASTE) $(RESULTS_MD) $$f --block shared_fit; fi
	@if [ -f results/model/calibration/calibration.md ]; then \
	  $(PASTE) $(RESULTS_MD) results/model/calibration/calibration.md --block calibration; fi
	@if [ -f results/model/shared_calibration.md ]; then \
	  $(PASTE) $(RESULTS_MD) results/model/shared_calibration.md --block shared_calibration; fi
	@if [ -f results/model/shared_calibration_f0n.md ]; then \
	  $(PASTE) $(RESULTS_MD) results/model/shared_calibration_f0n.md --block shared_calibration_f0n; fi
	@if [ -f results/synthetic/shared_study.md ]; then \
	  $(PASTE) $(RESULTS_MD) results/synthetic/shared_study.md --block shared_study; fi
	@mkdir -p $(TIMINGS); { echo "Wall times of the last runs in this clone ($$(nproc) cores):"; \
	  for f in install test demo calibrate calibrate-shared calibrate-shared-f0n test-slurm $$(cd $(TIMINGS) && ls reproduce-*.s 2>/dev/null | sed 's/[.]s$$//'); do \
	  [ -f $(TIMINGS)/$$f.s ] && awk -v t=$$f '{d = t; sub(/^reproduce-/, "", d); \
	  name = t == "install" ? "venv install" : t ~ /^reproduce-/ ? "make reproduce (database " d ")" : "make " t; \
	  printf "- %s: %d min %02d s\n", name, $$1 / 60, $$1 % 60}' $(TIMINGS)/$$f.s; done; \
	  if [ -f $(TIMINGS)/demo_against.md ]; then echo; cat $(TIMINGS)/demo_against.md; fi; \
	  true; } > $(TIMINGS)/timings.md
	$(PASTE) README.md $(TIMINGS)/timings.md --block timings

## The test suite (offline; a process per core), its 25 slowest tests printed
# every test's time is kept in results/timings/test-junit.xml
test: $(STAMP)
	@$(T0); mkdir -p $(TIMINGS); $(JOBENV) $(BIN)/python -m pytest -n $(JOBS) --maxschedchunk 1 \
	  --durations=25 --junitxml=$(TIMINGS)/test-junit.xml $(PYTEST_ARGS); $(TSAVE)

## The demo through profiles/slurm on a local single-node SLURM, checked against a local run
# (root; installs slurm-wlm and munge; skips saying why where it cannot; not part of
# `make test`). Writes results/timings/{slurm,sweep}.md for `make readme`.
test-slurm: $(STAMP)
	@$(T0); BIN=$(CURDIR)/$(BIN) JOBS=$(JOBS) bash tests/slurm/test-slurm.sh; $(TSAVE)

## Speed benchmarks (ratios against references timed in the same run; results/bench/*.md)
bench: $(STAMP)
	$(JOBENV) $(BIN)/python benchmarks/run_all.py

# (PAIRS pairs of runs in ABBA order, default 2; results/timings/demo_against.md)
## make demo's time from fresh clones against BASE's (default 67120ab; about 25 min)
time-demo: $(STAMP)
	$(BIN)/python benchmarks/time_demo.py $(if $(BASE),--base $(BASE)) $(if $(PAIRS),--pairs $(PAIRS)) --jobs $(JOBS)

## The demo's shared gamma read five ways, and each condition's emulator scored finely
## (after make demo; results/synthetic/shared_study.md, about 3 min on 2 cores)
demo-study: $(STAMP)
	$(JOBENV) $(BIN)/python benchmarks/study_demo_shared.py

## Calibration of the shared fit on 20 six-condition cohorts of known truth
## (results/model/shared_calibration.md, about 1.5 hours on 2 cores)
calibrate-shared: TNAME = calibrate-shared
calibrate-shared: $(STAMP)
	@$(T0); $(JOBENV) $(BIN)/python benchmarks/study_shared.py; $(TSAVE)

## The shared fit under a reading it does not assume, f0n elsewhere (8 cohorts whose r0 law
## centres on a 1.2 s normal stride; results/model/shared_calibration_f0n.md, 30 min at f643867)
calibrate-shared-f0n: TNAME = calibrate-shared-f0n
calibrate-shared-f0n: $(STAMP)
	@$(T0); $(JOBENV) $(BIN)/python benchmarks/study_shared.py --f0n-truth 0.833333 --cohorts 8; $(TSAVE)

## The level and power of every test the pipeline prints (results/levels.md, about 2 min)
levels: $(STAMP)
	$(JOBENV) $(BIN)/python benchmarks/study_levels.py

## Lint: ruff, snakefmt and snakemake --lint (only the deliberate no-conda lint allowed)
# The rules declare no conda environments on purpose: the supported deployment is the
# hash-pinned venv (README), so that one lint is allowed and any other fails.
lint: $(STAMP)
	$(BIN)/ruff check src tests workflow/scripts benchmarks
	$(BIN)/snakefmt --check Snakefile workflow/rules
	@$(BIN)/snakemake --lint > .snakemake-lint.txt 2>&1 || true
	@if grep '^    \* ' .snakemake-lint.txt | grep -v 'Specify a conda environment or container'; \
	then cat .snakemake-lint.txt; rm -f .snakemake-lint.txt; exit 1; fi
	@rm -f .snakemake-lint.txt; echo "snakemake --lint: no lints but the deliberate one (no conda envs)"

## Regenerate environment.lock from requirements.in (with the venv's uv, else uv on PATH)
lock:
	$(or $(wildcard $(BIN)/uv),uv) pip compile --generate-hashes --python-version 3.11 requirements.in -o environment.lock

## Remove results/*/, logs and Snakemake's state (downloads in data/ are kept)
clean:
	rm -rf results/*/ .snakemake logs .test-slurm
