"""Draw, process and fit one calibration cohort of known truth (fit.calibration)."""

import sys
import time
from typing import TYPE_CHECKING

from gaitfractal.data import cleaning_for
from gaitfractal.fit import calibration_cohort
from gaitfractal.io import write_table
from gaitfractal.settings import (
    AnalysisSettings,
    CalibrationSettings,
    CleaningSettings,
    FitSettings,
    ModelSettings,
    RecordSettings,
    SyntheticSettings,
)

if TYPE_CHECKING:
    from snakemake.script import snakemake

sys.stderr = open(snakemake.log[0], "w", buffering=1)  # noqa: SIM115

p = snakemake.params
k = int(snakemake.wildcards.k)
# the cohort stands in for database=synthetic: its recorder rate times the heel strikes
cleaning = cleaning_for("synthetic", CleaningSettings.from_config(p.cleaning))
start = time.perf_counter()
rows = calibration_cohort(
    k, CalibrationSettings(seed=p.seed), synthetic=SyntheticSettings.from_config(p.synthetic),
    fit=FitSettings.from_config(p.fit), model=ModelSettings.from_config(p.model),
    analysis=AnalysisSettings.from_config(p.analysis), cleaning=cleaning,
    records=RecordSettings.from_config(p.records), n_jobs=snakemake.threads,
    log=lambda line: print(line, file=sys.stderr, flush=True))
write_table(rows, snakemake.output[0])  # the wall time goes to the log only
print(f"cohort {k}: {time.perf_counter() - start:.1f} s", file=sys.stderr)
print(rows[["condition", "A_hat", "A_low", "A_high", "A_condition", "covered_condition"]]
      .to_string(), file=sys.stderr)
