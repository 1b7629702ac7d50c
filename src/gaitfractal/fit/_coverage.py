"""Coverage and bias of the fit's intervals over calibration cohorts, and the widening rule.

The rows are those of :func:`~gaitfractal.fit.calibration_cohort`, one per (cohort k,
condition). :func:`coverage` aggregates them per condition (coverage with a Wilson
interval, bias, width); :func:`estimate_inflation` and :func:`calibration_table`
implement the widening rule: a factor on the log-A half-width, estimated on the even
cohorts and scored on the odd ones (:func:`split_of`); :func:`verdict` says whether every
condition's coverage lies in the band. Arithmetic on tables only: no cohort is drawn
here, so scoring does not load the data readers or the model.

Targets
-------
``condition``
    ``A_condition``, the cohort-level A the synthetic subjects are jittered around (the
    median, and geometric mean, of the log-normal subject factor): the parameter the
    fit's bootstrap over subjects is meant to cover.
``gmean``
    The geometric mean of the cohort's realised subject A (the realised analogue of
    ``condition``; the fit matches statistics that are close to linear in log A).
``mean``
    Their arithmetic mean, as :func:`~gaitfractal.fit.cohort_tables` reports
    ``A_true_subject_mean``; it exceeds the geometric mean by about
    ``exp(jitter_A**2 / 2)``, a bias of the target rather than of the fit.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pandas as pd
from scipy.stats import norm

from gaitfractal._validation import check_int
from gaitfractal.fit._curve import inflate_interval

__all__ = ["CALIBRATION_TARGETS", "calibration_table", "coverage", "estimate_inflation",
           "split_of", "verdict", "wilson_interval"]

#: Coverage targets -> the truth column of a calibration row.
CALIBRATION_TARGETS: dict[str, str] = {"condition": "A_condition",
                                       "gmean": "A_subject_gmean", "mean": "A_subject_mean"}


def split_of(k: int) -> str:
    """The half of the calibration cohort k belongs to: ``estimate`` (even k) or ``score``.

    The widening factor is estimated on the even cohorts only and its coverage is
    reported on the odd ones, so that it is never scored on the cohorts it was fitted to.

    Examples
    --------
    >>> [split_of(k) for k in range(3)]
    ['estimate', 'score', 'estimate']
    """
    return "estimate" if check_int("k", k, minimum=0) % 2 == 0 else "score"


def wilson_interval(successes: int, n: int, level: float = 0.95) -> tuple[float, float]:
    """Wilson score interval of a binomial proportion.

    Examples
    --------
    >>> lo, hi = wilson_interval(45, 50)
    >>> round(lo, 4), round(hi, 4)
    (0.7864, 0.9565)
    >>> wilson_interval(0, 0)
    (nan, nan)
    """
    n = check_int("n", n, minimum=0)
    successes = check_int("successes", successes, minimum=0)
    if successes > n:
        raise ValueError(f"successes ({successes}) exceeds n ({n})")
    if not 0 < level < 1:
        raise ValueError(f"level must lie in (0, 1), got {level!r}")
    if n == 0:
        return float("nan"), float("nan")
    z = float(norm.ppf((1 + level) / 2))
    p = successes / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z / (1 + z * z / n) * np.sqrt(p * (1 - p) / n + z * z / (4 * n * n))
    return float(max(0.0, centre - half)), float(min(1.0, centre + half))


def _check_rows(rows: pd.DataFrame, target: str) -> pd.DataFrame:
    if target not in CALIBRATION_TARGETS:
        raise ValueError(f"unknown target {target!r}; choose from {sorted(CALIBRATION_TARGETS)}")
    if not isinstance(rows, pd.DataFrame) or rows.empty:
        raise ValueError("rows must be a non-empty DataFrame of calibration rows "
                         "(calibration_cohort)")
    need = {"k", "condition", "A_hat", "A_low", "A_high", CALIBRATION_TARGETS[target]}
    missing = sorted(need - set(rows.columns))
    if missing:
        raise ValueError(f"calibration rows lack columns {missing}")
    if rows.duplicated(["k", "condition"]).any():
        raise ValueError("calibration rows have duplicate (k, condition) rows")
    return rows


def _needed(rows: pd.DataFrame, target: str) -> np.ndarray:
    """Per row: the smallest factor on the log half-width whose interval covers the target."""
    lo, hi = np.log(rows["A_low"].to_numpy(float)), np.log(rows["A_high"].to_numpy(float))
    centre, half = (lo + hi) / 2, (hi - lo) / 2
    dist = np.abs(np.log(rows[CALIBRATION_TARGETS[target]].to_numpy(float)) - centre)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(half > 0, dist / half, np.where(dist == 0, 0.0, np.inf))


def coverage(rows: pd.DataFrame, *, target: str = "condition", factor: float = 1.0,
             level: float = 0.95) -> pd.DataFrame:
    """Coverage and bias per condition of calibration rows.

    Parameters
    ----------
    rows : DataFrame
        Calibration rows (:func:`calibration_cohort`), one per (k, condition).
    target : {"condition", "gmean", "mean"}
        What the intervals should cover (:data:`CALIBRATION_TARGETS`).
    factor : float, default 1
        Inflation of the intervals' log half-width (:func:`inflate_interval`); 1 scores
        the intervals as fitted.
    level : float, default 0.95
        Level of the Wilson interval of the coverage.

    Returns
    -------
    DataFrame
        One row per condition (the rows' order): condition, target, factor, n, covered,
        coverage, coverage_low, coverage_high, mean_log_bias and median_log_bias
        (ln A_hat - ln target), rel_bias (mean of A_hat / target, minus 1), width
        (median of A_high / A_low after inflation) and factor_needed (the ``level``
        quantile over cohorts of the factor each one needs to be covered).

    Examples
    --------
    >>> rows = pd.DataFrame({"k": [0, 1, 2, 3], "condition": "slow-free",
    ...                      "A_hat": [2.0, 2.0, 3.0, 1.0], "A_low": [1.0, 1.5, 2.5, 0.5],
    ...                      "A_high": [4.0, 2.5, 4.0, 2.0], "A_condition": 2.0})
    >>> c = coverage(rows).iloc[0]
    >>> int(c.n), int(c.covered), float(c.coverage)
    (4, 3, 0.75)
    >>> float(coverage(rows, factor=2.0).coverage.iloc[0])
    1.0
    """
    rows = _check_rows(rows, target)
    if not (np.isfinite(factor) and factor > 0):
        raise ValueError(f"factor must be a finite number > 0, got {factor!r}")
    need = _needed(rows, target)
    out = []
    for cond in pd.unique(rows["condition"]):
        sel = (rows["condition"] == cond).to_numpy()
        r = rows[sel]
        covered = int(np.sum(need[sel] <= factor * (1 + 1e-12)))
        n = int(sel.sum())
        truth = r[CALIBRATION_TARGETS[target]].to_numpy(float)
        a = r["A_hat"].to_numpy(float)
        err = np.log(a / truth)
        lo, hi = zip(*(inflate_interval(float(x), float(y), float(factor))
                       for x, y in zip(r["A_low"], r["A_high"], strict=True)), strict=True)
        lo95, hi95 = wilson_interval(covered, n, level)
        out.append({"condition": cond, "target": target, "factor": float(factor), "n": n,
                    "covered": covered, "coverage": covered / n, "coverage_low": lo95,
                    "coverage_high": hi95, "mean_log_bias": float(err.mean()),
                    "median_log_bias": float(np.median(err)),
                    "rel_bias": float(np.mean(a / truth) - 1),
                    "width": float(np.median(np.array(hi) / np.array(lo))),
                    "factor_needed": float(np.quantile(need[sel], level))})
    return pd.DataFrame(out)


def estimate_inflation(rows: pd.DataFrame, *, target: str = "condition",
                       level: float = 0.95) -> float:
    """The widening factor estimated on the ``estimate`` half (even k) of the cohorts.

    The smallest factor f >= 1 on the log half-width such that a fraction >= ``level``
    of the estimation rows, pooled over conditions, is covered: the
    ``ceil(level * n)``-th smallest of the factors the rows need, or 1 if that is
    smaller. A single number, since ``fit_ci_inflation`` is one key for every condition.

    Examples
    --------
    >>> rows = pd.DataFrame({"k": [0, 1, 2, 4], "condition": "slow-free",
    ...                      "A_hat": 2.0, "A_low": 1.0, "A_high": 4.0,
    ...                      "A_condition": [2.0, 8.0, 4.0, 5.6568542]})
    >>> round(estimate_inflation(rows, level=0.9), 4)
    1.5
    """
    rows = _check_rows(rows, target)
    if not 0 < level < 1:
        raise ValueError(f"level must lie in (0, 1), got {level!r}")
    est = rows[[split_of(int(k)) == "estimate" for k in rows["k"]]]
    if est.empty:
        raise ValueError("no calibration rows of the estimation half (even k)")
    need = np.sort(_needed(est, target))
    f = float(need[int(np.ceil(level * need.size)) - 1])
    if not np.isfinite(f):
        raise ValueError("the estimation half needs an infinite factor (zero-width "
                         "intervals); the fit's bootstrap is degenerate")
    return max(1.0, f)


def calibration_table(rows: pd.DataFrame, *, factor: float = 1.0,
                      targets: Sequence[str] = ("condition", "gmean", "mean"),
                      level: float = 0.95) -> pd.DataFrame:
    """The coverage table of the calibration: raw intervals, and the widened ones.

    Per target: :func:`coverage` of the intervals as fitted (``intervals = "raw"``, on all
    cohorts); and, when ``factor != 1``, of the intervals widened by ``factor``
    (``"inflated"``), on the ``score`` half (odd k) only, since the factor is estimated
    on the other half (:func:`estimate_inflation`).

    Examples
    --------
    >>> rows = pd.DataFrame({"k": [0, 1], "condition": "slow-free", "A_hat": 2.0,
    ...                      "A_low": 1.0, "A_high": 4.0, "A_condition": [2.0, 8.0],
    ...                      "A_subject_gmean": 2.0, "A_subject_mean": 2.1})
    >>> t = calibration_table(rows, factor=3.0, targets=("condition",))
    >>> t[["intervals", "cohorts", "n", "coverage"]].values.tolist()
    [['raw', 'all', 2, 0.5], ['inflated', 'score', 1, 1.0]]
    """
    parts = []
    for target in targets:
        parts.append(coverage(rows, target=target, level=level).assign(
            intervals="raw", cohorts="all"))
        if factor != 1:
            score = rows[[split_of(int(k)) == "score" for k in rows["k"]]]
            if score.empty:
                raise ValueError("no calibration rows of the scoring half (odd k)")
            parts.append(coverage(score, target=target, factor=factor, level=level).assign(
                intervals="inflated", cohorts="score"))
    out = pd.concat(parts, ignore_index=True)
    first = ["condition", "target", "intervals", "cohorts"]
    return out[first + [c for c in out.columns if c not in first]]


def verdict(table: pd.DataFrame, *, band: tuple[float, float], target: str = "condition",
            intervals: str | None = None) -> bool:
    """Whether every condition's coverage of ``target`` lies in ``band``.

    ``band`` is the acceptable coverage (config ``calibration_band_min``, ``_max``).

    ``intervals`` picks the rows scored (``"raw"`` or ``"inflated"``); default the
    inflated ones when the table has them, else the raw ones.

    Examples
    --------
    >>> t = pd.DataFrame({"target": "condition", "intervals": "raw",
    ...                   "coverage": [0.92, 0.98]})
    >>> verdict(t, band=(0.90, 0.99)), verdict(t, band=(0.95, 0.99))
    (True, False)
    """
    lo, hi = band
    if not 0 < lo < hi <= 1:
        raise ValueError(f"band must satisfy 0 < low < high <= 1, got {band!r}")
    if intervals is None:
        intervals = "inflated" if (table["intervals"] == "inflated").any() else "raw"
    sel = table[(table["target"] == target) & (table["intervals"] == intervals)]
    if sel.empty:
        raise ValueError(f"no {intervals!r} rows of target {target!r} in the table")
    return bool(((sel["coverage"] >= lo) & (sel["coverage"] <= hi)).all())
