"""Headline summary of the children's database: Hölder and DFA exponents against age."""

import sys
from typing import TYPE_CHECKING

import pandas as pd

from gaitfractal._io import write_text
from gaitfractal.report import maturation_markdown

if TYPE_CHECKING:
    from snakemake.script import snakemake

sys.stderr = open(snakemake.log[0], "w", buffering=1)  # noqa: SIM115

inp = snakemake.input
write_text(snakemake.output[0], maturation_markdown(
    pd.read_csv(inp.summary, sep="\t"), pd.read_csv(inp.trends, sep="\t"),
    pd.read_csv(inp.records, sep="\t")))
