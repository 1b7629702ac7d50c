"""The 30 published numbers beside the reproduction, with uncertainties and verdicts."""

import sys
from typing import TYPE_CHECKING

from gaitfractal import rng as streams
from gaitfractal.data import holder_by_record
from gaitfractal.estimators import reproduced_values
from gaitfractal.io import read_table, write_table
from gaitfractal.report import reproduction_table
from gaitfractal.settings import FitSettings

if TYPE_CHECKING:
    from snakemake.script import snakemake

sys.stderr = open(snakemake.log[0], "w", buffering=1)  # noqa: SIM115

inp = snakemake.input
fit = FitSettings.from_config(snakemake.params.fit)
h = holder_by_record(map(read_table, inp.h))
chosen = read_table(inp.subject)
values, joint = reproduced_values(
    h, read_table(inp.records), read_table(inp.summary), chosen.subject[0],
    {"paper": list(map(read_table, inp.model_paper)),
     "fitted": list(map(read_table, inp.model_fitted))},
    bin_width=snakemake.params.bin_width, n_boot=fit.n_boot,
    rng=streams.generator(fit.seed, "reproduction"), k=fit.reproduction_k,
    # figure_subject: auto picks the subject closest to the paper: its rows are no test
    selected=str(chosen.reason[0]).startswith("auto"))
write_table(reproduction_table(values, joint, k=fit.reproduction_k,
                               alpha=fit.reproduction_alpha),
            snakemake.output.table, float_format="%.4g")
