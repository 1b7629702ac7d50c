"""Test statistics: the one home of every test the pipeline computes.

- :func:`empirical_test`: an observed statistic against surrogate values (z-score and
  one-sided empirical p-value; docs/method.md §5);
- :func:`joint_chi2`: several differences with a known covariance, d' S^-1 d ~ chi2(p);
- :func:`joint_predictive`: Hotelling's predictive F test of one new draw against a
  sample (docs/method.md §6);
- :func:`chi2_quantile`, :func:`normal_quantile`: the critical values of verdicts and
  intervals.

The distributions are evaluated with :mod:`scipy.special` (the functions
``scipy.stats.chi2``, ``f`` and ``norm`` call, so the numbers are the same), which every
estimator already loads: importing this module costs no ``scipy.stats`` import. The
Benjamini-Hochberg correction of many records' calls is beside the calls, in
:func:`gaitfractal.estimators.bh_calls`.
"""

from __future__ import annotations

import numpy as np
import scipy.special
from numpy.typing import ArrayLike

from gaitfractal._validation import as_series

__all__ = ["chi2_quantile", "empirical_test", "joint_chi2", "joint_predictive",
           "normal_quantile"]


def empirical_test(observed: float, null: ArrayLike) -> tuple[float, float]:
    """Compare an observed statistic with a null distribution of surrogate values.

    Parameters
    ----------
    observed : float
        Observed statistic (e.g. the Gaussian-fit sigma of the series).
    null : array_like, shape (n,)
        The statistic on n surrogates (n >= 2, finite, not all equal).

    Returns
    -------
    z : float
        (observed - mean(null)) / SD(null) (ddof=1).
    p : float
        One-sided empirical p-value for "observed is larger than the null":
        (k + 1) / (n + 1), with k the number of null values >= observed.

    Examples
    --------
    >>> z, p = empirical_test(0.09, [0.06, 0.07, 0.065, 0.06])
    >>> round(z, 2), p
    (5.48, 0.2)
    """
    if not np.isfinite(observed):
        raise ValueError(f"observed must be finite, got {observed!r}.")
    arr = as_series(np.ravel(np.asarray(null, dtype=float)), "null", min_len=2)
    sd = float(arr.std(ddof=1))
    if sd == 0:
        raise ValueError("null has zero spread (all values equal); a z-score is undefined.")
    z = (float(observed) - float(arr.mean())) / sd
    k = int(np.count_nonzero(arr >= observed))
    return z, (k + 1) / (arr.size + 1)


def joint_chi2(difference: ArrayLike, cov: ArrayLike) -> tuple[float, int, float]:
    """Joint test of several differences with a known covariance: d' S^-1 d ~ chi2(p).

    Parameters
    ----------
    difference : array_like, shape (p,)
        Reproduced minus published values.
    cov : array_like, shape (p, p)
        Their covariance (e.g. diagonal estimator noise, or a bootstrap covariance).

    Returns
    -------
    statistic, df, p_value

    Examples
    --------
    >>> stat, df, p = joint_chi2([1.0, -1.0], np.eye(2))
    >>> stat, df, round(p, 4)
    (2.0, 2, 0.3679)
    """
    d = np.asarray(difference, dtype=float)
    cov = np.atleast_2d(np.asarray(cov, dtype=float))
    if d.ndim != 1 or cov.shape != (d.size, d.size) or not np.all(np.isfinite(cov)):
        raise ValueError(f"need p differences and a finite p x p covariance, got shapes "
                         f"{d.shape} and {cov.shape}")
    stat = float(d @ np.linalg.pinv(cov) @ d)
    return stat, int(d.size), _chi2_sf(stat, d.size)


def joint_predictive(samples: ArrayLike, target: ArrayLike) -> tuple[float, int, int, float]:
    """Is ``target`` a plausible new draw from the distribution of ``samples``?

    Hotelling's predictive test: with the sample mean m and covariance S of n draws of p
    numbers, ``T2 = n / (n + 1) (x - m)' S^-1 (x - m)`` and
    ``F = T2 (n - p) / (p (n - 1))`` follows F(p, n - p) for a Gaussian new draw x.
    The paper shows one realisation of its model (and one subject), so its numbers are
    compared with the spread of single realisations (seeds) or of single subjects.

    Returns
    -------
    F, df1, df2, p_value
        NaN statistic and p when n <= p (too few draws to estimate S).

    Examples
    --------
    >>> draws = np.random.default_rng(0).standard_normal((40, 2))
    >>> bool(joint_predictive(draws, [0.0, 0.0])[3] > 0.5)
    True
    >>> bool(joint_predictive(draws, [4.0, 4.0])[3] < 1e-3)
    True
    """
    x = np.asarray(samples, dtype=float)
    t = np.asarray(target, dtype=float)
    if x.ndim != 2 or t.shape != (x.shape[1],):
        raise ValueError(f"samples must be (n, p) and target (p,), got {x.shape} and {t.shape}")
    n, p = x.shape
    if n <= p:
        return float("nan"), p, n - p, float("nan")
    d = t - x.mean(axis=0)
    t2 = n / (n + 1) * float(d @ np.linalg.pinv(np.cov(x, rowvar=False)) @ d)
    stat = t2 * (n - p) / (p * (n - 1))
    return stat, p, n - p, _f_sf(stat, p, n - p)


def chi2_quantile(level: float, df: int) -> float:
    """The ``level`` quantile of chi-square(df), e.g. the 95 % point of a sum of z².

    Examples
    --------
    >>> round(chi2_quantile(0.95, 6), 3)
    12.592
    """
    return float(2.0 * scipy.special.gammaincinv(df / 2.0, level))


def normal_quantile(p: float) -> float:
    """The p quantile of the standard normal (the z of a two-sided interval of coverage
    ci is ``normal_quantile(0.5 + ci / 2)``).

    Examples
    --------
    >>> round(normal_quantile(0.975), 4)
    1.96
    """
    return float(scipy.special.ndtri(p))


def _chi2_sf(x: float, df: int) -> float:
    """P(chi2(df) > x); 1 below the support (a round-off negative quadratic form)."""
    return float(scipy.special.chdtrc(df, max(x, 0.0)))


def _f_sf(x: float, dfn: int, dfd: int) -> float:
    """P(F(dfn, dfd) > x); 1 below the support."""
    return float(scipy.special.fdtrc(dfn, dfd, max(x, 0.0)))
