"""Headline summary of a one-walk-per-subject database: exponents against age."""

import sys
from typing import TYPE_CHECKING

from gaitfractal.io import read_table, write_text
from gaitfractal.report import maturation_markdown

if TYPE_CHECKING:
    from snakemake.script import snakemake

sys.stderr = open(snakemake.log[0], "w", buffering=1)  # noqa: SIM115

inp = snakemake.input
write_text(snakemake.output[0], maturation_markdown(
    read_table(inp.summary), read_table(inp.trends), read_table(inp.records)))
