"""The inference engine's one path from a condition's statistics to a posterior
(docs/method.md §4.3): global design -> emulator -> posterior -> design points drawn
around it -> local emulator, its error measured on held-out replicates at posterior
draws -> posterior (repeated) -> predictive check.

:func:`build_emulator` trains an emulator on design rows inside a box, holding out
replicated points to measure its error; :func:`fit_condition_engine` runs the whole path
for one condition, given a function that simulates design points (so the caller chooses
serial, pooled or cached simulation; the pipeline's rules pass cached chunks).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
import pandas as pd
from numpy.typing import NDArray

from gaitfractal import rng as seed_streams
from gaitfractal.fit._design import DEFAULT_BY, ConditionData, split_conditions
from gaitfractal.fit._emulator import (
    Emulator,
    Simulator,
    emulator_inputs,
    fit_emulator,
    input_box,
    stat_columns,
    stat_vector,
)
from gaitfractal.fit._posterior import (
    EDGE_RATIO,
    ConditionStats,
    Posterior,
    Problem,
    condition_loglik,
    condition_stats,
    emulator_error,
    full_log_params,
    sample_posterior,
)
from gaitfractal.fit._predictive import predictive_check, simulated_checks
from gaitfractal.fit._table import run_jobs
from gaitfractal.model import SCPGParams
from gaitfractal.settings import EngineSettings
from gaitfractal.vocabulary import ENGINE_PARAMS, ENGINE_STATS

if TYPE_CHECKING:  # imported where a region is built: scipy.spatial costs half a second
    from scipy.spatial import cKDTree

__all__ = [
    "CONDITION_KEYS", "OBSERVED_STATS", "EngineFit", "Region", "build_emulator",
    "design_region", "engine_conditions",
    "fit_condition_engine", "fit_data_engine", "fit_from_design", "fixed_values",
    "local_design", "local_designs", "posterior_points",
    "refinement_designs", "subject_fits",
]

#: Stream keys per condition: condition i's fit keys its draws from CONDITION_KEYS (i + 1)
#: on (enough for the largest ``engine_rounds``).
CONDITION_KEYS = 100



@dataclass(frozen=True, eq=False)
class Region:
    """Where a local emulator is used: within ``radius`` of one of its training points,
    distances taken over the free parameters' logs whitened by the training points'
    covariance (docs/method.md §4.3). The posterior has density 0 outside, so the local
    emulator is never extrapolated. Built by :func:`design_region`."""

    names: tuple[str, ...]
    points: NDArray[np.float64]
    center: NDArray[np.float64]
    whiten: NDArray[np.float64]
    tree: cKDTree
    radius: float

    def contains(self, theta: NDArray) -> NDArray[np.bool_]:
        """Whether each row of log-parameters ``theta`` (columns ``names``) is inside."""
        z = (np.atleast_2d(theta) - self.center) @ self.whiten.T
        return self.tree.query(z, k=1)[0] <= self.radius


def design_region(table: pd.DataFrame, names: Sequence[str], *,
                  quantile: float = 0.95) -> Region:
    """The :class:`Region` of a refinement design's training rows over the parameters
    ``names``: the radius is the ``quantile`` quantile of the rows' distances to their
    nearest neighbour.

    >>> t = pd.DataFrame({"A": np.exp(np.linspace(0, 1, 50)), "gamma": 0.02})
    >>> region = design_region(t, ["A"])
    >>> region.contains(np.log([[1.5], [30.0]])).tolist()
    [True, False]
    """
    theta = np.log(table[list(names)].to_numpy(float))
    center = theta.mean(axis=0)
    cov = np.atleast_2d(np.cov(theta, rowvar=False))
    whiten = np.linalg.inv(np.linalg.cholesky(cov + 1e-12 * np.eye(len(names))))
    z = (theta - center) @ whiten.T
    from scipy.spatial import cKDTree

    tree = cKDTree(z)
    radius = float(np.quantile(tree.query(z, k=2)[0][:, 1], quantile))
    return Region(tuple(names), theta, center, whiten, tree, radius)


@dataclass(frozen=True, eq=False)
class EngineFit:
    """One condition's engine fit.

    Attributes
    ----------
    label : str
    posterior : Posterior
        Draws of log (A, gamma, r0, C), the local emulator's.
    summary : DataFrame
        Per parameter (and the identified ``r0/C``): median, interval, prior_only.
    emulator_check : DataFrame
        Each refinement round's local emulator error on held-out replicates at posterior
        draws (per statistic, in SDs of one series).
    predictive_p : float
        Posterior predictive p-value: from simulations at posterior draws
        (:func:`simulated_checks`) when ``predictive`` is "simulated", else the emulator's
        (:func:`~gaitfractal.fit._posterior.predictive_check`).
    covariance : str
        The likelihood's covariance ("data" or "model").
    n_design : int
        Design points simulated for this condition (global share excluded).
    emulator : Emulator
        The emulator the posterior was sampled on (the last round's local one).
    error : ndarray, shape (k, k)
        Its measured error covariance.
    fixed : dict
        The parameters held fixed (not in ``posterior.names``) and their values.
    region : Region or None
        Where the emulator was trained (the posterior's support); None: the prior box.
    predictive_p_emulator : float
        The emulator's predictive p-value (beside the simulated one).
    predictive : str
        Where ``predictive_p`` comes from: "simulated" or "emulator".
    """

    label: str
    posterior: Posterior
    summary: pd.DataFrame
    emulator_check: pd.DataFrame
    predictive_p: float
    covariance: str
    n_design: int
    emulator: Emulator
    error: NDArray[np.float64]
    fixed: dict[str, float]
    region: Region | None = None
    predictive_p_emulator: float = float("nan")
    predictive: str = "emulator"


def _in_box(x: NDArray, lo: NDArray, hi: NDArray) -> NDArray[np.bool_]:
    return np.all((x >= lo - 1e-12) & (x <= hi + 1e-12), axis=1)


def build_emulator(table: pd.DataFrame, bounds: Mapping[str, tuple[float, float]],
                   held_out: pd.DataFrame | None, *, degree: int
                   ) -> tuple[Emulator, NDArray, pd.DataFrame]:
    """An emulator of the ``ok`` rows of ``table`` whose parameters lie inside ``bounds``
    (any length and f0: the emulator's box in those spans the rows'), and its error.

    ``held_out`` holds replicated points (column ``point``) not in ``table``; without it
    the error is taken as zero (the caller states the global emulator's error by
    ``error_scale``, :func:`_problem`) and the check table is empty.
    """
    box = {**bounds, **{k: (float(table[k].min()), float(table[k].max()))
                        for k in ("n_strides", "f0")}}
    lo, hi = input_box(box)
    x = emulator_inputs(table)
    keep = table["ok"].to_numpy(bool) & _in_box(x, lo, hi)
    em = fit_emulator(x[keep], stat_columns(table)[keep], lo, hi, degree=degree)
    k = em.mean_coef.shape[1]
    if held_out is None or held_out.empty:
        return em, np.zeros((k, k)), pd.DataFrame()
    ok = held_out["ok"].to_numpy(bool)
    err, check = emulator_error(em, emulator_inputs(held_out)[ok],
                                stat_columns(held_out)[ok], held_out["point"].to_numpy()[ok])
    return em, err, check


def posterior_points(post: Posterior, cond: ConditionStats, n_points: int, *,
                     spread: float, seed: int, key: int, replicates: int = 1,
                     fixed: Mapping[str, float] | None = None) -> pd.DataFrame:
    """Design points drawn around a posterior, at a condition's pace and lengths.

    Each point is a posterior draw plus Gaussian noise of covariance ``(spread - 1)``
    times the posterior's (so the points' spread is about ``spread`` times the
    posterior's; ``spread`` = 1: the draws themselves), kept inside the prior box; its
    length is drawn uniformly from the subjects' range, its f0 is the condition's. With
    ``replicates`` > 1 every point is repeated that many times with its own seeds and a
    ``point`` column names it (held-out replicates). Parameters not in the posterior
    take their value in ``fixed``. Stream "design", keyed by ``key``.
    """
    gen = seed_streams.generator(seed, "design", key)
    d = post.samples[gen.choice(post.samples.shape[0], size=n_points)]
    if spread > 1:
        cov = np.atleast_2d(np.cov(post.samples, rowvar=False))
        d = d + gen.multivariate_normal(np.zeros(d.shape[1]), (spread - 1) * cov,
                                        size=n_points)
    d = np.clip(d, post.lo, post.hi)
    out = pd.DataFrame(np.exp(d), columns=list(post.names))
    for name, value in (fixed or {}).items():
        if name not in out:
            out[name] = value
    out = out[[p for p in ENGINE_PARAMS if p in out]]
    lo, hi = int(np.floor(cond.lengths.min())), int(np.ceil(cond.lengths.max()))
    out["n_strides"] = gen.integers(lo, hi + 1, size=n_points)
    out["f0"] = cond.f0
    if replicates > 1:
        out = out.loc[out.index.repeat(replicates)].reset_index(names="point")
    out["seed"] = seed_streams.seeds(seed, "design", len(out), key, 1)
    return out


def _problem(em: Emulator, err: NDArray, cond: ConditionStats,
             bounds: Mapping[str, tuple[float, float]], covariance: str,
             free: Sequence[str] = ENGINE_PARAMS,
             fixed: Mapping[str, float] | None = None,
             region: Region | None = None, error_scale: float = 0.0,
             linear: Sequence[bool] | None = None) -> Problem:
    """A condition's posterior over its free log parameters: the prior box of ``bounds``
    (``linear``: the columns whose prior is uniform in the parameter,
    :meth:`EngineSettings.linear_prior`), kept to ``region``."""
    fixed = dict(fixed or {})
    lo = np.log([bounds[p][0] for p in free])
    hi = np.log([bounds[p][1] for p in free])
    n_free = len(free)

    def loglik(t: NDArray) -> NDArray:
        out = np.full(t.shape[0], -np.inf)
        inside = np.ones(t.shape[0], bool) if region is None else region.contains(t)
        if inside.any():
            out[inside] = condition_loglik(em, full_log_params(t[inside], free, fixed), cond, err,
                                           covariance=covariance, n_free=n_free,
                                           error_scale=error_scale)
        return out

    # the sampler may start at the region's own points (prior draws can all miss it)
    return Problem(tuple(free), lo, hi, loglik, None if region is None else region.points,
                   None if linear is None else tuple(linear))


def _summary(post: Posterior, ci: float, fixed: Mapping[str, float]) -> pd.DataFrame:
    """Per parameter (free, then fixed) and for r0 / C: median, interval, prior_only,
    fixed. Values in natural units."""
    s = post.summary(ci).assign(fixed=False)
    rows = [{"param": p, "median": np.log(v), "low": np.log(v), "high": np.log(v),
             "sd_over_prior": 0.0, "prior_only": False, "prior_edge": False, "fixed": True}
            for p, v in fixed.items() if p not in post.names]
    names = list(post.names)
    log_r0 = (post.samples[:, names.index("r0")] if "r0" in names
              else np.full(post.samples.shape[0], np.log(fixed["r0"])))
    log_C = (post.samples[:, names.index("C")] if "C" in names
             else np.full(post.samples.shape[0], np.log(fixed["C"])))
    ratio = log_r0 - log_C
    q = np.quantile(ratio, [0.5, (1 - ci) / 2, (1 + ci) / 2])
    width = sum((post.hi[names.index(p)] - post.lo[names.index(p)]) ** 2
                for p in ("r0", "C") if p in names)
    sd_ratio = ratio.std() / np.sqrt(width / 12.0) if width else 0.0
    rows.append({"param": "r0/C", "median": q[0], "low": q[1], "high": q[2],
                 "sd_over_prior": sd_ratio, "prior_only": bool(sd_ratio > 0.7),
                 "prior_edge": False, "fixed": not width})
    s = pd.concat([s, pd.DataFrame(rows)], ignore_index=True)
    for col in ("median", "low", "high"):
        s[col] = np.exp(s[col])
    return s


def _sampler(settings: EngineSettings) -> dict[str, int]:
    return {"n_walkers": settings.walkers, "n_steps": settings.steps,
            "burn": settings.burn, "seed": settings.seed}


def _first_posterior(job: tuple) -> list[Posterior]:
    """A condition's first posterior, on the global emulator (a worker task of
    :func:`refinement_designs`: the same draws in a worker as in the caller)."""
    em, err, cond, cov, free, fixed, settings, key = job
    return [sample_posterior(_problem(em, err, cond, settings.bounds(), cov, free, fixed,
                                      error_scale=settings.global_error,
                                      linear=settings.linear_prior(free)),
                             key=key, **_sampler(settings))]


def refinement_designs(tasks: Sequence[tuple[ConditionStats, int, Mapping[str, float]]],
                       global_table: pd.DataFrame, simulate: Simulator,
                       settings: EngineSettings, *, free: Sequence[str] = ENGINE_PARAMS,
                       n_jobs: int = 1) -> list[pd.DataFrame]:
    """The refinement designs of several conditions, ``tasks`` of (condition, stream key,
    fixed parameters), each as :func:`local_design` makes it; the first posteriors are
    sampled in ``n_jobs`` worker processes, and each round's series of every condition
    are simulated in one call of ``simulate`` (one pool of workers, the load balanced over
    conditions). Neither a posterior's draws nor a row's statistics depend on the worker
    or the batch, so the tables equal those of one condition at a time."""
    bounds, seed = settings.bounds(), settings.seed
    em, err, _ = build_emulator(global_table, bounds, None, degree=settings.degree)
    covs = [cond.covariance(settings.covariance) for cond, _, _ in tasks]
    linear = settings.linear_prior(free)
    posts = run_jobs(_first_posterior,
                     [(em, err, cond, cov, tuple(free), dict(fixed), settings, key)
                      for (cond, key, fixed), cov in zip(tasks, covs, strict=True)], n_jobs)
    tables: list[list[pd.DataFrame]] = [[] for _ in tasks]
    for r in range(settings.rounds):
        batch = []
        for i, (cond, key, fixed) in enumerate(tasks):
            k = key + 3 * r + 1
            new = posterior_points(posts[i], cond, settings.local_points,
                                   spread=settings.spread, seed=seed, key=k, fixed=fixed)
            held = posterior_points(posts[i], cond, settings.check_points, spread=1.0,
                                    seed=seed, key=k + 1,
                                    replicates=settings.check_replicates, fixed=fixed)
            batch += [new.assign(point=-1, _task=i, role="train"),
                      held.assign(_task=i, role="check")]
        points = pd.concat(batch, ignore_index=True)
        lead = points[["_task", "role", "point"]]
        done = simulate(points.drop(columns=["_task", "role", "point"]))
        done = pd.concat([lead.reset_index(drop=True), done.reset_index(drop=True)], axis=1)
        for i, (cond, key, fixed) in enumerate(tasks):
            mine = done[done["_task"] == i].drop(columns="_task").assign(round=r + 1)
            tables[i].append(mine)
            if r + 1 < settings.rounds:
                train, check = mine[mine["role"] == "train"], mine[mine["role"] == "check"]
                em_i, err_i, _ = build_emulator(train, bounds, check,
                                                degree=settings.local_degree)
                posts[i] = sample_posterior(
                    _problem(em_i, err_i, cond, bounds, covs[i], free, dict(fixed),
                             design_region(train, free), linear=linear),
                    key=key + 3 * r + 3, **_sampler(settings))
    out = []
    for parts in tables:
        if not parts:
            out.append(pd.DataFrame())
            continue
        t = pd.concat(parts, ignore_index=True)
        t["point"] = t["point"].astype(int)
        front = ["round", "role", "point"]
        out.append(t[front + [c for c in t.columns if c not in front]])
    return out


def local_design(cond: ConditionStats, global_table: pd.DataFrame, simulate: Simulator,
                 settings: EngineSettings, *, key: int,
                 free: Sequence[str] = ENGINE_PARAMS,
                 fixed: Mapping[str, float] | None = None) -> pd.DataFrame:
    """The refinement design of one condition: ``settings.rounds`` rounds, each of
    ``local_points`` series drawn around the current posterior (:func:`posterior_points`,
    ``spread``) and ``check_points`` x ``check_replicates`` held-out series at posterior
    draws; the posterior of each round but the last is sampled on the round's local
    emulator (degree ``local_degree``), the first on the global emulator of
    ``global_table``.

    Returns the simulated rows with ``round`` (1, 2, ...), ``role`` ("train" or "check")
    and ``point`` (which held-out point a check row replicates; -1 for train rows); empty
    when ``settings.rounds`` is 0. Stream keys: ``key`` .. ``key + 3 rounds``.
    """
    return refinement_designs([(cond, key, dict(fixed or {}))], global_table, simulate,
                              settings, free=free)[0]


def fit_from_design(cond: ConditionStats, global_table: pd.DataFrame,
                    local_table: pd.DataFrame, settings: EngineSettings, *, key: int,
                    ci: float = 0.95, free: Sequence[str] = ENGINE_PARAMS,
                    fixed: Mapping[str, float] | None = None) -> EngineFit:
    """One condition's posterior from its designs: the emulator of the last refinement
    round of ``local_table`` (:func:`local_design`; the global emulator when it is
    empty), its error measured on that round's held-out rows, the posterior on the
    region of that round's design (:func:`design_region`; stream key ``key + 3 rounds``,
    or ``key`` without refinement) and the predictive check. The check table holds each
    round's error and, as round 0, the global emulator's at the first round's held-out
    points (to compare with ``settings.global_error``)."""
    bounds, seed, fixed = settings.bounds(), settings.seed, dict(fixed or {})
    cov = cond.covariance(settings.covariance)
    checks: list[pd.DataFrame] = []
    region, scale = None, 0.0
    if local_table is None or local_table.empty:
        em, err, _ = build_emulator(global_table, bounds, None, degree=settings.degree)
        post_key, n_new, scale = key, 0, settings.global_error
    else:
        rounds = int(local_table["round"].max())
        first = local_table[local_table["round"] == 1]
        _, _, check = build_emulator(global_table, bounds, first[first["role"] == "check"],
                                     degree=settings.degree)
        check.insert(0, "round", 0)
        check.insert(1, "stat", list(ENGINE_STATS))
        checks.append(check)
        for r in range(1, rounds + 1):
            t = local_table[local_table["round"] == r]
            em, err, check = build_emulator(t[t["role"] == "train"], bounds,
                                            t[t["role"] == "check"],
                                            degree=settings.local_degree)
            check.insert(0, "round", r)
            check.insert(1, "stat", list(ENGINE_STATS))
            checks.append(check)
        last = local_table[local_table["round"] == rounds]
        region = design_region(last[last["role"] == "train"], free)
        post_key, n_new = key + 3 * rounds, len(local_table)
    post = sample_posterior(_problem(em, err, cond, bounds, cov, free, fixed, region, scale,
                                     linear=settings.linear_prior(free)),
                            key=post_key, **_sampler(settings))
    draws = post.samples[seed_streams.generator(seed, "posterior", key).choice(
        post.samples.shape[0], size=min(400, post.samples.shape[0]), replace=False)]
    p = predictive_check(em, full_log_params(draws, post.names, fixed), cond, err, covariance=cov)
    check = pd.concat(checks, ignore_index=True) if checks else pd.DataFrame()
    return EngineFit(cond.label, post, _summary(post, ci, fixed), check, p, cov, n_new,
                     em, err, fixed, region, predictive_p_emulator=p)


def fit_condition_engine(cond: ConditionStats, global_table: pd.DataFrame,
                         simulate: Simulator, settings: EngineSettings, *, key: int,
                         ci: float = 0.95, free: Sequence[str] = ENGINE_PARAMS,
                         fixed: Mapping[str, float] | None = None,
                         predictive_draws: int = 0) -> EngineFit:
    """One condition through the engine: :func:`local_design`, then
    :func:`fit_from_design` (see the module docstring) and, with ``predictive_draws``,
    the simulated predictive check (:func:`simulated_checks`). ``global_table`` is the
    simulated global design (:func:`simulate_design`) over the prior box
    ``settings.bounds()``; ``simulate`` simulates further design points; ``free`` names
    the fitted parameters, ``fixed`` the values of the others."""
    local = local_design(cond, global_table, simulate, settings, key=key, free=free,
                         fixed=fixed)
    fit = fit_from_design(cond, global_table, local, settings, key=key, ci=ci, free=free,
                          fixed=fixed)
    return simulated_checks([(fit, cond, key)], simulate, n_draws=predictive_draws,
                            seed=settings.seed)[0]


def subject_fits(fit: EngineFit, cond: ConditionStats, *, ci: float = 0.95,
                 points: int = 241) -> pd.DataFrame:
    """Each subject's A, the other parameters at the condition's posterior median.

    One subject's statistics have the likelihood of one series (``covariance="model"``:
    the emulator's covariance at the subject's length plus its error), evaluated on
    ``points`` values of log A over the prior's range; the posterior (the condition's
    prior in A) is integrated on that grid. Returns per subject (in ``cond``'s order): A
    (the median), A_low, A_high (central ``ci`` interval) and ``at_boundary`` ("lower" or
    "upper" when the likelihood does not exclude that end of the prior, as
    :meth:`Posterior.summary` rules: the interval then runs to it, only a bound).
    """
    post = fit.posterior
    med = {p: float(np.exp(np.median(post.samples[:, j]))) for j, p in enumerate(post.names)}
    values = {**fit.fixed, **med}
    j = post.names.index("A")
    grid = np.linspace(post.lo[j], post.hi[j], points)
    phi = np.tile(np.log([values[p] for p in ENGINE_PARAMS]), (points, 1))
    phi[:, ENGINE_PARAMS.index("A")] = grid
    if fit.region is not None:
        inside = fit.region.contains(phi[:, [ENGINE_PARAMS.index(p) for p in post.names]])
        if inside.any():
            first, last = np.flatnonzero(inside)[[0, -1]]
            grid, phi = grid[first:last + 1], phi[first:last + 1]
    # the condition's prior in A (uniform in A, or in log A) on the log-A grid
    prior = (np.exp(grid - grid[-1]) if post.linear and post.linear[j]
             else np.ones(len(grid)))
    rows = []
    for i in range(cond.n):
        one = condition_stats(f"{cond.label}/{i}", cond.y[i:i + 1], cond.lengths[i:i + 1],
                              cond.f0)
        ll = condition_loglik(fit.emulator, phi, one, fit.error, covariance="model")
        like = np.exp(ll - ll.max()) if np.isfinite(ll).any() else np.ones(len(grid))
        like = np.where(np.isfinite(like), like, 0.0)
        w = like * prior
        cdf = np.cumsum(w) / w.sum()
        lo, med_, hi = np.interp([(1 - ci) / 2, 0.5, (1 + ci) / 2], cdf, grid)
        # an end the likelihood does not exclude (Posterior.summary's rule): a bound
        open_lo, open_hi = (bool(like[0] >= EDGE_RATIO * like.max()),
                            bool(like[-1] >= EDGE_RATIO * like.max()))
        lo, hi = (grid[0] if open_lo else lo), (grid[-1] if open_hi else hi)
        edge = "lower" if open_lo else "upper" if open_hi else ""
        rows.append({"A": np.exp(med_), "A_low": np.exp(lo), "A_high": np.exp(hi),
                     "at_boundary": edge})
    return pd.DataFrame(rows)


#: The statistics a condition's observed table must hold for the engine (sigma and cv
#: enter as logs: :func:`~gaitfractal.fit._emulator.stat_vector`).
OBSERVED_STATS = ("h0", "sigma", "cv", "alpha")
#: The observed statistics in the order of :data:`ENGINE_STATS`.
OBSERVED_STATS_ORDER = ("h0", "sigma", "alpha", "cv")


def engine_conditions(observed: pd.DataFrame, *, by: Sequence[str] = DEFAULT_BY,
                      base: SCPGParams | None = None
                      ) -> list[tuple[ConditionData, ConditionStats]]:
    """The observed table (one row per subject and condition) split by condition
    (:func:`~gaitfractal.fit.split_conditions`, the model's fixed parameters ``base``),
    each with the engine's :class:`ConditionStats`: the subjects' statistic vectors, raw
    lengths, f0."""
    conds = split_conditions(observed, OBSERVED_STATS, base or SCPGParams(), 1, by=by)
    out = []
    for c in conds:
        g = c.observed
        y = np.vstack([stat_vector(r) for r in g[list(OBSERVED_STATS)].to_dict("records")])
        lengths = g["n_raw" if "n_raw" in g.columns else "n_strides"].to_numpy(float)
        out.append((c, condition_stats(c.label, y, lengths, c.f0)))
    return out


def fixed_values(cdata: ConditionData) -> dict[str, float]:
    """The model settings' value of every parameter at a condition's pace (the values of
    the parameters a fit holds fixed): A, gamma, C, and r0 = r0n [1 + B (f0 - f0n)^2]."""
    p = cdata.params
    return {"A": float(p.A), "gamma": float(p.gamma), "r0": float(p.r0), "C": float(p.C)}


def _condition_key(i: int) -> int:
    return CONDITION_KEYS * (i + 1)


def _fixed(cdata: ConditionData, free: Sequence[str]) -> dict[str, float]:
    return {k: v for k, v in fixed_values(cdata).items() if k not in free}


def local_designs(observed: pd.DataFrame, design: pd.DataFrame, settings: EngineSettings,
                  simulate: Simulator, *, by: Sequence[str] = DEFAULT_BY,
                  free: Sequence[str] = ENGINE_PARAMS, base: SCPGParams | None = None,
                  n_jobs: int = 1, log: Callable[[str], None] | None = None) -> pd.DataFrame:
    """Every condition's refinement design (:func:`refinement_designs`: the first
    posteriors in ``n_jobs`` workers, each round of all conditions in one simulation
    call), one table with a ``condition`` column; condition i keys its streams from
    :data:`CONDITION_KEYS` (i + 1)."""
    conds = engine_conditions(observed, by=by, base=base)
    tasks = [(cond, _condition_key(i), _fixed(cdata, free))
             for i, (cdata, cond) in enumerate(conds)]
    tables = refinement_designs(tasks, design, simulate, settings, free=free, n_jobs=n_jobs)
    out = []
    for (cdata, _), t in zip(conds, tables, strict=True):
        if log is not None:
            log(f"{cdata.label}: {len(t)} refinement series")
        out.append(t.assign(condition=cdata.label) if len(t) else t)
    table = pd.concat(out, ignore_index=True) if out else pd.DataFrame()
    if table.empty:
        return pd.DataFrame(columns=["condition", "round", "role", "point"])
    return table[["condition", *[c for c in table.columns if c != "condition"]]]


def fit_data_engine(observed: pd.DataFrame, design: pd.DataFrame, local: pd.DataFrame,
                    settings: EngineSettings, *, by: Sequence[str] = DEFAULT_BY,
                    free: Sequence[str] = ENGINE_PARAMS, base: SCPGParams | None = None,
                    ci: float = 0.95, subjects: bool = True,
                    simulate: Simulator | None = None, predictive_draws: int = 0,
                    log: Callable[[str], None] | None = None
                    ) -> list[tuple[ConditionData, EngineFit, pd.DataFrame]]:
    """Every condition of ``observed`` fitted from its designs (:func:`fit_from_design`),
    with each subject's A (:func:`subject_fits`; an empty table when not ``subjects``)
    and, given ``simulate`` and ``predictive_draws``, the predictive check simulated at
    that many posterior draws (:func:`simulated_checks`, every condition in one call).

    ``design`` is the simulated global design (``settings.bounds()``), ``local`` the
    conditions' refinement designs (:func:`local_designs`, the same settings, data and
    ``free``).
    """
    conds = engine_conditions(observed, by=by, base=base)
    fits = []
    for i, (cdata, cond) in enumerate(conds):
        mine = (local[local["condition"] == cdata.label].drop(columns="condition")
                if len(local) else pd.DataFrame())
        if settings.rounds and mine.empty:
            raise ValueError(f"no refinement design for condition {cdata.label}; rerun the "
                             "engine's local design (delete results/<database>/engine/).")
        fits.append(fit_from_design(cond, design, mine, settings, key=_condition_key(i),
                                    ci=ci, free=free, fixed=_fixed(cdata, free)))
    if simulate is not None:
        fits = simulated_checks([(fit, cond, _condition_key(i)) for i, (fit, (_, cond))
                                 in enumerate(zip(fits, conds, strict=True))],
                                simulate, n_draws=predictive_draws, seed=settings.seed)
    out = []
    for fit, (cdata, cond) in zip(fits, conds, strict=True):
        subj = subject_fits(fit, cond, ci=ci) if subjects else pd.DataFrame()
        if len(subj):
            subj.insert(0, "subject", cdata.observed["subject"].to_numpy())
        if log is not None:
            s = fit.summary.set_index("param")
            log(f"{cond.label}: " + ", ".join(
                f"{p} {s.loc[p, 'median']:.3g} [{s.loc[p, 'low']:.3g}, {s.loc[p, 'high']:.3g}]"
                for p in s.index if not s.loc[p, "fixed"])
                + f"; predictive p {fit.predictive_p:.2f} ({fit.predictive})")
        out.append((cdata, fit, subj))
    return out
