"""The shared fit's refinement design: the chunks engine_shared_chunk.py simulated, joined
in the order of the points (docs/method.md §4.3) and stamped with the commit."""

import sys
from typing import TYPE_CHECKING

import pandas as pd

from gaitfractal.fit import join_refinement
from gaitfractal.io import exit_job, git_commit, read_table, write_table

if TYPE_CHECKING:
    from snakemake.script import snakemake

sys.stderr = open(snakemake.log[0], "w", buffering=1)  # noqa: SIM115

try:
    table = join_refinement([read_table(path) for path in snakemake.input.chunks])
except ValueError as err:  # the reason on the console too, not only in the log
    exit_job(f"error in the shared refinement of {snakemake.wildcards.database}", err)
if table.empty:  # no refinement anywhere (engine_rounds = 0)
    table = pd.DataFrame(columns=["condition", "round", "role", "point"])
else:
    table["commit"] = git_commit(snakemake.scriptdir)
write_table(table, snakemake.output.design)
print(f"engine: {len(table)} shared refinement series from "
      f"{len(snakemake.input.chunks)} chunks", file=sys.stderr)
