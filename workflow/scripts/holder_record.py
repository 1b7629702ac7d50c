"""Hölder exponents, Gaussian fit, DFA and surrogate widths of one cleaned record."""

import sys
from typing import TYPE_CHECKING

import pandas as pd

from gaitfractal import rng as streams
from gaitfractal.data import record_series
from gaitfractal.estimators import summarise, surrogate_summary
from gaitfractal.io import read_table, write_table
from gaitfractal.settings import AnalysisSettings, SurrogateSettings

if TYPE_CHECKING:
    from snakemake.script import snakemake

sys.stderr = open(snakemake.log[0], "w", buffering=1)  # noqa: SIM115

record = snakemake.wildcards.record
strides = read_table(snakemake.input.strides)
x = record_series(strides, record)
meta = strides.loc[strides.record == record, ["database", "record", "subject", "pace",
                                              "metronome"]].iloc[0].to_dict()
settings = AnalysisSettings.from_config(snakemake.params.analysis)
surrogates = SurrogateSettings.from_config(snakemake.params.surrogates)
result, summary = summarise(x, settings)
rng = streams.generator(surrogates.seed, "surrogates", streams.record_key(record))
null = surrogate_summary(x, h0=summary["h0"], sigma=summary["sigma"], rng=rng,
                         surrogates=surrogates, settings=settings)
write_table(pd.DataFrame({"record": record, "position": result.positions, "h": result.h}),
            snakemake.output.h)
write_table(pd.DataFrame([{**meta, **summary, **null}]), snakemake.output.summary)
print(f"{record}: h0 {summary['h0']:.3f}, sigma {summary['sigma']:.3f}, "
      f"alpha {summary['alpha']:.3f}", file=sys.stderr)
