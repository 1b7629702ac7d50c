"""Generalised Hurst exponents h(q) by multifractal DFA (the ``MFDFA`` package).

delta_h = h(min q) - h(max q) is 0 for a monofractal and > 0 for a multifractal
(docs/method.md §5).

References
----------
J. W. Kantelhardt et al., Physica A 316, 87 (2002).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from MFDFA import MFDFA
from numpy.typing import ArrayLike, NDArray

from gaitfractal._validation import as_series
from gaitfractal.estimators.dfa import dfa_windows

__all__ = ["mfdfa_exponents"]


def mfdfa_exponents(x: ArrayLike, *, q: Sequence[float], order: int, n_windows: int,
                    min_window: int, max_window: int) -> NDArray[np.float64]:
    """Generalised Hurst exponents h(q) of a noise by MFDFA.

    Parameters
    ----------
    x : array_like, shape (N,)
        The series (a noise: MFDFA integrates it).
    q : sequence of float
        Moments (q = 0 is avoided: MFDFA's q -> 0 limit is a separate formula).
    order : int
        Detrending polynomial order.
    n_windows, min_window, max_window : int
        Log-spaced windows, as :func:`~gaitfractal.estimators.dfa.dfa_windows`
        (:meth:`~gaitfractal.settings.MultifractalSettings.mfdfa_kwargs` gives all of
        these for a series of length N).

    Returns
    -------
    h : NDArray, shape (len(q),)
        Least-squares slopes of ln F_q(n) against ln n (fGn: h(q) = H for every q).

    Examples
    --------
    >>> from gaitfractal.settings import MultifractalSettings
    >>> x = np.random.default_rng(0).standard_normal(3000)
    >>> h = mfdfa_exponents(x, **MultifractalSettings().mfdfa_kwargs(x.size))
    >>> bool(np.all(np.abs(h - 0.5) < 0.1))
    True
    """
    arr = as_series(x)
    qs = np.asarray(q, dtype=float)
    if np.any(qs == 0):
        raise ValueError("q = 0 is not supported; leave it out of mf_q.")
    windows = dfa_windows(arr.size, n_windows=n_windows, min_window=min_window,
                          max_window=max_window)
    lag, fluct = MFDFA(arr, lag=windows, q=qs, order=int(order))
    slopes = np.polyfit(np.log(lag), np.log(fluct), 1)[0]
    return np.atleast_1d(slopes).astype(float)
