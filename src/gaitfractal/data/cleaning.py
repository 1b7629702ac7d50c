"""Observing a stride series: the recorder's resolution, warm-up and outlier strides.

Real records arrive quantised by their recorder and are cleaned here; simulated series are
first quantised as the recorder would (:func:`quantise`), then cleaned by the same rule
(:func:`clean_series`), so that both carry the same resolution and the same cuts
(docs/method.md §1, §4).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from gaitfractal.settings import CleaningSettings

#: The configured defaults of the cleaning (config ``clean_*``, ``recorder_hz``).
_CLEANING = CleaningSettings()

__all__ = ["AS_SIMULATED", "PLAUSIBLE_S", "clean_reasons", "clean_series", "implausible",
           "quantise", "resolution", "robust_spread"]

#: Stride intervals outside this range (s) are named in the QC report: longer ones are
#: pauses or turns, shorter ones double detections of a heel strike.
PLAUSIBLE_S = (0.25, 3.0)


#: The paper's processing of its own model series: as simulated (no quantisation, no
#: warm-up cut, no outlier cut). Figures 9-10, their reproduction rows and the paper-model
#: fit use it; wherever model meets data (the fit, the fitted ensembles) the model series
#: are quantised and cleaned as the records are (docs/method.md §3).
AS_SIMULATED = CleaningSettings(skip_seconds=0.0, max_sd=float("inf"), recorder_hz=0.0)


def implausible(interval_s: ArrayLike) -> tuple[int, int]:
    """Numbers of intervals below and above :data:`PLAUSIBLE_S`.

    Examples
    --------
    >>> implausible([0.1, 1.0, 1.1, 7.5, 9.0])
    (1, 2)
    """
    x = np.asarray(interval_s, dtype=float)
    return int((x < PLAUSIBLE_S[0]).sum()), int((x > PLAUSIBLE_S[1]).sum())


def clean_reasons(time_s: ArrayLike, interval_s: ArrayLike,
                  cleaning: CleaningSettings = _CLEANING) -> NDArray[np.str_]:
    """Label each stride ``kept``, ``warmup`` or ``outlier`` (Hausdorff-style cleaning).

    Parameters
    ----------
    time_s, interval_s : array_like, shape (n,)
        Heel-strike times (s, end of stride) and intervals (s).
    cleaning : CleaningSettings
        The rule. Strides ending within ``skip_seconds`` of the record's first heel
        strike (``time_s[0]``) are warm-up: the first time stamp, not the first stride's
        start, is the reference, so an implausibly long first interval must not move the
        start. Strides farther than ``max_sd`` spreads from the median of the remaining
        strides are outliers (pauses, turns); the spread (``method``) is the scaled median
        absolute deviation ("mad", 1.4826 MAD, robust to the pauses themselves) or the
        standard deviation ("sd"), floored at the series' resolution
        (:func:`robust_spread`).

    Returns
    -------
    ndarray of str, shape (n,)
    """
    time_s, interval_s = np.asarray(time_s, float), np.asarray(interval_s, float)
    skip_seconds, max_sd = cleaning.skip_seconds, cleaning.max_sd
    reasons = np.full(time_s.shape, "kept", dtype="<U7")
    start = time_s[0]
    warm = time_s - start < skip_seconds
    reasons[warm] = "warmup"
    rest = interval_s[~warm]
    if rest.size:
        med = np.median(rest)
        spread, _ = robust_spread(rest, cleaning)
        reasons[~warm & (np.abs(interval_s - med) > max_sd * spread)] = "outlier"
    return reasons


def resolution(interval_s: ArrayLike, rate_hz: float) -> float:
    """The resolution of a series' intervals (s): one sample of its recorder
    (``1 / rate_hz``), or without a rate (0) the smallest step between its distinct values
    (0 for a constant series).

    Examples
    --------
    >>> resolution([1.0, 1.0, 1.01], 300) == 1 / 300
    True
    >>> round(resolution([1.0, 1.0, 1.02, 1.05], 0), 6)
    0.02
    """
    if rate_hz > 0:
        return 1.0 / rate_hz
    steps = np.diff(np.unique(np.asarray(interval_s, dtype=float)))
    return float(steps.min()) if steps.size else 0.0


def robust_spread(interval_s: ArrayLike, cleaning: CleaningSettings = _CLEANING
                  ) -> tuple[float, bool]:
    """The spread of the outlier rule, and whether its floor set it.

    The spread is the scaled median absolute deviation (``method`` "mad", 1.4826 MAD) or
    the standard deviation ("sd") of the intervals, but never less than their resolution
    (:func:`resolution`, at ``cleaning.recorder_hz``): a quantised series of which more
    than half the intervals are equal has a MAD of 0, and without the floor the rule would
    keep only the intervals equal to the median (docs/method.md §1).

    Examples
    --------
    >>> x = np.r_[np.full(60, 1.0), np.full(30, 1.0 + 1 / 300), 1.0 - 1 / 300]
    >>> spread, floored = robust_spread(x, CleaningSettings(recorder_hz=300))
    >>> round(spread * 300, 9), floored
    (1.0, True)
    """
    x = np.asarray(interval_s, dtype=float)
    med = np.median(x)
    spread = (1.4826 * np.median(np.abs(x - med)) if cleaning.method == "mad" else x.std())
    floor = resolution(x, cleaning.recorder_hz)
    return (floor, True) if spread < floor else (float(spread), False)



def quantise(interval_s: ArrayLike, rate_hz: float) -> tuple[NDArray[np.float64],
                                                          NDArray[np.float64]]:
    """Heel-strike times and intervals of a continuous series as a recorder samples them.

    The strikes ``t_k = sum(interval_s[:k + 1])`` (the walk starting at t = 0) are rounded
    to the recorder's sample grid, ``round(t_k * rate_hz) / rate_hz``, and the intervals
    are their differences: each interval carries the rounding errors of its two ends, as
    a footswitch's do.

    Parameters
    ----------
    interval_s : array_like, shape (n,)
        Stride intervals (s), positive.
    rate_hz : float
        Sampling rate of the recorder (Hz); 0 leaves the series continuous.

    Returns
    -------
    time_s, interval_s : ndarray, shape (n,)

    Examples
    --------
    >>> t, x = quantise([1.0014, 0.9990, 1.0021], 300)
    >>> np.round(x * 300, 9).tolist()
    [300.0, 300.0, 301.0]
    """
    x = np.asarray(interval_s, dtype=float)
    if x.ndim != 1 or not np.all(np.isfinite(x)) or np.any(x <= 0):
        raise ValueError("interval_s must be a 1-D array of finite positive intervals (s)")
    if not (np.isfinite(rate_hz) and rate_hz >= 0):
        raise ValueError(f"rate_hz must be >= 0 (0 = no quantisation), got {rate_hz!r}")
    t = np.cumsum(x)
    if rate_hz == 0:
        return t, x
    t = np.round(t * rate_hz) / rate_hz
    return t, np.diff(t, prepend=0.0)


def clean_series(interval_s: ArrayLike, cleaning: CleaningSettings = _CLEANING, *,
                 time_s: ArrayLike | None = None, simulated: bool = False
                 ) -> tuple[NDArray[np.float64], NDArray[np.str_]]:
    """A stride series as the pipeline analyses it: observed, then cleaned.

    The one path of every series, real or simulated, to the estimators.

    Parameters
    ----------
    interval_s : array_like, shape (n,)
        Stride intervals (s).
    cleaning : CleaningSettings
        The database's recorder rate and cleaning rule.
    time_s : array_like, optional
        Heel-strike times of a real record; default: the cumulative sum of the intervals.
    simulated : bool
        True for a model series: it is first quantised at ``cleaning.recorder_hz``
        (:func:`quantise`); real records were quantised by their recorder.

    Returns
    -------
    kept : ndarray
        The intervals kept (s), in order.
    reasons : ndarray of str, shape (n,)
        ``kept``, ``warmup`` or ``outlier`` per stride (:func:`clean_reasons`).

    Examples
    --------
    >>> x = np.r_[np.full(70, 1.0), 6.0, np.full(50, 1.0)] + 0.01 * np.sin(np.arange(121))
    >>> kept, reasons = clean_series(x, CleaningSettings(recorder_hz=300), simulated=True)
    >>> kept.size, int((reasons == "warmup").sum()), int((reasons == "outlier").sum())
    (60, 60, 1)
    """
    if simulated:
        time, interval = quantise(interval_s, cleaning.recorder_hz)
    else:
        interval = np.asarray(interval_s, dtype=float)
        time = np.cumsum(interval) if time_s is None else np.asarray(time_s, dtype=float)
    reasons = clean_reasons(time, interval, cleaning)
    return interval[reasons == "kept"], reasons
