"""Checks: observed Hölder widths against surrogates, and DFA against Hölder h0."""

import sys
from typing import TYPE_CHECKING

import pandas as pd

from gaitfractal._io import save_figure
from gaitfractal.figures import dfa_holder_figure, surrogate_width_figure

if TYPE_CHECKING:
    from snakemake.script import snakemake

sys.stderr = open(snakemake.log[0], "w", buffering=1)  # noqa: SIM115

summary = pd.read_csv(snakemake.input.summary, sep="\t", dtype={"subject": str})
synthetic = snakemake.params.synthetic
save_figure(surrogate_width_figure(summary, synthetic=synthetic), snakemake.output.surrogates)
save_figure(dfa_holder_figure(summary, synthetic=synthetic), snakemake.output.dfa)
