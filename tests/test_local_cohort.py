"""A lab's own cohort through the whole pipeline: stride files with arbitrary names and a
hand-written sample sheet, `database=local`, configured by keys alone."""

from __future__ import annotations

import hashlib

import pandas as pd
import pytest
import yaml

from conftest import MODEL_RULES, SMALL, build_local_cohort, copy_run, jobs_run, run_snakemake

pytestmark = [pytest.mark.workflow, pytest.mark.slow]
BASE = ("database=local", "min_strides=50", *SMALL)
LOCAL = (*BASE, "fit_params=A,gamma")  # r0 and C held at scpg_*


def test_local_cohort_end_to_end(tmp_path, model_run):
    data = tmp_path / "lab" / "strides"
    sheet = build_local_cohort(data)
    work = tmp_path / "work"
    copy_run(model_run, work, parts=("results/model",))  # the estimators' check
    proc = run_snakemake(work, *LOCAL, f"data_dir={data}", f"samples={sheet}")
    assert proc.returncode == 0, proc.stderr[-3000:]
    assert not set(jobs_run(proc)) & set(MODEL_RULES)
    res = work / "results" / "local"
    assert sorted(p.name for p in (work / "results").iterdir()) == ["local", "model"]
    assert not (work / "data").exists()  # nothing downloaded
    records = pd.read_csv(res / "tables" / "records.tsv", sep="\t", dtype={"subject": str})
    assert len(records) == 8 and set(records.group) == {"PD", "control"}
    assert (records.condition == records.group).all()
    assert {"age_years", "sex", "sha256"} <= set(records.columns)
    assert set(records.format) == {"text-1col", "text-2col"}
    # the run's sheet is the configured one, as it was read
    assert pd.read_csv(res / "samples.tsv", sep="\t").record.tolist() == pd.read_csv(
        sheet, sep="\t").record.tolist()
    summary = pd.read_csv(res / "tables" / "holder_summary.tsv", sep="\t")
    assert {"group", "condition", "age_years", "h0", "alpha"} <= set(summary.columns)
    conditions = pd.read_csv(res / "tables" / "conditions.tsv", sep="\t")
    assert conditions.condition.tolist() == ["PD", "control"]
    assert (conditions.n_subjects == 4).all()
    # the controls' strides are the more correlated: their DFA alpha is higher
    alpha = conditions.set_index("condition").alpha
    assert alpha["control"] > alpha["PD"]
    comparison = pd.read_csv(res / "tables" / "group_comparison.tsv", sep="\t")
    row = comparison[comparison.stat == "alpha"].iloc[0]
    assert (row.condition_a, row.condition_b, bool(row.paired)) == ("PD", "control", False)
    assert row.diff_low <= row["diff"] <= row.diff_high
    fit = pd.read_csv(res / "tables" / "fit_parameters.tsv", sep="\t")
    assert fit.condition.tolist() == ["PD", "control"] == fit.group.tolist()
    for p in ("A", "gamma"):
        assert ((fit[f"{p}_low"] <= fit[p]) & (fit[p] <= fit[f"{p}_high"])).all(), fit
    assert fit.free.eq("A,gamma").all() and fit.fixed.eq("r0,C").all()
    assert fit.r0_C_low.isna().all() and (fit.C == 25).all()  # held at scpg_C
    for name in ("groups.png", "fit_groups.png", "qc.png", "surrogates.png"):
        assert (res / "figures" / name).stat().st_size > 1000
    headline = (res / "tables" / "headline.md").read_text()
    assert "`local`" in headline and "| PD | 4 |" in headline
    assert "gamma:" in headline and "r0_C" not in headline  # a verdict per fitted parameter
    # the results say what data they describe: the sheet's and the files' sha256
    stamp = yaml.safe_load((res / "data_stamp.yaml").read_text())
    assert stamp["records"] == 8 and stamp["sheet"] == str(sheet)
    assert yaml.safe_load((res / "config_used.yaml").read_text())["data_stamp"] == stamp
    assert f"*Data: 8 records of {sheet} (sha256 {stamp['sheet_sha256'][:12]})" in headline
    # a bad sheet, or a bad file, after this good run leaves its results as they were
    before = _hashes(res)
    bad_sheet = sheet.with_name("bad.tsv")
    bad_sheet.write_text(sheet.read_text().replace("\tPD\t", "\t\t", 1))
    bad_file = next(data.rglob("*.dat"))
    good_text = bad_file.read_text()
    for config in ((f"samples={bad_sheet}",),
                   (f"samples={sheet}", "_bad_file")):
        if "_bad_file" in config:
            bad_file.write_text(good_text.replace("\n", "\nnot a number\n", 1))
        proc = run_snakemake(work, *LOCAL, f"data_dir={data}", config[0], plain=True)
        assert proc.returncode != 0 and "Traceback" not in proc.stdout + proc.stderr
        assert _hashes(res) == before, config
    bad_file.write_text(good_text)


def _hashes(folder):
    return {str(p.relative_to(folder)): hashlib.sha256(p.read_bytes()).hexdigest()
            for p in sorted(folder.rglob("*")) if p.is_file()}


def _sheet_with(tmp_path, edit):
    data = tmp_path / "lab" / "strides"
    sheet = build_local_cohort(data)
    lines = sheet.read_text().splitlines()
    edit(lines)
    sheet.write_text("\n".join(lines) + "\n")
    return data, sheet


def _missing_file(lines):
    lines[3] = lines[3].replace("\tpatients/", "\tpatient/", 1)


def _duplicate_and_bad_type(lines):
    lines[5] = lines[1].split("\t")[0] + "\t" + lines[5].split("\t", 1)[1]
    lines[4] = lines[4].rsplit("\t", 2)[0] + "\tsixty\tF"


@pytest.mark.parametrize("edit, messages", [
    (_missing_file, ["line 4 (record 'p3-walk'): no file 'patient/"]),
    (_duplicate_and_bad_type, [
        "line 6 (record 'p1-walk'): duplicate record id 'p1-walk', first on line 2",
        "line 5 (record 'p4-walk'): column age_years: 'sixty' is not a number"]),
])
def test_a_bad_sheet_stops_before_any_job_naming_the_row(tmp_path, edit, messages):
    data, sheet = _sheet_with(tmp_path, edit)
    work = tmp_path / "work"
    proc = run_snakemake(work, *BASE, f"data_dir={data}", f"samples={sheet}", plain=True)
    out = proc.stdout + proc.stderr
    assert proc.returncode != 0
    for message in messages:
        assert message in out, out[-2000:]
    assert "Traceback" not in out and len(out.splitlines()) < 15
    assert not (work / "results").exists()


def test_every_bad_file_is_reported_in_one_run_before_any_job(tmp_path):
    data = tmp_path / "lab" / "strides"
    sheet = build_local_cohort(data)
    files = sorted(p for p in data.rglob("*") if p.is_file())[:4]
    for k, path in enumerate(files):
        lines = path.read_text().splitlines()
        lines[5] = ("abc", "-1", "1 2 3", "nan")[k] if k != 1 else lines[5].replace(
            lines[5].split(",")[-1].split("\t")[-1], "-1")
        path.write_text("\n".join(lines) + "\n")
    work = tmp_path / "work"
    proc = run_snakemake(work, *BASE, f"data_dir={data}", f"samples={sheet}", plain=True)
    out = proc.stdout + proc.stderr
    assert proc.returncode != 0
    assert "4 bad stride file(s)" in out, out[-3000:]
    for path in files:
        assert f"{path}, line 6" in out, (path, out[-3000:])
    assert "Traceback" not in out and not (work / "results").exists()


def test_local_needs_a_sheet_and_a_data_dir(tmp_path):
    proc = run_snakemake(tmp_path / "work", "database=local", extra=("-n",))
    assert proc.returncode != 0
    assert "database=local reads a hand-written sample sheet" in proc.stdout + proc.stderr
