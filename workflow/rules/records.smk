# Stage 2: parse, map, validate and clean every record into tidy tables.


checkpoint records:
    input:
        manifest=f"data/raw/{{database}}/{VERSION}/MANIFEST.tsv",
    output:
        strides="results/{database}/tables/strides.tsv",
        records=report(
            "results/{database}/tables/records.tsv",
            caption="../report/records.rst",
            category="5. Data",
            labels={"table": "records"},
        ),
        qc="results/{database}/tables/qc.md",
    log:
        "logs/records/{database}.log",
    params:
        records=RecordSettings.subset(config),
        cleaning=CleaningSettings.subset(config),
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
    wildcard_constraints:
        database=PACE_DATABASES,
    params:
        requested=config["figure_subject"],
    script:
        "../scripts/figure_subject.py"
