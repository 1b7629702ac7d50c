"""Fit the SCPG model per condition (and A per subject) through the inference engine:
the global and refinement designs' emulator, the synthetic likelihood of each condition's
statistics, its posterior, diagnostics and predictive check, simulated at posterior draws
through the records' processing (docs/method.md §4.3)."""

import sys
import time
from pathlib import Path
from typing import TYPE_CHECKING

import pandas as pd

from gaitfractal.figures import engine_figure, engine_pairs_figure, save_figure
from gaitfractal.fit import (
    design_simulator,
    engine_tables,
    fit_data_engine,
    fit_tables,
    metronome_effect,
    model_base,
    posterior_draws,
    read_design,
)
from gaitfractal.io import exit_job, read_table, write_table
from gaitfractal.settings import EngineSettings, FitSettings, ModelSettings

if TYPE_CHECKING:
    from snakemake.script import snakemake

sys.stderr = open(snakemake.log[0], "w", buffering=1)  # noqa: SIM115

p = snakemake.params
db = snakemake.wildcards.database
engine = EngineSettings.from_config(p.engine)
fit = FitSettings.from_config(p.fit)
model = ModelSettings.from_config(p.model)
by = tuple(p.by.split(","))
observed = read_table(snakemake.input.summary)
base = model_base(observed, model, by)
local = read_table(snakemake.input.local)
# the predictive check's series, simulated and processed as the designs' are
simulate = design_simulator(db, p.model, p.analysis, p.cleaning, n_jobs=snakemake.threads)
start = time.perf_counter()
try:
    design = read_design(snakemake.input.design,
                         {**p.design, **p.model, **p.analysis, **p.cleaning}, database=db)
    fits = fit_data_engine(observed, design, local, engine, by=by, free=fit.free, base=base,
                           ci=fit.ci, subjects=fit.subjects, simulate=simulate,
                           predictive_draws=fit.predictive_draws,
                           log=lambda line: print(line, file=sys.stderr, flush=True))
except ValueError as err:  # the reason on the console too, not only in the log
    exit_job(f"error in the fit of {db}", err)
elapsed = time.perf_counter() - start
# a synthetic cohort's true parameters travel with its files
truth = (read_table(Path(snakemake.input.manifest).parent / p.truth) if p.truth else None)
conditions, subjects = fit_tables(fits, observed, by=by, base=base, truth=truth)
# the sheet's group (and band) of each condition, beside its label
for col in ("band", "group"):
    if col in observed.columns and col not in by:
        labels = observed.groupby("condition", sort=False)[col].first()
        for table in (conditions, subjects):
            if len(table):
                table.insert(1, col, table["condition"].map(labels))
if p.covariate:
    # a band's place on the covariate's axis: the median over its subjects
    median = (observed.groupby(["condition", "subject"], sort=False)[p.covariate].first()
              .groupby(level=0, sort=False).median())
    conditions[p.covariate] = conditions["condition"].map(median)
write_table(conditions, snakemake.output.conditions)
write_table(subjects, snakemake.output.subjects)
if "effect" in snakemake.output.keys():
    # the metronome's effect, tested with one paired difference per subject (not per pair)
    effect = (metronome_effect(subjects, ci=fit.ci) if len(subjects)
              else pd.DataFrame([{"n_subjects": 0}]))
    write_table(effect, snakemake.output.effect)
params, diagnostics, check = engine_tables(fits, truth)
write_table(params, snakemake.output.params)
write_table(diagnostics, snakemake.output.diagnostics)
write_table(check, snakemake.output.emulator)
save_figure(engine_figure(params, synthetic=bool(p.truth)), snakemake.output.figure)
draws = posterior_draws(fits, n_draws=2000, seed=engine.seed)
write_table(draws, snakemake.output.draws)
save_figure(engine_pairs_figure(draws, synthetic=bool(p.truth)), snakemake.output.pairs)
print(f"fit: {len(fits)} conditions in {elapsed:.1f} s after the designs", file=sys.stderr)
shown = [c for c in ("condition", "f0", "A", "A_low", "A_high", "gamma", "r0_C",
                     "predictive_p") if c in conditions]
print(conditions[shown].to_string(), file=sys.stderr)
