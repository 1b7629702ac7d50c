# Configuration checks, database presets and the input functions of the other rules.
import pandas as pd
from snakemake.utils import validate

from gaitfractal.records import DATABASES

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
    out = [f"{tables}/strides.tsv", f"{tables}/records.tsv", f"{tables}/qc.md"]
    out += expand("results/{database}/figures/qc.{ext}", database=DB, ext=["png", "pdf"])
    if PAPER_DESIGN:
        out += expand("results/figures/fig{n}.{ext}", n=["01", "02"], ext=["png", "pdf"])
    return out
