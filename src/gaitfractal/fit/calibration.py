"""Calibration of the fit's intervals: coverage and bias on synthetic cohorts of known truth.

Cohort k is a synthetic cohort drawn as ``database=synthetic`` draws its one
(:func:`~gaitfractal.model.cohort_truth`, :func:`~gaitfractal.model.simulate_cohort`),
rendered to umwdb-like text (:func:`~gaitfractal.model.render_two_column`), parsed
(:func:`~gaitfractal.data.parse_stride_text`) and processed record by record as the
pipeline processes a record (:func:`~gaitfractal.estimators.process` with the heel-strike
times), then fitted by :func:`~gaitfractal.fit.fit_data` with the pipeline's settings.
Everything random in cohort k (truth, series, pauses, the fit's simulation seeds and
bootstrap) comes from the ``"calibration"`` seed stream keyed by k, so the cohorts are
independent replications of the whole procedure (docs/method.md §4).

:func:`calibration_cohort` gives one row per condition of a cohort; :func:`coverage`
aggregates such rows per condition (coverage with a Wilson interval, bias, width);
:func:`estimate_inflation` and :func:`calibration_table` implement the widening rule:
a factor on the log-A half-width, estimated on the even cohorts and scored on the odd ones.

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

import dataclasses
from collections.abc import Callable, Mapping, Sequence

import numpy as np
import pandas as pd

from gaitfractal import rng as streams
from gaitfractal._validation import check_int
from gaitfractal.conditions import sort_conditions, walk_name
from gaitfractal.fit.condition import fit_data
from gaitfractal.fit.curve import inflate_interval
from gaitfractal.paper import PAPER_LENGTHS
from gaitfractal.settings import (
    AnalysisSettings,
    CalibrationSettings,
    CleaningSettings,
    FitSettings,
    ModelSettings,
    RecordSettings,
    SyntheticSettings,
)

__all__ = ["COLUMNS", "TARGETS", "calibration_cohort", "calibration_markdown",
           "calibration_table", "cohort_observed", "coverage", "estimate_inflation",
           "inflate_interval", "score_fit", "split_of", "verdict", "wilson_interval"]

#: Coverage targets -> the truth column of a calibration row.
TARGETS: dict[str, str] = {"condition": "A_condition", "gmean": "A_subject_gmean",
                           "mean": "A_subject_mean"}

#: Columns of :func:`calibration_cohort` / :func:`score_fit`, in order.
COLUMNS = ("k", "split", "condition", "pace", "metronome", "A_hat", "A_low", "A_high",
           "A_condition", "A_subject_gmean", "A_subject_mean", "covered_condition",
           "covered_gmean", "covered_mean", "log_error", "log_error_gmean", "log_centre",
           "log_half_width", "at_boundary", "n_subjects", "fit_seed")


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


def cohort_observed(k: int, calibration: CalibrationSettings, *,
                    synthetic: SyntheticSettings = SyntheticSettings(),
                    model: ModelSettings = ModelSettings(),
                    analysis: AnalysisSettings = AnalysisSettings(),
                    cleaning: CleaningSettings = CleaningSettings(recorder_hz=300.0),
                    records: RecordSettings = RecordSettings(),
                    lengths: Mapping[str, int] | None = None,
                    ) -> tuple[pd.DataFrame, pd.DataFrame]:
    """Draw calibration cohort k and build its observed table as the pipeline would.

    Parameters
    ----------
    k : int
        Cohort index (>= 0); with ``calibration.seed`` it keys the ``"calibration"``
        stream.
    calibration : CalibrationSettings
    synthetic : SyntheticSettings
        Subjects, jitters and pauses of the cohort (its seed is not used).
    model : ModelSettings
        Shared SCPG parameters of the truth.
    analysis, cleaning, records
        The pipeline's estimator, cleaning (with the recorder rate, which also times the
        rendered heel strikes) and parsing settings.
    lengths : mapping, optional
        pace -> free-walk strides (metronome: half); default the paper's lengths.

    Returns
    -------
    truth : DataFrame
        :func:`~gaitfractal.model.cohort_truth` of the cohort.
    observed : DataFrame
        One row per record, as ``holder_summary.tsv``: record, subject, pace, metronome
        and the statistics of :func:`~gaitfractal.estimators.process` (n_strides, n_raw,
        mean_s, h0, sigma, cv, alpha, ...).
    """
    # imported here: gaitfractal.data and the model import the settings (as in synthetic)
    from gaitfractal.data import DataError, parse_stride_text, validate_series
    from gaitfractal.estimators import process
    from gaitfractal.model import cohort_truth, render_two_column, simulate_cohort

    k = check_int("k", k, minimum=0)
    if not isinstance(calibration, CalibrationSettings):
        raise ValueError(f"calibration must be a CalibrationSettings, got "
                         f"{type(calibration).__name__}")
    if not cleaning.recorder_hz:
        raise ValueError("cleaning.recorder_hz must be set (the database's rate; use "
                         "gaitfractal.data.cleaning_for('synthetic', ...))")
    rng = streams.generator(calibration.seed, "calibration", k, 0)
    truth = cohort_truth(synthetic.subjects, rng, jitter_A=synthetic.jitter_A,
                         jitter_f0=synthetic.jitter_f0, overrides=model.overrides())
    series = simulate_cohort(truth, rng, lengths=dict(lengths or PAPER_LENGTHS))
    rows = []
    for row in truth.itertuples():
        text = render_two_column(series[row.record], rng, pauses=synthetic.pauses,
                                 rate_hz=cleaning.recorder_hz)
        source = f"calibration cohort {k}, record {row.record}"
        time, interval = parse_stride_text(text, source=source,
                                           header_lines=records.text_header_lines,
                                           tolerance=records.time_tolerance)
        validate_series(time, interval, source=source, min_strides=records.min_strides)
        out = process(interval, cleaning, analysis, time_s=time)
        if out.summary["n_strides"] < records.min_strides:
            raise DataError(f"{source}: only {out.summary['n_strides']} strides left after "
                            f"cleaning, fewer than min_strides={records.min_strides}")
        rows.append({"record": row.record, "subject": row.subject, "pace": row.pace,
                     "metronome": bool(row.metronome), **out.summary})
    return truth, pd.DataFrame(rows)


def _fit_seed(calibration: CalibrationSettings, k: int) -> int:
    return streams.seeds(calibration.seed, "calibration", 1, k, 1)[0]


def score_fit(k: int, conditions: pd.DataFrame, truth: pd.DataFrame, *,
              fit_seed: int = -1) -> pd.DataFrame:
    """One calibration row per condition: a cohort's fit against its truth.

    Parameters
    ----------
    k : int
        Cohort index.
    conditions : DataFrame
        The fit's conditions table (pace, metronome, A, A_low, A_high, at_boundary,
        n_subjects), e.g. ``fit_data(...).conditions``.
    truth : DataFrame
        The cohort's truth (subject, pace, metronome, A, A_condition).
    fit_seed : int
        Recorded in the rows (-1: unknown).

    Returns
    -------
    DataFrame
        Columns :data:`COLUMNS`; ``covered_<target>`` is A_low <= truth <= A_high,
        ``log_error`` = ln A_hat - ln A_condition, ``log_error_gmean`` the same against
        the geometric mean, ``log_centre`` and ``log_half_width`` the interval's centre
        and half-width in ln A.

    Examples
    --------
    >>> truth = pd.DataFrame({"subject": ["1", "2"], "pace": "slow", "metronome": False,
    ...                       "A": [1.0, 4.0], "A_condition": 2.0})
    >>> fit = pd.DataFrame({"pace": ["slow"], "metronome": [False], "A": [2.5],
    ...                     "A_low": [2.1], "A_high": [3.0], "at_boundary": [""],
    ...                     "n_subjects": [2]})
    >>> r = score_fit(0, fit, truth).iloc[0]
    >>> r.condition, bool(r.covered_condition), bool(r.covered_mean), float(r.A_subject_gmean)
    ('slow-free', False, True, 2.0)
    """
    need = {"pace", "metronome", "A", "A_low", "A_high"}
    if not isinstance(conditions, pd.DataFrame) or need - set(conditions.columns):
        raise ValueError(f"conditions must be a fit's conditions table with columns "
                         f"{sorted(need)}")
    if not isinstance(truth, pd.DataFrame) or {"pace", "metronome", "A", "A_condition"} - set(
            truth.columns):
        raise ValueError("truth must have columns pace, metronome, A, A_condition")
    per = truth.assign(logA=np.log(truth["A"].astype(float))).groupby(
        ["pace", "metronome"]).agg(A_condition=("A_condition", "first"),
                                   A_subject_mean=("A", "mean"), logA=("logA", "mean"))
    rows = []
    for c in conditions.itertuples():
        key = (c.pace, bool(c.metronome))
        if key not in per.index:
            raise ValueError(f"truth has no condition {key}")
        t = per.loc[key]
        lo, hi, a = float(c.A_low), float(c.A_high), float(c.A)
        if not (a > 0 and 0 < lo <= hi):
            raise ValueError(f"condition {key}: need A > 0 and 0 < A_low <= A_high, got "
                             f"{a}, {lo}, {hi} (was the fit run with n_boot > 0?)")
        truths = {"condition": float(t.A_condition), "gmean": float(np.exp(t.logA)),
                  "mean": float(t.A_subject_mean)}
        row = {"k": k, "split": split_of(k), "condition": f"{c.pace}-{walk_name(key[1])}",
               "pace": c.pace, "metronome": key[1], "A_hat": a, "A_low": lo, "A_high": hi,
               "A_condition": truths["condition"], "A_subject_gmean": truths["gmean"],
               "A_subject_mean": truths["mean"]}
        row.update({f"covered_{n}": bool(lo <= v <= hi) for n, v in truths.items()})
        row.update({"log_error": np.log(a / truths["condition"]),
                    "log_error_gmean": np.log(a / truths["gmean"]),
                    "log_centre": (np.log(lo) + np.log(hi)) / 2,
                    "log_half_width": (np.log(hi) - np.log(lo)) / 2,
                    "at_boundary": str(getattr(c, "at_boundary", "") or ""),
                    "n_subjects": int(getattr(c, "n_subjects", -1)), "fit_seed": int(fit_seed)})
        rows.append(row)
    order = {cond: i for i, cond in enumerate(sort_conditions(per.index))}
    out = pd.DataFrame(rows, columns=list(COLUMNS))
    return out.iloc[np.argsort([order[(p, m)] for p, m in zip(out.pace, out.metronome,
                                                               strict=True)], kind="stable")
                    ].reset_index(drop=True)


def calibration_cohort(k: int, calibration: CalibrationSettings, *,
                       synthetic: SyntheticSettings = SyntheticSettings(),
                       fit: FitSettings = FitSettings(),
                       model: ModelSettings = ModelSettings(),
                       analysis: AnalysisSettings = AnalysisSettings(),
                       cleaning: CleaningSettings = CleaningSettings(recorder_hz=300.0),
                       records: RecordSettings = RecordSettings(),
                       lengths: Mapping[str, int] | None = None, n_jobs: int = 1,
                       log: Callable[[str], None] | None = None) -> pd.DataFrame:
    """Draw, process and fit calibration cohort k; one row per condition.

    The fit is :func:`~gaitfractal.fit.fit_data` with ``fit`` except: its seed is cohort
    k's own (from the ``"calibration"`` stream), the per-subject fits are skipped (they
    do not change the condition fits) and the intervals are the raw bootstrap ones
    (``ci_inflation`` 1: the calibration measures the factor, it does not apply it).

    Parameters
    ----------
    k : int
    calibration : CalibrationSettings
    synthetic, model, analysis, cleaning, records, lengths
        See :func:`cohort_observed`.
    fit : FitSettings
        The pipeline's fit settings.
    n_jobs : int
        Worker processes of the fit's simulations.
    log : callable, optional
        Progress lines of the fit.

    Returns
    -------
    DataFrame
        :func:`score_fit` of the cohort (columns :data:`COLUMNS`).

    Examples
    --------
    A tiny cohort (two subjects, short walks, a coarse grid; seconds):

    >>> tiny = dict(synthetic=SyntheticSettings(subjects=2, pauses=1),
    ...             fit=FitSettings(n_seeds=2, A_min=0.5, A_max=16, A_per_octave=1,
    ...                             refine=0, n_boot=10),
    ...             model=ModelSettings(chain_length=2000),
    ...             lengths={"slow": 400, "normal": 450, "fast": 500})
    >>> rows = calibration_cohort(3, CalibrationSettings(), **tiny)
    >>> rows.condition.tolist()[:2], rows.split.iloc[0], len(rows.columns) == len(COLUMNS)
    (['slow-free', 'normal-free'], 'score', True)
    """
    truth, observed = cohort_observed(k, calibration, synthetic=synthetic, model=model,
                                      analysis=analysis, cleaning=cleaning, records=records,
                                      lengths=lengths)
    seed = _fit_seed(calibration, k)
    settings = dataclasses.replace(fit, seed=seed, subjects=False, ci_inflation=1.0)
    result = fit_data(observed, settings, model=model, analysis=analysis, cleaning=cleaning,
                      n_jobs=n_jobs, log=log)
    return score_fit(k, result.conditions, truth, fit_seed=seed)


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
    from scipy.stats import norm  # deferred (package docstring)

    z = float(norm.ppf((1 + level) / 2))
    p = successes / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z / (1 + z * z / n) * np.sqrt(p * (1 - p) / n + z * z / (4 * n * n))
    return float(max(0.0, centre - half)), float(min(1.0, centre + half))


def _check_rows(rows: pd.DataFrame, target: str) -> pd.DataFrame:
    if target not in TARGETS:
        raise ValueError(f"unknown target {target!r}; choose from {sorted(TARGETS)}")
    if not isinstance(rows, pd.DataFrame) or rows.empty:
        raise ValueError("rows must be a non-empty DataFrame of calibration rows "
                         "(calibration_cohort)")
    need = {"k", "condition", "A_hat", "A_low", "A_high", TARGETS[target]}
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
    dist = np.abs(np.log(rows[TARGETS[target]].to_numpy(float)) - centre)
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
        What the intervals should cover (:data:`TARGETS`).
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
        truth = r[TARGETS[target]].to_numpy(float)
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


def verdict(table: pd.DataFrame, *, band: tuple[float, float] = (0.90, 0.99),
            target: str = "condition", intervals: str | None = None) -> bool:
    """Whether every condition's coverage of ``target`` lies in ``band``.

    ``intervals`` picks the rows scored (``"raw"`` or ``"inflated"``); default the
    inflated ones when the table has them, else the raw ones.

    Examples
    --------
    >>> t = pd.DataFrame({"target": "condition", "intervals": "raw",
    ...                   "coverage": [0.92, 0.98]})
    >>> verdict(t), verdict(t, band=(0.95, 0.99))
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


def calibration_markdown(table: pd.DataFrame, *, cohorts: int, ci: float, factor: float,
                         estimated: float, band: tuple[float, float] = (0.90, 0.99)) -> str:
    """The Markdown block of the calibration (README block ``calibration``).

    Parameters
    ----------
    table : DataFrame
        :func:`calibration_table` (with the inflated rows when ``factor != 1``).
    cohorts : int
        K, the number of cohorts fitted.
    ci : float
        Nominal level of the intervals (``fit_ci``).
    factor : float
        ``fit_ci_inflation`` of the run (the factor the fit applies).
    estimated : float
        :func:`estimate_inflation` on the estimation half.
    band : (float, float)
        Acceptable coverage.

    Examples
    --------
    >>> t = pd.DataFrame({"condition": "slow-free", "target": ["condition", "gmean"],
    ...                   "intervals": "raw", "cohorts": "all", "n": 50, "covered": 47,
    ...                   "coverage": 0.94, "coverage_low": 0.84, "coverage_high": 0.98,
    ...                   "mean_log_bias": 0.01, "median_log_bias": 0.0, "rel_bias": 0.02,
    ...                   "width": 1.5, "factor_needed": 0.9})
    >>> md = calibration_markdown(t, cohorts=50, ci=0.95, factor=1.0, estimated=1.0)
    >>> "| slow-free | 0.94 [0.84, 0.98] | 0.94 [0.84, 0.98] | +0.0 % | 1.50 |" in md
    True
    >>> "**Verdict: calibrated**" in md
    True
    """
    lo, hi = band
    inflated = factor != 1
    kind = "inflated" if inflated else "raw"

    def cell(target: str, intervals: str, cond: str) -> str:
        r = table[(table.target == target) & (table.intervals == intervals)
                  & (table.condition == cond)]
        if r.empty:
            return "–"
        r = r.iloc[0]
        return f"{r.coverage:.2f} [{r.coverage_low:.2f}, {r.coverage_high:.2f}]"

    conds = list(pd.unique(table["condition"]))
    ok = verdict(table, band=band, target="condition", intervals=kind)
    n_score = int(table[(table.intervals == kind)].n.iloc[0]) if len(table) else 0
    lines = [f"Calibration of the fit's {ci:.0%} intervals of A on {cohorts} synthetic "
             "cohorts of known truth (`make calibrate`; docs/method.md §4). Coverage "
             "(Wilson 95 % interval) of the condition's A (`A_condition`) and of the "
             "geometric mean of the subjects' A; bias = median of ln(A_hat / A_condition) "
             "as a percentage; width = median A_high / A_low.", ""]
    header = ["condition", f"coverage, A_condition ({kind})", f"coverage, subject gmean ({kind})"]
    if inflated:
        header.insert(1, "coverage, A_condition (raw)")
    lines += ["| " + " | ".join([*header, "bias of A", "width"]) + " |",
              "|" + "---|" * (len(header) + 2)]
    for cond in conds:
        cells = [cond]
        if inflated:
            cells.append(cell("condition", "raw", cond))
        cells += [cell("condition", kind, cond), cell("gmean", kind, cond)]
        r = table[(table.target == "condition") & (table.intervals == "raw")
                  & (table.condition == cond)].iloc[0]
        w = table[(table.target == "condition") & (table.intervals == kind)
                  & (table.condition == cond)].iloc[0]
        cells += [f"{100 * np.expm1(r.median_log_bias):+.1f} %", f"{w.width:.2f}"]
        lines.append("| " + " | ".join(cells) + " |")
    lines.append("")
    band_s = f"[{lo:.2f}, {hi:.2f}]"
    if inflated:
        lines.append(f"Widening rule: the fit multiplies each interval's half-width in ln A "
                     f"by `fit_ci_inflation` = {factor:.3g} about its centre; the factor "
                     f"estimated on the even cohorts is {estimated:.3g}, and the widened "
                     f"intervals are scored on the {n_score} odd cohorts only.")
    else:
        lines.append(f"Intervals as bootstrapped (`fit_ci_inflation` = 1); the widening "
                     f"factor the even cohorts would call for is {estimated:.3g}.")
    lines.append("")
    if ok:
        lines.append(f"**Verdict: calibrated** — every condition's coverage of A_condition "
                     f"lies in {band_s}.")
    else:
        sel = table[(table.target == "condition") & (table.intervals == kind)]
        low = sel[sel.coverage < lo].condition.tolist()
        high = sel[sel.coverage > hi].condition.tolist()
    if not ok and not low and (sel.coverage_low <= hi).all():
        # no condition undercovers, and where a point estimate exceeds the band its Wilson
        # interval still reaches into it: with n scored cohorts coverage moves in steps of
        # 1 / n (24 / 25 = 0.96 and 25 / 25 = 1.00 are the values near the band's top), and
        # a true 0.95 gives n of n with probability 0.95^n (0.28 for n = 25)
        lines.append(f"**Verdict: calibrated within sampling error** — no condition's "
                     f"coverage of A_condition is below {lo:.2f}; above {hi:.2f} in "
                     f"{', '.join(high)}, where the Wilson interval still overlaps {band_s} "
                     f"(coverage is measured in steps of 1/{n_score}).")
    elif not ok:
        advice = ""
        if low and not inflated and estimated > 1:
            advice = f"; set `fit_ci_inflation` to {estimated:.3g} and rerun"
        elif high and not low:
            advice = "; the intervals are too wide there, which the widening rule cannot mend"
        lines.append("**Verdict: not calibrated** — coverage of A_condition "
                     + "; ".join(part for part in (
                         f"below {lo:.2f} in {', '.join(low)}" if low else "",
                         f"above {hi:.2f} in {', '.join(high)}" if high else "") if part)
                     + advice + ".")
    return "\n".join(lines) + "\n"
