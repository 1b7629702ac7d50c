"""Coverage of the fit's intervals and bias of A over the calibration cohorts."""

import sys
from typing import TYPE_CHECKING

import pandas as pd

from gaitfractal.fit import calibration_table, estimate_inflation
from gaitfractal.io import read_table, write_table, write_text
from gaitfractal.report import calibration_markdown
from gaitfractal.settings import CalibrationSettings

if TYPE_CHECKING:
    from snakemake.script import snakemake

sys.stderr = open(snakemake.log[0], "w", buffering=1)  # noqa: SIM115

p = snakemake.params
s = CalibrationSettings.from_config(p.calibration)
rows = pd.concat([read_table(f) for f in snakemake.input], ignore_index=True)
estimated = estimate_inflation(rows, target="condition", level=p.ci)
factor = float(p.inflation)
table = calibration_table(rows, factor=factor, level=p.ci)
table.insert(4, "estimated_factor", estimated)
write_table(rows, snakemake.output.rows)
write_table(table, snakemake.output.table)
write_text(snakemake.output.markdown,
           calibration_markdown(table, cohorts=rows.k.nunique(), ci=p.ci, factor=factor,
                                estimated=estimated, band=(s.band_min, s.band_max)))
print(f"{rows.k.nunique()} cohorts; widening factor estimated on the even ones: "
      f"{estimated:.3f}; fit_ci_inflation = {factor}", file=sys.stderr)
print(table.to_string(), file=sys.stderr)
