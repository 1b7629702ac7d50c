"""The optional targets, each run for real at tiny sizes: `multifractality`, `sensitivity`,
`engine` and `fit_shared=true` on a copy of the session's umwdb-like run (conftest.umwdb_run), and
`calibrate` with the synthetic cohort's mirror. Each test asserts on the content of what
its target wrote, and that the target reran nothing of the run it was added to."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from conftest import SMALL, jobs_run, run_snakemake

pytestmark = [pytest.mark.workflow, pytest.mark.slow]

# a handful of surrogates and bootstrap replicates per record
MF = ("mf_n_surrogates=3", "mf_n_boot=20", "mf_n_model=20", "mf_model_grid=4",
      "mf_coverage_series=10", "mf_coverage_lengths=500")  # the wiring, not the statistics
VARIANTS = "holder_s_lo=3,clean_method=sd"
# the shared fit on a short sampler and a small shared refinement: this test checks the
# path and its caching, not the fit (make demo and make calibrate-shared check that)
SHARED = ("fit_shared=true", "fit_shared_walkers=22", "fit_shared_steps=120",
          "fit_shared_burn=40", "fit_shared_points=256", "fit_shared_check_points=6",
          "fit_shared_check_replicates=8", "fit_shared_jobs=3")
CALIBRATION = ("calibration_cohorts=3", "calibration_variant_cohorts=1",
               "calibration_variants=standardize=false", "calibration_chunk=2",
               "calibration_subjects=3", "calibration_length_min=300",
               "calibration_length_max=400")


def read(path) -> pd.DataFrame:
    return pd.read_csv(path, sep="\t")


def mtimes(work, *parts) -> dict:
    return {p: (work / p).stat().st_mtime_ns for p in parts}


DEFAULT_RUN = ("results/umwdb/tables/holder_summary.tsv",
               "results/umwdb/tables/fit_parameters.tsv",
               "results/umwdb/tables/reproduction.tsv")


def test_multifractality_target(umwdb_run, umwdb_copy):
    work = umwdb_copy
    before = mtimes(work, *DEFAULT_RUN)
    proc = run_snakemake(work, *umwdb_run.config, *MF, targets=("multifractality",))
    assert proc.returncode == 0, proc.stderr[-3000:]
    ran = jobs_run(proc)
    assert ran["multifractal_record"] == 12 and ran["multifractal_model"] == 1, ran
    assert mtimes(work, *DEFAULT_RUN) == before  # the default run's outputs are kept
    tables = work / "results" / "umwdb" / "tables"
    records = read(tables / "records.tsv")
    table = read(tables / "multifractality.tsv")
    assert set(records.record) <= set(table.record.dropna())
    rows = table[table.record.isin(records.record)]
    assert len(rows) == 12
    # c2's interval, inverted from each record's model (c2 <= 0 there): ordered, at most 0
    assert (rows.c2_lo <= rows.c2_hi).all() and (rows.c2_hi <= 0).all()
    assert np.isfinite(rows.c2_bias).all() and (rows.c2_sd > 0).all()
    assert np.isfinite(rows.delta_h).all() and rows.sigma.between(0, 1).all()
    assert (rows.j1 < rows.j2).all() and rows.mf_leaders.dtype == bool
    p_cols = [c for c in table.columns if c.startswith("p_")]
    assert p_cols and table[p_cols].stack().between(0, 1).all()
    model = read(tables / "multifractality_model.tsv")
    assert set(model.pace) == {"slow", "normal", "fast"} and np.isfinite(model.c2).all()
    verdicts = read(tables / "multifractality_verdicts.tsv")
    assert not verdicts.empty and verdicts.verdict.notna().all()
    assert "multifractal" in (tables / "multifractality.md").read_text()
    assert (work / "results" / "umwdb" / "figures" / "multifractality.png"
            ).stat().st_size > 1000


def test_sensitivity_target(umwdb_run, umwdb_copy):
    work = umwdb_copy
    before = mtimes(work, *DEFAULT_RUN)
    proc = run_snakemake(work, *umwdb_run.config, f"sensitivity_variants={VARIANTS}",
                         targets=("sensitivity",))
    assert proc.returncode == 0, proc.stderr[-3000:]
    assert jobs_run(proc)["sensitivity_variant"] == 3  # the default and the two variants
    assert mtimes(work, *DEFAULT_RUN) == before
    res = work / "results" / "umwdb" / "sensitivity"
    table = read(res / "sensitivity.tsv")
    assert set(table.variant) == {"default", "holder_s_lo=3", "clean_method=sd"}
    # the default variant is the default run: no shift
    default = table[table.variant == "default"]
    assert (default["shift"] == 0).all() and (default.estimate == default.default_estimate).all()
    h0 = table[(table.quantity == "h0") & (table.source == "data")]
    assert set(h0.pace) == {"slow", "normal", "fast"} and h0.estimate.between(-1, 1).all()
    moved = table[table.variant == "holder_s_lo=3"]
    h0_moved = moved[moved.quantity == "h0"]
    assert (h0_moved["shift"] != 0).all() and np.isfinite(h0_moved.shift_in_u).all()
    md = (res / "sensitivity.md").read_text()
    assert "holder_s_lo" in md and "clean_method" in md
    assert (res / "sensitivity.png").stat().st_size > 1000


def test_fit_shared_target(umwdb_run, umwdb_copy):
    work = umwdb_copy
    before = mtimes(work, *DEFAULT_RUN)
    proc = run_snakemake(work, *umwdb_run.config, *SHARED)
    assert proc.returncode == 0, proc.stderr[-3000:]
    ran = jobs_run(proc)
    # switching the shared fit on reruns nothing but the record of the configuration
    assert ran.get("fit_shared") == 1 and "fit" not in ran and "holder_subject" not in ran, ran
    assert ran.get("fit_shared_sample") == 1, ran  # its sampler, a job of its own
    assert "engine_design" not in ran and "engine_local" not in ran, ran  # designs reused
    # its own refinement: drawn in one job, simulated in fit_shared_jobs, joined in one
    assert ran.get("engine_shared_points") == 1 and ran.get("engine_shared_local") == 1, ran
    assert ran.get("engine_shared_chunk") == 3, ran
    assert mtimes(work, *DEFAULT_RUN) == before
    tables = work / "results" / "umwdb" / "tables"
    params = read(tables / "fit_shared.tsv")
    assert set(params.param) == {"gamma", "r0n", "B", "C", "r0n/C", "A"}
    assert (params.param == "A").sum() == 6 and params.condition.nunique() == 6  # A rows
    assert ((params["low"] <= params["median"]) & (params["median"] <= params["high"])).all()
    assert params.loc[params.param == "A", "predictive_p"].between(0, 1).all()
    assert {"rhat", "ess", "acceptance"} <= set(params.columns)
    draws = read(work / "results" / "umwdb" / "engine" / "shared_posterior.tsv")
    assert {"gamma", "r0n", "B", "C", "r0n/C"} <= set(draws) and len(draws) > 100
    assert "gamma" in (tables / "fit_shared.md").read_text()
    assert (work / "results" / "umwdb" / "figures" / "fit_shared.png").stat().st_size > 1000
    # the emulators' error at the shared posterior, before and after its refinement
    check = read(tables / "fit_shared_emulator.tsv")
    assert sorted(set(check["round"])) == [0, 1] and check.condition.nunique() == 6
    assert (check["error_sd"] >= 0).all()
    assert "refined around the shared posterior" in (tables / "fit_shared.md").read_text()
    # a fit key the designs do not depend on reruns the fits, not the shared refinement
    # (asked for the two fits' tables only: what lies downstream of them ran above)
    fits = tuple(f"results/umwdb/tables/{t}.tsv" for t in ("fit_shared", "fit_parameters"))
    again = run_snakemake(work, *umwdb_run.config, *SHARED, "fit_ci=0.9", targets=fits)
    assert again.returncode == 0, again.stderr[-3000:]
    ran = jobs_run(again)
    assert ran.get("fit_shared") == ran.get("fit_shared_sample") == ran.get("fit") == 1, ran
    assert not {"engine_shared_points", "engine_shared_chunk", "engine_shared_local",
                "engine_local"} & set(ran), ran
    # the chunks and the sampler's handoff are temporary: the joined design is what stays
    assert not list((work / "results" / "umwdb" / "engine").glob("shared/chunk-*.tsv"))
    assert not (work / "results" / "umwdb" / "engine" / "shared_sampled.pickle").exists()


def test_calibrate_target_and_the_synthetic_mirror(tmp_path):
    work = tmp_path / "work"
    # three cohorts of the assumed model and one of a variant, two per job, short series
    proc = run_snakemake(work, "database=synthetic", "synthetic_subjects=2",
                         "expected_records=12", *CALIBRATION, *SMALL,
                         targets=("calibrate", "results/synthetic/tables/records.tsv"))
    assert proc.returncode == 0, proc.stderr[-3000:]
    ran = jobs_run(proc)
    assert ran["calibration_chunk"] == 2 and ran["engine_design"] == 2, ran
    cal = work / "results" / "model" / "calibration"
    rows = read(cal / "cohorts.tsv")
    assert set(rows.k) == {0, 1, 2, 3} and (rows.status == "ok").all()
    assert set(rows.variant) == {"none", "standardize=false"}
    assert set(rows.param) == {"A", "gamma", "r0", "C", "r0/C"} and len(rows) == 4 * 5
    assert ((rows.low <= rows["median"]) & (rows["median"] <= rows.high)).all()
    assert (rows.covered == ((rows.low <= rows.truth) & (rows.truth <= rows.high))).all()
    assert rows.settings_hash.nunique() == 1 and rows.commit.nunique() == 1
    coverage = read(cal / "coverage.tsv")
    assert coverage.coverage.between(0, 1).all() and set(coverage.n) <= {1, 3}
    assert (coverage.coverage_low <= coverage.coverage).all()
    assert (coverage.coverage <= coverage.coverage_high).all()
    text = (cal / "calibration.md").read_text()
    assert "Verdict" in text and rows.settings_hash.iloc[0] in text
    assert (cal / "coverage.png").stat().st_size > 1000
    # a chunk made with other settings is refused by the aggregation, naming the fix
    chunk = cal / "chunk-0.tsv"
    stale = read(chunk).assign(settings_hash="0000")
    stale.to_csv(chunk, sep="\t", index=False)
    proc = run_snakemake(work, "database=synthetic", "synthetic_subjects=2",
                         "expected_records=12", *CALIBRATION, *SMALL, targets=("calibrate",),
                         extra=("--force", "calibration_coverage"), plain=True)
    assert proc.returncode != 0 and "made with other settings" in proc.stdout + proc.stderr
    # the synthetic cohort, simulated and laid out as a mirror, then read as umwdb's are
    records = read(work / "results" / "synthetic" / "tables" / "records.tsv")
    assert len(records) == 2 * 6 and (records.n_kept > 0).all()
