"""The fit of the paper's own model figures, as a README finding (Markdown)."""

import sys
from typing import TYPE_CHECKING

from gaitfractal.io import read_table, write_text
from gaitfractal.report import paper_model_markdown

if TYPE_CHECKING:
    from snakemake.script import snakemake

sys.stderr = open(snakemake.log[0], "w", buffering=1)  # noqa: SIM115

write_text(snakemake.output[0], paper_model_markdown(read_table(snakemake.input.fits),
                                                     read_table(snakemake.input.summary)))
