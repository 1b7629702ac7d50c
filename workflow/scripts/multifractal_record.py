"""The multifractality check of one record: its raw intervals processed as every series is
(estimators.process), then wavelet-leader c2, MFDFA delta_h and Struzik's sigma, each
against the same fGn, phase-randomised and shuffled surrogates."""

import sys
import time
from pathlib import Path
from typing import TYPE_CHECKING

import pandas as pd

from gaitfractal import rng as streams
from gaitfractal.data import DataError, read_job_record
from gaitfractal.estimators import process, record_statistics
from gaitfractal.io import exit_job, write_table
from gaitfractal.settings import (
    AnalysisSettings,
    CleaningSettings,
    MultifractalSettings,
    RecordSettings,
)

if TYPE_CHECKING:
    from snakemake.script import snakemake

sys.stderr = open(snakemake.log[0], "w", buffering=1)  # noqa: SIM115

t0 = time.perf_counter()
p = snakemake.params
record = snakemake.wildcards.record
root = Path(p.root)
try:
    time_s, interval, cleaning = read_job_record(
        root, snakemake.input.files, database=snakemake.wildcards.database,
        settings=RecordSettings.from_config(p.records),
        cleaning=CleaningSettings.from_config(p.cleaning), fmt=p.fmt)
except DataError as err:
    exit_job(f"error while reading record {record}", err)
analysis = AnalysisSettings.from_config(p.analysis)
settings = MultifractalSettings.from_config(p.multifractal)
out = process(interval, cleaning, analysis, time_s=time_s, dfa=False)
rng = streams.generator(settings.seed, "multifractal", streams.record_key(record))
row = record_statistics(out.kept, h0=out.summary["h0"], sigma=out.summary["sigma"], rng=rng,
                        settings=settings, analysis=analysis)
# no wall time in the table (outputs are byte-identical for one configuration): the log has it
row = {**p.meta, "n_strides": out.summary["n_strides"], "h0": out.summary["h0"], **row}
write_table(pd.DataFrame([row]), snakemake.output[0])
print(f"{record}: c2 {row['c2']:+.3f} [{row['c2_lo']:+.3f}, {row['c2_hi']:+.3f}], delta_h "
      f"{row['delta_h']:.3f}, sigma {row['sigma']:.3f}; {time.perf_counter() - t0:.2f} s",
      file=sys.stderr)
