"""The paper's published numbers, and choices made by comparing with them.

West & Scafetta (2003), figure captions: the Gaussian fit (h0, sigma) of local Hölder
exponent histograms, for slow / normal / fast walking.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

__all__ = ["PUBLISHED", "FIGURE_WHAT", "choose_figure_subject", "published_table",
           "reproduction_table"]

#: (figure, gait) -> (h0, sigma), as printed in the captions of Figures 3, 4, 5, 9, 10.
PUBLISHED: dict[tuple[int, str], tuple[float, float]] = {
    (3, "slow"): (0.105, 0.060), (3, "normal"): (-0.125, 0.063), (3, "fast"): (-0.012, 0.056),
    (4, "slow"): (0.046, 0.102), (4, "normal"): (-0.092, 0.069), (4, "fast"): (-0.035, 0.081),
    (5, "slow"): (-0.765, 0.064), (5, "normal"): (-0.204, 0.064), (5, "fast"): (-0.436, 0.066),
    (9, "slow"): (0.058, 0.068), (9, "normal"): (-0.093, 0.058), (9, "fast"): (-0.015, 0.063),
    (10, "slow"): (-0.516, 0.067), (10, "normal"): (-0.276, 0.059),
    (10, "fast"): (-0.373, 0.063),
}
FIGURE_WHAT = {3: "data, free, one subject", 4: "data, free, cohort",
               5: "data, metronome, one subject", 9: "model, free", 10: "model, metronome"}


def published_table() -> pd.DataFrame:
    """The 30 published numbers as a long table: figure, what, gait, quantity, paper."""
    rows = [{"figure": fig, "what": FIGURE_WHAT[fig], "gait": gait, "quantity": q,
             "paper": val}
            for (fig, gait), pair in PUBLISHED.items() for q, val in zip(("h0", "sigma"), pair,
                                                                          strict=True)]
    return pd.DataFrame(rows)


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
    complete = complete[complete == 6].index.tolist()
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
    dist = {}
    for subject, grp in merged[merged.subject.isin(complete)].groupby("subject"):
        d = 0.0
        for row in grp.itertuples():
            h0, sigma = PUBLISHED[(5 if row.metronome else 3, row.pace)]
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
    order = {g: i for i, g in enumerate(("slow", "normal", "fast"))}
    table = table.assign(_g=table.gait.map(order)).sort_values(
        ["figure", "setting", "_g", "quantity"]).drop(columns="_g")
    cols = ["figure", "what", "gait", "quantity", "setting", "paper", "reproduced",
            "difference", "uncertainty", "uncertainty_kind", "verdict"]
    return table[cols].reset_index(drop=True)
