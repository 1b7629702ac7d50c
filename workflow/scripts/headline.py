"""The headline summary (Markdown) of the run: reproduction, fit, checks."""

import sys
from typing import TYPE_CHECKING

import yaml

from gaitfractal.io import read_table, write_text
from gaitfractal.report import data_stamp_markdown, headline_markdown

if TYPE_CHECKING:
    from snakemake.script import snakemake

sys.stderr = open(snakemake.log[0], "w", buffering=1)  # noqa: SIM115

inp = snakemake.input
text = headline_markdown(read_table(inp.reproduction), read_table(inp.fit),
                         read_table(inp.paper_model), read_table(inp.summary),
                         read_table(inp.records), database=snakemake.wildcards.database,
                         effect=read_table(inp.effect),
                         shared=read_table(inp.shared) if inp.get("shared") else None)
with open(inp.stamp, encoding="utf-8") as f:
    text += data_stamp_markdown(yaml.safe_load(f))
write_text(snakemake.output[0], text)
