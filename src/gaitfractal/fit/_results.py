"""The results of the fits, as frozen objects and as the tables the pipeline writes."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import pandas as pd
from numpy.typing import NDArray

from gaitfractal.conditions import walk_name
from gaitfractal.fit._curve import inflate_interval

__all__ = ["CohortFit", "FitResult", "PaperModelFit", "cohort_tables"]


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

    @property
    def params(self) -> tuple[str, ...]:
        """The fitted parameters: A alone."""
        return ("A",)

    def interval(self, name: str = "A") -> tuple[float, float]:
        """The joint interval (low, high) of a fitted parameter (only ``"A"`` here)."""
        if name != "A":
            raise ValueError(f"this fit has only A, not {name!r}")
        return (self.A_low, self.A_high)

    def inflated(self, factor: float) -> FitResult:
        """The fit with its joint interval widened by ``factor`` in log A
        (:func:`~gaitfractal.fit.inflate_interval`)."""
        low, high = inflate_interval(self.A_low, self.A_high, factor)
        return dataclasses.replace(self, A_low=low, A_high=high)


@dataclass(frozen=True, eq=False)
class CohortFit:
    """Result of :func:`fit_cohort`.

    Attributes
    ----------
    conditions : DataFrame
        One row per condition: the columns naming it (pace, metronome for the paper's
        design; else a ``condition`` label and the ``by`` columns), f0, paper_A (paper's
        design only), f0n (multi-parameter fits) and the columns of
        :meth:`FitResult.as_row`.
    subjects : DataFrame
        One row per (condition, subject), from :func:`fit_subjects` (empty if not run),
        led by the same naming columns.
    table : DataFrame
        All simulation tables, with the naming columns and f0.
    fits : dict
        The tuple of by-values ((pace, metronome) by default) -> FitResult.
    n_evaluations : int
        Simulated series in total.
    settings : dict
        The settings used (grid, seeds, stats, refinement, base parameters, ``by``, the
        fitted ``params``).
    """

    conditions: pd.DataFrame
    subjects: pd.DataFrame
    table: pd.DataFrame
    fits: dict[tuple[Any, ...], FitResult]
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


def cohort_tables(result: CohortFit, truth: pd.DataFrame | None = None
                  ) -> tuple[pd.DataFrame, pd.DataFrame]:
    """The per-condition and per-subject tables of a cohort fit.

    Parameters
    ----------
    result : CohortFit
    truth : DataFrame, optional
        The true parameters of a synthetic cohort (``truth.tsv``: subject, the fit's
        ``by`` columns, A, A_condition, f0, and optionally r0n, C). When given, the
        condition table gains ``A_true`` (the cohort-level A), ``A_true_subject_mean``
        and ``f0_true`` (and ``<p>_true``, the subjects' mean, for every other fitted
        parameter p the truth has), and the subject table ``A_true``.

    Returns
    -------
    conditions, subjects : DataFrame
        ``result.conditions`` with a leading ``condition`` label (``"slow-free"`` for the
        paper's design, which the fit leaves to this function; other groupings carry it
        already), and ``result.subjects``.
    """
    by = list(result.settings.get("by", ("pace", "metronome")))
    conditions = result.conditions.copy()
    if "condition" not in conditions.columns:
        conditions.insert(0, "condition", [f"{r.pace}-{walk_name(r.metronome)}"
                                           for r in conditions.itertuples()])
    subjects = result.subjects.copy()
    if truth is not None:
        missing = [c for c in (*by, "subject", "A", "A_condition", "f0")
                   if c not in truth.columns]
        if missing:
            raise ValueError(f"truth lacks columns {missing}; it needs subject, the fit's "
                             "grouping columns and A, A_condition, f0.")
        extra = {f"{p}_true": (p, "mean") for p in result.settings.get("params", ["A"])
                 if p != "A" and p in truth.columns}
        per_cond = truth.groupby(by).agg(
            A_true=("A_condition", "first"), A_true_subject_mean=("A", "mean"),
            f0_true=("f0", "mean"), **extra).reset_index()
        conditions = conditions.merge(per_cond, on=by, how="left")
        if len(subjects):
            subjects = subjects.merge(truth[["subject", *by, "A"]].rename(
                columns={"A": "A_true"}), on=["subject", *by], how="left")
    return conditions, subjects
