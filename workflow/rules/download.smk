# Stage 1: fetch the database, verified against its SHA256SUMS.txt.
# Resources (threads; mem_mb; runtime in minutes) are sized from two runs of the demo,
# `snakemake -j2 --config database=synthetic` on this project's 2-core machine under
# load from other work: before this change from the job times of the Snakemake log and
# the RSS sampled every second, after it from the rules' benchmark files
# (logs/benchmarks/, summarised by tests/slurm/resources_table.py). mem_mb = the larger
# max RSS x 2, rounded up to 100 MB (at least 500); runtime = the longer wall time x 3,
# rounded up to whole minutes (at least 5). All three rules stay on the submitting host
# (localrule): compute nodes often have no network, and the synthetic mirror is small.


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
    benchmark:
        "logs/benchmarks/download/{database}-{version}.tsv"
    priority: 30
    localrule: True
    threads: 1
    resources:
        mem_mb=500,
        runtime=30,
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
    # no benchmark file: it would count as this rule's output, and refresh must run
    # every time it is asked for
    localrule: True
    threads: 1
    resources:
        mem_mb=500,
        runtime=30,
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
    benchmark:
        "logs/benchmarks/download/{database}-{version}-mirror.tsv"
    wildcard_constraints:
        database="synthetic",
    priority: 30
    localrule: True
    threads: 1
    resources:
        mem_mb=500,
        runtime=5,
    params:
        synthetic=SyntheticSettings.subset(config),
        model=model_keys(),
        recorder_hz=config["recorder_hz"],
    script:
        "../scripts/synthetic_mirror.py"
