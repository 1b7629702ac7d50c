# The input functions of the rules (and the params and resources that depend on the
# records found): where each job's files are, per database and per record.
import math
import re

import pandas as pd

from gaitfractal.data import FORMATS, record_files, record_meta
from gaitfractal.paper import FIGURES


# --- the sample sheet (docs/method.md §1) ---------------------------------------------
def data_root(database):
    """The folder a database's sheet paths are relative to: a local sheet's data_dir, or
    the download folder of a preset."""
    if database == LOCAL:
        return config["data_dir"]
    return f"data/raw/{database}/{VERSION}"


# --- per-database presets -------------------------------------------------------------
def is_synthetic(wildcards):
    return bool(preset(wildcards.database)["synthetic"])


def get_download_input(wildcards):
    if preset(wildcards.database)["synthetic"]:
        return [f"data/mirror/{wildcards.database}/{VERSION}/SHA256SUMS.txt"]
    return []


def get_fit_input(wildcards):
    """The Hölder summary, and a synthetic cohort's MANIFEST (its truth file is beside it)."""
    out = {"summary": f"results/{wildcards.database}/tables/holder_summary.tsv"}
    if preset(wildcards.database)["synthetic"]:
        out["manifest"] = f"data/raw/{wildcards.database}/{VERSION}/MANIFEST.tsv"
    return out


def truth_file(wildcards):
    """The file of a synthetic cohort's true parameters, beside its MANIFEST ("" if none)."""
    return preset(wildcards.database).get("truth", "")


def figure_labels(wildcards):
    """Report labels of a paper figure: which figure, and at which setting (data, the
    paper's model settings or the fitted ones), so the report can toggle between them.
    """
    figure = FIGURES[int(wildcards.n)]
    if figure.source == "data":
        setting = "data"
    else:
        setting = "fitted" if wildcards.get("suffix") else "paper"
    return {"figure": f"Figure {figure.number}", "setting": setting}


def band_covariate(wildcards):
    """The covariate whose bands are conditions ("" for none): band_covariate, or the
    preset's (the children's age)."""
    if config["band_covariate"] == "none":
        return ""
    return config["band_covariate"] or str(preset(wildcards.database).get("bands", ""))


def get_headline_input(wildcards):
    """The headline's tables; the shared fit's when it is on (fit_shared=true)."""
    res = f"results/{wildcards.database}"
    out = {
        "reproduction": f"{res}/tables/reproduction.tsv",
        "fit": f"{res}/tables/fit_parameters.tsv",
        "effect": f"{res}/tables/metronome_effect.tsv",
        "paper_model": "results/model/paper_model_fit.tsv",
        "summary": f"{res}/tables/holder_summary.tsv",
        "records": f"{res}/tables/records.tsv",
        "stamp": f"{res}/data_stamp.yaml",
    }
    if config["fit_shared"]:
        out["shared"] = f"{res}/tables/fit_shared.tsv"
    return out


def get_headline_groups_input(wildcards):
    res = f"results/{wildcards.database}"
    out = {
        "conditions": f"{res}/tables/conditions.tsv",
        "comparison": f"{res}/tables/group_comparison.tsv",
        "fit": f"{res}/tables/fit_parameters.tsv",
        "records": f"{res}/tables/records.tsv",
        "summary": f"{res}/tables/holder_summary.tsv",
        "stamp": f"{res}/data_stamp.yaml",
    }
    if wildcards.database in COVARIATE_DATABASES.split("|"):
        out["trends"] = f"{res}/tables/age_trends.tsv"
    return out


# --- inputs that depend on the records found ----------------------------------------
def get_records_table(wildcards):
    """records.tsv of the database, once the records checkpoint has run."""
    return pd.read_csv(
        checkpoints.records.get(database=wildcards.database).output.records,
        sep="\t",
        dtype={"subject": str},
    )


def record_row(wildcards):
    """The records-table row of one record; a record that is not in it is an error that
    lists the records there are."""
    records = get_records_table(wildcards).set_index("record", drop=False)
    if wildcards.record not in records.index:
        shown = ", ".join(records.record[:12]) + (", ..." if len(records) > 12 else "")
        raise ValueError(
            f"no record {wildcards.record!r} in results/{wildcards.database}/tables/"
            f"records.tsv; the records are: {shown}"
        )
    return records.loc[wildcards.record]


def get_record_files(wildcards):
    """The raw files one record is read from (so a refresh of one file reruns its record's
    jobs alone)."""
    row = record_row(wildcards)
    files = record_files(row.file, row.format, config["wfdb_annotation"])
    return [f"{data_root(wildcards.database)}/{f}" for f in files]


def get_record_meta(wildcards):
    """The columns of the record that travel with its per-record results."""
    return record_meta(record_row(wildcards))


def sheet_format(fmt):
    """A record's format as the sheet can name it ("" for text: detected again)."""
    return fmt if fmt in FORMATS and fmt != "text" else ""


def get_record_format(wildcards):
    """The record's format as the sheet can name it ("" for text: detected again)."""
    return sheet_format(record_row(wildcards).format)


def subject_ids(wildcards):
    """The database's subjects, in the records table's order."""
    return list(dict.fromkeys(get_records_table(wildcards).subject))


def subject_rows(wildcards):
    """The records-table rows of one subject; a subject that is not in it is an error that
    lists the subjects there are."""
    records = get_records_table(wildcards)
    rows = records[records.subject == wildcards.subject]
    if rows.empty:
        subjects = subject_ids(wildcards)
        shown = ", ".join(subjects[:12]) + (", ..." if len(subjects) > 12 else "")
        raise ValueError(
            f"no subject {wildcards.subject!r} in results/{wildcards.database}/tables/"
            f"records.tsv; the subjects are: {shown}"
        )
    return rows


def get_subject_files(wildcards):
    """The raw files of one subject's records (a refresh of one file reruns that
    subject's Hölder job alone)."""
    root = data_root(wildcards.database)
    return [
        f"{root}/{f}" for rec in get_subject_records(wildcards) for f in rec["files"]
    ]


def get_subject_records(wildcards):
    """Per record of the subject: its id, the files it is read from (relative to the data
    directory), its sheet format and the columns that travel with its results."""
    out = []
    for _, row in subject_rows(wildcards).iterrows():
        files = record_files(row.file, row.format, config["wfdb_annotation"])
        out.append(
            {
                "record": row.record,
                "files": list(files),
                "fmt": sheet_format(row.format),
                "meta": record_meta(row),
            }
        )
    return out


def get_samples_input(wildcards):
    """A preset's sheet is made from its download; a configured sheet is copied."""
    out = {}
    if wildcards.database != LOCAL:
        out["manifest"] = f"data/raw/{wildcards.database}/{VERSION}/MANIFEST.tsv"
    if config["samples"] and wildcards.database == config["database"]:
        out["samples"] = config["samples"]
    return out


def get_records_input(wildcards):
    """The sheet, and the download's MANIFEST (or a local sheet's files themselves)."""
    out = {"sheet": f"results/{wildcards.database}/samples.tsv"}
    if wildcards.database == LOCAL:
        out["files"] = [
            f"{config['data_dir']}/{f}"
            for r in SHEET.itertuples()
            for f in record_files(r.path, r.format or "text", config["wfdb_annotation"])
        ]
    else:
        out["manifest"] = f"data/raw/{wildcards.database}/{VERSION}/MANIFEST.tsv"
    return out


def configured_samples(wildcards):
    """The configured sheet of this run's database ("" for a preset's own)."""
    return config["samples"] if wildcards.database == config["database"] else ""


def get_holder_summaries(wildcards):
    return expand(
        "results/{database}/holder/summary/{subject}.tsv",
        database=wildcards.database,
        subject=subject_ids(wildcards),
    )


def get_holder_h(wildcards):
    return expand(
        "results/{database}/holder/{subject}.tsv",
        database=wildcards.database,
        subject=subject_ids(wildcards),
    )


# --- model ensembles --------------------------------------------------------------------
def get_ensemble_fit(wildcards):
    """Fitted ensembles take their A and f0 from the fit; the paper's from the paper."""
    if wildcards.setting == "fitted":
        return [f"results/{wildcards.database}/tables/fit_parameters.tsv"]
    return []


def ensemble_dir(wildcards):
    setting = "fitted" if wildcards.get("suffix") else "paper"
    return f"results/{wildcards.database}/scpg/{setting}"


def get_model_series(wildcards):
    return expand("{d}/{pace}.tsv", d=ensemble_dir(wildcards), pace=PACES)


def get_model_holder(wildcards):
    d = ensemble_dir(wildcards)
    return {
        "h": expand("{d}/{pace}-h.tsv", d=d, pace=PACES),
        "summary": expand("{d}/{pace}-summary.tsv", d=d, pace=PACES),
    }


def get_ensemble_summaries(setting):
    def inner(wildcards):
        return expand(
            "results/{database}/scpg/{setting}/{pace}-summary.tsv",
            database=wildcards.database,
            setting=setting,
            pace=PACES,
        )

    return inner


# --- the multifractality check (workflow/rules/multifractal.smk) ---------------------------
def get_multifractal_inputs(wildcards):
    """Per-record checks, the records table and, for a pace database, the model's check."""
    out = {
        "records": checkpoints.records.get(database=wildcards.database).output.records,
        "rows": expand(
            "results/{database}/multifractal/{record}.tsv",
            database=wildcards.database,
            record=get_records_table(wildcards).record,
        ),
    }
    if design_of(wildcards.database) == "pace":
        out["model"] = f"results/{wildcards.database}/tables/multifractality_model.tsv"
    return out


# --- cluster resources ------------------------------------------------------------------
# A record's share of the longest holder_subject job in four demos at a8a142a (default
# surrogates_n = 100; 10.9 s for a subject's 6 records, the others 7.6-9.8 s), in seconds;
# a record's time grows linearly with surrogates_n (make test-slurm's sweep: 62-69 s for a
# subject's 6 records at surrogates_n = 1000; workflow/rules/holder.smk). Was 43 s, from
# the per-record jobs of before, which requested 13 min a subject (129 at 1000).
HOLDER_RECORD_MAX_SECONDS = 1.8


def holder_runtime(wildcards):
    """Runtime in minutes of one holder_subject job at the configured surrogates_n: the
    demo's longest record x 3 per record of the subject, scaled by surrogates_n / 100,
    at least 5."""
    scale = max(1.0, config["surrogates_n"] / 100)
    n = len(subject_rows(wildcards))
    return max(5, math.ceil(3 * HOLDER_RECORD_MAX_SECONDS * n * scale / 60))


def engine_by(wildcards):
    """The grouping of a database's conditions: the paper's pace design, else the sheet's
    conditions (groups, covariate bands)."""
    return (
        "pace,metronome"
        if re.fullmatch(PACE_DATABASES, wildcards.database)
        else "condition"
    )
