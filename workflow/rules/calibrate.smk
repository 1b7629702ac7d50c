# Calibration of the engine's intervals (make calibrate; off by default; docs/method.md
# §4.4): cohorts of known truth drawn from the engine's prior (and under model variants
# the fit does not assume), each simulated, processed and fitted through the engine as a
# condition of the data, calibration_chunk cohorts per job (so a cluster spreads them),
# then the coverage per parameter and the verdict. The cohorts are processed as the
# synthetic database's records are and fitted on its global design. Every row carries
# the settings hash and the commit; the aggregation refuses mixed stamps.
# Data-independent: results/model/calibration/.
# Resources: a cohort takes about 20 s on one core of this project's 2-core machine.
from gaitfractal.settings import CalibrationSettings

CALIBRATION = "results/model/calibration"
CALIBRATION_DB = "synthetic"
CALIBRATION_CHUNKS = range(
    -(-CalibrationSettings.from_config(config).n_cohorts // config["calibration_chunk"])
)
# Everything a calibration row depends on (its settings hash).
CALIBRATION_STAMP = {
    **CalibrationSettings.subset(config),
    **EngineSettings.subset(config),
    **model_keys(),
    **analysis_keys(),
    **CleaningSettings.subset(config),
    "fit_ci": config["fit_ci"],
    "fit_predictive_draws": config["fit_predictive_draws"],
    "database": CALIBRATION_DB,
}


rule calibration_chunk:
    input:
        design=expand(
            f"results/{CALIBRATION_DB}/engine/design/chunk-{{chunk}}.tsv",
            chunk=ENGINE_CHUNKS,
        ),
    output:
        rows=f"{CALIBRATION}/chunk-{{chunk}}.tsv",
        times=f"{CALIBRATION}/times/chunk-{{chunk}}.tsv",
    log:
        "logs/calibration/chunk-{chunk}.log",
    benchmark:
        "logs/benchmarks/calibration/chunk-{chunk}.tsv"
    wildcard_constraints:
        chunk=r"\d+",
    threads: 1
    resources:
        mem_mb=1000,
        runtime=30,
    params:
        calibration=CalibrationSettings.subset(config),
        engine=EngineSettings.subset(config),
        design=EngineSettings.design_subset(config),
        code=ENGINE_CODE,
        model=model_keys(),
        analysis=analysis_keys(),
        cleaning=CleaningSettings.subset(config),
        ci=config["fit_ci"],
        predictive_draws=config["fit_predictive_draws"],
        database=CALIBRATION_DB,
        stamp=CALIBRATION_STAMP,
    script:
        "../scripts/calibration_chunk.py"


rule calibration_coverage:
    input:
        rows=expand("{d}/chunk-{c}.tsv", d=CALIBRATION, c=CALIBRATION_CHUNKS),
        times=expand("{d}/times/chunk-{c}.tsv", d=CALIBRATION, c=CALIBRATION_CHUNKS),
    output:
        table=report(
            f"{CALIBRATION}/coverage.tsv",
            caption="../report/calibration.rst",
            category="3. Fit",
            labels={"table": "calibration: coverage of the engine's intervals"},
        ),
        rows=f"{CALIBRATION}/cohorts.tsv",
        markdown=f"{CALIBRATION}/calibration.md",
    log:
        "logs/calibration/coverage.log",
    params:
        calibration=CalibrationSettings.subset(config),
        stamp=CALIBRATION_STAMP,
    script:
        "../scripts/calibration_coverage.py"


rule calibration_figure:
    input:
        table=f"{CALIBRATION}/coverage.tsv",
        rows=f"{CALIBRATION}/cohorts.tsv",
    output:
        report(
            f"{CALIBRATION}/coverage.png",
            caption="../report/calibration.rst",
            category="3. Fit",
            labels={"figure": "calibration: coverage of the engine's intervals"},
        ),
    log:
        "logs/calibration/figure.log",
    params:
        calibration=CalibrationSettings.subset(config),
    script:
        "../scripts/fig_calibration.py"


rule calibrate:
    input:
        f"{CALIBRATION}/coverage.tsv",
        f"{CALIBRATION}/coverage.png",
        f"{CALIBRATION}/calibration.md",


localrules:
    calibrate,
    calibration_coverage,
    calibration_figure,
