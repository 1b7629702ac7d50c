"""Conditions of any design compared: per-condition summaries and group differences.

The per-record statistics (Hölder h0 and sigma, DFA alpha, CV, mean stride, and the
surrogate tests) are summarised per condition of the design (a pace and walk type, a group,
or a covariate band). Subjects, not records, are the unit: a subject's records in one
condition are averaged first, and the bootstrap resamples subjects (docs/method.md §2).

Examples
--------
>>> t = pd.DataFrame({"condition": ["a"] * 4 + ["b"] * 4, "subject": list("12345678"),
...                   "h0": [0.1, 0.2, 0.3, 0.2, 0.0, -0.1, 0.1, 0.0]})
>>> s = condition_summary(t, ("h0",), n_boot=200, ci=0.95, rng=np.random.default_rng(0),
...                       alpha=0.05)
>>> s[["condition", "n_subjects", "h0"]].to_string(index=False)
'condition  n_subjects  h0\\n        a           4 0.2\\n        b           4 0.0'
"""

from __future__ import annotations

from collections.abc import Sequence
from itertools import combinations

import numpy as np
import pandas as pd

from gaitfractal._validation import check_fraction, check_int, check_rng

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


def _boot_means(values: np.ndarray, n_boot: int, rng: np.random.Generator) -> np.ndarray:
    idx = rng.integers(0, values.size, size=(n_boot, values.size))
    return values[idx].mean(axis=1)


def condition_summary(table: pd.DataFrame, stats: Sequence[str] = GROUP_STATS, *,
                      by: str = "condition", n_boot: int, ci: float,
                      rng: np.random.Generator, alpha: float) -> pd.DataFrame:
    """Per condition: subject means of each statistic with bootstrap intervals.

    Parameters
    ----------
    table : DataFrame
        One row per record: ``by``, subject, the ``stats`` columns and optionally the
        surrogate tests ``p_<kind>`` of :func:`~gaitfractal.estimators.surrogate_summary`.
    stats : sequence of str
    by : str
        The column naming each record's condition.
    n_boot : int
        Bootstrap replicates over subjects (within each condition; config
        ``groups_n_boot``).
    ci : float
        Level of the percentile intervals (config ``groups_ci``).
    rng : numpy.random.Generator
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
    rng = check_rng(rng)
    n_boot = check_int("n_boot", n_boot, minimum=2)
    ci = check_fraction("ci", ci)
    per_subject = subject_means(table, stats, by=by)
    kinds = [c.removeprefix("p_") for c in table.columns if c.startswith("p_")]
    q = ((1 - ci) / 2, (1 + ci) / 2)
    rows = []
    for cond, grp in per_subject.groupby(by, sort=False):
        recs = table[table[by] == cond]
        row = {by: cond, **{c: grp[c].iloc[0] for c in ("group", "band", "pace", "metronome")
                           if c in grp.columns},
               "n_subjects": int(len(grp)), "n_records": int(len(recs))}
        for s in stats:
            v = grp[s].to_numpy(dtype=float)
            v = v[np.isfinite(v)]
            boot = _boot_means(v, n_boot, rng) if v.size > 1 else np.full(2, np.nan)
            row[s] = float(v.mean()) if v.size else float("nan")
            row[f"{s}_low"], row[f"{s}_high"] = (float(x) for x in np.quantile(boot, q))
        for k in kinds:
            row[f"n_wider_{k}"] = int((recs[f"p_{k}"] < alpha).sum())
        rows.append(row)
    return pd.DataFrame(rows)


def group_differences(table: pd.DataFrame, stats: Sequence[str] = GROUP_STATS, *,
                      by: str = "condition", n_boot: int, ci: float,
                      rng: np.random.Generator) -> pd.DataFrame:
    """Every pair of conditions: difference of subject means, with a bootstrap interval.

    Subjects are resampled independently within each condition (the groups are different
    people). A subject that appears in both conditions of a pair (a within-subject design,
    e.g. paces) is resampled jointly instead, so the paired difference keeps its
    correlation. ``p_boot`` is the two-sided bootstrap p-value of a zero difference
    (twice the smaller tail fraction, at least 1 / n_boot).

    Returns
    -------
    DataFrame
        One row per (pair, statistic): condition_a, condition_b, stat, mean_a, mean_b,
        diff (b - a), diff_low, diff_high, p_boot, paired (bool), n_a, n_b.

    Examples
    --------
    >>> t = pd.DataFrame({"condition": ["a"] * 5 + ["b"] * 5, "subject": list("abcdefghij"),
    ...                   "h0": [0.1, 0.2, 0.3, 0.2, 0.15, -0.1, 0.0, -0.05, 0.05, -0.1]})
    >>> d = group_differences(t, ("h0",), n_boot=500, ci=0.95, rng=np.random.default_rng(1))
    >>> round(float(d["diff"].iloc[0]), 3), bool(d["diff_high"].iloc[0] < 0)
    (-0.23, True)
    """
    rng = check_rng(rng)
    n_boot = check_int("n_boot", n_boot, minimum=2)
    ci = check_fraction("ci", ci)
    per_subject = subject_means(table, stats, by=by)
    conds = list(dict.fromkeys(per_subject[by]))
    q = ((1 - ci) / 2, (1 + ci) / 2)
    rows = []
    for a, b in combinations(conds, 2):
        ga = per_subject[per_subject[by] == a].set_index("subject")
        gb = per_subject[per_subject[by] == b].set_index("subject")
        shared = ga.index.intersection(gb.index)
        paired = len(shared) == len(ga) == len(gb)
        for s in stats:
            va, vb = ga[s].astype(float), gb[s].astype(float)
            if paired:
                d = (vb.loc[shared] - va.loc[shared]).to_numpy()
                d = d[np.isfinite(d)]
                boot = _boot_means(d, n_boot, rng)
                diff = float(d.mean())
            else:
                xa, xb = va.to_numpy(), vb.to_numpy()
                xa, xb = xa[np.isfinite(xa)], xb[np.isfinite(xb)]
                boot = _boot_means(xb, n_boot, rng) - _boot_means(xa, n_boot, rng)
                diff = float(xb.mean() - xa.mean())
            tail = min((boot <= 0).mean(), (boot >= 0).mean())
            lo, hi = np.quantile(boot, q)
            rows.append({"condition_a": a, "condition_b": b, "stat": s,
                         "mean_a": float(va.mean()), "mean_b": float(vb.mean()), "diff": diff,
                         "diff_low": float(lo), "diff_high": float(hi),
                         "p_boot": float(max(2 * tail, 1 / n_boot)), "paired": paired,
                         "n_a": int(len(ga)), "n_b": int(len(gb))})
    return pd.DataFrame(rows)
