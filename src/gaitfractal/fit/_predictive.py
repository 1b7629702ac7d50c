"""The predictive checks of a fit (docs/method.md §4.3): does the fitted model reproduce
the observed statistics?

* :func:`predictive_check`, the emulator's: at each posterior draw the observed mean's
  distance from the emulated mean, referred to its law under the model;
* :func:`simulated_predictive_check`, from simulations: at each of a few posterior draws
  a cohort of the condition's subjects is simulated and processed as the records are
  (:func:`cohort_points`, one series per subject at its length), and the observed mean
  is compared with the replicated cohort's; no emulator in it.
  :func:`simulated_checks` runs it for engine fits (one simulation call for every
  condition), :func:`simulated_p_values` for any parameter rows (the shared fit's).

Both p-values are conservative: the draws were fitted to the same data. A fit whose p is
below :data:`PREDICTIVE_ALPHA` is read as "the model does not fit".
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import replace
from typing import TYPE_CHECKING

import numpy as np
import pandas as pd
import scipy.special
from numpy.typing import NDArray

from gaitfractal import rng as seed_streams
from gaitfractal.fit._emulator import Emulator, Simulator, stat_columns
from gaitfractal.fit._posterior import (
    ConditionStats,
    full_log_params,
    model_mean,
    model_moments,
)
from gaitfractal.vocabulary import ENGINE_PARAMS

if TYPE_CHECKING:
    from gaitfractal.fit._engine import EngineFit

__all__ = ["PREDICTIVE_ALPHA", "cohort_points", "predictive_check", "predictive_points",
           "replicated_statistics", "simulated_checks", "simulated_p_values",
           "simulated_predictive_check"]

#: Below this posterior predictive p-value a fit is read as "the model does not fit".
PREDICTIVE_ALPHA = 0.05


def predictive_check(em: Emulator, phi: NDArray, cond: ConditionStats, error: NDArray, *,
                     covariance: str = "") -> float:
    """Posterior predictive p-value of a condition's fit (docs/method.md §4.3).

    At each posterior draw (rows of ``phi``) the observed mean's squared Mahalanobis
    distance from the model's mean, in the likelihood's covariance, is referred to its
    law under the model: Hotelling's ``F(k, n - k)`` (scaled) for ``"data"``, chi-square
    with k degrees of freedom for ``"model"``. The p-value is the average of the tail
    probabilities over the draws. The draws were fitted to the same data, so the p-value
    is conservative (its level is below nominal).
    """
    phi = np.atleast_2d(phi)
    k, n = cond.y.shape[1], cond.n
    if cond.covariance(covariance) == "data":
        d = cond.mean[None, :] - model_mean(em, phi, cond)
        t2 = np.einsum("pi,ij,pj->p", d, np.linalg.inv(cond.mean_cov + error), d)
        f = np.maximum(t2, 0.0) * (n - k) / (k * (n - 1))
        return float(np.mean(scipy.special.fdtrc(k, n - k, f)))
    mu, sigma = model_moments(em, phi, cond)
    d = cond.mean[None, :] - mu
    V = sigma / n + error[None]
    t2 = np.einsum("pi,pij,pj->p", d, np.linalg.inv(V), d)
    return float(np.mean(scipy.special.chdtrc(k, np.maximum(t2, 0.0))))


def _effective_df(parts: Sequence[tuple[NDArray, float]]) -> float:
    """Degrees of freedom of a sum of independent estimated covariances ``(M, df)``, the
    multivariate Satterthwaite approximation (Nel & van der Merwe 1986):
    ``(tr V^2 + (tr V)^2) / sum_j (tr M_j^2 + (tr M_j)^2) / df_j`` with ``V = sum_j M_j``."""
    V = sum(M for M, _ in parts)
    num = np.trace(V @ V) + np.trace(V) ** 2
    return float(num / sum((np.trace(M @ M) + np.trace(M) ** 2) / df for M, df in parts))


def simulated_predictive_check(cond: ConditionStats, sim: NDArray, *,
                               covariance: str = "") -> float:
    """Posterior predictive p-value of a condition's fit from simulations at posterior
    draws (docs/method.md §4.3), no emulator in it.

    ``sim[i, j]`` is the statistic vector of a model series at posterior draw i with
    subject j's length (and the condition's pace): a replicated cohort per draw. At draw
    i the observed mean is compared with the replicated cohort's mean ``m_i``: under the
    model, ``d_i = ybar - m_i`` has about the covariance ``V = C + W``, where
    ``W = Sigma / n`` comes from the one-series covariance ``Sigma`` pooled within the
    replicated cohorts (``nu = m (n - 1)`` degrees of freedom for m cohorts) and C is
    the observed mean's covariance of the likelihood: the subjects' S / n for ``"data"``
    (n - 1 degrees of freedom), W again for ``"model"``. ``d_i' V^-1 d_i`` is referred
    to Hotelling's law with the degrees of freedom of V (``nu`` for ``"model"``; for
    ``"data"`` those of the sum, :func:`_effective_df`): ``(df - k + 1) / (df k)`` times
    it is ``F(k, df - k + 1)``. The p-value is the mean of the tail probabilities over
    the draws. Draws whose cohort has a failed series (a non-finite row) are left out;
    with fewer than two complete cohorts, or ``nu < 2 k``, the p-value is NaN. As the
    emulator's check (:func:`predictive_check`), it is conservative: the draws were
    fitted to the same data (measured level at 0.05: 0.02-0.025 for 2-20 subjects,
    tests/fit/test_engine.py).

    Examples
    --------
    >>> from gaitfractal.fit import condition_stats
    >>> rng = np.random.default_rng(1)
    >>> y = rng.normal(size=(10, 2))
    >>> cond = condition_stats("c", y, np.full(10, 500.0), 1.0)
    >>> sim = rng.normal(size=(20, 10, 2))
    >>> 0.05 < simulated_predictive_check(cond, sim) <= 1
    True
    >>> bool(simulated_predictive_check(cond, sim + 3.0) < 0.05)
    True
    """
    sim = np.asarray(sim, dtype=float)
    k, n = cond.y.shape[1], cond.n
    if sim.ndim != 3 or sim.shape[1:] != (n, k):
        raise ValueError(f"condition {cond.label}: need simulated statistics of shape "
                         f"(draws, {n}, {k}), got {sim.shape}.")
    sim = sim[np.all(np.isfinite(sim), axis=(1, 2))]
    m = sim.shape[0]
    nu = m * (n - 1)
    if m < 2 or nu < 2 * k:
        return float("nan")
    means = sim.mean(axis=1)
    resid = (sim - means[:, None, :]).reshape(-1, k)
    W = resid.T @ resid / (nu * n)
    if cond.covariance(covariance) == "data":
        V, df = cond.mean_cov + W, _effective_df([(cond.mean_cov, n - 1), (W, nu)])
    else:
        V, df = 2.0 * W, float(nu)
    d = cond.mean[None, :] - means
    t2 = np.maximum(np.einsum("pi,ij,pj->p", d, np.linalg.inv(V), d), 0.0)
    return float(np.mean(scipy.special.fdtrc(k, df - k + 1, t2 * (df - k + 1) / (df * k))))


def cohort_points(phi: NDArray, cond: ConditionStats, *, seed: int, key: int
                  ) -> pd.DataFrame:
    """Replicated cohorts of a condition at parameter rows ``phi`` (log A, gamma, r0, C):
    per row one series per subject, at that subject's length (rounded) and the
    condition's pace, each with its own seed (stream "predictive", keyed by ``key``);
    column ``draw`` names the row."""
    theta = np.exp(np.atleast_2d(phi))
    m, n = theta.shape[0], cond.n
    out = pd.DataFrame(np.repeat(theta, n, axis=0), columns=list(ENGINE_PARAMS))
    out.insert(0, "draw", np.repeat(np.arange(m), n))
    out["n_strides"] = np.tile(np.rint(cond.lengths).astype(np.int64), m)
    out["f0"] = cond.f0
    out["seed"] = seed_streams.seeds(seed, "predictive", len(out), key, 1)
    return out


def predictive_points(fit: EngineFit, cond: ConditionStats, n_draws: int, *, seed: int,
                      key: int) -> pd.DataFrame:
    """The replicated cohorts (:func:`cohort_points`) of a condition's simulated
    predictive check at ``n_draws`` draws of its posterior (stream "predictive", keyed by
    ``key``)."""
    gen = seed_streams.generator(seed, "predictive", key)
    s = fit.posterior.samples
    pick = np.sort(gen.choice(s.shape[0], size=min(n_draws, s.shape[0]), replace=False))
    return cohort_points(full_log_params(s[pick], fit.posterior.names, fit.fixed), cond, seed=seed,
                         key=key)


def replicated_statistics(table: pd.DataFrame, n_subjects: int) -> NDArray[np.float64]:
    """The simulated statistics of :func:`cohort_points`' rows as an array (draws,
    subjects, k), a failed series' row NaN (so
    :func:`~gaitfractal.fit._posterior.simulated_predictive_check` leaves its draw out)."""
    y = stat_columns(table).astype(float)
    y[~table["ok"].to_numpy(bool)] = np.nan
    return y.reshape(-1, n_subjects, y.shape[1])


def simulated_p_values(tasks: Sequence[tuple[pd.DataFrame, ConditionStats, str]],
                       simulate: Simulator) -> list[float]:
    """The simulated predictive p-value of each of ``tasks`` (replicated cohorts of
    :func:`cohort_points`, the condition, the likelihood's covariance), every task's
    series in one call of ``simulate`` (one pool, the load balanced over conditions)."""
    if not tasks:
        return []
    points = pd.concat([pts.assign(_task=i) for i, (pts, _, _) in enumerate(tasks)],
                       ignore_index=True)
    task = points.pop("_task").to_numpy()
    done = simulate(points.drop(columns="draw")).reset_index(drop=True)
    return [simulated_predictive_check(cond, replicated_statistics(done[task == i], cond.n),
                                       covariance=cov)
            for i, (_, cond, cov) in enumerate(tasks)]


def simulated_checks(tasks: Sequence[tuple[EngineFit, ConditionStats, int]],
                     simulate: Simulator, *, n_draws: int, seed: int) -> list[EngineFit]:
    """Each fit of ``tasks`` (fit, its condition, its stream key) with the predictive
    p-value from simulations at ``n_draws`` of its posterior draws
    (:func:`predictive_points`, :func:`simulated_p_values`); the emulator's p stays as
    ``predictive_p_emulator``. A fit whose check has too few complete replicated cohorts
    keeps the emulator's p. ``n_draws`` = 0: the fits as they are."""
    if n_draws <= 0:
        return [fit for fit, _, _ in tasks]
    ps = simulated_p_values([(predictive_points(fit, cond, n_draws, seed=seed, key=key),
                              cond, fit.covariance) for fit, cond, key in tasks], simulate)
    return [replace(fit, predictive_p=p, predictive="simulated") if np.isfinite(p) else fit
            for (fit, _, _), p in zip(tasks, ps, strict=True)]
