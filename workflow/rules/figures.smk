# Stage 6: the paper's figures and the QC figure.


rule fig_qc:
    input:
        records="results/{database}/tables/records.tsv",
    output:
        png="results/{database}/figures/qc.png",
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
    wildcard_constraints:
        n="01|02",
    log:
        "logs/figures/fig{n}.log",
    params:
        metronome=lambda wildcards: wildcards.n == "02",
        synthetic=DB == "synthetic",
    conda:
        "../envs/figures.yaml"
    script:
        "../scripts/fig_strides.py"
