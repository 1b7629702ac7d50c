# Stage 1: fetch the database, verified against its SHA256SUMS.txt.


rule download:
    input:
        get_download_input,
    output:
        manifest=report(
            "data/raw/{database}/{version}/MANIFEST.tsv",
            caption="../report/manifest.rst",
            category="Provenance",
            labels={"table": "MANIFEST (data provenance)"},
        ),
    log:
        "logs/download/{database}-{version}.log",
    conda:
        "../envs/download.yaml"
    params:
        base_url=config["physionet_base_url"],
        mirror=get_mirror,
        timeout=config["download_timeout"],
        retries=config["download_retries"],
        backoff=config["download_backoff"],
    script:
        "../scripts/download.py"


# `snakemake refresh`: re-read SHA256SUMS.txt and re-fetch only missing or changed files;
# unchanged files keep their modification time, so nothing downstream reruns.
rule refresh:
    input:
        expand(
            "data/raw/{database}/{version}/MANIFEST.tsv", database=DB, version=VERSION
        ),
    log:
        f"logs/download/{DB}-{VERSION}-refresh.log",
    conda:
        "../envs/download.yaml"
    params:
        database=DB,
        base_url=config["physionet_base_url"],
        mirror=mirror_for(DB),
        timeout=config["download_timeout"],
        retries=config["download_retries"],
        backoff=config["download_backoff"],
    script:
        "../scripts/download.py"


# database=synthetic: the offline stand-in for umwdb, simulated and laid out as a mirror.
rule synthetic_mirror:
    output:
        sums="data/mirror/synthetic/{version}/SHA256SUMS.txt",
    log:
        "logs/download/synthetic-{version}-mirror.log",
    conda:
        "../envs/scpg.yaml"
    params:
        seed=config["synthetic_seed"],
        subjects=config["synthetic_subjects"],
        jitter_A=config["synthetic_jitter_A"],
        jitter_f0=config["synthetic_jitter_f0"],
        pauses=config["synthetic_pauses"],
        overrides=get_scpg_overrides,
    script:
        "../scripts/synthetic_mirror.py"
