"""Cleaning a stride series: warm-up and outlier strides (docs/method.md §1)."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["PLAUSIBLE_S", "clean_reasons", "implausible"]

#: Stride intervals outside this range (s) are named in the QC report: longer ones are
#: pauses or turns, shorter ones double detections of a heel strike.
PLAUSIBLE_S = (0.25, 3.0)


def implausible(interval_s: ArrayLike) -> tuple[int, int]:
    """Numbers of intervals below and above :data:`PLAUSIBLE_S`.

    Examples
    --------
    >>> implausible([0.1, 1.0, 1.1, 7.5, 9.0])
    (1, 2)
    """
    x = np.asarray(interval_s, dtype=float)
    return int((x < PLAUSIBLE_S[0]).sum()), int((x > PLAUSIBLE_S[1]).sum())


def clean_reasons(time_s: ArrayLike, interval_s: ArrayLike, *, skip_seconds: float = 60.0,
                  max_dev: float = 3.0, method: str = "mad") -> NDArray[np.str_]:
    """Label each stride ``kept``, ``warmup`` or ``outlier`` (Hausdorff-style cleaning).

    Parameters
    ----------
    time_s, interval_s : array_like, shape (n,)
        Heel-strike times (s, end of stride) and intervals (s).
    skip_seconds : float
        Strides ending within this many seconds of the record's first heel strike
        (``time_s[0]``) are warm-up. The first time stamp, not the first stride's start,
        is the reference: an implausibly long first interval must not move the start.
    max_dev : float
        Strides farther than ``max_dev`` spreads from the median of the remaining
        strides are outliers (pauses, turns).
    method : {"mad", "sd"}
        Spread: the scaled median absolute deviation (1.4826 MAD, robust to the
        pauses themselves) or the standard deviation.

    Returns
    -------
    ndarray of str, shape (n,)
    """
    time_s, interval_s = np.asarray(time_s, float), np.asarray(interval_s, float)
    if method not in ("mad", "sd"):
        raise ValueError(f"clean_method must be 'mad' or 'sd', got {method!r}")
    if skip_seconds < 0 or max_dev <= 0:
        raise ValueError(f"need clean_skip_seconds >= 0 and clean_max_sd > 0, got "
                         f"{skip_seconds}, {max_dev}")
    reasons = np.full(time_s.shape, "kept", dtype="<U7")
    start = time_s[0]
    warm = time_s - start < skip_seconds
    reasons[warm] = "warmup"
    rest = interval_s[~warm]
    if rest.size:
        med = np.median(rest)
        spread = (1.4826 * np.median(np.abs(rest - med)) if method == "mad" else rest.std())
        reasons[~warm & (np.abs(interval_s - med) > max_dev * spread)] = "outlier"
    return reasons

