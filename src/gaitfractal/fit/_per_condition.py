"""Fitting the forcing amplitude A per condition (and per subject) to observed statistics.

:func:`fit_condition` matches the cohort mean of the observed statistics to the mean over
seeds of a condition's :func:`~gaitfractal.fit.simulation_table`;
:func:`fit_subjects` fits each subject alone against the same table; :func:`fit_cohort`
runs every condition of a cohort (coarse grid, local refinement, fit with bootstrap
intervals), and :func:`fit_data` runs it from the settings (docs/method.md §4). This
one-dimensional grid fit of A is no longer the pipeline's fit (the inference engine is,
§4.3): it stays as a cross-check in the benchmarks (§4.5). The
conditions are the groups of the observed table by the columns ``by``
(:func:`~gaitfractal.fit.split_conditions`, re-exported here with
:class:`~gaitfractal.fit.ConditionData`).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Mapping, Sequence

import numpy as np
import pandas as pd
from numpy.typing import ArrayLike, NDArray

from gaitfractal import rng as streams
from gaitfractal._validation import check_rng, check_seeds
from gaitfractal.fit._constants import _DEFAULTS, DEFAULT_STATS, MIN_SEEDS, check_stats
from gaitfractal.fit._curve import (
    at_boundary,
    curve_from,
    default_weights,
    fit_inputs,
    interval,
    observed_matrix,
    stat_dict,
    subject_weights,
    table_arrays,
    weights_vector,
)
from gaitfractal.fit._design import (
    DEFAULT_BY,
    ConditionData,
    check_by,
    fit_conditions,
    model_base,
    split_conditions,
)
from gaitfractal.fit._results import CohortFit, FitResult
from gaitfractal.fit._table import check_grid, default_A_grid, simulation_table
from gaitfractal.model import SCPGParams
from gaitfractal.settings import AnalysisSettings, CleaningSettings, FitSettings, ModelSettings

__all__ = [
    "DEFAULT_BY",
    "ConditionData",
    "fit_cohort",
    "fit_condition",
    "fit_data",
    "fit_subjects",
    "objective_curve",
    "simulated_means",
    "split_conditions",
]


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
    st = check_stats(stats)
    arr = table_arrays(table, st)
    a = np.atleast_1d(np.asarray(A, dtype=float))
    if np.any(~np.isfinite(a)) or np.any(a < arr.grid[0] * (1 - 1e-12)) or np.any(
            a > arr.grid[-1] * (1 + 1e-12)):
        raise ValueError(
            f"A must lie inside the table's grid [{arr.grid[0]:g}, {arr.grid[-1]:g}], got {a}; "
            "extend the grid instead of extrapolating."
        )
    u = np.clip(np.log(a), np.log(arr.grid[0]), np.log(arr.grid[-1]))
    values = curve_from(arr)(u)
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
    st = check_stats(stats)
    if isinstance(observed, pd.DataFrame):
        target = observed_matrix(observed, st).mean(axis=0)
    else:
        target = np.array([float(observed[k]) for k in st])
    w = weights_vector(weights, st)
    sim = simulated_means(table, A, stats=st).to_numpy()
    return ((sim - target) ** 2) @ w


def fit_condition(
    observed: pd.DataFrame,
    table: pd.DataFrame,
    *,
    stats: Sequence[str] = DEFAULT_STATS,
    weights: Mapping[str, float] | None = None,
    sim_noise: bool = _DEFAULTS.sim_noise,
    n_boot: int = _DEFAULTS.n_boot,
    ci: float = _DEFAULTS.ci,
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
    st, n_boot, ci, rng, X = fit_inputs(observed, stats, n_boot, ci, rng)
    arr = table_arrays(table, st)
    n_subj, n_seeds = X.shape[0], arr.seeds.size
    subj_idx = rng.integers(0, n_subj, size=(n_boot, n_subj))
    seed_idx = rng.integers(0, n_seeds, size=(n_boot, n_seeds))
    boot_obs = X[subj_idx].mean(axis=1) if n_boot else np.empty((0, len(st)))

    if weights is not None:
        w, source = weights_vector(weights, st), "given"
    else:
        w, source = default_weights(X, boot_obs, arr, st, sim_noise)

    target = X.mean(axis=0)
    curve = curve_from(arr)
    u_hat, d_hat = curve.minimise(target, w)

    u_subj = curve.minimise_many(boot_obs, w) if n_boot else np.empty(0)
    u_seed = np.empty(n_boot)
    u_both = np.empty(n_boot)
    for b in range(n_boot):
        c = curve_from(arr, seed_idx[b])
        u_seed[b] = c.minimise(target, w)[0]
        u_both[b] = c.minimise(boot_obs[b], w)[0]

    A_low, A_high = interval(u_both, ci)
    return FitResult(
        A=float(np.exp(u_hat)), A_low=A_low, A_high=A_high, objective=d_hat,
        n_evaluations=int(arr.grid.size * n_seeds), stats=st,
        observed=stat_dict(st, target), simulated=stat_dict(st, curve(u_hat)),
        weights=stat_dict(st, w), A_subjects=interval(u_subj, ci),
        A_seeds=interval(u_seed, ci), at_boundary=at_boundary(u_hat, arr.grid),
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
    n_boot: int = _DEFAULTS.n_boot,
    ci: float = _DEFAULTS.ci,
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
    st, n_boot, ci, rng, X = fit_inputs(observed, stats, n_boot, ci, rng)
    arr = table_arrays(table, st)
    n_subj, n_seeds = X.shape[0], arr.seeds.size
    if subject_col in observed.columns:
        subjects = observed[subject_col].tolist()
    else:
        subjects = list(range(n_subj))

    w = subject_weights(X, arr, st, weights)

    curve = curve_from(arr)
    u_grid = np.log(arr.grid)
    resid = arr.Y - arr.Y.mean(axis=1, keepdims=True)  # (n_grid, n_seeds, n_stats)
    seed_idx = rng.integers(0, n_seeds, size=(n_boot, n_seeds))
    noise_idx = rng.integers(0, n_seeds, size=(n_subj, n_boot))
    boot_curves = [curve_from(arr, seed_idx[b]) for b in range(n_boot)]

    rows = []
    for i in range(n_subj):
        u_hat, d_hat = curve.minimise(X[i], w)
        g = int(np.argmin(np.abs(u_grid - u_hat)))
        u_b = np.array([boot_curves[b].minimise(X[i] + resid[g, noise_idx[i, b]], w)[0]
                        for b in range(n_boot)])
        lo, hi = interval(u_b, ci)
        row = {"subject": subjects[i], "A": float(np.exp(u_hat)), "A_low": lo, "A_high": hi,
               "objective": d_hat, "at_boundary": at_boundary(u_hat, arr.grid)}
        sim = curve(u_hat)
        for k, name in enumerate(st):
            row[f"obs_{name}"] = float(X[i, k])
            row[f"sim_{name}"] = float(sim[k])
        rows.append(row)
    return pd.DataFrame(rows)


def fit_cohort(
    observed: pd.DataFrame,
    *,
    seeds: Sequence[int],
    base_params: SCPGParams | None = None,
    A_grid: ArrayLike | None = None,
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
    """Fit A for every condition of a cohort (f0 from the data's mean stride).

    Parameters
    ----------
    observed : DataFrame
        One row per (subject, condition) of the cleaned data: subject, the ``by``
        columns (by default pace and metronome, a bool), n_strides, mean_s (mean stride
        in s) and the ``stats`` columns (e.g. from :func:`series_statistics`).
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
    analysis : AnalysisSettings
        Estimator settings of the simulated series: those of the data.
    cleaning : CleaningSettings
        The data's recorder rate and cleaning rule, applied to every simulated series.
    by : sequence of str, default ("pace", "metronome")
        The observed table's columns whose values define a condition
        (:func:`split_conditions`), e.g. ``("condition",)`` for named groups.
    n_jobs : int, default 1
        Worker processes for the simulations.
    rng : numpy.random.Generator
        Drives the bootstraps (one child generator per condition, via ``rng.spawn``).
    log : callable, optional
        Receives a progress line (with an estimate of the time left) per condition.

    Returns
    -------
    CohortFit
        ``fits`` is keyed by the tuple of by-values ((pace, metronome) by default). The
        conditions and subjects tables start with the columns naming the condition: pace
        and metronome for the paper's design (``conditions`` then has ``paper_A``), else
        a ``condition`` label (the by-values joined) and the ``by`` columns.

    Notes
    -----
    Per condition: f0 = 1 / (mean over subjects of the mean stride); the seeds' series
    lengths cycle through the subjects' lengths. Without ``pace`` in ``by`` every
    condition walks at its own self-selected pace: f0n = f0, so r0 = r0n. The coarse
    table is fitted without bootstrap, refined around that fit, and the merged table is
    fitted with bootstrap.
    """
    st = check_stats(stats)
    seed_list = check_seeds(seeds, MIN_SEEDS)
    rng = check_rng(rng)
    base = SCPGParams() if base_params is None else base_params
    grid = default_A_grid() if A_grid is None else check_grid(A_grid)
    if grid.size < 2:
        raise ValueError("A_grid needs at least 2 values to interpolate.")
    by = check_by(by)
    conds = split_conditions(observed, st, base, len(seed_list), by=by)
    kw = {"analysis": analysis, "cleaning": cleaning, "n_jobs": n_jobs}
    fits, conditions, subjects_table, table_all = fit_conditions(
        conds, rng=rng, refine=refine, sort_by=("A", "seed"), log=log,
        simulate=lambda cond, A: simulation_table(cond.params, grid if A is None else A,
                                                  cond.lengths, seed_list, **kw),
        fit=lambda grp, table, n_boot=n_boot, rng=None: fit_condition(
            grp, table, stats=st, sim_noise=sim_noise, n_boot=n_boot, ci=ci, rng=rng),
        fit_subjects=(lambda grp, table, rng: fit_subjects(
            grp, table, stats=st, n_boot=n_boot, ci=ci, rng=rng)) if subjects else None,
        detail=lambda cond, fit: f"{cond.label}: A = {fit.A:.3g}")

    settings = {"A_grid": [float(a) for a in grid], "seeds": list(seed_list), "stats": list(st),
                "refine": refine, "sim_noise": sim_noise, "n_boot": n_boot, "ci": ci,
                "analysis": analysis.as_dict(), "cleaning": cleaning.as_dict(),
                "base_params": dataclasses.asdict(base), "by": list(by), "params": ["A"]}
    return CohortFit(conditions=conditions, subjects=subjects_table, table=table_all,
                     fits=fits, n_evaluations=len(table_all), settings=settings)


def fit_data(observed: pd.DataFrame, settings: FitSettings, *,
             model: ModelSettings = ModelSettings(),
             analysis: AnalysisSettings = AnalysisSettings(),
             cleaning: CleaningSettings = CleaningSettings(),
             by: Sequence[str] = DEFAULT_BY, n_jobs: int = 1,
             log: Callable[[str], None] | None = None) -> CohortFit:
    """:func:`fit_cohort` from the settings.

    The simulation seeds and the bootstrap generator come from the ``"fit"`` seed stream
    of ``settings.seed`` (:mod:`gaitfractal.rng`); the A grid is
    ``default_A_grid(A_min, A_max, A_per_octave)``.
    ``by`` names the observed table's columns that define a condition (default pace and
    metronome). The joint intervals (A_low, A_high)
    are widened by ``settings.ci_inflation`` in log parameter
    (:func:`~gaitfractal.fit.inflate_interval`; the calibration's rule,
    docs/method.md §4); the conditions table gains a ``ci_inflation`` column. The
    subjects-only and seeds-only intervals stay as bootstrapped.
    """
    common = {"seeds": streams.seeds(settings.seed, "fit", settings.n_seeds),
              "base_params": model_base(observed, model, by), "stats": settings.stats,
              "refine": settings.refine, "sim_noise": settings.sim_noise,
              "n_boot": settings.n_boot, "ci": settings.ci, "subjects": settings.subjects,
              "analysis": analysis, "cleaning": cleaning, "by": by, "n_jobs": n_jobs,
              "rng": streams.generator(settings.seed, "fit"), "log": log}
    result = fit_cohort(observed, A_grid=default_A_grid(
        settings.A_min, settings.A_max, settings.A_per_octave), **common)
    return _inflated(result, settings.ci_inflation)


def _inflated(result: CohortFit, factor: float) -> CohortFit:
    """``result`` with its conditions' joint intervals widened by ``factor`` in log
    parameter (every fitted parameter's), whatever the grouping ``by``."""
    fits = {key: f.inflated(factor) for key, f in result.fits.items()}
    conditions = result.conditions.copy()
    if len(conditions) != len(fits):
        raise ValueError(f"the conditions table has {len(conditions)} rows for {len(fits)} "
                         "fits; pass a CohortFit as fit_cohort returns it.")
    # the rows are in the order of the fits (both are built in one loop over conditions)
    for name in result.settings.get("params", ["A"]):
        for col in (f"{name}_low", f"{name}_high"):
            conditions[col] = [f.interval(name)[col.endswith("high")] for f in fits.values()]
    conditions["ci_inflation"] = float(factor)
    return dataclasses.replace(result, conditions=conditions, fits=fits,
                               settings={**result.settings, "ci_inflation": float(factor)})
