"""Fit A per condition (and per subject) to the cleaned data's statistics."""

import sys
import time
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
import pandas as pd

from gaitfractal._io import write_table
from gaitfractal.analysis import AnalysisSettings
from gaitfractal.fit import default_A_grid, fit_cohort
from gaitfractal.scpg import SCPGParams

if TYPE_CHECKING:
    from snakemake.script import snakemake

sys.stderr = open(snakemake.log[0], "w", buffering=1)  # noqa: SIM115

p = snakemake.params
cfg = p.fit
settings = AnalysisSettings.from_config(p.analysis)
observed = pd.read_csv(snakemake.input.summary, sep="\t", dtype={"subject": str})
seeds = [int(s) for s in np.random.SeedSequence(cfg["seed"]).generate_state(cfg["n_seeds"])]
start = time.perf_counter()
result = fit_cohort(
    observed, seeds=seeds, base_params=SCPGParams(**p.overrides),
    A_grid=default_A_grid(cfg["A_min"], cfg["A_max"], cfg["A_per_octave"]),
    stats=cfg["stats"], refine=cfg["refine"], sim_noise=cfg["sim_noise"],
    n_boot=cfg["n_boot"], ci=cfg["ci"], subjects=cfg["subjects"],
    holder_kwargs=settings.holder_kwargs, bin_width=settings.bin_width,
    dfa_kwargs=settings.dfa_kwargs, n_jobs=snakemake.threads,
    rng=np.random.default_rng(cfg["seed"]))
elapsed = time.perf_counter() - start
conditions = result.conditions.copy()
conditions.insert(0, "condition", [f"{r.pace}-{'metronome' if r.metronome else 'free'}"
                                   for r in conditions.itertuples()])
subjects = result.subjects.copy()
if p.synthetic:  # the synthetic cohort's truth travels with its files
    truth = pd.read_csv(Path(snakemake.input.manifest).parent / "truth.tsv", sep="\t",
                        dtype={"subject": str})
    per_cond = truth.groupby(["pace", "metronome"]).agg(
        A_true=("A_condition", "first"), A_true_subject_mean=("A", "mean"),
        f0_true=("f0", "mean")).reset_index()
    conditions = conditions.merge(per_cond, on=["pace", "metronome"], how="left")
    if len(subjects):
        subjects = subjects.merge(truth[["subject", "pace", "metronome", "A"]].rename(
            columns={"A": "A_true"}), on=["subject", "pace", "metronome"], how="left")
write_table(conditions, snakemake.output.conditions)
write_table(subjects, snakemake.output.subjects)
print(f"fit: {result.n_evaluations} simulated series in {elapsed:.1f} s", file=sys.stderr)
print(conditions[["condition", "f0", "A", "A_low", "A_high", "objective"]].to_string(),
      file=sys.stderr)
