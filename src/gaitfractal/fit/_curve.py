"""Interpolation and minimisation on a simulation table (the arithmetic of every fit).

The simulated means of a table are interpolated in u = log(parameter) by a monotone cubic
(PCHIP; exact for statistics linear in log A) and never extrapolated. An objective
``D = sum_k w_k (target_k - mean_k(u))^2`` is minimised on a fine grid of the
interpolant and polished by bounded Brent. Bootstrap replicates refit with resampled
seeds (a curve from a subset of the table's seeds) or resampled targets.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np
import pandas as pd
from numpy.typing import ArrayLike, NDArray
from scipy.interpolate import PchipInterpolator
from scipy.optimize import minimize_scalar

from gaitfractal._validation import check_fraction, check_int, check_rng
from gaitfractal.fit._constants import FINE_POINTS, MIN_SEEDS, STATS, check_stats

__all__ = ["Curve", "TableArrays", "at_boundary", "curve_from", "default_weights",
           "inflate_interval", "interval", "model_variance", "observed_matrix", "table_arrays",
           "weights_vector"]

#: Relative tolerance (in log A) for calling a fit "at the grid's edge".
_BOUNDARY_RTOL = 1e-6


@dataclass(frozen=True)
class TableArrays:
    grid: NDArray[np.float64]  # (n_grid,) parameter values used
    seeds: NDArray[np.int64]  # (n_seeds,)
    Y: NDArray[np.float64]  # (n_grid, n_seeds, n_stats)
    n_dropped: int  # grid values dropped because a seed failed


def table_arrays(table: pd.DataFrame, stats: tuple[str, ...], param: str = "A") -> TableArrays:
    if not isinstance(table, pd.DataFrame):
        raise ValueError(f"table must be a DataFrame, got {type(table).__name__}.")
    missing = [c for c in (param, "seed", *stats) if c not in table.columns]
    if missing:
        raise ValueError(
            f"table lacks columns {missing}; build it with simulation_table() "
            f"(columns {param}, seed, {', '.join(STATS)})."
        )
    if table.empty:
        raise ValueError("table is empty; build it with simulation_table().")
    grid = np.unique(table[param].to_numpy(dtype=float))
    seeds = np.unique(table["seed"].to_numpy())
    if len(table) != grid.size * seeds.size or table.duplicated([param, "seed"]).any():
        raise ValueError(
            f"table must hold exactly one row per ({param}, seed): got {len(table)} rows for "
            f"{grid.size} values x {seeds.size} seeds; rebuild it with the same seeds "
            "for every value."
        )
    if seeds.size < MIN_SEEDS:
        raise ValueError(
            f"too few seeds in table: {seeds.size}, need at least {MIN_SEEDS} "
            "(use >= 20 for a real fit)."
        )
    if not np.all(np.isfinite(grid)) or np.any(grid <= 0):
        raise ValueError(f"table {param} values must be finite and positive, got {grid}.")
    ordered = table.sort_values([param, "seed"], kind="stable")
    Y = ordered[list(stats)].to_numpy(dtype=float).reshape(grid.size, seeds.size, len(stats))
    good = np.all(np.isfinite(Y), axis=(1, 2))
    if "ok" in ordered.columns:
        good &= ordered["ok"].to_numpy(dtype=bool).reshape(grid.size, seeds.size).all(axis=1)
    if good.sum() < 2:
        raise ValueError(
            f"table has {int(good.sum())} {param} value(s) where every seed succeeded; need "
            "at least 2 to interpolate. Narrow the grid to values the model can simulate."
        )
    return TableArrays(grid[good], seeds, Y[good], int((~good).sum()))


class Curve:
    """Simulated means interpolated in u = log(parameter); PCHIP, no extrapolation."""

    def __init__(self, u: NDArray[np.float64], means: NDArray[np.float64]):
        self.u = u
        self._f = PchipInterpolator(u, means, axis=0, extrapolate=False)
        parts = [np.linspace(a, b, FINE_POINTS, endpoint=False) for a, b in zip(u[:-1], u[1:],
                                                                                  strict=True)]
        self.fine = np.concatenate([*parts, u[-1:]])
        self.fine_values = self._f(self.fine)

    def __call__(self, u: float | NDArray) -> NDArray:
        return self._f(u)

    def minimise(self, target: NDArray, w: NDArray) -> tuple[float, float]:
        """(u*, D*) minimising sum_k w_k (target_k - mean_k(u))^2 over the grid range."""
        d = ((self.fine_values - target) ** 2) @ w
        return self._polish(int(np.argmin(d)), float(d.min()), target, w)

    def minimise_many(self, targets: NDArray, w: NDArray) -> NDArray:
        """u* for each row of targets (n_rep, n_stats)."""
        d = np.einsum("rfk,k->rf", (self.fine_values[None] - targets[:, None, :]) ** 2, w)
        idx = np.argmin(d, axis=1)
        return np.array([self._polish(int(i), float(d[r, i]), targets[r], w)[0]
                         for r, i in enumerate(idx)])

    def _polish(self, i: int, d_i: float, target: NDArray, w: NDArray) -> tuple[float, float]:
        lo = self.fine[max(i - 1, 0)]
        hi = self.fine[min(i + 1, self.fine.size - 1)]

        def obj(u: float) -> float:
            return float(((self(u) - target) ** 2) @ w)

        res = minimize_scalar(obj, bounds=(lo, hi), method="bounded",
                              options={"xatol": 1e-12})
        if res.fun < d_i:
            return float(res.x), float(res.fun)
        return float(self.fine[i]), d_i


def curve_from(arr: TableArrays, seed_idx: NDArray | None = None) -> Curve:
    Y = arr.Y if seed_idx is None else arr.Y[:, seed_idx]
    return Curve(np.log(arr.grid), Y.mean(axis=1))


def at_boundary(u: float, grid: NDArray) -> str:
    if abs(u - math.log(grid[0])) <= _BOUNDARY_RTOL:
        return "lower"
    if abs(u - math.log(grid[-1])) <= _BOUNDARY_RTOL:
        return "upper"
    return ""


def interval(log_values: NDArray, ci: float) -> tuple[float, float]:
    if log_values.size == 0:
        return float("nan"), float("nan")
    lo, hi = np.quantile(log_values, [(1 - ci) / 2, (1 + ci) / 2])
    return float(np.exp(lo)), float(np.exp(hi))


def inflate_interval(low: float, high: float, factor: float) -> tuple[float, float]:
    """Widen an interval of A by ``factor`` in log A, about its centre in log A.

    The centre ``c = (ln low + ln high) / 2`` stays; the half-width in log A is
    multiplied by ``factor`` (> 0; 1 returns the interval unchanged). This is the
    widening rule of the calibration (docs/method.md §4, ``fit_ci_inflation``).

    Examples
    --------
    >>> lo, hi = inflate_interval(1.0, 4.0, 1.5)
    >>> round(lo, 6), round(hi, 6)
    (0.707107, 5.656854)
    >>> inflate_interval(1.0, 4.0, 1.0)
    (1.0, 4.0)
    """
    if not (isinstance(factor, int | float) and math.isfinite(factor) and factor > 0):
        raise ValueError(f"the inflation factor must be a finite number > 0, got {factor!r}")
    if factor == 1 or not (math.isfinite(low) and math.isfinite(high)):
        return float(low), float(high)
    if not 0 < low <= high:
        raise ValueError(f"need 0 < low <= high to inflate an interval of A, got {low}, {high}")
    c, half = (math.log(low) + math.log(high)) / 2, (math.log(high) - math.log(low)) / 2
    return math.exp(c - factor * half), math.exp(c + factor * half)


def observed_matrix(observed: pd.DataFrame, stats: tuple[str, ...]) -> NDArray[np.float64]:
    if not isinstance(observed, pd.DataFrame):
        raise ValueError(
            f"observed must be a DataFrame (one row per subject), got {type(observed).__name__}."
        )
    if observed.empty:
        raise ValueError(
            "observed is empty; pass one row per subject with columns "
            f"{', '.join(stats)} (e.g. from series_statistics)."
        )
    missing = [k for k in stats if k not in observed.columns]
    if missing:
        raise ValueError(
            f"observed lacks columns {missing}; add them or choose stats from "
            f"{[c for c in observed.columns if c in STATS]}."
        )
    X = observed[list(stats)].to_numpy(dtype=float)
    if not np.all(np.isfinite(X)):
        raise ValueError("observed has NaN/inf statistics; drop or fix those subjects first.")
    return X


def fit_inputs(observed: pd.DataFrame, stats: Sequence[str], n_boot: int, ci: float,
               rng: np.random.Generator) -> tuple:
    """The checked arguments shared by the fits against a simulation table: stats,
    n_boot, ci, rng and the observed matrix (subjects x stats)."""
    st = check_stats(stats)
    return (st, check_int("n_boot", n_boot, minimum=0, hint="e.g. 200"),
            check_fraction("ci", ci), check_rng(rng), observed_matrix(observed, st))


def stat_dict(stats: tuple[str, ...], values: ArrayLike) -> dict[str, float]:
    """Statistic name -> value, as a fit result reports them."""
    return {k: float(v) for k, v in zip(stats, np.asarray(values, dtype=float), strict=True)}


def weights_vector(weights: Mapping[str, float], stats: tuple[str, ...]) -> NDArray:
    missing = [k for k in stats if k not in weights]
    if missing:
        raise ValueError(f"weights lacks entries for {missing}; give one weight per stat.")
    w = np.array([float(weights[k]) for k in stats])
    if not np.all(np.isfinite(w)) or np.any(w < 0) or not np.any(w > 0):
        raise ValueError(f"weights must be finite, >= 0 and not all 0, got {dict(weights)}.")
    return w


def model_variance(arr: TableArrays) -> NDArray:
    """Median over the grid of the between-seed variance of one series' statistic.

    ``arr.Y`` has the seeds on its second-last axis and the statistics on its last: one
    grid axis for a :class:`TableArrays`, several for a surface fit's arrays (the median
    is then over every node).
    """
    var = np.var(arr.Y, axis=-2, ddof=1)
    return np.median(var.reshape(-1, var.shape[-1]), axis=0)



def subject_weights(X: NDArray, arr: TableArrays, stats: tuple[str, ...],
                    weights: Mapping[str, float] | None) -> NDArray:
    """The weights of the per-subject fits: the given ones, else 1 / (variance of ONE
    series' statistic + Var_seeds / n_seeds).

    ``arr`` is a 1-D fit's :class:`TableArrays` or a surface fit's arrays (the same ``Y``
    and ``seeds``). The first term is the between-subject variance (ddof=1) of ``X``
    (subjects x stats),
    or the model's between-seed variance (:func:`model_variance`) for one subject or a
    zero variance; the second is the noise of the simulated mean.
    """
    if weights is not None:
        return weights_vector(weights, stats)
    var = np.var(X, axis=0, ddof=1) if X.shape[0] >= 2 else np.full(len(stats), np.nan)
    bad = ~(np.isfinite(var) & (var > 0))
    model = model_variance(arr)
    var = np.where(bad, model, var) + model / arr.seeds.size
    if np.any(~(var > 0)):
        raise ValueError("cannot weight a stat with zero variance in data and model; "
                         "drop it from stats or pass weights.")
    return 1.0 / var

def default_weights(X: NDArray, boot_obs: NDArray, arr: TableArrays, st: tuple[str, ...],
                     sim_noise: bool) -> tuple[NDArray, str]:
    """w_k = 1 / (Var_boot(cohort mean) [+ Var_seeds / n_seeds]); see module notes."""
    n_subj = X.shape[0]
    n_boot = boot_obs.shape[0]
    var = np.var(boot_obs, axis=0, ddof=1) if n_boot >= 2 else np.var(X, axis=0) / n_subj
    source = "bootstrap"
    bad = ~(np.isfinite(var) & (var > 0)) | (n_subj < 2)
    model = model_variance(arr)
    if bad.any():
        var = np.where(bad, model / n_subj, var)
        source = "model" if bad.all() else "bootstrap+model"
    if sim_noise:
        var = var + model / arr.seeds.size
        source += "+sim"
    if np.any(~(var > 0)):
        raise ValueError(
            f"cannot weight stats {[k for k, v in zip(st, var, strict=True) if not v > 0]}: "
            "zero variance in data and model; drop them from stats or pass weights."
        )
    return 1.0 / var, source

