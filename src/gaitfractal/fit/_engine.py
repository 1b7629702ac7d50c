"""The inference engine's one path from a condition's statistics to a posterior
(docs/method.md §4.3): global design -> emulator -> posterior -> local design around it
-> local emulator, its error measured on held-out replicates -> posterior -> predictive
check.

:func:`build_emulator` trains an emulator on design rows inside a box, holding out
replicated points to measure its error; :func:`fit_condition_engine` runs the whole path
for one condition, given a function that simulates design points (so the caller chooses
serial, pooled or cached simulation; the pipeline's rules pass cached chunks).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass

import numpy as np
import pandas as pd
from numpy.typing import NDArray

from gaitfractal import rng as seed_streams
from gaitfractal.fit._emulator import (
    Emulator,
    design_points,
    emulator_inputs,
    fit_emulator,
    input_box,
    stat_columns,
)
from gaitfractal.fit._posterior import (
    ConditionStats,
    Posterior,
    Problem,
    condition_loglik,
    emulator_error,
    predictive_check,
    sample_posterior,
)
from gaitfractal.vocabulary import ENGINE_PARAMS, ENGINE_STATS

__all__ = ["EngineFit", "build_emulator", "fit_condition_engine", "local_bounds"]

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
        The local emulator's error on held-out replicates (per statistic, in SDs).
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


def local_bounds(post: Posterior, bounds: Mapping[str, tuple[float, float]], *,
                 widen: float) -> dict[str, tuple[float, float]]:
    """A box around the posterior's draws: their 0.1-99.9 % range in the log
    parameters, widened by ``widen`` of its width on each side, inside ``bounds``."""
    q = np.quantile(post.samples, [0.001, 0.999], axis=0)
    out = dict(bounds)
    for j, name in enumerate(post.names):
        lo, hi = q[0, j], q[1, j]
        pad = widen * (hi - lo)
        blo, bhi = np.log(bounds[name][0]), np.log(bounds[name][1])
        out[name] = (float(np.exp(max(blo, lo - pad))), float(np.exp(min(bhi, hi + pad))))
    return out


def _condition_box(bounds: Mapping[str, tuple[float, float]], cond: ConditionStats,
                   ) -> dict[str, tuple[float, float]]:
    """The box of a condition's emulator: the parameters' ranges, its own lengths and f0."""
    out = dict(bounds)
    out["n_strides"] = (float(cond.lengths.min()), float(cond.lengths.max()))
    out["f0"] = (cond.f0, cond.f0)
    return out


def _replicates(bounds: Mapping[str, tuple[float, float]], n_points: int, n_rep: int,
                seed: int, key: int) -> pd.DataFrame:
    base = design_points(bounds, n_points, seed, stream_key=key)
    rows = base.loc[base.index.repeat(n_rep)].reset_index().rename(columns={"index": "point"})
    rows["seed"] = seed_streams.seeds(seed, "design", len(rows), key, 2)
    return rows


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
                         bounds: Mapping[str, tuple[float, float]], simulate: Simulator, *,
                         degree: int, local_points: int, check_points: int,
                         check_replicates: int, widen: float, n_walkers: int, n_steps: int,
                         burn: int, seed: int, key: int, ci: float = 0.95,
                         covariance: str = "") -> EngineFit:
    """One condition through the engine (see the module docstring).

    ``global_table`` is the simulated global design (:func:`simulate_design`);
    ``simulate`` simulates further design points (the local design and the held-out
    replicates, both drawn in the box around the first posterior, stream keys from
    ``key``).
    """
    box = _condition_box(bounds, cond)
    cov = cond.covariance(covariance)
    em, err, _ = build_emulator(global_table, bounds, None, degree=degree)
    first = sample_posterior(_problem(em, err, cond, bounds, cov), n_walkers=n_walkers,
                             n_steps=n_steps, burn=burn, seed=seed, key=key)
    local = {**local_bounds(first, bounds, widen=widen), "n_strides": box["n_strides"],
             "f0": box["f0"]}
    new = simulate(design_points(local, local_points, seed, stream_key=key + 1))
    held = simulate(_replicates(local, check_points, check_replicates, seed, key + 2))
    train = pd.concat([global_table, new], ignore_index=True)
    em, err, check = build_emulator(train, local, held, degree=degree)
    post = sample_posterior(_problem(em, err, cond, local, cov), n_walkers=n_walkers,
                            n_steps=n_steps, burn=burn, seed=seed, key=key + 3)
    draws = post.samples[seed_streams.generator(seed, "posterior", key + 4).choice(
        post.samples.shape[0], size=min(400, post.samples.shape[0]), replace=False)]
    p = predictive_check(em, draws, cond, err, covariance=cov)
    if not check.empty:
        check.insert(0, "stat", list(ENGINE_STATS))
    return EngineFit(cond.label, post, _summary(post, ci), check, p, cov,
                     len(new) + len(held))
