# Stage 2: parse, map, validate and clean every record into tidy tables.


checkpoint records:
    input:
        manifest=f"data/raw/{{database}}/{VERSION}/MANIFEST.tsv",
    output:
        strides="results/{database}/tables/strides.tsv",
        records=report(
            "results/{database}/tables/records.tsv",
            caption="../report/records.rst",
            category="Data",
            labels={"table": "records"},
        ),
        qc="results/{database}/tables/qc.md",
    log:
        "logs/records/{database}.log",
    conda:
        "../envs/records.yaml"
    params:
        record_pattern=db_setting("record_pattern"),
        expected_records=db_setting("expected_records"),
        design=PRESET["design"],
        text_header_lines=config["text_header_lines"],
        wfdb_annotation=config["wfdb_annotation"],
        mapping_check=config["mapping_check"],
        length_ratio=[
            config["mapping_length_ratio_min"],
            config["mapping_length_ratio_max"],
        ],
        min_strides=config["min_strides"],
        clean_skip_seconds=config["clean_skip_seconds"],
        clean_max_sd=config["clean_max_sd"],
        clean_method=config["clean_method"],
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
    conda:
        "../envs/records.yaml"
    params:
        requested=config["figure_subject"],
    script:
        "../scripts/figure_subject.py"
