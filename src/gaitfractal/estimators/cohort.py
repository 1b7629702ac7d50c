"""Cohort-level views of the per-record exponents: histograms per condition, bootstrap
over subjects, model ensembles, observed against simulated statistics, covariate trends.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np
import pandas as pd
from numpy.typing import ArrayLike, NDArray

from gaitfractal.conditions import PACES, WALKS, walk_name
from gaitfractal.estimators.histograms import (
    cohort_histogram,
    fit_gaussian_histogram,
    gaussian_fit,
)

__all__ = [
    "Panel",
    "cohort_bootstrap",
    "cohort_bootstrap_draws",
    "cohort_jackknife",
    "condition_histograms",
    "covariate_trends",
    "diagnostics_table",
    "ensemble_histograms",
]

#: One histogram panel: bin centres, density, fitted h0 and sigma.
Panel = tuple[NDArray[np.float64], NDArray[np.float64], float, float]


def condition_histograms(h_by_record: Mapping[str, ArrayLike], records: pd.DataFrame, *,
                         metronome: bool, subject: str | None = None,
                         bin_width: float) -> dict[str, Panel]:
    """Histograms and Gaussian fits of one walk type, slow / normal / fast.

    Parameters
    ----------
    h_by_record : mapping record -> array_like
        Local Hölder exponents of each record.
    records : DataFrame
        Records table (record, subject, pace, metronome).
    metronome : bool
        Walk type.
    subject : str or None
        One subject (Figures 3, 5); None for the cohort curve (Figures 4, 6): the
        average of the subjects' normalised histograms on a common grid, then fitted.
    bin_width : float
        Histogram bin (config ``holder_bin_width``).

    Returns
    -------
    dict pace -> (centers, density, h0, sigma)
    """
    sel = records[records.metronome == metronome]
    if subject is not None:
        sel = sel[sel.subject == subject]
    panels = {}
    for pace in PACES:
        recs = sel.loc[sel.pace == pace, "record"].tolist()
        if not recs:
            raise ValueError(f"no {pace} {walk_name(metronome)} record"
                             + (f" for subject {subject}" if subject else ""))
        if subject is not None:
            fit = gaussian_fit(h_by_record[recs[0]], bin_width=bin_width)
            panels[pace] = (fit.centers, fit.density, fit.h0, fit.sigma)
        else:
            centers, density = cohort_histogram([h_by_record[r] for r in recs],
                                                bin_width=bin_width)
            panels[pace] = (centers, density, *fit_gaussian_histogram(centers, density))
    return panels


def ensemble_histograms(h: Mapping[str, pd.DataFrame], *, walk: str, index: int = 0,
                        bin_width: float) -> dict[str, Panel]:
    """Histogram and Gaussian fit of one model realisation per pace (Figures 9, 10).

    ``h`` maps pace -> table with columns seed, walk, h; ``index`` picks the realisation
    (the index-th seed of each pace's table, in order of appearance).
    """
    panels = {}
    for pace in PACES:
        t = h[pace]
        seed = t.seed.unique()[index]
        fit = gaussian_fit(t.loc[(t.seed == seed) & (t.walk == walk), "h"].to_numpy(),
                           bin_width=bin_width)
        panels[pace] = (fit.centers, fit.density, fit.h0, fit.sigma)
    return panels


def cohort_bootstrap_draws(h_by_record: Mapping[str, ArrayLike], records: pd.DataFrame, *,
                           metronome: bool, n_boot: int, rng: np.random.Generator,
                           bin_width: float) -> dict[str, NDArray[np.float64]]:
    """Bootstrap draws of the cohort curve's (h0, sigma) per pace, subjects resampled jointly.

    Each replicate draws subjects with replacement once and rebuilds the cohort curve of
    every pace from those subjects' records (average of normalised histograms, then a
    Gaussian fit), so that the draws keep the correlation between paces that comes from
    sharing subjects.

    Returns
    -------
    dict pace -> ndarray, shape (n_boot, 2)
        Replicates of (h0, sigma), in the same replicate order for every pace.
    """
    if n_boot < 2:
        raise ValueError(f"n_boot must be at least 2, got {n_boot}")
    sel = records[records.metronome == metronome]
    subjects = np.array(sorted(set(sel.subject)))
    by_pace = {pace: dict(zip(sel.loc[sel.pace == pace, "subject"],
                              sel.loc[sel.pace == pace, "record"], strict=True))
               for pace in PACES}
    draws: dict[str, list] = {pace: [] for pace in PACES}
    for _ in range(n_boot):
        pick = rng.choice(subjects, size=subjects.size, replace=True)
        for pace in PACES:
            recs = [by_pace[pace][s] for s in pick if s in by_pace[pace]]
            centers, density = cohort_histogram([h_by_record[r] for r in recs],
                                                bin_width=bin_width)
            draws[pace].append(fit_gaussian_histogram(centers, density))
    return {pace: np.asarray(d, dtype=float) for pace, d in draws.items()}


def cohort_jackknife(h_by_record: Mapping[str, ArrayLike], records: pd.DataFrame, *,
                     metronome: bool, bin_width: float) -> dict[str, NDArray[np.float64]]:
    """Jackknife pseudo-values over subjects of the cohort curve's (h0, sigma), per pace.

    The cohort curve (average of the subjects' normalised histograms, then a Gaussian
    fit) is a smooth function of the subjects, not their mean; its jackknife
    pseudo-values ``n theta - (n - 1) theta_(-i)`` (subject i left out) behave as n
    independent draws whose mean is the estimate (bias-corrected) and whose covariance
    over n is its covariance, so a one-sample Hotelling test on them
    (:func:`~gaitfractal.estimators.stats.hotelling_one_sample`) carries the
    covariance's estimation from n subjects (docs/method.md §6).

    Returns
    -------
    dict pace -> ndarray, shape (n_subjects, 2)
        Pseudo-values of (h0, sigma), one row per subject of that pace (sorted).

    Examples
    --------
    >>> rng = np.random.default_rng(0)
    >>> recs = pd.DataFrame([{"record": f"{s}{p}", "subject": str(s), "pace": p,
    ...                       "metronome": False} for s in range(6) for p in PACES])
    >>> h = {r: rng.normal(0.1 * int(r[0]), 0.1, 400) for r in recs.record}
    >>> pv = cohort_jackknife(h, recs, metronome=False, bin_width=0.02)
    >>> pv["slow"].shape
    (6, 2)
    """
    sel = records[records.metronome == metronome]
    out = {}
    for pace in PACES:
        rows = sel[sel.pace == pace].sort_values("subject")
        arrays = [h_by_record[r] for r in rows.record]
        n = len(arrays)
        if n < 2:
            raise ValueError(f"a jackknife over subjects needs 2 or more {pace} "
                             f"{walk_name(metronome)} records, got {n}")

        def fit(hs: Sequence[ArrayLike]) -> tuple[float, float]:
            centers, density = cohort_histogram(hs, bin_width=bin_width)
            return fit_gaussian_histogram(centers, density)

        full = np.asarray(fit(arrays), dtype=float)
        loo = np.array([fit(arrays[:i] + arrays[i + 1:]) for i in range(n)], dtype=float)
        out[pace] = n * full - (n - 1) * loo
    return out


def cohort_bootstrap(h_by_record: Mapping[str, ArrayLike], records: pd.DataFrame, *,
                     metronome: bool, n_boot: int, rng: np.random.Generator,
                     bin_width: float) -> dict[str, tuple[float, float]]:
    """Between-subject uncertainty of the cohort curve's (h0, sigma), per pace.

    The bootstrap SD of h0 and of sigma over :func:`cohort_bootstrap_draws`.
    """
    draws = cohort_bootstrap_draws(h_by_record, records, metronome=metronome, n_boot=n_boot,
                                   rng=rng, bin_width=bin_width)
    return {pace: (float(d[:, 0].std(ddof=1)), float(d[:, 1].std(ddof=1)))
            for pace, d in draws.items()}


def diagnostics_table(observed: pd.DataFrame, simulated: Mapping[str, pd.DataFrame], *,
                      stats: tuple[str, ...] = ("h0", "sigma", "cv", "alpha")) -> pd.DataFrame:
    """Observed against simulated statistics per condition (the fit-diagnostics figure).

    Parameters
    ----------
    observed : DataFrame
        Per-record summaries of the data: pace, metronome and the ``stats`` columns.
    simulated : mapping setting -> DataFrame
        Per-series summaries of model ensembles (pace, walk and the ``stats`` columns),
        e.g. ``{"paper": ..., "fitted": ...}``.

    Returns
    -------
    DataFrame
        One row per (setting, condition, stat): observed (mean over subjects),
        observed_sd (standard error of that mean), simulated (mean over seeds),
        simulated_sd (SD between seeds: the spread of a single realisation).
    """
    obs = observed.assign(walk=[walk_name(m) for m in observed.metronome])
    rows = []
    for setting, sim in simulated.items():
        for pace in PACES:
            for walk in WALKS:
                o = obs[(obs.pace == pace) & (obs.walk == walk)]
                s = sim[(sim.pace == pace) & (sim.walk == walk)]
                for stat in stats:
                    rows.append({"setting": setting, "condition": f"{pace}-{walk}",
                                 "stat": stat, "observed": o[stat].mean(),
                                 "observed_sd": o[stat].std(ddof=1) / np.sqrt(len(o)),
                                 "simulated": s[stat].mean(),
                                 "simulated_sd": s[stat].std(ddof=1)})
    return pd.DataFrame(rows)


def covariate_trends(table: pd.DataFrame, covariate: str, stats: Sequence[str], *,
                     scale: float = 1.0, unit: str = "unit") -> pd.DataFrame:
    """Least-squares line and Pearson r of each statistic against a covariate.

    Parameters
    ----------
    table : DataFrame
        One row per record, with the ``covariate`` column and the ``stats`` columns.
    covariate : str
        E.g. ``"age_months"``.
    stats : sequence of str
        Columns to regress on the covariate.
    scale : float, default 1.0
        The covariate is divided by ``scale`` before the fit (12: months to years).
    unit : str, default "unit"
        Name of the scaled covariate's unit, in the slope column's name.

    Returns
    -------
    DataFrame
        statistic, ``slope_per_<unit>`` (per ``scale`` units of the covariate),
        intercept, pearson_r, n.

    Examples
    --------
    >>> t = pd.DataFrame({"age": [1.0, 2.0, 3.0], "h0": [0.0, 0.1, 0.2]})
    >>> covariate_trends(t, "age", ["h0"]).slope_per_unit.round(3).tolist()
    [0.1]
    """
    x = table[covariate].to_numpy(dtype=float) / scale
    rows = []
    for stat in stats:
        y = table[stat].to_numpy(dtype=float)
        slope, intercept = np.polyfit(x, y, 1)
        r = np.corrcoef(table[covariate].to_numpy(dtype=float), y)[0, 1]
        rows.append({"statistic": stat, f"slope_per_{unit}": slope, "intercept": intercept,
                     "pearson_r": r, "n": len(table)})
    return pd.DataFrame(rows)
