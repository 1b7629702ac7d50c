"""The shared fit: one joint likelihood over every condition of the paper's pace design,
with gamma, r0n, B and C common and A per condition (docs/method.md §4.3).

A condition c at pace f0_c has the chain range of the paper's law,
``r0_c = r0n [1 + B (f0_c - f0n)^2]``, and its statistics' likelihood is the engine's
(:func:`~gaitfractal.fit._posterior.condition_loglik`) on that condition's own emulator
(the refinement round's, :func:`condition_emulator`) at ``(A_c, gamma, r0_c, C)``; the
joint log likelihood is the sum over conditions (the subjects' conditions are
different walks, and each condition's mean carries its subjects' own covariance). The
prior is uniform in log gamma, log r0n, log C, log A_c (the engine's box) and in B on
[0, ``B_max``]; a point whose r0_c leaves the design's r0 box has density 0 (the
emulators are not extrapolated). The posterior is sampled with the engine's sampler, its
walkers started around the per-condition fits' medians.

Examples
--------
>>> round(shared_r0(25.0, 50.0, 0.7, 0.9), 2)
75.0
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field, replace

import numpy as np
import pandas as pd
from numpy.typing import NDArray

from gaitfractal import rng as seed_streams
from gaitfractal.conditions import walk_name
from gaitfractal.fit._design import ConditionData
from gaitfractal.fit._emulator import Emulator, emulator_inputs, stat_columns
from gaitfractal.fit._engine import (
    Region,
    Simulator,
    build_emulator,
    design_region,
    engine_conditions,
    fit_data_engine,
    posterior_points,
)
from gaitfractal.fit._posterior import (
    ConditionStats,
    Posterior,
    Problem,
    condition_loglik,
    emulator_error,
    sample_posterior,
)
from gaitfractal.fit._predictive import cohort_points, predictive_check, simulated_p_values
from gaitfractal.model import SCPGParams
from gaitfractal.settings import EngineSettings
from gaitfractal.vocabulary import ENGINE_PARAMS, ENGINE_STATS, SHARED_PARAMS

__all__ = ["SharedFit", "condition_emulator", "condition_medians", "first_shared_fit",
           "fit_shared", "join_refinement", "refinement_chunk", "refinement_table",
           "shared_conditions", "shared_emulators", "shared_n_free", "shared_points",
           "shared_r0", "shared_refinement", "shared_simulated_check", "shared_start",
           "shared_tables"]


def shared_r0(r0n: NDArray | float, B: NDArray | float, f0: float, f0n: float
              ) -> NDArray | float:
    """The chain range at pace ``f0``: ``r0n [1 + B (f0 - f0n)^2]`` (the paper's law)."""
    return r0n * (1.0 + B * (f0 - f0n) ** 2)


def condition_emulator(local: pd.DataFrame, global_table: pd.DataFrame,
                       settings: EngineSettings) -> tuple[Emulator, NDArray]:
    """A condition's emulator and its measured error: the last refinement round's local
    emulator of its design rows ``local`` (:func:`~gaitfractal.fit.local_design`), or the
    global emulator (error zero) without refinement."""
    bounds = settings.bounds()
    if local is None or local.empty:
        em, err, _ = build_emulator(global_table, bounds, None, degree=settings.degree)
        return em, err
    t = local[local["round"] == local["round"].max()]
    em, err, _ = build_emulator(t[t["role"] == "train"], bounds, t[t["role"] == "check"],
                                degree=settings.local_degree)
    return em, err


@dataclass(frozen=True, eq=False)
class SharedFit:
    """The joint posterior of the shared fit.

    Attributes
    ----------
    posterior : Posterior
        Draws of (log gamma, log r0n, B, log C, log A of each condition).
    conditions : tuple of str
        The conditions' labels, in the order of the A's.
    f0 : tuple of float
        Their paces.
    f0n : float
        The normal pace of the r0 law.
    summary : DataFrame
        Per parameter (the shared ones, r0n / C, then A per condition): median, interval,
        sd_over_prior, prior_only.
    predictive_p : dict
        Per condition, the posterior predictive p-value at the joint posterior's draws:
        simulated (:func:`shared_simulated_check`) when ``predictive`` says so, else the
        emulator's.
    covariance : dict
        Per condition, the likelihood's covariance ("data" or "model").
    predictive_p_emulator : dict
        Per condition, the emulator's predictive p-value.
    predictive : str
        "simulated" or "emulator": where ``predictive_p`` comes from.
    """

    posterior: Posterior
    conditions: tuple[str, ...]
    f0: tuple[float, ...]
    f0n: float
    summary: pd.DataFrame
    predictive_p: dict[str, float]
    covariance: dict[str, str]
    predictive_p_emulator: dict[str, float] = field(default_factory=dict)
    predictive: str = "emulator"

    def start(self) -> dict[str, float]:
        """The posterior's medians as start values of another shared fit (the names and
        scales :func:`fit_shared` takes)."""
        return read_first_fit(first_fit_table(self))[0]

    def condition_phi(self, samples: NDArray, i: int) -> NDArray:
        """Rows of log (A, gamma, r0, C) of condition ``i`` from joint draws."""
        return _phi(samples, i, self.f0[i], self.f0n)


def _phi(theta: NDArray, i: int, f0: float, f0n: float) -> NDArray:
    log_gamma, log_r0n, B, log_C = theta[:, 0], theta[:, 1], theta[:, 2], theta[:, 3]
    r0 = shared_r0(np.exp(log_r0n), B, f0, f0n)
    return np.column_stack([theta[:, 4 + i], log_gamma, np.log(r0), log_C])


def _names(labels: Sequence[str]) -> tuple[str, ...]:
    return (*SHARED_PARAMS, *(f"A[{c}]" for c in labels))


def shared_problem(conds: Sequence[ConditionStats],
                   emulators: Sequence[tuple[Emulator, NDArray]], settings: EngineSettings, *,
                   f0n: float, B_max: float = 200.0,
                   regions: Sequence[Region | None] | None = None,
                   candidates: NDArray | None = None, n_free: float | None = None) -> Problem:
    """The shared fit's :class:`~gaitfractal.fit.Problem` (box, prior, joint log
    likelihood) over (log gamma, log r0n, B, log C, log A_c); see :func:`fit_shared`,
    which samples it, for the arguments."""
    if len(conds) != len(emulators) or not conds:
        raise ValueError("need one emulator per condition, and at least one condition.")
    b = settings.bounds()
    names = _names([c.label for c in conds])
    lo = np.array([np.log(b["gamma"][0]), np.log(b["r0"][0]), 0.0, np.log(b["C"][0]),
                   *[np.log(b["A"][0])] * len(conds)])
    hi = np.array([np.log(b["gamma"][1]), np.log(b["r0"][1]), float(B_max), np.log(b["C"][1]),
                   *[np.log(b["A"][1])] * len(conds)])
    r0_lo, r0_hi = np.log(b["r0"][0]), np.log(b["r0"][1])
    covs = [c.covariance(settings.covariance) for c in conds]
    n_free = shared_n_free(len(conds)) if n_free is None else float(n_free)
    regions = list(regions) if regions is not None else [None] * len(conds)

    def loglik(theta: NDArray) -> NDArray:
        total = np.zeros(theta.shape[0])
        for i, (cond, (em, err), cov, region) in enumerate(
                zip(conds, emulators, covs, regions, strict=True)):
            phi = _phi(theta, i, cond.f0, f0n)
            inside = (phi[:, 2] >= r0_lo) & (phi[:, 2] <= r0_hi)
            if region is not None:
                inside &= region.contains(phi)
            ll = np.full(theta.shape[0], -np.inf)
            if inside.any():
                ll[inside] = condition_loglik(em, phi[inside], cond, err, covariance=cov,
                                              n_free=n_free)
            total += ll
        return total

    # A_c's prior as a condition's (engine_A_prior); the shared ones log-uniform, B uniform
    linear = (False,) * len(SHARED_PARAMS) + settings.linear_prior(("A",)) * len(conds)
    return Problem(names, lo, hi, loglik, candidates, linear)


def fit_shared(conds: Sequence[ConditionStats], emulators: Sequence[tuple[Emulator, NDArray]],
               settings: EngineSettings, *, f0n: float, start: Mapping[str, float],
               B_max: float = 200.0, ci: float = 0.95, key: int = 0,
               regions: Sequence[Region | None] | None = None,
               candidates: NDArray | None = None, n_free: float | None = None) -> SharedFit:
    """The joint posterior of (gamma, r0n, B, C, A_c) over the conditions ``conds``.

    Parameters
    ----------
    conds : sequence of ConditionStats
    emulators : sequence of (Emulator, error)
        Each condition's (:func:`condition_emulator`).
    settings : EngineSettings
        The prior box (``bounds()``), the sampler and the covariance choice.
    f0n : float
        The normal pace of the r0 law.
    start : mapping
        Start values: gamma, r0n, B, C and ``A[<label>]`` per condition (e.g. the
        per-condition fits' medians).
    B_max : float
        B's prior is uniform on [0, B_max].
    ci : float
    key : int
        Stream key of the sampler.
    regions : sequence of Region or None, optional
        Per condition, where its emulator was trained (:func:`shared_emulators`): a point
        whose (A_c, gamma, r0_c, C) leaves it has density 0. None: no restriction beyond
        the r0 box (emulators refined around each condition's own posterior, whose
        regions the common parameters need not share).
    candidates : ndarray, optional
        Rows of the sampled parameters (log scale, B linear; e.g. an earlier shared
        posterior's draws) the sampler's start considers when ``start`` has no finite
        density.
    n_free : float, optional
        The t kernel's ``n_free`` per condition (default :func:`shared_n_free`).
    """
    problem = shared_problem(conds, emulators, settings, f0n=f0n, B_max=B_max,
                             regions=regions, candidates=candidates, n_free=n_free)
    covs = [c.covariance(settings.covariance) for c in conds]
    centre = np.array([np.log(start["gamma"]), np.log(start["r0n"]), float(start["B"]),
                       np.log(start["C"]), *[np.log(start[f"A[{c.label}]"]) for c in conds]])
    post = sample_posterior(problem, n_walkers=max(settings.walkers, 2 * len(problem.names) + 2),
                            n_steps=settings.steps, burn=settings.burn, seed=settings.seed,
                            key=key, start=np.clip(centre, problem.lo, problem.hi))
    gen = seed_streams.generator(settings.seed, "posterior", key + 1)
    draws = post.samples[gen.choice(post.samples.shape[0],
                                    size=min(400, post.samples.shape[0]), replace=False)]
    p = {c.label: predictive_check(em, _phi(draws, i, c.f0, f0n), c, err, covariance=cov)
         for i, (c, (em, err), cov) in enumerate(zip(conds, emulators, covs, strict=True))}
    return SharedFit(post, tuple(c.label for c in conds), tuple(c.f0 for c in conds),
                     float(f0n), _shared_summary(post, ci), p,
                     {c.label: v for c, v in zip(conds, covs, strict=True)}, dict(p))


def shared_simulated_check(fit: SharedFit, conds: Sequence[ConditionStats],
                           simulate: Simulator, *, n_draws: int, seed: int, key: int
                           ) -> SharedFit:
    """``fit`` with each condition's predictive p-value simulated at ``n_draws`` joint
    posterior draws (the same draws for every condition; a replicated cohort of the
    condition's subjects per draw, :func:`~gaitfractal.fit._engine.cohort_points`, stream
    "predictive" keyed by ``key``, condition i by ``key + 1 + i``; every series in one
    call of ``simulate``). A condition whose check has too few complete cohorts keeps
    the emulator's p (and ``predictive`` stays "emulator" unless every one is
    simulated). ``n_draws`` = 0: ``fit`` as it is."""
    if n_draws <= 0:
        return fit
    samples = fit.posterior.samples
    gen = seed_streams.generator(seed, "predictive", key)
    pick = np.sort(gen.choice(samples.shape[0], size=min(n_draws, samples.shape[0]),
                              replace=False))
    tasks = [(cohort_points(fit.condition_phi(samples[pick], i), cond, seed=seed,
                            key=key + 1 + i), cond, fit.covariance[cond.label])
             for i, cond in enumerate(conds)]
    ps = simulated_p_values(tasks, simulate)
    p = {c.label: (q if np.isfinite(q) else fit.predictive_p[c.label])
         for c, q in zip(conds, ps, strict=True)}
    every = all(np.isfinite(q) for q in ps)
    return replace(fit, predictive_p=p, predictive_p_emulator=dict(fit.predictive_p_emulator
                                                                   or fit.predictive_p),
                   predictive="simulated" if every else "emulator")


def shared_n_free(n_conditions: int, n_shared: int = len(SHARED_PARAMS)) -> float:
    """The dimensions of a condition's mean that the shared fit's parameters move, on
    average: its own A and its share of the ``n_shared`` common parameters,
    ``(n_conditions + n_shared) / n_conditions`` (the t kernel's ``n_free``,
    :func:`~gaitfractal.fit._posterior.condition_loglik`; docs/method.md §4.3).

    >>> round(shared_n_free(6), 3)
    1.667
    """
    return (n_conditions + n_shared) / n_conditions


def shared_points(fit: SharedFit, conds: Sequence[ConditionStats], settings: EngineSettings,
                  *, key: int) -> pd.DataFrame:
    """Each condition's refinement design around the shared posterior ``fit``, to simulate.

    A condition's points are drawn from the joint draws' (A_c, gamma, r0_c, C)
    (:meth:`SharedFit.condition_phi`) as the per-condition refinement draws them
    (:func:`~gaitfractal.fit.posterior_points`: ``local_points`` spread ``spread``
    times the posterior's covariance, and ``check_points`` x ``check_replicates``
    held-out series at posterior draws). Returns the points with ``condition``, ``role``
    and ``point``; :func:`refinement_table` simulates them. Stream keys ``key + 2 i`` and
    ``key + 2 i + 1``.
    """
    b = settings.bounds()
    lo = np.log([b[p][0] for p in ENGINE_PARAMS])
    hi = np.log([b[p][1] for p in ENGINE_PARAMS])
    batch = []
    for i, cond in enumerate(conds):
        phi = np.clip(fit.condition_phi(fit.posterior.samples, i), lo, hi)
        post = Posterior(tuple(ENGINE_PARAMS), phi, lo, hi)
        new = posterior_points(post, cond, settings.local_points, spread=settings.spread,
                               seed=settings.seed, key=key + 2 * i)
        held = posterior_points(post, cond, settings.check_points, spread=1.0,
                                seed=settings.seed, key=key + 2 * i + 1,
                                replicates=settings.check_replicates)
        batch += [new.assign(point=-1, condition=cond.label, role="train"),
                  held.assign(condition=cond.label, role="check")]
    return pd.concat(batch, ignore_index=True)


def refinement_table(points: pd.DataFrame, simulate: Simulator) -> pd.DataFrame:
    """The series of :func:`shared_points` simulated (every condition's in one call of
    ``simulate``): the rows with ``condition``, ``round`` (1), ``role`` and ``point``, as
    ``local.tsv``."""
    lead = points[["condition", "role", "point"]].reset_index(drop=True)
    done = simulate(points.drop(columns=["condition", "role", "point"]))
    table = pd.concat([lead, done.reset_index(drop=True)], axis=1).assign(round=1)
    table["point"] = table["point"].astype(int)
    front = ["condition", "round", "role", "point"]
    return table[front + [c for c in table.columns if c not in front]]


def refinement_chunk(points: pd.DataFrame, simulate: Simulator, chunk: int,
                     jobs: int) -> pd.DataFrame:
    """Chunk ``chunk`` of ``jobs`` of :func:`refinement_table`: rows ``chunk``,
    ``chunk + jobs``, ... of ``points`` simulated (interleaved, so that every chunk holds
    long and short series of every condition alike). :func:`join_refinement` of the
    ``jobs`` chunks is :func:`refinement_table` of ``points``."""
    if not 0 <= chunk < jobs:
        raise ValueError(f"chunk must be in [0, {jobs}), got {chunk}")
    return refinement_table(points.iloc[chunk::jobs], simulate)


def join_refinement(chunks: Sequence[pd.DataFrame]) -> pd.DataFrame:
    """The chunks of :func:`refinement_chunk` (chunk 0, 1, ..., jobs - 1) as one table in
    the order of the points.

    Examples
    --------
    >>> t = pd.DataFrame({"point": range(7)})
    >>> join_refinement([t.iloc[k::3] for k in range(3)])["point"].tolist()
    [0, 1, 2, 3, 4, 5, 6]
    """
    jobs, n = len(chunks), sum(len(c) for c in chunks)
    for k, c in enumerate(chunks):
        if len(c) != len(range(k, n, jobs)):
            raise ValueError(f"chunk {k} of {jobs} has {len(c)} rows, not "
                             f"{len(range(k, n, jobs))} of {n}: the chunks were split "
                             "differently; delete them and rerun.")
    full = [c for c in chunks if len(c)]
    if not full:
        return chunks[0].iloc[:0] if chunks else pd.DataFrame()
    order = np.argsort(np.concatenate([np.arange(k, n, jobs) for k, c in enumerate(chunks)
                                       if len(c)]), kind="stable")
    return pd.concat(full, ignore_index=True).iloc[order].reset_index(drop=True)


def shared_refinement(fit: SharedFit, conds: Sequence[ConditionStats], simulate: Simulator,
                      settings: EngineSettings, *, key: int) -> pd.DataFrame:
    """Each condition's refinement design around the shared posterior ``fit``, simulated:
    :func:`refinement_table` of :func:`shared_points` (the workflow draws the points in
    one job and simulates them in ``fit_shared_jobs`` chunks, :func:`refinement_chunk`,
    joined by :func:`join_refinement`)."""
    return refinement_table(shared_points(fit, conds, settings, key=key), simulate)


def shared_emulators(conds: Sequence[ConditionStats], refinement: pd.DataFrame,
                     design: pd.DataFrame, settings: EngineSettings, *,
                     before: Sequence[tuple[Emulator, NDArray]] | None = None
                     ) -> tuple[list[tuple[Emulator, NDArray]], list[Region], pd.DataFrame]:
    """Each condition's emulator of the shared refinement (:func:`shared_refinement`),
    its measured error, its region (:func:`~gaitfractal.fit.design_region`), and a check
    table: per condition and statistic the error in one-series SDs at the held-out
    points (round 1), and, given ``before`` (the emulators the first shared posterior
    used), theirs at the same points (round 0)."""
    ems, regions, checks = [], [], []
    for i, cond in enumerate(conds):
        t = refinement[refinement["condition"] == cond.label]
        if t.empty:
            raise ValueError(f"no shared refinement design for condition {cond.label}; "
                             "delete results/<database>/engine/shared_local.tsv and rerun.")
        train, held = t[t["role"] == "train"], t[t["role"] == "check"]
        em, err, check = build_emulator(train, settings.bounds(), held,
                                        degree=settings.local_degree)
        ems.append((em, err))
        regions.append(design_region(train, ENGINE_PARAMS))
        parts = [check.assign(round=1)]
        if before is not None:
            ok = held["ok"].to_numpy(bool)
            _, old = emulator_error(before[i][0], emulator_inputs(held)[ok],
                                    stat_columns(held)[ok], held["point"].to_numpy()[ok])
            parts.insert(0, old.assign(round=0))
        for part in parts:
            part.insert(0, "condition", cond.label)
            part.insert(1, "stat", list(ENGINE_STATS))
        checks += parts
    table = pd.concat(checks, ignore_index=True)
    return ems, regions, table[["condition", "round", *[c for c in table.columns
                                                       if c not in ("condition", "round")]]]


def _shared_summary(post: Posterior, ci: float) -> pd.DataFrame:
    s = post.summary(ci)
    ratio = post.samples[:, 1] - post.samples[:, 3]  # log r0n - log C
    q = np.quantile(ratio, [0.5, (1 - ci) / 2, (1 + ci) / 2])
    sd = ratio.std() / np.sqrt(((post.hi[1] - post.lo[1]) ** 2
                                + (post.hi[3] - post.lo[3]) ** 2) / 12.0)
    ratio_row = pd.DataFrame([{"param": "r0n/C", "median": q[0], "low": q[1], "high": q[2],
                               "sd_over_prior": sd, "prior_only": bool(sd > 0.7),
                               "prior_edge": False}])
    s = pd.concat([s.iloc[:4], ratio_row, s.iloc[4:]], ignore_index=True)
    log_scale = s["param"] != "B"
    for col in ("median", "low", "high"):
        s.loc[log_scale, col] = np.exp(s.loc[log_scale, col])
    return s


def shared_start(fits: pd.DataFrame, labels: Sequence[str], *, f0n: float, B: float,
                 r0_max: float = np.inf) -> dict[str, float]:
    """Start values of the shared fit from a per-condition fit table
    (``fit_parameters.tsv``): gamma and C the geometric means of the conditions' medians,
    r0n the median r0 of the condition nearest f0n, B as given but no larger than keeps
    every condition's r0 below ``r0_max``, A per condition."""
    t = fits.set_index("condition")
    near = (t["f0"] - f0n).abs().idxmin()
    r0n = float(t.loc[near, "r0"])
    widest = float(((t.loc[list(labels), "f0"] - f0n) ** 2).max())
    if widest > 0 and np.isfinite(r0_max):
        B = min(float(B), 0.9 * (r0_max / r0n - 1.0) / widest)
    return {"gamma": float(np.exp(np.log(t["gamma"]).mean())),
            "C": float(np.exp(np.log(t["C"]).mean())),
            "r0n": r0n, "B": max(float(B), 0.0),
            **{f"A[{c}]": float(t.loc[c, "A"]) for c in labels}}


def shared_tables(fit: SharedFit, truth: pd.DataFrame | None = None, *,
                  n_draws: int = 2000, seed: int = 0) -> tuple[pd.DataFrame, pd.DataFrame]:
    """The shared fit's parameter table and up to ``n_draws`` of its posterior draws.

    The table has one row per parameter (gamma, r0n, B, C, r0n/C, then A per condition,
    with ``condition``): median, low, high, sd_over_prior, prior_only, the condition's
    predictive p and covariance on its A row, the sampler's diagnostics on every row, and
    ``truth`` where a synthetic cohort's truth (``truth.tsv``) gives it (a condition's A:
    its subjects' geometric mean, the per-condition fit's truth).
    """
    s = fit.summary.copy()
    s.insert(1, "condition", "")
    is_A = s["param"].str.startswith("A[")
    s.loc[is_A, "condition"] = s.loc[is_A, "param"].str.slice(2, -1)
    s.loc[is_A, "param"] = "A"
    s["predictive_p"] = s["condition"].map(fit.predictive_p)
    s["predictive"] = np.where(s["condition"] != "", fit.predictive, "")
    s["predictive_p_emulator"] = s["condition"].map(fit.predictive_p_emulator)
    s["covariance"] = s["condition"].map(fit.covariance).fillna("")
    for k, v in fit.posterior.diagnostics.items():
        s[k] = v
    if truth is not None and len(truth):
        first = truth.iloc[0]
        true = {p: float(first[p]) for p in SHARED_PARAMS if p in truth.columns}
        if {"r0n", "C"} <= set(true):
            true["r0n/C"] = true["r0n"] / true["C"]
        s["truth"] = [true.get(p, np.nan) for p in s["param"]]
        if "A" in truth.columns and ({"pace", "metronome"} <= set(truth.columns)
                                     or "condition" in truth.columns):
            # a condition's A: its subjects' geometric mean, as the per-condition fit's
            label = (truth["condition"].tolist() if "condition" in truth.columns else
                     [f"{r.pace}-{walk_name(bool(r.metronome))}" for r in truth.itertuples()])
            a = truth.assign(condition=label).groupby("condition")["A"].agg(
                lambda v: float(np.exp(np.log(v).mean())))
            s.loc[is_A, "truth"] = s.loc[is_A, "condition"].map(a).to_numpy()
    gen = seed_streams.generator(seed, "posterior", 2000)
    samples = fit.posterior.samples
    pick = np.sort(gen.choice(samples.shape[0], size=min(n_draws, samples.shape[0]),
                              replace=False))
    d = samples[pick].copy()
    draws = pd.DataFrame(d, columns=list(fit.posterior.names))
    for col in draws.columns:
        if col != "B":
            draws[col] = np.exp(draws[col])
    draws["r0n/C"] = draws["r0n"] / draws["C"]
    return s, draws


def shared_conditions(observed: pd.DataFrame, local: pd.DataFrame, design: pd.DataFrame,
                      settings: EngineSettings, *, base: SCPGParams
                      ) -> list[tuple[ConditionData, ConditionStats, tuple[Emulator, NDArray]]]:
    """Every condition of the paper's pace design with its emulator (from ``local``)."""
    out = []
    for cdata, cond in engine_conditions(observed, base=base):
        mine = (local[local["condition"] == cdata.label] if len(local) else pd.DataFrame())
        out.append((cdata, cond, condition_emulator(mine, design, settings)))
    return out


def first_shared_fit(observed: pd.DataFrame, local: pd.DataFrame, design: pd.DataFrame,
                     fits: pd.DataFrame, settings: EngineSettings, *, base: SCPGParams,
                     B_max: float, ci: float = 0.95, key: int = 10_000
                     ) -> tuple[list[tuple[ConditionData, ConditionStats,
                                           tuple[Emulator, NDArray]]],
                                dict[str, float], SharedFit]:
    """The shared fit on the conditions' own emulators (:func:`shared_conditions`),
    started at the per-condition fits' medians (``fits``, :func:`shared_start`): the
    posterior the shared refinement (:func:`shared_refinement`) is drawn around.
    Returns the conditions, the start values and the fit."""
    conds = shared_conditions(observed, local, design, settings, base=base)
    labels = [c.label for c, _, _ in conds]
    start = shared_start(fits, labels, f0n=base.f0n, B=min(base.B, B_max / 2),
                         r0_max=settings.r0_max)
    fit = fit_shared([s for _, s, _ in conds], [e for _, _, e in conds], settings,
                     f0n=base.f0n, start=start, B_max=B_max, ci=ci, key=key)
    return conds, start, fit


#: Every this-many-th draw of the first shared posterior is a start candidate of the next.
CANDIDATE_THIN = 25


def first_fit_table(fit: SharedFit) -> pd.DataFrame:
    """What the reported shared fit needs of the first one (:func:`first_shared_fit`), so
    that it is not sampled twice: the medians (row ``start``) and every
    :data:`CANDIDATE_THIN`-th draw (rows ``draw``), on the sampled scale (logs; B
    linear). Write it with a round-tripping float format (``%.17g``).

    Examples
    --------
    >>> post = Posterior(("gamma", "B"), np.log([[0.02, 1.0], [0.03, 1.0]]) * [1, 0] + [0, 50],
    ...                  np.zeros(2), np.ones(2))
    >>> fit = SharedFit(post, (), (), 1.0, pd.DataFrame(), {}, {})
    >>> start, candidates = read_first_fit(first_fit_table(fit))
    >>> round(start["gamma"], 6), start["B"], candidates.shape
    (0.024495, 50.0, (1, 2))
    """
    samples = fit.posterior.samples
    rows = np.vstack([np.median(samples, axis=0), samples[::CANDIDATE_THIN]])
    table = pd.DataFrame(rows, columns=list(fit.posterior.names))
    table.insert(0, "row", ["start"] + ["draw"] * (rows.shape[0] - 1))
    return table


def read_first_fit(table: pd.DataFrame) -> tuple[dict[str, float], NDArray[np.float64]]:
    """The start values (the names and scales :func:`fit_shared` takes) and the candidate
    draws of a :func:`first_fit_table`."""
    names = [c for c in table.columns if c != "row"]
    start_rows = table[table["row"] == "start"]
    if len(start_rows) != 1 or not names:
        raise ValueError("the first shared fit's table needs one 'start' row and the "
                         "sampled parameters as columns; delete "
                         "results/<database>/engine/shared_local.tsv and rerun.")
    med = start_rows[names].to_numpy(float)[0]
    start = {n: float(v) if n == "B" else float(np.exp(v))
             for n, v in zip(names, med, strict=True)}
    return start, table.loc[table["row"] == "draw", names].to_numpy(float)


def condition_medians(observed: pd.DataFrame, design: pd.DataFrame, local: pd.DataFrame,
                      settings: EngineSettings, *, base: SCPGParams,
                      free: Sequence[str] = ENGINE_PARAMS) -> pd.DataFrame:
    """Each condition's posterior medians of (A, gamma, r0, C) and its f0, from its designs
    (:func:`~gaitfractal.fit.fit_data_engine`, the fit job's posteriors, without the
    per-subject fits): the shared fit's start (:func:`shared_start`), computed from the
    designs alone so that the shared refinement does not wait for, or rerun with, the fit
    job's outputs."""
    rows = []
    for cdata, fit, _ in fit_data_engine(observed, design, local, settings, free=free,
                                         base=base, subjects=False):
        med = fit.summary.set_index("param")["median"]
        rows.append({"condition": cdata.label, "f0": cdata.f0,
                     **{p: float(med[p]) for p in ENGINE_PARAMS}})
    return pd.DataFrame(rows)
