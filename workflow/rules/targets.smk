# The final targets: what a run of the configured database builds (rule all), and the
# outputs of the optional targets chosen by name (multifractality).
from gaitfractal.paper import FIGURES


def final_output(database):
    """Every target of one database's run."""
    res = f"results/{database}"
    out = [
        f"{res}/tables/strides.tsv",
        f"{res}/tables/records.tsv",
        f"{res}/tables/qc.md",
        f"{res}/config_used.yaml",
        f"{res}/figures/qc.png",
        f"{res}/figures/qc.pdf",
        f"{res}/tables/holder_summary.tsv",
        f"{res}/figures/surrogates.png",
        f"{res}/figures/dfa_vs_holder.png",
        f"{res}/tables/headline.md",
        f"{res}/tables/fit_parameters.tsv",
        f"{res}/figures/engine_fit.png",
        f"{res}/figures/engine_pairs.png",
        "results/model/estimator_fgn.tsv",
        "results/model/figures/estimator_fgn.png",
        "results/model/estimator_fgn.md",
    ]
    out += [
        f"{res}/samples.tsv",
        f"{res}/tables/conditions.tsv",
        f"{res}/tables/group_comparison.tsv",
        f"{res}/figures/groups.png",
    ]
    if design_of(database) == "pace":
        names = [f.name for f in FIGURES.values()]
        names += [f"{f.name}_fitted" for f in FIGURES.values() if f.source == "model"]
        out += expand(
            "{res}/figures/{name}.{ext}", res=res, name=names, ext=["png", "pdf"]
        )
        out += [
            f"{res}/tables/fit_parameters.tsv",
            f"{res}/tables/reproduction.tsv",
            f"{res}/figures/fit_diagnostics.png",
            "results/model/paper_model_fit.tsv",
            "results/model/paper_model.md",
            "results/model/lyapunov.tsv",
            "results/model/figures/lyapunov.png",
            "results/model/lyapunov.md",
        ]
        if config["fit_shared"]:
            out += [
                f"{res}/tables/fit_shared.tsv",
                f"{res}/tables/fit_shared.md",
                f"{res}/figures/fit_shared.png",
            ]
    else:
        out += [
            f"{res}/tables/fit_parameters.tsv",
            f"{res}/tables/fit_subjects.tsv",
            f"{res}/figures/fit_groups.png",
        ]
        if database in COVARIATE_DATABASES.split("|"):
            out += [f"{res}/figures/age.png", f"{res}/tables/age_trends.tsv"]
    return out


def get_final_output(wildcards):
    return final_output(config["database"])


def multifractal_output(database):
    """The outputs of the multifractality check of one database (target multifractality)."""
    res = f"results/{database}"
    return [
        f"{res}/tables/multifractality.tsv",
        f"{res}/tables/multifractality.md",
        f"{res}/figures/multifractality.png",
        "results/model/c2_coverage.md",
    ]
