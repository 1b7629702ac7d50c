# Stage 6: the paper's Figures 1-10 (which figure shows what: gaitfractal.paper.FIGURES)
# and the check figures, all under results/{database}/figures/.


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
    wildcard_constraints:
        n=figure_numbers("strides", "data"),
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
    wildcard_constraints:
        n=figure_numbers("holder", "data"),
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
    wildcard_constraints:
        n=figure_numbers("strides", "model"),
        suffix="|_fitted",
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
    wildcard_constraints:
        n=figure_numbers("holder", "model"),
        suffix="|_fitted",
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
    params:
        synthetic=is_synthetic,
    script:
        "../scripts/fig_checks.py"


# Databases of one walk per subject: exponents against the preset's covariate (age).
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
    wildcard_constraints:
        database=SINGLE_DATABASES,
    params:
        synthetic=is_synthetic,
    script:
        "../scripts/fig_covariate.py"
