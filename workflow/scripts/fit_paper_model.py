"""Which reading of the chain (standardised or not), and which gamma, reproduce the
paper's own model numbers (Figures 9 and 10)?"""

import sys
from typing import TYPE_CHECKING

import pandas as pd

from gaitfractal.data import AS_SIMULATED
from gaitfractal.fit import fit_paper
from gaitfractal.io import write_table
from gaitfractal.settings import AnalysisSettings, FitSettings, ModelSettings

if TYPE_CHECKING:
    from snakemake.script import snakemake

sys.stderr = open(snakemake.log[0], "w", buffering=1)  # noqa: SIM115

p = snakemake.params
results = fit_paper(FitSettings.from_config(p.fit), model=ModelSettings.from_config(p.model),
                    analysis=AnalysisSettings.from_config(p.analysis),
                    cleaning=AS_SIMULATED,  # the paper's model series, as simulated
                    n_jobs=snakemake.threads,
                    log=lambda line: print(line, file=sys.stderr, flush=True))
write_table(pd.concat([r.fits for r in results], ignore_index=True), snakemake.output.fits)
write_table(results[0].summary, snakemake.output.summary)
print(f"best reading: {results[0].best}; {results[0].n_evaluations} simulated series",
      file=sys.stderr)
