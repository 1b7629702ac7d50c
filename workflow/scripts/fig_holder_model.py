"""Figures 9 and 10: Hölder histograms of one model realisation, with ensemble spread."""

import sys
from typing import TYPE_CHECKING

import pandas as pd

from gaitfractal._io import save_figure
from gaitfractal.analysis import PACES, ensemble_histograms
from gaitfractal.figures import holder_histogram_figure
from gaitfractal.paper import PUBLISHED

if TYPE_CHECKING:
    from snakemake.script import snakemake

sys.stderr = open(snakemake.log[0], "w", buffering=1)  # noqa: SIM115

p = snakemake.params
h = {pace: pd.read_csv(f, sep="\t") for pace, f in zip(PACES, snakemake.input.h, strict=True)}
summaries = {pace: pd.read_csv(f, sep="\t") for pace, f in
             zip(PACES, snakemake.input.summary, strict=True)}
panels = ensemble_histograms(h, walk=p.walk, index=0, bin_width=p.bin_width)
lines = [f"ensemble of {summaries['slow'].seed.nunique()} seeds (mean ± SD):"]
for pace in PACES:
    s = summaries[pace][summaries[pace].walk == p.walk]
    lines.append(f"{pace} (A={s.A.iloc[0]:.3g}): h0 {s.h0.mean():.3f} ± {s.h0.std():.3f}, "
                 f"σ {s.sigma.mean():.3f} ± {s.sigma.std():.3f}")
walk = "metronome" if p.walk == "metronome" else "free"
fig = holder_histogram_figure(
    panels, title=f"SCPG model, {walk} walking, {p.setting} settings: first realisation",
    note="\n".join(lines),
    paper={pace: PUBLISHED[(p.figure, pace)] for pace in PACES} if p.setting == "paper"
    else None)
for path in snakemake.output:
    save_figure(fig, path)
