"""The estimator on exact fGn of known H: bias of h0 and alpha, width sigma of a
monofractal series (docs/method.md §2); a table, a figure and a Markdown block."""

import sys
from typing import TYPE_CHECKING

from gaitfractal.estimators import fgn_check
from gaitfractal.figures import estimator_fgn_figure, save_figure
from gaitfractal.io import write_table, write_text
from gaitfractal.report import fgn_check_markdown
from gaitfractal.rng import generator
from gaitfractal.settings import AnalysisSettings, EstimatorCheckSettings

if TYPE_CHECKING:
    from snakemake.script import snakemake

sys.stderr = open(snakemake.log[0], "w", buffering=1)  # noqa: SIM115

p = snakemake.params
check = EstimatorCheckSettings.from_config(p.check)
table = fgn_check(check.H, check.lengths, check.n, AnalysisSettings.from_config(p.analysis),
                  rng=generator(check.seed, "estimator_check"))
write_table(table, snakemake.output.table)
save_figure(estimator_fgn_figure(table), snakemake.output.figure)
write_text(snakemake.output.markdown, fgn_check_markdown(table))
print(f"{len(table)} cells of {check.n} series: H = {check.H}, N = {check.lengths}",
      file=sys.stderr)
