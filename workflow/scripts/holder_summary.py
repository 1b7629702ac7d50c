"""Gather the per-record Hölder summaries into one table, in the records table's order."""

import sys
from typing import TYPE_CHECKING

import pandas as pd

from gaitfractal._io import write_table

if TYPE_CHECKING:
    from snakemake.script import snakemake

sys.stderr = open(snakemake.log[0], "w", buffering=1)  # noqa: SIM115

records = pd.read_csv(snakemake.input.records, sep="\t", dtype={"subject": str})
rows = pd.concat([pd.read_csv(f, sep="\t", dtype={"subject": str})
                  for f in snakemake.input.summaries], ignore_index=True)
extra = [c for c in records.columns if c not in rows.columns and c in ("age_months",)]
table = records[["record", *extra]].merge(rows, on="record", how="left", validate="1:1")
write_table(table, snakemake.output[0])
