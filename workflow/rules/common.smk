# Configuration checks, database presets and the input functions of the other rules.
import pandas as pd
from snakemake.utils import validate

from gaitfractal.records import DATABASES

# `--config key=true` arrives as the string "true": read such strings as booleans first.
for _key, _value in list(config.items()):
    if isinstance(_value, str) and _value.lower() in ("true", "false"):
        config[_key] = _value.lower() == "true"

validate(config, "../schemas/config.schema.yaml")

if config["mapping_length_ratio_min"] >= config["mapping_length_ratio_max"]:
    raise ValueError(
        "config: mapping_length_ratio_min must be below mapping_length_ratio_max, got "
        f"{config['mapping_length_ratio_min']} and {config['mapping_length_ratio_max']}"
    )

DB = config["database"]
VERSION = config["database_version"]
PRESET = DATABASES[DB]
PAPER_DESIGN = PRESET["design"] == "pace"


wildcard_constraints:
    database="|".join(DATABASES),
    version=r"[0-9.]+",
    pace="slow|normal|fast",
    record=r"[^/]+",


def db_setting(key):
    """A config value, or the database preset when the config leaves it empty or 0."""
    return config[key] or PRESET[key]


def raw_dir(wildcards):
    return f"data/raw/{wildcards.database}/{VERSION}"


def mirror_for(database):
    """Synthetic data are always read from their locally generated mirror."""
    return "data/mirror" if database == "synthetic" else config["mirror"]


def get_mirror(wildcards):
    return mirror_for(wildcards.database)


def get_download_input(wildcards):
    if wildcards.database == "synthetic":
        return [f"data/mirror/synthetic/{VERSION}/SHA256SUMS.txt"]
    return []


def get_final_output(wildcards):
    tables = f"results/{DB}/tables"
    out = [
        f"{tables}/strides.tsv",
        f"{tables}/records.tsv",
        f"{tables}/qc.md",
        f"results/{DB}/config_used.yaml",
    ]
    out += expand(
        "results/{database}/figures/qc.{ext}", database=DB, ext=["png", "pdf"]
    )
    out += [
        f"{tables}/holder_summary.tsv",
        f"results/{DB}/figures/surrogates.png",
        f"results/{DB}/figures/dfa_vs_holder.png",
    ]
    if PAPER_DESIGN:
        figs = [f"{n:02d}" for n in range(1, 11)] + [
            "07_fitted",
            "08_fitted",
            "09_fitted",
            "10_fitted",
        ]
        out += expand("results/figures/fig{n}.{ext}", n=figs, ext=["png", "pdf"])
        out += [
            "results/tables/fit_parameters.tsv",
            "results/tables/paper_model_fit.tsv",
            "results/tables/reproduction.tsv",
            "results/tables/headline.md",
            f"results/{DB}/figures/fit_diagnostics.png",
        ]
    else:
        out += [
            f"results/{DB}/figures/age.png",
            f"results/{DB}/tables/age_trends.tsv",
            f"results/{DB}/tables/headline.md",
        ]
    return out


SCPG_FIELDS = (
    "gamma",
    "r0n",
    "B",
    "C",
    "mu",
    "p",
    "chain_length",
    "boundary",
    "standardize",
    "transient",
    "dt",
)
PACES = ("slow", "normal", "fast")
WALKS = ("free", "metronome")


def get_scpg_overrides(wildcards=None):
    """The shared SCPG parameters from the config (scpg_<field>)."""
    return {f: config[f"scpg_{f}"] for f in SCPG_FIELDS}


def analysis_config():
    """The holder_* and dfa_* keys, passed to AnalysisSettings.from_config."""
    return {k: v for k, v in config.items() if k.startswith(("holder_", "dfa_"))}


def get_records_table(wildcards):
    """records.tsv of the database, once the records checkpoint has run."""
    database = wildcards.get("database", DB)
    return pd.read_csv(
        checkpoints.records.get(database=database).output.records,
        sep="\t",
        dtype={"subject": str},
    )


def get_holder_summaries(wildcards):
    records = get_records_table(wildcards)
    return expand(
        "results/{database}/holder/summary/{record}.tsv",
        database=wildcards.get("database", DB),
        record=records.record,
    )


def get_holder_h(wildcards):
    records = get_records_table(wildcards)
    return expand(
        "results/{database}/holder/{record}.tsv",
        database=wildcards.get("database", DB),
        record=records.record,
    )


def model_dir(wildcards):
    return (
        "results/scpg/paper"
        if not wildcards.get("suffix")
        else f"results/{DB}/scpg/fitted"
    )


def get_model_series(wildcards):
    return expand("{d}/{pace}.tsv", d=model_dir(wildcards), pace=PACES)


def get_model_holder(wildcards):
    d = model_dir(wildcards)
    return {
        "h": expand("{d}/{pace}-h.tsv", d=d, pace=PACES),
        "summary": expand("{d}/{pace}-summary.tsv", d=d, pace=PACES),
    }


def fit_config(shared=False):
    """The fit_* keys, parsed: comma lists become lists; fit_shared* only when asked."""
    out = {
        k.removeprefix("fit_"): v
        for k, v in config.items()
        if k.startswith("fit_") and (shared or not k.startswith("fit_shared"))
    }
    out["stats"] = out["stats"].split(",")
    out["paper_gammas"] = [float(g) for g in out["paper_gammas"].split(",")]
    return out
