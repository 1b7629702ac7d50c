# Stage 6b: the paper-vs-reproduction table, the fit diagnostics, the headline summary
# and the configuration of the run; then `snakemake --report results/{database}/report.html`.
# Resources (threads; mem_mb; runtime in minutes) are sized from two runs of the demo,
# `snakemake -j2 --config database=synthetic` on this project's 2-core machine under
# load from other work: before this change from the job times of the Snakemake log and
# the RSS sampled every second, after it from the rules' benchmark files
# (logs/benchmarks/, summarised by tests/slurm/resources_table.py). mem_mb = the larger
# max RSS x 2, rounded up to 100 MB (at least 500); runtime = the longer wall time x 3,
# rounded up to whole minutes (at least 5). Table and Markdown assembly stays on the
# submitting host; fit_diagnostics draws figures and joins group `figures`.


rule fit_diagnostics:
    input:
        summary="results/{database}/tables/holder_summary.tsv",
        paper=get_ensemble_summaries("paper"),
        fitted=get_ensemble_summaries("fitted"),
        subjects="results/{database}/tables/fit_subjects.tsv",
    output:
        table="results/{database}/tables/fit_diagnostics.tsv",
        subjects=report(
            "results/{database}/figures/fit_subjects.png",
            caption="../report/fit_subjects.rst",
            category="3. Fit",
            labels={"figure": "per-subject A: free vs metronome"},
        ),
        figure=report(
            "results/{database}/figures/fit_diagnostics.png",
            caption="../report/fit_diagnostics.rst",
            category="3. Fit",
            labels={"figure": "observed vs simulated statistics"},
        ),
    log:
        "logs/report/{database}-fit_diagnostics.log",
    benchmark:
        "logs/benchmarks/report/{database}-fit_diagnostics.tsv"
    wildcard_constraints:
        database=PACE_DATABASES,
    group:
        "figures"
    threads: 1
    resources:
        mem_mb=500,
        runtime=5,
    params:
        synthetic=is_synthetic,
    script:
        "../scripts/fit_diagnostics.py"


rule reproduction:
    input:
        records="results/{database}/tables/records.tsv",
        summary="results/{database}/tables/holder_summary.tsv",
        subject="results/{database}/tables/figure_subject.tsv",
        h=get_holder_h,
        model_paper=get_ensemble_summaries("paper"),
        model_fitted=get_ensemble_summaries("fitted"),
    output:
        table=report(
            "results/{database}/tables/reproduction.tsv",
            caption="../report/reproduction.rst",
            category="1. Results",
            labels={"table": "paper vs reproduction"},
        ),
    log:
        "logs/report/{database}-reproduction.log",
    benchmark:
        "logs/benchmarks/report/{database}-reproduction.tsv"
    wildcard_constraints:
        database=PACE_DATABASES,
    localrule: True
    threads: 1
    resources:
        mem_mb=500,
        runtime=5,
    params:
        bin_width=config["holder_bin_width"],
        fit=FitSettings.subset(config),
    script:
        "../scripts/reproduction.py"


rule headline:
    input:
        unpack(get_headline_input),
    output:
        report(
            "results/{database}/tables/headline.md",
            caption="../report/headline.rst",
            category="1. Results",
            labels={"table": "headline summary"},
        ),
    log:
        "logs/report/{database}-headline.log",
    benchmark:
        "logs/benchmarks/report/{database}-headline.tsv"
    wildcard_constraints:
        database=PACE_DATABASES,
    localrule: True
    threads: 1
    resources:
        mem_mb=500,
        runtime=5,
    script:
        "../scripts/headline.py"


rule run_config:
    input:
        stamp="results/{database}/data_stamp.yaml",
    output:
        report(
            "results/{database}/config_used.yaml",
            caption="../report/config.rst",
            category="6. Provenance",
            labels={"table": "configuration"},
        ),
    log:
        "logs/report/{database}-config.log",
    benchmark:
        "logs/benchmarks/report/{database}-config.tsv"
    localrule: True
    threads: 1
    resources:
        mem_mb=500,
        runtime=5,
    params:
        config=run_config_keys(),
    script:
        "../scripts/run_config.py"
