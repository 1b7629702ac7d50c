"""The inference engine's model side: a space-filling design of model series and an
emulator of their statistics (docs/method.md §4.3).

A design point is one model series: the parameters (A, gamma, r0, C) with the series'
length and driver frequency f0 as further inputs, drawn from a scrambled Sobol sequence
in the log parameters (uniform in f0). Each point is simulated once, with its own seed,
and processed as the records are (:func:`~gaitfractal.fit._table.series_statistics`).
The emulator learns from the design the mean of the statistics vector
``y = (h0, log sigma, alpha, log cv)`` (:func:`stat_vector`) and its covariance for one
series, as functions of the inputs:

* the mean: one ridge regression per statistic on the monomials of total degree
  ``degree`` of the inputs scaled to [-1, 1], the ridge penalty chosen by leave-one-out
  error (closed form);
* the covariance: each statistic's log variance by a quadratic ridge fit of the log
  squared leave-one-out residuals, corrected for the mean of log chi-square(1); the
  correlation matrix constant, from the residuals scaled by those SDs.

The chain's range enters as r0, the correlation range at the series' own pace: the
shared fit maps (r0n, B, f0n) to r0 per condition, so one design serves every condition
and both kinds of fit. The design never breaks on a degenerate series: a simulation that
fails, or a statistic that is not finite (a series cleaned to identical intervals), makes
its point ``ok = False``, and the emulator is trained on the others.

Examples
--------
>>> rng = np.random.default_rng(0)
>>> X = rng.uniform(-1, 1, (400, 2))
>>> Y = np.c_[X[:, 0] + X[:, 1] ** 2, -X[:, 1]] + 0.1 * rng.standard_normal((400, 2))
>>> em = fit_emulator(X, Y, np.array([-1.0, -1.0]), np.array([1.0, 1.0]), degree=2)
>>> mean, cov = em.predict(np.array([[0.5, 0.5]]))
>>> np.round(mean, 1), np.round(np.sqrt(np.diag(cov[0])), 1)
(array([[ 0.8, -0.5]]), array([0.1, 0.1]))
"""

from __future__ import annotations

import dataclasses
import functools
import itertools
import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import pandas as pd
from numpy.typing import ArrayLike, NDArray

from gaitfractal import rng as seed_streams
from gaitfractal.data.databases import cleaning_for
from gaitfractal.fit._table import run_jobs, series_statistics
from gaitfractal.io import read_table, settings_hash
from gaitfractal.model import SCPGParams, inner_frequencies, simulate_batch
from gaitfractal.settings import (
    AnalysisSettings,
    CleaningSettings,
    EngineSettings,
    ModelSettings,
)
from gaitfractal.vocabulary import ENGINE_INPUTS, ENGINE_STATS

__all__ = [
    "Emulator",
    "Simulator",
    "check_design",
    "design_points",
    "design_simulator",
    "design_stamp",
    "emulator_inputs",
    "fit_emulator",
    "input_box",
    "read_design",
    "simulate_design",
    "stat_columns",
    "stat_vector",
]

#: E[log X] for X ~ chi-square(1): the bias of a log squared residual as a log variance.
LOG_CHI2_1_MEAN = -1.2703628454614782

#: Ridge penalties tried for the mean (relative to the trace of X'X / n_features).
RIDGE_GRID = tuple(10.0 ** k for k in range(-8, 1))


def stat_vector(summary: Mapping[str, float]) -> NDArray[np.float64]:
    """The emulated statistics of one series, ``(h0, log sigma, alpha, log cv)``.

    The logs make sigma and cv (positive, skewed) nearly Gaussian across seeds. A
    non-positive sigma or cv gives NaN (the point is dropped).

    Examples
    --------
    >>> stat_vector({"h0": -0.1, "sigma": 1.0, "alpha": 0.9, "cv": 0.02}).round(3)
    array([-0.1  ,  0.   ,  0.9  , -3.912])
    """
    def log(v: float) -> float:
        return math.log(v) if v > 0 and math.isfinite(v) else float("nan")

    return np.array([summary["h0"], log(summary["sigma"]), summary["alpha"],
                     log(summary["cv"])], dtype=float)


def design_points(bounds: Mapping[str, tuple[float, float]], n_points: int, seed: int,
                  *, stream_key: int = 0) -> pd.DataFrame:
    """A scrambled Sobol design over the engine's inputs (:data:`ENGINE_INPUTS`).

    Parameters
    ----------
    bounds : mapping
        Input -> (low, high): the parameters and ``n_strides`` log-uniform, ``f0``
        uniform. ``low == high`` fixes an input.
    n_points : int
        Points; a power of two keeps the Sobol sequence balanced.
    seed : int
        Seed of the scrambling and of the points' simulation seeds (stream "design").
    stream_key : int
        Splits the stream (e.g. a refinement round), so two designs of one seed differ.

    Returns
    -------
    DataFrame
        One row per point: the inputs, ``n_strides`` rounded to an integer, and ``seed``.

    Examples
    --------
    >>> b = {"A": (0.5, 8), "gamma": (0.005, 0.08), "r0": (5, 100), "C": (5, 100),
    ...      "n_strides": (300, 300), "f0": (0.9, 1.1)}
    >>> d = design_points(b, 8, 1)
    >>> list(d.columns), len(d), bool((d.n_strides == 300).all())
    (['A', 'gamma', 'r0', 'C', 'n_strides', 'f0', 'seed'], 8, True)
    """
    lo, hi, logs = _box(bounds)
    if n_points < 1:
        raise ValueError(f"n_points must be positive, got {n_points}.")
    gen = seed_streams.generator(seed, "design", stream_key)
    from scipy.stats import qmc  # here: scipy.stats costs a second to import

    u = qmc.Sobol(len(ENGINE_INPUTS), scramble=True, seed=gen).random(n_points)
    x = lo + u * (hi - lo)
    x[:, logs] = np.exp(x[:, logs])
    out = pd.DataFrame(x, columns=list(ENGINE_INPUTS))
    out["n_strides"] = np.rint(out["n_strides"]).astype(int)
    out["seed"] = seed_streams.seeds(seed, "design", n_points, stream_key, 1)
    return out


def _box(bounds: Mapping[str, tuple[float, float]]
         ) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.bool_]]:
    missing = [k for k in ENGINE_INPUTS if k not in bounds]
    if missing:
        raise ValueError(f"bounds lacks {missing}; give (low, high) for each of {ENGINE_INPUTS}.")
    lo = np.array([float(bounds[k][0]) for k in ENGINE_INPUTS])
    hi = np.array([float(bounds[k][1]) for k in ENGINE_INPUTS])
    logs = np.array([k != "f0" for k in ENGINE_INPUTS])
    if not (np.all(np.isfinite(lo)) and np.all(hi >= lo) and np.all(lo[logs] > 0)):
        raise ValueError(f"bounds must be finite with low <= high (positive but for f0), "
                         f"got {dict(bounds)}.")
    lo[logs], hi[logs] = np.log(lo[logs]), np.log(hi[logs])
    return lo, hi, logs


def emulator_inputs(points: pd.DataFrame | Mapping[str, ArrayLike]) -> NDArray[np.float64]:
    """The emulator's coordinates of design points: log parameters, log length, f0.

    Examples
    --------
    >>> emulator_inputs({"A": [1.0], "gamma": [1.0], "r0": [1.0], "C": [1.0],
    ...                  "n_strides": [1.0], "f0": [0.9]})
    array([[0. , 0. , 0. , 0. , 0. , 0.9]])
    """
    cols = [np.asarray(points[k], dtype=float) for k in ENGINE_INPUTS]
    return np.column_stack([c if k == "f0" else np.log(c)
                            for k, c in zip(ENGINE_INPUTS, cols, strict=True)])


#: A function from design points (DataFrame of inputs and seeds) to their simulated table
#: (:func:`simulate_design` with its settings bound, or a stand-in in tests).
Simulator = Callable[[pd.DataFrame], pd.DataFrame]

#: Design points simulated per worker task: the integrator runs their series side by side
#: (:func:`~gaitfractal.model.simulate_batch`); the rows do not depend on it.
BATCH = 32


def _batch_stats(job: tuple) -> list[dict[str, float]]:
    base, rows, analysis, cleaning = job
    params, freqs = [], []
    for row in rows:
        prm = dataclasses.replace(
            base, A=row["A"], gamma=row["gamma"], r0n=row["r0"], C=row["C"], f0=row["f0"],
            f0n=row["f0"])
        try:
            f = inner_frequencies(prm, int(row["n_strides"]) + prm.transient,
                                  np.random.default_rng(int(row["seed"])))
        except (ValueError, RuntimeError):
            f = np.zeros(0)  # no series: simulate_batch gives None
        params.append(prm)
        freqs.append(f)
    out = []
    for x in simulate_batch(freqs, params):
        try:
            stats, ok = series_statistics(x, analysis, cleaning)
        except ValueError:  # cleaned to a constant series (zero robust spread): no exponents
            stats, ok = {}, False
        y = stat_vector(stats) if ok else np.full(len(ENGINE_STATS), np.nan)
        ok = bool(ok and np.all(np.isfinite(y)))
        out.append({**dict(zip(ENGINE_STATS, y.tolist(), strict=True)), "ok": ok})
    return out


def simulate_design(points: pd.DataFrame, base: SCPGParams, *, analysis: AnalysisSettings,
                    cleaning: CleaningSettings, n_jobs: int = 1) -> pd.DataFrame:
    """The statistics of every design point's series (one series per point).

    ``base`` holds the model's fixed parameters (mu, p, chain, transient, dt, readings);
    each point sets A, gamma, r0n = r0, C, f0 and f0n = f0 (so r0 is the chain's range).
    The rows do not depend on ``n_jobs`` or on how the points are split into chunks.

    Returns
    -------
    DataFrame
        ``points`` with :data:`ENGINE_STATS` (sigma and cv as logs: ``log_sigma``,
        ``log_cv``) and ``ok`` (False: the simulation failed or a statistic is not
        finite).
    """
    records = points.to_dict("records")
    jobs = [(base, records[i:i + BATCH], analysis, cleaning)
            for i in range(0, len(records), BATCH)]
    rows = run_jobs(_batch_stats, jobs, n_jobs)
    return pd.concat([points.reset_index(drop=True), pd.DataFrame(rows)], axis=1)


def design_simulator(database: str, model: Mapping[str, Any], analysis: Mapping[str, Any],
                     cleaning: Mapping[str, Any], *, n_jobs: int = 1) -> Simulator:
    """:func:`simulate_design` bound to a database's settings as the rules pass them (the
    config's ``scpg_*``, estimator and cleaning keys; the database's recorder rate): the
    model series of the refinements and of the predictive checks, processed as that
    database's records are, in ``n_jobs`` workers.

    Examples
    --------
    >>> simulate = design_simulator("synthetic", {}, {}, {})
    >>> simulate.keywords["cleaning"].recorder_hz > 0
    True
    """
    return functools.partial(
        simulate_design, base=SCPGParams(**ModelSettings.from_config(model).overrides()),
        analysis=AnalysisSettings.from_config(analysis),
        cleaning=cleaning_for(database, CleaningSettings.from_config(cleaning)), n_jobs=n_jobs)


@functools.lru_cache(maxsize=32)
def _monomials(d: int, degree: int) -> tuple[tuple[int, ...], ...]:
    """The monomials of total degree <= ``degree`` in ``d`` inputs, as input indices."""
    terms: list[tuple[int, ...]] = [()]
    for k in range(1, degree + 1):
        terms.extend(itertools.combinations_with_replacement(range(d), k))
    return tuple(terms)


@functools.lru_cache(maxsize=32)
def _term_index(d: int, degree: int) -> NDArray[np.intp]:
    """(terms, degree) indices into the inputs with a column of ones appended (index d)."""
    terms = _monomials(d, degree)
    idx = np.full((len(terms), max(degree, 1)), d, dtype=np.intp)
    for j, term in enumerate(terms):
        idx[j, :len(term)] = term
    return idx


def _features(u: NDArray[np.float64], degree: int) -> NDArray[np.float64]:
    """The monomials of ``u``'s columns up to total ``degree`` (one gather, one product:
    the sampler evaluates this thousands of times a fit)."""
    ext = np.concatenate([u, np.ones((u.shape[0], 1))], axis=1)
    return ext[:, _term_index(u.shape[1], degree)].prod(axis=2)


def _ridge(F: NDArray, Y: NDArray, lam: float) -> tuple[NDArray, NDArray]:
    """Coefficients and leave-one-out residuals of ridge regression (intercept free)."""
    G = F.T @ F
    pen = lam * np.trace(G) / G.shape[0] * np.eye(G.shape[0])
    pen[0, 0] = 0.0
    inv = np.linalg.inv(G + pen)
    beta = inv @ F.T @ Y
    hat = np.einsum("ij,jk,ik->i", F, inv, F)
    loo = (Y - F @ beta) / (1.0 - hat)[:, None]
    return beta, loo


@dataclass(frozen=True, eq=False)
class Emulator:
    """Mean and one-series covariance of the statistics as functions of the inputs.

    Built by :func:`fit_emulator`; :meth:`predict` is vectorised over points.

    Attributes
    ----------
    lo, hi : ndarray
        The box of the training inputs (the scaling to [-1, 1]).
    degree : int
        Total degree of the mean's polynomial.
    mean_coef, logvar_coef : ndarray
        Ridge coefficients (features x statistics) of the mean and the log variances.
    corr : ndarray
        The statistics' correlation (constant).
    ridge : float
        The penalty chosen by leave-one-out error.
    loo_rmse : ndarray
        Leave-one-out RMSE per statistic, in units of the predicted one-series SD.
    n_train : int
        Training points.
    logvar_range : ndarray, shape (2, n_stats)
        The predicted log variances are kept within the range they take on the training
        points, widened by log 4 each way (a polynomial extrapolated to the box's corners
        could otherwise predict a variance of 0 or infinity).
    """

    lo: NDArray[np.float64]
    hi: NDArray[np.float64]
    degree: int
    mean_coef: NDArray[np.float64]
    logvar_coef: NDArray[np.float64]
    corr: NDArray[np.float64]
    ridge: float
    loo_rmse: NDArray[np.float64]
    n_train: int
    logvar_range: NDArray[np.float64]

    @property
    def var_degree(self) -> int:
        """Total degree of the log variances' polynomial: 2, or the mean's if lower."""
        return min(2, self.degree)

    def _scaled(self, x: NDArray) -> NDArray:
        """Inputs scaled to [-1, 1] on the training box; an input the box fixes is 0 (its
        monomials are zero columns, which the ridge sets to zero)."""
        span = self.hi - self.lo
        fixed = span <= 0
        u = 2.0 * (np.atleast_2d(x) - self.lo) / np.where(fixed, 1.0, span) - 1.0
        u[:, fixed] = 0.0
        return u

    def mean(self, x: ArrayLike) -> NDArray[np.float64]:
        """Predicted mean statistics, shape (n_points, n_stats)."""
        u = self._scaled(np.asarray(x, dtype=float))
        return _features(u, self.degree) @ self.mean_coef

    def predict(self, x: ArrayLike) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Mean (n_points, n_stats) and one-series covariance (n_points, n_stats, n_stats)."""
        u = self._scaled(np.asarray(x, dtype=float))
        mean = _features(u, self.degree) @ self.mean_coef
        logvar = _features(u, self.var_degree) @ self.logvar_coef
        sd = np.exp(0.5 * np.clip(logvar, self.logvar_range[0], self.logvar_range[1]))
        return mean, sd[:, :, None] * self.corr[None] * sd[:, None, :]


def fit_emulator(x: ArrayLike, y: ArrayLike, lo: ArrayLike, hi: ArrayLike, *,
                 degree: int) -> Emulator:
    """Fit an :class:`Emulator` to design inputs ``x`` (n, d) and statistics ``y`` (n, k).

    ``lo`` and ``hi`` are the design box in the emulator's coordinates (inputs outside it
    are extrapolated: the posterior keeps the parameters inside the prior box). Rows with
    a non-finite value are dropped.
    """
    X = np.asarray(x, dtype=float)
    Y = np.asarray(y, dtype=float)
    good = np.all(np.isfinite(X), axis=1) & np.all(np.isfinite(Y), axis=1)
    X, Y = X[good], Y[good]
    terms = _monomials(X.shape[1], degree)
    if X.shape[0] < 2 * len(terms):
        raise ValueError(f"{X.shape[0]} usable design points for {len(terms)} polynomial terms "
                         f"of degree {degree}: use at least {2 * len(terms)} points or a "
                         "lower degree.")
    lo_a, hi_a = np.asarray(lo, dtype=float), np.asarray(hi, dtype=float)
    shell = Emulator(lo_a, hi_a, degree, np.zeros(0), np.zeros(0), np.eye(Y.shape[1]), 0.0,
                     np.zeros(0), 0, np.zeros((2, Y.shape[1])))
    F = _features(shell._scaled(X), degree)
    fits = [_ridge(F, Y, lam) for lam in RIDGE_GRID]
    best = int(np.argmin([np.sum(np.mean(loo ** 2, axis=0) / np.var(Y, axis=0))
                          for _, loo in fits]))
    beta, loo = fits[best]
    F2 = _features(shell._scaled(X), shell.var_degree)
    logr2 = np.log(np.maximum(loo ** 2, 1e-300)) - LOG_CHI2_1_MEAN
    gamma, _ = _ridge(F2, logr2, 1e-6)
    fitted = F2 @ gamma
    sd = np.exp(0.5 * fitted)
    z = loo / sd
    # shrunk 1 % towards the identity: positive definite even when two statistics are
    # nearly collinear on a small design
    corr = 0.99 * np.corrcoef(z, rowvar=False) + 0.01 * np.eye(Y.shape[1])
    rmse = np.sqrt(np.mean(z ** 2, axis=0))
    span = np.array([fitted.min(axis=0) - math.log(4), fitted.max(axis=0) + math.log(4)])
    return Emulator(lo_a, hi_a, int(degree), beta, gamma, corr, RIDGE_GRID[best], rmse,
                    int(X.shape[0]), span)


def input_box(bounds: Mapping[str, tuple[float, float]]
              ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """The design box of ``bounds`` in the emulator's coordinates (:func:`emulator_inputs`)."""
    lo, hi, _ = _box(bounds)
    return lo, hi


def stat_columns(table: pd.DataFrame, stats: Sequence[str] = ENGINE_STATS) -> NDArray:
    """The statistics of a :func:`simulate_design` table as an array (n, k)."""
    return table[list(stats)].to_numpy(dtype=float)


def design_stamp(config: Mapping[str, Any], *, database: str) -> str:
    """The settings hash a global design is stamped with: every key it depends on (the
    design's engine keys, the model, the estimators, the cleaning) and the database
    (whose recorder quantises the series), from ``config`` (flat keys)."""
    keys = {**EngineSettings.design_subset(config),
            **{k: v for k, v in config.items() if not k.startswith("engine_")},
            "database": database}
    return settings_hash(keys)


def read_design(paths: Sequence[str], config: Mapping[str, Any], *, database: str
                ) -> pd.DataFrame:
    """The global design's chunk files ``paths`` as one table, checked against the
    settings in ``config`` (flat keys, :func:`design_stamp`) by :func:`check_design`
    (a ValueError that says what to delete)."""
    design = pd.concat([read_table(f) for f in paths], ignore_index=True)
    check_design(design, design_stamp(config, database=database))
    return design


def check_design(design: pd.DataFrame, stamp: str) -> None:
    """Refuse a global design whose chunks carry another settings hash than ``stamp``,
    or several commits (chunks simulated by different code)."""
    hashes = sorted(set(design["settings_hash"]))
    if hashes != [stamp]:
        raise ValueError(f"the engine's design chunks were made with other settings "
                         f"(hashes {hashes}, these settings {stamp}); delete "
                         "results/<database>/engine/design/ and rerun.")
    commits = sorted(set(design["commit"]))
    if len(commits) > 1:
        raise ValueError(f"the engine's design chunks were simulated by different code "
                         f"(commits {commits}); delete results/<database>/engine/design/ "
                         "and rerun.")
