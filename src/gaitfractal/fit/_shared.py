"""The optional global fit of the shared SCPG parameters across all conditions.

The objective of a candidate (gamma, r0n, B, C or a subset) is the sum over conditions of
the condition objective with A profiled out; Nelder-Mead searches in log parameters with
common random numbers across candidates until its simplex is smaller than the stated
tolerances, and a profile of the objective over gamma (the other fitted parameters
re-minimised at each point) gives a likelihood-ratio interval (docs/method.md §4). Slow:
every candidate costs one simulation table per condition.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Mapping, Sequence
from typing import Any

import numpy as np
import pandas as pd
from numpy.typing import ArrayLike, NDArray
from scipy.optimize import minimize

from gaitfractal import rng as streams
from gaitfractal._progress import Progress
from gaitfractal._validation import check_int, check_rng, check_seeds
from gaitfractal.fit._constants import (
    _DEFAULTS,
    DEFAULT_STATS,
    MIN_SEEDS,
    SHARED_PARAMS,
    check_stats,
)
from gaitfractal.fit._curve import at_boundary, curve_from, observed_matrix, table_arrays
from gaitfractal.fit._per_condition import model_base, split_conditions
from gaitfractal.fit._results import SharedFit
from gaitfractal.fit._table import check_base_params, check_grid, default_A_grid, simulation_table
from gaitfractal.model import SCPGParams
from gaitfractal.settings import AnalysisSettings, CleaningSettings, FitSettings, ModelSettings

__all__ = ["CHI2_1_95", "SHARED_COLUMNS", "fit_shared", "fit_shared_data",
           "profile_interval", "shared_tables", "parse_start"]

#: The 0.95 quantile of chi-square with one degree of freedom: the rise of the profile
#: objective (a sum of squared z-scores, -2 log L up to a constant) that bounds the 95 %
#: likelihood-ratio interval.
CHI2_1_95 = 3.841458820694124

#: Columns of the per-parameter table of :func:`shared_tables` (``truth`` is added for a
#: synthetic cohort).
SHARED_COLUMNS = ("parameter", "start", "estimate", "low", "high", "interval",
                  "interval_open", "objective", "initial_objective", "converged", "reason",
                  "n_candidates", "n_profile_candidates", "nfev", "simplex_spread",
                  "objective_spread", "xatol", "fatol", "maxfev", "n_evaluations")


def _key(u: NDArray) -> tuple[float, ...]:
    return tuple(float(v) for v in np.round(u, 12))


def _spread(sim: NDArray, fsim: NDArray) -> tuple[float, float]:
    """Largest distance of a simplex's vertices from its best one, in x and in f (the
    quantities scipy's Nelder-Mead compares with xatol and fatol)."""
    return (float(np.max(np.abs(sim[1:] - sim[0]))) if len(sim) > 1 else 0.0,
            float(np.max(np.abs(fsim[1:] - fsim[0]))) if len(fsim) > 1 else 0.0)


def profile_interval(u: ArrayLike, objective: ArrayLike, *, rise: float = CHI2_1_95
                     ) -> tuple[float, float, str]:
    """Where a profile rises by ``rise`` above its minimum, on each side of it.

    Parameters
    ----------
    u : array_like, shape (n,)
        Strictly increasing grid (e.g. log gamma).
    objective : array_like, shape (n,)
        Profile objective on the grid (NaN/inf points are skipped).
    rise : float, default :data:`CHI2_1_95`
        Threshold above the minimum.

    Returns
    -------
    low, high : float
        Crossings, linearly interpolated between the last grid point below and the first
        above the threshold; where the profile never crosses on a side, the grid's last
        finite point on that side (the interval is open there).
    open : str
        ``""``, ``"lower"``, ``"upper"`` or ``"both"``: the sides without a crossing.

    Examples
    --------
    >>> u = np.linspace(-3, 3, 7)
    >>> low, high, side = profile_interval(u, u ** 2)
    >>> round(low, 3), round(high, 3), side
    (-1.947, 1.947, '')
    >>> profile_interval(u, u ** 2 / 10)[2]
    'both'
    """
    u = np.asarray(u, dtype=float)
    f = np.asarray(objective, dtype=float)
    if u.ndim != 1 or u.shape != f.shape or u.size < 1:
        raise ValueError("u and objective must be 1-d arrays of the same, non-zero length.")
    if np.any(np.diff(u) <= 0):
        raise ValueError("u must be strictly increasing.")
    good = np.isfinite(f)
    if not good.any():
        raise ValueError("the profile has no finite value.")
    u, f = u[good], f[good]
    i = int(np.argmin(f))
    level = f[i] + rise
    ends, sides = [], []
    for direction, edge in ((-1, "lower"), (1, "upper")):
        j = i
        while 0 <= j + direction < u.size and f[j + direction] < level:
            j += direction
        k = j + direction
        if 0 <= k < u.size:
            t = (level - f[j]) / (f[k] - f[j])
            ends.append(float(u[j] + t * (u[k] - u[j])))
        else:
            ends.append(float(u[j]))
            sides.append(edge)
    side = "both" if len(sides) == 2 else (sides[0] if sides else "")
    return ends[0], ends[1], side


def parse_start(items: Sequence[str]) -> dict[str, float]:
    """``("gamma=0.035", "B=80")`` -> ``{"gamma": 0.035, "B": 80.0}``; empty items skipped.

    Examples
    --------
    >>> parse_start(("gamma=0.035", " r0n = 15", ""))
    {'gamma': 0.035, 'r0n': 15.0}
    """
    out: dict[str, float] = {}
    for item in items:
        if not str(item).strip():
            continue
        name, sep, value = str(item).partition("=")
        name = name.strip()
        if not sep or name not in SHARED_PARAMS:
            raise ValueError(f"fit_shared_start items must be name=value with a name from "
                             f"{SHARED_PARAMS}, got {item!r}.")
        out[name] = float(value)
    return out


def fit_shared(
    observed: pd.DataFrame,
    *,
    seeds: Sequence[int],
    base_params: SCPGParams | None = None,
    params: Sequence[str] = SHARED_PARAMS,
    A_grid: ArrayLike | None = None,
    stats: Sequence[str] = DEFAULT_STATS,
    xatol: float = _DEFAULTS.shared_xatol,
    fatol: float = _DEFAULTS.shared_fatol,
    maxfev: int = _DEFAULTS.shared_maxfev,
    step: float = 0.3,
    restarts: int = _DEFAULTS.shared_restarts,
    profile: Sequence[str] = _DEFAULTS.shared_profile,
    profile_points: int = _DEFAULTS.shared_profile_points,
    profile_span: float = _DEFAULTS.shared_profile_span,
    profile_refit: bool = _DEFAULTS.shared_profile_refit,
    profile_maxfev: int = _DEFAULTS.shared_profile_maxfev,
    n_boot_weights: int = 200,
    analysis: AnalysisSettings = AnalysisSettings(),
    cleaning: CleaningSettings = CleaningSettings(),
    n_jobs: int = 1,
    rng: np.random.Generator,
    log: Callable[[str], None] | None = None,
) -> SharedFit:
    """Global fit of shared SCPG parameters across all conditions, with profile intervals.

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
    xatol : float, default 0.01
        Nelder-Mead stops when every vertex of its simplex is within ``xatol`` of the best
        one in every log parameter (0.01: 1 %) ...
    fatol : float, default 0.5
        ... and their objectives within ``fatol`` of the best one (objective units: a sum
        of squared z-scores; 0.5 is small against the interval's rise of 3.84).
    maxfev : int, default 400
        Safety cap on objective calls of the fit, restarts included (each new candidate
        costs one table per condition: len(A_grid) x len(seeds) x n_conditions
        simulations); hitting it means ``converged`` is False.
    step : float, default 0.3
        Initial simplex step in log parameter.
    restarts : int, default 1
        Fresh Nelder-Mead runs from the best point (simplex step ``step / 3``) after the
        first converges: the objective is jagged at small scales (outlier cleaning of
        the simulated series changes in steps), so a collapsed simplex may sit off the
        minimum. Restarts stop early once one improves the objective by < ``fatol``;
        ``converged`` needs the last run to converge and, if restarts > 0, to improve by
        < ``fatol``.
    profile : sequence of str, default ("gamma",)
        Fitted parameters to profile (others are ignored; empty: no profile).
    profile_points : int, default 6
        Grid points on each side of the estimate, ``profile_span / profile_points`` apart
        in log parameter; a side stops at the first point above the threshold.
    profile_span : float, default 0.3
        Half-width of the profile grid in log parameter (0.3: factor 1.35).
    profile_refit : bool, default True
        Re-minimise the other fitted parameters at each profile point (a profile
        likelihood interval, ``"profile"``); False keeps them at the optimum (cheaper,
        narrower: a ``"conditional"`` interval). With one fitted parameter both are the
        same and the interval is ``"profile"``.
    profile_maxfev : int, default 20
        Objective calls allowed to each profile point's Nelder-Mead (warm-started from
        the neighbouring point's optimum, simplex step ``step / 3``, same tolerances).
    n_boot_weights : int, default 200
        Bootstrap replicates for the (fixed) weights of each condition.
    analysis, cleaning, n_jobs
        As in :func:`~gaitfractal.fit.simulation_table`.
    rng : numpy.random.Generator
        Drives the weight bootstrap only.
    log : callable, optional
        Receives a progress line per new candidate (out of at most ``maxfev``), with the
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
    Nelder-Mead runs in log parameters. With fixed seeds the objective is deterministic,
    so the tolerances can be met although it is noisy at small scales.

    The interval of a profiled parameter is where its profile rises by
    :data:`CHI2_1_95` above its minimum: the likelihood-ratio interval if the objective
    were -2 log L of Gaussian, independent statistics. They are correlated (h0, alpha
    and cv all fall as A grows), so the interval is a guide, probably too narrow.
    """
    st = check_stats(stats)
    seed_list = check_seeds(seeds, MIN_SEEDS)
    rng = check_rng(rng)
    names = tuple(params) if not isinstance(params, str) else (params,)
    if not names or any(p not in SHARED_PARAMS for p in names) or len(set(names)) != len(names):
        raise ValueError(f"params must be distinct names from {SHARED_PARAMS}, got {params!r}.")
    check_int("maxfev", maxfev)
    check_int("restarts", restarts, minimum=0)
    check_int("profile_maxfev", profile_maxfev)
    check_int("profile_points", profile_points)
    if not (xatol > 0 and fatol > 0 and step > 0 and profile_span > 0):
        raise ValueError(f"xatol, fatol, step and profile_span must be > 0, got {xatol}, "
                         f"{fatol}, {step}, {profile_span}.")
    to_profile = tuple(p for p in ((profile,) if isinstance(profile, str) else profile)
                       if p in names)
    base = SCPGParams() if base_params is None else base_params
    check_base_params(base)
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
    n_profile_total = sum(2 * profile_points * (profile_maxfev if profile_refit
                                                and len(names) > 1 else 1)
                          for _ in to_profile)
    progress = Progress(int(maxfev) + n_profile_total, "shared fit (candidates, at most)", log)
    history: list[dict[str, Any]] = []
    n_sim = 0
    phase = ["fit"]

    def evaluate(logx: NDArray) -> float:
        nonlocal n_sim
        key = _key(logx)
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
        history.append({"phase": phase[0], **{k: float(v) for k, v in values.items()},
                        "objective": total})
        progress.step(detail=f"{phase[0]}: " + ", ".join(f"{k} {v:.4g}"
                                                         for k, v in values.items())
                      + f": objective {total:.4g}")
        return total

    def nelder_mead(fun: Callable[[NDArray], float], start: NDArray, h: float, cap: int):
        simplex = np.vstack([start] + [start + h * np.eye(start.size)[i]
                                       for i in range(start.size)])
        return minimize(fun, start, method="Nelder-Mead",
                        options={"maxfev": int(cap), "initial_simplex": simplex,
                                 "xatol": float(xatol), "fatol": float(fatol)})

    u0 = np.log(x0)
    res = nelder_mead(evaluate, u0, step, maxfev)
    nfev, converged, reason = int(res.nfev), bool(res.success), str(res.message)
    n_runs = 1
    for _ in range(restarts):
        if not converged or nfev >= maxfev:
            break
        before = float(res.fun)
        res = nelder_mead(evaluate, np.asarray(res.x, dtype=float), step / 3, maxfev - nfev)
        nfev += int(res.nfev)
        n_runs += 1
        gain = before - float(res.fun)
        converged = bool(res.success) and gain < fatol
        reason = (f"{res.message} (restart {n_runs - 1}: objective {before:.4g} -> "
                  f"{float(res.fun):.4g})")
        if gain < fatol:
            break
    best_u = np.asarray(res.x, dtype=float)
    best_val = evaluate(best_u)
    n_fit = len(history)
    x_spread, f_spread = _spread(*res.final_simplex)

    profiles, intervals = [], {}
    phase[0] = "profile"
    for name in to_profile:
        j = names.index(name)
        others = [i for i in range(len(names)) if i != j]
        refit = profile_refit and bool(others)
        h = profile_span / profile_points
        rows = [{"parameter": name, "value": float(np.exp(best_u[j])), "objective": best_val,
                 **{names[i]: float(np.exp(best_u[i])) for i in others},
                 "converged": True, "nfev": 0, "estimate": True}]
        for direction in (-1, 1):
            warm = best_u.copy()
            for k in range(1, profile_points + 1):
                uj = best_u[j] + direction * k * h

                def at(v: NDArray, uj: float = uj, j: int = j,
                       others: list[int] = others) -> float:
                    u = best_u.copy()
                    u[others] = v
                    u[j] = uj
                    return evaluate(u)

                if refit:
                    r = nelder_mead(at, warm[others], step / 3, profile_maxfev)
                    warm[others] = r.x
                    val, ok, calls = float(at(np.asarray(r.x))), bool(r.success), int(r.nfev)
                else:
                    val, ok, calls = float(at(best_u[others])), True, 1
                warm[j] = uj
                rows.append({"parameter": name, "value": float(np.exp(uj)), "objective": val,
                             **{names[i]: float(np.exp(warm[i])) for i in others},
                             "converged": ok, "nfev": calls, "estimate": False})
                if val > best_val + CHI2_1_95:
                    break
        prof = pd.DataFrame(rows).sort_values("value", kind="stable").reset_index(drop=True)
        prof.insert(1, "kind", "profile" if refit or not others else "conditional")
        low, high, side = profile_interval(np.log(prof["value"].to_numpy()),
                                           prof["objective"].to_numpy())
        intervals[name] = {"low": math.exp(low), "high": math.exp(high),
                           "kind": prof["kind"].iloc[0], "open": side}
        profiles.append(prof)

    # a profile point below the optimum means the fit stopped off the minimum
    low_points = [float(pr.objective.min()) for pr in profiles
                  if float(pr.objective.min()) < best_val - fatol]
    if low_points:
        converged = False
        reason += (f"; the profile went below the optimum ({min(low_points):.4g} < "
                   f"{best_val:.4g}): the interval is read from the profile's minimum")
    key0 = _key(u0)
    return SharedFit(
        params={k: float(v) for k, v in zip(names, np.exp(best_u), strict=True)},
        objective=best_val, initial_objective=cache[key0][0],
        conditions=pd.DataFrame(cache[_key(best_u)][1]),
        history=pd.DataFrame(history), n_evaluations=n_sim, converged=converged,
        start={k: float(v) for k, v in zip(names, x0, strict=True)},
        reason=reason, n_candidates=n_fit, nfev=nfev,
        simplex_spread=x_spread, objective_spread=f_spread,
        settings={"xatol": float(xatol), "fatol": float(fatol), "maxfev": int(maxfev),
                  "step": float(step), "restarts": int(restarts), "runs": n_runs,
                  "profile_points": int(profile_points),
                  "profile_span": float(profile_span), "profile_refit": bool(profile_refit),
                  "profile_maxfev": int(profile_maxfev), "n_seeds": len(seed_list),
                  "n_grid": int(grid.size)},
        profile=(pd.concat(profiles, ignore_index=True) if profiles else pd.DataFrame()),
        intervals=intervals,
    )


def shared_tables(result: SharedFit, truth: Mapping[str, float] | None = None
                  ) -> tuple[pd.DataFrame, pd.DataFrame, pd.DataFrame]:
    """The tables the pipeline writes: per parameter, every candidate, the profile.

    Parameters
    ----------
    result : SharedFit
    truth : mapping, optional
        True value per parameter (a synthetic cohort's); adds a ``truth`` column.

    Returns
    -------
    params : DataFrame
        One row per fitted parameter, columns :data:`SHARED_COLUMNS` (+ ``truth``):
        start, estimate, interval low/high with its kind (``"profile"``,
        ``"conditional"`` or ``""`` when not profiled) and open side, and the fit's
        objective, initial objective, converged, reason, candidates and simplex spread.
    history : DataFrame
        ``result.history`` with a leading ``candidate`` number (1, 2, ...): phase
        (``"fit"`` or ``"profile"``), parameter values, objective.
    profile : DataFrame
        ``result.profile``: parameter, kind, value, objective, the other parameters at
        that point, whether its Nelder-Mead converged, its calls, and ``estimate``
        (the optimum's row).
    """
    s = result.settings
    rows = []
    for name, value in result.params.items():
        iv = result.intervals.get(name, {})
        rows.append({
            "parameter": name, "start": result.start.get(name, float("nan")),
            "estimate": value, "low": iv.get("low", float("nan")),
            "high": iv.get("high", float("nan")), "interval": iv.get("kind", ""),
            "interval_open": iv.get("open", ""), "objective": result.objective,
            "initial_objective": result.initial_objective, "converged": result.converged,
            "reason": result.reason, "n_candidates": result.n_candidates,
            "n_profile_candidates": len(result.history) - result.n_candidates,
            "nfev": result.nfev, "simplex_spread": result.simplex_spread,
            "objective_spread": result.objective_spread, "xatol": s.get("xatol"),
            "fatol": s.get("fatol"), "maxfev": s.get("maxfev"),
            "n_evaluations": result.n_evaluations})
    params = pd.DataFrame(rows, columns=list(SHARED_COLUMNS))
    if truth is not None:
        params["truth"] = [truth.get(k, float("nan")) for k in params["parameter"]]
    history = result.history.copy()
    history.insert(0, "candidate", np.arange(1, len(history) + 1))
    return params, history, result.profile.copy()


def fit_shared_data(observed: pd.DataFrame, settings: FitSettings, *,
                    model: ModelSettings = ModelSettings(),
                    analysis: AnalysisSettings = AnalysisSettings(),
                    cleaning: CleaningSettings = CleaningSettings(), n_jobs: int = 1,
                    log: Callable[[str], None] | None = None) -> SharedFit:
    """:func:`fit_shared` as the pipeline runs it, from the settings (``"shared_fit"``
    seed stream, ``shared_n_seeds`` seeds, start from the ``scpg_*`` values overridden by
    ``shared_start``, tolerances ``shared_xatol``/``shared_fatol``, cap
    ``shared_maxfev``, ``shared_restarts``, profile ``shared_profile*``)."""
    start = parse_start(settings.shared_start)
    return fit_shared(
        observed, seeds=streams.seeds(settings.seed, "shared_fit", settings.shared_n_seeds),
        base_params=dataclasses.replace(model_base(observed, model), **start),
        A_grid=default_A_grid(settings.A_min, settings.A_max, settings.A_per_octave),
        stats=settings.stats, xatol=settings.shared_xatol, fatol=settings.shared_fatol,
        maxfev=settings.shared_maxfev, restarts=settings.shared_restarts,
        profile=settings.shared_profile,
        profile_points=settings.shared_profile_points,
        profile_span=settings.shared_profile_span,
        profile_refit=settings.shared_profile_refit,
        profile_maxfev=settings.shared_profile_maxfev, analysis=analysis,
        cleaning=cleaning, n_jobs=n_jobs, rng=streams.generator(settings.seed, "shared_fit"),
        log=log)
