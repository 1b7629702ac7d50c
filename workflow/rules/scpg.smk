# Stage 4: the SCPG model. Ensembles of the six conditions at the paper's settings
# (results/scpg/paper/) and at the fitted ones (results/{database}/scpg/fitted/), each
# analysed like the real records.


rule scpg_paper:
    output:
        "results/scpg/paper/{pace}.tsv",
    log:
        "logs/scpg/paper-{pace}.log",
    conda:
        "../envs/scpg.yaml"
    params:
        overrides=get_scpg_overrides(),
        seed=config["scpg_seed"],
        n_seeds=config["scpg_n_seeds"],
        lengths=lambda wildcards: config[f"scpg_strides_{wildcards.pace}"],
    script:
        "../scripts/scpg_ensemble.py"


rule scpg_holder:
    input:
        series="{simdir}/{pace}.tsv",
    output:
        h="{simdir}/{pace}-h.tsv",
        summary="{simdir}/{pace}-summary.tsv",
    log:
        "logs/scpg/{simdir}-{pace}-holder.log",
    wildcard_constraints:
        simdir=r"results/scpg/paper|results/[a-z-]+/scpg/fitted",
    conda:
        "../envs/holder.yaml"
    params:
        analysis=analysis_config(),
    script:
        "../scripts/scpg_holder.py"
