"""Children's gait: Hölder h0 and DFA alpha against age (figure and table)."""

import sys
from typing import TYPE_CHECKING

import numpy as np
import pandas as pd

from gaitfractal._io import save_figure, write_table
from gaitfractal.figures import maturation_figure

if TYPE_CHECKING:
    from snakemake.script import snakemake

sys.stderr = open(snakemake.log[0], "w", buffering=1)  # noqa: SIM115

summary = pd.read_csv(snakemake.input.summary, sep="\t", dtype={"subject": str})
table = summary[["record", "subject", "age_months", "n_strides", "mean_s", "cv", "h0", "sigma",
                 "alpha"]]
rows = []
for stat in ("h0", "sigma", "alpha", "cv"):
    slope, intercept = np.polyfit(table.age_months / 12, table[stat], 1)
    r = np.corrcoef(table.age_months, table[stat])[0, 1]
    rows.append({"statistic": stat, "slope_per_year": slope, "intercept": intercept,
                 "pearson_r": r, "n": len(table)})
write_table(table, snakemake.output.table)
write_table(pd.DataFrame(rows), snakemake.output.trends)
save_figure(maturation_figure(table), snakemake.output.figure)
