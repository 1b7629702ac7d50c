"""Optional global fit of the shared SCPG parameters (gamma, r0n, B, C), A profiled out,
with a profile-likelihood interval for gamma; tables, a Markdown summary and a figure."""

import sys
import time
from pathlib import Path
from typing import TYPE_CHECKING

from gaitfractal.data import cleaning_for
from gaitfractal.figures import save_figure, shared_profile_figure
from gaitfractal.fit import SHARED_PARAMS, fit_shared_data, shared_tables
from gaitfractal.io import read_table, write_table, write_text
from gaitfractal.report import shared_summary
from gaitfractal.settings import AnalysisSettings, CleaningSettings, FitSettings, ModelSettings

if TYPE_CHECKING:
    from snakemake.script import snakemake

sys.stderr = open(snakemake.log[0], "w", buffering=1)  # noqa: SIM115

p = snakemake.params
model = ModelSettings.from_config(p.model)
settings = FitSettings.from_config(p.fit)
cleaning = cleaning_for(snakemake.wildcards.database, CleaningSettings.from_config(p.cleaning))
start = time.perf_counter()
result = fit_shared_data(read_table(snakemake.input.summary), settings,
                         model=model, analysis=AnalysisSettings.from_config(p.analysis),
                         cleaning=cleaning, n_jobs=snakemake.threads,
                         log=lambda line: print(line, file=sys.stderr, flush=True))
elapsed = time.perf_counter() - start
# a synthetic cohort's true parameters travel with its files (the same in every row)
truth = None
if p.truth:
    table = read_table(Path(snakemake.input.manifest).parent / p.truth)
    truth = {k: float(table[k].iloc[0]) for k in SHARED_PARAMS if k in table.columns}
params, history, profile = shared_tables(result, truth)
write_table(params, snakemake.output.params)
write_table(history, snakemake.output.history)
write_table(profile, snakemake.output.profile)
write_text(snakemake.output.summary,
           shared_summary(params, wall_time=elapsed, n_seeds=settings.shared_n_seeds))
save_figure(shared_profile_figure(profile, params, synthetic=p.synthetic),
            snakemake.output.figure)
print(f"fit_shared: {result.n_evaluations} simulated series in {elapsed:.1f} s; "
      f"{result.reason}", file=sys.stderr)
print(params.to_string(), file=sys.stderr)
