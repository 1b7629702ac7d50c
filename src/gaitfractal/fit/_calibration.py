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

:func:`calibration_cohort` gives one row per condition of a cohort (:func:`score_fit`);
``fit._coverage`` scores such rows over the cohorts and estimates the widening factor.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Mapping

import numpy as np
import pandas as pd

from gaitfractal import rng as streams
from gaitfractal._validation import check_int
from gaitfractal.conditions import sort_conditions, walk_name
from gaitfractal.data import DataError, parse_stride_text, validate_series
from gaitfractal.estimators import process
from gaitfractal.fit._coverage import split_of
from gaitfractal.fit._per_condition import fit_data
from gaitfractal.model import cohort_truth, render_two_column, simulate_cohort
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

__all__ = ["CALIBRATION_COLUMNS", "calibration_cohort", "cohort_observed", "score_fit"]

#: Columns of :func:`calibration_cohort` / :func:`score_fit`, in order.
CALIBRATION_COLUMNS = (
    "k", "split", "condition", "pace", "metronome", "A_hat", "A_low", "A_high", "A_condition",
    "A_subject_gmean", "A_subject_mean", "covered_condition", "covered_gmean", "covered_mean",
    "log_error", "log_error_gmean", "log_centre", "log_half_width", "at_boundary",
    "n_subjects", "fit_seed")


def cohort_observed(k: int, calibration: CalibrationSettings, *,
                    synthetic: SyntheticSettings = SyntheticSettings(),
                    cleaning: CleaningSettings,
                    model: ModelSettings = ModelSettings(),
                    analysis: AnalysisSettings = AnalysisSettings(),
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
    cleaning : CleaningSettings
        The pipeline's cleaning, with the synthetic database's recorder rate, which also
        times the rendered heel strikes (``gaitfractal.data.cleaning_for("synthetic",
        ...)``); required, since the rate is the database's, not a default.
    analysis, records
        The pipeline's estimator and parsing settings.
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
        Columns :data:`CALIBRATION_COLUMNS`; ``covered_<target>`` is A_low <= truth <= A_high,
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
    out = pd.DataFrame(rows, columns=list(CALIBRATION_COLUMNS))
    return out.iloc[np.argsort([order[(p, m)] for p, m in zip(out.pace, out.metronome,
                                                               strict=True)], kind="stable")
                    ].reset_index(drop=True)


def calibration_cohort(k: int, calibration: CalibrationSettings, *,
                       synthetic: SyntheticSettings = SyntheticSettings(),
                       fit: FitSettings = FitSettings(),
                       cleaning: CleaningSettings,
                       model: ModelSettings = ModelSettings(),
                       analysis: AnalysisSettings = AnalysisSettings(),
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
        :func:`score_fit` of the cohort (columns :data:`CALIBRATION_COLUMNS`).

    Examples
    --------
    A tiny cohort (two subjects, short walks, a coarse grid; seconds):

    >>> tiny = dict(synthetic=SyntheticSettings(subjects=2, pauses=1),
    ...             fit=FitSettings(n_seeds=2, A_min=0.5, A_max=16, A_per_octave=1,
    ...                             refine=0, n_boot=10),
    ...             model=ModelSettings(chain_length=2000),
    ...             cleaning=CleaningSettings(recorder_hz=300.0),
    ...             lengths={"slow": 400, "normal": 450, "fast": 500})
    >>> rows = calibration_cohort(3, CalibrationSettings(), **tiny)
    >>> rows.condition.tolist()[:2], rows.split.iloc[0], list(rows) == list(CALIBRATION_COLUMNS)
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
