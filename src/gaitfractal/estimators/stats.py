"""Test statistics: the one home of every test the pipeline computes.

- :func:`empirical_test`: an observed statistic against surrogate values (z-score and
  one-sided empirical p-value; docs/method.md §5);
- :func:`joint_chi2`: several differences with a known covariance, d' S^-1 d ~ chi2(p);
- :func:`rank_predictive`: is one new draw a plausible further member of a sample, by
  its rank among them (exact for any distribution), and :func:`rank_predictive_power`
  (docs/method.md §6);
- :func:`hotelling_one_sample`: a mean vector against a target, with the covariance
  estimated from the same n subjects (F(p, n - p)); :func:`hotelling_bootstrap`, the
  same statistic referred to its studentized bootstrap over the rows (for rows that are
  not Gaussian), with :func:`hotelling_bootstrap_power`; :func:`holm` adjusts several
  such p-values (docs/method.md §6);
- :func:`permutation_test`, :func:`sign_flip_test`: two groups of subjects, or paired
  differences, compared by permutation over subjects, exact where the arrangements are few
  (docs/method.md §2);
- :func:`t_interval`, :func:`welch_interval`: small-sample intervals of a mean and of a
  difference of two means;
- :func:`chi2_quantile`, :func:`normal_quantile`, :func:`t_quantile`: the critical values
  of verdicts and intervals.

The distributions are evaluated with :mod:`scipy.special` (the functions
``scipy.stats.chi2``, ``f`` and ``norm`` call, so the numbers are the same), which every
estimator already loads: importing this module costs no ``scipy.stats`` import. The
Benjamini-Hochberg correction of many records' calls is beside the calls, in
:func:`gaitfractal.estimators.bh_calls`.
"""

from __future__ import annotations

from dataclasses import dataclass
from itertools import combinations
from math import comb

import numpy as np
import scipy.special
from numpy.typing import ArrayLike

from gaitfractal._validation import as_series, check_int

__all__ = ["PermutationResult", "chi2_quantile", "empirical_test", "holm",
           "hotelling_bootstrap", "hotelling_bootstrap_power", "hotelling_one_sample",
           "joint_chi2", "normal_quantile", "permutation_test",
           "rank_predictive", "rank_predictive_power", "sign_flip_test", "t_interval",
           "t_quantile", "welch_interval", "wilson_interval"]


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


def _t2(values: np.ndarray, centre: np.ndarray) -> np.ndarray:
    """Hotelling's T2 of the last two axes' rows (..., n, p) about ``centre`` (..., p)."""
    n = values.shape[-2]
    m = values.mean(axis=-2)
    r = values - m[..., None, :]
    S = np.einsum("...ni,...nj->...ij", r, r) / (n - 1)
    d = m - centre
    return n * np.einsum("...i,...ij,...j->...", d, np.linalg.pinv(S), d)


def hotelling_bootstrap(values: ArrayLike, target: ArrayLike, *, n_boot: int,
                        rng: np.random.Generator) -> tuple[float, float]:
    """Is the mean of n rows equal to ``target``? Hotelling's T2 referred to its
    studentized bootstrap: the rows resampled with replacement ``n_boot`` times, each
    resample's T2 about the rows' own mean; ``p = (1 + #{T2* >= T2}) / (n_boot + 1)``.
    Where the rows are skewed (jackknife pseudo-values of a fitted width) F(p, n - p)
    rejects too often; this reference does not (conservative at 5-10 rows: docs/method.md
    §6).

    Returns
    -------
    T2, p_value
        NaN when n <= p.

    Examples
    --------
    >>> rng = np.random.default_rng(0)
    >>> x = rng.standard_normal((12, 2))
    >>> bool(hotelling_bootstrap(x, [0.0, 0.0], n_boot=499, rng=rng)[1] > 0.05)
    True
    >>> hotelling_bootstrap(x + 3.0, [0.0, 0.0], n_boot=499, rng=rng)[1]
    0.002
    """
    x = np.asarray(values, dtype=float)
    t = np.asarray(target, dtype=float)
    n, p = x.shape
    if n <= p:
        return float("nan"), float("nan")
    observed = float(_t2(x, t))
    resampled = _t2(x[rng.integers(n, size=(n_boot, n))], x.mean(axis=0))
    return observed, float((1 + np.sum(resampled >= observed)) / (n_boot + 1))


def hotelling_bootstrap_power(values: ArrayLike, sds: float, level: float, *,
                              n_mc: int = 400, n_boot: int = 199, seed: int = 0) -> float:
    """Power of :func:`hotelling_bootstrap` at ``level`` against a mean shifted by
    ``sds`` SDs in every number, for Gaussian rows with the covariance of ``values``
    (as many rows; ``n_mc`` Monte-Carlo cohorts, ``n_boot`` resamples each, stream
    ``seed``).

    Examples
    --------
    >>> x = np.random.default_rng(1).standard_normal((10, 2))
    >>> hotelling_bootstrap_power(x, 0.0, 0.05) < 0.08
    True
    """
    x = np.asarray(values, dtype=float)
    n, p = x.shape
    if n <= p:
        return float("nan")
    cov = np.atleast_2d(np.cov(x, rowvar=False))
    sd = np.sqrt(np.diag(cov))
    chol = np.linalg.cholesky(cov + 1e-12 * np.diag(sd ** 2))
    rng = np.random.default_rng(seed)
    rows = rng.standard_normal((n_mc, n, p)) @ chol.T + sds * sd  # the null mean: 0
    observed = _t2(rows, np.zeros(p))
    idx = rng.integers(n, size=(n_mc, n_boot, n))
    resampled = _t2(np.take_along_axis(rows[:, None, :, :], idx[..., None], axis=2),
                    rows.mean(axis=1)[:, None, :])
    pvals = (1 + np.sum(resampled >= observed[:, None], axis=1)) / (n_boot + 1)
    return float(np.mean(pvals <= level))


def rank_predictive(samples: ArrayLike, target: ArrayLike) -> tuple[float, int, int, float]:
    """Is ``target`` a plausible new draw from the distribution of ``samples``, by its
    rank?

    The n draws and the target are pooled (n + 1 rows); each row's score is its squared
    Mahalanobis distance from the pooled mean in the pooled covariance, a symmetric
    function of the rows, so under the null (the target exchangeable with the draws:
    one more realisation) the target's rank among the n + 1 scores is uniform and
    ``p = #{scores >= the target's} / (n + 1)`` has level at most alpha for any
    distribution (a conformal p-value; the smallest p is 1 / (n + 1)).

    Returns
    -------
    score, rank, n_total, p_value
        The target's score, its rank from the top (1: the most extreme), n + 1, and p.
        NaN score and p when n <= p (too few draws for the covariance).

    Examples
    --------
    >>> draws = np.random.default_rng(0).standard_normal((19, 2))
    >>> rank_predictive(draws, [9.0, 9.0])[1:]  # the most extreme of 20: p = 1 / 20
    (1, 20, 0.05)
    >>> bool(rank_predictive(draws, [0.0, 0.0])[3] > 0.5)
    True
    """
    x = np.asarray(samples, dtype=float)
    t = np.asarray(target, dtype=float)
    if x.ndim != 2 or t.shape != (x.shape[1],):
        raise ValueError(f"samples must be (n, p) and target (p,), got {x.shape} and {t.shape}")
    n, p = x.shape
    if n <= p:
        return float("nan"), 0, n + 1, float("nan")
    z = np.vstack([x, t])
    d = z - z.mean(axis=0)
    scores = np.einsum("ij,jk,ik->i", d, np.linalg.pinv(np.cov(z, rowvar=False)), d)
    rank = int(np.sum(scores >= scores[-1] * (1 - 1e-12)))
    return float(scores[-1]), rank, n + 1, rank / (n + 1)


def rank_predictive_power(samples: ArrayLike, sds: float, level: float, *,
                          n_mc: int = 2000, seed: int = 0) -> float:
    """Power of :func:`rank_predictive` at ``level`` against a new draw shifted by
    ``sds`` SDs in every number, for Gaussian draws with the covariance of ``samples``
    (as many draws as ``samples`` has rows; ``n_mc`` Monte-Carlo cohorts of ``seed``).
    Zero when even the smallest p, 1 / (n + 1), exceeds ``level``.

    Examples
    --------
    >>> x = np.random.default_rng(1).standard_normal((20, 2))
    >>> rank_predictive_power(x, 0.0, 0.05, n_mc=4000) < 0.07
    True
    >>> rank_predictive_power(x[:10], 3.0, 0.05)
    0.0
    """
    x = np.asarray(samples, dtype=float)
    n, p = x.shape
    if n <= p:
        return float("nan")
    if 1.0 / (n + 1) > level:
        return 0.0
    cov = np.atleast_2d(np.cov(x, rowvar=False))
    sd = np.sqrt(np.diag(cov))
    chol = np.linalg.cholesky(cov + 1e-12 * np.diag(sd ** 2))
    rng = np.random.default_rng(seed)
    hits = 0
    for _ in range(n_mc):
        draws = rng.standard_normal((n, p)) @ chol.T
        new = chol @ rng.standard_normal(p) + sds * sd
        hits += rank_predictive(draws, new)[3] <= level
    return hits / n_mc


def hotelling_one_sample(values: ArrayLike, target: ArrayLike
                         ) -> tuple[float, int, int, float, float]:
    """Is the mean of n vectors (rows of ``values``) equal to ``target``, with their
    covariance estimated from the same rows?

    ``T2 = n (m - t)' S^-1 (m - t)`` with the rows' mean m and covariance S;
    ``F = T2 (n - p) / (p (n - 1))`` follows F(p, n - p) for Gaussian rows, so the
    estimation of S is in the reference distribution (a chi2(p) reference, S treated as
    known, rejects far too often at n = 10). Rows may be jackknife pseudo-values of a
    statistic (:func:`~gaitfractal.estimators.cohort.cohort_jackknife`).

    Returns
    -------
    F, df1, df2, p_value
        NaN statistic and p when n <= p.

    Examples
    --------
    >>> rows = np.random.default_rng(0).standard_normal((10, 2))
    >>> F, df1, df2, p = hotelling_one_sample(rows, [0.0, 0.0])
    >>> (df1, df2), bool(p > 0.05)
    ((2, 8), True)
    >>> bool(hotelling_one_sample(rows + 3.0, [0.0, 0.0])[3] < 1e-3)
    True
    """
    x = np.asarray(values, dtype=float)
    t = np.asarray(target, dtype=float)
    if x.ndim != 2 or t.shape != (x.shape[1],):
        raise ValueError(f"values must be (n, p) and target (p,), got {x.shape} and {t.shape}")
    n, p = x.shape
    if n <= p:
        return float("nan"), p, n - p, float("nan")
    cov = np.atleast_2d(np.cov(x, rowvar=False))
    d = x.mean(axis=0) - t
    t2 = n * float(d @ np.linalg.pinv(cov) @ d)
    stat = t2 * (n - p) / (p * (n - 1))
    return stat, p, n - p, _f_sf(stat, p, n - p)


def holm(p_values: ArrayLike) -> np.ndarray:
    """Holm's step-down adjustment of several p-values (family-wise error at any
    dependence); NaN stays NaN.

    Examples
    --------
    >>> holm([0.01, 0.04, 0.03]).round(3).tolist()
    [0.03, 0.06, 0.06]
    """
    p = np.asarray(p_values, dtype=float)
    out = np.full(p.shape, np.nan)
    ok = np.flatnonzero(np.isfinite(p))
    order = ok[np.argsort(p[ok], kind="stable")]
    m, running = order.size, 0.0
    for i, j in enumerate(order):
        running = max(running, min(1.0, (m - i) * p[j]))
        out[j] = running
    return out


def wilson_interval(successes: int, n: int, level: float = 0.95) -> tuple[float, float]:
    """Wilson score interval of a binomial proportion (a coverage, a level).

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
    z = normal_quantile((1 + level) / 2)
    p = successes / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z / (1 + z * z / n) * np.sqrt(p * (1 - p) / n + z * z / (4 * n * n))
    return float(max(0.0, centre - half)), float(min(1.0, centre + half))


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


def t_quantile(p: float, df: float) -> float:
    """The p quantile of Student's t with ``df`` degrees of freedom.

    Examples
    --------
    >>> round(t_quantile(0.975, 9), 3)
    2.262
    """
    return float(scipy.special.stdtrit(df, p))


def _finite(x: ArrayLike) -> np.ndarray:
    """The finite values of ``x`` as a float array (missing values are left out)."""
    v = np.asarray(x, dtype=float)
    return v[np.isfinite(v)]


def t_interval(x: ArrayLike, ci: float) -> tuple[float, float, float]:
    """The mean of ``x`` and its ``ci`` interval with Student's t quantile (n - 1 df):
    valid at small n for roughly Gaussian data, where a percentile bootstrap
    undercovers. NaN interval with fewer than 2 finite values.

    Examples
    --------
    >>> m, lo, hi = t_interval([1.0, 2.0, 3.0], 0.95)
    >>> m, round(lo, 3), round(hi, 3)
    (2.0, -0.484, 4.484)
    """
    v = _finite(x)
    if v.size == 0:
        return float("nan"), float("nan"), float("nan")
    m = float(v.mean())
    if v.size < 2:
        return m, float("nan"), float("nan")
    half = t_quantile(0.5 + ci / 2, v.size - 1) * float(v.std(ddof=1)) / np.sqrt(v.size)
    return m, float(m - half), float(m + half)


def welch_interval(a: ArrayLike, b: ArrayLike, ci: float) -> tuple[float, float, float]:
    """``mean(b) - mean(a)`` and its Welch interval (unequal variances,
    Welch-Satterthwaite degrees of freedom). NaN interval when a group has fewer than 2
    values (its variance is unknown).

    Examples
    --------
    >>> d, lo, hi = welch_interval([1.0, 2.0, 3.0], [4.0, 5.0, 6.0, 7.0], 0.95)
    >>> d, bool(lo > 0)
    (3.5, True)
    """
    xa, xb = _finite(a), _finite(b)
    if xa.size == 0 or xb.size == 0:
        return float("nan"), float("nan"), float("nan")
    d = float(xb.mean() - xa.mean())
    if xa.size < 2 or xb.size < 2:
        return d, float("nan"), float("nan")
    va, vb = xa.var(ddof=1) / xa.size, xb.var(ddof=1) / xb.size
    se = float(np.sqrt(va + vb))
    if se == 0:
        return d, d, d
    df = (va + vb) ** 2 / (va ** 2 / (xa.size - 1) + vb ** 2 / (xb.size - 1))
    half = t_quantile(0.5 + ci / 2, df) * se
    return d, float(d - half), float(d + half)


@dataclass(frozen=True)
class PermutationResult:
    """A permutation test's two-sided p-value and what it could show.

    Attributes
    ----------
    p : float
        Exact: the fraction of all arrangements whose |statistic| is at least the
        observed one (the observed included). Monte Carlo: ``(1 + k) / (B + 1)`` with k
        of B random arrangements at least as extreme (valid at any B).
    exact : bool
        Every arrangement was enumerated.
    arrangements : int
        How many arrangements exist (exact) or were drawn (Monte Carlo, B).
    floor : float
        The smallest p the test can give on these data: below ``alpha`` it cannot
        reject, whatever the effect (e.g. 0.1 for 3 against 3 subjects).
    """

    p: float
    exact: bool
    arrangements: int
    floor: float

    def text(self) -> str:
        """The p-value as printed: "p < 1/(B+1)" at a Monte Carlo test's floor, and an
        exact test's smallest possible p beside its p.

        Examples
        --------
        >>> PermutationResult(1 / 1000, False, 999, 1 / 1000).text()
        'p < 0.001, Monte Carlo over 999 arrangements'
        >>> PermutationResult(0.1, True, 20, 0.1).text()
        'p = 0.1, exact over 20 arrangements (the smallest possible p)'
        """
        if self.exact:
            tail = " (the smallest possible p)" if self.p <= self.floor else (
                f" (smallest possible {self.floor:.2g})")
            return f"p = {self.p:.2g}, exact over {self.arrangements} arrangements{tail}"
        head = (f"p < {1 / (self.arrangements + 1):.2g}" if self.p <= self.floor
                else f"p = {self.p:.2g}")
        return f"{head}, Monte Carlo over {self.arrangements} arrangements"


def _count_extreme(stats: np.ndarray, observed: float) -> int:
    scale = max(1.0, float(np.max(np.abs(stats))), abs(observed))
    return int(np.count_nonzero(np.abs(stats) >= abs(observed) - 1e-12 * scale))


def _result(stats: np.ndarray, observed: float, exact: bool) -> PermutationResult:
    k = _count_extreme(stats, observed)
    if exact:
        floor = _count_extreme(stats, float(np.max(np.abs(stats)))) / stats.size
        return PermutationResult(k / stats.size, True, int(stats.size), floor)
    return PermutationResult((k + 1) / (stats.size + 1), False, int(stats.size),
                             1 / (stats.size + 1))


def permutation_test(a: ArrayLike, b: ArrayLike, *, n_perm: int,
                     rng: np.random.Generator) -> PermutationResult:
    """Two groups of different subjects: is ``mean(b) - mean(a)`` larger in size than
    when the subjects' group labels are shuffled?

    Exact (every split of the pooled subjects into groups of the two sizes) when there
    are at most ``n_perm`` splits, else ``n_perm`` random splits. Valid at any size under
    exchangeability (the two groups' distributions equal), heavy tails included; with few
    subjects it cannot reject (:attr:`PermutationResult.floor`).

    Examples
    --------
    >>> r = permutation_test([1.0, 2.0, 3.0], [4.0, 5.0, 6.0], n_perm=999,
    ...                      rng=np.random.default_rng(0))
    >>> r.exact, r.arrangements, r.p
    (True, 20, 0.1)
    """
    xa, xb = _finite(a), _finite(b)
    if xa.size == 0 or xb.size == 0:
        raise ValueError("each group needs at least one finite value.")
    pooled = np.concatenate([xa, xb])
    n, na = pooled.size, xa.size
    total = pooled.sum()
    observed = float(xb.mean() - xa.mean())
    exact = comb(n, na) <= n_perm
    if exact:
        idx = np.array(list(combinations(range(n), na)), dtype=np.intp)
    else:
        idx = np.argsort(rng.random((n_perm, n)), axis=1)[:, :na]
    sa = pooled[idx].sum(axis=1)
    stats = (total - sa) / (n - na) - sa / na
    return _result(stats, observed, exact)


def sign_flip_test(d: ArrayLike, *, n_perm: int, rng: np.random.Generator
                   ) -> PermutationResult:
    """Paired differences (one per subject): is their mean larger in size than with
    random signs? Exact (all 2^n sign patterns) when 2^n <= ``n_perm``, else ``n_perm``
    random patterns; valid when a difference is as likely to be negative as positive
    under the null (symmetric), heavy tails included.

    Examples
    --------
    >>> r = sign_flip_test([0.5, 0.4, 0.6, 0.7], n_perm=999, rng=np.random.default_rng(0))
    >>> r.exact, r.arrangements, r.p
    (True, 16, 0.125)
    """
    x = _finite(d)
    if x.size == 0:
        raise ValueError("need at least one finite difference.")
    n = x.size
    exact = 2 ** n <= n_perm
    if exact:
        signs = 1 - 2 * ((np.arange(2 ** n)[:, None] >> np.arange(n)) & 1)
    else:
        signs = rng.choice(np.array([-1, 1]), size=(n_perm, n))
    stats = (signs * x).mean(axis=1)
    return _result(stats, float(x.mean()), exact)


def _chi2_sf(x: float, df: int) -> float:
    """P(chi2(df) > x); 1 below the support (a round-off negative quadratic form)."""
    return float(scipy.special.chdtrc(df, max(x, 0.0)))


def _f_sf(x: float, dfn: int, dfd: int) -> float:
    """P(F(dfn, dfd) > x); 1 below the support."""
    return float(scipy.special.fdtrc(dfn, dfd, max(x, 0.0)))
