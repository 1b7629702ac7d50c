# The inference engine (optional target `engine`; docs/method.md §4.3): a global design
# of model series over the prior's box, in chunks of engine_chunk points (one job each,
# so a cluster spreads them), then every condition of the data fitted in all four
# parameters (A, gamma, r0, C), with diagnostics and the emulator's measured error. The
# grid fits (fit.smk, groups.smk) stay the default targets until the engine replaces them.
# Resources: the chunk's 256 series take about 4 s each on one core of this project's
# 2-core machine; a fit about 30 s per condition with 2 threads (benchmarks/bench_engine.py).
from gaitfractal.settings import EngineSettings

ENGINE = "results/{database}/engine"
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
    threads: 1
    resources:
        mem_mb=800,
        runtime=10,
    params:
        engine=EngineSettings.design_subset(config),
        model=model_keys(),
        analysis=analysis_keys(),
        cleaning=CleaningSettings.subset(config),
    script:
        "../scripts/engine_design.py"


rule engine_fit:
    input:
        unpack(get_fit_input),
        design=expand(
            f"{ENGINE}/design/chunk-{{chunk}}.tsv",
            chunk=ENGINE_CHUNKS,
            allow_missing=True,
        ),
    output:
        params=report(
            "results/{database}/tables/engine_fit.tsv",
            caption="../report/engine_fit.rst",
            category="3. Fit",
            labels={"table": "engine: every parameter per condition"},
        ),
        diagnostics="results/{database}/tables/engine_diagnostics.tsv",
        emulator="results/{database}/tables/engine_emulator.tsv",
        draws=f"{ENGINE}/posterior.tsv",
        pairs=report(
            "results/{database}/figures/engine_pairs.png",
            caption="../report/engine_fit.rst",
            category="3. Fit",
            labels={"figure": "engine: posterior draws in pairs"},
        ),
        figure=report(
            "results/{database}/figures/engine_fit.png",
            caption="../report/engine_fit.rst",
            category="3. Fit",
            labels={"figure": "engine: every parameter per condition"},
        ),
    log:
        "logs/engine/{database}-fit.log",
    benchmark:
        "logs/benchmarks/engine/{database}-fit.tsv"
    threads: 2
    resources:
        mem_mb=1500,
        runtime=30,
    params:
        engine=EngineSettings.subset(config),
        fit={"fit_ci": config["fit_ci"]},
        model=model_keys(),
        analysis=analysis_keys(),
        cleaning=CleaningSettings.subset(config),
        truth=truth_file,
        by=engine_by,
    script:
        "../scripts/engine_fit.py"


rule engine:
    input:
        expand(
            "results/{database}/{out}",
            database=config["database"],
            out=("tables/engine_fit.tsv", "figures/engine_fit.png"),
        ),
