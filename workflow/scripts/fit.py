"""Fit A per condition (and per subject) to the cleaned data's statistics."""

import sys
import time
from pathlib import Path
from typing import TYPE_CHECKING

import pandas as pd

from gaitfractal.data import cleaning_for
from gaitfractal.fit import cohort_tables, fit_data, metronome_effect
from gaitfractal.io import read_table, write_table
from gaitfractal.settings import AnalysisSettings, CleaningSettings, FitSettings, ModelSettings

if TYPE_CHECKING:
    from snakemake.script import snakemake

sys.stderr = open(snakemake.log[0], "w", buffering=1)  # noqa: SIM115

p = snakemake.params
# simulated series are processed as this database's records are (estimators.process)
cleaning = cleaning_for(snakemake.wildcards.database, CleaningSettings.from_config(p.cleaning))
start = time.perf_counter()
result = fit_data(read_table(snakemake.input.summary), FitSettings.from_config(p.fit),
                  model=ModelSettings.from_config(p.model),
                  analysis=AnalysisSettings.from_config(p.analysis), cleaning=cleaning,
                  n_jobs=snakemake.threads,
                  log=lambda line: print(line, file=sys.stderr, flush=True))
elapsed = time.perf_counter() - start
# a synthetic cohort's true parameters travel with its files
truth = (read_table(Path(snakemake.input.manifest).parent / p.truth) if p.truth else None)
conditions, subjects = cohort_tables(result, truth)
write_table(conditions, snakemake.output.conditions)
write_table(subjects, snakemake.output.subjects)
# the metronome's effect, tested with one paired difference per subject (not per pair)
effect = (metronome_effect(subjects, ci=FitSettings.from_config(p.fit).ci) if len(subjects)
          else pd.DataFrame([{"n_subjects": 0}]))
write_table(effect, snakemake.output.effect)
print(f"fit: {result.n_evaluations} simulated series in {elapsed:.1f} s", file=sys.stderr)
print(conditions[["condition", "f0", "A", "A_low", "A_high", "objective"]].to_string(),
      file=sys.stderr)
