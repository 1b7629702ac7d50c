# Stage 3: local Hölder exponents of every cleaned record, the DFA cross-check and the
# monofractal surrogate comparison.
# Resources (threads; mem_mb; runtime in minutes) are sized from two runs of the demo,
# `snakemake -j2 --config database=synthetic` on this project's 2-core machine under
# load from other work: before this change from the job times of the Snakemake log and
# the RSS sampled every second, after it from the rules' benchmark files
# (logs/benchmarks/, summarised by tests/slurm/resources_table.py). mem_mb = the larger
# max RSS x 2, rounded up to 100 MB (at least 500); runtime = the longer wall time x 3,
# rounded up to whole minutes (at least 5). holder_subject scales with surrogates_n and
# the subject's records (holder_runtime in inputs.smk). Its jobs are in no group: on SLURM
# each subject is its own job, so the stage spreads over nodes (a group of them was merged
# back into one SLURM job by Snakemake after the records checkpoint; docs/cluster.md).


# One job per subject: each of its records is read from its own raw files, verified
# against MANIFEST.tsv, cleaned as the records table is, and analysed on its own (its
# surrogates drawn from its own stream), so the tables do not depend on how records are
# grouped into jobs; a refresh of one file reruns that subject's job alone. Per subject,
# not per record: a record's analysis takes about a second, and a job's start (Python and
# the imports) another; umwdb's 60 records are 10 jobs.
rule holder_subject:
    input:
        files=get_subject_files,
    output:
        h="results/{database}/holder/{subject}.tsv",
        summary="results/{database}/holder/summary/{subject}.tsv",
    log:
        "logs/holder/{database}-{subject}.log",
    benchmark:
        "logs/benchmarks/holder/{database}-{subject}.tsv"
    priority: 10
    threads: 1
    resources:
        mem_mb=500,
        runtime=holder_runtime,
    params:
        records=get_subject_records,
        root=lambda wildcards: data_root(wildcards.database),
        record_settings=RecordSettings.subset(config),
        cleaning=CleaningSettings.subset(config),
        analysis=analysis_keys(),
        surrogates=SurrogateSettings.subset(config),
    script:
        "../scripts/holder_subject.py"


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
