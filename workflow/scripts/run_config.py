"""Write the validated configuration of the run (with its overrides) for the report."""

import sys
from typing import TYPE_CHECKING

import yaml

from gaitfractal.io import write_text

if TYPE_CHECKING:
    from snakemake.script import snakemake

sys.stderr = open(snakemake.log[0], "w", buffering=1)  # noqa: SIM115

write_text(snakemake.output[0], yaml.safe_dump(dict(snakemake.params.config), sort_keys=True))
