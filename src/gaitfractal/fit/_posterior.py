"""The inference engine's data side: an emulated synthetic likelihood, posterior sampling
and its diagnostics (docs/method.md §4.3).

A condition's data are the per-subject statistic vectors ``y_i = (h0, log sigma, alpha,
log cv)`` (a subject's records averaged first), with the subjects' raw lengths and the
condition's pace f0. Given a parameter vector, the emulator predicts each subject's mean
``m_i`` and one-series covariance ``Sigma_i`` at that subject's length; the model's
cohort mean is ``mu = mean_i m_i``.

Likelihood of the observed mean ``ybar`` (``d = ybar - mu``):

* ``covariance="data"`` (the default when there are at least k + 2 subjects for k
  statistics): the subjects' own covariance S (ddof 1) carries their correlation and how
  much they differ. S is estimated from the same few subjects, so the likelihood is the
  one that integrates over it (Jeffreys prior on the covariance): the multivariate t
  kernel ``-(nu / 2) log(1 + n d' (S + n E)^-1 d / (n - 1))``. With ``nu = n`` and
  E = 0 it is the exact marginal of the mean under the Jeffreys prior (every one of the
  k dimensions of the mean free); when the parameters span only q < k dimensions of it,
  ``nu = n - k + q`` keeps the intervals at their level (measured: coverage of the 95 %
  interval 0.94-0.96 for q = 1 at n = 6-20 subjects and k = 3-4 statistics, where
  ``nu = n`` gives 0.75-0.93; docs/method.md §4.3);
* ``covariance="model"`` (fewer subjects, or one subject's records): the Gaussian with
  the emulator's covariance of the mean ``mean_i Sigma_i / n + E``.

E is the emulator's own error covariance, measured on held-out replicated points
(:func:`emulator_error`); it is added in both cases. The parameters are sampled as logs
in a box; the prior is uniform on the box, or, for the columns a :class:`Problem` names
``linear``, uniform in the parameter itself (density proportional to ``exp(column)``:
A's with ``engine_A_prior`` = uniform, docs/method.md §4.3); a point outside the box
has log density -inf. A posterior summary flags an end of the box the data do not
exclude (the marginal posterior over the prior there at least ``exp(-3.84 / 2)`` of its
largest value, as a 95 % likelihood-ratio bound would allow) and extends that interval
to the end: there it is only a bound.

Sampling is emcee's ensemble sampler (vectorised log density) with differential-
evolution moves (80 % DE, 20 % DE snooker: on 24 prior-drawn cohorts the largest R-hat
fell from 4.2 with the default stretch move to 2.05), its walkers started at the best of
a Sobol set of prior draws. The diagnostics returned with every
posterior: the mean acceptance fraction, the largest integrated autocorrelation time
(emcee's estimate), the effective sample size, and the Gelman-Rubin R-hat of the walkers'
halves.

Examples
--------
>>> prob = Problem(("a",), np.array([-5.0]), np.array([5.0]),
...                lambda t: -0.5 * ((t[:, 0] - 1.0) / 0.5) ** 2)
>>> post = sample_posterior(prob, n_walkers=16, n_steps=600, burn=200, seed=1)
>>> round(float(np.median(post.samples[:, 0])), 1), round(float(post.samples[:, 0].std()), 1)
(1.0, 0.5)
"""

from __future__ import annotations

import functools
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np
import pandas as pd
from numpy.typing import NDArray

from gaitfractal import rng as seed_streams
from gaitfractal.estimators.stats import chi2_quantile
from gaitfractal.fit._emulator import Emulator
from gaitfractal.vocabulary import ENGINE_PARAMS

__all__ = [
    "COVARIANCES",
    "ConditionStats",
    "Posterior",
    "Problem",
    "condition_loglik",
    "condition_stats",
    "emulator_error",
    "full_log_params",
    "model_mean",
    "model_moments",
    "open_ends",
    "prior_sd",
    "sample_posterior",
]

#: How a condition's likelihood treats the covariance of the observed mean.
COVARIANCES = ("data", "model")


@dataclass(frozen=True, eq=False)
class ConditionStats:
    """The observed side of one condition for the engine.

    Attributes
    ----------
    label : str
        The condition's name.
    y : ndarray, shape (n_subjects, k)
        Per-subject statistic vectors (records averaged per subject).
    lengths : ndarray, shape (n_subjects,)
        The subjects' raw series lengths (mean over their records).
    f0 : float
        The condition's pace, 1 / mean stride (Hz).
    """

    label: str
    y: NDArray[np.float64]
    lengths: NDArray[np.float64]
    f0: float

    @property
    def n(self) -> int:
        return int(self.y.shape[0])

    @functools.cached_property
    def mean(self) -> NDArray[np.float64]:
        """The observed mean statistics (over subjects)."""
        return self.y.mean(axis=0)

    @functools.cached_property
    def mean_cov(self) -> NDArray[np.float64]:
        """The subjects' covariance of the mean, S / n (ddof 1; needs two subjects)."""
        return np.cov(self.y, rowvar=False, ddof=1) / self.n

    def covariance(self, choice: str = "") -> str:
        """The likelihood's covariance: ``choice``, or "" for the default ("data" from
        k + 2 subjects on, else "model")."""
        if choice and choice not in COVARIANCES:
            raise ValueError(f"covariance must be one of {COVARIANCES} or '', got {choice!r}.")
        if choice == "data" and self.n < self.y.shape[1] + 2:
            raise ValueError(f"condition {self.label}: covariance='data' needs at least "
                             f"{self.y.shape[1] + 2} subjects, it has {self.n}; use 'model'.")
        return choice or ("data" if self.n >= self.y.shape[1] + 2 else "model")


def _emulator_x(phi: NDArray, cond: ConditionStats) -> NDArray:
    """Emulator inputs (points x subjects, d) for log-parameter rows ``phi`` (points, 4)."""
    m, n = phi.shape[0], cond.n
    x = np.empty((m, n, phi.shape[1] + 2))
    x[:, :, :phi.shape[1]] = phi[:, None, :]
    x[:, :, -2] = np.log(cond.lengths)[None, :]
    x[:, :, -1] = cond.f0
    return x.reshape(m * n, -1)


def model_moments(em: Emulator, phi: NDArray, cond: ConditionStats
                  ) -> tuple[NDArray, NDArray]:
    """The model's cohort mean (points, k) and mean one-series covariance (points, k, k)."""
    mean, cov = em.predict(_emulator_x(phi, cond))
    m, k = phi.shape[0], mean.shape[1]
    return (mean.reshape(m, cond.n, k).mean(axis=1),
            cov.reshape(m, cond.n, k, k).mean(axis=1))


def model_mean(em: Emulator, phi: NDArray, cond: ConditionStats) -> NDArray:
    """The model's cohort mean (points, k) alone (the data-covariance likelihood needs
    no variance)."""
    mean = em.mean(_emulator_x(phi, cond))
    return mean.reshape(phi.shape[0], cond.n, mean.shape[1]).mean(axis=1)


def condition_loglik(em: Emulator, phi: NDArray, cond: ConditionStats, error: NDArray, *,
                     covariance: str = "", n_free: int | None = None,
                     error_scale: float = 0.0) -> NDArray[np.float64]:
    """Log likelihood of one condition's observed mean at log-parameter rows ``phi``.

    Parameters
    ----------
    em : Emulator
    phi : ndarray, shape (points, 4)
        log (A, gamma, r0, C).
    cond : ConditionStats
    error : ndarray, shape (k, k)
        The emulator's error covariance (:func:`emulator_error`).
    covariance : {"", "data", "model"}
        See the module docstring.
    n_free : int, optional
        Parameters of the condition's mean that the data determine (default: all k); the
        t kernel's exponent is ``(n - k + n_free) / 2`` (see the module docstring).
    error_scale : float
        A further emulator error of ``error_scale`` one-series SDs: ``error_scale**2``
        times the model's one-series covariance at each point is added (the global
        emulator's error, stated rather than measured: docs/method.md §4.3).
    """
    phi = np.atleast_2d(phi)
    n = cond.n
    if cond.covariance(covariance) == "data":
        k = cond.mean.shape[0]
        nu = n - k + (k if n_free is None else min(max(float(n_free), 1.0), k))
        if error_scale > 0:
            # the covariance varies with phi: solve per point, keep its log determinant
            mu, sigma = model_moments(em, phi, cond)
            d = cond.mean[None, :] - mu
            V = cond.mean_cov[None] + error[None] + error_scale ** 2 * sigma
            t2 = np.einsum("pi,pi->p", d, np.linalg.solve(V, d[:, :, None])[:, :, 0])
            return -0.5 * nu * np.log1p(t2 / (n - 1)) - 0.5 * np.linalg.slogdet(V)[1]
        d = cond.mean[None, :] - model_mean(em, phi, cond)
        t2 = np.einsum("pi,ij,pj->p", d, np.linalg.inv(cond.mean_cov + error), d)
        return -0.5 * nu * np.log1p(t2 / (n - 1))
    mu, sigma = model_moments(em, phi, cond)
    d = cond.mean[None, :] - mu
    V = sigma * (1.0 / n + error_scale ** 2) + error[None]
    # a covariance that is not positive definite (a corner of the box where the
    # emulator's variances degenerate) gives a log likelihood of -inf, not an error
    good = np.linalg.eigvalsh(V)[:, 0] > 0
    out = np.full(phi.shape[0], -np.inf)
    if good.any():
        chol = np.linalg.cholesky(V[good])
        z = np.linalg.solve(chol, d[good][:, :, None])[:, :, 0]
        logdet = 2.0 * np.log(np.diagonal(chol, axis1=1, axis2=2)).sum(axis=1)
        out[good] = -0.5 * np.einsum("pi,pi->p", z, z) - 0.5 * logdet
    return out


def emulator_error(em: Emulator, x: NDArray, y: NDArray, groups: NDArray
                   ) -> tuple[NDArray[np.float64], pd.DataFrame]:
    """The emulator's error covariance from held-out replicated points.

    Parameters
    ----------
    em : Emulator
    x : ndarray, shape (n, d)
        Inputs of held-out series (not used to fit ``em``), several per point.
    y : ndarray, shape (n, k)
        Their statistics.
    groups : ndarray, shape (n,)
        Which point each series replicates.

    Returns
    -------
    error : ndarray, shape (k, k)
        ``mean_j e_j e_j' - mean_j Sigma_j / R_j`` (projected onto the positive
        semidefinite matrices), where ``e_j`` is point j's replicate mean minus the
        emulator's mean: the part of the emulator's error that replicate noise does not
        explain.
    table : DataFrame
        Per statistic: the RMS error of the emulator's mean in units of one series' SD
        (noise removed: ``sqrt(error_kk / mean Sigma_kk)``), the raw RMS of ``e`` in those
        units, the points and replicates.
    """
    good = np.all(np.isfinite(y), axis=1)
    x, y, groups = x[good], y[good], np.asarray(groups)[good]
    keys = np.unique(groups)
    E, noise, raw, var = [], [], [], []
    for g in keys:
        sel = groups == g
        mean, cov = em.predict(x[sel][:1])
        e = y[sel].mean(axis=0) - mean[0]
        E.append(np.outer(e, e))
        noise.append(cov[0] / sel.sum())
        raw.append(e ** 2)
        var.append(np.diag(cov[0]))
    err = np.mean(E, axis=0) - np.mean(noise, axis=0)
    w, v = np.linalg.eigh(0.5 * (err + err.T))
    err = (v * np.maximum(w, 0.0)) @ v.T
    sd = np.sqrt(np.mean(var, axis=0))
    table = pd.DataFrame({
        "error_sd": np.sqrt(np.diag(err)) / sd,
        "raw_rms_sd": np.sqrt(np.mean(raw, axis=0)) / sd,
        "points": len(keys),
        "replicates": int(round(good.sum() / max(len(keys), 1))),
    })
    return err, table


@dataclass(frozen=True, eq=False)
class Problem:
    """A posterior to sample: named parameters, a uniform prior box, a log likelihood.

    ``loglik`` takes rows of parameters (points, d) inside the box and returns (points,).
    ``candidates`` (points, d), optional: further points the sampler's start considers
    beside its prior draws (where the likelihood's support is a small part of the box).
    ``linear`` (d bools), optional: columns (sampled as logs) whose prior is uniform in
    the parameter itself, not in its log.
    """

    names: tuple[str, ...]
    lo: NDArray[np.float64]
    hi: NDArray[np.float64]
    loglik: Callable[[NDArray], NDArray]
    candidates: NDArray[np.float64] | None = None
    linear: tuple[bool, ...] | None = None

    def log_prior(self, theta: NDArray) -> NDArray[np.float64]:
        """The prior's log density inside the box, up to a constant."""
        return _log_prior(np.atleast_2d(theta), self.linear)

    def log_density(self, theta: NDArray) -> NDArray[np.float64]:
        theta = np.atleast_2d(theta)
        inside = np.all((theta >= self.lo) & (theta <= self.hi), axis=1)
        out = np.full(theta.shape[0], -np.inf)
        if inside.any():
            ll = np.asarray(self.loglik(theta[inside]), dtype=float)
            ll = ll + self.log_prior(theta[inside])
            out[inside] = np.where(np.isfinite(ll), ll, -np.inf)
        return out


def _log_prior(theta: NDArray, linear: Sequence[bool] | None) -> NDArray[np.float64]:
    """Log prior density (up to a constant) of log-parameter rows: the Jacobian
    ``sum of the linear columns`` (a prior uniform in x is ``exp(log x)`` in log x)."""
    if not linear or not any(linear):
        return np.zeros(theta.shape[0])
    return theta[:, np.asarray(linear, dtype=bool)].sum(axis=1)


def _prior_mass(edges: NDArray, linear: bool) -> NDArray[np.float64]:
    """The prior's (unnormalised) mass between consecutive ``edges`` of a column."""
    return np.diff(np.exp(edges - edges[-1])) if linear else np.diff(edges)


def prior_sd(lo: float, hi: float, linear: bool) -> float:
    """SD of a sampled log parameter under its prior on [lo, hi]: uniform (width /
    sqrt 12), or uniform in the parameter (a truncated exponential in the log:
    ``sqrt(1 - w^2 / (4 sinh^2(w / 2)))`` for the width w).

    Examples
    --------
    >>> round(prior_sd(0.0, 1.0, False), 4), round(prior_sd(0.0, 1e-3, True) * 12 ** 0.5 / 1e-3, 4)
    (0.2887, 1.0)
    """
    w = float(hi - lo)
    if not linear or w <= 0:
        return float(w / np.sqrt(12.0))
    return float(np.sqrt(max(1.0 - (w / 2) ** 2 / np.sinh(w / 2) ** 2, 0.0)))


#: A box end counts as not excluded by the data when the marginal posterior over the
#: prior there is at least this fraction of its largest value (a 95 % likelihood-ratio
#: bound, exp(-chi2_1(0.95) / 2)) ...
EDGE_RATIO = float(np.exp(-0.5 * chi2_quantile(0.95, 1)))
#: ... on this many bins across the box.
EDGE_BINS = 40


def open_ends(x: NDArray, lo: float, hi: float, linear: bool = False,
              bins: int = EDGE_BINS) -> tuple[bool, bool]:
    """Whether the data leave each end of a parameter's box open: the marginal
    posterior (draws ``x``) over the prior, on ``bins`` bins of [lo, hi], reaches
    :data:`EDGE_RATIO` of its largest value in the end bin.

    Examples
    --------
    >>> gen = np.random.default_rng(0)
    >>> open_ends(gen.uniform(0, 3, 20000), 0.0, 10.0)
    (True, False)
    >>> open_ends(gen.normal(5, 0.5, 20000), 0.0, 10.0)
    (False, False)
    """
    edges = np.linspace(lo, hi, bins + 1)
    like = np.histogram(x, edges)[0] / _prior_mass(edges, linear)
    top = like.max()
    if not top > 0:
        return False, False
    return bool(like[0] >= EDGE_RATIO * top), bool(like[-1] >= EDGE_RATIO * top)


@dataclass(frozen=True, eq=False)
class Posterior:
    """Posterior draws and the sampler's diagnostics."""

    names: tuple[str, ...]
    samples: NDArray[np.float64]
    lo: NDArray[np.float64]
    hi: NDArray[np.float64]
    diagnostics: dict[str, float] = field(default_factory=dict)
    linear: tuple[bool, ...] | None = None

    def summary(self, ci: float = 0.95, *, prior_ratio: float = 0.7) -> pd.DataFrame:
        """Per parameter: median, the central ``ci`` interval, the posterior SD over the
        prior's (:func:`prior_sd`), ``prior_only`` when that ratio exceeds
        ``prior_ratio`` (the data barely narrowed the prior), and ``prior_edge`` when
        the data leave an end of the box open (:func:`open_ends`): the interval then
        runs to that end (it is only a bound there); all on the sampled scale."""
        q = np.quantile(self.samples, [0.5, (1 - ci) / 2, (1 + ci) / 2], axis=0)
        linear = self.linear or (False,) * len(self.names)
        sd0 = np.array([prior_sd(a, b, lin)
                        for a, b, lin in zip(self.lo, self.hi, linear, strict=True)])
        ratio = self.samples.std(axis=0) / sd0
        ends = np.array([open_ends(self.samples[:, j], self.lo[j], self.hi[j], linear[j])
                         for j in range(len(self.names))]).reshape(-1, 2)
        low = np.where(ends[:, 0], self.lo, q[1])
        high = np.where(ends[:, 1], self.hi, q[2])
        return pd.DataFrame({"param": self.names, "median": q[0], "low": low, "high": high,
                             "sd_over_prior": ratio, "prior_only": ratio > prior_ratio,
                             "prior_edge": ends.any(axis=1)})


def profile_interval(problem: Problem, draws: NDArray, j: int, *, points: int = 25,
                     pad: float = 0.3, level: float = 0.95) -> tuple[float, float, float,
                                                                     pd.DataFrame]:
    """The profile likelihood of column ``j``: a prior-free cross-check of its interval.

    On ``points`` values across the draws' range of column ``j`` (widened by ``pad`` of
    that range on each side, inside the box), the log likelihood is maximised over the
    other columns (Nelder-Mead from the best of the 200 draws nearest that value). The
    interval is where twice the drop from the largest value stays within
    ``chi2_1(level)``, its ends interpolated linearly between grid values (a grid end
    where the drop never gets there).

    Returns
    -------
    mle, low, high : float
        The grid value of the largest profile, and the interval's ends (column ``j``'s
        scale, as sampled).
    table : DataFrame
        ``value`` and ``drop`` (twice the log-likelihood drop) per grid value.

    Examples
    --------
    >>> cov = np.array([[1.0, 0.8], [0.8, 1.0]])
    >>> inv = np.linalg.inv(cov)
    >>> ll = lambda t: -0.5 * np.einsum("pi,ij,pj->p", t, inv, t)
    >>> prob = Problem(("x", "y"), np.full(2, -8.0), np.full(2, 8.0), ll)
    >>> draws = np.random.default_rng(1).multivariate_normal([0, 0], cov, 4000)
    >>> mle, low, high, _ = profile_interval(prob, draws, 0, points=41)
    >>> abs(low + 1.96) < 0.02 and abs(high - 1.96) < 0.02
    True
    """
    x = np.asarray(draws, dtype=float)
    others = [k for k in range(x.shape[1]) if k != j]
    ll = np.asarray(problem.loglik(x), dtype=float)
    a, b = float(x[:, j].min()), float(x[:, j].max())
    grid = np.unique(np.clip(np.linspace(a - pad * (b - a), b + pad * (b - a), points),
                             problem.lo[j], problem.hi[j]))

    def negll(rest: NDArray, v: float) -> float:
        theta = np.insert(rest, j, v)[None, :]
        if np.any(theta < problem.lo) or np.any(theta > problem.hi):
            return np.inf
        out = float(problem.loglik(theta)[0])
        return -out if np.isfinite(out) else np.inf

    from scipy.optimize import minimize  # here: half a second a fit without profiles skips

    prof = np.empty(grid.size)
    for i, v in enumerate(grid):
        near = np.argsort(np.abs(x[:, j] - v))[:200]
        best = near[np.argmax(np.where(np.isfinite(ll[near]), ll[near], -np.inf))]
        with np.errstate(invalid="ignore"):  # simplex vertices outside the box: inf
            res = minimize(negll, x[best, others], args=(v,), method="Nelder-Mead",
                                    options={"maxiter": 4000, "xatol": 1e-4, "fatol": 1e-4,
                                             "adaptive": True})
        prof[i] = -min(res.fun, negll(x[best, others], v))
    drop = 2.0 * (prof.max() - prof)
    cut = chi2_quantile(level, 1)
    top = int(np.argmax(prof))
    inside = drop <= cut

    def end(step: int) -> float:
        i = top
        while 0 <= i + step < grid.size and inside[i + step]:
            i += step
        if not 0 <= i + step < grid.size:
            return float(grid[i])
        k = i + step  # first value outside: interpolate the crossing
        return float(grid[i] + (cut - drop[i]) / (drop[k] - drop[i]) * (grid[k] - grid[i]))

    return (float(grid[top]), end(-1), end(1),
            pd.DataFrame({"value": grid, "drop": drop}))


def _start(problem: Problem, n_walkers: int, gen: np.random.Generator) -> NDArray:
    from scipy.stats import qmc  # here: scipy.stats costs a second to import

    d = len(problem.names)
    u = qmc.Sobol(d, scramble=True, seed=gen).random(1024)
    pts = problem.lo + u * (problem.hi - problem.lo)
    if problem.candidates is not None:
        pts = np.vstack([pts, np.clip(problem.candidates, problem.lo, problem.hi)])
    lp = problem.log_density(pts)
    best = pts[np.argsort(-lp)[:n_walkers]]
    if not np.isfinite(problem.log_density(best)).all():
        raise ValueError("no finite log density at the best prior draws: the data are "
                         "outside what the design's box can produce.")
    return best


def _rhat(chain: NDArray) -> float:
    """Gelman-Rubin R-hat over the walkers' first and second halves (max over params)."""
    n = chain.shape[0] // 2
    halves = np.concatenate([chain[:n], chain[n:2 * n]], axis=1)  # (n, 2 walkers, d)
    means = halves.mean(axis=0)
    W = halves.var(axis=0, ddof=1).mean(axis=0)
    B = n * means.var(axis=0, ddof=1)
    return float(np.max(np.sqrt(((n - 1) / n * W + B / n) / W)))


def sample_posterior(problem: Problem, *, n_walkers: int, n_steps: int, burn: int,
                     seed: int, key: int = 0, start: NDArray | None = None) -> Posterior:
    """Sample ``problem`` with emcee; draws after ``burn`` steps, all walkers pooled.

    ``seed`` and ``key`` name the stream ("posterior") of the walkers' start and moves.
    The walkers start at the best of a Sobol set of prior draws (and of the problem's
    ``candidates``), or, given ``start``, in a
    small ball (2 % of the box) around it (when ``start`` has no finite density, at the
    best prior draws).
    """
    d = len(problem.names)
    if n_walkers < 2 * d:
        raise ValueError(f"n_walkers={n_walkers} must be at least twice the {d} parameters.")
    if not 0 <= burn < n_steps:
        raise ValueError(f"need 0 <= burn < n_steps, got burn={burn}, n_steps={n_steps}.")
    gen = seed_streams.generator(seed, "posterior", key)
    if start is not None and not np.isfinite(problem.log_density(np.atleast_2d(start)))[0]:
        start = None
    if start is None:
        start = _start(problem, n_walkers, gen)
        start = start + 1e-4 * (problem.hi - problem.lo) * gen.standard_normal(start.shape)
    else:
        centre = np.asarray(start, dtype=float)
        scale = 0.02 * (problem.hi - problem.lo)
        start = np.clip(centre + scale * gen.standard_normal((n_walkers, d)),
                        problem.lo, problem.hi)
        for _ in range(10):  # walkers without finite density: redrawn closer to the centre
            bad = ~np.isfinite(problem.log_density(start))
            if not bad.any():
                break
            scale = scale / 2
            start[bad] = np.clip(centre + scale * gen.standard_normal((int(bad.sum()), d)),
                                 problem.lo, problem.hi)
    start = np.clip(start, problem.lo, problem.hi)
    import emcee  # here: a second to import, which jobs that only read fits need not pay

    sampler = emcee.EnsembleSampler(n_walkers, d, problem.log_density, vectorize=True,
                                    moves=[(emcee.moves.DEMove(), 0.8),
                                           (emcee.moves.DESnookerMove(), 0.2)])
    sampler.random_state = np.random.RandomState(int(gen.integers(2 ** 31))).get_state()
    sampler.run_mcmc(start, n_steps, progress=False)
    chain = sampler.get_chain(discard=burn)  # (steps, walkers, d)
    tau = float(np.max(emcee.autocorr.integrated_time(chain, tol=0, quiet=True)))
    diagnostics = {
        "acceptance": float(np.mean(sampler.acceptance_fraction)),
        "autocorr_steps": tau,
        "ess": float(chain.shape[0] * chain.shape[1] / tau),
        "rhat": _rhat(chain),
        "n_walkers": n_walkers,
        "n_steps": n_steps,
        "burn": burn,
    }
    return Posterior(problem.names, chain.reshape(-1, d), problem.lo, problem.hi,
                     diagnostics, problem.linear)


def full_log_params(theta: NDArray, free: Sequence[str], fixed: Mapping[str, float]) -> NDArray:
    """Rows of log (A, gamma, r0, C) from rows of the free parameters' logs and the fixed
    parameters' values."""
    out = np.empty((theta.shape[0], len(ENGINE_PARAMS)))
    for j, name in enumerate(ENGINE_PARAMS):
        out[:, j] = theta[:, free.index(name)] if name in free else np.log(fixed[name])
    return out


def condition_stats(label: str, y: NDArray, lengths: Sequence[float], f0: float
                    ) -> ConditionStats:
    """A checked :class:`ConditionStats`."""
    Y = np.atleast_2d(np.asarray(y, dtype=float))
    L = np.asarray(lengths, dtype=float)
    if Y.shape[0] != L.size or Y.shape[0] < 1 or not np.all(np.isfinite(Y)):
        raise ValueError(f"condition {label}: need one finite statistic vector per subject "
                         f"and one length each, got {Y.shape} and {L.size}.")
    if not (np.all(L > 0) and np.isfinite(f0) and f0 > 0):
        raise ValueError(f"condition {label}: lengths and f0 must be positive.")
    return ConditionStats(label, Y, L, float(f0))

