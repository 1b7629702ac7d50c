"""Gather the per-record multifractality checks: one table row per record with the
Benjamini-Hochberg calls, one verdict per condition (markdown) and the figure."""

import sys
from typing import TYPE_CHECKING

import pandas as pd

from gaitfractal.data import preset
from gaitfractal.estimators import cohort_verdicts, multifractality_table, verdict_groups
from gaitfractal.figures import multifractality_figure, save_figure
from gaitfractal.io import read_table, write_table, write_text
from gaitfractal.report import multifractality_markdown
from gaitfractal.settings import MultifractalSettings

if TYPE_CHECKING:
    from snakemake.script import snakemake

sys.stderr = open(snakemake.log[0], "w", buffering=1)  # noqa: SIM115

database = snakemake.wildcards.database
settings = MultifractalSettings.from_config(snakemake.params.multifractal)
design = preset(database)
records = read_table(snakemake.input.records)
rows = pd.concat([read_table(f) for f in snakemake.input.rows], ignore_index=True)
table = multifractality_table(records, rows, kinds=settings.kinds, alpha=settings.alpha,
                              covariate=design.get("covariate"))
write_table(table, snakemake.output.table)
groups = verdict_groups(records)
verdicts = cohort_verdicts(table, groups, order=records.condition)
model = read_table(snakemake.input.model) if snakemake.input.get("model") else None
synthetic = bool(design["synthetic"])
write_text(snakemake.output.md, multifractality_markdown(
    table, verdicts, groups, database=database, settings=settings, synthetic=synthetic,
    model=model))
write_table(verdicts, snakemake.output.verdicts)
save_figure(multifractality_figure(table, kinds=settings.kinds, groups=groups,
                                   database=database, synthetic=synthetic),
            snakemake.output.figure)
