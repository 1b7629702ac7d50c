"""Conditions of any design compared: per-condition summaries and group differences.

The per-record statistics (Hölder h0 and sigma, DFA alpha, CV, mean stride, and the
surrogate tests) are summarised per condition of the design (a pace and walk type, a group,
or a covariate band). Subjects, not records, are the unit: a subject's records in one
condition are averaged first; intervals use Student's t over subjects, and two conditions
are compared by permutation over subjects, paired where the subjects are the same
(docs/method.md §2).

Examples
--------
>>> t = pd.DataFrame({"condition": ["a"] * 4 + ["b"] * 4, "subject": list("12345678"),
...                   "h0": [0.1, 0.2, 0.3, 0.2, 0.0, -0.1, 0.1, 0.0]})
>>> s = condition_summary(t, ("h0",), ci=0.95, alpha=0.05)
>>> s[["condition", "n_subjects", "h0"]].to_string(index=False)
'condition  n_subjects  h0\\n        a           4 0.2\\n        b           4 0.0'
"""

from __future__ import annotations

from collections.abc import Sequence
from itertools import combinations

import numpy as np
import pandas as pd

from gaitfractal._validation import check_fraction, check_int, check_rng
from gaitfractal.estimators.stats import (
    permutation_test,
    sign_flip_test,
    t_interval,
    welch_interval,
)

__all__ = ["GROUP_STATS", "condition_summary", "group_differences", "subject_means"]

#: Statistics summarised per condition (columns of the Hölder summary table).
GROUP_STATS = ("h0", "sigma", "alpha", "cv", "mean_s")


def subject_means(table: pd.DataFrame, stats: Sequence[str], *, by: str = "condition"
                  ) -> pd.DataFrame:
    """One row per (condition, subject): the mean of the subject's records there.

    The other columns of ``table`` that are constant within a condition (group, band,
    pace, metronome) are kept.
    """
    missing = [c for c in (by, "subject", *stats) if c not in table.columns]
    if missing:
        raise ValueError(f"the table lacks columns {missing}")
    order = list(dict.fromkeys(table[by]))
    keep = [c for c in ("group", "band", "pace", "metronome") if c in table.columns and c != by
            and (table.groupby(by)[c].nunique() <= 1).all()]
    agg = {**{s: (s, "mean") for s in stats}, **{c: (c, "first") for c in keep}}
    out = table.groupby([by, "subject"], sort=False).agg(**agg).reset_index()
    out[by] = pd.Categorical(out[by], categories=order)
    return out.sort_values([by], kind="stable").assign(**{by: lambda d: d[by].astype(str)})


def condition_summary(table: pd.DataFrame, stats: Sequence[str] = GROUP_STATS, *,
                      by: str = "condition", ci: float, alpha: float) -> pd.DataFrame:
    """Per condition: subject means of each statistic with Student's t intervals.

    Parameters
    ----------
    table : DataFrame
        One row per record: ``by``, subject, the ``stats`` columns and optionally the
        surrogate tests ``p_<kind>`` of :func:`~gaitfractal.estimators.surrogate_summary`.
    stats : sequence of str
    by : str
        The column naming each record's condition.
    ci : float
        Level of the intervals (config ``groups_ci``): mean over subjects +- t(n - 1)
        standard errors (a condition of one subject has none).
    alpha : float
        Level of the per-record surrogate tests counted in ``n_wider_<kind>`` (config
        ``groups_alpha``).

    Returns
    -------
    DataFrame
        One row per condition in order of appearance: the condition's constant columns
        (group, band, pace, metronome), n_subjects, n_records, then per statistic
        ``<stat>``, ``<stat>_low``, ``<stat>_high``; per surrogate kind, the number of
        records whose histogram is wider than the kind's surrogates (``p < alpha``).
    """
    ci = check_fraction("ci", ci)
    per_subject = subject_means(table, stats, by=by)
    kinds = [c.removeprefix("p_") for c in table.columns if c.startswith("p_")]
    rows = []
    for cond, grp in per_subject.groupby(by, sort=False):
        recs = table[table[by] == cond]
        row = {by: cond, **{c: grp[c].iloc[0] for c in ("group", "band", "pace", "metronome")
                           if c in grp.columns},
               "n_subjects": int(len(grp)), "n_records": int(len(recs))}
        for s in stats:
            row[s], row[f"{s}_low"], row[f"{s}_high"] = t_interval(grp[s], ci)
        for k in kinds:
            row[f"n_wider_{k}"] = int((recs[f"p_{k}"] < alpha).sum())
        rows.append(row)
    return pd.DataFrame(rows)


def group_differences(table: pd.DataFrame, stats: Sequence[str] = GROUP_STATS, *,
                      by: str = "condition", n_perm: int, ci: float,
                      rng: np.random.Generator, min_subjects: int = 3) -> pd.DataFrame:
    """Every pair of conditions: difference of subject means, its interval and a
    permutation test over subjects.

    Two conditions of the same subjects (a within-subject design, e.g. paces) are paired:
    the per-subject differences get a t interval (n - 1 df) and a sign-flip test
    (:func:`~gaitfractal.estimators.stats.sign_flip_test`). Otherwise the groups are
    different people: a Welch interval and a permutation of the subjects' group labels
    (:func:`~gaitfractal.estimators.stats.permutation_test`); subjects that appear in
    both but not all are then treated as independent, and ``note`` says so. Each test is
    exact when at most ``n_perm`` arrangements exist. A pair with a condition of fewer
    than ``min_subjects`` subjects is not compared (``compared`` False; NaN interval
    and p).

    Returns
    -------
    DataFrame
        One row per (pair, statistic): condition_a, condition_b, stat, mean_a, mean_b,
        diff (b - a), diff_low, diff_high, p_perm, p_floor (the smallest p the test can
        give), p_exact, p_text (as printed, e.g. "p < 0.0001 (...)"), paired, compared,
        note, n_a, n_b.

    Examples
    --------
    >>> t = pd.DataFrame({"condition": ["a"] * 5 + ["b"] * 5, "subject": list("abcdefghij"),
    ...                   "h0": [0.1, 0.2, 0.3, 0.2, 0.15, -0.1, 0.0, -0.05, 0.05, -0.1]})
    >>> d = group_differences(t, ("h0",), n_perm=999, ci=0.95, rng=np.random.default_rng(1))
    >>> round(float(d["diff"].iloc[0]), 3), bool(d["diff_high"].iloc[0] < 0)
    (-0.23, True)
    >>> print(d["p_text"].iloc[0])
    p = 0.0079, exact over 252 arrangements (the smallest possible p)
    """
    rng = check_rng(rng)
    n_perm = check_int("n_perm", n_perm, minimum=1)
    min_subjects = check_int("min_subjects", min_subjects, minimum=1)
    ci = check_fraction("ci", ci)
    per_subject = subject_means(table, stats, by=by)
    conds = list(dict.fromkeys(per_subject[by]))
    rows = []
    for a, b in combinations(conds, 2):
        ga = per_subject[per_subject[by] == a].set_index("subject")
        gb = per_subject[per_subject[by] == b].set_index("subject")
        shared = ga.index.intersection(gb.index)
        paired = len(shared) == len(ga) == len(gb)
        few = [c for c, g in ((a, ga), (b, gb)) if len(g) < min_subjects]
        note = ""
        if few:
            note = (f"not compared: {', '.join(few)} has fewer than {min_subjects} subjects "
                    f"({len(ga)} and {len(gb)})")
        elif len(shared) and not paired:
            note = (f"{len(shared)} subjects in both conditions, treated as independent "
                    "(the pair is not fully paired)")
        for s in stats:
            va, vb = ga[s].astype(float), gb[s].astype(float)
            row = {"condition_a": a, "condition_b": b, "stat": s,
                   "mean_a": float(va.mean()), "mean_b": float(vb.mean()),
                   "diff": float(vb.mean() - va.mean()), "diff_low": np.nan,
                   "diff_high": np.nan, "p_perm": np.nan, "p_floor": np.nan,
                   "p_exact": False, "p_text": "", "paired": paired, "compared": not few,
                   "note": note, "n_a": int(len(ga)), "n_b": int(len(gb))}
            if not few:
                if paired:
                    d = (vb.loc[shared] - va.loc[shared]).to_numpy()
                    row["diff"], row["diff_low"], row["diff_high"] = t_interval(d, ci)
                    test = sign_flip_test(d, n_perm=n_perm, rng=rng)
                else:
                    row["diff"], row["diff_low"], row["diff_high"] = welch_interval(
                        va.to_numpy(), vb.to_numpy(), ci)
                    test = permutation_test(va.to_numpy(), vb.to_numpy(), n_perm=n_perm,
                                            rng=rng)
                row.update(p_perm=float(test.p), p_floor=float(test.floor),
                           p_exact=bool(test.exact), p_text=test.text())
            rows.append(row)
    return pd.DataFrame(rows)
