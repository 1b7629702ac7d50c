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
from typing import Any

import numpy as np
import pandas as pd
from numpy.typing import NDArray

from gaitfractal import rng as seed_streams
from gaitfractal.fit._design import DEFAULT_BY, ConditionData, split_conditions
from gaitfractal.fit._emulator import (
    Emulator,
    emulator_inputs,
    fit_emulator,
    input_box,
    stat_columns,
    stat_vector,
)
from gaitfractal.fit._posterior import (
    ConditionStats,
    Posterior,
    Problem,
    condition_loglik,
    condition_stats,
    emulator_error,
    predictive_check,
    sample_posterior,
)
from gaitfractal.io import settings_hash
from gaitfractal.model import SCPGParams
from gaitfractal.settings import EngineSettings
from gaitfractal.vocabulary import ENGINE_PARAMS, ENGINE_STATS

__all__ = [
    "CONDITION_KEYS", "OBSERVED_STATS", "EngineFit", "build_emulator", "check_design",
    "design_stamp", "engine_conditions", "engine_tables",
    "fit_condition_engine", "fit_data_engine", "posterior_draws", "posterior_points",
]

#: Stream keys per condition: condition i's fit keys its draws from CONDITION_KEYS (i + 1)
#: on (enough for the largest ``engine_rounds``).
CONDITION_KEYS = 100

#: A function from design points (DataFrame of inputs and seeds) to their simulated table.
Simulator = Callable[[pd.DataFrame], pd.DataFrame]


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
        Posterior predictive p-value (:func:`~gaitfractal.fit._posterior.predictive_check`).
    covariance : str
        The likelihood's covariance ("data" or "model").
    n_design : int
        Design points simulated for this condition (global share excluded).
    """

    label: str
    posterior: Posterior
    summary: pd.DataFrame
    emulator_check: pd.DataFrame
    predictive_p: float
    covariance: str
    n_design: int


def _in_box(x: NDArray, lo: NDArray, hi: NDArray) -> NDArray[np.bool_]:
    return np.all((x >= lo - 1e-12) & (x <= hi + 1e-12), axis=1)


def build_emulator(table: pd.DataFrame, bounds: Mapping[str, tuple[float, float]],
                   held_out: pd.DataFrame | None, *, degree: int
                   ) -> tuple[Emulator, NDArray, pd.DataFrame]:
    """An emulator of the ``ok`` rows of ``table`` whose parameters lie inside ``bounds``
    (any length and f0: the emulator's box in those spans the rows'), and its error.

    ``held_out`` holds replicated points (column ``point``) not in ``table``; without it
    the error is taken as zero and the check table is empty.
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
                     spread: float, seed: int, key: int, replicates: int = 1
                     ) -> pd.DataFrame:
    """Design points drawn around a posterior, at a condition's pace and lengths.

    Each point is a posterior draw plus Gaussian noise of covariance ``(spread - 1)``
    times the posterior's (so the points' spread is about ``spread`` times the
    posterior's; ``spread`` = 1: the draws themselves), kept inside the prior box; its
    length is drawn uniformly from the subjects' range, its f0 is the condition's. With
    ``replicates`` > 1 every point is repeated that many times with its own seeds and a
    ``point`` column names it (held-out replicates). Stream "design", keyed by ``key``.
    """
    gen = seed_streams.generator(seed, "design", key)
    d = post.samples[gen.choice(post.samples.shape[0], size=n_points)]
    if spread > 1:
        cov = np.atleast_2d(np.cov(post.samples, rowvar=False))
        d = d + gen.multivariate_normal(np.zeros(d.shape[1]), (spread - 1) * cov,
                                        size=n_points)
    d = np.clip(d, post.lo, post.hi)
    out = pd.DataFrame(np.exp(d), columns=list(post.names))
    lo, hi = int(np.floor(cond.lengths.min())), int(np.ceil(cond.lengths.max()))
    out["n_strides"] = gen.integers(lo, hi + 1, size=n_points)
    out["f0"] = cond.f0
    if replicates > 1:
        out = out.loc[out.index.repeat(replicates)].reset_index(names="point")
    out["seed"] = seed_streams.seeds(seed, "design", len(out), key, 1)
    return out


def _problem(em: Emulator, err: NDArray, cond: ConditionStats,
             bounds: Mapping[str, tuple[float, float]], covariance: str) -> Problem:
    lo = np.log([bounds[p][0] for p in ENGINE_PARAMS])
    hi = np.log([bounds[p][1] for p in ENGINE_PARAMS])
    return Problem(ENGINE_PARAMS, lo, hi,
                   lambda phi: condition_loglik(em, phi, cond, err, covariance=covariance))


def _summary(post: Posterior, ci: float) -> pd.DataFrame:
    s = post.summary(ci)
    ratio = post.samples[:, ENGINE_PARAMS.index("r0")] - post.samples[:, ENGINE_PARAMS.index("C")]
    q = np.quantile(ratio, [0.5, (1 - ci) / 2, (1 + ci) / 2])
    prior = (post.hi[2] - post.lo[2]) ** 2 + (post.hi[3] - post.lo[3]) ** 2
    sd_ratio = ratio.std() / np.sqrt(prior / 12.0)
    s = pd.concat([s, pd.DataFrame([{"param": "r0/C", "median": q[0], "low": q[1],
                                     "high": q[2], "sd_over_prior": sd_ratio,
                                     "prior_only": sd_ratio > 0.7}])], ignore_index=True)
    for col in ("median", "low", "high"):
        s[col] = np.exp(s[col])
    return s


def fit_condition_engine(cond: ConditionStats, global_table: pd.DataFrame,
                         simulate: Simulator, settings: EngineSettings, *, key: int,
                         ci: float = 0.95) -> EngineFit:
    """One condition through the engine (see the module docstring), from the settings.

    ``global_table`` is the simulated global design (:func:`simulate_design`) over the
    prior box ``settings.bounds()``; ``simulate`` simulates further design points. Each
    of the ``settings.rounds`` refinements draws ``local_points`` around the current
    posterior (:func:`posterior_points`, ``spread``) and ``check_points`` x
    ``check_replicates`` held-out series at posterior draws, trains a local emulator
    (degree ``local_degree``) on the local points, measures its error on the held-out
    ones and samples the posterior again. Stream keys start at ``key`` (a condition uses
    ``key`` .. ``key + 3 rounds + 2``).
    """
    bounds, seed = settings.bounds(), settings.seed
    sampler = {"n_walkers": settings.walkers, "n_steps": settings.steps,
               "burn": settings.burn, "seed": seed}
    covariance = settings.covariance
    cov = cond.covariance(covariance)
    em, err, _ = build_emulator(global_table, bounds, None, degree=settings.degree)
    post = sample_posterior(_problem(em, err, cond, bounds, cov), key=key, **sampler)
    checks, n_new = [], 0
    for r in range(settings.rounds):
        k = key + 3 * r + 1
        new = simulate(posterior_points(post, cond, settings.local_points,
                                        spread=settings.spread, seed=seed, key=k))
        held = simulate(posterior_points(post, cond, settings.check_points, spread=1.0,
                                         seed=seed, key=k + 1,
                                         replicates=settings.check_replicates))
        n_new += len(new) + len(held)
        em, err, check = build_emulator(new, bounds, held, degree=settings.local_degree)
        post = sample_posterior(_problem(em, err, cond, bounds, cov), key=k + 2, **sampler)
        check.insert(0, "round", r + 1)
        check.insert(1, "stat", list(ENGINE_STATS))
        checks.append(check)
    draws = post.samples[seed_streams.generator(seed, "posterior", key).choice(
        post.samples.shape[0], size=min(400, post.samples.shape[0]), replace=False)]
    p = predictive_check(em, draws, cond, err, covariance=cov)
    check = pd.concat(checks, ignore_index=True) if checks else pd.DataFrame()
    return EngineFit(cond.label, post, _summary(post, ci), check, p, cov, n_new)


#: The statistics a condition's observed table must hold for the engine (sigma and cv
#: enter as logs: :func:`~gaitfractal.fit._emulator.stat_vector`).
OBSERVED_STATS = ("h0", "sigma", "cv", "alpha")


def engine_conditions(observed: pd.DataFrame, *, by: Sequence[str] = DEFAULT_BY
                      ) -> list[tuple[ConditionData, ConditionStats]]:
    """The observed table (one row per subject and condition, as the grid fits take it)
    split by condition (:func:`~gaitfractal.fit.split_conditions`), each with the
    engine's :class:`ConditionStats`: the subjects' statistic vectors, raw lengths, f0."""
    conds = split_conditions(observed, OBSERVED_STATS, SCPGParams(), 1, by=by)
    out = []
    for c in conds:
        g = c.observed
        y = np.vstack([stat_vector(r) for r in g[list(OBSERVED_STATS)].to_dict("records")])
        lengths = g["n_raw" if "n_raw" in g.columns else "n_strides"].to_numpy(float)
        out.append((c, condition_stats(c.label, y, lengths, c.f0)))
    return out


def fit_data_engine(observed: pd.DataFrame, design: pd.DataFrame, settings: EngineSettings,
                    simulate: Simulator, *, by: Sequence[str] = DEFAULT_BY, ci: float,
                    log: Callable[[str], None] | None = None
                    ) -> list[tuple[ConditionData, EngineFit]]:
    """Every condition of ``observed`` through the engine, from the settings.

    ``design`` is the simulated global design (``settings.bounds()``, stream "design" of
    ``settings.seed``); condition i uses the stream keys from :data:`CONDITION_KEYS` (i + 1).
    """
    out = []
    for i, (cdata, cond) in enumerate(engine_conditions(observed, by=by)):
        fit = fit_condition_engine(cond, design, simulate, settings,
                                   key=CONDITION_KEYS * (i + 1), ci=ci)
        if log is not None:
            s = fit.summary.set_index("param")
            log(f"{cond.label}: " + ", ".join(
                f"{p} {s.loc[p, 'median']:.3g} [{s.loc[p, 'low']:.3g}, {s.loc[p, 'high']:.3g}]"
                for p in s.index) + f"; predictive p {fit.predictive_p:.2f}")
        out.append((cdata, fit))
    return out


def engine_tables(fits: Sequence[tuple[ConditionData, EngineFit]],
                  truth: pd.DataFrame | None = None
                  ) -> tuple[pd.DataFrame, pd.DataFrame, pd.DataFrame]:
    """The engine's results as tables: parameters (one row per condition and parameter,
    with ``truth`` where a synthetic cohort's true parameters are given, per condition
    the subjects' mean), sampler diagnostics and the emulator's measured error."""
    params, diags, checks = [], [], []
    for cdata, fit in fits:
        lead = {"condition": cdata.label, **dict(zip(cdata.by, cdata.key, strict=True)),
                "f0": cdata.f0, "n_subjects": len(cdata.observed)}
        true = _truth_of(cdata, truth)
        for row in fit.summary.to_dict("records"):
            params.append({**lead, **row, "truth": true.get(row["param"], np.nan),
                           "predictive_p": fit.predictive_p, "covariance": fit.covariance})
        diags.append({**lead, **fit.posterior.diagnostics, "n_design": fit.n_design})
        if not fit.emulator_check.empty:
            checks.append(fit.emulator_check.assign(condition=cdata.label))
    check = pd.concat(checks, ignore_index=True) if checks else pd.DataFrame()
    if not check.empty:
        check = check[["condition", *[c for c in check.columns if c != "condition"]]]
    return pd.DataFrame(params), pd.DataFrame(diags), check


def _truth_of(cdata: ConditionData, truth: pd.DataFrame | None) -> dict[str, float]:
    """The true parameters of a synthetic condition (subject means; r0 at its pace)."""
    if truth is None or not set(cdata.by) <= set(truth.columns):
        return {}
    sel = np.logical_and.reduce([(truth[c] == v).to_numpy()
                                 for c, v in zip(cdata.by, cdata.key, strict=True)])
    rows = truth[sel]
    out = {p: float(np.exp(np.log(rows[p]).mean())) for p in ENGINE_PARAMS if p in rows}
    if "r0" in out and "C" in out:
        out["r0/C"] = out["r0"] / out["C"]
    return out


def posterior_draws(fits: Sequence[tuple[ConditionData, EngineFit]], *, n_draws: int,
                    seed: int) -> pd.DataFrame:
    """Up to ``n_draws`` posterior draws per condition (the parameters, and r0 / C), drawn
    without replacement from the pooled chains (stream "posterior" of ``seed``, keyed by
    the condition's index), for pair plots and for users' own summaries."""
    out = []
    for i, (cdata, fit) in enumerate(fits):
        s = fit.posterior.samples
        gen = seed_streams.generator(seed, "posterior", 1000 + i)
        pick = np.sort(gen.choice(s.shape[0], size=min(n_draws, s.shape[0]), replace=False))
        draws = pd.DataFrame(np.exp(s[pick]), columns=list(fit.posterior.names))
        draws["r0/C"] = draws["r0"] / draws["C"]
        draws.insert(0, "condition", cdata.label)
        out.append(draws)
    return pd.concat(out, ignore_index=True) if out else pd.DataFrame()


def design_stamp(config: Mapping[str, Any], *, database: str) -> str:
    """The settings hash a global design is stamped with: every key it depends on (the
    design's engine keys, the model, the estimators, the cleaning) and the database
    (whose recorder quantises the series), from ``config`` (flat keys)."""
    keys = {**EngineSettings.design_subset(config),
            **{k: v for k, v in config.items() if not k.startswith("engine_")},
            "database": database}
    return settings_hash(keys)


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
