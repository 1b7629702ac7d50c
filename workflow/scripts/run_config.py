"""Write the validated configuration of the run (with its overrides) for the report, and
the data it describes (the sample sheet's and files' sha256, key data_stamp)."""

import sys
from typing import TYPE_CHECKING

import yaml

from gaitfractal.io import write_text

if TYPE_CHECKING:
    from snakemake.script import snakemake

sys.stderr = open(snakemake.log[0], "w", buffering=1)  # noqa: SIM115

with open(snakemake.input.stamp, encoding="utf-8") as f:
    stamp = yaml.safe_load(f)
write_text(snakemake.output[0], yaml.safe_dump({**dict(snakemake.params.config),
                                                "data_stamp": stamp}, sort_keys=True))
