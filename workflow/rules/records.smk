# Stage 2: parse, map, validate and clean every record into tidy tables.
# Resources (threads; mem_mb; runtime in minutes) are sized from two runs of the demo,
# `snakemake -j2 --config database=synthetic` on this project's 2-core machine under
# load from other work: before this change from the job times of the Snakemake log and
# the RSS sampled every second, after it from the rules' benchmark files
# (logs/benchmarks/, summarised by tests/slurm/resources_table.py). mem_mb = the larger
# max RSS x 2, rounded up to 100 MB (at least 500); runtime = the longer wall time x 3,
# rounded up to whole minutes (at least 5).


# The run's sample sheet: a preset guesses it from the downloaded file names (copy it,
# edit it and pass it back with --config samples=... when the guess is wrong); a
# configured sheet (samples=..., always for database=local) is checked and copied.
rule samples:
    input:
        unpack(get_samples_input),
    output:
        sheet=report(
            "results/{database}/samples.tsv",
            caption="../report/samples.rst",
            category="5. Data",
            labels={"table": "sample sheet"},
        ),
    log:
        "logs/records/{database}-samples.log",
    benchmark:
        "logs/benchmarks/records/{database}-samples.tsv"
    priority: 30
    localrule: True
    threads: 1
    resources:
        mem_mb=500,
        runtime=5,
    params:
        samples=configured_samples,
        data_dir=lambda wildcards: data_root(wildcards.database),
        schema=SAMPLES_SCHEMA,
        records=RecordSettings.subset(config),
    script:
        "../scripts/samples.py"


checkpoint records:
    input:
        unpack(get_records_input),
    output:
        strides="results/{database}/tables/strides.tsv",
        records=report(
            "results/{database}/tables/records.tsv",
            caption="../report/records.rst",
            category="5. Data",
            labels={"table": "records"},
        ),
        qc="results/{database}/tables/qc.md",
        stamp="results/{database}/data_stamp.yaml",
    log:
        "logs/records/{database}.log",
    benchmark:
        "logs/benchmarks/records/{database}.tsv"
    priority: 30
    threads: 1
    resources:
        mem_mb=500,
        runtime=5,
    params:
        data_dir=lambda wildcards: data_root(wildcards.database),
        records=RecordSettings.subset(config),
        cleaning=CleaningSettings.subset(config),
        bands=SampleSettings.subset(config),
        samples=configured_samples,
    script:
        "../scripts/records.py"


rule figure_subject:
    input:
        records="results/{database}/tables/records.tsv",
        summary="results/{database}/tables/holder_summary.tsv",
    output:
        "results/{database}/tables/figure_subject.tsv",
    log:
        "logs/records/{database}-figure_subject.log",
    benchmark:
        "logs/benchmarks/records/{database}-figure_subject.tsv"
    wildcard_constraints:
        database=PACE_DATABASES,
    localrule: True
    threads: 1
    resources:
        mem_mb=500,
        runtime=5,
    params:
        requested=config["figure_subject"],
    script:
        "../scripts/figure_subject.py"
