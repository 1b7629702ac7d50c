"""From per-record multifractality tests to calls and a verdict per condition.

:func:`bh_calls` calls each record multifractal or not, per estimator, before and after
the Benjamini-Hochberg correction across records; :func:`multifractality_table` sets a
design's records beside their tests in one ordered table; :func:`verdict_groups` and
:func:`cohort_verdicts` give the verdict of each condition of the design
(docs/method.md §5).
"""

from __future__ import annotations

from collections.abc import Sequence

import pandas as pd

from gaitfractal.estimators._nulltests import DIRECTION, ESTIMATORS

__all__ = ["bh_calls", "cohort_verdicts", "min_detectable_fraction", "multifractality_table",
           "verdict_groups"]

#: Columns that describe a record (beside a covariate), first in the table.
_META = ("record", "subject", "group", "pace", "metronome", "condition")
#: The statistics, first after the record's columns.
_STATS = ("n_strides", "h0", "c1", "c2", "c2_lo", "c2_hi", "c2_sd", "c3", "delta_h", "sigma")


def bh_calls(table: pd.DataFrame, kinds: Sequence[str], *, alpha: float) -> pd.DataFrame:
    """Per-record calls of each estimator, before and after Benjamini-Hochberg.

    A record is called multifractal by an estimator when its statistic beats every null
    in ``kinds`` (an intersection-union test: its p-value is the largest of the
    per-null p-values). The correction runs across all the records of ``table``.

    Parameters
    ----------
    table : DataFrame
        One row per record with the ``p_<stat>_<kind>`` columns of
        :func:`~gaitfractal.estimators.null_tests`.
    kinds : sequence of str
        The nulls.
    alpha : float
        Level of the raw calls and false-discovery rate of the corrected ones (config
        ``mf_alpha``).

    Returns
    -------
    DataFrame
        ``table`` with, per estimator e (:data:`~gaitfractal.estimators.ESTIMATORS`),
        ``p_<e>`` (the largest p), ``q_<e>`` (BH-adjusted), ``mf_<e>_raw`` (p < alpha)
        and ``mf_<e>`` (q < alpha).

    Examples
    --------
    >>> t = pd.DataFrame({f"p_{s}_phase": [0.01, 0.5, 0.02] for s in DIRECTION})
    >>> bh_calls(t, ["phase"], alpha=0.05)["mf_leaders"].tolist()
    [True, False, True]
    """
    from scipy.stats import false_discovery_control  # here: scipy.stats costs a second

    out = table.copy()
    for est, stat in ESTIMATORS.items():
        p = out[[f"p_{stat}_{k}" for k in kinds]].max(axis=1).to_numpy(dtype=float)
        q = false_discovery_control(p, method="bh") if p.size else p
        out[f"p_{est}"] = p
        out[f"q_{est}"] = q
        out[f"mf_{est}_raw"] = p < alpha
        out[f"mf_{est}"] = q < alpha
    return out


def multifractality_table(records: pd.DataFrame, rows: pd.DataFrame, *, kinds: Sequence[str],
                          alpha: float, covariate: str | None = None) -> pd.DataFrame:
    """The records of a design beside their tests and calls, one ordered table.

    Parameters
    ----------
    records : DataFrame
        The records table (record and its design columns: subject, group, pace,
        metronome, condition, and the ``covariate`` column if any).
    rows : DataFrame
        One row per record of :func:`~gaitfractal.estimators.record_statistics` (with
        ``record``; its own design columns are replaced by those of ``records``).
    kinds, alpha
        As for :func:`bh_calls`.
    covariate : str, optional
        The design's covariate column (e.g. ``age_months``), kept after the design.

    Returns
    -------
    DataFrame
        :func:`bh_calls` of the merged table; columns: the record's, the statistics,
        the z and p of each statistic against each null, the calls, then the rest.
    """
    extra = [covariate] if covariate else []
    meta = [*_META, *extra]
    rows = rows.drop(columns=[c for c in (*_META[1:], "band", "database") if c in rows],
                     errors="ignore")
    table = records[[c for c in meta if c in records]].merge(rows, on="record", how="left",
                                                             validate="1:1")
    table = bh_calls(table, kinds, alpha=alpha)
    first = [c for c in (*_META, *extra, *_STATS) if c in table]
    tests = [f"{zp}_{stat}_{k}" for stat in DIRECTION for k in kinds for zp in ("z", "p")]
    calls = [f"{c}_{e}" for e in ESTIMATORS for c in ("p", "q")] + [
        f"mf_{e}{s}" for e in ESTIMATORS for s in ("_raw", "")]
    rest = [c for c in table.columns if c not in first + tests + calls]
    return table[first + tests + calls + rest]


def verdict_groups(records: pd.DataFrame) -> list[str]:
    """The columns whose values are the design's conditions, for :func:`cohort_verdicts`.

    ``["pace", "metronome"]`` for a design of paces and walks; ``["condition"]`` for
    any other design with several conditions (groups, covariate bands); ``[]`` (one
    verdict over all records) for a single condition.

    Examples
    --------
    >>> verdict_groups(pd.DataFrame({"condition": ["a", "b"], "pace": ["normal"] * 2}))
    ['condition']
    """
    several = records.condition.nunique() > 1
    if several and set(records.pace) != {"normal"}:
        return ["pace", "metronome"]
    return ["condition"] if several else []


def cohort_verdicts(table: pd.DataFrame, groups: Sequence[str],
                    order: Sequence[str] | None = None) -> pd.DataFrame:
    """Per condition, the fraction of records each estimator calls multifractal.

    Parameters
    ----------
    table : DataFrame
        :func:`bh_calls` output (with the c2 interval columns ``c2_hi``).
    groups : sequence of str
        Condition columns (e.g. pace, metronome; :func:`verdict_groups`); empty: one row
        for all records.
    order : sequence of str, optional
        With ``groups == ["condition"]``, the conditions in the design's order (groups
        as in the sample sheet, bands by age; e.g. the records table's ``condition`` in
        order of appearance); the rows follow it. Otherwise rows are sorted by
        ``groups``.

    Returns
    -------
    DataFrame
        One row per condition: n, for each estimator ``frac_<e>_raw`` and ``frac_<e>``
        (before / after BH), ``frac_c2_ci`` (c2's own interval below 0), ``agree_raw``
        and ``agree`` (fraction of records on which the three estimators' calls agree),
        and the verdict ``verdict`` ("multifractal" when a majority of records is called
        so by all three estimators after correction, "not detected" when no estimator
        calls a majority (the check's power is limited: see
        :func:`min_detectable_fraction`), else "estimators disagree").

    Examples
    --------
    >>> t = pd.DataFrame({"pace": ["a", "a"], "c2_hi": [-0.01, 0.02],
    ...                   **{f"mf_{e}{s}": [False, False] for e in ESTIMATORS
    ...                      for s in ("", "_raw")}})
    >>> cohort_verdicts(t, ["pace"])[["pace", "n", "frac_c2_ci", "verdict"]].values.tolist()
    [['a', 2, 0.5, 'not detected']]
    """
    keys = list(groups)
    grouped = table.groupby(keys, sort=True) if keys else [((), table)]
    rows = []
    for key, grp in grouped:
        key = key if isinstance(key, tuple) else (key,)
        row = dict(zip(keys, key, strict=True))
        row["n"] = len(grp)
        for suffix in ("_raw", ""):
            calls = grp[[f"mf_{e}{suffix}" for e in ESTIMATORS]].to_numpy(dtype=bool)
            for i, est in enumerate(ESTIMATORS):
                row[f"frac_{est}{suffix}"] = float(calls[:, i].mean())
            row[f"agree{suffix}"] = float((calls.all(axis=1) | ~calls.any(axis=1)).mean())
        row["frac_c2_ci"] = float((grp["c2_hi"] < 0).mean())
        fracs = [row[f"frac_{e}"] for e in ESTIMATORS]
        all3 = float(grp[[f"mf_{e}" for e in ESTIMATORS]].all(axis=1).mean())
        row["verdict"] = ("multifractal" if all3 > 0.5 else "not detected"
                          if max(fracs) <= 0.5 else "estimators disagree")
        rows.append(row)
    verdicts = pd.DataFrame(rows)
    if keys == ["condition"] and order is not None:
        present = set(verdicts.condition)
        ordered = [c for c in dict.fromkeys(order) if c in present]
        verdicts = verdicts.set_index("condition").loc[ordered].reset_index()
    return verdicts


def min_detectable_fraction(n_surrogates: int, alpha: float) -> float:
    """The smallest fraction of records Benjamini-Hochberg at FDR ``alpha`` can call when
    the p-values come from ``n_surrogates`` surrogates: the smallest p is
    1 / (n_surrogates + 1), and the k-th smallest of m p-values is called only when it is
    at most alpha k / m, so at least that fraction of the records must sit at the floor.

    Examples
    --------
    >>> round(min_detectable_fraction(50, 0.05), 3), min_detectable_fraction(199, 0.05)
    (0.392, 0.1)
    """
    return min(1.0, 1.0 / ((n_surrogates + 1) * alpha))
