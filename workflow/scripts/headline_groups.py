"""Headline summary of a groups or covariate-band design (and the children's exponents
against age)."""

import sys
from typing import TYPE_CHECKING

import yaml

from gaitfractal.fit import identified
from gaitfractal.io import read_table, write_text
from gaitfractal.report import data_stamp_markdown, groups_markdown, maturation_markdown
from gaitfractal.settings import FitSettings, GroupSettings

if TYPE_CHECKING:
    from snakemake.script import snakemake

sys.stderr = open(snakemake.log[0], "w", buffering=1)  # noqa: SIM115

inp, p = snakemake.input, snakemake.params
groups = GroupSettings.from_config(p.groups)
records = read_table(inp.records)
text = groups_markdown(read_table(inp.conditions), read_table(inp.comparison),
                       read_table(inp.fit), records, database=snakemake.wildcards.database,
                       params=identified(FitSettings.from_config(p.fit).free),
                       covariate=p.covariate or None,
                       alpha=groups.alpha, real=not p.synthetic,
                       min_subjects=groups.min_subjects)
if inp.get("trends"):
    text = maturation_markdown(read_table(inp.summary), read_table(inp.trends), records) + (
        "\n" + text)
with open(inp.stamp, encoding="utf-8") as f:
    text += data_stamp_markdown(yaml.safe_load(f))
write_text(snakemake.output[0], text)
