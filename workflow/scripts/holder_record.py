"""Hölder exponents, Gaussian fit, DFA and surrogate widths of one record, processed as
every series is (estimators.process: cleaned, then analysed)."""

import sys
from pathlib import Path
from typing import TYPE_CHECKING

import pandas as pd

from gaitfractal import rng as streams
from gaitfractal.data import DataError, read_job_record
from gaitfractal.estimators import process, surrogate_summary
from gaitfractal.io import exit_job, write_table
from gaitfractal.settings import (
    AnalysisSettings,
    CleaningSettings,
    RecordSettings,
    SurrogateSettings,
)

if TYPE_CHECKING:
    from snakemake.script import snakemake

sys.stderr = open(snakemake.log[0], "w", buffering=1)  # noqa: SIM115

p = snakemake.params
record = snakemake.wildcards.record
root = Path(p.root)
try:
    time, interval, cleaning = read_job_record(
        root, snakemake.input.files, database=snakemake.wildcards.database,
        settings=RecordSettings.from_config(p.records),
        cleaning=CleaningSettings.from_config(p.cleaning), fmt=p.fmt)
except DataError as err:
    exit_job(f"error while reading record {record}", err)
settings = AnalysisSettings.from_config(p.analysis)
surrogates = SurrogateSettings.from_config(p.surrogates)
out = process(interval, cleaning, settings, time_s=time)
x, result, summary = out.kept, out.result, out.summary
rng = streams.generator(surrogates.seed, "surrogates", streams.record_key(record))
null = surrogate_summary(x, h0=summary["h0"], sigma=summary["sigma"], rng=rng,
                         surrogates=surrogates, settings=settings)
write_table(pd.DataFrame({"record": record, "position": result.positions, "h": result.h}),
            snakemake.output.h)
write_table(pd.DataFrame([{**p.meta, **summary, **null}]), snakemake.output.summary)
print(f"{record}: h0 {summary['h0']:.3f}, sigma {summary['sigma']:.3f}, "
      f"alpha {summary['alpha']:.3f}", file=sys.stderr)
