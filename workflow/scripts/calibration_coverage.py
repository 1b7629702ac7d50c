"""Coverage of the engine's intervals over the calibration's cohorts, and the verdict of
docs/method.md §4.4; refuses chunks of other settings or code."""

import sys
from typing import TYPE_CHECKING

import pandas as pd

from gaitfractal.fit import calibration_stamp, calibration_verdict, check_stamps, coverage_table
from gaitfractal.io import exit_job, read_table, write_table, write_text
from gaitfractal.report import calibration_markdown
from gaitfractal.settings import CalibrationSettings

if TYPE_CHECKING:
    from snakemake.script import snakemake

sys.stderr = open(snakemake.log[0], "w", buffering=1)  # noqa: SIM115

p = snakemake.params
cal = CalibrationSettings.from_config(p.calibration)
rows = pd.concat([read_table(f) for f in snakemake.input.rows], ignore_index=True)
times = pd.concat([read_table(f) for f in snakemake.input.times], ignore_index=True)
try:
    check_stamps(rows, calibration_stamp(p.stamp))
except ValueError as err:
    exit_job("error in the calibration", err)
table = coverage_table(rows, level=0.95)
verdict = calibration_verdict(table, cal)
write_table(rows, snakemake.output.rows)
write_table(table, snakemake.output.table)
write_text(snakemake.output.markdown, calibration_markdown(
    table, verdict, cohorts=int(rows.k.nunique()), stamp=str(rows.settings_hash.iloc[0]),
    commit=str(rows.commit.iloc[0]), minutes=float(times.seconds.sum()) / 60))
print(table.to_string(), file=sys.stderr)
