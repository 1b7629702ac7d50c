# Any design's conditions (paces and walks, groups, covariate bands; read from the sample
# sheet): per-condition summaries and comparisons over subjects, for every database; for
# the designs outside the paper's, the model fitted per condition and the headline.
# Resources as in the other rules: the summary takes seconds; the fit of three conditions
# of 17 children x ~500 strides was measured in the children's run (docs/method.md §4).


rule groups:
    input:
        summary="results/{database}/tables/holder_summary.tsv",
    output:
        conditions=report(
            "results/{database}/tables/conditions.tsv",
            caption="../report/conditions.rst",
            category="1. Results",
            labels={"table": "statistics per condition"},
        ),
        comparison=report(
            "results/{database}/tables/group_comparison.tsv",
            caption="../report/group_comparison.rst",
            category="1. Results",
            labels={"table": "differences between conditions"},
        ),
        figure=report(
            "results/{database}/figures/groups.png",
            caption="../report/groups.rst",
            category="2. Figures",
            labels={"figure": "statistics per condition"},
        ),
    log:
        "logs/groups/{database}.log",
    benchmark:
        "logs/benchmarks/groups/{database}.tsv"
    group:
        "figures"
    threads: 1
    resources:
        mem_mb=600,
        runtime=5,
    params:
        groups=GroupSettings.subset(config),
        synthetic=is_synthetic,
    script:
        "../scripts/groups.py"


rule fig_fit_groups:
    input:
        fit="results/{database}/tables/fit_parameters.tsv",
    output:
        report(
            "results/{database}/figures/fit_groups.png",
            caption="../report/fit_groups.rst",
            category="3. Fit",
            labels={"figure": "fitted parameters per condition"},
        ),
    log:
        "logs/fit/{database}-fig_fit_groups.log",
    benchmark:
        "logs/benchmarks/fit/{database}-fig_fit_groups.tsv"
    wildcard_constraints:
        database=GROUP_DATABASES,
    group:
        "figures"
    threads: 1
    resources:
        mem_mb=500,
        runtime=5,
    params:
        fit=FitSettings.subset(config),
        covariate=band_covariate,
        synthetic=is_synthetic,
    script:
        "../scripts/fig_fit_groups.py"


rule headline_groups:
    input:
        unpack(get_headline_groups_input),
    output:
        report(
            "results/{database}/tables/headline.md",
            caption="../report/headline_groups.rst",
            category="1. Results",
            labels={"table": "headline summary"},
        ),
    log:
        "logs/report/{database}-headline.log",
    benchmark:
        "logs/benchmarks/report/{database}-headline.tsv"
    wildcard_constraints:
        database=GROUP_DATABASES,
    localrule: True
    threads: 1
    resources:
        mem_mb=500,
        runtime=5,
    params:
        fit=FitSettings.subset(config),
        groups=GroupSettings.subset(config),
        covariate=band_covariate,
        synthetic=is_synthetic,
    script:
        "../scripts/headline_groups.py"
