# Configuration and input functions of the sensitivity stage (workflow/rules/
# sensitivity.smk): the variants, parsed and checked when the workflow is read.
import re

from gaitfractal.report import parse_variants

try:
    SENSITIVITY_VARIANTS = parse_variants(config["sensitivity_variants"], base=config)
except ValueError as err:
    raise ConfigError(f"config key sensitivity_variants: {err}")
# every variant's configuration must also pass the schema (e.g. holder_s_lo >= 1)
for _v in SENSITIVITY_VARIANTS[1:]:
    _problems = check_config(_v.config(config), CONFIG_SCHEMA)
    if _problems:
        raise ConfigError(
            f"config key sensitivity_variants: variant {_v.name!r}: "
            + "; ".join(_problems)
        )
VARIANT_BY_NAME = {v.name: v for v in SENSITIVITY_VARIANTS}


wildcard_constraints:
    variant="|".join(re.escape(v.name) for v in SENSITIVITY_VARIANTS),


def is_paced(wildcards):
    return design_of(wildcards.database) == "pace"


def get_all_record_files(wildcards):
    """The raw files of every record (a variant re-reads and re-cleans them all)."""
    files = []
    for row in get_records_table(wildcards).itertuples():
        files += record_files(row.file, row.format, config["wfdb_annotation"])
    return [f"{data_root(wildcards.database)}/{f}" for f in files]


def get_sensitivity_paced_input(wildcards):
    """Paced databases: the saved paper-setting model series and the default run's
    figure subject; the others have no model ensembles and no paper verdicts."""
    if not is_paced(wildcards):
        return {}
    return {
        "model": expand(
            "results/{database}/scpg/paper/{pace}.tsv",
            database=wildcards.database,
            pace=PACES,
        ),
        "subject": f"results/{wildcards.database}/tables/figure_subject.tsv",
    }


def variant_params(wildcards):
    v = VARIANT_BY_NAME[wildcards.variant]
    return {"name": v.name, "key": v.key, "value": v.value}


def variant_base(wildcards):
    """The run's keys the variants build on (so that changing others reruns nothing)."""
    return {**CleaningSettings.subset(config), **analysis_keys()}


def sensitivity_output(database):
    res = f"results/{database}/sensitivity"
    return [f"{res}/sensitivity.tsv", f"{res}/sensitivity.md", f"{res}/sensitivity.png"]
