"""Which reading of the chain (standardised or not), and which gamma, reproduce the
paper's own model numbers (Figures 9 and 10)?"""

import sys
from typing import TYPE_CHECKING

import numpy as np
import pandas as pd

from gaitfractal._io import write_table
from gaitfractal.analysis import AnalysisSettings
from gaitfractal.fit import fit_paper_model, paper_model_table

if TYPE_CHECKING:
    from snakemake.script import snakemake

sys.stderr = open(snakemake.log[0], "w", buffering=1)  # noqa: SIM115

p = snakemake.params
cfg = p.fit
settings = AnalysisSettings.from_config(p.analysis)
seeds = [int(s) for s in
         np.random.SeedSequence([cfg["seed"], 9]).generate_state(cfg["paper_n_seeds"])]
base = {k: v for k, v in p.overrides.items() if k not in ("gamma", "standardize")}
table = paper_model_table(cfg["paper_gammas"], seeds, base_params=base,
                          holder_kwargs=settings.holder_kwargs, bin_width=settings.bin_width,
                          dfa_kwargs=settings.dfa_kwargs, n_jobs=snakemake.threads)
# h0 and sigma together (the 12 numbers), and h0 alone: sigma may be off for every gamma
results = [fit_paper_model(table, quantities=qs, n_boot=cfg["n_boot"], ci=cfg["ci"],
                           rng=np.random.default_rng([cfg["seed"], 9]))
           for qs in (("h0", "sigma"), ("h0",))]
result = results[0]
write_table(pd.concat([r.fits for r in results], ignore_index=True), snakemake.output.fits)
write_table(result.summary, snakemake.output.summary)
print(f"best reading: {result.best}; {result.n_evaluations} simulated series",
      file=sys.stderr)
