"""QC figure of one database's records table."""

import sys
from typing import TYPE_CHECKING

from gaitfractal.figures import qc_figure, save_figure
from gaitfractal.io import read_table

if TYPE_CHECKING:
    from snakemake.script import snakemake

sys.stderr = open(snakemake.log[0], "w", buffering=1)  # noqa: SIM115

fig = qc_figure(read_table(snakemake.input.records), synthetic=snakemake.params.synthetic)
for path in snakemake.output:
    save_figure(fig, path)
