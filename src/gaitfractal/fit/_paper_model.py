"""Does the paper's model reproduce the paper's own model figures (Figures 9 and 10)?

:func:`paper_model_table` simulates the paper's six runs (its f0 and A per condition) over
a grid of gamma, for both readings of the AR(1) chain (standardised or literal unit
innovations); :func:`fit_paper_model` fits gamma to the published h0 and sigma in units
of the single-realisation spread (docs/method.md §4). :func:`fit_paper` is the pipeline's
call from the settings.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from typing import Any

import numpy as np
import pandas as pd
from numpy.typing import ArrayLike

from gaitfractal import rng as streams
from gaitfractal._progress import Progress
from gaitfractal._validation import check_fraction, check_int, check_rng, check_seeds
from gaitfractal.conditions import PACES, WALKS, is_metronome, sort_conditions
from gaitfractal.fit._constants import _DEFAULTS, check_stats
from gaitfractal.fit._curve import at_boundary, curve_from, interval, model_variance, table_arrays
from gaitfractal.fit._results import PaperModelFit
from gaitfractal.fit._table import check_grid, check_lengths, run_jobs, series_statistics
from gaitfractal.model import paired_batch, paper_params
from gaitfractal.paper import PAPER_A, PAPER_LENGTHS, figures_of
from gaitfractal.settings import AnalysisSettings, CleaningSettings, FitSettings, ModelSettings

__all__ = ["PAPER_MODEL_LENGTHS", "fit_paper", "fit_paper_model", "paper_model_table"]

#: Series lengths (free, metronome) of the paper-model ensembles: the umwdb walks (the
#: paper does not give its model series lengths; docs/method.md §3).
PAPER_MODEL_LENGTHS: dict[str, tuple[int, int]] = {
    pace: (n, n // 2) for pace, n in PAPER_LENGTHS.items()}


def _paper_rows(job: tuple) -> list[dict[str, Any]]:
    seed, gammas, readings, paces, lengths, base, analysis, cleaning = job
    runs, keys = [], []
    for std in readings:
        for gamma in gammas:
            for pace in paces:
                n_free, n_met = lengths[pace]
                p = paper_params(pace, False, **{**base, "gamma": float(gamma),
                                                 "standardize": bool(std)})
                amplitudes = {walk: PAPER_A[(pace, is_metronome(walk))] for walk in WALKS}
                # a fresh generator per run: the same draws for every gamma and reading
                runs.append((p, amplitudes, {"free": n_free, "metronome": n_met},
                             np.random.default_rng(seed)))
                keys.append((std, gamma, pace, p.f0, n_free, n_met))
    rows = []
    # every walk of the seed in one call of the integrator (the same strides as one by one)
    for (std, gamma, pace, f0, n_free, n_met), (_, amplitudes, _, _), walks in zip(
            keys, runs, paired_batch(runs, strict=False), strict=True):
        for walk, x in walks.items():
            stats, ok = series_statistics(x, analysis, cleaning)
            rows.append({"standardize": bool(std), "gamma": float(gamma), "seed": seed,
                         "pace": pace, "metronome": is_metronome(walk),
                         "A": amplitudes[walk], "f0": f0,
                         "n_strides": n_free if walk == "free" else n_met,
                         **stats, "ok": ok})
    return rows


def paper_model_table(
    gammas: ArrayLike,
    seeds: Sequence[int],
    *,
    standardize: Sequence[bool] = (True, False),
    lengths: Mapping[str, tuple[int, int]] | None = None,
    base_params: Mapping[str, Any] | None = None,
    analysis: AnalysisSettings = AnalysisSettings(),
    cleaning: CleaningSettings = CleaningSettings(),
    n_jobs: int = 1,
    log: Callable[[str], None] | None = None,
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
    analysis, cleaning, n_jobs
        As in :func:`~gaitfractal.fit.simulation_table`.
    log : callable, optional
        Receives a progress line (with an estimate of the time left) per seed.

    Returns
    -------
    DataFrame
        One row per (standardize, gamma, seed, pace, metronome): A, f0, n_strides, the
        statistics of :data:`STATS` and ok. As in the paper, the metronome run reuses the
        free run's inner frequencies (its first n_metronome + transient of them).
    """
    g = check_grid(gammas, "gammas")
    seed_list = check_seeds(seeds)
    readings = tuple(bool(s) for s in standardize)
    if not readings or len(set(readings)) != len(readings):
        raise ValueError(f"standardize must list True and/or False once, got {standardize!r}.")
    lens = dict(PAPER_MODEL_LENGTHS if lengths is None else lengths)
    for pace, pair in lens.items():
        if pace not in PACES:
            raise ValueError(f"lengths has unknown pace {pace!r}; use {PACES}.")
        check_lengths(list(pair), 2)
    base = dict(base_params or {})
    for k in ("f0", "A", "gamma", "standardize"):
        if k in base:
            raise ValueError(f"base_params must not set {k!r}; it is set per run.")
    paces = tuple(p for p in PACES if p in lens)
    jobs = [(s, tuple(g), readings, paces, lens, base, analysis, cleaning)
            for s in seed_list]
    progress = Progress(len(jobs), "paper-model ensembles (seeds)", log)
    rows = run_jobs(_paper_rows, jobs, check_int("n_jobs", n_jobs), progress)
    return (pd.DataFrame(rows)
            .sort_values(["standardize", "gamma", "seed", "pace", "metronome"], kind="stable")
            .reset_index(drop=True))


def _paper_target() -> dict[tuple[str, bool], tuple[float, float]]:
    out = {}
    for fig in figures_of("holder", "model"):
        for pace, numbers in fig.paper().items():
            out[(pace, fig.metronome)] = numbers
    return out


def fit_paper_model(
    table: pd.DataFrame,
    *,
    target: Mapping[tuple[str, bool], tuple[float, float]] | None = None,
    quantities: Sequence[str] = ("h0", "sigma"),
    paper_gamma: float = 0.02,
    n_boot: int = _DEFAULTS.n_boot,
    ci: float = _DEFAULTS.ci,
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
    rng = check_rng(rng)
    n_boot = check_int("n_boot", n_boot, minimum=0, hint="e.g. 200")
    ci = check_fraction("ci", ci)
    qs = check_stats(quantities, ("h0", "sigma"))
    tgt = dict(_paper_target() if target is None else target)
    need = ["standardize", "gamma", "seed", "pace", "metronome", "h0", "sigma"]
    if not isinstance(table, pd.DataFrame) or table.empty:
        raise ValueError("table is empty; build it with paper_model_table().")
    missing = [c for c in need if c not in table.columns]
    if missing:
        raise ValueError(f"table lacks columns {missing}; build it with paper_model_table().")
    conds = sort_conditions([c for c in tgt if ((table.pace == c[0])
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
        arr = table_arrays(wide, tuple(wide.columns[2:]), param="gamma")
        sd = np.sqrt(model_variance(arr))
        w_all = 1.0 / sd**2
        is_met = np.array([m for _, m, _ in labels])
        subsets = {"all": np.ones(len(labels), bool), "free": ~is_met, "metronome": is_met}
        curve = curve_from(arr)
        u_g = np.log(arr.grid)
        seed_idx = rng.integers(0, arr.seeds.size, size=(n_boot, arr.seeds.size))
        boot_curves = [curve_from(arr, seed_idx[b]) for b in range(n_boot)]
        in_grid = arr.grid[0] <= paper_gamma <= arr.grid[-1]
        for name, mask in subsets.items():
            if not mask.any():
                continue
            w = np.where(mask, w_all, 0.0)
            u_hat, d_hat = curve.minimise(paper_vec, w)
            u_b = np.array([c.minimise(paper_vec, w)[0] for c in boot_curves])
            lo, hi = interval(u_b, ci)
            z = (paper_vec - curve(u_hat)) / sd
            d_paper = (float((((paper_vec - curve(math.log(paper_gamma))) / sd) ** 2) @ mask)
                       if in_grid else float("nan"))
            fit_rows.append({"standardize": bool(std), "subset": name,
                             "quantities": "+".join(qs),
                             "gamma": float(np.exp(u_hat)), "gamma_low": lo, "gamma_high": hi,
                             "objective": d_hat, "n_numbers": int(mask.sum()),
                             "at_boundary": at_boundary(u_hat, arr.grid),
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




def fit_paper(settings: FitSettings, *, model: ModelSettings = ModelSettings(),
              analysis: AnalysisSettings = AnalysisSettings(),
              cleaning: CleaningSettings = CleaningSettings(), n_jobs: int = 1,
              log: Callable[[str], None] | None = None) -> list[PaperModelFit]:
    """The paper-model fit as the pipeline runs it, from the settings.

    Simulates :func:`paper_model_table` over ``settings.paper_gammas`` with
    ``paper_n_seeds`` seeds of the ``"paper_model"`` stream, then fits gamma twice: to
    the 12 numbers (h0 and sigma) and to the six h0 alone (sigma hardly depends on
    gamma, so an offset in sigma adds an almost constant amount to the objective).
    ``cleaning`` is that of the paper's database (umwdb): the model series are processed
    as its records would be.
    """
    seeds = streams.seeds(settings.seed, "paper_model", settings.paper_n_seeds)
    base = {k: v for k, v in model.overrides().items() if k not in ("gamma", "standardize")}
    table = paper_model_table(settings.paper_gammas, seeds, base_params=base,
                              analysis=analysis, cleaning=cleaning, n_jobs=n_jobs, log=log)
    return [fit_paper_model(table, quantities=qs, n_boot=settings.n_boot, ci=settings.ci,
                            rng=streams.generator(settings.seed, "paper_model"))
            for qs in (("h0", "sigma"), ("h0",))]
