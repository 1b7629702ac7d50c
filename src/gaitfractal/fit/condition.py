"""Fitting the forcing amplitude A per condition (and per subject) to observed statistics.

:func:`fit_condition` matches the cohort mean of the observed statistics to the mean over
seeds of a condition's :func:`~gaitfractal.fit.table.simulation_table`;
:func:`fit_subjects` fits each subject alone against the same table; :func:`fit_cohort`
runs every condition of a cohort (coarse grid, local refinement, fit with bootstrap
intervals), and :func:`fit_data` is the pipeline's call of it from the settings
(docs/method.md §4).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass

import numpy as np
import pandas as pd
from numpy.typing import ArrayLike, NDArray

from gaitfractal import rng as streams
from gaitfractal._progress import Progress
from gaitfractal._validation import check_fraction, check_int, check_rng, check_seeds
from gaitfractal.conditions import sort_conditions, walk_name
from gaitfractal.fit.curve import (
    at_boundary,
    curve_from,
    default_weights,
    inflate_interval,
    interval,
    model_variance,
    observed_matrix,
    table_arrays,
    weights_vector,
)
from gaitfractal.fit.results import CohortFit, FitResult
from gaitfractal.fit.table import (
    DEFAULT_STATS,
    MIN_SEEDS,
    check_grid,
    check_stats,
    default_A_grid,
    refine_grid,
    simulation_table,
)
from gaitfractal.model.scpg import SCPGParams
from gaitfractal.paper import PAPER_A
from gaitfractal.settings import AnalysisSettings, CleaningSettings, FitSettings, ModelSettings

__all__ = [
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


def _stat_dict(stats: tuple[str, ...], values: ArrayLike) -> dict[str, float]:
    return {k: float(v) for k, v in zip(stats, np.asarray(values, dtype=float), strict=True)}


def _fit_inputs(observed: pd.DataFrame, table: pd.DataFrame, stats: Sequence[str],
                n_boot: int, ci: float, rng: np.random.Generator) -> tuple:
    """The checked arguments of a fit against one table: stats, n_boot, ci, rng, the
    observed matrix (subjects x stats) and the table's arrays."""
    st = check_stats(stats)
    return (st, check_int("n_boot", n_boot, minimum=0, hint="e.g. 200"),
            check_fraction("ci", ci), check_rng(rng), observed_matrix(observed, st),
            table_arrays(table, st))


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
    st, n_boot, ci, rng, X, arr = _fit_inputs(observed, table, stats, n_boot, ci, rng)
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
        observed=_stat_dict(st, target), simulated=_stat_dict(st, curve(u_hat)),
        weights=_stat_dict(st, w), A_subjects=interval(u_subj, ci),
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
    st, n_boot, ci, rng, X, arr = _fit_inputs(observed, table, stats, n_boot, ci, rng)
    n_subj, n_seeds = X.shape[0], arr.seeds.size
    if subject_col in observed.columns:
        subjects = observed[subject_col].tolist()
    else:
        subjects = list(range(n_subj))

    if weights is not None:
        w = weights_vector(weights, st)
    else:
        var = np.var(X, axis=0, ddof=1) if n_subj >= 2 else np.full(len(st), np.nan)
        bad = ~(np.isfinite(var) & (var > 0))
        model = model_variance(arr)
        var = np.where(bad, model, var) + model / n_seeds
        if np.any(~(var > 0)):
            raise ValueError("cannot weight a stat with zero variance in data and model; "
                             "drop it from stats or pass weights.")
        w = 1.0 / var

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


def _prepare_observed(observed: pd.DataFrame, stats: tuple[str, ...]) -> pd.DataFrame:
    if not isinstance(observed, pd.DataFrame):
        raise ValueError(f"observed must be a DataFrame, got {type(observed).__name__}.")
    if observed.empty:
        raise ValueError(
            "observed is empty; pass one row per (subject, pace, metronome) with columns "
            f"subject, pace, metronome, n_strides, mean_s, {', '.join(stats)}."
        )
    obs = observed.copy()
    need = ["subject", "pace", "metronome", "n_strides", "mean_s", *stats]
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


@dataclass(frozen=True, eq=False)
class ConditionData:
    """The observed side of one condition, and the model set up to match it.

    Attributes
    ----------
    pace, metronome
        The condition.
    observed : DataFrame
        Its rows of the observed table (one per subject, sorted by subject).
    params : SCPGParams
        The shared parameters with f0 = 1 / (mean over subjects of the mean stride).
    lengths : tuple of int
        One series length per seed: the subjects' raw lengths in turn (simulated series
        are cleaned as the records were, so they start at the records' raw length).
    """

    pace: str
    metronome: bool
    observed: pd.DataFrame
    params: SCPGParams
    lengths: tuple[int, ...]

    @property
    def f0(self) -> float:
        return self.params.f0


def split_conditions(observed: pd.DataFrame, stats: Sequence[str], base: SCPGParams,
                     n_seeds: int) -> list[ConditionData]:
    """Check the observed table and split it by condition, in the paper's order.

    Per condition, f0 = 1 / (mean over subjects of the mean stride) and the seeds' series
    lengths cycle through the subjects' lengths (seed i gets the length of subject
    i mod n_subjects), so the ensemble has the cohort's mix of lengths. The lengths are
    the raw ones (``n_raw``, before cleaning) where the table has them, since every
    simulated series is cleaned as the records were; else ``n_strides``.
    """
    if not isinstance(base, SCPGParams):
        raise ValueError(f"base_params must be an SCPGParams, got {type(base).__name__}.")
    obs = _prepare_observed(observed, check_stats(stats))
    out = []
    for pace, met in sort_conditions(obs.groupby(["pace", "metronome"]).groups):
        grp = obs[(obs.pace == pace) & (obs.metronome == met)].sort_values("subject")
        means = grp["mean_s"].to_numpy(dtype=float)
        if not np.all(np.isfinite(means)) or np.any(means <= 0):
            raise ValueError("observed mean stride must be finite and positive.")
        lengths = grp["n_raw" if "n_raw" in grp.columns else "n_strides"].to_numpy()
        cyc = tuple(int(lengths[i % lengths.size]) for i in range(n_seeds))
        out.append(ConditionData(pace, bool(met), grp,
                                 dataclasses.replace(base, f0=1.0 / float(means.mean())), cyc))
    return out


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
    analysis: AnalysisSettings = AnalysisSettings(),
    cleaning: CleaningSettings = CleaningSettings(),
    n_jobs: int = 1,
    rng: np.random.Generator,
    log: Callable[[str], None] | None = None,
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
    analysis : AnalysisSettings
        Estimator settings of the simulated series: those of the data.
    cleaning : CleaningSettings
        The data's recorder rate and cleaning rule, applied to every simulated series.
    n_jobs : int, default 1
        Worker processes for the simulations.
    rng : numpy.random.Generator
        Drives the bootstraps (one child generator per condition, via ``rng.spawn``).
    log : callable, optional
        Receives a progress line (with an estimate of the time left) per condition.

    Returns
    -------
    CohortFit

    Notes
    -----
    Per condition: f0 = 1 / (mean over subjects of the mean stride); the seeds' series
    lengths cycle through the subjects' lengths. The coarse table is fitted without
    bootstrap, refined around that fit, and the merged table is fitted with bootstrap.
    """
    st = check_stats(stats)
    seed_list = check_seeds(seeds, MIN_SEEDS)
    rng = check_rng(rng)
    base = SCPGParams() if base_params is None else base_params
    grid = default_A_grid() if A_grid is None else check_grid(A_grid)
    if grid.size < 2:
        raise ValueError("A_grid needs at least 2 values to interpolate.")
    conds = split_conditions(observed, st, base, len(seed_list))
    children = rng.spawn(len(conds))
    progress = Progress(len(conds), "fit (conditions)", log)

    fits: dict[tuple[str, bool], FitResult] = {}
    cond_rows, subj_tables, tables = [], [], []
    kw = {"analysis": analysis, "cleaning": cleaning, "n_jobs": n_jobs}
    for cond, child in zip(conds, children, strict=True):
        pace, met, grp, f0 = cond.pace, cond.metronome, cond.observed, cond.f0
        params, lengths = cond.params, cond.lengths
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
        progress.step(detail=f"{pace}-{walk_name(met)}: A = {fit.A:.3g}")

    table_all = pd.concat(tables, ignore_index=True)
    settings = {"A_grid": [float(a) for a in grid], "seeds": list(seed_list), "stats": list(st),
                "refine": refine, "sim_noise": sim_noise, "n_boot": n_boot, "ci": ci,
                "analysis": analysis.as_dict(), "cleaning": cleaning.as_dict(),
                "base_params": dataclasses.asdict(base)}
    return CohortFit(
        conditions=pd.DataFrame(cond_rows),
        subjects=pd.concat(subj_tables, ignore_index=True) if subj_tables else pd.DataFrame(),
        table=table_all, fits=fits, n_evaluations=len(table_all), settings=settings,
    )




def data_f0n(observed: pd.DataFrame) -> float:
    """f0n read from the data: 1 / (mean over subjects of the normal free walks' mean stride).

    Examples
    --------
    >>> obs = pd.DataFrame({"pace": ["normal", "normal", "slow"],
    ...                     "metronome": [False, False, False], "mean_s": [1.0, 1.2, 1.4]})
    >>> round(data_f0n(obs), 4)
    0.9091
    """
    rows = observed[(observed.pace == "normal") & ~observed.metronome.astype(bool)]
    if rows.empty:
        raise ValueError("scpg_f0n_from_data=true needs normal-pace free walks in the data; "
                         "set scpg_f0n instead")
    return 1.0 / float(rows["mean_s"].mean())


def model_base(observed: pd.DataFrame, model: ModelSettings) -> SCPGParams:
    """The shared parameters of a fit to ``observed``: the model settings, with f0n from
    the data when ``model.f0n_from_data``."""
    base = SCPGParams(**model.overrides())
    return dataclasses.replace(base, f0n=data_f0n(observed)) if model.f0n_from_data else base


def fit_data(observed: pd.DataFrame, settings: FitSettings, *,
             model: ModelSettings = ModelSettings(),
             analysis: AnalysisSettings = AnalysisSettings(),
             cleaning: CleaningSettings = CleaningSettings(), n_jobs: int = 1,
             log: Callable[[str], None] | None = None) -> CohortFit:
    """:func:`fit_cohort` as the pipeline runs it: everything from the settings.

    The simulation seeds and the bootstrap generator come from the ``"fit"`` seed stream
    of ``settings.seed`` (:mod:`gaitfractal.rng`); the A grid is
    ``default_A_grid(A_min, A_max, A_per_octave)``. The joint intervals (A_low, A_high)
    are widened by ``settings.ci_inflation`` in log A (:func:`inflate_interval`; the
    calibration's rule, docs/method.md §4); the conditions table gains a ``ci_inflation``
    column. The subjects-only and seeds-only intervals stay as bootstrapped.
    """
    result = fit_cohort(
        observed, seeds=streams.seeds(settings.seed, "fit", settings.n_seeds),
        base_params=model_base(observed, model),
        A_grid=default_A_grid(settings.A_min, settings.A_max, settings.A_per_octave),
        stats=settings.stats, refine=settings.refine, sim_noise=settings.sim_noise,
        n_boot=settings.n_boot, ci=settings.ci, subjects=settings.subjects,
        analysis=analysis, cleaning=cleaning, n_jobs=n_jobs,
        rng=streams.generator(settings.seed, "fit"), log=log)
    return _inflated(result, settings.ci_inflation)


def _inflated(result: CohortFit, factor: float) -> CohortFit:
    """``result`` with its conditions' joint intervals widened by ``factor`` in log A."""
    fits = {key: dataclasses.replace(f, **dict(zip(("A_low", "A_high"), inflate_interval(
        f.A_low, f.A_high, factor), strict=True))) for key, f in result.fits.items()}
    conditions = result.conditions.copy()
    for col in ("A_low", "A_high"):
        conditions[col] = [getattr(fits[(r.pace, bool(r.metronome))], col)
                           for r in conditions.itertuples()]
    conditions["ci_inflation"] = float(factor)
    return dataclasses.replace(result, conditions=conditions, fits=fits,
                               settings={**result.settings, "ci_inflation": float(factor)})
