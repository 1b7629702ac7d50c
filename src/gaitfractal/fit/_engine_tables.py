"""The inference engine's results as the tables the pipeline writes (docs/method.md §4.3):
one row per condition with every parameter's median and interval
(``fit_parameters.tsv``), each subject's A (``fit_subjects.tsv``) and the long tables of
parameters, sampler diagnostics and the emulator's measured error, and posterior draws
per condition (``engine/posterior.tsv``)."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
import pandas as pd

from gaitfractal import rng as seed_streams
from gaitfractal.fit._design import DEFAULT_BY, ConditionData, paper_A
from gaitfractal.fit._engine import OBSERVED_STATS_ORDER, EngineFit, engine_conditions
from gaitfractal.fit._posterior import ConditionStats, Posterior, model_moments
from gaitfractal.model import SCPGParams
from gaitfractal.vocabulary import ENGINE_PARAMS, ENGINE_STATS

__all__ = ["TABLE_PARAMS", "engine_tables", "fit_tables", "identified", "posterior_draws"]


#: The columns of the parameters in the conditions table (r0 / C as ``r0_C``).
TABLE_PARAMS = (*ENGINE_PARAMS, "r0/C")


def identified(free: Sequence[str]) -> tuple[str, ...]:
    """The table columns of what a fit with ``free`` parameters identifies: A and gamma
    as fitted, r0 and C only as their ratio ``r0_C`` (docs/method.md §4.3).

    Examples
    --------
    >>> identified(("A", "gamma", "r0", "C")), identified(("A",))
    (('A', 'gamma', 'r0_C'), ('A',))
    """
    out = tuple(p for p in free if p not in ("r0", "C"))
    return out + (("r0_C",) if {"r0", "C"} & set(free) else ())


def _column(param: str) -> str:
    return param.replace("/", "_")


def _stat_columns(fit: EngineFit, cond: ConditionStats) -> dict[str, float]:
    """obs_, sim_ (the emulator's mean at the posterior median) and w_ (one over the
    likelihood's variance of the observed mean) per statistic, in natural units (sigma
    and cv from their logs by the delta method)."""
    post = fit.posterior
    med = {p: float(np.median(post.samples[:, j])) for j, p in enumerate(post.names)}
    phi = np.array([[med.get(p, np.log(fit.fixed.get(p, 1.0))) for p in ENGINE_PARAMS]])
    mu, sigma = model_moments(fit.emulator, phi, cond)
    var = np.diag(cond.mean_cov if fit.covariance == "data" else sigma[0] / cond.n) \
        + np.diag(fit.error)
    d = cond.mean - mu[0]
    V = (cond.mean_cov if fit.covariance == "data" else sigma[0] / cond.n) + fit.error
    out: dict[str, float] = {"objective": float(d @ np.linalg.solve(V, d))}
    for j, (name, stat) in enumerate(zip(OBSERVED_STATS_ORDER, ENGINE_STATS, strict=True)):
        obs, sim = cond.mean[j], mu[0, j]
        if stat.startswith("log_"):
            obs, sim = float(np.exp(obs)), float(np.exp(sim))
            w = 1.0 / (var[j] * obs ** 2)
        else:
            w = 1.0 / var[j]
        out.update({f"obs_{name}": float(obs), f"sim_{name}": float(sim), f"w_{name}": w})
    return out


def _edges(summary: pd.DataFrame, post: Posterior) -> str:
    """The free parameters whose interval reaches an end of the prior ("A", "A,gamma",
    ...; ``prior_edge`` of :meth:`Posterior.summary`): only bounds."""
    s = summary.set_index("param")
    return ",".join(p for p in post.names if bool(s.loc[p, "prior_edge"]))


def fit_tables(fits: Sequence[tuple[ConditionData, EngineFit, pd.DataFrame]],
               observed: pd.DataFrame, *, by: Sequence[str] = DEFAULT_BY,
               base: SCPGParams | None = None, truth: pd.DataFrame | None = None
               ) -> tuple[pd.DataFrame, pd.DataFrame]:
    """The conditions table (``fit_parameters.tsv``) and the subjects table
    (``fit_subjects.tsv``) of engine fits (:func:`fit_data_engine`).

    Per condition: its naming columns, f0, n_subjects, which parameters are ``free`` and
    ``fixed``; per parameter p of :data:`TABLE_PARAMS` (r0 / C as ``r0_C``) its posterior
    median ``p``, interval ``p_low``, ``p_high`` (NaN when fixed) and ``p_prior_only``;
    ``at_boundary`` (free parameters whose interval reaches an end of the prior);
    ``predictive_p`` (and ``predictive``, where it comes from: "simulated" or
    "emulator"; ``predictive_p_emulator``), ``objective`` (the observed mean's squared
    Mahalanobis distance from the model's at the posterior median), the covariance used,
    the sampler's R-hat, ESS and acceptance, the local emulator's largest measured error
    (SDs of one series); obs_, sim_ and w_ per statistic; paper_A (pace design). With ``truth`` (a
    synthetic cohort): A_true (the condition's), A_true_subject_mean, f0_true and
    ``<p>_true`` (subjects' geometric mean) for gamma, r0, C and r0 / C; the subjects
    table gains A_true.
    """
    conds = dict((c.label, s) for c, s in engine_conditions(observed, by=by, base=base))
    rows, subjects = [], []
    for cdata, fit, subj in fits:
        lead = {"condition": cdata.label, **dict(zip(cdata.by, cdata.key, strict=True)),
                "f0": cdata.f0, "n_subjects": len(cdata.observed)}
        pa = paper_A(cdata)
        if pa is not None:
            lead["paper_A"] = pa
        s = fit.summary.set_index("param")
        row: dict[str, Any] = {**lead, "free": ",".join(fit.posterior.names),
                               "fixed": ",".join(fit.fixed)}
        for p in TABLE_PARAMS:
            c, fixed = _column(p), bool(s.loc[p, "fixed"])
            row[c] = float(s.loc[p, "median"])
            row[f"{c}_low"] = np.nan if fixed else float(s.loc[p, "low"])
            row[f"{c}_high"] = np.nan if fixed else float(s.loc[p, "high"])
            row[f"{c}_prior_only"] = bool(s.loc[p, "prior_only"])
        check = fit.emulator_check
        last = check[check["round"] == check["round"].max()] if len(check) else check
        row.update({"at_boundary": _edges(fit.summary, fit.posterior),
                    "predictive_p": fit.predictive_p, "predictive": fit.predictive,
                    "predictive_p_emulator": fit.predictive_p_emulator,
                    "covariance": fit.covariance,
                    "rhat": fit.posterior.diagnostics.get("rhat", np.nan),
                    "ess": fit.posterior.diagnostics.get("ess", np.nan),
                    "acceptance": fit.posterior.diagnostics.get("acceptance", np.nan),
                    "emulator_error_sd": (float(last["error_sd"].max()) if len(last)
                                          else np.nan),
                    **_stat_columns(fit, conds[cdata.label])})
        rows.append(row)
        if len(subj):
            subjects.append(subj.assign(**{k: v for k, v in lead.items()
                                           if k in (*cdata.by, "condition")}))
    conditions = pd.DataFrame(rows)
    subj_table = pd.concat(subjects, ignore_index=True) if subjects else pd.DataFrame()
    if len(subj_table):
        front = list(dict.fromkeys(["condition", *by, "subject"]))
        subj_table = subj_table[front + [c for c in subj_table.columns if c not in front]]
    if truth is not None and len(conditions):
        conditions, subj_table = _with_truth(conditions, subj_table, truth, list(by))
    return conditions, subj_table


def _with_truth(conditions: pd.DataFrame, subjects: pd.DataFrame, truth: pd.DataFrame,
                by: list[str]) -> tuple[pd.DataFrame, pd.DataFrame]:
    missing = [c for c in (*by, "subject", "A", "A_condition", "f0") if c not in truth.columns]
    if missing:
        raise ValueError(f"truth lacks columns {missing}; it needs subject, the fit's "
                         "grouping columns and A, A_condition, f0.")
    t = truth.copy()
    if {"r0", "C"} <= set(t.columns):
        t["r0_C"] = t["r0"] / t["C"]
    geo = {f"{p}_true": (p, lambda v: float(np.exp(np.log(v).mean())))
           for p in ("gamma", "r0", "C", "r0_C") if p in t.columns}
    per_cond = t.groupby(by).agg(A_true=("A_condition", "first"),
                                 A_true_subject_mean=("A", "mean"),
                                 f0_true=("f0", "mean"), **geo).reset_index()
    conditions = conditions.merge(per_cond, on=by, how="left")
    if len(subjects):
        subjects = subjects.merge(t[["subject", *by, "A"]].rename(columns={"A": "A_true"}),
                                  on=["subject", *by], how="left")
    return conditions, subjects


def engine_tables(fits: Sequence[tuple[ConditionData, EngineFit]],
                  truth: pd.DataFrame | None = None
                  ) -> tuple[pd.DataFrame, pd.DataFrame, pd.DataFrame]:
    """The engine's results as tables: parameters (one row per condition and parameter,
    with ``truth`` where a synthetic cohort's true parameters are given, per condition
    the subjects' mean), sampler diagnostics and the emulator's measured error."""
    params, diags, checks = [], [], []
    for cdata, fit, *_ in fits:
        lead = {"condition": cdata.label, **dict(zip(cdata.by, cdata.key, strict=True)),
                "f0": cdata.f0, "n_subjects": len(cdata.observed)}
        true = _truth_of(cdata, truth)
        for row in fit.summary.to_dict("records"):
            params.append({**lead, **row, "truth": true.get(row["param"], np.nan),
                           "predictive_p": fit.predictive_p, "predictive": fit.predictive,
                           "covariance": fit.covariance})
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
    for i, (cdata, fit, *_) in enumerate(fits):
        s = fit.posterior.samples
        gen = seed_streams.generator(seed, "posterior", 1000 + i)
        pick = np.sort(gen.choice(s.shape[0], size=min(n_draws, s.shape[0]), replace=False))
        draws = pd.DataFrame(np.exp(s[pick]), columns=list(fit.posterior.names))
        for name, value in fit.fixed.items():
            draws[name] = value
        draws = draws[list(ENGINE_PARAMS)]
        draws["r0/C"] = draws["r0"] / draws["C"]
        draws.insert(0, "condition", cdata.label)
        out.append(draws)
    return pd.concat(out, ignore_index=True) if out else pd.DataFrame()
