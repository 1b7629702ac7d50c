"""The coverage of c2's interval on series of known multifractality (fGn and
multifractal random walks at the configured lengths): a table and its Markdown
(docs/method.md §5)."""

import sys
from typing import TYPE_CHECKING

from gaitfractal import rng as streams
from gaitfractal.estimators import C2_COVERAGE_CELLS, C2_COVERAGE_H0, c2_coverage
from gaitfractal.io import write_table, write_text
from gaitfractal.report import c2_coverage_markdown
from gaitfractal.settings import MultifractalSettings

if TYPE_CHECKING:
    from snakemake.script import snakemake

sys.stderr = open(snakemake.log[0], "w", buffering=1)  # noqa: SIM115

settings = MultifractalSettings.from_config(snakemake.params.multifractal)
table = c2_coverage(C2_COVERAGE_CELLS, settings.coverage_lengths, h0=C2_COVERAGE_H0,
                    n_series=settings.coverage_series, settings=settings,
                    rng=streams.generator(settings.seed, "c2_coverage"))
write_table(table, snakemake.output.table)
write_text(snakemake.output.md, c2_coverage_markdown(table, settings=settings))
print(table.to_string(), file=sys.stderr)
