"""Choose the subject shown in the single-subject figures, and say why."""

import sys
from typing import TYPE_CHECKING

import pandas as pd

from gaitfractal._io import write_table
from gaitfractal.paper import choose_figure_subject

if TYPE_CHECKING:
    from snakemake.script import snakemake

sys.stderr = open(snakemake.log[0], "w", buffering=1)  # noqa: SIM115

records = pd.read_csv(snakemake.input.records, sep="\t", dtype={"subject": str})
summary = (pd.read_csv(snakemake.input.summary, sep="\t")
           if "summary" in snakemake.input.keys() else None)
try:
    subject, reason = choose_figure_subject(records, snakemake.params.requested, summary)
except ValueError as err:
    print(f"error: {err}", file=sys.stderr)
    sys.exit(1)
print(f"figure subject {subject}: {reason}", file=sys.stderr)
write_table(pd.DataFrame({"subject": [subject], "reason": [reason]}), snakemake.output[0])
