"""Choose the subject shown in the single-subject figures, and say why."""

import sys
from typing import TYPE_CHECKING

import pandas as pd

from gaitfractal.io import read_table, write_table
from gaitfractal.report import choose_figure_subject

if TYPE_CHECKING:
    from snakemake.script import snakemake

sys.stderr = open(snakemake.log[0], "w", buffering=1)  # noqa: SIM115

try:
    subject, reason = choose_figure_subject(read_table(snakemake.input.records),
                                            snakemake.params.requested,
                                            read_table(snakemake.input.summary))
except ValueError as err:
    print(f"error: {err}", file=sys.stderr)
    sys.__stderr__.write(f"\nerror while choosing the figure subject:\n{err}\n")
    sys.exit(1)
print(f"figure subject {subject}: {reason}", file=sys.stderr)
write_table(pd.DataFrame({"subject": [subject], "reason": [reason]}), snakemake.output[0])
