# The inference engine's designs (docs/method.md §4.3): a global design of model series
# over the prior's box, in chunks of engine_chunk points (one job each, so a cluster
# spreads them), then each condition's refinement design around its posterior on the
# global emulator (one job per database). The fit (fit.smk) reads both, so a fit key
# that the designs do not depend on reuses them.
# Resources: the chunk's 256 series take about 4 s each on one core of this project's
# 2-core machine; a refinement design about 15 s per condition with 2 threads
# (benchmarks/bench_engine.py).
from gaitfractal.io import source_hash
from gaitfractal.settings import EngineSettings

ENGINE = "results/{database}/engine"
# the package code the designs' series depend on (a param: a change reruns them)
SIMULATION_CODE = source_hash(
    "model", "estimators", "data/cleaning.py", "fit/_design.py"
)
ENGINE_CODE = source_hash("model", "estimators", "data/cleaning.py", "fit")
ENGINE_CHUNKS = range(-(-config["engine_design_points"] // config["engine_chunk"]))


rule engine_design:
    output:
        f"{ENGINE}/design/chunk-{{chunk}}.tsv",
    log:
        "logs/engine/{database}-design-{chunk}.log",
    benchmark:
        "logs/benchmarks/engine/{database}-design-{chunk}.tsv"
    wildcard_constraints:
        chunk=r"\d+",
    priority: 10
    threads: 1
    resources:
        mem_mb=800,
        runtime=10,
    params:
        engine=EngineSettings.design_subset(config),
        code=SIMULATION_CODE,
        model=model_keys(),
        analysis=analysis_keys(),
        cleaning=CleaningSettings.subset(config),
    script:
        "../scripts/engine_design.py"


rule engine_local:
    input:
        summary="results/{database}/tables/holder_summary.tsv",
        design=expand(
            f"{ENGINE}/design/chunk-{{chunk}}.tsv",
            chunk=ENGINE_CHUNKS,
            allow_missing=True,
        ),
    output:
        f"{ENGINE}/local.tsv",
    log:
        "logs/engine/{database}-local.log",
    benchmark:
        "logs/benchmarks/engine/{database}-local.tsv"
    priority: 20
    threads: 2
    resources:
        mem_mb=1500,
        runtime=30,
    params:
        engine=EngineSettings.subset(config),
        design=EngineSettings.design_subset(config),
        code=ENGINE_CODE,
        fit={"fit_params": config["fit_params"]},
        model=model_keys(),
        analysis=analysis_keys(),
        cleaning=CleaningSettings.subset(config),
        by=engine_by,
    script:
        "../scripts/engine_local.py"


# The shared fit's refinement (fit_shared=true), in three steps: the conditions' posteriors
# and the shared fit on their emulators (from the designs alone, so a fit key such as
# fit_ci does not rerun it) draw every condition's design points around that joint
# posterior (serial: another job runs beside it), then fit_shared_jobs one-core jobs
# simulate them (a cluster spreads them; the demo's 18 048 series take about 5 minutes of
# one core), and a light job joins them in the order of the points.
rule engine_shared_points:
    input:
        summary="results/{database}/tables/holder_summary.tsv",
        design=expand(
            f"{ENGINE}/design/chunk-{{chunk}}.tsv",
            chunk=ENGINE_CHUNKS,
            allow_missing=True,
        ),
        local=f"{ENGINE}/local.tsv",
    output:
        points=f"{ENGINE}/shared_points.tsv",
        first=f"{ENGINE}/shared_first.tsv",
    log:
        "logs/engine/{database}-shared_points.log",
    benchmark:
        "logs/benchmarks/engine/{database}-shared_points.tsv"
    wildcard_constraints:
        database=PACE_DATABASES,
    priority: 20
    threads: 1
    resources:
        mem_mb=1500,
        runtime=30,
    params:
        engine=EngineSettings.subset(config),
        design=EngineSettings.design_subset(config),
        code=ENGINE_CODE,
        # the fit keys its posteriors depend on (fit_ci, the tables' keys: not)
        fit={
            k: v
            for k, v in FitSettings.subset(config, shared=True).items()
            if k == "fit_params" or k.startswith("fit_shared_")
        },
        model=model_keys(),
        analysis=analysis_keys(),
        cleaning=CleaningSettings.subset(config),
    script:
        "../scripts/engine_shared_points.py"


rule engine_shared_chunk:
    input:
        points=f"{ENGINE}/shared_points.tsv",
    output:
        temp(f"{ENGINE}/shared/chunk-{{chunk}}.tsv"),
    log:
        "logs/engine/{database}-shared-{chunk}.log",
    benchmark:
        "logs/benchmarks/engine/{database}-shared-{chunk}.tsv"
    wildcard_constraints:
        database=PACE_DATABASES,
        chunk=r"\d+",
    priority: 20
    threads: 1
    resources:
        mem_mb=800,
        runtime=10,
    params:
        jobs=config["fit_shared_jobs"],
        code=SIMULATION_CODE,
        model=model_keys(),
        analysis=analysis_keys(),
        cleaning=CleaningSettings.subset(config),
    script:
        "../scripts/engine_shared_chunk.py"


rule engine_shared_local:
    input:
        chunks=expand(
            f"{ENGINE}/shared/chunk-{{chunk}}.tsv",
            chunk=range(config["fit_shared_jobs"]),
            allow_missing=True,
        ),
    output:
        design=f"{ENGINE}/shared_local.tsv",
    log:
        "logs/engine/{database}-shared_local.log",
    benchmark:
        "logs/benchmarks/engine/{database}-shared_local.tsv"
    wildcard_constraints:
        database=PACE_DATABASES,
    priority: 20
    threads: 1
    resources:
        mem_mb=800,
        runtime=5,
    script:
        "../scripts/engine_shared_local.py"
