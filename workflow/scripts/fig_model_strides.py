"""Figures 7 and 8: one model realisation, slow / normal / fast (free or metronome),
as the pipeline analyses it (recorded at the database's rate and cleaned, like the
records of Figures 1 and 2)."""

import sys
from typing import TYPE_CHECKING

from gaitfractal.conditions import PACES
from gaitfractal.data import clean_series, cleaning_for
from gaitfractal.figures import save_figure, stride_series_figure
from gaitfractal.io import read_table
from gaitfractal.paper import FIGURES
from gaitfractal.settings import CleaningSettings

if TYPE_CHECKING:
    from snakemake.script import snakemake

sys.stderr = open(snakemake.log[0], "w", buffering=1)  # noqa: SIM115

figure = FIGURES[int(snakemake.wildcards.n)]
setting = "fitted" if snakemake.wildcards.suffix else "paper"
cleaning = cleaning_for(snakemake.wildcards.database,
                        CleaningSettings.from_config(snakemake.params.cleaning))
series, desc = {}, []
for pace, path in zip(PACES, snakemake.input.series, strict=True):
    t = read_table(path)
    t = t[(t.walk == figure.condition_walk) & (t.seed == t.seed.iloc[0])]
    series[pace], _ = clean_series(t.sort_values("stride").interval_s.to_numpy(), cleaning,
                                   simulated=True)
    desc.append(f"{pace} A={t.A.iloc[0]:.3g}")
title = (f"SCPG model, {figure.condition_walk} walking, {setting} settings, first "
         f"realisation\n({', '.join(desc)})")
fig = stride_series_figure(series, title=title)
for path in snakemake.output:
    save_figure(fig, path)
