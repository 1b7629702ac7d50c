"""The paper-vs-reproduction table: the 30 published numbers beside the pipeline's.

:func:`~gaitfractal.estimators.reproduced_values` computes, from a run's per-record
exponents and model ensembles, the numbers each published figure reports, with an
uncertainty of a stated kind and a joint test per figure; :func:`reproduction_table` sets
them beside the published values with a verdict per number and a joint verdict per
figure. The subject of the single-subject figures is chosen by
:func:`choose_figure_subject` (docs/method.md §6, §7).
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from gaitfractal.conditions import CONDITIONS, pace_rank
from gaitfractal.estimators.reproduction import REPRODUCTION_SETTINGS
from gaitfractal.paper import FIGURES, PUBLISHED, published_table

__all__ = ["choose_figure_subject", "reproduction_table"]


def choose_figure_subject(records: pd.DataFrame, requested: str,
                          summary: pd.DataFrame | None = None) -> tuple[str, str]:
    """Pick the subject of the single-subject figures (1, 2, 3, 5).

    Parameters
    ----------
    records : DataFrame
        The records table (subject, pace, metronome, record).
    requested : str
        A subject id, or "auto" (config ``figure_subject``).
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


def reproduction_table(reproduced: pd.DataFrame, joint: pd.DataFrame | None = None, *,
                       k: float, alpha: float) -> pd.DataFrame:
    """Set reproduced values beside the published numbers, with verdicts.

    Parameters
    ----------
    reproduced : DataFrame
        Columns figure, gait, quantity (h0 or sigma), setting ("data", "all subjects",
        "paper" or "fitted"), reproduced, uncertainty, uncertainty_kind; optional
        percentile, n_within, n_subjects, selected (see
        :func:`~gaitfractal.estimators.reproduced_values`).
    joint : DataFrame, optional
        One row per (figure, setting): joint_statistic, joint_df, joint_p, joint_method
        (:func:`~gaitfractal.estimators.reproduced_values`).
    k : float
        A value counts as reproduced when ``|reproduced - paper| <= k * uncertainty``
        (config ``reproduction_k``).
    alpha : float
        A figure's numbers are jointly consistent with the paper when ``joint_p >= alpha``
        (config ``reproduction_alpha``).

    Returns
    -------
    DataFrame
        figure, what, gait, quantity, setting, paper, reproduced, difference,
        uncertainty, uncertainty_kind, verdict, then the optional columns and
        joint_verdict; sorted by figure, setting, gait, quantity.
    """
    if k <= 0:
        raise ValueError(f"k must be positive, got {k}")
    if not 0 < alpha < 1:
        raise ValueError(f"alpha must lie in (0, 1), got {alpha}")
    table = published_table().merge(reproduced, on=["figure", "gait", "quantity"],
                                     how="inner", validate="1:m")
    table["difference"] = table.reproduced - table.paper
    within = table.difference.abs() <= k * table.uncertainty
    table["verdict"] = np.where(within, f"reproduced (|d| <= {k:g} u)",
                                f"not reproduced (|d| > {k:g} u)")
    cols = ["figure", "what", "gait", "quantity", "setting", "paper", "reproduced",
            "difference", "uncertainty", "uncertainty_kind", "verdict"]
    cols += [c for c in ("selected", "percentile", "n_within", "n_subjects")
             if c in table.columns]
    if joint is not None and len(joint):
        table = table.merge(joint, on=["figure", "setting"], how="left", validate="m:1")
        low_power = (table["joint_power"] < 0.5 if "joint_power" in table.columns
                     else pd.Series(False, index=table.index))
        table["joint_verdict"] = np.where(
            table.joint_p.isna(), "no joint test",
            np.where(table.joint_p >= alpha,
                     np.where(low_power, f"not rejected (p >= {alpha:g}; low power)",
                              f"consistent (p >= {alpha:g})"),
                     f"inconsistent (p < {alpha:g})"))
        cols += ["joint_statistic", "joint_df"]
        cols += [c for c in ("joint_df2",) if c in table.columns]
        cols += ["joint_p", "joint_method", "joint_verdict"]
        cols += [c for c in ("joint_power", "joint_power_shift") if c in table.columns]
    table = table.assign(_g=table.gait.map(pace_rank),
                         _s=table.setting.map(REPRODUCTION_SETTINGS.index)).sort_values(
        ["figure", "_s", "_g", "quantity"]).drop(columns=["_g", "_s"])
    return table[cols].reset_index(drop=True)
