"""Figures 1 and 2: one subject's slow / normal / fast stride series (free, metronome)."""

import sys
from typing import TYPE_CHECKING

from gaitfractal.figures import save_figure, stride_series_figure
from gaitfractal.io import read_table
from gaitfractal.paper import FIGURES

if TYPE_CHECKING:
    from snakemake.script import snakemake

sys.stderr = open(snakemake.log[0], "w", buffering=1)  # noqa: SIM115

figure = FIGURES[int(snakemake.wildcards.n)]
subject = read_table(snakemake.input.subject).subject[0]
strides = read_table(snakemake.input.strides)
rows = strides[(strides.subject == subject) & (strides.metronome == figure.metronome)
               & strides.kept]
series = {pace: grp.sort_values("stride").interval_s.to_numpy()
          for pace, grp in rows.groupby("pace")}
walk = "metronome-paced walking" if figure.metronome else "free walking"
fig = stride_series_figure(series, title=f"Subject {subject}, {walk} (cleaned series)",
                           synthetic=snakemake.params.synthetic)
for path in snakemake.output:
    save_figure(fig, path)
