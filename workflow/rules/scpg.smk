# Stage 4: the SCPG model. Ensembles of the six conditions at the paper's settings
# (results/{database}/scpg/paper/) and at the ones fitted to the database
# (results/{database}/scpg/fitted/), each analysed like the real records.


rule scpg_ensemble:
    input:
        fit=get_ensemble_fit,
    output:
        "results/{database}/scpg/{setting}/{pace}.tsv",
    log:
        "logs/scpg/{database}-{setting}-{pace}.log",
    wildcard_constraints:
        database=PACE_DATABASES,
    params:
        model=model_keys(),
        ensemble=EnsembleSettings.subset(config),
    script:
        "../scripts/scpg_ensemble.py"


rule scpg_holder:
    input:
        series="results/{database}/scpg/{setting}/{pace}.tsv",
    output:
        h="results/{database}/scpg/{setting}/{pace}-h.tsv",
        summary="results/{database}/scpg/{setting}/{pace}-summary.tsv",
    log:
        "logs/scpg/{database}-{setting}-{pace}-holder.log",
    params:
        analysis=analysis_keys(),
        cleaning=CleaningSettings.subset(config),
    script:
        "../scripts/scpg_holder.py"


# The chaos check (data-independent: results/model/): the largest Lyapunov exponent of
# the forced oscillator over a grid of A and mu, deterministic and stochastic forcing.
rule lyapunov:
    output:
        table=report(
            "results/model/lyapunov.tsv",
            caption="../report/lyapunov.rst",
            category="4. Checks",
            labels={"table": "Lyapunov exponents of the oscillator"},
        ),
        figure=report(
            "results/model/figures/lyapunov.png",
            caption="../report/lyapunov.rst",
            category="4. Checks",
            labels={"figure": "is the oscillator chaotic?"},
        ),
        md="results/model/lyapunov.md",
    log:
        "logs/scpg/lyapunov.log",
    params:
        model=model_keys(),
        lyapunov=LyapunovSettings.subset(config),
    script:
        "../scripts/lyapunov.py"
