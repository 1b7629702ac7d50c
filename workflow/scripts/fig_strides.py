"""Figures 1 and 2: one subject's slow / normal / fast stride series (free, metronome)."""

import sys
from typing import TYPE_CHECKING

import pandas as pd

from gaitfractal._io import save_figure
from gaitfractal.figures import stride_series_figure

if TYPE_CHECKING:
    from snakemake.script import snakemake

sys.stderr = open(snakemake.log[0], "w", buffering=1)  # noqa: SIM115

subject = pd.read_csv(snakemake.input.subject, sep="\t", dtype={"subject": str}).subject[0]
strides = pd.read_csv(snakemake.input.strides, sep="\t", dtype={"subject": str})
metronome = snakemake.params.metronome
rows = strides[(strides.subject == subject) & (strides.metronome == metronome) & strides.kept]
series = {pace: grp.sort_values("stride").interval_s.to_numpy()
          for pace, grp in rows.groupby("pace")}
walk = "metronome-paced walking" if metronome else "free walking"
fig = stride_series_figure(series, title=f"Subject {subject}, {walk} (cleaned series)",
                           synthetic=snakemake.params.synthetic)
for path in snakemake.output:
    save_figure(fig, path)
