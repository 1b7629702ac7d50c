"""Fit the SCPG model per condition of a groups or covariate-band design (fit_params: A;
A and r0n; or A, r0n and C), each condition at its own pace."""

import dataclasses
import sys
import time
from typing import TYPE_CHECKING

from gaitfractal.data import cleaning_for
from gaitfractal.fit import cohort_tables, fit_data
from gaitfractal.io import read_table, write_table
from gaitfractal.settings import AnalysisSettings, CleaningSettings, FitSettings, ModelSettings

if TYPE_CHECKING:
    from snakemake.script import snakemake

sys.stderr = open(snakemake.log[0], "w", buffering=1)  # noqa: SIM115

p = snakemake.params
settings = FitSettings.from_config(p.fit)
# the design's parameters (fit_params, or A and r0n where it is empty)
settings = dataclasses.replace(settings, params=",".join(settings.fitted_for("groups")))
cleaning = cleaning_for(snakemake.wildcards.database, CleaningSettings.from_config(p.cleaning))
observed = read_table(snakemake.input.summary)
start = time.perf_counter()
result = fit_data(observed, settings, model=ModelSettings.from_config(p.model),
                  analysis=AnalysisSettings.from_config(p.analysis), cleaning=cleaning,
                  by=("condition",), n_jobs=snakemake.threads,
                  log=lambda line: print(line, file=sys.stderr, flush=True))
elapsed = time.perf_counter() - start
conditions, subjects = cohort_tables(result)
# the sheet's group (and band) of each condition, beside its label
for col in ("band", "group"):
    if col in observed.columns:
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
print(f"fit: {result.n_evaluations} simulated series in {elapsed:.1f} s", file=sys.stderr)
print(conditions.to_string(), file=sys.stderr)
