"""The observed side of a fit: which rows form a condition, and the model set up for each.

A *condition* of a fit is a group of the observed table's rows sharing the values of the
columns ``by``: by default the paper's design, ``("pace", "metronome")``, but any
grouping works, e.g. ``("condition",)`` holding a group name ("PD") or an age band
("age 3.0-6.1 y"). :func:`split_conditions` checks the table and splits it;
:func:`leading_columns` gives the columns that name a condition in the results tables
(docs/method.md §4).

Examples
--------
>>> obs = pd.DataFrame({"subject": ["1", "2", "3"], "condition": ["old", "young", "old"],
...                     "n_strides": 500, "mean_s": [1.0, 0.8, 1.2], "h0": -0.1})
>>> conds = split_conditions(obs, ("h0",), SCPGParams(), 2, by=("condition",))
>>> [(c.label, round(c.f0, 3), c.lengths) for c in conds]
[('old', 0.909, (500, 500)), ('young', 1.25, (500, 500))]
>>> conds[1].params.f0n == conds[1].f0  # no pace in by: each group at its own pace
True
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import pandas as pd

from gaitfractal._progress import Progress
from gaitfractal.conditions import sort_conditions, walk_name
from gaitfractal.fit._constants import check_stats
from gaitfractal.fit._table import check_base_params, refine_grid
from gaitfractal.model import SCPGParams
from gaitfractal.paper import PAPER_A
from gaitfractal.settings import ModelSettings

__all__ = ["DEFAULT_BY", "ConditionData", "check_by", "data_f0n", "leading_columns", "model_base",
           "split_conditions"]

#: The paper's design: a condition is a pace walked free or with the metronome.
DEFAULT_BY = ("pace", "metronome")

#: Separator of the values of a multi-column grouping in its ``condition`` label.
LABEL_SEP = ", "


def check_by(by: str | Sequence[str]) -> tuple[str, ...]:
    """The grouping columns as a tuple; ValueError for an empty or repeated list.

    Examples
    --------
    >>> check_by("condition"), check_by(["pace", "metronome"])
    (('condition',), ('pace', 'metronome'))
    """
    out = (by,) if isinstance(by, str) else tuple(by)
    if not out or not all(isinstance(c, str) and c for c in out):
        raise ValueError(f"by must name one or more columns of the observed table, got {by!r}; "
                         f"e.g. {DEFAULT_BY} or ('condition',).")
    if len(set(out)) != len(out):
        raise ValueError(f"by has duplicates: {out}; list each column once.")
    if "subject" in out:
        raise ValueError("by must not contain 'subject': each condition is fitted over its "
                         "subjects (use the per-subject fits instead).")
    return out


def _label(by: tuple[str, ...], key: tuple[Any, ...]) -> str:
    if by == DEFAULT_BY:
        return f"{key[0]}-{walk_name(key[1])}"
    return LABEL_SEP.join(str(v) for v in key)


@dataclass(frozen=True, eq=False)
class ConditionData:
    """The observed side of one condition, and the model set up to match it.

    Attributes
    ----------
    pace, metronome
        The condition's pace and walk type when ``by`` has those columns, else None.
    observed : DataFrame
        Its rows of the observed table (one per subject, sorted by subject).
    params : SCPGParams
        The shared parameters with f0 = 1 / (mean over subjects of the mean stride) and,
        when ``by`` has no ``pace`` column, f0n = f0 (the group walks at its own
        self-selected pace, so r0 = r0n).
    lengths : tuple of int
        One series length per seed: the subjects' raw lengths in turn (simulated series
        are cleaned as the records were, so they start at the records' raw length).
    key : tuple
        The values of the ``by`` columns (the key of :attr:`CohortFit.fits`).
    by : tuple of str
        The grouping columns.
    """

    pace: str | None
    metronome: bool | None
    observed: pd.DataFrame
    params: SCPGParams
    lengths: tuple[int, ...]
    key: tuple[Any, ...] = ()
    by: tuple[str, ...] = DEFAULT_BY

    @property
    def f0(self) -> float:
        return self.params.f0

    @property
    def label(self) -> str:
        """``"slow-free"`` for the paper's design, else the by-values joined."""
        return _label(self.by, self.key)


def leading_columns(cond: ConditionData) -> dict[str, Any]:
    """The columns naming a condition in the results tables.

    The paper's design keeps its ``pace, metronome`` columns (``cohort_tables`` adds the
    ``condition`` label, as it always has); any other grouping gets a ``condition``
    label first (unless ``by`` is that very column), then its ``by`` columns.
    """
    if cond.by == DEFAULT_BY:
        return {"pace": cond.pace, "metronome": cond.metronome}
    cols: dict[str, Any] = {} if "condition" in cond.by else {"condition": cond.label}
    cols.update(zip(cond.by, cond.key, strict=True))
    return cols


def paper_A(cond: ConditionData) -> float | None:
    """The paper's A of the condition, or None when ``by`` is not the pace/metronome design
    (no ``paper_A`` column then)."""
    if cond.pace is None or cond.metronome is None:
        return None
    return PAPER_A.get((cond.pace, cond.metronome), float("nan"))


def _prepare_observed(observed: pd.DataFrame, stats: tuple[str, ...],
                      by: tuple[str, ...]) -> pd.DataFrame:
    if not isinstance(observed, pd.DataFrame):
        raise ValueError(f"observed must be a DataFrame, got {type(observed).__name__}.")
    keys = ", ".join(("subject", *by))
    if observed.empty:
        raise ValueError(
            f"observed is empty; pass one row per ({keys}) with columns "
            f"{keys}, n_strides, mean_s, {', '.join(stats)}."
        )
    obs = observed.copy()
    need = ["subject", *by, "n_strides", "mean_s", *stats]
    missing = [c for c in need if c not in obs.columns]
    if missing:
        raise ValueError(f"observed lacks columns {missing}; required: {need}.")
    if obs.duplicated(["subject", *by]).any():
        raise ValueError(f"observed has duplicate ({keys}) rows; keep one each.")
    if "metronome" in by:
        met = obs["metronome"]
        if not (met.dtype == bool or met.isin([0, 1]).all()):
            raise ValueError(
                f"observed.metronome must be boolean (or 0/1), got values "
                f"{sorted(set(met))[:4]}; convert it, e.g. observed.metronome == 'metronome'."
            )
        obs["metronome"] = met.astype(bool)
    empty = [c for c in by if obs[c].isna().any()]
    if empty:
        raise ValueError(f"observed has missing values in the grouping columns {empty}; "
                         "fill or drop those rows.")
    return obs


def _plain(column: str, value: Any) -> Any:
    """A by-value as a plain Python object (the metronome flag as a bool)."""
    if column == "metronome":
        return bool(value)
    return value.item() if isinstance(value, np.generic) else value


def split_conditions(observed: pd.DataFrame, stats: Sequence[str], base: SCPGParams,
                     n_seeds: int, *, by: str | Sequence[str] = DEFAULT_BY
                     ) -> list[ConditionData]:
    """Check the observed table and split it by condition.

    Parameters
    ----------
    observed : DataFrame
        One row per (subject, condition): subject, the ``by`` columns, n_strides, mean_s
        and the ``stats`` columns (``n_raw`` optional).
    stats : sequence of str
    base : SCPGParams
        The shared parameters; f0 (and, without a ``pace`` column in ``by``, f0n) is set
        per condition.
    n_seeds : int
        Number of simulation seeds (one series length per seed).
    by : str or sequence of str, default ("pace", "metronome")
        The columns whose values define a condition.

    Returns
    -------
    list of ConditionData
        The paper's design in the paper's order (free before metronome, slow to fast);
        any other grouping in the order of first appearance in ``observed``.

    Notes
    -----
    Per condition, f0 = 1 / (mean over subjects of the mean stride) and the seeds' series
    lengths cycle through the subjects' lengths (seed i gets the length of subject
    i mod n_subjects), so the ensemble has the cohort's mix of lengths. The lengths are
    the raw ones (``n_raw``, before cleaning) where the table has them, since every
    simulated series is cleaned as the records were; else ``n_strides``.
    Without ``pace`` in ``by`` a condition walks at its own self-selected pace, so its
    f0n is set to its f0 and r0 = r0n (the r0 law's detuning term vanishes).
    """
    check_base_params(base)
    cols = check_by(by)
    obs = _prepare_observed(observed, check_stats(stats), cols)
    if cols == DEFAULT_BY:
        keys = [tuple(k) for k in sort_conditions(obs.groupby(list(cols)).groups)]
    else:
        keys = list(dict.fromkeys(obs[list(cols)].itertuples(index=False, name=None)))
    out = []
    for key in keys:
        sel = np.logical_and.reduce([(obs[c] == v).to_numpy() for c, v in zip(cols, key,
                                                                                strict=True)])
        grp = obs[sel].sort_values("subject")
        means = grp["mean_s"].to_numpy(dtype=float)
        if not np.all(np.isfinite(means)) or np.any(means <= 0):
            raise ValueError("observed mean stride must be finite and positive.")
        lengths = grp["n_raw" if "n_raw" in grp.columns else "n_strides"].to_numpy()
        cyc = tuple(int(lengths[i % lengths.size]) for i in range(n_seeds))
        f0 = 1.0 / float(means.mean())
        params = dataclasses.replace(base, f0=f0)
        if "pace" not in cols:
            params = dataclasses.replace(params, f0n=f0)
        values = {c: _plain(c, v) for c, v in zip(cols, key, strict=True)}
        out.append(ConditionData(values.get("pace"), values.get("metronome"), grp, params, cyc,
                                 key=tuple(values.values()), by=cols))
    return out


def fit_conditions(
    conds: Sequence[ConditionData],
    *,
    simulate: Callable[[ConditionData, Any], pd.DataFrame],
    fit: Callable[..., Any],
    fit_subjects: Callable[..., pd.DataFrame] | None,
    refine: int,
    sort_by: Sequence[str],
    rng: np.random.Generator,
    row: Callable[[ConditionData], dict[str, Any]] = lambda cond: {},
    detail: Callable[[ConditionData, Any], str] = lambda cond, fit: cond.label,
    log: Callable[[str], None] | None = None,
) -> tuple[dict[tuple, Any], pd.DataFrame, pd.DataFrame, pd.DataFrame]:
    """Fit every condition in turn: coarse table, refinement in A, fit, subjects.

    The driver of :func:`~gaitfractal.fit.fit_cohort` (A alone) and
    :func:`~gaitfractal.fit.fit_surface_cohort` (A with r0n and C).

    Parameters
    ----------
    conds : sequence of ConditionData
        From :func:`split_conditions`.
    simulate : callable
        ``simulate(cond, A_values)``: the simulation table of a condition, on the coarse
        grid when ``A_values`` is None, else on those values of A (the refinement).
    fit : callable
        ``fit(observed, table, n_boot=..., rng=...)`` (``n_boot=0``: the coarse fit;
        otherwise the configured number); returns a result with ``A`` and ``as_row()``.
    fit_subjects : callable or None
        ``fit_subjects(observed, table, rng=...)``: the per-subject table; None skips it.
    refine : int
        Points added per grid interval next to the coarse fit (0: none).
    sort_by : sequence of str
        Sort order of a refined table (the grid's parameters, then seed).
    rng : numpy.random.Generator
        One child generator per condition (``rng.spawn``) drives its fits in order.
    row : callable
        Extra columns of a condition's row, after f0 (e.g. f0n).
    detail : callable
        ``detail(cond, result)``: the progress line's text.
    log : callable, optional

    Returns
    -------
    fits : dict
        By-values -> result.
    conditions, subjects, table : DataFrame
        One row per condition (naming columns, f0, ``row``, paper_A where it applies,
        the result's row); the per-subject fits with the naming columns first; every
        condition's simulation table with its naming columns and f0.
    """
    children = rng.spawn(len(conds))
    progress = Progress(len(conds), "fit (conditions)", log)
    fits: dict[tuple, Any] = {}
    cond_rows, subj_tables, tables = [], [], []
    for cond, child in zip(conds, children, strict=True):
        grp, lead = cond.observed, leading_columns(cond)
        table = simulate(cond, None)
        if refine:
            coarse = fit(grp, table, n_boot=0, rng=child)
            extra = refine_grid(table, coarse.A, points_per_interval=refine)
            if extra.size:
                table = pd.concat([table, simulate(cond, extra)])
                table = table.sort_values(list(sort_by), kind="stable").reset_index(drop=True)
        result = fit(grp, table, rng=child)
        fits[cond.key] = result
        pa = paper_A(cond)
        cond_rows.append({**lead, "f0": cond.f0, **row(cond),
                          **({} if pa is None else {"paper_A": pa}), **result.as_row()})
        if fit_subjects is not None:
            sub = fit_subjects(grp, table, rng=child)
            for name, value in reversed(lead.items()):
                sub.insert(0, name, value)
            subj_tables.append(sub)
        tables.append(table.assign(**lead, f0=cond.f0))
        progress.step(detail=detail(cond, result))
    subjects = pd.concat(subj_tables, ignore_index=True) if subj_tables else pd.DataFrame()
    return fits, pd.DataFrame(cond_rows), subjects, pd.concat(tables, ignore_index=True)


def data_f0n(observed: pd.DataFrame) -> float:
    """f0n read from the data: 1 / (mean over subjects of the normal free walks' mean stride).

    Examples
    --------
    >>> obs = pd.DataFrame({"pace": ["normal", "normal", "slow"],
    ...                     "metronome": [False, False, False], "mean_s": [1.0, 1.2, 1.4]})
    >>> round(data_f0n(obs), 4)
    0.9091
    """
    rows = observed[(observed.pace == "normal") & ~observed.metronome.astype(bool)]
    if rows.empty:
        raise ValueError("scpg_f0n_from_data=true needs normal-pace free walks in the data; "
                         "set scpg_f0n instead")
    return 1.0 / float(rows["mean_s"].mean())


def model_base(observed: pd.DataFrame, model: ModelSettings,
               by: Sequence[str] = DEFAULT_BY) -> SCPGParams:
    """The shared parameters of a fit to ``observed``: the model settings, with f0n from
    the data when ``model.f0n_from_data``. Without ``pace`` in ``by`` each condition gets
    f0n = its own f0 (:func:`split_conditions`), so f0n is not read from the data."""
    base = SCPGParams(**model.overrides())
    if model.f0n_from_data and "pace" in check_by(by):
        return dataclasses.replace(base, f0n=data_f0n(observed))
    return base
