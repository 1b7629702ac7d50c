# Stage 5: fit the model to the data through the inference engine (every parameter per
# condition, A per subject; designs in engine.smk), fit gamma and
# the chain's reading to the paper's own model figures (data-independent: results/model/),
# and, optionally, the shared parameters.
# Resources (threads; mem_mb; runtime in minutes) are sized from two runs of the demo,
# `snakemake -j2 --config database=synthetic` on this project's 2-core machine under
# load from other work: before this change from the job times of the Snakemake log and
# the RSS sampled every second, after it from the rules' benchmark files
# (logs/benchmarks/, summarised by tests/slurm/resources_table.py). mem_mb = the larger
# max RSS x 2, rounded up to 100 MB (at least 500); runtime = the longer wall time x 3,
# rounded up to whole minutes (at least 5). fit simulates its predictive check's series
# on one core (it runs beside the shared refinement's jobs); fit_shared, last on the
# demo's path, on two (fit_shared_sample, split from it, keeps its resources).


rule fit:
    input:
        unpack(get_fit_input),
        design=expand(
            f"{ENGINE}/design/chunk-{{chunk}}.tsv",
            chunk=ENGINE_CHUNKS,
            allow_missing=True,
        ),
        local=f"{ENGINE}/local.tsv",
    output:
        conditions=report(
            "results/{database}/tables/fit_parameters.tsv",
            caption="../report/fit_parameters.rst",
            category="3. Fit",
            labels={"table": "fitted parameters per condition"},
        ),
        subjects="results/{database}/tables/fit_subjects.tsv",
        params="results/{database}/tables/engine_fit.tsv",
        diagnostics="results/{database}/tables/engine_diagnostics.tsv",
        emulator="results/{database}/tables/engine_emulator.tsv",
        draws=f"{ENGINE}/posterior.tsv",
        pairs=report(
            "results/{database}/figures/engine_pairs.png",
            caption="../report/engine_fit.rst",
            category="3. Fit",
            labels={"figure": "posterior draws in pairs"},
        ),
        figure=report(
            "results/{database}/figures/engine_fit.png",
            caption="../report/engine_fit.rst",
            category="3. Fit",
            labels={"figure": "every parameter per condition"},
        ),
    log:
        "logs/fit/{database}-fit.log",
    benchmark:
        "logs/benchmarks/fit/{database}-fit.tsv"
    priority: 20
    threads: 1
    resources:
        mem_mb=1500,
        runtime=10,
    params:
        engine=EngineSettings.subset(config),
        design=EngineSettings.design_subset(config),
        fit=FitSettings.subset(config),
        model=model_keys(),
        analysis=analysis_keys(),
        cleaning=CleaningSettings.subset(config),
        truth=truth_file,
        by=engine_by,
        covariate=band_covariate,
    script:
        "../scripts/fit.py"


# The metronome's effect on the per-subject A (the paper's pace design).
rule metronome_effect:
    input:
        subjects="results/{database}/tables/fit_subjects.tsv",
    output:
        "results/{database}/tables/metronome_effect.tsv",
    log:
        "logs/fit/{database}-metronome_effect.log",
    benchmark:
        "logs/benchmarks/fit/{database}-metronome_effect.tsv"
    wildcard_constraints:
        database=PACE_DATABASES,
    localrule: True
    threads: 1
    resources:
        mem_mb=500,
        runtime=5,
    params:
        fit=FitSettings.subset(config),
    script:
        "../scripts/metronome_effect.py"


rule fit_paper_model:
    output:
        fits=report(
            "results/model/paper_model_fit.tsv",
            caption="../report/paper_model_fit.rst",
            category="3. Fit",
            labels={"table": "which reading reproduces the paper's model figures"},
        ),
        summary="results/model/paper_model_summary.tsv",
    log:
        "logs/fit/paper_model.log",
    benchmark:
        "logs/benchmarks/fit/paper_model.tsv"
    priority: 30
    # one thread: it depends on no data, so it runs beside the records' jobs from the
    # start; with two it waited for both cores and then held up the engine's designs
    # (its rows do not depend on the number of workers)
    threads: 1
    resources:
        mem_mb=1300,
        runtime=6,
    params:
        fit=FitSettings.subset(config),
        model=model_keys(),
        analysis=analysis_keys(),
        cleaning=CleaningSettings.subset(config),
    script:
        "../scripts/fit_paper_model.py"


# The paper-model fit as a finding of docs/results.md (pasted by make readme).
rule paper_model_md:
    input:
        fits="results/model/paper_model_fit.tsv",
        summary="results/model/paper_model_summary.tsv",
    output:
        "results/model/paper_model.md",
    log:
        "logs/fit/paper_model_md.log",
    benchmark:
        "logs/benchmarks/fit/paper_model_md.tsv"
    localrule: True
    threads: 1
    resources:
        mem_mb=500,
        runtime=5,
    script:
        "../scripts/paper_model_md.py"


# Optional (fit_shared=true): gamma, r0n, B and C common to the six conditions, A per
# condition, as one joint likelihood on the conditions' emulators refined around its
# first posterior (engine_shared_points, engine_shared_local: engine.smk; docs/method.md
# §4.3), in two jobs: the serial sampler on one core (the run's last figures use the
# other), then the predictive check's simulations on two and the outputs.
rule fit_shared_sample:
    input:
        unpack(get_fit_input),
        design=expand(
            f"{ENGINE}/design/chunk-{{chunk}}.tsv",
            chunk=ENGINE_CHUNKS,
            allow_missing=True,
        ),
        local=f"{ENGINE}/local.tsv",
        shared_local=f"{ENGINE}/shared_local.tsv",
        shared_first=f"{ENGINE}/shared_first.tsv",
    output:
        posterior=temp(f"{ENGINE}/shared_sampled.pickle"),
        emulator="results/{database}/tables/fit_shared_emulator.tsv",
    log:
        "logs/fit/{database}-fit_shared_sample.log",
    benchmark:
        "logs/benchmarks/fit/{database}-fit_shared_sample.tsv"
    wildcard_constraints:
        database=PACE_DATABASES,
    priority: 20
    threads: 1
    resources:
        mem_mb=1500,
        runtime=15,
    params:
        engine=EngineSettings.subset(config),
        design=EngineSettings.design_subset(config),
        fit=FitSettings.subset(config, shared=True),
        model=model_keys(),
        analysis=analysis_keys(),
        cleaning=CleaningSettings.subset(config),
    script:
        "../scripts/fit_shared_sample.py"


rule fit_shared:
    input:
        unpack(get_fit_input),
        posterior=f"{ENGINE}/shared_sampled.pickle",
    output:
        params=report(
            "results/{database}/tables/fit_shared.tsv",
            caption="../report/fit_shared.rst",
            category="3. Fit",
            labels={"table": "shared parameters (joint fit)"},
        ),
        draws=f"{ENGINE}/shared_posterior.tsv",
        summary="results/{database}/tables/fit_shared.md",
        figure=report(
            "results/{database}/figures/fit_shared.png",
            caption="../report/fit_shared.rst",
            category="3. Fit",
            labels={"figure": "shared fit: A per condition, gamma, r0n / C, B"},
        ),
    log:
        "logs/fit/{database}-fit_shared.log",
    benchmark:
        "logs/benchmarks/fit/{database}-fit_shared.tsv"
    wildcard_constraints:
        database=PACE_DATABASES,
    priority: 20
    threads: 2
    resources:
        mem_mb=1500,
        runtime=15,
    params:
        engine=EngineSettings.subset(config),
        fit=FitSettings.subset(config, shared=True),
        model=model_keys(),
        analysis=analysis_keys(),
        cleaning=CleaningSettings.subset(config),
        truth=truth_file,
        synthetic=is_synthetic,
    script:
        "../scripts/fit_shared.py"
