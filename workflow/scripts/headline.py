"""The headline summary (Markdown) of the run: reproduction, fit, checks."""

import sys
from typing import TYPE_CHECKING

import pandas as pd

from gaitfractal._io import write_text
from gaitfractal.report import headline_markdown

if TYPE_CHECKING:
    from snakemake.script import snakemake

sys.stderr = open(snakemake.log[0], "w", buffering=1)  # noqa: SIM115


def read(path):
    return pd.read_csv(path, sep="\t", dtype={"subject": str})


inp = snakemake.input
text = headline_markdown(read(inp.reproduction), read(inp.fit), read(inp.paper_model),
                         read(inp.summary), read(inp.records),
                         database=snakemake.params.database, subjects=read(inp.subjects))
write_text(snakemake.output[0], text)
