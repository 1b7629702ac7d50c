"""Gather the per-record Hölder summaries into one table, in the records table's order,
with the sample sheet's covariates."""

import sys
from typing import TYPE_CHECKING

import pandas as pd

from gaitfractal.data import record_covariates
from gaitfractal.io import read_table, write_table

if TYPE_CHECKING:
    from snakemake.script import snakemake

sys.stderr = open(snakemake.log[0], "w", buffering=1)  # noqa: SIM115

records = read_table(snakemake.input.records)
rows = pd.concat([read_table(f) for f in snakemake.input.summaries], ignore_index=True)
table = records[["record", *record_covariates(records)]].merge(rows, on="record", how="left",
                                                               validate="1:1")
write_table(table, snakemake.output[0])
