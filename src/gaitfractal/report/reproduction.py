"""The paper-vs-reproduction table: the 30 published numbers beside the pipeline's.

:func:`reproduced_values` computes, from a run's per-record exponents and model ensembles,
the numbers each published figure reports, with an uncertainty of a stated kind;
:func:`reproduction_table` sets them beside the published values with a verdict; the
subject of the single-subject figures is chosen by :func:`choose_figure_subject`
(docs/method.md §6).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np
import pandas as pd
from numpy.typing import ArrayLike

from gaitfractal.conditions import CONDITIONS, PACES, pace_rank
from gaitfractal.estimators.cohort import cohort_bootstrap, condition_histograms
from gaitfractal.paper import FIGURES, PUBLISHED, published_table

__all__ = ["choose_figure_subject", "reproduced_values", "reproduction_table"]


def choose_figure_subject(records: pd.DataFrame, requested: str = "auto",
                          summary: pd.DataFrame | None = None) -> tuple[str, str]:
    """Pick the subject of the single-subject figures (1, 2, 3, 5).

    Parameters
    ----------
    records : DataFrame
        The records table (subject, pace, metronome, record).
    requested : str
        A subject id, or "auto".
    summary : DataFrame or None
        Hölder summary per record (record, h0, sigma). With "auto", the subject whose six
        (h0, sigma) pairs lie closest (sum of squared differences) to those of Figures 3
        and 5 is chosen; without a summary, the first subject with all six records.

    Returns
    -------
    subject, reason : str
    """
    complete = records.groupby("subject", sort=False).record.count()
    complete = complete[complete == len(CONDITIONS)].index.tolist()
    if requested != "auto":
        if requested not in set(records.subject):
            raise ValueError(f"figure_subject={requested!r} is not a subject of the data; "
                             f"choose one of {sorted(set(records.subject))} or auto")
        return requested, "set by figure_subject"
    if not complete:
        raise ValueError("no subject has all six records (3 paces x free/metronome)")
    if summary is None:
        return complete[0], "first subject with all six records"
    merged = records.merge(summary[["record", "h0", "sigma"]], on="record")
    # the published single-subject figures of each walk type (3: free, 5: metronome)
    single = {f.metronome: f.number for f in FIGURES.values()
              if f.published and f.source == "data" and not f.cohort}
    dist = {}
    for subject, grp in merged[merged.subject.isin(complete)].groupby("subject"):
        d = 0.0
        for row in grp.itertuples():
            h0, sigma = PUBLISHED[(single[bool(row.metronome)], row.pace)]
            d += (row.h0 - h0) ** 2 + (row.sigma - sigma) ** 2
        dist[subject] = d
    best = min(dist, key=lambda s: (dist[s], s))
    return best, (f"auto: closest to the paper's Figures 3 and 5 (root sum of squares "
                  f"{np.sqrt(dist[best]):.3f} over 12 numbers)")


def reproduction_table(reproduced: pd.DataFrame, *, k: float = 2.0) -> pd.DataFrame:
    """Set reproduced values beside the 30 published numbers, with a verdict.

    Parameters
    ----------
    reproduced : DataFrame
        Columns figure, gait, quantity (h0 or sigma), setting ("data", "paper" or
        "fitted"), reproduced, uncertainty, uncertainty_kind (what the uncertainty is).
    k : float
        A value counts as reproduced when ``|reproduced - paper| <= k * uncertainty``.

    Returns
    -------
    DataFrame
        figure, what, gait, quantity, setting, paper, reproduced, difference,
        uncertainty, uncertainty_kind, verdict; sorted by figure, setting, gait, quantity.
    """
    if k <= 0:
        raise ValueError(f"k must be positive, got {k}")
    table = published_table().merge(reproduced, on=["figure", "gait", "quantity"],
                                     how="inner", validate="1:m")
    table["difference"] = table.reproduced - table.paper
    within = table.difference.abs() <= k * table.uncertainty
    table["verdict"] = np.where(within, f"reproduced (|d| <= {k:g} u)",
                                f"not reproduced (|d| > {k:g} u)")
    table = table.assign(_g=table.gait.map(pace_rank)).sort_values(
        ["figure", "setting", "_g", "quantity"]).drop(columns="_g")
    cols = ["figure", "what", "gait", "quantity", "setting", "paper", "reproduced",
            "difference", "uncertainty", "uncertainty_kind", "verdict"]
    return table[cols].reset_index(drop=True)



def reproduced_values(h_by_record: Mapping[str, ArrayLike], records: pd.DataFrame,
                      summary: pd.DataFrame, subject: str,
                      ensembles: Mapping[str, Sequence[pd.DataFrame]], *, bin_width: float,
                      n_boot: int, rng: np.random.Generator) -> pd.DataFrame:
    """The reproduction's value of every published number, with its uncertainty.

    Parameters
    ----------
    h_by_record : mapping record -> array_like
        Local Hölder exponents of each record.
    records : DataFrame
        The records table (record, subject, pace, metronome).
    summary : DataFrame
        The Hölder summary per record (record, h0_fgn_sd, sigma_fgn_sd).
    subject : str
        The subject of the single-subject figures.
    ensembles : mapping setting -> sequence of DataFrame
        Per model setting ("paper", "fitted"), the per-pace ensemble summaries (columns
        walk, h0, sigma), slow to fast.
    bin_width : float
        Histogram bin.
    n_boot : int
        Bootstrap replicates over subjects for the cohort figures.
    rng : numpy.random.Generator
        Drives the bootstrap.

    Returns
    -------
    DataFrame
        figure, gait, quantity, setting, reproduced, uncertainty, uncertainty_kind: the
        input of :func:`reproduction_table`.
    """
    summary = summary.set_index("record")
    rows = []

    def add(figure, gait, setting, values, uncertainties, kind):
        for q, v, u in zip(("h0", "sigma"), values, uncertainties, strict=True):
            rows.append({"figure": figure, "gait": gait, "quantity": q, "setting": setting,
                         "reproduced": v, "uncertainty": u, "uncertainty_kind": kind})

    data = [f for f in FIGURES.values() if f.published and f.source == "data"]
    for metronome in (False, True):
        single = condition_histograms(h_by_record, records, metronome=metronome,
                                      subject=subject, bin_width=bin_width)
        cohort = condition_histograms(h_by_record, records, metronome=metronome,
                                      bin_width=bin_width)
        boot = cohort_bootstrap(h_by_record, records, metronome=metronome, n_boot=n_boot,
                                rng=rng, bin_width=bin_width)
        fig_subject = next(f.number for f in data if f.metronome == metronome
                           and not f.cohort)
        fig_cohort = [f.number for f in data if f.metronome == metronome and f.cohort]
        for pace in PACES:
            rec = records[(records.subject == subject) & (records.metronome == metronome)
                          & (records.pace == pace)].record.iloc[0]
            add(fig_subject, pace, "data", single[pace][2:],
                (summary.loc[rec, "h0_fgn_sd"], summary.loc[rec, "sigma_fgn_sd"]),
                f"SD over same-length fGn surrogates (subject {subject})")
            for number in fig_cohort:
                add(number, pace, "data", cohort[pace][2:], boot[pace],
                    f"bootstrap over subjects ({n_boot} resamples)")
    model = [f for f in FIGURES.values() if f.published and f.source == "model"]
    for setting, tables in ensembles.items():
        for pace, s in zip(PACES, tables, strict=True):
            for fig in model:
                w = s[s.walk == fig.condition_walk]
                add(fig.number, pace, setting, (w.h0.mean(), w.sigma.mean()),
                    (w.h0.std(ddof=1), w.sigma.std(ddof=1)),
                    f"SD between {len(w)} seeds (mean over seeds)")
    return pd.DataFrame(rows)
