"""Simulation-based fits of the SCPG model to summary statistics, with uncertainty.

West & Scafetta (2003) chose the SCPG parameters by hand and showed one realisation.
This module estimates them by the simulated method of moments (docs/method.md §2-§4):
the summary statistics of the cleaned stride series (Hölder h0 and sigma from the
Gaussian fit of the local-exponent histogram, stride CV, DFA alpha) are matched to those
of simulated series of the same lengths.

Architecture
------------
The expensive step is simulating and analysing series. :func:`simulation_table` does it
once per condition: for each A on a grid and each seed, the statistics of one simulated
series. Everything else is arithmetic on that table: :func:`fit_condition` (cohort fit),
:func:`fit_subjects` (one fit per subject), and their bootstrap replicates over subjects
and over seeds. :func:`fit_cohort` runs the six conditions (coarse grid, local refinement,
fits). :func:`paper_model_table` / :func:`fit_paper_model` fit the paper's own model
figures (9, 10); :func:`fit_shared` is the optional global fit of (gamma, r0n, B, C).

Common random numbers (CRN)
---------------------------
A seed fixes the inner-frequency series: :func:`~gaitfractal.scpg.inner_frequencies` is
drawn once per seed and reused (through
:func:`~gaitfractal.scpg.simulate_from_frequencies`) for every A. A changes only the
deterministic oscillator, so each seed's statistics are a smooth-ish function of A and
the objective does not jitter between candidate values. The same seed list is used for
every condition and every candidate of the shared parameters.

Aggregation (the same on both sides)
------------------------------------
* cohort statistic  = mean over subjects of the per-subject statistics;
* simulated statistic = mean over seeds of the per-seed statistics, where the seeds'
  series lengths cycle through the subjects' lengths (seed i gets the length of subject
  i mod n_subjects), so the ensemble has the cohort's mix of lengths.
The simulated means are interpolated in log A by a monotone cubic (PCHIP, exact for
statistics linear in log A) between grid values; they are never extrapolated.

Objective and weights
---------------------
``D(A) = sum_k w_k (obs_k - sim_k(A))^2`` over the chosen statistics k, with
``w_k = 1 / (Var_boot(obs_k) + Var_seeds(k) / n_seeds)``: the bootstrap variance over
subjects of the cohort mean (``n_boot < 2``: its infinite-replicate value
``Var(ddof=0) / n``) plus the variance of the simulated mean over n_seeds seeds (the
between-seed variance of one series, median over the grid; ``sim_noise=False`` drops
this term). Where the bootstrap variance is zero or undefined (one subject) the model's
between-seed variance divided by the number of subjects replaces it, and
``weight_source`` says so. With these weights D is roughly chi-square with
(n_stats - 1) degrees of freedom when the model fits; the statistics are strongly
correlated (h0, alpha and cv all fall with A), so read it as a rough guide.

The minimum is found on a fine grid (:data:`FINE_POINTS` per grid interval) of the
interpolated objective and polished by bounded Brent; a fit at the first or last grid
value is flagged in ``at_boundary``, and its interval is truncated by the grid.

Uncertainty
-----------
Percentile intervals from bootstrap replicates: resampling subjects (observed side),
resampling seeds (simulated side), and both at once (the reported ``A_low, A_high``).
Per-subject fits use a parametric bootstrap (see :func:`fit_subjects`).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Mapping, Sequence
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass, field
from numbers import Integral
from typing import Any

import numpy as np
import pandas as pd
from numpy.typing import ArrayLike, NDArray
from scipy.interpolate import PchipInterpolator
from scipy.optimize import minimize, minimize_scalar

from gaitfractal.analysis import summarise
from gaitfractal.paper import PUBLISHED
from gaitfractal.scpg import (
    PACE_F0,
    PAPER_A,
    SCPGParams,
    inner_frequencies,
    paper_params,
    simulate_from_frequencies,
)
from gaitfractal.surrogates import _check_rng

__all__ = [
    "DEFAULT_STATS",
    "FINE_POINTS",
    "MIN_SEEDS",
    "PAPER_MODEL_LENGTHS",
    "SHARED_PARAMS",
    "STATS",
    "CohortFit",
    "FitResult",
    "PaperModelFit",
    "SharedFit",
    "default_A_grid",
    "fit_cohort",
    "fit_condition",
    "fit_paper_model",
    "fit_shared",
    "fit_subjects",
    "objective_curve",
    "paper_model_table",
    "refine_grid",
    "series_statistics",
    "simulated_means",
    "simulation_table",
]

#: Statistics computed for every series, by :func:`series_statistics`.
STATS = ("h0", "sigma", "cv", "alpha", "mean")
#: Statistics matched by default.
DEFAULT_STATS = ("h0", "sigma", "cv", "alpha")
#: Fewest seeds a fit accepts (a seed bootstrap needs two); use >= 20 for real fits.
MIN_SEEDS = 2
#: Points per grid interval of the fine search of the interpolated objective.
FINE_POINTS = 64
#: Shared SCPG parameters :func:`fit_shared` may fit.
SHARED_PARAMS = ("gamma", "r0n", "B", "C")
#: Series lengths (free, metronome) of the paper-model ensembles: the umwdb walks of
#: method.md §1 (the paper does not give its model series lengths).
PAPER_MODEL_LENGTHS: dict[str, tuple[int, int]] = {
    "slow": (2500, 1250), "normal": (3300, 1650), "fast": (3800, 1900),
}
_PACE_ORDER = ("slow", "normal", "fast")
_BOUNDARY_RTOL = 1e-6

KwargsLike = Mapping[str, Any] | Callable[[int], Mapping[str, Any]] | None


# --------------------------------------------------------------------------------------
# Results
# --------------------------------------------------------------------------------------
@dataclass(frozen=True, eq=False)
class FitResult:
    """Fit of A for one condition (or one subject), with bootstrap intervals.

    Attributes
    ----------
    A : float
        Fitted driver amplitude.
    A_low, A_high : float
        Percentile interval (level ``ci``) from the bootstrap resampling subjects and
        seeds together; NaN when ``n_boot == 0``.
    objective : float
        Weighted squared distance D at the fit (see the module notes).
    n_evaluations : int
        Number of simulated series (A x seed rows) behind the fit.
    stats : tuple of str
        Statistics matched.
    observed, simulated, weights : dict
        Per statistic: the cohort (or subject) value, the interpolated simulated mean at
        ``A``, and the weight w_k.
    A_subjects, A_seeds : (float, float)
        Percentile intervals resampling only subjects, or only seeds (NaN if n_boot == 0).
    at_boundary : str
        ``"lower"`` or ``"upper"`` if the fit sits at an end of the A grid, else ``""``.
    n_subjects, n_seeds : int
    grid : tuple of float
        The A values of the table that were used.
    ci : float
        Interval level.
    boot_A : NDArray, shape (n_boot,)
        A of the joint (subjects and seeds) bootstrap replicates.
    weight_source : str
        ``"given"``, or how the variance was formed: ``"bootstrap"``, ``"model"`` or
        ``"bootstrap+model"`` (fallback, see module notes), with ``"+sim"`` when the
        simulation term was added.
    """

    A: float
    A_low: float
    A_high: float
    objective: float
    n_evaluations: int
    stats: tuple[str, ...]
    observed: dict[str, float]
    simulated: dict[str, float]
    weights: dict[str, float]
    A_subjects: tuple[float, float]
    A_seeds: tuple[float, float]
    at_boundary: str
    n_subjects: int
    n_seeds: int
    grid: tuple[float, ...]
    ci: float
    boot_A: NDArray[np.float64] = field(repr=False)
    weight_source: str = "bootstrap"

    def as_row(self) -> dict[str, Any]:
        """Flat dict for a results table (obs_<stat>, sim_<stat>, w_<stat> columns)."""
        row: dict[str, Any] = {
            "A": self.A, "A_low": self.A_low, "A_high": self.A_high,
            "A_subjects_low": self.A_subjects[0], "A_subjects_high": self.A_subjects[1],
            "A_seeds_low": self.A_seeds[0], "A_seeds_high": self.A_seeds[1],
            "objective": self.objective, "at_boundary": self.at_boundary,
            "n_subjects": self.n_subjects, "n_seeds": self.n_seeds,
            "n_grid": len(self.grid), "n_evaluations": self.n_evaluations,
            "weight_source": self.weight_source, "ci": self.ci,
        }
        for k in self.stats:
            row[f"obs_{k}"] = self.observed[k]
            row[f"sim_{k}"] = self.simulated[k]
            row[f"w_{k}"] = self.weights[k]
        return row


@dataclass(frozen=True, eq=False)
class CohortFit:
    """Result of :func:`fit_cohort`.

    Attributes
    ----------
    conditions : DataFrame
        One row per condition: pace, metronome, f0, paper_A and the columns of
        :meth:`FitResult.as_row`.
    subjects : DataFrame
        One row per (condition, subject), from :func:`fit_subjects` (empty if not run).
    table : DataFrame
        All simulation tables, with pace, metronome and f0 columns.
    fits : dict
        (pace, metronome) -> FitResult.
    n_evaluations : int
        Simulated series in total.
    settings : dict
        The settings used (grid, seeds, stats, refinement, base parameters).
    """

    conditions: pd.DataFrame
    subjects: pd.DataFrame
    table: pd.DataFrame
    fits: dict[tuple[str, bool], FitResult]
    n_evaluations: int
    settings: dict[str, Any]


@dataclass(frozen=True, eq=False)
class PaperModelFit:
    """Result of :func:`fit_paper_model`.

    Attributes
    ----------
    fits : DataFrame
        One row per (standardize, subset) with subset in {"all", "free", "metronome"}:
        the quantities matched (e.g. "h0+sigma"), fitted gamma with its seed-bootstrap
        interval, objective (sum of squared z), number
        of target numbers, at_boundary, max |z|, and the objective at the paper's gamma.
    summary : DataFrame
        One row per (standardize, setting, pace, metronome, quantity), setting in
        {"fitted", "paper"} (gamma of the "all" fit, or the paper's 0.02): paper value,
        ensemble mean, ensemble SD (between seeds, one realisation), z = (paper - mean)/SD.
    best : dict
        The reading (standardize) and gamma with the lower "all" objective.
    n_evaluations : int
        Simulated series behind the table.
    """

    fits: pd.DataFrame
    summary: pd.DataFrame
    best: dict[str, Any]
    n_evaluations: int


@dataclass(frozen=True, eq=False)
class SharedFit:
    """Result of :func:`fit_shared`.

    Attributes
    ----------
    params : dict
        Fitted shared parameters (name -> value).
    objective, initial_objective : float
        Sum over conditions of the profiled objective (A refitted per condition), at the
        fit and at the starting values.
    conditions : DataFrame
        Per condition at the fit: pace, metronome, f0, A, objective, at_boundary.
    history : DataFrame
        Every candidate evaluated: the parameter values and the objective.
    n_evaluations : int
        Simulated series in total.
    converged : bool
        Whether Nelder-Mead met its tolerances within ``maxfev``.
    """

    params: dict[str, float]
    objective: float
    initial_objective: float
    conditions: pd.DataFrame
    history: pd.DataFrame
    n_evaluations: int
    converged: bool


# --------------------------------------------------------------------------------------
# Validation helpers
# --------------------------------------------------------------------------------------
def _check_stats(stats: Sequence[str], allowed: Sequence[str] = STATS) -> tuple[str, ...]:
    if isinstance(stats, str):
        stats = (stats,)
    out = tuple(stats)
    if not out:
        raise ValueError(f"stats is empty; choose from {tuple(allowed)}.")
    for k in out:
        if k not in allowed:
            raise ValueError(f"unknown stat name {k!r} in stats; choose from {tuple(allowed)}.")
    if len(set(out)) != len(out):
        raise ValueError(f"stats has duplicates: {out}; list each statistic once.")
    return out


def _check_grid(values: ArrayLike, name: str = "A_grid") -> NDArray[np.float64]:
    arr = np.atleast_1d(np.asarray(values, dtype=float))
    if arr.ndim != 1 or arr.size < 1:
        raise ValueError(f"{name} must be a non-empty 1-D sequence, got shape {arr.shape}.")
    if not np.all(np.isfinite(arr)) or np.any(arr <= 0):
        raise ValueError(
            f"{name} must be finite and positive (it is interpolated in log), got {arr}; "
            "use e.g. default_A_grid()."
        )
    if np.any(np.diff(arr) <= 0):
        raise ValueError(
            f"{name} must be strictly increasing, got {arr}; sort it and drop duplicates "
            "(numpy.unique)."
        )
    return arr


def _check_seeds(seeds: Sequence[int], minimum: int = 1) -> tuple[int, ...]:
    try:
        out = tuple(seeds)
    except TypeError:
        raise ValueError(
            f"seeds must be a sequence of integers, got {seeds!r}; e.g. range(20)."
        ) from None
    for s in out:
        if not isinstance(s, Integral) or isinstance(s, bool) or s < 0:
            raise ValueError(f"seeds must be non-negative integers, got {s!r}; e.g. range(20).")
    out = tuple(int(s) for s in out)
    if len(set(out)) != len(out):
        raise ValueError(f"seeds has duplicates: {out}; pass distinct seeds.")
    if len(out) < minimum:
        raise ValueError(
            f"too few seeds: got {len(out)}, need at least {minimum} "
            f"(use >= 20 for a real fit, e.g. seeds=range(20))."
        )
    return out


def _check_lengths(n_strides: int | Sequence[int], n_seeds: int) -> tuple[int, ...]:
    if isinstance(n_strides, Integral) and not isinstance(n_strides, bool):
        lengths = (int(n_strides),) * n_seeds
    else:
        try:
            lengths = tuple(n_strides)  # type: ignore[arg-type]
        except TypeError:
            raise ValueError(
                f"n_strides must be an int or one int per seed, got {n_strides!r}."
            ) from None
        if len(lengths) != n_seeds:
            raise ValueError(
                f"n_strides has {len(lengths)} values but there are {n_seeds} seeds; "
                "pass one length per seed, or a single int."
            )
    for n in lengths:
        if not isinstance(n, Integral) or isinstance(n, bool) or n < 1:
            raise ValueError(f"n_strides must be positive integers, got {n!r}.")
    return tuple(int(n) for n in lengths)


def _check_ci(ci: float) -> float:
    if not 0 < ci < 1:
        raise ValueError(f"ci must lie in (0, 1), got {ci!r}; e.g. 0.95.")
    return float(ci)


def _check_n_boot(n_boot: int) -> int:
    if not isinstance(n_boot, Integral) or isinstance(n_boot, bool) or n_boot < 0:
        raise ValueError(f"n_boot must be an integer >= 0, got {n_boot!r}; e.g. 200.")
    return int(n_boot)


def _check_n_jobs(n_jobs: int) -> int:
    if not isinstance(n_jobs, Integral) or isinstance(n_jobs, bool) or n_jobs < 1:
        raise ValueError(f"n_jobs must be an integer >= 1, got {n_jobs!r}.")
    return int(n_jobs)


def _resolve_kwargs(kwargs: KwargsLike, n: int) -> dict[str, Any]:
    if kwargs is None:
        return {}
    if callable(kwargs):
        return dict(kwargs(n))
    return dict(kwargs)


# --------------------------------------------------------------------------------------
# Statistics of one series
# --------------------------------------------------------------------------------------
def series_statistics(
    x: ArrayLike,
    *,
    holder_kwargs: KwargsLike = None,
    bin_width: float = 0.02,
    dfa_kwargs: KwargsLike = None,
) -> dict[str, float]:
    """Summary statistics of one stride series, as matched by the fits.

    Parameters
    ----------
    x : array_like, shape (N,)
        Stride intervals (s), finite, positive mean.
    holder_kwargs : mapping or callable, optional
        Keyword arguments of :func:`gaitfractal.holder.local_holder_exponents` (default:
        its defaults, s_lo = 2), or a callable ``n -> mapping`` such as
        ``AnalysisSettings.holder_kwargs`` for settings that scale with the length.
    bin_width : float, default 0.02
        Histogram bin of :func:`gaitfractal.holder.gaussian_fit`.
    dfa_kwargs : mapping or callable, optional
        Keyword arguments of :func:`gaitfractal.dfa.dfa_alpha` (or ``n -> mapping``).

    Returns
    -------
    dict
        ``h0``, ``sigma``: Gaussian fit of the local Hölder exponent histogram;
        ``cv``: standard deviation (ddof=1) / mean; ``alpha``: DFA exponent;
        ``mean``: mean stride (s).

    Examples
    --------
    >>> s = series_statistics(1.0 + 0.02 * np.random.default_rng(0).standard_normal(2000))
    >>> sorted(s)
    ['alpha', 'cv', 'h0', 'mean', 'sigma']
    """
    arr = np.asarray(x, dtype=float)
    if arr.ndim != 1:
        raise ValueError(f"x must be 1-D (one series), got shape {arr.shape}.")
    if not np.all(np.isfinite(arr)):
        raise ValueError("x contains non-finite values; clean the series first.")
    mean = float(arr.mean()) if arr.size else float("nan")
    if not mean > 0:
        raise ValueError(f"x must have a positive mean (stride intervals), got {mean}.")
    _, s = summarise(arr, holder_kwargs=_resolve_kwargs(holder_kwargs, arr.size),
                     bin_width=bin_width, dfa_kwargs=_resolve_kwargs(dfa_kwargs, arr.size))
    return {"h0": float(s["h0"]), "sigma": float(s["sigma"]), "cv": s["cv"],
            "alpha": s["alpha"], "mean": mean}


# --------------------------------------------------------------------------------------
# Simulation tables
# --------------------------------------------------------------------------------------
def default_A_grid(lo: float = 0.25, hi: float = 32.0, per_octave: int = 2) -> NDArray:
    """Log-spaced A grid ``lo * 2**(k / per_octave)`` up to ``hi`` (default 15 values).

    Examples
    --------
    >>> default_A_grid(1, 4, 1)
    array([1., 2., 4.])
    """
    if not (0 < lo < hi and math.isfinite(hi)):
        raise ValueError(f"need 0 < lo < hi, got lo={lo!r}, hi={hi!r}.")
    if not isinstance(per_octave, Integral) or per_octave < 1:
        raise ValueError(f"per_octave must be a positive integer, got {per_octave!r}.")
    k = np.arange(int(np.floor(per_octave * np.log2(hi / lo) + 1e-9)) + 1)
    return lo * 2.0 ** (k / per_octave)


def _nan_stats() -> dict[str, float]:
    return {k: float("nan") for k in STATS}


def _analyse_or_nan(freqs: NDArray, params: SCPGParams, hk: KwargsLike, bw: float,
                    dk: KwargsLike) -> tuple[dict[str, float], bool]:
    try:
        x = simulate_from_frequencies(freqs, params)
    except (ValueError, RuntimeError):
        # Frequencies out of the integrator's range (<= 0 Hz or too fast for dt) or an
        # oscillator that stopped crossing zero: recorded as a failed row, never fitted.
        return _nan_stats(), False
    return series_statistics(x, holder_kwargs=hk, bin_width=bw, dfa_kwargs=dk), True


def _seed_rows(job: tuple) -> list[dict[str, Any]]:
    base, A_values, n, seed, hk, bw, dk = job
    freqs = inner_frequencies(base, n + base.transient, np.random.default_rng(seed))
    rows = []
    for A in A_values:
        stats, ok = _analyse_or_nan(freqs, dataclasses.replace(base, A=float(A)), hk, bw, dk)
        rows.append({"A": float(A), "seed": seed, "n_strides": n, **stats, "ok": ok})
    return rows


def _run_jobs(func: Callable[[tuple], list[dict]], jobs: list[tuple], n_jobs: int) -> list:
    if n_jobs == 1 or len(jobs) < 2:
        return [row for job in jobs for row in func(job)]
    with ProcessPoolExecutor(max_workers=min(n_jobs, len(jobs))) as pool:
        return [row for rows in pool.map(func, jobs) for row in rows]


def simulation_table(
    base_params: SCPGParams,
    A_grid: ArrayLike,
    n_strides: int | Sequence[int],
    seeds: Sequence[int],
    *,
    holder_kwargs: KwargsLike = None,
    bin_width: float = 0.02,
    dfa_kwargs: KwargsLike = None,
    n_jobs: int = 1,
) -> pd.DataFrame:
    """Statistics of simulated series for every (A, seed), with common random numbers.

    Parameters
    ----------
    base_params : SCPGParams
        Model parameters of the condition (f0, gamma, r0n, ...); its A is ignored.
    A_grid : array_like, shape (n_A,)
        Driver amplitudes; positive and strictly increasing.
    n_strides : int or sequence of int
        Length of the simulated series (after the transient): one for all seeds, or one
        per seed (e.g. the subjects' lengths in turn).
    seeds : sequence of int
        Distinct non-negative seeds. Seed s draws the inner frequencies once, with
        ``numpy.random.default_rng(s)``, and they drive every A.
    holder_kwargs, bin_width, dfa_kwargs
        Passed to :func:`series_statistics`. Callables must be picklable when n_jobs > 1.
    n_jobs : int, default 1
        Worker processes (seeds are distributed; the result does not depend on n_jobs).

    Returns
    -------
    DataFrame
        One row per (A, seed), sorted by A then seed: A, seed, n_strides, h0, sigma, cv,
        alpha, mean, ok. ``ok`` is False (statistics NaN) where the simulation failed:
        inner frequencies <= 0 or too high for the RK4 step, or an oscillator that
        stopped. The fits drop every A at which any seed failed.

    Notes
    -----
    Row (A, s) equals ``series_statistics(scpg.simulate(replace(base_params, A=A), n, s))``:
    :func:`~gaitfractal.scpg.simulate` draws its frequencies in the same way.
    """
    if not isinstance(base_params, SCPGParams):
        raise ValueError(
            f"base_params must be an SCPGParams, got {type(base_params).__name__}; "
            "use e.g. scpg.paper_params(pace, metronome)."
        )
    grid = _check_grid(A_grid)
    seed_list = _check_seeds(seeds)
    lengths = _check_lengths(n_strides, len(seed_list))
    n_jobs = _check_n_jobs(n_jobs)
    jobs = [(base_params, tuple(grid), n, s, holder_kwargs, bin_width, dfa_kwargs)
            for s, n in zip(seed_list, lengths, strict=True)]
    rows = _run_jobs(_seed_rows, jobs, n_jobs)
    table = pd.DataFrame(rows, columns=["A", "seed", "n_strides", *STATS, "ok"])
    return table.sort_values(["A", "seed"], kind="stable").reset_index(drop=True)


# --------------------------------------------------------------------------------------
# Interpolation and minimisation on a table
# --------------------------------------------------------------------------------------
@dataclass(frozen=True)
class _Arrays:
    grid: NDArray[np.float64]  # (n_grid,) parameter values used
    seeds: NDArray[np.int64]  # (n_seeds,)
    Y: NDArray[np.float64]  # (n_grid, n_seeds, n_stats)
    n_dropped: int  # grid values dropped because a seed failed


def _table_arrays(table: pd.DataFrame, stats: tuple[str, ...], param: str = "A") -> _Arrays:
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
    return _Arrays(grid[good], seeds, Y[good], int((~good).sum()))


class _Curve:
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


def _curve_from(arr: _Arrays, seed_idx: NDArray | None = None) -> _Curve:
    Y = arr.Y if seed_idx is None else arr.Y[:, seed_idx]
    return _Curve(np.log(arr.grid), Y.mean(axis=1))


def _at_boundary(u: float, grid: NDArray) -> str:
    if abs(u - math.log(grid[0])) <= _BOUNDARY_RTOL:
        return "lower"
    if abs(u - math.log(grid[-1])) <= _BOUNDARY_RTOL:
        return "upper"
    return ""


def _interval(log_values: NDArray, ci: float) -> tuple[float, float]:
    if log_values.size == 0:
        return float("nan"), float("nan")
    lo, hi = np.quantile(log_values, [(1 - ci) / 2, (1 + ci) / 2])
    return float(np.exp(lo)), float(np.exp(hi))


def _observed_matrix(observed: pd.DataFrame, stats: tuple[str, ...]) -> NDArray[np.float64]:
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


def _weights_vector(weights: Mapping[str, float], stats: tuple[str, ...]) -> NDArray:
    missing = [k for k in stats if k not in weights]
    if missing:
        raise ValueError(f"weights lacks entries for {missing}; give one weight per stat.")
    w = np.array([float(weights[k]) for k in stats])
    if not np.all(np.isfinite(w)) or np.any(w < 0) or not np.any(w > 0):
        raise ValueError(f"weights must be finite, >= 0 and not all 0, got {dict(weights)}.")
    return w


def _model_variance(arr: _Arrays) -> NDArray:
    """Median over the grid of the between-seed variance of one series' statistic."""
    return np.median(np.var(arr.Y, axis=1, ddof=1), axis=0)


def _default_weights(X: NDArray, boot_obs: NDArray, arr: _Arrays, st: tuple[str, ...],
                     sim_noise: bool) -> tuple[NDArray, str]:
    """w_k = 1 / (Var_boot(cohort mean) [+ Var_seeds / n_seeds]); see module notes."""
    n_subj = X.shape[0]
    n_boot = boot_obs.shape[0]
    var = np.var(boot_obs, axis=0, ddof=1) if n_boot >= 2 else np.var(X, axis=0) / n_subj
    source = "bootstrap"
    bad = ~(np.isfinite(var) & (var > 0)) | (n_subj < 2)
    model = _model_variance(arr)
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


def simulated_means(
    table: pd.DataFrame, A: ArrayLike, *, stats: Sequence[str] = DEFAULT_STATS
) -> pd.DataFrame:
    """Mean over seeds of the simulated statistics, interpolated in log A.

    Parameters
    ----------
    table : DataFrame
        From :func:`simulation_table`.
    A : array_like
        Amplitudes inside the table's grid (no extrapolation).
    stats : sequence of str
        Columns to interpolate.

    Returns
    -------
    DataFrame
        Index A, one column per stat.
    """
    st = _check_stats(stats)
    arr = _table_arrays(table, st)
    a = np.atleast_1d(np.asarray(A, dtype=float))
    if np.any(~np.isfinite(a)) or np.any(a < arr.grid[0] * (1 - 1e-12)) or np.any(
            a > arr.grid[-1] * (1 + 1e-12)):
        raise ValueError(
            f"A must lie inside the table's grid [{arr.grid[0]:g}, {arr.grid[-1]:g}], got {a}; "
            "extend the grid instead of extrapolating."
        )
    u = np.clip(np.log(a), np.log(arr.grid[0]), np.log(arr.grid[-1]))
    values = _curve_from(arr)(u)
    return pd.DataFrame(values, index=pd.Index(a, name="A"), columns=list(st))


def objective_curve(
    observed: Mapping[str, float] | pd.DataFrame,
    table: pd.DataFrame,
    A: ArrayLike,
    *,
    weights: Mapping[str, float],
    stats: Sequence[str] = DEFAULT_STATS,
) -> NDArray[np.float64]:
    """The objective D(A) = sum_k w_k (obs_k - sim_k(A))^2 at the given amplitudes.

    Parameters
    ----------
    observed : mapping or DataFrame
        Target statistics (a DataFrame is averaged over its rows, i.e. subjects).
    table : DataFrame
        From :func:`simulation_table`.
    A : array_like
        Amplitudes inside the grid.
    weights : mapping
        stat -> w_k.
    stats : sequence of str

    Returns
    -------
    NDArray, shape (len(A),)
    """
    st = _check_stats(stats)
    if isinstance(observed, pd.DataFrame):
        target = _observed_matrix(observed, st).mean(axis=0)
    else:
        target = np.array([float(observed[k]) for k in st])
    w = _weights_vector(weights, st)
    sim = simulated_means(table, A, stats=st).to_numpy()
    return ((sim - target) ** 2) @ w


# --------------------------------------------------------------------------------------
# Fits
# --------------------------------------------------------------------------------------
def _stat_dict(stats: tuple[str, ...], values: ArrayLike) -> dict[str, float]:
    return {k: float(v) for k, v in zip(stats, np.asarray(values, dtype=float), strict=True)}


def fit_condition(
    observed: pd.DataFrame,
    table: pd.DataFrame,
    *,
    stats: Sequence[str] = DEFAULT_STATS,
    weights: Mapping[str, float] | None = None,
    sim_noise: bool = True,
    n_boot: int = 200,
    ci: float = 0.95,
    rng: np.random.Generator,
) -> FitResult:
    """Fit A of one condition: cohort mean statistics against the simulated means.

    Parameters
    ----------
    observed : DataFrame
        One row per subject, with a column per statistic in ``stats``.
    table : DataFrame
        :func:`simulation_table` of the condition (>= 2 seeds, >= 2 A values).
    stats : sequence of str
        Statistics to match, from :data:`STATS`. Default h0, sigma, cv, alpha.
    weights : mapping, optional
        stat -> w_k. Default: 1 / bootstrap variance over subjects of the cohort mean
        (module notes), plus the simulation term if ``sim_noise``.
    sim_noise : bool, default True
        Add to that variance the variance of the simulated mean,
        Var_seeds / n_seeds (median over the grid), so that w_k = 1 / Var(obs_k - sim_k).
        Without it, a statistic that hardly depends on A but is precisely observed
        (sigma) lets the noise of few seeds steer the fit.
    n_boot : int, default 200
        Bootstrap replicates (each of: subjects, seeds, both); 0 skips the intervals.
    ci : float, default 0.95
        Level of the percentile intervals.
    rng : numpy.random.Generator
        Drives the bootstrap; same rng state, same result.

    Returns
    -------
    FitResult

    Notes
    -----
    The cohort statistic is the mean over subjects, the simulated one the mean over seeds
    (interpolated in log A); the fit minimises their weighted squared distance inside the
    grid. Bootstrap replicates keep the weights fixed and refit with resampled subjects,
    resampled seeds, or both.
    """
    st = _check_stats(stats)
    n_boot = _check_n_boot(n_boot)
    ci = _check_ci(ci)
    rng = _check_rng(rng)
    X = _observed_matrix(observed, st)
    arr = _table_arrays(table, st)
    n_subj, n_seeds = X.shape[0], arr.seeds.size
    subj_idx = rng.integers(0, n_subj, size=(n_boot, n_subj))
    seed_idx = rng.integers(0, n_seeds, size=(n_boot, n_seeds))
    boot_obs = X[subj_idx].mean(axis=1) if n_boot else np.empty((0, len(st)))

    if weights is not None:
        w, source = _weights_vector(weights, st), "given"
    else:
        w, source = _default_weights(X, boot_obs, arr, st, sim_noise)

    target = X.mean(axis=0)
    curve = _curve_from(arr)
    u_hat, d_hat = curve.minimise(target, w)

    u_subj = curve.minimise_many(boot_obs, w) if n_boot else np.empty(0)
    u_seed = np.empty(n_boot)
    u_both = np.empty(n_boot)
    for b in range(n_boot):
        c = _curve_from(arr, seed_idx[b])
        u_seed[b] = c.minimise(target, w)[0]
        u_both[b] = c.minimise(boot_obs[b], w)[0]

    A_low, A_high = _interval(u_both, ci)
    return FitResult(
        A=float(np.exp(u_hat)), A_low=A_low, A_high=A_high, objective=d_hat,
        n_evaluations=int(arr.grid.size * n_seeds), stats=st,
        observed=_stat_dict(st, target), simulated=_stat_dict(st, curve(u_hat)),
        weights=_stat_dict(st, w), A_subjects=_interval(u_subj, ci),
        A_seeds=_interval(u_seed, ci), at_boundary=_at_boundary(u_hat, arr.grid),
        n_subjects=n_subj, n_seeds=int(n_seeds), grid=tuple(float(a) for a in arr.grid),
        ci=ci, boot_A=np.exp(u_both), weight_source=source,
    )


def fit_subjects(
    observed: pd.DataFrame,
    table: pd.DataFrame,
    *,
    stats: Sequence[str] = DEFAULT_STATS,
    weights: Mapping[str, float] | None = None,
    subject_col: str = "subject",
    n_boot: int = 200,
    ci: float = 0.95,
    rng: np.random.Generator,
) -> pd.DataFrame:
    """Fit A for each subject separately, against the condition's simulation table.

    Parameters
    ----------
    observed : DataFrame
        One row per subject: ``subject_col`` (optional; default the row position) and the
        ``stats`` columns.
    table : DataFrame
        The condition's :func:`simulation_table` (f0 at the cohort value).
    stats : sequence of str
    weights : mapping, optional
        Default: 1 / (variance of ONE series' statistic + Var_seeds / n_seeds), the first
        estimated as the between-subject variance (ddof=1) of the observed table (for one
        subject, or a zero variance, the model's between-seed variance, median over the
        grid), the second the noise of the simulated mean.
    subject_col : str, default "subject"
    n_boot : int, default 200
        Parametric bootstrap replicates; 0 skips the intervals.
    ci : float, default 0.95
    rng : numpy.random.Generator

    Returns
    -------
    DataFrame
        One row per subject: subject, A, A_low, A_high, objective, at_boundary and, per
        stat, obs_<stat> and sim_<stat>.

    Notes
    -----
    Approximation: every subject is compared with the table simulated at the cohort's
    f0 (1 / mean stride of the condition) and the cohort's mix of lengths, not at the
    subject's own f0 and length; differences in mean pace of a few per cent move r0 and
    the detuning only slightly.

    The interval is a parametric bootstrap: each replicate resamples the seeds and adds
    to the subject's statistics the deviation of one randomly chosen simulated series
    from the ensemble mean, at the grid value nearest the subject's fit (the sampling
    noise of one series under the model).
    """
    st = _check_stats(stats)
    n_boot = _check_n_boot(n_boot)
    ci = _check_ci(ci)
    rng = _check_rng(rng)
    X = _observed_matrix(observed, st)
    arr = _table_arrays(table, st)
    n_subj, n_seeds = X.shape[0], arr.seeds.size
    if subject_col in observed.columns:
        subjects = observed[subject_col].tolist()
    else:
        subjects = list(range(n_subj))

    if weights is not None:
        w = _weights_vector(weights, st)
    else:
        var = np.var(X, axis=0, ddof=1) if n_subj >= 2 else np.full(len(st), np.nan)
        bad = ~(np.isfinite(var) & (var > 0))
        model = _model_variance(arr)
        var = np.where(bad, model, var) + model / n_seeds
        if np.any(~(var > 0)):
            raise ValueError("cannot weight a stat with zero variance in data and model; "
                             "drop it from stats or pass weights.")
        w = 1.0 / var

    curve = _curve_from(arr)
    u_grid = np.log(arr.grid)
    resid = arr.Y - arr.Y.mean(axis=1, keepdims=True)  # (n_grid, n_seeds, n_stats)
    seed_idx = rng.integers(0, n_seeds, size=(n_boot, n_seeds))
    noise_idx = rng.integers(0, n_seeds, size=(n_subj, n_boot))
    boot_curves = [_curve_from(arr, seed_idx[b]) for b in range(n_boot)]

    rows = []
    for i in range(n_subj):
        u_hat, d_hat = curve.minimise(X[i], w)
        g = int(np.argmin(np.abs(u_grid - u_hat)))
        u_b = np.array([boot_curves[b].minimise(X[i] + resid[g, noise_idx[i, b]], w)[0]
                        for b in range(n_boot)])
        lo, hi = _interval(u_b, ci)
        row = {"subject": subjects[i], "A": float(np.exp(u_hat)), "A_low": lo, "A_high": hi,
               "objective": d_hat, "at_boundary": _at_boundary(u_hat, arr.grid)}
        sim = curve(u_hat)
        for k, name in enumerate(st):
            row[f"obs_{name}"] = float(X[i, k])
            row[f"sim_{name}"] = float(sim[k])
        rows.append(row)
    return pd.DataFrame(rows)


def refine_grid(
    table: pd.DataFrame,
    A: float,
    *,
    points_per_interval: int = 2,
) -> NDArray[np.float64]:
    """New A values around a fit, for a local refinement of the table.

    Parameters
    ----------
    table : DataFrame
        The current table (its A values form the grid).
    A : float
        The current fit.
    points_per_interval : int, default 2
        Log-spaced interior points added to each of the two grid intervals adjoining the
        grid value nearest A.

    Returns
    -------
    NDArray
        Sorted new A values not already on the grid (empty if points_per_interval is 0).
        Compute their rows with :func:`simulation_table` and the SAME seeds and lengths,
        then concatenate, so the common random numbers carry over.
    """
    if not isinstance(points_per_interval, Integral) or points_per_interval < 0:
        raise ValueError(
            f"points_per_interval must be an integer >= 0, got {points_per_interval!r}."
        )
    if "A" not in table.columns or table.empty:
        raise ValueError("table must be a non-empty simulation_table() with an A column.")
    grid = np.unique(table["A"].to_numpy(dtype=float))
    if not (np.isfinite(A) and A > 0):
        raise ValueError(f"A must be finite and positive, got {A!r}.")
    i = int(np.argmin(np.abs(np.log(grid) - math.log(A))))
    new = []
    for j in (i - 1, i):
        if 0 <= j < grid.size - 1 and points_per_interval:
            pts = np.geomspace(grid[j], grid[j + 1], points_per_interval + 2)[1:-1]
            new.extend(pts)
    new_arr = np.array(sorted(new), dtype=float)
    if new_arr.size:
        keep = np.min(np.abs(np.log(new_arr)[:, None] - np.log(grid)[None, :]), axis=1) > 1e-9
        new_arr = new_arr[keep]
    return new_arr


def _condition_order(conds: list[tuple[str, bool]]) -> list[tuple[str, bool]]:
    def key(c: tuple[str, bool]) -> tuple:
        pace, met = c
        rank = _PACE_ORDER.index(pace) if pace in _PACE_ORDER else len(_PACE_ORDER)
        return (bool(met), rank, str(pace))
    return sorted(conds, key=key)


def _prepare_observed(observed: pd.DataFrame, stats: tuple[str, ...]) -> pd.DataFrame:
    if not isinstance(observed, pd.DataFrame):
        raise ValueError(f"observed must be a DataFrame, got {type(observed).__name__}.")
    if observed.empty:
        raise ValueError(
            "observed is empty; pass one row per (subject, pace, metronome) with columns "
            f"subject, pace, metronome, n_strides, mean, {', '.join(stats)}."
        )
    obs = observed.copy()
    if "mean" not in obs.columns and "mean_s" in obs.columns:
        obs["mean"] = obs["mean_s"]
    need = ["subject", "pace", "metronome", "n_strides", "mean", *stats]
    missing = [c for c in need if c not in obs.columns]
    if missing:
        raise ValueError(f"observed lacks columns {missing}; required: {need}.")
    if obs.duplicated(["subject", "pace", "metronome"]).any():
        raise ValueError("observed has duplicate (subject, pace, metronome) rows; keep one each.")
    met = obs["metronome"]
    if not (met.dtype == bool or met.isin([0, 1]).all()):
        raise ValueError(
            f"observed.metronome must be boolean (or 0/1), got values {sorted(set(met))[:4]}; "
            "convert it, e.g. observed.metronome == 'metronome'."
        )
    obs["metronome"] = met.astype(bool)
    return obs


def _condition_setup(grp: pd.DataFrame, base: SCPGParams, n_seeds: int
                     ) -> tuple[SCPGParams, tuple[int, ...], float]:
    means = grp["mean"].to_numpy(dtype=float)
    if not np.all(np.isfinite(means)) or np.any(means <= 0):
        raise ValueError("observed mean stride must be finite and positive.")
    f0 = 1.0 / float(means.mean())
    lengths = grp["n_strides"].to_numpy()
    cyc = tuple(int(lengths[i % lengths.size]) for i in range(n_seeds))
    return dataclasses.replace(base, f0=f0), cyc, f0


def fit_cohort(
    observed: pd.DataFrame,
    *,
    seeds: Sequence[int],
    base_params: SCPGParams | None = None,
    A_grid: ArrayLike | None = None,
    stats: Sequence[str] = DEFAULT_STATS,
    refine: int = 2,
    sim_noise: bool = True,
    n_boot: int = 200,
    ci: float = 0.95,
    subjects: bool = True,
    holder_kwargs: KwargsLike = None,
    bin_width: float = 0.02,
    dfa_kwargs: KwargsLike = None,
    n_jobs: int = 1,
    rng: np.random.Generator,
) -> CohortFit:
    """Fit A for every condition of a cohort (f0 from the data's mean stride).

    Parameters
    ----------
    observed : DataFrame
        One row per (subject, pace, metronome) of the cleaned data: subject, pace,
        metronome (bool), n_strides, mean (mean stride in s; ``mean_s`` is accepted) and
        the ``stats`` columns (e.g. from :func:`series_statistics`).
    seeds : sequence of int
        Seeds of the simulations (>= 2; use >= 20). The same seeds serve every condition.
    base_params : SCPGParams, optional
        Shared parameters (gamma, r0n, B, C, standardize, ...); default SCPGParams().
        f0 and A are set per condition.
    A_grid : array_like, optional
        Coarse grid; default :func:`default_A_grid` (0.25 .. 32, two per octave).
    stats : sequence of str
    refine : int, default 2
        Points added to each grid interval next to the coarse fit (:func:`refine_grid`),
        0 for none.
    sim_noise : bool, default True
        See :func:`fit_condition`.
    n_boot : int, default 200
    ci : float, default 0.95
    subjects : bool, default True
        Also run :func:`fit_subjects` for each condition.
    holder_kwargs, bin_width, dfa_kwargs
        Analysis settings of the simulated series; use those of the data.
    n_jobs : int, default 1
        Worker processes for the simulations.
    rng : numpy.random.Generator
        Drives the bootstraps (one child generator per condition, via ``rng.spawn``).

    Returns
    -------
    CohortFit

    Notes
    -----
    Per condition: f0 = 1 / (mean over subjects of the mean stride); the seeds' series
    lengths cycle through the subjects' lengths. The coarse table is fitted without
    bootstrap, refined around that fit, and the merged table is fitted with bootstrap.
    """
    st = _check_stats(stats)
    seed_list = _check_seeds(seeds, MIN_SEEDS)
    rng = _check_rng(rng)
    base = SCPGParams() if base_params is None else base_params
    if not isinstance(base, SCPGParams):
        raise ValueError(f"base_params must be an SCPGParams, got {type(base).__name__}.")
    grid = default_A_grid() if A_grid is None else _check_grid(A_grid)
    if grid.size < 2:
        raise ValueError("A_grid needs at least 2 values to interpolate.")
    obs = _prepare_observed(observed, st)
    conds = _condition_order(list(obs.groupby(["pace", "metronome"]).groups))
    children = rng.spawn(len(conds))

    fits: dict[tuple[str, bool], FitResult] = {}
    cond_rows, subj_tables, tables = [], [], []
    kw = {"holder_kwargs": holder_kwargs, "bin_width": bin_width, "dfa_kwargs": dfa_kwargs,
          "n_jobs": n_jobs}
    for (pace, met), child in zip(conds, children, strict=True):
        grp = obs[(obs.pace == pace) & (obs.metronome == met)].sort_values("subject")
        params, lengths, f0 = _condition_setup(grp, base, len(seed_list))
        table = simulation_table(params, grid, lengths, seed_list, **kw)
        if refine:
            coarse = fit_condition(grp, table, stats=st, sim_noise=sim_noise, n_boot=0,
                                   rng=child)
            extra = refine_grid(table, coarse.A, points_per_interval=refine)
            if extra.size:
                more = simulation_table(params, extra, lengths, seed_list, **kw)
                table = pd.concat([table, more]).sort_values(["A", "seed"], kind="stable")
                table = table.reset_index(drop=True)
        fit = fit_condition(grp, table, stats=st, sim_noise=sim_noise, n_boot=n_boot, ci=ci,
                            rng=child)
        fits[(pace, met)] = fit
        cond_rows.append({"pace": pace, "metronome": met, "f0": f0,
                          "paper_A": PAPER_A.get((pace, met), float("nan")), **fit.as_row()})
        if subjects:
            sub = fit_subjects(grp, table, stats=st, n_boot=n_boot, ci=ci, rng=child)
            sub.insert(0, "metronome", met)
            sub.insert(0, "pace", pace)
            subj_tables.append(sub)
        tables.append(table.assign(pace=pace, metronome=met, f0=f0))

    table_all = pd.concat(tables, ignore_index=True)
    settings = {"A_grid": [float(a) for a in grid], "seeds": list(seed_list), "stats": list(st),
                "refine": refine, "sim_noise": sim_noise, "n_boot": n_boot, "ci": ci,
                "bin_width": bin_width,
                "base_params": dataclasses.asdict(base)}
    return CohortFit(
        conditions=pd.DataFrame(cond_rows),
        subjects=pd.concat(subj_tables, ignore_index=True) if subj_tables else pd.DataFrame(),
        table=table_all, fits=fits, n_evaluations=len(table_all), settings=settings,
    )


# --------------------------------------------------------------------------------------
# The paper's own model numbers (Figures 9 and 10)
# --------------------------------------------------------------------------------------
def _paper_rows(job: tuple) -> list[dict[str, Any]]:
    seed, gammas, readings, paces, lengths, base, hk, bw, dk = job
    rows = []
    for std in readings:
        for gamma in gammas:
            for pace in paces:
                n_free, n_met = lengths[pace]
                p = paper_params(pace, False, **{**base, "gamma": float(gamma),
                                                 "standardize": bool(std)})
                n_max = max(n_free, n_met)
                freqs = inner_frequencies(p, n_max + p.transient, np.random.default_rng(seed))
                for met, n in ((False, n_free), (True, n_met)):
                    q = dataclasses.replace(p, A=PAPER_A[(pace, met)])
                    stats, ok = _analyse_or_nan(freqs[: n + p.transient], q, hk, bw, dk)
                    rows.append({"standardize": bool(std), "gamma": float(gamma), "seed": seed,
                                 "pace": pace, "metronome": met, "A": q.A, "f0": q.f0,
                                 "n_strides": n, **stats, "ok": ok})
    return rows


def paper_model_table(
    gammas: ArrayLike,
    seeds: Sequence[int],
    *,
    standardize: Sequence[bool] = (True, False),
    lengths: Mapping[str, tuple[int, int]] | None = None,
    base_params: Mapping[str, Any] | None = None,
    holder_kwargs: KwargsLike = None,
    bin_width: float = 0.02,
    dfa_kwargs: KwargsLike = None,
    n_jobs: int = 1,
) -> pd.DataFrame:
    """Model ensembles at the paper's settings (Figures 9, 10), over gamma and readings.

    Parameters
    ----------
    gammas : array_like
        Positive, strictly increasing gamma values (Hz).
    seeds : sequence of int
        One ensemble member per seed; the seed fixes the chain and walker draws for every
        gamma, reading and pace (common random numbers).
    standardize : sequence of bool, default (True, False)
        Readings of X to simulate (SCPGParams.standardize).
    lengths : mapping, optional
        pace -> (n_free, n_metronome); default :data:`PAPER_MODEL_LENGTHS`.
    base_params : mapping, optional
        Other SCPGParams fields (f0 and A are the paper's per condition).
    holder_kwargs, bin_width, dfa_kwargs, n_jobs
        As in :func:`simulation_table`.

    Returns
    -------
    DataFrame
        One row per (standardize, gamma, seed, pace, metronome): A, f0, n_strides, the
        statistics of :data:`STATS` and ok. As in the paper, the metronome run reuses the
        free run's inner frequencies (its first n_metronome + transient of them).
    """
    g = _check_grid(gammas, "gammas")
    seed_list = _check_seeds(seeds)
    readings = tuple(bool(s) for s in standardize)
    if not readings or len(set(readings)) != len(readings):
        raise ValueError(f"standardize must list True and/or False once, got {standardize!r}.")
    lens = dict(PAPER_MODEL_LENGTHS if lengths is None else lengths)
    for pace, pair in lens.items():
        if pace not in PACE_F0:
            raise ValueError(f"lengths has unknown pace {pace!r}; use {tuple(PACE_F0)}.")
        _check_lengths(list(pair), 2)
    base = dict(base_params or {})
    for k in ("f0", "A", "gamma", "standardize"):
        if k in base:
            raise ValueError(f"base_params must not set {k!r}; it is set per run.")
    paces = tuple(p for p in _PACE_ORDER if p in lens)
    jobs = [(s, tuple(g), readings, paces, lens, base, holder_kwargs, bin_width, dfa_kwargs)
            for s in seed_list]
    rows = _run_jobs(_paper_rows, jobs, _check_n_jobs(n_jobs))
    return (pd.DataFrame(rows)
            .sort_values(["standardize", "gamma", "seed", "pace", "metronome"], kind="stable")
            .reset_index(drop=True))


def _paper_target() -> dict[tuple[str, bool], tuple[float, float]]:
    out = {}
    for pace in _PACE_ORDER:
        out[(pace, False)] = PUBLISHED[(9, pace)]
        out[(pace, True)] = PUBLISHED[(10, pace)]
    return out


def fit_paper_model(
    table: pd.DataFrame,
    *,
    target: Mapping[tuple[str, bool], tuple[float, float]] | None = None,
    quantities: Sequence[str] = ("h0", "sigma"),
    paper_gamma: float = 0.02,
    n_boot: int = 200,
    ci: float = 0.95,
    rng: np.random.Generator,
) -> PaperModelFit:
    """Fit gamma, per reading of X, to the paper's model figures (h0 and sigma).

    Parameters
    ----------
    table : DataFrame
        From :func:`paper_model_table` (>= 2 seeds, >= 2 gammas per reading).
    target : mapping, optional
        (pace, metronome) -> (h0, sigma). Default: Figure 9 (free) and Figure 10
        (metronome) of :data:`gaitfractal.paper.PUBLISHED`, 12 numbers.
    quantities : sequence of str, default ("h0", "sigma")
        Which of the two numbers per condition enter the objective; ``("h0",)`` fits the
        six h0 only (sigma hardly depends on gamma, so an offset in sigma adds an almost
        constant amount to the objective).
    paper_gamma : float, default 0.02
        The paper's gamma, also evaluated (interpolated) when inside the gamma grid.
    n_boot : int, default 200
        Seed-bootstrap replicates for the gamma interval.
    ci : float, default 0.95
    rng : numpy.random.Generator

    Returns
    -------
    PaperModelFit

    Notes
    -----
    The paper's numbers are single realisations, so each is compared with the ensemble
    in units of the single-realisation spread: z_j = (paper_j - mean_j(gamma)) / sd_j,
    sd_j the between-seed SD (median over the gamma grid, fixed so the objective is a
    smooth function of gamma). The objective is sum_j z_j^2 (about chi-square with
    n - 1 degrees of freedom if the paper's runs came from the model; free and metronome
    runs at one pace share a frequency series, so they are not independent). Besides the
    12-number fit ("all"), gamma is fitted to the free (Figure 9) and metronome
    (Figure 10) numbers separately: widely different gammas mean no single gamma serves.
    """
    rng = _check_rng(rng)
    n_boot = _check_n_boot(n_boot)
    ci = _check_ci(ci)
    qs = _check_stats(quantities, ("h0", "sigma"))
    tgt = dict(_paper_target() if target is None else target)
    need = ["standardize", "gamma", "seed", "pace", "metronome", "h0", "sigma"]
    if not isinstance(table, pd.DataFrame) or table.empty:
        raise ValueError("table is empty; build it with paper_model_table().")
    missing = [c for c in need if c not in table.columns]
    if missing:
        raise ValueError(f"table lacks columns {missing}; build it with paper_model_table().")
    conds = _condition_order([c for c in tgt if ((table.pace == c[0])
                                                 & (table.metronome == c[1])).any()])
    if not conds:
        raise ValueError("table has none of the target conditions (pace, metronome).")
    labels = [(pace, met, q) for pace, met in conds for q in qs]
    paper_vec = np.array([tgt[(p, m)][0 if q == "h0" else 1] for p, m, q in labels])

    fit_rows, summ_rows = [], []
    best: dict[str, Any] = {}
    n_eval = int(len(table))
    for std in sorted(table.standardize.unique(), reverse=True):
        sub = table[table.standardize == std]
        wide = _paper_wide(sub, conds, qs)  # columns gamma, seed, one per label
        arr = _table_arrays(wide, tuple(wide.columns[2:]), param="gamma")
        sd = np.sqrt(_model_variance(arr))
        w_all = 1.0 / sd**2
        is_met = np.array([m for _, m, _ in labels])
        subsets = {"all": np.ones(len(labels), bool), "free": ~is_met, "metronome": is_met}
        curve = _curve_from(arr)
        u_g = np.log(arr.grid)
        seed_idx = rng.integers(0, arr.seeds.size, size=(n_boot, arr.seeds.size))
        boot_curves = [_curve_from(arr, seed_idx[b]) for b in range(n_boot)]
        in_grid = arr.grid[0] <= paper_gamma <= arr.grid[-1]
        for name, mask in subsets.items():
            if not mask.any():
                continue
            w = np.where(mask, w_all, 0.0)
            u_hat, d_hat = curve.minimise(paper_vec, w)
            u_b = np.array([c.minimise(paper_vec, w)[0] for c in boot_curves])
            lo, hi = _interval(u_b, ci)
            z = (paper_vec - curve(u_hat)) / sd
            d_paper = (float((((paper_vec - curve(math.log(paper_gamma))) / sd) ** 2) @ mask)
                       if in_grid else float("nan"))
            fit_rows.append({"standardize": bool(std), "subset": name,
                             "quantities": "+".join(qs),
                             "gamma": float(np.exp(u_hat)), "gamma_low": lo, "gamma_high": hi,
                             "objective": d_hat, "n_numbers": int(mask.sum()),
                             "at_boundary": _at_boundary(u_hat, arr.grid),
                             "max_abs_z": float(np.max(np.abs(z[mask]))),
                             "objective_at_paper_gamma": d_paper,
                             "n_gammas": int(arr.grid.size), "n_dropped": arr.n_dropped})
            if name == "all":
                if not best or d_hat < best["objective"]:
                    best = {"standardize": bool(std), "gamma": float(np.exp(u_hat)),
                            "objective": d_hat}
                settings = [("fitted", u_hat)] + ([("paper", math.log(paper_gamma))]
                                                  if in_grid else [])
                for label, u in settings:
                    g_near = int(np.argmin(np.abs(u_g - u)))
                    sd_here = np.std(arr.Y[g_near], axis=0, ddof=1)
                    mean = curve(u)
                    for j, (pace, met, q) in enumerate(labels):
                        summ_rows.append({
                            "standardize": bool(std), "setting": label,
                            "gamma": float(np.exp(u)), "pace": pace, "metronome": met,
                            "quantity": q, "paper": float(paper_vec[j]),
                            "model_mean": float(mean[j]), "model_sd": float(sd_here[j]),
                            "z": float((paper_vec[j] - mean[j]) / sd_here[j]),
                        })
    return PaperModelFit(fits=pd.DataFrame(fit_rows), summary=pd.DataFrame(summ_rows),
                         best=best, n_evaluations=n_eval)


def _paper_wide(sub: pd.DataFrame, conds: list[tuple[str, bool]],
                qs: tuple[str, ...]) -> pd.DataFrame:
    """(gamma, seed) rows with one column per (pace, metronome, quantity); NaN if failed."""
    parts = []
    ok = sub["ok"].astype(bool) if "ok" in sub.columns else pd.Series(True, index=sub.index)
    for pace, met in conds:
        rows = sub[(sub.pace == pace) & (sub.metronome == met)]
        rows_ok = ok.loc[rows.index]
        for q in qs:
            s = rows[q].where(rows_ok)
            s.index = pd.MultiIndex.from_arrays([rows.gamma, rows.seed])
            parts.append(s.rename(f"{pace}|{int(met)}|{q}"))
    wide = pd.concat(parts, axis=1).reset_index()
    wide.columns = ["gamma", "seed", *wide.columns[2:]]
    return wide


# --------------------------------------------------------------------------------------
# Optional global fit of the shared parameters
# --------------------------------------------------------------------------------------
def fit_shared(
    observed: pd.DataFrame,
    *,
    seeds: Sequence[int],
    base_params: SCPGParams | None = None,
    params: Sequence[str] = SHARED_PARAMS,
    A_grid: ArrayLike | None = None,
    stats: Sequence[str] = DEFAULT_STATS,
    maxfev: int = 40,
    step: float = 0.3,
    n_boot_weights: int = 200,
    holder_kwargs: KwargsLike = None,
    bin_width: float = 0.02,
    dfa_kwargs: KwargsLike = None,
    n_jobs: int = 1,
    rng: np.random.Generator,
) -> SharedFit:
    """Global fit of shared SCPG parameters across all conditions (optional, slow).

    Parameters
    ----------
    observed : DataFrame
        As in :func:`fit_cohort`.
    seeds : sequence of int
        Seeds (>= 2; fewer than a cohort fit is acceptable, e.g. 8), fixed across every
        candidate (common random numbers).
    base_params : SCPGParams, optional
        Starting values (default SCPGParams()); the fitted fields must be > 0.
    params : sequence of str
        Which of :data:`SHARED_PARAMS` to fit.
    A_grid : array_like, optional
        Coarse A grid of each candidate's tables; default one value per octave 0.25..32.
    stats : sequence of str
    maxfev : int, default 40
        Objective evaluations allowed to Nelder-Mead (each costs one table per
        condition: len(A_grid) x len(seeds) x n_conditions simulations).
    step : float, default 0.3
        Initial simplex step in log parameter.
    n_boot_weights : int, default 200
        Bootstrap replicates for the (fixed) weights of each condition.
    holder_kwargs, bin_width, dfa_kwargs, n_jobs
        As in :func:`simulation_table`.
    rng : numpy.random.Generator
        Drives the weight bootstrap only.

    Returns
    -------
    SharedFit

    Notes
    -----
    The objective of a candidate is the sum over conditions of the minimum over A of
    the condition objective (A profiled out), with each condition's weights fixed in
    advance (so they do not depend on the candidate): 1 / (Var_boot (1 + n_subjects /
    n_seeds)), the bootstrap variance of the cohort mean plus the matching noise of the
    simulated mean if the model's between-seed spread equals the between-subject one.
    Nelder-Mead runs in log parameters. No interval is computed.
    """
    st = _check_stats(stats)
    seed_list = _check_seeds(seeds, MIN_SEEDS)
    rng = _check_rng(rng)
    names = tuple(params) if not isinstance(params, str) else (params,)
    if not names or any(p not in SHARED_PARAMS for p in names) or len(set(names)) != len(names):
        raise ValueError(f"params must be distinct names from {SHARED_PARAMS}, got {params!r}.")
    if not isinstance(maxfev, Integral) or maxfev < 1:
        raise ValueError(f"maxfev must be a positive integer, got {maxfev!r}.")
    base = SCPGParams() if base_params is None else base_params
    if not isinstance(base, SCPGParams):
        raise ValueError(f"base_params must be an SCPGParams, got {type(base).__name__}.")
    x0 = np.array([getattr(base, p) for p in names], dtype=float)
    if np.any(x0 <= 0):
        raise ValueError(f"starting values of {names} must be > 0 (log scale), got {x0}.")
    grid = default_A_grid(per_octave=1) if A_grid is None else _check_grid(A_grid)
    if grid.size < 2:
        raise ValueError("A_grid needs at least 2 values to interpolate.")
    obs = _prepare_observed(observed, st)
    conds = _condition_order(list(obs.groupby(["pace", "metronome"]).groups))

    setups = []
    for pace, met in conds:
        grp = obs[(obs.pace == pace) & (obs.metronome == met)].sort_values("subject")
        X = _observed_matrix(grp, st)
        n = X.shape[0]
        if n < 2:
            raise ValueError(f"condition ({pace}, metronome={met}) has {n} subject; "
                             "fit_shared needs >= 2 per condition for its weights.")
        idx = rng.integers(0, n, size=(max(n_boot_weights, 2), n))
        var = np.var(X[idx].mean(axis=1), axis=0, ddof=1) * (1.0 + n / len(seed_list))
        if np.any(var <= 0):
            raise ValueError(f"zero bootstrap variance of a statistic in ({pace}, {met}); "
                             "drop it from stats.")
        means = grp["mean"].to_numpy(dtype=float)
        lengths = grp["n_strides"].to_numpy()
        cyc = tuple(int(lengths[i % lengths.size]) for i in range(len(seed_list)))
        setups.append((pace, met, 1.0 / float(means.mean()), cyc, X.mean(axis=0), 1.0 / var))

    kw = {"holder_kwargs": holder_kwargs, "bin_width": bin_width, "dfa_kwargs": dfa_kwargs,
          "n_jobs": n_jobs}
    cache: dict[tuple[float, ...], tuple[float, list[dict]]] = {}
    history: list[dict[str, float]] = []
    n_sim = 0

    def evaluate(logx: NDArray) -> float:
        nonlocal n_sim
        key = tuple(float(v) for v in np.round(logx, 12))
        if key in cache:
            return cache[key][0]
        values = dict(zip(names, np.exp(logx), strict=True))
        total, per = 0.0, []
        try:
            cand = dataclasses.replace(base, **values)
        except ValueError:
            total = float("inf")
        else:
            for pace, met, f0, cyc, target, w in setups:
                table = simulation_table(dataclasses.replace(cand, f0=f0), grid, cyc,
                                         seed_list, **kw)
                n_sim += len(table)
                try:
                    arr = _table_arrays(table, st)
                except ValueError:
                    total = float("inf")
                    break
                u, d = _curve_from(arr).minimise(target, w)
                total += d
                per.append({"pace": pace, "metronome": met, "f0": f0, "A": float(np.exp(u)),
                            "objective": d, "at_boundary": _at_boundary(u, arr.grid)})
        cache[key] = (total, per)
        history.append({**{k: float(v) for k, v in values.items()}, "objective": total})
        return total

    u0 = np.log(x0)
    simplex = np.vstack([u0] + [u0 + step * np.eye(len(names))[i] for i in range(len(names))])
    res = minimize(evaluate, u0, method="Nelder-Mead",
                   options={"maxfev": int(maxfev), "initial_simplex": simplex,
                            "xatol": 1e-3, "fatol": 1e-3})
    best_u = np.asarray(res.x, dtype=float)
    best_val = evaluate(best_u)
    key0 = tuple(float(v) for v in np.round(u0, 12))
    return SharedFit(
        params={k: float(v) for k, v in zip(names, np.exp(best_u), strict=True)},
        objective=best_val, initial_objective=cache[key0][0],
        conditions=pd.DataFrame(cache[tuple(float(v) for v in np.round(best_u, 12))][1]),
        history=pd.DataFrame(history), n_evaluations=n_sim, converged=bool(res.success),
    )
