"""One walk per subject: Hölder h0 and DFA alpha against the covariate (age)."""

import sys
from typing import TYPE_CHECKING

from gaitfractal.estimators import covariate_trends
from gaitfractal.figures import maturation_figure, save_figure
from gaitfractal.io import read_table, write_table

if TYPE_CHECKING:
    from snakemake.script import snakemake

sys.stderr = open(snakemake.log[0], "w", buffering=1)  # noqa: SIM115

summary = read_table(snakemake.input.summary)
table = summary[["record", "subject", "age_months", "n_strides", "mean_s", "cv", "h0", "sigma",
                 "alpha"]]
trends = covariate_trends(table, "age_months", ("h0", "sigma", "alpha", "cv"), scale=12.0,
                          unit="year")
write_table(table, snakemake.output.table)
write_table(trends, snakemake.output.trends)
save_figure(maturation_figure(table, trends, synthetic=snakemake.params.synthetic),
            snakemake.output.figure)
