"""Observed vs simulated statistics per condition, at the paper's and the fitted settings."""

import sys
from typing import TYPE_CHECKING

import pandas as pd

from gaitfractal._io import save_figure, write_table
from gaitfractal.analysis import diagnostics_table
from gaitfractal.figures import fit_diagnostics_figure, subject_A_figure

if TYPE_CHECKING:
    from snakemake.script import snakemake

sys.stderr = open(snakemake.log[0], "w", buffering=1)  # noqa: SIM115

observed = pd.read_csv(snakemake.input.summary, sep="\t", dtype={"subject": str})
simulated = {setting: pd.concat([pd.read_csv(f, sep="\t") for f in files], ignore_index=True)
             for setting, files in (("paper", snakemake.input.paper),
                                    ("fitted", snakemake.input.fitted))}
table = diagnostics_table(observed, simulated)
write_table(table, snakemake.output.table)
synthetic = snakemake.params.synthetic
save_figure(fit_diagnostics_figure(table, synthetic=synthetic), snakemake.output.figure)
subjects = pd.read_csv(snakemake.input.subjects, sep="\t", dtype={"subject": str})
if subjects.empty:
    sys.exit("fit_subjects.tsv is empty: set fit_subjects=true to fit each subject's A")
save_figure(subject_A_figure(subjects, synthetic=synthetic), snakemake.output.subjects)
