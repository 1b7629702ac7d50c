# Stage 1: fetch the database, verified against its SHA256SUMS.txt.


rule download:
    input:
        get_download_input,
    output:
        manifest="data/raw/{database}/{version}/MANIFEST.tsv",
    log:
        "logs/download/{database}-{version}.log",
    params:
        base_url=config["physionet_base_url"],
        mirror=get_mirror,
        timeout=config["download_timeout"],
        retries=config["download_retries"],
        backoff=config["download_backoff"],
    conda:
        "../envs/download.yaml"
    script:
        "../scripts/download.py"


# `snakemake refresh`: re-read SHA256SUMS.txt and re-fetch only missing or changed files;
# unchanged files keep their modification time, so nothing downstream reruns.
rule refresh:
    input:
        expand("data/raw/{database}/{version}/MANIFEST.tsv", database=DB, version=VERSION),
    log:
        f"logs/download/{DB}-{VERSION}-refresh.log",
    params:
        database=DB,
        base_url=config["physionet_base_url"],
        mirror=mirror_for(DB),
        timeout=config["download_timeout"],
        retries=config["download_retries"],
        backoff=config["download_backoff"],
    conda:
        "../envs/download.yaml"
    script:
        "../scripts/download.py"
