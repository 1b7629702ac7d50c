"""Optional global fit of the shared SCPG parameters (gamma, r0n, B, C), A profiled out."""

import sys
from typing import TYPE_CHECKING

import pandas as pd

from gaitfractal.data import cleaning_for
from gaitfractal.fit import fit_shared_data
from gaitfractal.io import read_table, write_table
from gaitfractal.settings import AnalysisSettings, CleaningSettings, FitSettings, ModelSettings

if TYPE_CHECKING:
    from snakemake.script import snakemake

sys.stderr = open(snakemake.log[0], "w", buffering=1)  # noqa: SIM115

p = snakemake.params
model = ModelSettings.from_config(p.model)
cleaning = cleaning_for(snakemake.wildcards.database, CleaningSettings.from_config(p.cleaning))
result = fit_shared_data(read_table(snakemake.input.summary), FitSettings.from_config(p.fit),
                         model=model, analysis=AnalysisSettings.from_config(p.analysis),
                         cleaning=cleaning, n_jobs=snakemake.threads,
                         log=lambda line: print(line, file=sys.stderr, flush=True))
params = pd.DataFrame([{"parameter": k, "value": v, "start": getattr(model, k)}
                       for k, v in result.params.items()])
params["objective"] = result.objective
params["initial_objective"] = result.initial_objective
params["converged"] = result.converged
params["n_evaluations"] = result.n_evaluations
write_table(params, snakemake.output.params)
write_table(result.history, snakemake.output.history)
