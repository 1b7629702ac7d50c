"""Figures 7 and 8: one model realisation, slow / normal / fast (free or metronome)."""

import sys
from typing import TYPE_CHECKING

import pandas as pd

from gaitfractal._io import save_figure
from gaitfractal.figures import stride_series_figure

if TYPE_CHECKING:
    from snakemake.script import snakemake

sys.stderr = open(snakemake.log[0], "w", buffering=1)  # noqa: SIM115

walk, setting = snakemake.params.walk, snakemake.params.setting
series, desc = {}, []
for pace, path in zip(("slow", "normal", "fast"), snakemake.input.series, strict=True):
    t = pd.read_csv(path, sep="\t")
    t = t[(t.walk == walk) & (t.seed == t.seed.iloc[0])]
    series[pace] = t.sort_values("stride").interval_s.to_numpy()
    desc.append(f"{pace} A={t.A.iloc[0]:.3g}")
title = (f"SCPG model, {'metronome' if walk == 'metronome' else 'free'} walking, "
         f"{setting} settings, first realisation\n({', '.join(desc)})")
fig = stride_series_figure(series, title=title)
for path in snakemake.output:
    save_figure(fig, path)
