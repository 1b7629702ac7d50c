"""QC figure of one database's records table."""

import sys
from typing import TYPE_CHECKING

import pandas as pd

from gaitfractal._io import save_figure
from gaitfractal.figures import qc_figure

if TYPE_CHECKING:
    from snakemake.script import snakemake

sys.stderr = open(snakemake.log[0], "w", buffering=1)  # noqa: SIM115

records = pd.read_csv(snakemake.input.records, sep="\t", dtype={"subject": str})
fig = qc_figure(records, synthetic=snakemake.wildcards.database == "synthetic")
for path in snakemake.output:
    save_figure(fig, path)
