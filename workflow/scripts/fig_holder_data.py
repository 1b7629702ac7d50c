"""Figures 3-6: Hölder exponent histograms of the data (one subject, or the cohort)."""

import sys
from typing import TYPE_CHECKING

import pandas as pd

from gaitfractal._io import save_figure
from gaitfractal.analysis import condition_histograms
from gaitfractal.figures import holder_histogram_figure
from gaitfractal.paper import PUBLISHED

if TYPE_CHECKING:
    from snakemake.script import snakemake

sys.stderr = open(snakemake.log[0], "w", buffering=1)  # noqa: SIM115

p = snakemake.params
records = pd.read_csv(snakemake.input.records, sep="\t", dtype={"subject": str})
chosen = pd.read_csv(snakemake.input.subject, sep="\t", dtype={"subject": str}).iloc[0]
h = {t.record.iloc[0]: t.h.to_numpy() for t in (pd.read_csv(f, sep="\t")
                                                 for f in snakemake.input.h) if len(t)}
subject = None if p.cohort else chosen.subject
panels = condition_histograms(h, records, metronome=p.metronome, subject=subject,
                              bin_width=p.bin_width)
walk = "metronome-paced walking" if p.metronome else "free walking"
if p.cohort:
    n = records[records.metronome == p.metronome].subject.nunique()
    title = f"Cohort of {n} subjects, {walk}"
    note = "average of the subjects' normalised histograms, then a Gaussian fit"
else:
    title = f"Subject {subject}, {walk}"
    note = f"subject {subject}: {chosen.reason}"
paper = ({pace: PUBLISHED[(p.figure, pace)] for pace in panels}
         if (p.figure, "slow") in PUBLISHED else None)
fig = holder_histogram_figure(panels, title=title, synthetic=p.synthetic, note=note,
                              paper=paper)
for path in snakemake.output:
    save_figure(fig, path)
