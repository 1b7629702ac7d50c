# Stage 5: fit the model to the data (A per condition, f0 from the data), fit gamma and
# the chain's reading to the paper's own model figures, and simulate the fitted model.


rule fit:
    input:
        summary=f"results/{DB}/tables/holder_summary.tsv",
        manifest=f"data/raw/{DB}/{VERSION}/MANIFEST.tsv",
    output:
        conditions=report(
            "results/tables/fit_parameters.tsv",
            caption="../report/fit_parameters.rst",
            category="Fit",
            labels={"table": "fitted parameters per condition"},
        ),
        subjects="results/tables/fit_subjects.tsv",
    log:
        "logs/fit/fit.log",
    conda:
        "../envs/fit.yaml"
    threads: 2
    params:
        fit=fit_config(),
        overrides=get_scpg_overrides(),
        analysis=analysis_config(),
        synthetic=DB == "synthetic",
    script:
        "../scripts/fit.py"


rule fit_paper_model:
    output:
        fits=report(
            "results/tables/paper_model_fit.tsv",
            caption="../report/paper_model_fit.rst",
            category="Fit",
            labels={"table": "which reading reproduces the paper's model figures"},
        ),
        summary="results/tables/paper_model_summary.tsv",
    log:
        "logs/fit/paper_model.log",
    conda:
        "../envs/fit.yaml"
    threads: 2
    params:
        fit=fit_config(),
        overrides=get_scpg_overrides(),
        analysis=analysis_config(),
    script:
        "../scripts/fit_paper_model.py"


rule scpg_fitted:
    input:
        fit="results/tables/fit_parameters.tsv",
    output:
        "results/{database}/scpg/fitted/{pace}.tsv",
    log:
        "logs/scpg/{database}-fitted-{pace}.log",
    conda:
        "../envs/scpg.yaml"
    params:
        overrides=get_scpg_overrides(),
        seed=config["scpg_seed"],
        n_seeds=config["scpg_n_seeds"],
        lengths=lambda wildcards: config[f"scpg_strides_{wildcards.pace}"],
    script:
        "../scripts/scpg_ensemble.py"


# Optional (fit_shared=true): the shared parameters gamma, r0n, B, C across all conditions.
rule fit_shared:
    input:
        summary=f"results/{DB}/tables/holder_summary.tsv",
    output:
        params=report(
            "results/tables/fit_shared.tsv",
            caption="../report/fit_shared.rst",
            category="Fit",
            labels={"table": "shared parameters (global fit)"},
        ),
        history="results/tables/fit_shared_history.tsv",
    log:
        "logs/fit/fit_shared.log",
    conda:
        "../envs/fit.yaml"
    threads: 2
    params:
        fit=fit_config(shared=True),
        overrides=get_scpg_overrides(),
        analysis=analysis_config(),
    script:
        "../scripts/fit_shared.py"
