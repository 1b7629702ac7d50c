"""The Snakemake pipeline end to end, against a local HTTP server (no internet)."""

from __future__ import annotations

import hashlib
import shutil

import numpy as np
import pandas as pd
import pytest

from conftest import (
    CHILD_MONTHS,
    MODEL_RULES,
    SMALL,
    build_maturation_like,
    build_umwdb_like,
    copy_run,
    fixture_config,
    jobs_run,
    run_snakemake,
    write_sha256sums,
)

pytestmark = [pytest.mark.workflow, pytest.mark.slow]


@pytest.fixture
def umwdb_server(http_root, server):
    build_umwdb_like(http_root)
    return server


def test_umwdb_like_end_to_end(umwdb_run, tmp_path):
    """The session's full run of the umwdb-like database (conftest.umwdb_run), which took
    the data-independent outputs from the session's model run (conftest.model_run)."""
    work = umwdb_run.work
    # the model's outputs were copied in and taken as up to date: none of their jobs ran
    ran = jobs_run(umwdb_run.proc)
    assert ran["holder_subject"] == 2 and ran["fit"] == 1, ran  # one job per subject
    assert not set(ran) & set(MODEL_RULES), ran
    assert ran["scpg_ensemble"] == ran["scpg_holder"] == 3, ran  # the fitted ensembles alone
    tables = work / "results" / "umwdb" / "tables"
    records = pd.read_csv(tables / "records.tsv", sep="\t")
    strides = pd.read_csv(tables / "strides.tsv", sep="\t")
    assert len(records) == 12 and len(strides) == records.n_raw.sum()
    assert {"kept", "reason"} <= set(strides.columns)
    for n in [f"{i:02d}" for i in range(1, 11)] + ["07_fitted", "10_fitted"]:
        for ext in ("png", "pdf"):
            assert (work / "results" / "umwdb" / "figures" / f"fig{n}.{ext}"
                    ).stat().st_size > 1000
    # every output of the run is keyed by its database (the paper-model fit by "model")
    assert sorted(p.name for p in (work / "results").iterdir()) == ["model", "umwdb"]
    reproduction = pd.read_csv(tables / "reproduction.tsv", sep="\t")
    # data (18), Figures 3 and 5 over all subjects (12), model at paper and fitted (24)
    assert len(reproduction) == 18 + 12 + 12 + 12
    assert reproduction.verdict.str.contains("reproduced").all()
    # a joint verdict for the single subject's figures and for "is one of the subjects
    # the paper's"; 2 subjects cannot estimate the cohort test's covariance and 3 seeds
    # not the model rows' 6 x 6 one, so those have none here, and say why
    verdict, setting = reproduction.joint_verdict, reproduction.setting
    single = reproduction.figure.isin([3, 5])
    assert (verdict[single] != "no joint test").all()
    assert (verdict[(setting == "data") & ~single] == "no joint test").all()
    assert reproduction.joint_method[(setting == "data") & ~single].str.startswith(
        "too few subjects (2)").all()
    assert (verdict[setting.isin(["paper", "fitted"])] == "no joint test").all()
    fit = pd.read_csv(tables / "fit_parameters.tsv", sep="\t")
    assert len(fit) == 6 and (fit.A_low <= fit.A).all() and (fit.A <= fit.A_high).all()
    # the inference engine: every parameter, a global design in two chunks of 32 points and
    # one refinement design (engine.smk), diagnostics, the emulator's measured error
    assert ran["engine_design"] == 2 and ran["engine_local"] == 1, ran
    assert fit.free.eq("A,gamma,r0,C").all() and fit.predictive_p.between(0, 1).all()
    for p in ("gamma", "r0", "C", "r0_C"):
        assert ((fit[f"{p}_low"] <= fit[p]) & (fit[p] <= fit[f"{p}_high"])).all(), p
    assert (fit.covariance == "model").all()  # two subjects per condition
    params = pd.read_csv(tables / "engine_fit.tsv", sep="\t")
    assert set(params.param) == {"A", "gamma", "r0", "C", "r0/C"}
    diag = pd.read_csv(tables / "engine_diagnostics.tsv", sep="\t")
    assert len(diag) == 6 and {"rhat", "ess", "acceptance", "autocorr_steps"} <= set(diag)
    check = pd.read_csv(tables / "engine_emulator.tsv", sep="\t")
    assert set(check.stat) == {"h0", "log_sigma", "alpha", "log_cv"} and len(check) == 48
    assert set(check["round"]) == {0, 1}  # round 0: the global emulator at the same points
    draws = pd.read_csv(work / "results" / "umwdb" / "engine" / "posterior.tsv", sep="\t")
    assert draws.condition.nunique() == 6 and {"A", "gamma", "r0", "C", "r0/C"} <= set(draws)
    for name in ("engine_fit", "engine_pairs"):
        assert (work / "results" / "umwdb" / "figures" / f"{name}.png").stat().st_size > 1000
    subjects = pd.read_csv(tables / "fit_subjects.tsv", sep="\t")
    assert len(subjects) == 12 and (subjects.A_low <= subjects.A).all()
    summary = pd.read_csv(tables / "holder_summary.tsv", sep="\t")
    assert {"h0", "sigma", "alpha", "z_fgn", "p_shuffle"} <= set(summary.columns)
    manifest = pd.read_csv(work / "data" / "raw" / "umwdb" / "1.0.0" / "MANIFEST.tsv",
                           sep="\t")
    assert manifest.source_url.str.startswith(umwdb_run.url).all()

    # a second run from scratch (of these outputs alone, from the downloaded files) gives
    # byte-identical tables and figures: the records, a PNG and a PDF, one subject's Hölder
    # analysis (with its surrogates), one model ensemble and the paper-model fit. (That the
    # fit's parallel simulations equal the serial ones is tests/fit/test_fit.py's.)
    digests = {p: hashlib.sha256((work / p).read_bytes()).hexdigest()
               for p in ("results/umwdb/tables/strides.tsv", "results/umwdb/tables/records.tsv",
                         "results/umwdb/figures/qc.png", "results/umwdb/figures/qc.pdf",
                         "results/umwdb/holder/1.tsv",
                         "results/umwdb/holder/summary/2.tsv",
                         "results/umwdb/scpg/paper/slow.tsv",
                         "results/model/paper_model_fit.tsv")}
    again = tmp_path / "work"
    copy_run(work, again, parts=("config", "data"))
    proc = run_snakemake(again, *umwdb_run.config, targets=tuple(digests))
    assert proc.returncode == 0, proc.stderr[-3000:]
    for p, d in digests.items():
        assert hashlib.sha256((again / p).read_bytes()).hexdigest() == d, p
    # and with these in place nothing they depend on is left to do
    proc = run_snakemake(again, *umwdb_run.config, targets=tuple(digests), extra=("-n",))
    assert "Nothing to be done" in proc.stdout + proc.stderr


def test_refresh_refetches_what_changed_and_reruns_its_subject(umwdb_run, umwdb_copy, server,
                                                              http_root):
    # the session's run, its database served again by this test's server
    shutil.copytree(umwdb_run.work.parent / "served", http_root, dirs_exist_ok=True)
    umwdb_server, work = server, umwdb_copy
    # the per-record stage is enough to see what reruns
    summary = ("results/umwdb/tables/holder_summary.tsv",)

    # refresh with nothing changed: no file refetched, nothing downstream reruns
    proc = run_snakemake(work, *fixture_config(umwdb_server), targets=("refresh",))
    assert proc.returncode == 0 and "0 fetched" in proc.stdout, proc.stderr[-2000:]
    proc = run_snakemake(work, *fixture_config(umwdb_server), targets=summary, extra=("-n",))
    assert "Nothing to be done" in proc.stdout + proc.stderr
    # transport settings are not part of any result: changing them reruns nothing
    proc = run_snakemake(work, *fixture_config(umwdb_server), "download_timeout=7",
                         "download_retries=2", targets=summary, extra=("-n",))
    assert "Nothing to be done" in proc.stdout + proc.stderr, proc.stdout[-2000:]

    # one upstream file changes: refresh fetches it alone, and only its subject's Hölder
    # job reruns
    summaries = sorted((work / "results" / "umwdb" / "holder" / "summary").glob("*.tsv"))
    before = {p.name: p.stat().st_mtime_ns for p in summaries}
    src = umwdb_server.root / "umwdb" / "1.0.0"
    text = (src / "data" / "2n.txt").read_text()
    last = float(text.splitlines()[-1].split()[0])
    (src / "data" / "2n.txt").write_text(text + f"{last + 1.1:.4f}\t1.1000\n")
    write_sha256sums(src)
    proc = run_snakemake(work, *fixture_config(umwdb_server), targets=("refresh",))
    assert "1 fetched" in proc.stdout and "data/2n.txt" in proc.stdout, proc.stdout
    proc = run_snakemake(work, *fixture_config(umwdb_server), targets=summary)
    assert proc.returncode == 0, proc.stderr[-3000:]
    rerun = sorted(p.name for p in summaries if p.stat().st_mtime_ns != before[p.name])
    assert rerun == ["2.tsv"]

    # a raw file edited by hand is noticed before it is parsed, with the fix
    raw = work / "data" / "raw" / "umwdb" / "1.0.0" / "data" / "1s.txt"
    raw.write_text(raw.read_text().replace("\t1.4", "\t1.5", 1))
    proc = run_snakemake(work, *fixture_config(umwdb_server), targets=summary)
    assert proc.returncode != 0
    assert "data/1s.txt: its content differs from the sha256 recorded in MANIFEST.tsv" in (
        proc.stderr), proc.stderr[-3000:]
    assert "make refresh" in proc.stderr


def test_checksum_failure_stops_before_tables(umwdb_server, tmp_path):
    (umwdb_server.root / "umwdb" / "1.0.0" / "data" / "1n.txt").write_text("1\t1\n")
    work = tmp_path / "work"
    # the records' target: the data-independent jobs would run to their end first
    proc = run_snakemake(work, *fixture_config(umwdb_server),
                         targets=("results/umwdb/tables/records.tsv",))
    assert proc.returncode != 0
    assert "checksum mismatch for data/1n.txt" in proc.stdout + proc.stderr
    assert not (work / "data" / "raw" / "umwdb" / "1.0.0" / "data" / "1n.txt").exists()
    assert not (work / "data" / "raw" / "umwdb" / "1.0.0" / "MANIFEST.tsv").exists()
    assert not (work / "results" / "umwdb" / "tables" / "strides.tsv").exists()


def test_invalid_config_stops_before_any_job(tmp_path):
    proc = run_snakemake(tmp_path / "work", "clean_method=median")
    assert proc.returncode != 0
    assert "clean_method" in proc.stderr and "median" in proc.stderr
    assert not (tmp_path / "work" / "data").exists()


def test_unreachable_physionet_fails_fast_with_advice(tmp_path):
    # the records' target: the jobs that do not need the data (the estimator's check) would
    # run to their end first
    proc = run_snakemake(tmp_path / "work", "physionet_base_url=http://127.0.0.1:9",
                         "download_retries=0", targets=("results/umwdb/tables/records.tsv",))
    assert proc.returncode != 0
    out = proc.stdout + proc.stderr
    assert "could not reach http://127.0.0.1:9/umwdb/1.0.0/SHA256SUMS.txt" in out
    assert "mirror=DIR" in out and "make demo" in out


def test_children_database_from_local_server(served_maturation, http_root, tmp_path):
    """The real children's database (the read-only copy, served locally) through its
    preset: download, sheet, records, strides and QC, with the real counts. Its analysis
    stages (Hölder per record, bands' fit, age figures) are the children-like database's
    test (below), which runs them on a cohort of the same layout in a fraction of the time
    (the 50 real records' Hölder jobs alone took 100 s of the suite's 10-minute budget)."""
    work = tmp_path / "work"
    # an umwdb-like database's tables first, in the same working directory
    build_umwdb_like(http_root)
    umw = (f"physionet_base_url={served_maturation.url}", "expected_records=12",
           "min_strides=50")
    target = "results/umwdb/tables/records.tsv"
    assert run_snakemake(work, *umw, targets=(target,)).returncode == 0
    before = (work / target).read_bytes()
    # another database's targets, without --config database=: its own preset applies
    targets = tuple(f"results/gait-maturation-db/{t}" for t in (
        "tables/records.tsv", "tables/strides.tsv", "tables/qc.md", "figures/qc.png"))
    proc = run_snakemake(work, f"physionet_base_url={served_maturation.url}", *SMALL,
                         targets=targets)
    assert proc.returncode == 0, proc.stderr[-3000:]
    # the children's run keeps the other database's results as they were
    assert (work / target).read_bytes() == before
    proc = run_snakemake(work, *umw, targets=(target,), extra=("-n",))
    assert "Nothing to be done" in proc.stdout + proc.stderr
    tables = work / "results" / "gait-maturation-db" / "tables"
    strides = pd.read_csv(tables / "strides.tsv", sep="\t")
    assert len(strides) == 24148 and strides.record.nunique() == 50
    assert strides.kept.dtype == bool and 0 < (~strides.kept).sum() < 24148 * 0.2
    assert (work / "results" / "gait-maturation-db" / "figures" / "qc.png").is_file()
    # three age bands of about equal size
    records = pd.read_csv(tables / "records.tsv", sep="\t")
    # (ties in age put 18, 15 and 17 of the 50 records in the bands)
    assert records.band.nunique() == 3 and records.band.value_counts().min() >= 50 // 3 - 2
    edges = np.quantile(records.age_years, [1 / 3, 2 / 3])
    for band, ages in records.groupby("band", sort=False).age_years:
        lo, hi = (float(v) for v in band.split()[-1].split("-"))
        assert lo <= ages.min() and ages.max() <= hi, band
        assert any(abs(e - hi) < 0.01 for e in edges) or abs(hi - records.age_years.max()) < 0.01
    assert (records.condition == records.band).all()


def test_childrens_like_database_bands_and_age_trends(http_root, server, tmp_path):
    """A children's database (the gait-maturation-db preset: one group, split into age
    bands) at six children: the exponents against age, the model fitted per band (A,
    gamma and r0 / C) against the bands' median age, and the headline (the real children's data are
    the test above, up to the QC)."""
    build_maturation_like(http_root)
    work = tmp_path / "work"
    proc = run_snakemake(work, f"physionet_base_url={server.url}", "database=gait-maturation-db",
                         "expected_records=6", "min_strides=50", *SMALL,
                         targets=tuple(f"results/gait-maturation-db/{t}" for t in (
                             "figures/age.png", "figures/fit_groups.png",
                             "tables/headline.md")))
    assert proc.returncode == 0, proc.stderr[-3000:]
    res = work / "results" / "gait-maturation-db"
    records = pd.read_csv(res / "tables" / "records.tsv", sep="\t")
    assert len(records) == 6 and records.band.nunique() == 3
    assert (records.groupby("band").size() == 2).all() and (records.condition == records.band).all()
    assert np.allclose(records.age_years.sort_values(), np.array(CHILD_MONTHS) / 12, atol=0.01)
    ages = pd.read_csv(res / "tables" / "age.tsv", sep="\t")
    assert len(ages) == 6 and {"age_months", "h0", "alpha"} <= set(ages.columns)
    assert ages.alpha.between(0, 2).all()
    trends = pd.read_csv(res / "tables" / "age_trends.tsv", sep="\t")
    assert len(trends) >= 2 and trends.n.eq(6).all() and trends.pearson_r.between(-1, 1).all()
    assert (res / "figures" / "age.png").stat().st_size > 1000
    fit = pd.read_csv(res / "tables" / "fit_parameters.tsv", sep="\t")
    assert fit.condition.tolist() == list(dict.fromkeys(records.band))
    assert {"A", "A_low", "A_high", "gamma", "gamma_low", "gamma_high", "r0_C", "r0_C_low",
            "r0_C_high", "predictive_p", "age_years"} <= set(fit.columns)
    assert fit.age_years.is_monotonic_increasing
    headline = (res / "tables" / "headline.md").read_text()
    # the model's adequacy first, then every band's gamma (fitted per band)
    assert "gamma:" in headline and "The model " in headline
    assert headline.index("The model ") < headline.index("A [95 % interval]")
    assert (res / "figures" / "fit_groups.png").stat().st_size > 1000


@pytest.mark.parametrize("config, message", [
    (("holder_s_l0=3",), "unknown config key 'holder_s_l0' (did you mean holder_s_lo"),
    (("fit_paper_gammas=1.2.3",), "config key fit_paper_gammas='1.2.3' is not a "
                                  "comma-separated list of float values"),
    (("clean_method=median",), "config key clean_method='median': must be one of"),
])
def test_config_errors_are_one_line_each_and_name_the_key(tmp_path, config, message):
    proc = run_snakemake(tmp_path / "work", *config, extra=("-n",))
    out = proc.stdout + proc.stderr
    assert proc.returncode != 0
    assert message in out, out[-2000:]
    assert len(out.splitlines()) < 15  # not the schema, not a traceback


def test_plain_snakemake_shows_a_mapping_error_on_the_console(http_root, server, tmp_path):
    base = build_umwdb_like(http_root)
    (base / "data" / "1s.txt").rename(base / "data" / "one-slowish.txt")
    from conftest import write_sha256sums

    write_sha256sums(base)
    work = tmp_path / "work"
    proc = run_snakemake(work, *fixture_config(server), plain=True,
                         targets=("results/umwdb/tables/records.tsv",))
    assert proc.returncode != 0
    out = proc.stdout + proc.stderr
    assert "record_pattern matched 11 files, expected 12" in out
    assert "data/one-slowish.txt" in out


def test_a_mistyped_subject_target_names_the_subjects(umwdb_run, umwdb_copy):
    # the Hölder stage's outputs are per subject; a record's name there is not one
    proc = run_snakemake(umwdb_copy, *umwdb_run.config, extra=("-n",),
                         targets=("results/umwdb/holder/1-slow-free.tsv",))
    out = proc.stdout + proc.stderr
    assert proc.returncode != 0
    assert "no subject '1-slow-free' in results/umwdb/tables/records.tsv" in out
    assert "the subjects are: 1, 2" in out

