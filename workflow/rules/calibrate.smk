# Calibration of the fit's intervals (make calibrate; off by default): K synthetic cohorts
# of known truth, each drawn, rendered, parsed, processed and fitted as the pipeline does
# (one job per cohort), then the coverage of the intervals per condition and the bias of A.
# Data-independent: results/model/calibration/.
from gaitfractal.settings import CalibrationSettings

CALIBRATION = "results/model/calibration"


# The fit keys a calibration cohort depends on: not fit_seed (each cohort has its own),
# fit_subjects (skipped), fit_ci_inflation (applied in the aggregate only), reproduction_k.
CALIBRATION_FIT = {
    k: v
    for k, v in FitSettings.subset(config).items()
    if k not in ("fit_seed", "fit_subjects", "fit_ci_inflation", "reproduction_k")
}


rule calibration_cohort:
    output:
        f"{CALIBRATION}/cohort-{{k}}.tsv",
    log:
        "logs/calibration/cohort-{k}.log",
    wildcard_constraints:
        k=r"\d+",
    threads: 1
    params:
        seed=config["calibration_seed"],
        synthetic={
            k: v
            for k, v in SyntheticSettings.subset(config).items()
            if k != "synthetic_seed"
        },
        fit=CALIBRATION_FIT,
        model=model_keys(),
        analysis=analysis_keys(),
        cleaning=CleaningSettings.subset(config),
        records=RecordSettings.subset(config),
    script:
        "../scripts/calibration_cohort.py"


rule calibration_coverage:
    input:
        expand(
            "{d}/cohort-{k}.tsv", d=CALIBRATION, k=range(config["calibration_cohorts"])
        ),
    output:
        table=report(
            f"{CALIBRATION}/coverage.tsv",
            caption="../report/calibration.rst",
            category="3. Fit",
            labels={"table": "calibration: coverage of the fit's intervals"},
        ),
        rows=f"{CALIBRATION}/cohorts.tsv",
        markdown=f"{CALIBRATION}/calibration.md",
    log:
        "logs/calibration/coverage.log",
    params:
        calibration=CalibrationSettings.subset(config),
        ci=config["fit_ci"],
        inflation=config["fit_ci_inflation"],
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
            labels={"figure": "calibration: coverage and bias of A"},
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
