# Stage 1: fetch the database, verified against its SHA256SUMS.txt.


rule download:
    input:
        get_download_input,
    output:
        manifest=report(
            "data/raw/{database}/{version}/MANIFEST.tsv",
            caption="../report/manifest.rst",
            category="6. Provenance",
            labels={"table": "MANIFEST (data provenance)"},
        ),
    log:
        "logs/download/{database}-{version}.log",
    # The transport settings (URL or mirror, timeouts, retries) are read by the script
    # from the config, not passed as params: changing them must not rerun the analysis.
    script:
        "../scripts/download.py"


# `snakemake refresh`: re-read SHA256SUMS.txt and re-fetch only missing or changed files;
# unchanged files keep their modification time, so nothing downstream reruns.
rule refresh:
    input:
        expand(
            "data/raw/{database}/{version}/MANIFEST.tsv",
            database=config["database"],
            version=VERSION,
        ),
    log:
        f"logs/download/{config['database']}-{VERSION}-refresh.log",
    params:
        database=config["database"],
    script:
        "../scripts/download.py"


# database=synthetic: the offline stand-in for umwdb, simulated and laid out as a mirror.
rule synthetic_mirror:
    output:
        sums="data/mirror/{database}/{version}/SHA256SUMS.txt",
    log:
        "logs/download/{database}-{version}-mirror.log",
    wildcard_constraints:
        database="synthetic",
    params:
        synthetic=SyntheticSettings.subset(config),
        model=model_keys(),
        recorder_hz=config["recorder_hz"],
    script:
        "../scripts/synthetic_mirror.py"
