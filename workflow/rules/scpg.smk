# Stage 4: the SCPG model. Ensembles of the six conditions at the paper's settings
# (results/{database}/scpg/paper/) and at the ones fitted to the database
# (results/{database}/scpg/fitted/), each analysed like the real records.
# Resources (threads; mem_mb; runtime in minutes) are sized from two runs of the demo,
# `snakemake -j2 --config database=synthetic` on this project's 2-core machine under
# load from other work: before this change from the job times of the Snakemake log and
# the RSS sampled every second, after it from the rules' benchmark files
# (logs/benchmarks/, summarised by tests/slurm/resources_table.py). mem_mb = the larger
# max RSS x 2, rounded up to 100 MB (at least 500); runtime = the longer wall time x 3,
# rounded up to whole minutes (at least 5). An ensemble and its Hölder analysis form
# group `scpg`.


rule scpg_ensemble:
    input:
        fit=get_ensemble_fit,
    output:
        "results/{database}/scpg/{setting}/{pace}.tsv",
    log:
        "logs/scpg/{database}-{setting}-{pace}.log",
    benchmark:
        "logs/benchmarks/scpg/{database}-{setting}-{pace}.tsv"
    wildcard_constraints:
        database=PACE_DATABASES,
    group:
        "scpg"
    threads: 1
    resources:
        mem_mb=600,
        runtime=5,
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
    benchmark:
        "logs/benchmarks/scpg/{database}-{setting}-{pace}-holder.tsv"
    group:
        "scpg"
    threads: 1
    resources:
        mem_mb=500,
        runtime=5,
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
    benchmark:
        "logs/benchmarks/scpg/lyapunov.tsv"
    priority: 30
    threads: 1
    resources:
        mem_mb=600,
        runtime=5,
    params:
        model=model_keys(),
        lyapunov=LyapunovSettings.subset(config),
    script:
        "../scripts/lyapunov.py"
