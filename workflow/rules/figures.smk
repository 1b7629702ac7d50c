# Stage 6: the paper's figures and the QC figure.


rule fig_qc:
    input:
        records="results/{database}/tables/records.tsv",
    output:
        png=report(
            "results/{database}/figures/qc.png",
            caption="../report/qc.rst",
            category="Data",
            labels={"figure": "QC"},
        ),
        pdf="results/{database}/figures/qc.pdf",
    log:
        "logs/figures/{database}-qc.log",
    conda:
        "../envs/figures.yaml"
    script:
        "../scripts/fig_qc.py"


rule fig_strides:
    input:
        strides=f"results/{DB}/tables/strides.tsv",
        subject=f"results/{DB}/tables/figure_subject.tsv",
    output:
        png=report(
            "results/figures/fig{n}.png",
            caption="../report/fig_strides.rst",
            category="Figures",
            subcategory="Stride series",
            labels={"figure": "{n}"},
        ),
        pdf="results/figures/fig{n}.pdf",
    log:
        "logs/figures/fig{n}.log",
    wildcard_constraints:
        n="01|02",
    conda:
        "../envs/figures.yaml"
    params:
        metronome=lambda wildcards: wildcards.n == "02",
        synthetic=DB == "synthetic",
    script:
        "../scripts/fig_strides.py"


rule fig_holder_data:
    input:
        h=get_holder_h,
        records=f"results/{DB}/tables/records.tsv",
        subject=f"results/{DB}/tables/figure_subject.tsv",
    output:
        png=report(
            "results/figures/fig{n}.png",
            caption="../report/fig_holder_data.rst",
            category="Figures",
            subcategory="Hölder exponents, data",
            labels={"figure": "{n}"},
        ),
        pdf="results/figures/fig{n}.pdf",
    log:
        "logs/figures/fig{n}.log",
    wildcard_constraints:
        n="03|04|05|06",
    conda:
        "../envs/figures.yaml"
    params:
        metronome=lambda wildcards: wildcards.n in ("05", "06"),
        cohort=lambda wildcards: wildcards.n in ("04", "06"),
        figure=lambda wildcards: int(wildcards.n),
        bin_width=config["holder_bin_width"],
        synthetic=DB == "synthetic",
    script:
        "../scripts/fig_holder_data.py"


rule fig_model_strides:
    input:
        series=get_model_series,
    output:
        png=report(
            "results/figures/fig{n}{suffix}.png",
            caption="../report/fig_model_strides.rst",
            category="Figures",
            subcategory="Model",
            labels={"figure": "{n}{suffix}"},
        ),
        pdf="results/figures/fig{n}{suffix}.pdf",
    log:
        "logs/figures/fig{n}{suffix}.log",
    wildcard_constraints:
        n="07|08",
        suffix="|_fitted",
    conda:
        "../envs/figures.yaml"
    params:
        walk=lambda wildcards: "metronome" if wildcards.n == "08" else "free",
        setting=lambda wildcards: "fitted" if wildcards.suffix else "paper",
    script:
        "../scripts/fig_model_strides.py"


rule fig_holder_model:
    input:
        unpack(get_model_holder),
    output:
        png=report(
            "results/figures/fig{n}{suffix}.png",
            caption="../report/fig_holder_model.rst",
            category="Figures",
            subcategory="Model",
            labels={"figure": "{n}{suffix}"},
        ),
        pdf="results/figures/fig{n}{suffix}.pdf",
    log:
        "logs/figures/fig{n}{suffix}.log",
    wildcard_constraints:
        n="09|10",
        suffix="|_fitted",
    conda:
        "../envs/figures.yaml"
    params:
        walk=lambda wildcards: "metronome" if wildcards.n == "10" else "free",
        figure=lambda wildcards: int(wildcards.n),
        setting=lambda wildcards: "fitted" if wildcards.suffix else "paper",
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
            category="Checks",
            labels={"figure": "multifractality: surrogate widths"},
        ),
        dfa=report(
            "results/{database}/figures/dfa_vs_holder.png",
            caption="../report/fig_dfa.rst",
            category="Checks",
            labels={"figure": "DFA vs Hölder h0"},
        ),
    log:
        "logs/figures/{database}-checks.log",
    conda:
        "../envs/figures.yaml"
    params:
        synthetic=lambda wildcards: wildcards.database == "synthetic",
    script:
        "../scripts/fig_checks.py"


rule fig_maturation:
    input:
        summary="results/gait-maturation-db/tables/holder_summary.tsv",
    output:
        figure=report(
            "results/gait-maturation-db/figures/age.png",
            caption="../report/fig_maturation.rst",
            category="Figures",
            labels={"figure": "children: h0 and DFA vs age"},
        ),
        table="results/gait-maturation-db/tables/age.tsv",
        trends="results/gait-maturation-db/tables/age_trends.tsv",
    log:
        "logs/figures/gait-maturation-db-age.log",
    conda:
        "../envs/figures.yaml"
    script:
        "../scripts/fig_maturation.py"
