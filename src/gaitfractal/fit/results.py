"""The results of the fits, as frozen objects and as the tables the pipeline writes."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
import pandas as pd
from numpy.typing import NDArray

from gaitfractal.conditions import walk_name

__all__ = ["CohortFit", "FitResult", "PaperModelFit", "SharedFit", "cohort_tables"]


@dataclass(frozen=True, eq=False)
class FitResult:
    """Fit of A for one condition (or one subject), with bootstrap intervals.

    Attributes
    ----------
    A : float
        Fitted driver amplitude.
    A_low, A_high : float
        Percentile interval (level ``ci``) from the bootstrap resampling subjects and
        seeds together; NaN when ``n_boot == 0``.
    objective : float
        Weighted squared distance D at the fit (see the module notes).
    n_evaluations : int
        Number of simulated series (A x seed rows) behind the fit.
    stats : tuple of str
        Statistics matched.
    observed, simulated, weights : dict
        Per statistic: the cohort (or subject) value, the interpolated simulated mean at
        ``A``, and the weight w_k.
    A_subjects, A_seeds : (float, float)
        Percentile intervals resampling only subjects, or only seeds (NaN if n_boot == 0).
    at_boundary : str
        ``"lower"`` or ``"upper"`` if the fit sits at an end of the A grid, else ``""``.
    n_subjects, n_seeds : int
    grid : tuple of float
        The A values of the table that were used.
    ci : float
        Interval level.
    boot_A : NDArray, shape (n_boot,)
        A of the joint (subjects and seeds) bootstrap replicates.
    weight_source : str
        ``"given"``, or how the variance was formed: ``"bootstrap"``, ``"model"`` or
        ``"bootstrap+model"`` (fallback, see module notes), with ``"+sim"`` when the
        simulation term was added.
    """

    A: float
    A_low: float
    A_high: float
    objective: float
    n_evaluations: int
    stats: tuple[str, ...]
    observed: dict[str, float]
    simulated: dict[str, float]
    weights: dict[str, float]
    A_subjects: tuple[float, float]
    A_seeds: tuple[float, float]
    at_boundary: str
    n_subjects: int
    n_seeds: int
    grid: tuple[float, ...]
    ci: float
    boot_A: NDArray[np.float64] = field(repr=False)
    weight_source: str = "bootstrap"

    def as_row(self) -> dict[str, Any]:
        """Flat dict for a results table (obs_<stat>, sim_<stat>, w_<stat> columns)."""
        row: dict[str, Any] = {
            "A": self.A, "A_low": self.A_low, "A_high": self.A_high,
            "A_subjects_low": self.A_subjects[0], "A_subjects_high": self.A_subjects[1],
            "A_seeds_low": self.A_seeds[0], "A_seeds_high": self.A_seeds[1],
            "objective": self.objective, "at_boundary": self.at_boundary,
            "n_subjects": self.n_subjects, "n_seeds": self.n_seeds,
            "n_grid": len(self.grid), "n_evaluations": self.n_evaluations,
            "weight_source": self.weight_source, "ci": self.ci,
        }
        for k in self.stats:
            row[f"obs_{k}"] = self.observed[k]
            row[f"sim_{k}"] = self.simulated[k]
            row[f"w_{k}"] = self.weights[k]
        return row


@dataclass(frozen=True, eq=False)
class CohortFit:
    """Result of :func:`fit_cohort`.

    Attributes
    ----------
    conditions : DataFrame
        One row per condition: pace, metronome, f0, paper_A and the columns of
        :meth:`FitResult.as_row`.
    subjects : DataFrame
        One row per (condition, subject), from :func:`fit_subjects` (empty if not run).
    table : DataFrame
        All simulation tables, with pace, metronome and f0 columns.
    fits : dict
        (pace, metronome) -> FitResult.
    n_evaluations : int
        Simulated series in total.
    settings : dict
        The settings used (grid, seeds, stats, refinement, base parameters).
    """

    conditions: pd.DataFrame
    subjects: pd.DataFrame
    table: pd.DataFrame
    fits: dict[tuple[str, bool], FitResult]
    n_evaluations: int
    settings: dict[str, Any]


@dataclass(frozen=True, eq=False)
class PaperModelFit:
    """Result of :func:`fit_paper_model`.

    Attributes
    ----------
    fits : DataFrame
        One row per (standardize, subset) with subset in {"all", "free", "metronome"}:
        the quantities matched (e.g. "h0+sigma"), fitted gamma with its seed-bootstrap
        interval, objective (sum of squared z), number
        of target numbers, at_boundary, max |z|, and the objective at the paper's gamma.
    summary : DataFrame
        One row per (standardize, setting, pace, metronome, quantity), setting in
        {"fitted", "paper"} (gamma of the "all" fit, or the paper's 0.02): paper value,
        ensemble mean, ensemble SD (between seeds, one realisation), z = (paper - mean)/SD.
    best : dict
        The reading (standardize) and gamma with the lower "all" objective.
    n_evaluations : int
        Simulated series behind the table.
    """

    fits: pd.DataFrame
    summary: pd.DataFrame
    best: dict[str, Any]
    n_evaluations: int


@dataclass(frozen=True, eq=False)
class SharedFit:
    """Result of :func:`fit_shared`.

    Attributes
    ----------
    params : dict
        Fitted shared parameters (name -> value).
    objective, initial_objective : float
        Sum over conditions of the profiled objective (A refitted per condition), at the
        fit and at the starting values.
    conditions : DataFrame
        Per condition at the fit: pace, metronome, f0, A, objective, at_boundary.
    history : DataFrame
        Every candidate evaluated: the parameter values and the objective.
    n_evaluations : int
        Simulated series in total.
    converged : bool
        Whether Nelder-Mead met its tolerances (``xatol``, ``fatol``) within ``maxfev``.
    start : dict
        Starting values (name -> value).
    reason : str
        Nelder-Mead's message (why it stopped).
    n_candidates : int
        Distinct candidates of the fit (the first ``n_candidates`` rows of ``history``;
        the profile's follow, with ``phase`` "profile").
    nfev : int
        Objective calls of the fit's Nelder-Mead (repeated candidates included).
    simplex_spread, objective_spread : float
        Largest distance of the final simplex's vertices from the best one, in log
        parameter and in objective (what ``xatol`` and ``fatol`` bound).
    settings : dict
        Tolerances, caps and profile settings used.
    profile : DataFrame
        Profile points: parameter, kind, value, objective, the other fitted parameters
        there, converged, nfev, estimate (empty when nothing was profiled).
    intervals : dict
        Profiled parameter -> {"low", "high", "kind", "open"}: the 95 % interval where
        the profile rises by 3.84, "profile" or "conditional", and its open side(s).
    """

    params: dict[str, float]
    objective: float
    initial_objective: float
    conditions: pd.DataFrame
    history: pd.DataFrame
    n_evaluations: int
    converged: bool
    start: dict[str, float] = field(default_factory=dict)
    reason: str = ""
    n_candidates: int = 0
    nfev: int = 0
    simplex_spread: float = float("nan")
    objective_spread: float = float("nan")
    settings: dict[str, Any] = field(default_factory=dict)
    profile: pd.DataFrame = field(default_factory=pd.DataFrame, repr=False)
    intervals: dict[str, dict[str, Any]] = field(default_factory=dict)




def cohort_tables(result: CohortFit, truth: pd.DataFrame | None = None
                  ) -> tuple[pd.DataFrame, pd.DataFrame]:
    """The per-condition and per-subject tables of a cohort fit.

    Parameters
    ----------
    result : CohortFit
    truth : DataFrame, optional
        The true parameters of a synthetic cohort (``truth.tsv``: subject, pace,
        metronome, A, A_condition, f0). When given, the condition table gains
        ``A_true`` (the cohort-level A), ``A_true_subject_mean`` and ``f0_true``, and the
        subject table ``A_true``.

    Returns
    -------
    conditions, subjects : DataFrame
        ``result.conditions`` with a leading ``condition`` label (``"slow-free"``), and
        ``result.subjects``.
    """
    conditions = result.conditions.copy()
    conditions.insert(0, "condition", [f"{r.pace}-{walk_name(r.metronome)}"
                                       for r in conditions.itertuples()])
    subjects = result.subjects.copy()
    if truth is not None:
        per_cond = truth.groupby(["pace", "metronome"]).agg(
            A_true=("A_condition", "first"), A_true_subject_mean=("A", "mean"),
            f0_true=("f0", "mean")).reset_index()
        conditions = conditions.merge(per_cond, on=["pace", "metronome"], how="left")
        if len(subjects):
            subjects = subjects.merge(truth[["subject", "pace", "metronome", "A"]].rename(
                columns={"A": "A_true"}), on=["subject", "pace", "metronome"], how="left")
    return conditions, subjects
