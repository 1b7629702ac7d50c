# Configuration checks, database presets, the final targets and the input functions of
# the other rules. Every data-dependent output is keyed by its database: the configured
# `database` appears only in get_final_output, where the targets are chosen.
import math
from pathlib import Path

import pandas as pd
import yaml
from snakemake.exceptions import WorkflowError
from snakemake.utils import validate

from gaitfractal.conditions import PACES
from gaitfractal.data import DATABASES, databases_with_design, preset, record_files
from gaitfractal.paper import FIGURES, figures_of
from gaitfractal.settings import (
    AnalysisSettings,
    CleaningSettings,
    DownloadSettings,
    EnsembleSettings,
    EstimatorCheckSettings,
    FitSettings,
    LyapunovSettings,
    ModelSettings,
    MultifractalSettings,
    RecordSettings,
    SurrogateSettings,
    SyntheticSettings,
    check_config,
)

CONFIG_SCHEMA = "workflow/schemas/config.schema.yaml"


class ConfigError(WorkflowError):
    """A configuration problem, shown as its message alone."""


# `--config key=true` arrives as the string "true": read such strings as booleans first.
for _key, _value in list(config.items()):
    if isinstance(_value, str) and _value.lower() in ("true", "false"):
        config[_key] = _value.lower() == "true"

# One line per problem (unknown keys with a "did you mean", bad values with what is
# allowed), before any job runs; then the schema fills in defaults.
_problems = check_config(
    config, yaml.safe_load(Path(workflow.basedir, CONFIG_SCHEMA).read_text())
)
if config.get("mapping_length_ratio_min", 0) >= config.get(
    "mapping_length_ratio_max", 1
):
    _problems.append(
        "config: mapping_length_ratio_min must be below mapping_length_ratio_max, got "
        f"{config['mapping_length_ratio_min']} and {config['mapping_length_ratio_max']}"
    )
if _problems:
    raise ConfigError("\n".join(_problems))
validate(config, "../schemas/config.schema.yaml")

VERSION = config["database_version"]
PACE_DATABASES = "|".join(databases_with_design("pace"))
SINGLE_DATABASES = "|".join(databases_with_design("single"))


def figure_numbers(kind, source):
    """Wildcard pattern of the figures of one kind and source, e.g. "03|04|05|06"."""
    return "|".join(f"{f.number:02d}" for f in figures_of(kind, source))


wildcard_constraints:
    database="|".join(DATABASES),
    version=r"[0-9.]+",
    pace="|".join(PACES),
    setting="paper|fitted",
    record=r"[^/]+",


# --- config groups, as rule params (a rule reruns only when its own group changes) -----
def analysis_keys():
    return AnalysisSettings.subset(config)


def model_keys():
    return ModelSettings.subset(config)


def run_config_keys():
    """The configuration recorded with the results: all but the transport settings
    (where the files came from is in MANIFEST.tsv; how they were fetched changes no
    result, so changing it must rerun nothing)."""
    transport = set(DownloadSettings.subset(config)) - {"database_version"}
    return {k: v for k, v in config.items() if k not in transport}


# --- per-database presets -------------------------------------------------------------
def is_synthetic(wildcards):
    return bool(preset(wildcards.database)["synthetic"])


def get_download_input(wildcards):
    if preset(wildcards.database)["synthetic"]:
        return [f"data/mirror/{wildcards.database}/{VERSION}/SHA256SUMS.txt"]
    return []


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


# --- final targets --------------------------------------------------------------------
def final_output(database):
    """Every target of one database's run."""
    res = f"results/{database}"
    out = [
        f"{res}/tables/strides.tsv",
        f"{res}/tables/records.tsv",
        f"{res}/tables/qc.md",
        f"{res}/config_used.yaml",
        f"{res}/figures/qc.png",
        f"{res}/figures/qc.pdf",
        f"{res}/tables/holder_summary.tsv",
        f"{res}/figures/surrogates.png",
        f"{res}/figures/dfa_vs_holder.png",
        f"{res}/tables/headline.md",
        "results/model/estimator_fgn.tsv",
        "results/model/figures/estimator_fgn.png",
        "results/model/estimator_fgn.md",
    ]
    if preset(database)["design"] == "pace":
        names = [f.name for f in FIGURES.values()]
        names += [f"{f.name}_fitted" for f in FIGURES.values() if f.source == "model"]
        out += expand(
            "{res}/figures/{name}.{ext}", res=res, name=names, ext=["png", "pdf"]
        )
        out += [
            f"{res}/tables/fit_parameters.tsv",
            f"{res}/tables/reproduction.tsv",
            f"{res}/figures/fit_diagnostics.png",
            "results/model/paper_model_fit.tsv",
            "results/model/paper_model.md",
            "results/model/lyapunov.tsv",
            "results/model/figures/lyapunov.png",
            "results/model/lyapunov.md",
        ]
        if config["fit_shared"]:
            out += [
                f"{res}/tables/fit_shared.tsv",
                f"{res}/tables/fit_shared.md",
                f"{res}/figures/fit_shared_profile.png",
            ]
    else:
        out += [f"{res}/figures/age.png", f"{res}/tables/age_trends.tsv"]
    return out


def get_final_output(wildcards):
    return final_output(config["database"])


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
    return [f"data/raw/{wildcards.database}/{VERSION}/{f}" for f in files]


def get_record_meta(wildcards):
    row = record_row(wildcards)
    return {k: row[k] for k in ("database", "record", "subject", "pace", "metronome")}


def get_holder_summaries(wildcards):
    return expand(
        "results/{database}/holder/summary/{record}.tsv",
        database=wildcards.database,
        record=get_records_table(wildcards).record,
    )


def get_holder_h(wildcards):
    return expand(
        "results/{database}/holder/{record}.tsv",
        database=wildcards.database,
        record=get_records_table(wildcards).record,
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
def multifractal_output(database):
    """The outputs of the multifractality check of one database (target multifractality)."""
    res = f"results/{database}"
    return [
        f"{res}/tables/multifractality.tsv",
        f"{res}/tables/multifractality.md",
        f"{res}/figures/multifractality.png",
    ]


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
    if preset(wildcards.database)["design"] == "pace":
        out["model"] = f"results/{wildcards.database}/tables/multifractality_model.tsv"
    return out


# --- cluster resources ------------------------------------------------------------------
# holder_record's longest job in the demo (default surrogates_n = 100), in seconds; a
# record's job time grows linearly with surrogates_n (workflow/rules/holder.smk).
HOLDER_RECORD_MAX_SECONDS = 43


def holder_runtime(wildcards):
    """Runtime in minutes of one holder_record job at the configured surrogates_n: the
    demo's longest x 3, scaled by surrogates_n / 100, at least 5."""
    scale = max(1.0, config["surrogates_n"] / 100)
    return max(5, math.ceil(3 * HOLDER_RECORD_MAX_SECONDS * scale / 60))
