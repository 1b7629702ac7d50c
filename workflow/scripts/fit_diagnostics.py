"""Observed vs simulated statistics per condition, at the paper's and the fitted settings."""

import sys
from typing import TYPE_CHECKING

import pandas as pd

from gaitfractal._io import save_figure, write_table
from gaitfractal.analysis import diagnostics_table
from gaitfractal.figures import fit_diagnostics_figure

if TYPE_CHECKING:
    from snakemake.script import snakemake

sys.stderr = open(snakemake.log[0], "w", buffering=1)  # noqa: SIM115

observed = pd.read_csv(snakemake.input.summary, sep="\t", dtype={"subject": str})
simulated = {setting: pd.concat([pd.read_csv(f, sep="\t") for f in files], ignore_index=True)
             for setting, files in (("paper", snakemake.input.paper),
                                    ("fitted", snakemake.input.fitted))}
table = diagnostics_table(observed, simulated)
write_table(table, snakemake.output.table)
save_figure(fit_diagnostics_figure(table, synthetic=snakemake.params.synthetic),
            snakemake.output.figure)
