"""Figures 3-6: Hölder exponent histograms of the data (one subject, or the cohort)."""

import sys
from typing import TYPE_CHECKING

from gaitfractal.data import holder_by_record
from gaitfractal.estimators import condition_histograms
from gaitfractal.figures import holder_histogram_figure, save_figure
from gaitfractal.io import read_table
from gaitfractal.paper import FIGURES

if TYPE_CHECKING:
    from snakemake.script import snakemake

sys.stderr = open(snakemake.log[0], "w", buffering=1)  # noqa: SIM115

figure = FIGURES[int(snakemake.wildcards.n)]
records = read_table(snakemake.input.records)
chosen = read_table(snakemake.input.subject).iloc[0]
h = holder_by_record(map(read_table, snakemake.input.h))
subject = None if figure.cohort else chosen.subject
panels = condition_histograms(h, records, metronome=figure.metronome, subject=subject,
                              bin_width=snakemake.params.bin_width)
walk = "metronome-paced walking" if figure.metronome else "free walking"
if figure.cohort:
    n = records[records.metronome == figure.metronome].subject.nunique()
    title = f"Cohort of {n} subjects, {walk}"
    note = "average of the subjects' normalised histograms, then a Gaussian fit"
else:
    title = f"Subject {subject}, {walk}"
    note = f"subject {subject}: {chosen.reason}"
fig = holder_histogram_figure(panels, title=title, synthetic=snakemake.params.synthetic,
                              note=note, paper=figure.paper())
for path in snakemake.output:
    save_figure(fig, path)
