# Stage 6: the paper's Figures 1-10 (which figure shows what: gaitfractal.paper.FIGURES)
# and the check figures, all under results/{database}/figures/.
# Resources (threads; mem_mb; runtime in minutes) are sized from two runs of the demo,
# `snakemake -j2 --config database=synthetic` on this project's 2-core machine under
# load from other work: before this change from the job times of the Snakemake log and
# the RSS sampled every second, after it from the rules' benchmark files
# (logs/benchmarks/, summarised by tests/slurm/resources_table.py). mem_mb = the larger
# max RSS x 2, rounded up to 100 MB (at least 500); runtime = the longer wall time x 3,
# rounded up to whole minutes (at least 5). All figures form group `figures` (one SLURM
# job in profiles/slurm).


rule fig_qc:
    input:
        records="results/{database}/tables/records.tsv",
    output:
        png=report(
            "results/{database}/figures/qc.png",
            caption="../report/qc.rst",
            category="5. Data",
            labels={"figure": "QC"},
        ),
        pdf="results/{database}/figures/qc.pdf",
    log:
        "logs/figures/{database}-qc.log",
    benchmark:
        "logs/benchmarks/figures/{database}-qc.tsv"
    group:
        "figures"
    threads: 1
    resources:
        mem_mb=600,
        runtime=5,
    params:
        synthetic=is_synthetic,
    script:
        "../scripts/fig_qc.py"


rule fig_strides:
    input:
        strides="results/{database}/tables/strides.tsv",
        subject="results/{database}/tables/figure_subject.tsv",
    output:
        png=report(
            "results/{database}/figures/fig{n}.png",
            caption="../report/fig_strides.rst",
            category="2. Figures",
            subcategory="Stride series",
            labels=figure_labels,
        ),
        pdf="results/{database}/figures/fig{n}.pdf",
    log:
        "logs/figures/{database}-fig{n}.log",
    benchmark:
        "logs/benchmarks/figures/{database}-fig{n}.tsv"
    wildcard_constraints:
        n=figure_numbers("strides", "data"),
    group:
        "figures"
    threads: 1
    resources:
        mem_mb=600,
        runtime=5,
    params:
        synthetic=is_synthetic,
    script:
        "../scripts/fig_strides.py"


rule fig_holder_data:
    input:
        h=get_holder_h,
        records="results/{database}/tables/records.tsv",
        subject="results/{database}/tables/figure_subject.tsv",
    output:
        png=report(
            "results/{database}/figures/fig{n}.png",
            caption="../report/fig_holder_data.rst",
            category="2. Figures",
            subcategory="Hölder exponents, data",
            labels=figure_labels,
        ),
        pdf="results/{database}/figures/fig{n}.pdf",
    log:
        "logs/figures/{database}-fig{n}.log",
    benchmark:
        "logs/benchmarks/figures/{database}-fig{n}.tsv"
    wildcard_constraints:
        n=figure_numbers("holder", "data"),
    group:
        "figures"
    threads: 1
    resources:
        mem_mb=600,
        runtime=5,
    params:
        bin_width=config["holder_bin_width"],
        synthetic=is_synthetic,
    script:
        "../scripts/fig_holder_data.py"


rule fig_model_strides:
    input:
        series=get_model_series,
    output:
        png=report(
            "results/{database}/figures/fig{n}{suffix}.png",
            caption="../report/fig_model_strides.rst",
            category="2. Figures",
            subcategory="Model",
            labels=figure_labels,
        ),
        pdf="results/{database}/figures/fig{n}{suffix}.pdf",
    log:
        "logs/figures/{database}-fig{n}{suffix}.log",
    benchmark:
        "logs/benchmarks/figures/{database}-fig{n}{suffix}.tsv"
    wildcard_constraints:
        n=figure_numbers("strides", "model"),
        suffix="|_fitted",
    group:
        "figures"
    threads: 1
    resources:
        mem_mb=600,
        runtime=5,
    params:
        cleaning=CleaningSettings.subset(config),
    script:
        "../scripts/fig_model_strides.py"


rule fig_holder_model:
    input:
        unpack(get_model_holder),
    output:
        png=report(
            "results/{database}/figures/fig{n}{suffix}.png",
            caption="../report/fig_holder_model.rst",
            category="2. Figures",
            subcategory="Model",
            labels=figure_labels,
        ),
        pdf="results/{database}/figures/fig{n}{suffix}.pdf",
    log:
        "logs/figures/{database}-fig{n}{suffix}.log",
    benchmark:
        "logs/benchmarks/figures/{database}-fig{n}{suffix}.tsv"
    wildcard_constraints:
        n=figure_numbers("holder", "model"),
        suffix="|_fitted",
    group:
        "figures"
    threads: 1
    resources:
        mem_mb=600,
        runtime=5,
    params:
        bin_width=config["holder_bin_width"],
    script:
        "../scripts/fig_holder_model.py"


rule fig_checks:
    input:
        summary="results/{database}/tables/holder_summary.tsv",
    output:
        surrogates=report(
            "results/{database}/figures/surrogates.png",
            caption="../report/fig_surrogates.rst",
            category="4. Checks",
            labels={"figure": "multifractality: surrogate widths"},
        ),
        dfa=report(
            "results/{database}/figures/dfa_vs_holder.png",
            caption="../report/fig_dfa.rst",
            category="4. Checks",
            labels={"figure": "DFA vs Hölder h0"},
        ),
    log:
        "logs/figures/{database}-checks.log",
    benchmark:
        "logs/benchmarks/figures/{database}-checks.tsv"
    group:
        "figures"
    threads: 1
    resources:
        mem_mb=500,
        runtime=5,
    params:
        synthetic=is_synthetic,
    script:
        "../scripts/fig_checks.py"


# Databases with a continuous covariate (the children's age): exponents against it.
rule fig_covariate:
    input:
        summary="results/{database}/tables/holder_summary.tsv",
    output:
        figure=report(
            "results/{database}/figures/age.png",
            caption="../report/fig_maturation.rst",
            category="2. Figures",
            labels={"figure": "h0 and DFA vs age"},
        ),
        table="results/{database}/tables/age.tsv",
        trends="results/{database}/tables/age_trends.tsv",
    log:
        "logs/figures/{database}-age.log",
    benchmark:
        "logs/benchmarks/figures/{database}-age.tsv"
    wildcard_constraints:
        database=COVARIATE_DATABASES,
    group:
        "figures"
    threads: 1
    resources:
        mem_mb=600,
        runtime=5,
    params:
        synthetic=is_synthetic,
    script:
        "../scripts/fig_covariate.py"
