"""Figures 9 and 10: Hölder histograms of one model realisation, with ensemble spread."""

import sys
from typing import TYPE_CHECKING

from gaitfractal.conditions import PACES
from gaitfractal.estimators import ensemble_histograms
from gaitfractal.figures import holder_histogram_figure, save_figure
from gaitfractal.io import read_table
from gaitfractal.paper import FIGURES

if TYPE_CHECKING:
    from snakemake.script import snakemake

sys.stderr = open(snakemake.log[0], "w", buffering=1)  # noqa: SIM115

figure = FIGURES[int(snakemake.wildcards.n)]
setting = "fitted" if snakemake.wildcards.suffix else "paper"
walk = figure.condition_walk
h = dict(zip(PACES, map(read_table, snakemake.input.h), strict=True))
summaries = dict(zip(PACES, map(read_table, snakemake.input.summary), strict=True))
panels = ensemble_histograms(h, walk=walk, index=0, bin_width=snakemake.params.bin_width)
lines = [f"ensemble of {summaries['slow'].seed.nunique()} seeds (mean ± SD):"]
for pace in PACES:
    s = summaries[pace][summaries[pace].walk == walk]
    lines.append(f"{pace} (A={s.A.iloc[0]:.3g}): h0 {s.h0.mean():.3f} ± {s.h0.std():.3f}, "
                 f"σ {s.sigma.mean():.3f} ± {s.sigma.std():.3f}")
fig = holder_histogram_figure(
    panels, title=(f"SCPG model, {walk} walking, {setting} settings: first realisation"
                   + ("\n(series as simulated: not quantised, not cleaned, as the paper's)"
                      if setting == "paper" else
                      "\n(series quantised and cleaned as the records are)")),
    note="\n".join(lines), paper=figure.paper() if setting == "paper" else None)
for path in snakemake.output:
    save_figure(fig, path)
