"""The sensitivity figure: per variant, the shifts of the cohort h0 and sigma per
condition against the default's SE, and the verdicts that flip."""

import sys
from typing import TYPE_CHECKING

from gaitfractal.figures import save_figure, sensitivity_figure
from gaitfractal.io import read_table

if TYPE_CHECKING:
    from snakemake.script import snakemake

sys.stderr = open(snakemake.log[0], "w", buffering=1)  # noqa: SIM115

table = read_table(snakemake.input.table)
save_figure(sensitivity_figure(table, title=snakemake.wildcards.database,
                               synthetic=snakemake.params.synthetic), snakemake.output.png)
