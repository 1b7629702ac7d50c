"""Hölder exponents and summaries of every series of a model ensemble: the fitted
ensembles' series processed as the database's records are (quantised at its recorder's
rate, cleaned, analysed), the paper-setting ones as the paper analysed its model, as
simulated (docs/method.md §3)."""

import sys
from typing import TYPE_CHECKING

import pandas as pd

from gaitfractal.data import AS_SIMULATED, cleaning_for
from gaitfractal.estimators import process
from gaitfractal.io import read_table, write_table
from gaitfractal.settings import AnalysisSettings, CleaningSettings

if TYPE_CHECKING:
    from snakemake.script import snakemake

sys.stderr = open(snakemake.log[0], "w", buffering=1)  # noqa: SIM115

settings = AnalysisSettings.from_config(snakemake.params.analysis)
cleaning = (AS_SIMULATED if snakemake.wildcards.setting == "paper" else
            cleaning_for(snakemake.wildcards.database,
                         CleaningSettings.from_config(snakemake.params.cleaning)))
series = read_table(snakemake.input.series)
pace = snakemake.wildcards.pace
h_frames, rows = [], []
for (seed, walk), grp in series.groupby(["seed", "walk"], sort=False):
    out = process(grp.sort_values("stride").interval_s.to_numpy(), cleaning, settings,
                  simulated=True)
    result, summary = out.result, out.summary
    rows.append({"pace": pace, "walk": walk, "seed": seed, "A": grp.A.iloc[0],
                 "f0": grp.f0.iloc[0], **summary})
    h_frames.append(pd.DataFrame({"seed": seed, "walk": walk, "h": result.h}))
write_table(pd.concat(h_frames, ignore_index=True), snakemake.output.h)
write_table(pd.DataFrame(rows), snakemake.output.summary)
