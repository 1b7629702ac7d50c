"""Detrended fluctuation analysis (DFA) exponent, a cross-check of the Hölder h0.

A thin wrapper around :func:`MFDFA.MFDFA` with q = 2. For a stationary noise
alpha = H, so h = alpha - 1 should agree roughly with the wavelet h0 (docs/method.md §2).
"""

from __future__ import annotations

import numpy as np
from MFDFA import MFDFA
from numpy.typing import ArrayLike, NDArray

from gaitfractal._validation import as_series, check_int, is_int

__all__ = ["dfa_alpha", "dfa_windows"]


def dfa_windows(n: int, *, n_windows: int, min_window: int,
                max_window: int) -> NDArray[np.int64]:
    """Log-spaced integer window sizes for DFA.

    Parameters
    ----------
    n : int
        Series length, in samples.
    n_windows : int
        Number of log-spaced values requested; duplicates after rounding are removed.
    min_window, max_window : int
        Smallest and largest window, in samples; ``max_window`` must not exceed N // 4
        (at least four segments). The pipeline's are those of
        :meth:`~gaitfractal.settings.AnalysisSettings.dfa_kwargs` (config ``dfa_*``).

    Returns
    -------
    windows : NDArray of int, shape (<= n_windows,)
        Strictly increasing window sizes.
    """
    for name, v in (("n", n), ("n_windows", n_windows), ("min_window", min_window)):
        check_int(name, v)
    if n_windows < 2:
        raise ValueError(f"n_windows must be >= 2 to fit a slope, got {n_windows}.")
    if not is_int(max_window):
        raise ValueError(f"max_window must be an integer, got {max_window!r}.")
    if max_window > n // 4:
        raise ValueError(
            f"max_window={max_window} exceeds N//4 = {n // 4} for a series of length {n}; "
            "use at most N//4 (default N//8)."
        )
    if max_window <= min_window:
        raise ValueError(
            f"series too short for DFA: length {n} gives max_window={max_window} <= "
            f"min_window={min_window}; need at least {8 * (min_window + 1)} samples with "
            "max_window = N/8, or lower min_window."
        )
    w = np.geomspace(min_window, max_window, n_windows)
    return np.unique(np.round(w).astype(np.int64))


def dfa_alpha(x: ArrayLike, *, order: int, n_windows: int, min_window: int,
              max_window: int) -> float:
    """DFA scaling exponent alpha of a series.

    Parameters
    ----------
    x : array_like, shape (N,)
        Series (a noise: it is integrated by DFA, not by the caller).
    order : int
        Detrending polynomial order (1: DFA-1); ``min_window`` must exceed order + 1.
    n_windows : int
        Number of log-spaced windows.
    min_window, max_window : int
        Smallest and largest window, in samples
        (:meth:`~gaitfractal.settings.AnalysisSettings.dfa_kwargs` gives the pipeline's
        order and windows for a series of length N).

    Returns
    -------
    alpha : float
        Least-squares slope of ln F(n) against ln n, with F the q = 2 fluctuation
        function of :func:`MFDFA.MFDFA` (segments taken from both ends).

    Notes
    -----
    White noise gives alpha = 0.5 and fGn alpha = H. DFA-1 is biased low at
    these windows for strongly persistent noise.

    Examples
    --------
    >>> from gaitfractal.settings import AnalysisSettings
    >>> x = np.random.default_rng(0).standard_normal(3000)
    >>> bool(abs(dfa_alpha(x, **AnalysisSettings().dfa_kwargs(x.size)) - 0.5) < 0.05)
    True
    """
    arr = as_series(x)
    order = check_int("order", order, hint="use 1 for DFA-1")
    if min_window <= order + 1:
        raise ValueError(
            f"min_window={min_window} must exceed order + 1 = {order + 1}; raise min_window."
        )
    if arr.size and np.ptp(arr) == 0:
        raise ValueError("x is constant; DFA needs a fluctuating series.")
    windows = dfa_windows(
        arr.size, n_windows=n_windows, min_window=min_window, max_window=max_window
    )
    lag, fluct = MFDFA(arr, lag=windows, q=2, order=int(order))
    slope, _ = np.polyfit(np.log(lag), np.log(fluct[:, 0]), 1)
    return float(slope)
