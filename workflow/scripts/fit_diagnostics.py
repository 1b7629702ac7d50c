"""Observed vs simulated statistics per condition, at the paper's and the fitted settings."""

import sys
from typing import TYPE_CHECKING

import pandas as pd

from gaitfractal.estimators import diagnostics_table
from gaitfractal.figures import fit_diagnostics_figure, save_figure, subject_A_figure
from gaitfractal.io import read_table, write_table

if TYPE_CHECKING:
    from snakemake.script import snakemake

sys.stderr = open(snakemake.log[0], "w", buffering=1)  # noqa: SIM115

simulated = {setting: pd.concat(map(read_table, files), ignore_index=True)
             for setting, files in (("paper", snakemake.input.paper),
                                    ("fitted", snakemake.input.fitted))}
table = diagnostics_table(read_table(snakemake.input.summary), simulated)
write_table(table, snakemake.output.table)
synthetic = snakemake.params.synthetic
save_figure(fit_diagnostics_figure(table, synthetic=synthetic), snakemake.output.figure)
subjects = read_table(snakemake.input.subjects)
if subjects.empty:
    sys.exit("fit_subjects.tsv is empty: set fit_subjects=true to fit each subject's A")
save_figure(subject_A_figure(subjects, synthetic=synthetic), snakemake.output.subjects)
