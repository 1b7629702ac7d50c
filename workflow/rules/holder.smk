# Stage 3: local Hölder exponents of every cleaned record, the DFA cross-check and the
# monofractal surrogate comparison.
# Resources (threads; mem_mb; runtime in minutes) are sized from two runs of the demo,
# `snakemake -j2 --config database=synthetic` on this project's 2-core machine under
# load from other work: before this change from the job times of the Snakemake log and
# the RSS sampled every second, after it from the rules' benchmark files
# (logs/benchmarks/, summarised by tests/slurm/resources_table.py). mem_mb = the larger
# max RSS x 2, rounded up to 100 MB (at least 500); runtime = the longer wall time x 3,
# rounded up to whole minutes (at least 5). holder_record scales with surrogates_n
# (holder_runtime in inputs.smk). Its jobs are in no group: on SLURM each record is its
# own job, so the stage spreads over nodes (a group of them was merged back into one SLURM
# job by Snakemake after the records checkpoint; docs/cluster.md).


# Each record is read from its own raw files, verified against MANIFEST.tsv, and cleaned
# as the records table is: a refresh of one file reruns that record's job alone.
rule holder_record:
    input:
        files=get_record_files,
    output:
        h="results/{database}/holder/{record}.tsv",
        summary="results/{database}/holder/summary/{record}.tsv",
    log:
        "logs/holder/{database}-{record}.log",
    benchmark:
        "logs/benchmarks/holder/{database}-{record}.tsv"
    priority: 10
    threads: 1
    resources:
        mem_mb=500,
        runtime=holder_runtime,
    params:
        meta=get_record_meta,
        root=lambda wildcards: data_root(wildcards.database),
        fmt=get_record_format,
        records=RecordSettings.subset(config),
        cleaning=CleaningSettings.subset(config),
        analysis=analysis_keys(),
        surrogates=SurrogateSettings.subset(config),
    script:
        "../scripts/holder_record.py"


rule holder_summary:
    input:
        records="results/{database}/tables/records.tsv",
        summaries=get_holder_summaries,
    output:
        report(
            "results/{database}/tables/holder_summary.tsv",
            caption="../report/holder_summary.rst",
            category="5. Data",
            labels={"table": "Hölder summary per record"},
        ),
    log:
        "logs/holder/{database}-summary.log",
    benchmark:
        "logs/benchmarks/holder/{database}-summary.tsv"
    priority: 20
    localrule: True
    threads: 1
    resources:
        mem_mb=500,
        runtime=5,
    script:
        "../scripts/holder_summary.py"


# The estimators on exact fGn of known H (data-independent: results/model/): how far h0
# and alpha fall from their true values, and how wide a monofractal series already is.
rule estimator_check:
    output:
        table=report(
            "results/model/estimator_fgn.tsv",
            caption="../report/estimator_fgn.rst",
            category="4. Checks",
            labels={"table": "the estimators on exact fGn"},
        ),
        figure=report(
            "results/model/figures/estimator_fgn.png",
            caption="../report/estimator_fgn.rst",
            category="4. Checks",
            labels={"figure": "the estimators on exact fGn"},
        ),
        markdown="results/model/estimator_fgn.md",
    log:
        "logs/holder/estimator_check.log",
    benchmark:
        "logs/benchmarks/holder/estimator_check.tsv"
    priority: 30
    threads: 1
    resources:
        mem_mb=500,
        runtime=8,
    params:
        check=EstimatorCheckSettings.subset(config),
        analysis=analysis_keys(),
    script:
        "../scripts/estimator_check.py"
