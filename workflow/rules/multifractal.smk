# The multifractality check (docs/method.md §5): per record, wavelet-leader c2, MFDFA
# delta_h and Struzik's sigma against the same fGn, phase-randomised and shuffled
# surrogates; per database, Benjamini-Hochberg calls and one verdict per condition.
# Named target: snakemake -j2 multifractality (make multifractality).


rule multifractal_record:
    input:
        files=get_record_files,
    output:
        "results/{database}/multifractal/{record}.tsv",
    log:
        "logs/multifractal/{database}-{record}.log",
    params:
        meta=get_record_meta,
        root=lambda wildcards: data_root(wildcards.database),
        fmt=get_record_format,
        records=RecordSettings.subset(config),
        cleaning=CleaningSettings.subset(config),
        analysis=analysis_keys(),
        multifractal=MultifractalSettings.subset(config),
    script:
        "../scripts/multifractal_record.py"


# The model's paper-setting ensembles: c2 of each series against its phase surrogates.
rule multifractal_model:
    input:
        series=expand("results/{{database}}/scpg/paper/{pace}.tsv", pace=PACES),
    output:
        "results/{database}/tables/multifractality_model.tsv",
    log:
        "logs/multifractal/{database}-model.log",
    wildcard_constraints:
        database=PACE_DATABASES,
    params:
        analysis=analysis_keys(),
        cleaning=CleaningSettings.subset(config),
        multifractal=MultifractalSettings.subset(config),
    script:
        "../scripts/multifractal_model.py"


# The coverage of c2's interval on series of known c2 (data-independent: results/model/).
rule c2_coverage:
    output:
        table="results/model/c2_coverage.tsv",
        md="results/model/c2_coverage.md",
    log:
        "logs/multifractal/c2_coverage.log",
    benchmark:
        "logs/benchmarks/multifractal/c2_coverage.tsv"
    threads: 1
    resources:
        mem_mb=800,
        runtime=30,
    params:
        multifractal=MultifractalSettings.subset(config),
    script:
        "../scripts/c2_coverage.py"


rule multifractality_table:
    input:
        unpack(get_multifractal_inputs),
    output:
        table=report(
            "results/{database}/tables/multifractality.tsv",
            caption="../report/multifractality.rst",
            category="4. Checks",
            labels={"table": "multifractality per record"},
        ),
        verdicts=report(
            "results/{database}/tables/multifractality_verdicts.tsv",
            caption="../report/multifractality.rst",
            category="4. Checks",
            labels={"table": "multifractality verdict per condition"},
        ),
        md="results/{database}/tables/multifractality.md",
        figure=report(
            "results/{database}/figures/multifractality.png",
            caption="../report/multifractality.rst",
            category="4. Checks",
            labels={"figure": "multifractality: three estimators against their nulls"},
        ),
    log:
        "logs/multifractal/{database}-table.log",
    params:
        multifractal=MultifractalSettings.subset(config),
    script:
        "../scripts/multifractality.py"


rule multifractality:
    input:
        multifractal_output(config["database"]),
