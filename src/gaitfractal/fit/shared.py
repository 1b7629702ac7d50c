"""The optional global fit of the shared SCPG parameters across all conditions.

The objective of a candidate (gamma, r0n, B, C or a subset) is the sum over conditions of
the condition objective with A profiled out; Nelder-Mead searches in log parameters with
common random numbers across candidates (docs/method.md §4). Slow: every candidate costs
one simulation table per condition.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Sequence

import numpy as np
import pandas as pd
from numpy.typing import ArrayLike, NDArray
from scipy.optimize import minimize

from gaitfractal import rng as streams
from gaitfractal._progress import Progress
from gaitfractal._validation import check_int, check_rng, check_seeds
from gaitfractal.fit.condition import model_base, split_conditions
from gaitfractal.fit.curve import at_boundary, curve_from, observed_matrix, table_arrays
from gaitfractal.fit.results import SharedFit
from gaitfractal.fit.table import (
    DEFAULT_STATS,
    MIN_SEEDS,
    SHARED_PARAMS,
    check_grid,
    check_stats,
    default_A_grid,
    simulation_table,
)
from gaitfractal.model.scpg import SCPGParams
from gaitfractal.settings import AnalysisSettings, CleaningSettings, FitSettings, ModelSettings

__all__ = ["fit_shared", "fit_shared_data"]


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
    analysis: AnalysisSettings = AnalysisSettings(),
    cleaning: CleaningSettings = CleaningSettings(),
    n_jobs: int = 1,
    rng: np.random.Generator,
    log: Callable[[str], None] | None = None,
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
    analysis, cleaning, n_jobs
        As in :func:`~gaitfractal.fit.table.simulation_table`.
    rng : numpy.random.Generator
        Drives the weight bootstrap only.
    log : callable, optional
        Receives a progress line per candidate (out of at most ``maxfev``), with the
        candidate, its objective and an estimate of the time left.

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
    st = check_stats(stats)
    seed_list = check_seeds(seeds, MIN_SEEDS)
    rng = check_rng(rng)
    names = tuple(params) if not isinstance(params, str) else (params,)
    if not names or any(p not in SHARED_PARAMS for p in names) or len(set(names)) != len(names):
        raise ValueError(f"params must be distinct names from {SHARED_PARAMS}, got {params!r}.")
    check_int("maxfev", maxfev)
    base = SCPGParams() if base_params is None else base_params
    if not isinstance(base, SCPGParams):
        raise ValueError(f"base_params must be an SCPGParams, got {type(base).__name__}.")
    x0 = np.array([getattr(base, p) for p in names], dtype=float)
    if np.any(x0 <= 0):
        raise ValueError(f"starting values of {names} must be > 0 (log scale), got {x0}.")
    grid = default_A_grid(per_octave=1) if A_grid is None else check_grid(A_grid)
    if grid.size < 2:
        raise ValueError("A_grid needs at least 2 values to interpolate.")
    setups = []
    for cond in split_conditions(observed, st, base, len(seed_list)):
        pace, met = cond.pace, cond.metronome
        X = observed_matrix(cond.observed, st)
        n = X.shape[0]
        if n < 2:
            raise ValueError(f"condition ({pace}, metronome={met}) has {n} subject; "
                             "fit_shared needs >= 2 per condition for its weights.")
        idx = rng.integers(0, n, size=(max(n_boot_weights, 2), n))
        var = np.var(X[idx].mean(axis=1), axis=0, ddof=1) * (1.0 + n / len(seed_list))
        if np.any(var <= 0):
            raise ValueError(f"zero bootstrap variance of a statistic in ({pace}, {met}); "
                             "drop it from stats.")
        setups.append((pace, met, cond.f0, cond.lengths, X.mean(axis=0), 1.0 / var))

    kw = {"analysis": analysis, "cleaning": cleaning, "n_jobs": n_jobs}
    cache: dict[tuple[float, ...], tuple[float, list[dict]]] = {}
    progress = Progress(int(maxfev), "shared fit (candidates, at most)", log)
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
                    arr = table_arrays(table, st)
                except ValueError:
                    total = float("inf")
                    break
                u, d = curve_from(arr).minimise(target, w)
                total += d
                per.append({"pace": pace, "metronome": met, "f0": f0, "A": float(np.exp(u)),
                            "objective": d, "at_boundary": at_boundary(u, arr.grid)})
        cache[key] = (total, per)
        history.append({**{k: float(v) for k, v in values.items()}, "objective": total})
        progress.step(detail=", ".join(f"{k} {v:.4g}" for k, v in values.items())
                      + f": objective {total:.4g}")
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




def fit_shared_data(observed: pd.DataFrame, settings: FitSettings, *,
                    model: ModelSettings = ModelSettings(),
                    analysis: AnalysisSettings = AnalysisSettings(),
                    cleaning: CleaningSettings = CleaningSettings(), n_jobs: int = 1,
                    log: Callable[[str], None] | None = None) -> SharedFit:
    """:func:`fit_shared` as the pipeline runs it, from the settings (``"shared_fit"``
    seed stream, ``shared_n_seeds`` seeds, at most ``shared_maxfev`` candidates)."""
    return fit_shared(
        observed, seeds=streams.seeds(settings.seed, "shared_fit", settings.shared_n_seeds),
        base_params=model_base(observed, model),
        A_grid=default_A_grid(settings.A_min, settings.A_max, settings.A_per_octave),
        stats=settings.stats, maxfev=settings.shared_maxfev, analysis=analysis,
        cleaning=cleaning,
        n_jobs=n_jobs, rng=streams.generator(settings.seed, "shared_fit"), log=log)
