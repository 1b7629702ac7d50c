"""Fitting more than A: the simulated method of moments on a product grid A x r0n [x C].

The one-parameter fit (``fit._per_condition``) holds r0n and C at their
``scpg_*`` values. Here A is fitted jointly with the chain's correlation range r0n (and,
optionally, the walker's step C), by the same method (docs/method.md §4, "Fitting more
than A"):

* :func:`surface_table` simulates every node of the product grid for every seed with
  common random numbers: per (r0n, C) combination it is the
  :func:`~gaitfractal.fit.simulation_table` of those values with the same seeds
  (its jobs, all combinations run in one pool), so a seed's chain innovations and walker
  steps are shared by every node (r0n only filters the same innovations, C only scales
  the same steps, A only changes the deterministic oscillator);
* :class:`Surface` interpolates each statistic's seed mean over the log-parameter grid
  by tensor-product PCHIP (monotone cubic along each axis in turn, A first: the 1-D
  fit's interpolant along A), never extrapolating;
* :func:`fit_surface` minimises the 1-D fit's weighted objective
  ``D = sum_k w_k (obs_k - sim_k)^2`` (same weights) on a fine grid of the interpolant,
  polished by a bounded pattern search in log parameters (:meth:`Surface.minimise`; it
  finds Nelder-Mead's minimum at a tenth of the cost), and bootstraps subjects, seeds and
  both for percentile intervals of every parameter; :func:`fit_surface_subjects` fits
  each subject on the same surface with the 1-D fit's parametric bootstrap;
* :func:`fit_surface_cohort` runs every condition (coarse grid, refinement in A around
  the coarse fit, fits), as :func:`~gaitfractal.fit.fit_cohort` does for A alone.

A grid node where any seed failed is handled as the 1-D fit handles a failed A: the grid
stays a product grid, so whole slices are dropped, each time the slice (of any axis)
with the largest share of failed nodes, until no failed node is left.

Examples
--------
>>> g = log_grid(2, 200, 3)
>>> [round(float(v), 6) for v in g]
[2.0, 20.0, 200.0]
>>> check_params("A,r0n")
('A', 'r0n')
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass

import numpy as np
import pandas as pd
from numpy.typing import ArrayLike, NDArray
from scipy.interpolate import PchipInterpolator

from gaitfractal._validation import check_int, check_rng, check_seeds
from gaitfractal.fit._constants import (
    _DEFAULTS,
    DEFAULT_STATS,
    FINE_POINTS,
    MIN_SEEDS,
    STATS,
    check_stats,
)
from gaitfractal.fit._curve import (
    at_boundary,
    default_weights,
    fit_inputs,
    interval,
    stat_dict,
    subject_weights,
    weights_vector,
)
from gaitfractal.fit._design import (
    DEFAULT_BY,
    check_by,
    fit_conditions,
    split_conditions,
)
from gaitfractal.fit._results import CohortFit, SurfaceFit, boundary_text
from gaitfractal.fit._table import (
    SURFACE_PARAMS,
    check_grids,
    check_params,
    log_grid,
    settings_grids,
    surface_table,
)
from gaitfractal.model import SCPGParams
from gaitfractal.settings import (
    AnalysisSettings,
    CleaningSettings,
    FitSettings,
)

__all__ = [
    "SURFACE_FINE_BUDGET",
    "SURFACE_PARAMS",
    "Surface",
    "SurfaceArrays",
    "check_params",
    "fit_surface",
    "fit_surface_cohort",
    "fit_surface_subjects",
    "log_grid",
    "settings_grids",
    "surface_arrays",
    "surface_from",
    "surface_table",
]

#: Most nodes of the fine grid searched before the polish (the points per grid interval,
#: the same on every axis, are the most that fit, at most FINE_POINTS).
SURFACE_FINE_BUDGET = 40_000

#: Polish of a fine-grid minimum (:meth:`Surface._polish`): points per side of the local
#: grid (the step shrinks by this factor), the final step in log parameter, and at most
#: this many local grids.
_POLISH = {"zoom": 8, "xatol": 1e-7, "max_iter": 60}


@dataclass(frozen=True)
class SurfaceArrays:
    """A surface table as arrays: the kept grid values per parameter and the statistics.

    Attributes
    ----------
    params : tuple of str
    axes : tuple of NDArray
        The grid values kept per parameter (slices with a failed seed dropped).
    seeds : NDArray
    Y : NDArray, shape (*grid shape, n_seeds, n_stats)
    n_dropped : dict
        Parameter -> grid values dropped because a seed failed there.
    """

    params: tuple[str, ...]
    axes: tuple[NDArray[np.float64], ...]
    seeds: NDArray[np.int64]
    Y: NDArray[np.float64]
    n_dropped: dict[str, int]

    @property
    def shape(self) -> tuple[int, ...]:
        return tuple(a.size for a in self.axes)


def _drop_failed(good: NDArray[np.bool_]) -> list[NDArray[np.bool_]]:
    """Slices to keep per axis so that every kept node is good: repeatedly drop the slice
    with the largest share of failed nodes (ties: the earlier axis, then the lower value).
    In one dimension this drops exactly the failed values."""
    keep = [np.ones(n, dtype=bool) for n in good.shape]
    while True:
        sub = good[np.ix_(*[np.flatnonzero(k) for k in keep])]
        if sub.all():
            return keep
        best = (-1.0, 0, 0)
        for ax in range(sub.ndim):
            others = tuple(i for i in range(sub.ndim) if i != ax)
            share = 1.0 - sub.mean(axis=others) if others else 1.0 - sub.astype(float)
            j = int(np.argmax(share))
            if share[j] > best[0]:
                best = (float(share[j]), ax, j)
        _, ax, j = best
        keep[ax][np.flatnonzero(keep[ax])[j]] = False


def surface_arrays(table: pd.DataFrame, stats: tuple[str, ...],
                   params: Sequence[str]) -> SurfaceArrays:
    """Check a :func:`surface_table` and turn it into :class:`SurfaceArrays`."""
    names = check_params(params)
    if not isinstance(table, pd.DataFrame):
        raise ValueError(f"table must be a DataFrame, got {type(table).__name__}.")
    missing = [c for c in (*names, "seed", *stats) if c not in table.columns]
    if missing:
        raise ValueError(f"table lacks columns {missing}; build it with surface_table() "
                         f"(columns {', '.join(names)}, seed, {', '.join(STATS)}).")
    if table.empty:
        raise ValueError("table is empty; build it with surface_table().")
    axes = tuple(np.unique(table[p].to_numpy(dtype=float)) for p in names)
    seeds = np.unique(table["seed"].to_numpy())
    shape = tuple(a.size for a in axes)
    if len(table) != math.prod(shape) * seeds.size or table.duplicated([*names, "seed"]).any():
        raise ValueError(
            f"table must hold exactly one row per ({', '.join(names)}, seed) of a product "
            f"grid: got {len(table)} rows for {' x '.join(map(str, shape))} values x "
            f"{seeds.size} seeds; rebuild it with surface_table() and the same seeds.")
    if seeds.size < MIN_SEEDS:
        raise ValueError(f"too few seeds in table: {seeds.size}, need at least {MIN_SEEDS} "
                         "(use >= 20 for a real fit).")
    for p, a in zip(names, axes, strict=True):
        if not np.all(np.isfinite(a)) or np.any(a <= 0):
            raise ValueError(f"table {p} values must be finite and positive, got {a}.")
    ordered = table.sort_values([*names, "seed"], kind="stable")
    Y = ordered[list(stats)].to_numpy(dtype=float).reshape(*shape, seeds.size, len(stats))
    good = np.all(np.isfinite(Y), axis=(-2, -1))
    if "ok" in ordered.columns:
        good &= ordered["ok"].to_numpy(dtype=bool).reshape(*shape, seeds.size).all(axis=-1)
    keep = _drop_failed(good)
    short = [p for p, k in zip(names, keep, strict=True) if k.sum() < 2]
    if short:
        raise ValueError(
            f"table has fewer than 2 values of {short} where every seed succeeded at every "
            "node; need at least 2 per parameter to interpolate. Narrow the grids to values "
            "the model can simulate.")
    Y = Y[np.ix_(*[np.flatnonzero(k) for k in keep])]
    return SurfaceArrays(names, tuple(a[k] for a, k in zip(axes, keep, strict=True)), seeds,
                         Y, {p: int((~k).sum()) for p, k in zip(names, keep, strict=True)})


def _fine_axis(u: NDArray[np.float64], m: int) -> NDArray[np.float64]:
    parts = [np.linspace(a, b, m, endpoint=False) for a, b in zip(u[:-1], u[1:], strict=True)]
    return np.concatenate([*parts, u[-1:]])


class Surface:
    """Simulated means interpolated over u = log(parameters) by tensor-product PCHIP.

    Along each axis in turn (A first) a monotone cubic (PCHIP) interpolates the values of
    the previous step; with one axis this is the 1-D fit's curve. Nothing is
    extrapolated: points outside the grid box are NaN, and the fits stay inside it.

    Parameters
    ----------
    u : tuple of NDArray
        Log grid values per axis (at least 2 each, increasing).
    means : NDArray, shape (*grid shape, n_stats)
        Seed means of the statistics at the nodes.

    Examples
    --------
    >>> u = (np.log([1.0, 2.0, 4.0]), np.log([10.0, 100.0]))
    >>> means = (u[0][:, None, None] + 2 * u[1][None, :, None]) * np.ones((1, 1, 2))
    >>> s = Surface(u, means)
    >>> x = np.array([np.log(3.0), np.log(30.0)])
    >>> bool(np.allclose(s(x), np.log(3.0) + 2 * np.log(30.0)))
    True
    >>> ux, d = s.minimise(s(x), np.ones(2))
    >>> bool(np.allclose(s(ux), s(x)) and d < 1e-12)
    True
    """

    def __init__(self, u: tuple[NDArray[np.float64], ...], means: NDArray[np.float64]):
        self.u = tuple(np.asarray(a, dtype=float) for a in u)
        self.ndim = len(self.u)
        self.lower = np.array([a[0] for a in self.u])
        self.upper = np.array([a[-1] for a in self.u])
        self._first = PchipInterpolator(self.u[0], means, axis=0, extrapolate=False)
        intervals = [a.size - 1 for a in self.u]
        m = FINE_POINTS
        while m > 1 and math.prod(n * m + 1 for n in intervals) > SURFACE_FINE_BUDGET:
            m -= 1
        self.fine = tuple(_fine_axis(a, m) for a in self.u)
        v = self.grid_values(self.fine)
        self.fine_shape = v.shape[:-1]
        self.fine_values = v.reshape(-1, v.shape[-1])
        self._step = np.array([(a[-1] - a[0]) / (a.size - 1) / m for a in self.u])

    def grid_values(self, points: Sequence[ArrayLike]) -> NDArray[np.float64]:
        """The interpolated means on the product of ``points`` (one 1-D array of u per
        axis, inside the grid): shape (*lengths, n_stats)."""
        v = self._first(np.asarray(points[0], dtype=float))
        for j in range(1, self.ndim):
            v = PchipInterpolator(self.u[j], v, axis=j, extrapolate=False)(
                np.asarray(points[j], dtype=float))
        return v

    def __call__(self, u: ArrayLike) -> NDArray[np.float64]:
        """The interpolated means (n_stats,) at one point u (one log value per axis)."""
        x = np.asarray(u, dtype=float)
        return self.grid_values([x[j:j + 1] for j in range(self.ndim)]).reshape(-1)

    def fine_point(self, i: int) -> NDArray[np.float64]:
        """The u of fine-grid node i (flat index)."""
        idx = np.unravel_index(i, self.fine_shape)
        return np.array([f[k] for f, k in zip(self.fine, idx, strict=True)])

    def minimise(self, target: NDArray, w: NDArray) -> tuple[NDArray[np.float64], float]:
        """(u*, D*) minimising sum_k w_k (target_k - mean_k(u))^2 inside the grid box."""
        d = ((self.fine_values - target) ** 2) @ w
        i = int(np.argmin(d))
        return self._polish(self.fine_point(i), float(d[i]), target, w)

    def minimise_many(self, targets: NDArray, w: NDArray) -> NDArray[np.float64]:
        """u* (n_rep, n_params) for each row of targets (n_rep, n_stats)."""
        sq = (self.fine_values ** 2) @ w
        out = np.empty((targets.shape[0], self.ndim))
        for start in range(0, targets.shape[0], 64):
            t = targets[start:start + 64]
            # D up to the per-target constant sum_k w_k t_k^2, which does not move the argmin
            d = sq[:, None] - 2.0 * (self.fine_values @ (w[:, None] * t.T))
            for r, i in enumerate(np.argmin(d, axis=0)):
                d_i = float(((self.fine_values[i] - t[r]) ** 2) @ w)
                out[start + r] = self._polish(self.fine_point(int(i)), d_i, t[r], w)[0]
        return out

    def _polish(self, u0: NDArray, d0: float, target: NDArray,
                w: NDArray) -> tuple[NDArray[np.float64], float]:
        """Bounded pattern search from the best fine-grid node: the objective on a local
        product grid of +-1 step (2 ZOOM + 1 points per axis, clipped to the box); the
        centre moves to its best point, and the step shrinks by ZOOM once that point is
        inside the local grid (it keeps its size while the search walks along a valley)."""
        best, best_d, step = u0.copy(), d0, self._step.copy()
        offsets = np.linspace(-1.0, 1.0, 2 * _POLISH["zoom"] + 1)
        for _ in range(_POLISH["max_iter"]):
            local = [np.unique(np.clip(best[j] + step[j] * offsets, self.lower[j],
                                       self.upper[j])) for j in range(self.ndim)]
            d = ((self.grid_values(local) - target) ** 2) @ w
            idx = np.unravel_index(int(np.argmin(d)), d.shape)
            if d[idx] < best_d:
                best = np.array([pts[k] for pts, k in zip(local, idx, strict=True)])
                best_d = float(d[idx])
            inside = [0 < k < len(pts) - 1 or pts[k] in (lo, hi)
                      for pts, k, lo, hi in zip(local, idx, self.lower, self.upper, strict=True)]
            if all(inside):
                step = step / _POLISH["zoom"]
                if np.all(step < _POLISH["xatol"]):
                    break
        return best, best_d


def surface_from(arr: SurfaceArrays, seed_idx: NDArray | None = None) -> Surface:
    """The :class:`Surface` of the seed means (over ``seed_idx``, default all seeds)."""
    Y = arr.Y if seed_idx is None else np.take(arr.Y, seed_idx, axis=-2)
    return Surface(tuple(np.log(a) for a in arr.axes), Y.mean(axis=-2))


def _intervals(log_values: NDArray, names: tuple[str, ...],
               ci: float) -> dict[str, tuple[float, float]]:
    return {p: interval(log_values[:, j], ci) for j, p in enumerate(names)}


def fit_surface(
    observed: pd.DataFrame,
    table: pd.DataFrame,
    *,
    params: str | Sequence[str] = ("A", "r0n"),
    stats: Sequence[str] = DEFAULT_STATS,
    weights: Mapping[str, float] | None = None,
    sim_noise: bool = _DEFAULTS.sim_noise,
    n_boot: int = _DEFAULTS.n_boot,
    ci: float = _DEFAULTS.ci,
    rng: np.random.Generator,
) -> SurfaceFit:
    """Fit several parameters of one condition: cohort mean statistics against the
    interpolated seed means of a :func:`surface_table`.

    Parameters
    ----------
    observed : DataFrame
        One row per subject, with a column per statistic in ``stats``.
    table : DataFrame
        :func:`surface_table` of the condition (>= 2 seeds, >= 2 values per parameter).
    params : str or sequence of str, default ("A", "r0n")
        The table's gridded parameters: "A,r0n" or "A,r0n,C".
    stats, weights, sim_noise, n_boot, ci, rng
        As in :func:`~gaitfractal.fit.fit_condition`: the weights are 1 / (bootstrap
        variance over subjects of the cohort mean + between-seed variance of one series,
        median over the grid nodes, / n_seeds).

    Returns
    -------
    SurfaceFit

    Notes
    -----
    The minimum of D over the grid box is found on a fine grid of the interpolated
    surface (the same number of points per grid interval on every axis, as many as
    :data:`SURFACE_FINE_BUDGET` nodes allow, at most FINE_POINTS) and polished by a
    pattern search bounded to the box (:meth:`Surface._polish`). Bootstrap replicates
    keep the weights fixed and refit with resampled subjects, resampled seeds, or both
    (the reported ``low, high``).
    """
    st, n_boot, ci, rng, X = fit_inputs(observed, stats, n_boot, ci, rng)
    arr = surface_arrays(table, st, params)
    names = arr.params
    n_subj, n_seeds = X.shape[0], arr.seeds.size
    subj_idx = rng.integers(0, n_subj, size=(n_boot, n_subj))
    seed_idx = rng.integers(0, n_seeds, size=(n_boot, n_seeds))
    boot_obs = X[subj_idx].mean(axis=1) if n_boot else np.empty((0, len(st)))
    if weights is not None:
        w, source = weights_vector(weights, st), "given"
    else:
        w, source = default_weights(X, boot_obs, arr, st, sim_noise)

    target = X.mean(axis=0)
    surf = surface_from(arr)
    u_hat, d_hat = surf.minimise(target, w)
    u_subj = surf.minimise_many(boot_obs, w) if n_boot else np.empty((0, len(names)))
    u_seed = np.empty((n_boot, len(names)))
    u_both = np.empty((n_boot, len(names)))
    for b in range(n_boot):
        s = surface_from(arr, seed_idx[b])
        u_seed[b] = s.minimise(target, w)[0]
        u_both[b] = s.minimise(boot_obs[b], w)[0]

    joint = _intervals(u_both, names, ci)
    return SurfaceFit(
        params=names, estimate={p: float(np.exp(u_hat[j])) for j, p in enumerate(names)},
        low={p: v[0] for p, v in joint.items()}, high={p: v[1] for p, v in joint.items()},
        subjects_interval=_intervals(u_subj, names, ci),
        seeds_interval=_intervals(u_seed, names, ci), objective=d_hat,
        n_evaluations=int(math.prod(arr.shape) * n_seeds), stats=st,
        observed=stat_dict(st, target), simulated=stat_dict(st, surf(u_hat)),
        weights=stat_dict(st, w),
        at_boundary={p: at_boundary(u_hat[j], arr.axes[j]) for j, p in enumerate(names)},
        n_subjects=n_subj, n_seeds=int(n_seeds),
        grids={p: tuple(float(v) for v in a) for p, a in zip(names, arr.axes, strict=True)},
        ci=ci, boot=np.exp(u_both), weight_source=source,
    )


def fit_surface_subjects(
    observed: pd.DataFrame,
    table: pd.DataFrame,
    *,
    params: str | Sequence[str] = ("A", "r0n"),
    stats: Sequence[str] = DEFAULT_STATS,
    weights: Mapping[str, float] | None = None,
    subject_col: str = "subject",
    n_boot: int = _DEFAULTS.n_boot,
    ci: float = _DEFAULTS.ci,
    rng: np.random.Generator,
) -> pd.DataFrame:
    """Fit every parameter for each subject separately, on the condition's surface.

    Parameters
    ----------
    observed : DataFrame
        One row per subject: ``subject_col`` (optional; default the row position) and the
        ``stats`` columns.
    table : DataFrame
        The condition's :func:`surface_table`.
    params, stats
        As in :func:`fit_surface`.
    weights : mapping, optional
        Default, as :func:`~gaitfractal.fit.fit_subjects`: 1 / (between-subject variance
        of one series' statistic, or the model's between-seed variance for one subject,
        + Var_seeds / n_seeds).
    subject_col : str, default "subject"
    n_boot : int, default 200
        Parametric bootstrap replicates; 0 skips the intervals.
    ci : float, default 0.95
    rng : numpy.random.Generator

    Returns
    -------
    DataFrame
        One row per subject: subject; per parameter p: p, p_low, p_high; objective,
        at_boundary (the parameters at a grid end, e.g. "r0n:upper"), at_boundary_<p>
        and, per stat, obs_<stat> and sim_<stat>.

    Notes
    -----
    As in the 1-D fit, every subject is compared with the table simulated at the
    condition's f0 and mix of lengths, and the interval is a parametric bootstrap: each
    replicate resamples the seeds and adds to the subject's statistics the deviation of
    one randomly chosen simulated series from the ensemble mean at the grid node nearest
    the subject's fit. One subject's ~500 strides identify (A, r0n) far less well than a
    cohort: expect wide intervals and many fits at a grid end.
    """
    st, n_boot, ci, rng, X = fit_inputs(observed, stats, n_boot, ci, rng)
    arr = surface_arrays(table, st, params)
    names = arr.params
    n_subj, n_seeds = X.shape[0], arr.seeds.size
    subjects = (observed[subject_col].tolist() if subject_col in observed.columns
                else list(range(n_subj)))
    w = subject_weights(X, arr, st, weights)

    surf = surface_from(arr)
    resid = arr.Y - arr.Y.mean(axis=-2, keepdims=True)  # (*grid, n_seeds, n_stats)
    seed_idx = rng.integers(0, n_seeds, size=(n_boot, n_seeds))
    noise_idx = rng.integers(0, n_seeds, size=(n_subj, n_boot))
    fits = [surf.minimise(X[i], w) for i in range(n_subj)]
    logs = [np.log(a) for a in arr.axes]
    nodes = [tuple(int(np.argmin(np.abs(g - u[j]))) for j, g in enumerate(logs))
             for u, _ in fits]
    u_boot = np.empty((n_subj, n_boot, len(names)))
    for b in range(n_boot):
        targets = np.array([X[i] + resid[(*nodes[i], noise_idx[i, b])] for i in range(n_subj)])
        u_boot[:, b] = surface_from(arr, seed_idx[b]).minimise_many(targets, w)

    rows = []
    for i, (u_hat, d_hat) in enumerate(fits):
        ints = _intervals(u_boot[i], names, ci)
        flags = {p: at_boundary(u_hat[j], arr.axes[j]) for j, p in enumerate(names)}
        row = {"subject": subjects[i]}
        for j, p in enumerate(names):
            row.update({p: float(np.exp(u_hat[j])), f"{p}_low": ints[p][0],
                        f"{p}_high": ints[p][1]})
        row.update({"objective": d_hat, "at_boundary": boundary_text(flags)})
        row.update({f"at_boundary_{p}": f for p, f in flags.items()})
        sim = surf(u_hat)
        for k, name in enumerate(st):
            row[f"obs_{name}"] = float(X[i, k])
            row[f"sim_{name}"] = float(sim[k])
        rows.append(row)
    return pd.DataFrame(rows)


def fit_surface_cohort(
    observed: pd.DataFrame,
    *,
    seeds: Sequence[int],
    params: str | Sequence[str] = ("A", "r0n"),
    grids: Mapping[str, ArrayLike] | None = None,
    base_params: SCPGParams | None = None,
    stats: Sequence[str] = DEFAULT_STATS,
    refine: int = _DEFAULTS.refine,
    sim_noise: bool = _DEFAULTS.sim_noise,
    n_boot: int = _DEFAULTS.n_boot,
    ci: float = _DEFAULTS.ci,
    subjects: bool = _DEFAULTS.subjects,
    analysis: AnalysisSettings = AnalysisSettings(),
    cleaning: CleaningSettings = CleaningSettings(),
    by: Sequence[str] = DEFAULT_BY,
    n_jobs: int = 1,
    rng: np.random.Generator,
    log: Callable[[str], None] | None = None,
) -> CohortFit:
    """Fit A and r0n (and C) for every condition of a cohort.

    Parameters
    ----------
    observed : DataFrame
        As in :func:`~gaitfractal.fit.fit_cohort`: one row per (subject, condition).
    seeds : sequence of int
        Seeds of the simulations (>= 2; use >= 20); the same for every node and condition.
    params : str or sequence of str, default ("A", "r0n")
        "A,r0n" or "A,r0n,C" (A alone works too, but ``fit_cohort`` is the 1-D fit).
    grids : mapping, optional
        Parameter -> coarse grid; default the :class:`~gaitfractal.settings.FitSettings`
        defaults (:func:`settings_grids`).
    base_params : SCPGParams, optional
        Shared parameters (gamma, B, mu, ...); default SCPGParams(). f0 (and f0n without
        ``pace`` in ``by``) is set per condition, the gridded parameters per node.
    stats, refine, sim_noise, n_boot, ci, subjects, analysis, cleaning, by, n_jobs, rng, log
        As in :func:`~gaitfractal.fit.fit_cohort`; ``refine`` adds A values (for every
        (r0n, C) combination) next to the coarse fit's A, and ``subjects`` runs
        :func:`fit_surface_subjects`.

    Returns
    -------
    CohortFit
        ``fits`` maps the by-values to :class:`SurfaceFit`; the conditions table has the
        columns naming the condition, f0, f0n, paper_A (paper's design only) and those of
        :meth:`SurfaceFit.as_row`.

    Notes
    -----
    Without ``pace`` in ``by`` each condition walks at its own self-selected pace, so
    f0n = f0 and r0 = r0n; with the paper's design r0 = r0n [1 + B (f0 - f0n)^2] at each
    pace, and r0n is the normal-pace range of each condition's own fit.
    """
    st = check_stats(stats)
    names = check_params(params)
    seed_list = check_seeds(seeds, MIN_SEEDS)
    rng = check_rng(rng)
    check_int("refine", refine, minimum=0)
    base = SCPGParams() if base_params is None else base_params
    if grids is None:
        grids = settings_grids(FitSettings(params=",".join(names)))
    checked = check_grids(grids)
    if tuple(checked) != names:
        raise ValueError(f"grids must have one grid per fitted parameter {names}, in that "
                         f"order; got {tuple(checked)}.")
    short = [p for p, g in checked.items() if g.size < 2]
    if short:
        raise ValueError(f"the grids of {short} need at least 2 values to interpolate.")
    by = check_by(by)
    conds = split_conditions(observed, st, base, len(seed_list), by=by)
    kw = {"analysis": analysis, "cleaning": cleaning, "n_jobs": n_jobs}
    fit_kw = {"params": names, "stats": st, "ci": ci}
    fits, conditions, subjects_table, table_all = fit_conditions(
        conds, rng=rng, refine=refine, sort_by=(*names, "seed"), log=log,
        simulate=lambda cond, A: surface_table(
            cond.params, checked if A is None else {**checked, "A": A}, cond.lengths,
            seed_list, **kw),
        fit=lambda grp, table, n_boot=n_boot, rng=None: fit_surface(
            grp, table, **fit_kw, sim_noise=sim_noise, n_boot=n_boot, rng=rng),
        fit_subjects=(lambda grp, table, rng: fit_surface_subjects(
            grp, table, **fit_kw, n_boot=n_boot, rng=rng)) if subjects else None,
        row=lambda cond: {"f0n": cond.params.f0n},
        detail=lambda cond, fit: f"{cond.label}: " + ", ".join(
            f"{p} = {fit.estimate[p]:.3g}" for p in names))

    settings = {"grids": {p: [float(v) for v in g] for p, g in checked.items()},
                "seeds": list(seed_list), "stats": list(st), "refine": refine,
                "sim_noise": sim_noise, "n_boot": n_boot, "ci": ci,
                "analysis": analysis.as_dict(), "cleaning": cleaning.as_dict(),
                "base_params": dataclasses.asdict(base), "by": list(by), "params": list(names)}
    return CohortFit(conditions=conditions, subjects=subjects_table, table=table_all,
                     fits=fits, n_evaluations=len(table_all), settings=settings)
