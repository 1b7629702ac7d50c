"""The headline of a cohort outside the paper's design: its conditions, their differences,
and the model fitted per condition, as Markdown (for the report and docs/results.md).

The verdict on a fitted parameter across conditions (:func:`parameter_verdict`) is
deliberately conservative: a change is claimed only where two conditions' intervals do
not overlap (docs/method.md §4).
"""

from __future__ import annotations

from collections.abc import Sequence
from itertools import combinations

import numpy as np
import pandas as pd

__all__ = ["differences_lines", "fit_section", "groups_markdown", "misfit_line",
           "parameter_verdict"]

_NAMES = {"h0": "Hölder h0", "sigma": "Hölder width σ", "alpha": "DFA α", "cv": "stride CV",
          "mean_s": "mean stride (s)"}
_PARAM_NAMES = {"A": "A (driver amplitude)", "r0n": "r0n (correlation range of the neural "
                "centres)", "C": "C (walker step)"}


def _ci(row, col: str, fmt: str = ".3f") -> str:
    if not np.isfinite(row[f"{col}_low"]):  # one subject: described, no interval
        return f"{row[col]:{fmt}} (no interval)"
    return f"{row[col]:{fmt}} [{row[f'{col}_low']:{fmt}}, {row[f'{col}_high']:{fmt}}]"


def _value(row, param: str) -> str:
    return (f"{getattr(row, param):.3g} [{getattr(row, f'{param}_low'):.3g}, "
            f"{getattr(row, f'{param}_high'):.3g}]")


def parameter_verdict(fits: pd.DataFrame, param: str, *, min_subjects: int = 3,
                      alpha: float = 0.05) -> str:
    """One sentence: does a fitted parameter differ between conditions?

    Conditions whose intervals are disjoint differ; the sentence names the pairs and the
    direction, or says that the data cannot tell. A condition of fewer than
    ``min_subjects`` subjects (column ``n_subjects``), or one the model does not fit
    (``predictive_p`` < ``alpha``: its parameters are not estimates), is not compared,
    and the sentence says so.

    Examples
    --------
    >>> f = pd.DataFrame({"condition": ["young", "old"], "A": [2.0, 6.0],
    ...                   "A_low": [1.5, 4.0], "A_high": [3.0, 9.0]})
    >>> parameter_verdict(f, "A")
    'A: higher in old (6 [4, 9]) than in young (2 [1.5, 3]).'
    >>> f.loc[1, "A_low"] = 2.5
    >>> parameter_verdict(f, "A")
    'A: the data cannot tell the conditions apart (every pair of 95 % intervals overlaps).'
    >>> g = f.rename(columns=lambda c: c.replace("A", "r0_C"))
    >>> parameter_verdict(g, "r0_C").split(":")[0]
    'r0/C'
    >>> parameter_verdict(f.assign(A_low=[1.5, 4.0], n_subjects=[5, 1]), "A")
    'A: not compared: old has fewer than 3 subjects.'
    >>> parameter_verdict(f.assign(A_low=[1.5, 4.0], predictive_p=[0.5, 0.01]), "A")
    'A: not compared: the model does not fit old.'
    """
    none = pd.Series(False, index=fits.index)
    few = fits["n_subjects"] < min_subjects if "n_subjects" in fits.columns else none
    misfit = (fits["predictive_p"] < alpha) & ~few if "predictive_p" in fits.columns else none
    rows = list(fits[~few & ~misfit].itertuples(index=False))
    name = "r0/C" if param == "r0_C" else param  # the table's column, the reader's ratio
    reasons = []
    if few.any():
        reasons.append(f"{', '.join(map(str, fits.loc[few, 'condition']))} has fewer than "
                       f"{min_subjects} subjects")
    if misfit.any():
        reasons.append(f"the model does not fit "
                       f"{', '.join(map(str, fits.loc[misfit, 'condition']))}")
    skipped = "; ".join(reasons)
    if len(rows) < 2:
        return f"{name}: not compared: {skipped}."
    claims = []
    for a, b in combinations(rows, 2):
        va, vb = getattr(a, param), getattr(b, param)
        la, ha = getattr(a, f"{param}_low"), getattr(a, f"{param}_high")
        lb, hb = getattr(b, f"{param}_low"), getattr(b, f"{param}_high")
        if not all(np.isfinite([va, vb, la, ha, lb, hb])):
            continue
        if ha < lb or hb < la:
            hi, lo = (b, a) if vb > va else (a, b)
            claims.append(f"higher in {hi.condition} ({_value(hi, param)}) than in "
                          f"{lo.condition} ({_value(lo, param)})")
    tail = f" ({skipped}: not compared)" if skipped else ""
    if not claims:
        return (f"{name}: the data cannot tell the conditions apart (every pair of 95 % "
                f"intervals overlaps){tail}.")
    return f"{name}: " + "; ".join(claims) + f"{tail}."


def predictive_name(fits: pd.DataFrame) -> str:
    """How a table's predictive p-values are named in a sentence: "posterior predictive
    p", with ", simulated," when column ``predictive`` says every one was simulated at
    posterior draws.

    Examples
    --------
    >>> predictive_name(pd.DataFrame({"predictive": ["simulated"] * 2}))
    'posterior predictive p, simulated,'
    """
    simulated = "predictive" in fits.columns and bool((fits["predictive"] == "simulated").all())
    return "posterior predictive p" + (", simulated," if simulated else "")


def adequacy_line(fits: pd.DataFrame, *, alpha: float = 0.05) -> str:
    """Whether the fitted model reproduces each condition's statistics: the posterior
    predictive p-value (docs/method.md §4.3; "simulated" when column ``predictive`` says
    every one was simulated at posterior draws); conditions below ``alpha`` first.

    Examples
    --------
    >>> f = pd.DataFrame({"condition": ["a", "b"], "predictive_p": [0.4, 0.001]})
    >>> adequacy_line(f).split(": ")[0]
    'The model does not fit b (posterior predictive p = 0.001 < 0.05)'
    """
    if "predictive_p" not in fits.columns:
        return ""
    bad = fits[fits["predictive_p"] < alpha]
    good = fits[~(fits["predictive_p"] < alpha)]
    how = predictive_name(fits)
    fine = ", ".join(f"{r.condition} (p = {r.predictive_p:.2g})" for r in good.itertuples())
    if bad.empty:
        return f"The model fits every condition ({how.rstrip(',')}: {fine})."
    out = ("The model does not fit " + ", ".join(
        f"{r.condition} ({how} = {r.predictive_p:.2g} < {alpha:g})"
        for r in bad.itertuples()) + ": read its fitted parameters as the closest the "
        "model comes, not as estimates.")
    return out + (f" It fits {fine}." if fine else "")


def fit_section(fits: pd.DataFrame, params: Sequence[str], *,
                covariate: str | None = None, alpha: float = 0.05,
                min_subjects: int = 3) -> list[str]:
    """The model's adequacy first (:func:`adequacy_line`), then the fitted parameters per
    condition as a Markdown table, then one verdict per parameter
    (:func:`parameter_verdict`)."""
    head = ["condition", "subjects", "f0 (Hz)"] + (
        [f"median {covariate}"] if covariate else []) + [
        f"{p.replace('_', '/')} [95 % interval]" for p in params] + ["predictive p"]
    lines = [adequacy_line(fits, alpha=alpha), "",
             "| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for _, r in fits.iterrows():
        cells = [str(r.condition), str(int(r.n_subjects)), f"{r.f0:.3f}"]
        if covariate:
            cells.append(f"{r[covariate]:.1f}")
        for p in params:
            edges = str(r.get("at_boundary", "") or "").split(",")
            note = (" (prior edge)" if p in edges else
                    " (prior only)" if bool(r.get(f"{p}_prior_only", False)) else "")
            cells.append(_ci(r, p, ".3g") + note)
        cells.append(f"{r.predictive_p:.2g}" if "predictive_p" in r else "")
        lines.append("| " + " | ".join(cells) + " |")
    lines += ["", misfit_line(fits)]
    if not covariate:
        lines += [""] + [f"- {parameter_verdict(fits, p, min_subjects=min_subjects, alpha=alpha)}"
                         for p in params]
    return lines


def misfit_line(fits: pd.DataFrame) -> str:
    """Per condition, the matched statistic the fitted model misses most (in units of its
    uncertainty, ``|obs - sim| * sqrt(w)``).

    Examples
    --------
    >>> f = pd.DataFrame({"condition": ["a"], "obs_cv": [0.05], "sim_cv": [0.02],
    ...                   "w_cv": [10000.0], "obs_h0": [0.1], "sim_h0": [0.1], "w_h0": [1.0]})
    >>> misfit_line(f).split(": ", 1)[1]
    'a: stride CV 0.050 observed, 0.020 simulated (3.0 uncertainties).'
    """
    stats = [c.removeprefix("obs_") for c in fits.columns if c.startswith("obs_")
             and f"sim_{c.removeprefix('obs_')}" in fits and f"w_{c.removeprefix('obs_')}" in fits]
    if not stats:
        return ""
    parts = []
    for _, r in fits.iterrows():
        z = {s: abs(r[f"obs_{s}"] - r[f"sim_{s}"]) * np.sqrt(r[f"w_{s}"]) for s in stats}
        worst = max(z, key=z.get)
        parts.append(f"{r.condition}: {_NAMES.get(worst, worst)} {r[f'obs_{worst}']:.3f} "
                     f"observed, {r[f'sim_{worst}']:.3f} simulated ({z[worst]:.1f} "
                     "uncertainties)")
    return "Largest misfit of the fitted model per condition: " + "; ".join(parts) + "."


def differences_lines(comparison: pd.DataFrame, *, alpha: float) -> list[str]:
    """The comparisons of conditions as the headline lists them: the count of tests,
    each difference with permutation p < ``alpha`` (its p as the test can state it), the
    pairs not compared and why, and whether the group sizes let any test reach
    ``alpha`` at all.

    Examples
    --------
    >>> c = pd.DataFrame({"condition_a": ["a"] * 2, "condition_b": ["b"] * 2,
    ...                   "stat": ["h0", "cv"], "diff": [0.1, 0.0], "diff_low": [0.0, -1],
    ...                   "diff_high": [0.2, 1], "p_perm": [0.1, 0.9], "p_floor": [0.1, 0.1],
    ...                   "p_text": ["p = 0.1", "p = 0.9"], "compared": [True, True],
    ...                   "note": ["", ""]})
    >>> differences_lines(c, alpha=0.05)[2]
    '- none; with these group sizes no test can reach p < 0.05 (the smallest possible p is 0.1).'
    """
    if comparison.empty:
        return ["", "Differences between conditions: a single condition, none to compare."]
    compared = comparison[comparison["compared"].astype(bool)]
    pairs = comparison[["condition_a", "condition_b"]].drop_duplicates()
    n_stats = comparison["stat"].nunique()
    n_compared = len(compared[["condition_a", "condition_b"]].drop_duplicates())
    lines = ["", f"Differences between conditions with permutation p < {alpha:g}, over "
             f"subjects (of {n_compared} compared pair{'s' * (n_compared != 1)} x {n_stats} "
             f"statistics = {len(compared)} tests; not corrected for multiplicity):"]
    sig = compared[compared["p_perm"] < alpha]
    lines += [f"- {_NAMES.get(r.stat, r.stat)}: {r.condition_b} − {r.condition_a} = "
              f"{r['diff']:+.3f} [{r.diff_low:+.3f}, {r.diff_high:+.3f}]; {r.p_text}"
              for _, r in sig.iterrows()]
    if sig.empty:
        floor = float(compared["p_floor"].min()) if len(compared) else np.nan
        lines.append("- none; with these group sizes no test can reach p < "
                     f"{alpha:g} (the smallest possible p is {floor:.2g})."
                     if np.isfinite(floor) and floor >= alpha else "- none.")
    skipped = comparison[~comparison["compared"].astype(bool)].drop_duplicates(
        ["condition_a", "condition_b"])
    lines += [f"- {r.condition_a} vs {r.condition_b}: {r.note}." for r in skipped.itertuples()]
    if len(pairs) > n_compared == 0:
        lines.append("No pair of conditions has enough subjects to be compared.")
    return lines


def groups_markdown(conditions: pd.DataFrame, comparison: pd.DataFrame,
                    fits: pd.DataFrame | None, records: pd.DataFrame, *, database: str,
                    params: Sequence[str] = ("A",), covariate: str | None = None,
                    alpha: float = 0.05, real: bool = True, min_subjects: int = 3) -> str:
    """Render the results of a groups (or covariate-band) design.

    Parameters
    ----------
    conditions : DataFrame
        conditions.tsv (:func:`~gaitfractal.estimators.condition_summary`).
    comparison : DataFrame
        group_comparison.tsv (:func:`~gaitfractal.estimators.group_differences`).
    fits : DataFrame or None
        The fit's conditions table (fit_parameters.tsv), with ``covariate`` when given.
    records : DataFrame
        records.tsv.
    database : str
    params : sequence of str
        The fitted parameters.
    covariate : str, optional
        The band covariate (its per-condition median is a column of ``fits``).
    alpha : float
        Level at which a difference is listed.
    real : bool
        False for a synthetic cohort (said in the first line).
    min_subjects : int
        A condition with fewer subjects is described, not compared.
    """
    kind = "real data" if real else "synthetic data"
    lines = [f"Data: `{database}` ({kind}), {records.subject.nunique()} subjects in "
             f"{len(conditions)} conditions, {records.n_raw.sum()} strides, "
             f"{records.n_kept.sum()} kept after cleaning.", "",
             "| condition | subjects | " + " | ".join(
                 _NAMES[s] for s in ("h0", "sigma", "alpha", "cv")) + " |",
             "|---|---|---|---|---|---|"]
    for _, r in conditions.iterrows():
        lines.append(f"| {r.condition} | {int(r.n_subjects)} | "
                     + " | ".join(_ci(r, s) for s in ("h0", "sigma", "alpha", "cv")) + " |")
    lines += ["", "Means over subjects, 95 % intervals over subjects (Student's t, n − 1 df; a "
              "condition of one subject has none)."]
    kinds = [c.removeprefix("n_wider_") for c in conditions.columns if c.startswith("n_wider_")]
    if kinds:
        wider = ", ".join(f"{k} {int(conditions[f'n_wider_{k}'].sum())}" for k in kinds)
        lines.append(f"Records whose local-exponent histogram is wider than their monofractal "
                     f"surrogates' (p < 0.05), of {int(conditions.n_records.sum())}: {wider}.")
    lines += differences_lines(comparison, alpha=alpha)
    if fits is not None and len(fits):
        lines += ["", f"The SCPG model fitted per condition ({', '.join(params)}; f0 from "
                  "each condition's mean stride, r0 = r0n at the condition's own pace):", ""]
        lines += fit_section(fits, params, covariate=covariate, min_subjects=min_subjects)
        if covariate:
            said = "; ".join(parameter_verdict(fits, p, min_subjects=min_subjects).rstrip(".")
                             for p in params)
            lines += ["", f"**What the model says changes with {covariate}:** {said} (a "
                      "change is claimed only where two bands' 95 % intervals are disjoint)."]
    return "\n".join(lines) + "\n"
