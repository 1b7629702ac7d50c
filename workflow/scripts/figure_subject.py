"""Choose the subject shown in the single-subject figures, and say why."""

import sys
from typing import TYPE_CHECKING

import pandas as pd

from gaitfractal.io import exit_job, read_table, write_table
from gaitfractal.report import choose_figure_subject

if TYPE_CHECKING:
    from snakemake.script import snakemake

sys.stderr = open(snakemake.log[0], "w", buffering=1)  # noqa: SIM115

try:
    subject, reason = choose_figure_subject(read_table(snakemake.input.records),
                                            snakemake.params.requested,
                                            read_table(snakemake.input.summary))
except ValueError as err:
    exit_job("error while choosing the figure subject", err)
print(f"figure subject {subject}: {reason}", file=sys.stderr)
write_table(pd.DataFrame({"subject": [subject], "reason": [reason]}), snakemake.output[0])
