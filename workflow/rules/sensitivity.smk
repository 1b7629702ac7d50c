# Optional stage: the one-at-a-time sensitivity of h0, sigma and the verdicts to the
# estimator and cleaning choices (`snakemake sensitivity`, `make sensitivity`; off by
# default). One job per variant of `sensitivity_variants`, then a table, a Markdown
# summary and a figure per database (docs/method.md §6).
# Resources (threads; mem_mb; runtime in minutes) are sized from two runs of the demo,
# `snakemake -j2 --config database=synthetic` on this project's 2-core machine under
# load from other work: before this change from the job times of the Snakemake log and
# the RSS sampled every second, after it from the rules' benchmark files
# (logs/benchmarks/, summarised by tests/slurm/resources_table.py). mem_mb = the larger
# max RSS x 2, rounded up to 100 MB (at least 500); runtime = the longer wall time x 3,
# rounded up to whole minutes (at least 5). sensitivity_variant (off in the demo)
# re-analyses every record: not measured: 1000 MB, and the holder stage's summed job
# time in the slower demo run (1524 s) x 3, rounded up to 80 min; the table is a
# localrule.


include: "sensitivity_common.smk"


rule sensitivity_variant:
    input:
        unpack(get_sensitivity_paced_input),
        files=get_all_record_files,
        records="results/{database}/tables/records.tsv",
        default_summary="results/{database}/tables/holder_summary.tsv",
    output:
        summary="results/{database}/sensitivity/{variant}.tsv",
        reproduction="results/{database}/sensitivity/{variant}-reproduction.tsv",
    log:
        "logs/sensitivity/{database}-{variant}.log",
    benchmark:
        "logs/benchmarks/sensitivity/{database}-{variant}.tsv"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=80,
    params:
        variant=variant_params,
        base=variant_base,
        records=RecordSettings.subset(config),
        fit=FitSettings.subset(config),
        paced=is_paced,
        root=lambda wildcards: data_root(wildcards.database),
    script:
        "../scripts/sensitivity_variant.py"


rule sensitivity_table:
    input:
        summaries=expand(
            "results/{{database}}/sensitivity/{variant}.tsv",
            variant=[v.name for v in SENSITIVITY_VARIANTS],
        ),
        reproductions=expand(
            "results/{{database}}/sensitivity/{variant}-reproduction.tsv",
            variant=[v.name for v in SENSITIVITY_VARIANTS],
        ),
        default_summary="results/{database}/tables/holder_summary.tsv",
    output:
        table=report(
            "results/{database}/sensitivity/sensitivity.tsv",
            caption="../report/sensitivity.rst",
            category="6. Provenance",
            subcategory="Sensitivity",
            labels={"table": "sensitivity to the estimator and cleaning choices"},
        ),
        md=report(
            "results/{database}/sensitivity/sensitivity.md",
            caption="../report/sensitivity.rst",
            category="6. Provenance",
            subcategory="Sensitivity",
            labels={"table": "sensitivity summary"},
        ),
    log:
        "logs/sensitivity/{database}-table.log",
    benchmark:
        "logs/benchmarks/sensitivity/{database}-table.tsv"
    localrule: True
    threads: 1
    resources:
        mem_mb=500,
        runtime=5,
    params:
        variants=[
            {"name": v.name, "key": v.key, "value": v.value}
            for v in SENSITIVITY_VARIANTS
        ],
        paced=is_paced,
    script:
        "../scripts/sensitivity.py"


rule sensitivity_figure:
    input:
        table="results/{database}/sensitivity/sensitivity.tsv",
    output:
        png=report(
            "results/{database}/sensitivity/sensitivity.png",
            caption="../report/sensitivity.rst",
            category="6. Provenance",
            subcategory="Sensitivity",
            labels={"figure": "sensitivity to the estimator and cleaning choices"},
        ),
    log:
        "logs/sensitivity/{database}-figure.log",
    benchmark:
        "logs/benchmarks/sensitivity/{database}-figure.tsv"
    group:
        "figures"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=5,
    params:
        synthetic=is_synthetic,
    script:
        "../scripts/fig_sensitivity.py"


rule sensitivity:
    input:
        sensitivity_output(config["database"]),
    localrule: True
