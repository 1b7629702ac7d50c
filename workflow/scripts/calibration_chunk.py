"""One chunk of the calibration: cohorts of known truth (drawn from the engine's prior,
or under a model variant the fit does not assume), simulated, processed and fitted
through the engine as a condition of the data is; every row stamped with the settings
hash and the commit (docs/method.md §4.4)."""

import sys
import time
from typing import TYPE_CHECKING

import pandas as pd

from gaitfractal.data import cleaning_for
from gaitfractal.fit import (
    calibrate_cohort,
    calibration_plan,
    calibration_stamp,
    read_design,
    simulate_design,
    variant_params,
)
from gaitfractal.io import exit_job, git_commit, write_table
from gaitfractal.model import SCPGParams
from gaitfractal.settings import (
    AnalysisSettings,
    CalibrationSettings,
    CleaningSettings,
    EngineSettings,
    ModelSettings,
)

if TYPE_CHECKING:
    from snakemake.script import snakemake

sys.stderr = open(snakemake.log[0], "w", buffering=1)  # noqa: SIM115

p = snakemake.params
cal = CalibrationSettings.from_config(p.calibration)
engine = EngineSettings.from_config(p.engine)
base = SCPGParams(**ModelSettings.from_config(p.model).overrides())
analysis = AnalysisSettings.from_config(p.analysis)
cleaning = cleaning_for(p.database, CleaningSettings.from_config(p.cleaning))
try:
    design = read_design(snakemake.input.design,
                         {**p.design, **p.model, **p.analysis, **p.cleaning}, database=p.database)
except ValueError as err:
    exit_job("error in the calibration", err)


def simulator(model):
    return lambda points: simulate_design(points, model, analysis=analysis,
                                          cleaning=cleaning, n_jobs=snakemake.threads)


i = int(snakemake.wildcards.chunk)
plan = calibration_plan(cal, engine).iloc[i * cal.chunk:(i + 1) * cal.chunk]
rows = []
for row in plan.to_dict("records"):
    start = time.perf_counter()
    out = calibrate_cohort(row, design, simulator(base), cal, engine,
                           simulate_truth=simulator(variant_params(base, row["variant"])),
                           ci=p.ci, predictive_draws=p.predictive_draws)
    seconds = time.perf_counter() - start
    rows += [{**r, "seconds": round(seconds, 1)} for r in out]
    print(f"cohort {row['k']} ({row['variant']}): {seconds:.1f} s; "
          + ", ".join(f"{r['param']} {'hit' if r.get('covered') else 'miss'}" for r in out
                      if r.get("param")), file=sys.stderr, flush=True)
table = pd.DataFrame(rows)
table["settings_hash"] = calibration_stamp(p.stamp)
table["commit"] = git_commit(snakemake.scriptdir)
write_table(table.drop(columns="seconds"), snakemake.output.rows)
write_table(table[["k", "seconds"]].drop_duplicates(), snakemake.output.times)
