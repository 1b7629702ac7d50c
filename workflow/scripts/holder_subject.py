"""Hölder exponents, Gaussian fit, DFA and surrogate widths of each record of one subject,
processed as every series is (estimators.process: cleaned, then analysed); each record on
its own, with its own surrogate stream, so a record's rows do not depend on its subject's
other records."""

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
root = Path(p.root)
record_settings = RecordSettings.from_config(p.record_settings)
cleaning_settings = CleaningSettings.from_config(p.cleaning)
settings = AnalysisSettings.from_config(p.analysis)
surrogates = SurrogateSettings.from_config(p.surrogates)
h_tables, summaries = [], []
for rec in p.records:
    record = rec["record"]
    try:
        time, interval, cleaning = read_job_record(
            root, [root / f for f in rec["files"]], database=snakemake.wildcards.database,
            settings=record_settings, cleaning=cleaning_settings, fmt=rec["fmt"])
    except DataError as err:
        exit_job(f"error while reading record {record}", err)
    out = process(interval, cleaning, settings, time_s=time)
    x, result, summary = out.kept, out.result, out.summary
    rng = streams.generator(surrogates.seed, "surrogates", streams.record_key(record))
    null = surrogate_summary(x, h0=summary["h0"], sigma=summary["sigma"], rng=rng,
                             surrogates=surrogates, settings=settings)
    if len(result.h):
        h_tables.append(pd.DataFrame({"record": record, "position": result.positions,
                                      "h": result.h}))
    summaries.append({**rec["meta"], **summary, **null})
    print(f"{record}: h0 {summary['h0']:.3f}, sigma {summary['sigma']:.3f}, "
          f"alpha {summary['alpha']:.3f}", file=sys.stderr)
# records without exponents have no rows (the table keeps its header)
h = (pd.concat(h_tables, ignore_index=True) if h_tables
     else pd.DataFrame({"record": [], "position": [], "h": []}))
write_table(h, snakemake.output.h)
write_table(pd.DataFrame(summaries), snakemake.output.summary)
