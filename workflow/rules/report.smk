# Stage 6b: the paper-vs-reproduction table, the fit diagnostics and the headline summary.


rule fit_diagnostics:
    input:
        summary=f"results/{DB}/tables/holder_summary.tsv",
        paper=expand("results/scpg/paper/{pace}-summary.tsv", pace=PACES),
        fitted=expand(
            "results/{database}/scpg/fitted/{pace}-summary.tsv",
            database=DB,
            pace=PACES,
        ),
        subjects="results/tables/fit_subjects.tsv",
    output:
        table=f"results/{DB}/tables/fit_diagnostics.tsv",
        subjects=report(
            f"results/{DB}/figures/fit_subjects.png",
            caption="../report/fit_subjects.rst",
            category="Fit",
            labels={"figure": "per-subject A: free vs metronome"},
        ),
        figure=report(
            f"results/{DB}/figures/fit_diagnostics.png",
            caption="../report/fit_diagnostics.rst",
            category="Fit",
            labels={"figure": "observed vs simulated statistics"},
        ),
    log:
        "logs/report/fit_diagnostics.log",
    conda:
        "../envs/figures.yaml"
    params:
        synthetic=DB == "synthetic",
    script:
        "../scripts/fit_diagnostics.py"


rule reproduction:
    input:
        records=f"results/{DB}/tables/records.tsv",
        summary=f"results/{DB}/tables/holder_summary.tsv",
        subject=f"results/{DB}/tables/figure_subject.tsv",
        h=get_holder_h,
        model_paper=expand("results/scpg/paper/{pace}-summary.tsv", pace=PACES),
        model_fitted=expand(
            "results/{database}/scpg/fitted/{pace}-summary.tsv",
            database=DB,
            pace=PACES,
        ),
    output:
        table=report(
            "results/tables/reproduction.tsv",
            caption="../report/reproduction.rst",
            category="Reproduction",
            labels={"table": "paper vs reproduction"},
        ),
    log:
        "logs/report/reproduction.log",
    conda:
        "../envs/figures.yaml"
    params:
        bin_width=config["holder_bin_width"],
        n_boot=config["fit_n_boot"],
        seed=config["fit_seed"],
        k=config["reproduction_k"],
    script:
        "../scripts/reproduction.py"


rule headline:
    input:
        reproduction="results/tables/reproduction.tsv",
        fit="results/tables/fit_parameters.tsv",
        subjects="results/tables/fit_subjects.tsv",
        paper_model="results/tables/paper_model_fit.tsv",
        summary=f"results/{DB}/tables/holder_summary.tsv",
        records=f"results/{DB}/tables/records.tsv",
    output:
        report(
            "results/tables/headline.md",
            caption="../report/headline.rst",
            category="Reproduction",
            labels={"table": "headline summary"},
        ),
    log:
        "logs/report/headline.log",
    conda:
        "../envs/figures.yaml"
    params:
        database=DB,
        config=config,
    script:
        "../scripts/headline.py"


rule run_config:
    output:
        report(
            f"results/{DB}/config_used.yaml",
            caption="../report/config.rst",
            category="Provenance",
            labels={"table": "configuration"},
        ),
    log:
        "logs/report/config.log",
    conda:
        "../envs/figures.yaml"
    params:
        config=config,
    script:
        "../scripts/run_config.py"


rule headline_maturation:
    input:
        summary="results/gait-maturation-db/tables/holder_summary.tsv",
        trends="results/gait-maturation-db/tables/age_trends.tsv",
        records="results/gait-maturation-db/tables/records.tsv",
    output:
        report(
            "results/gait-maturation-db/tables/headline.md",
            caption="../report/headline_maturation.rst",
            category="Results",
            labels={"table": "children: headline summary"},
        ),
    log:
        "logs/report/headline-maturation.log",
    conda:
        "../envs/figures.yaml"
    script:
        "../scripts/headline_maturation.py"
