"""Checks: observed Hölder widths against surrogates, and DFA against Hölder h0."""

import sys
from typing import TYPE_CHECKING

from gaitfractal.figures import dfa_holder_figure, save_figure, surrogate_width_figure
from gaitfractal.io import read_table

if TYPE_CHECKING:
    from snakemake.script import snakemake

sys.stderr = open(snakemake.log[0], "w", buffering=1)  # noqa: SIM115

summary = read_table(snakemake.input.summary)
synthetic = snakemake.params.synthetic
save_figure(surrogate_width_figure(summary, synthetic=synthetic), snakemake.output.surrogates)
save_figure(dfa_holder_figure(summary, synthetic=synthetic), snakemake.output.dfa)
