"""Hölder exponents and summaries of every series of a model ensemble."""

import sys
from typing import TYPE_CHECKING

import pandas as pd

from gaitfractal.estimators import summarise
from gaitfractal.io import read_table, write_table
from gaitfractal.settings import AnalysisSettings

if TYPE_CHECKING:
    from snakemake.script import snakemake

sys.stderr = open(snakemake.log[0], "w", buffering=1)  # noqa: SIM115

settings = AnalysisSettings.from_config(snakemake.params.analysis)
series = read_table(snakemake.input.series)
pace = snakemake.wildcards.pace
h_frames, rows = [], []
for (seed, walk), grp in series.groupby(["seed", "walk"], sort=False):
    result, summary = summarise(grp.sort_values("stride").interval_s.to_numpy(), settings)
    rows.append({"pace": pace, "walk": walk, "seed": seed, "A": grp.A.iloc[0],
                 "f0": grp.f0.iloc[0], **summary})
    h_frames.append(pd.DataFrame({"seed": seed, "walk": walk, "h": result.h}))
write_table(pd.concat(h_frames, ignore_index=True), snakemake.output.h)
write_table(pd.DataFrame(rows), snakemake.output.summary)
