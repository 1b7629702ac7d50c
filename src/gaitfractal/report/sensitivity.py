"""One-at-a-time sensitivity of the results to the estimator and cleaning choices.

The variants (:func:`~gaitfractal.report.parse_variants`, config
``sensitivity_variants``) each change one ``holder_*``, ``clean_*`` or ``recorder_hz``
key from the run's configuration. For each,
every record is read from its raw files and every saved series of the paper-setting model
ensembles is taken as simulated, and both are processed again with the variant's settings
(:func:`summarise_series`, the one path :func:`~gaitfractal.estimators.process`). The
pure functions below then turn the per-series summaries into one tidy table
(:func:`sensitivity_table`): per variant and condition the cohort mean of h0 and sigma and
its shift from the default, beside the between-subject SE of the default; and per
published number (Figures 3, 4, 5 data; 9, 10 model at the paper's settings) the
reproduced value, its shift and every verdict column of
:func:`~gaitfractal.report.reproduction.reproduction_table`, with the default's verdicts
and whether any flipped (docs/method.md §6).

What is not recomputed per variant: the surrogates (the single-subject figures keep the
default run's fGn-surrogate SDs as their uncertainties), the figure subject (the default
run's), and anything of the fit (the fitted-setting rows of the reproduction table would
need a refit per variant and are left out).
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from typing import Any

import numpy as np
import pandas as pd
from numpy.typing import ArrayLike

from gaitfractal.conditions import PACES, WALKS, pace_rank, walk_name
from gaitfractal.estimators.reproduction import reproduced_values
from gaitfractal.estimators.summary import process
from gaitfractal.paper import FIGURES
from gaitfractal.report._variants import DEFAULT, Variant
from gaitfractal.report.reproduction import reproduction_table
from gaitfractal.settings import AnalysisSettings, CleaningSettings

__all__ = [
    "cohort_shifts",
    "sensitivity_markdown",
    "sensitivity_table",
    "summarise_series",
    "variant_reproduction",
    "verdict_columns",
    "verdict_shifts",
    "walk_of",
]

#: Statistics of one series kept in a variant's summary table.
SERIES_STATS = ("n_raw", "n_strides", "h0", "sigma", "h_mean", "h_sd", "n_h", "hbar")

#: Per-condition statistics of :func:`cohort_shifts`.
COHORT_QUANTITIES = ("h0", "sigma", "n_strides")

#: Columns of :func:`sensitivity_table` before the verdict columns.
TABLE_COLUMNS = ["variant", "key", "value", "statistic", "source", "setting", "figure",
                 "pace", "walk", "quantity", "n", "estimate", "uncertainty",
                 "default_estimate", "default_uncertainty", "shift", "shift_in_u", "paper"]


# --- per-series summaries of one variant ----------------------------------------------
def summarise_series(series: Iterable[tuple[Mapping[str, Any], ArrayLike, ArrayLike | None,
                                            bool]],
                     cleaning: CleaningSettings, analysis: AnalysisSettings
                     ) -> tuple[pd.DataFrame, pd.DataFrame]:
    """Process every series of a variant as the pipeline does, without DFA.

    Parameters
    ----------
    series : iterable of (meta, interval_s, time_s, simulated)
        ``meta`` is copied into the series' row and must hold ``series`` (an id unique
        among the series); ``time_s`` may be None; ``simulated`` marks a model series
        (quantised at ``cleaning.recorder_hz`` first).
    cleaning, analysis : CleaningSettings, AnalysisSettings
        The variant's settings (``recorder_hz`` resolved).

    Returns
    -------
    summary : DataFrame
        One row per series: ``meta`` and :data:`SERIES_STATS`.
    h : DataFrame
        series, h: the local exponents of each series.
    """
    rows, frames = [], []
    for meta, interval, time, simulated in series:
        out = process(interval, cleaning, analysis, time_s=time, simulated=simulated,
                      dfa=False)
        rows.append({**meta, **{k: out.summary[k] for k in SERIES_STATS}})
        frames.append(pd.DataFrame({"series": meta["series"], "h": out.result.h}))
    h = (pd.concat(frames, ignore_index=True) if frames
         else pd.DataFrame({"series": [], "h": []}))
    return pd.DataFrame(rows), h


def variant_reproduction(summary: pd.DataFrame, h: pd.DataFrame, records: pd.DataFrame,
                         default_summary: pd.DataFrame, subject: str, *, bin_width: float,
                         n_boot: int, rng: np.random.Generator, k: float,
                         alpha: float) -> pd.DataFrame:
    """The reproduction table of one variant: data figures and paper-setting model.

    Parameters
    ----------
    summary, h : DataFrame
        The variant's :func:`summarise_series` outputs: data rows (source "data",
        series = record) and model rows (source "model", pace, walk, h0, sigma); without
        model rows the model figures are left out.
    records : DataFrame
        The records table.
    default_summary : DataFrame
        The default run's Hölder summary (record, h0_fgn_sd, sigma_fgn_sd): the
        single-subject figures' uncertainties are not recomputed per variant.
    subject : str
        The default run's figure subject.
    bin_width : float
        The variant's histogram bin.
    n_boot, rng, k, alpha
        As the run's reproduction table (the same stream gives common random numbers
        across variants; ``k`` and ``alpha``: config ``reproduction_k`` and
        ``reproduction_alpha``).

    Returns
    -------
    DataFrame
        :func:`~gaitfractal.report.reproduction.reproduction_table` of the variant.
    """
    data = set(summary.loc[summary.source == "data", "series"])
    missing = sorted(set(records.record) - data)
    if missing:
        raise ValueError(f"no summary for records {missing}")
    by = {s: g.h.to_numpy() for s, g in h.groupby("series", sort=False)}
    h_by_record = {r: by.get(r, np.array([])) for r in records.record}
    model = summary[summary.source == "model"]
    ensembles = ({"paper": [model[model.pace == p] for p in PACES]} if len(model) else {})
    # the variant's own h0 and sigma per record, the default's estimator noise
    own = summary.loc[summary.source == "data", ["series", "h0", "sigma"]].rename(
        columns={"series": "record"})
    noise = default_summary[["record", "h0_fgn_sd", "sigma_fgn_sd"]].merge(own, on="record")
    values, joint = reproduced_values(h_by_record, records, noise, subject, ensembles,
                                      bin_width=bin_width, n_boot=n_boot, rng=rng, k=k)
    return reproduction_table(values, joint, k=k, alpha=alpha)


# --- aggregation ----------------------------------------------------------------------
def _variant_columns(variants: Sequence[Variant]) -> pd.DataFrame:
    return pd.DataFrame({"variant": [v.name for v in variants],
                         "key": [v.key for v in variants],
                         "value": [v.value for v in variants],
                         "_order": range(len(variants))})


def cohort_shifts(summaries: pd.DataFrame, variants: Sequence[Variant]) -> pd.DataFrame:
    """Cohort means per condition of every variant, and their shifts from the default.

    Parameters
    ----------
    summaries : DataFrame
        Per-series rows of all variants: variant, source ("data" or "model"), pace,
        walk and the :data:`COHORT_QUANTITIES` columns (NaN rows are ignored).
    variants : sequence of Variant
        In report order; must include the default.

    Returns
    -------
    DataFrame
        One row per variant, source, condition and quantity: n (series averaged),
        estimate (their mean), uncertainty (SE of the mean, SD / sqrt(n): between
        subjects for the data, between seeds for the model), default_estimate,
        default_uncertainty, shift (estimate - default), shift_in_u (shift over the
        default's SE).
    """
    if DEFAULT not in {v.name for v in variants}:
        raise ValueError("the variants must include the default")
    keys = ["variant", "source", "pace", "walk"]
    rows = []
    for (name, source, pace, walk), g in summaries.groupby(keys, sort=False):
        for q in COHORT_QUANTITIES:
            x = g[q].dropna().to_numpy(dtype=float)
            n = x.size
            rows.append({"variant": name, "source": source, "pace": pace, "walk": walk,
                         "quantity": q, "n": n, "estimate": x.mean() if n else np.nan,
                         "uncertainty": x.std(ddof=1) / np.sqrt(n) if n > 1 else np.nan})
    table = pd.DataFrame(rows)
    ref = table[table.variant == DEFAULT].drop(columns=["variant", "n"]).rename(
        columns={"estimate": "default_estimate", "uncertainty": "default_uncertainty"})
    table = table.merge(ref, on=["source", "pace", "walk", "quantity"], how="left")
    table["shift"] = table.estimate - table.default_estimate
    table["shift_in_u"] = table["shift"] / table.default_uncertainty
    table["statistic"] = "cohort mean"
    table["setting"] = np.where(table.source == "data", "data", "paper")
    return table


def verdict_columns(table: pd.DataFrame) -> list[str]:
    """The verdict columns of a reproduction table: every column named ``verdict*``, and
    the joint verdict of each figure."""
    return [c for c in table.columns
            if str(c).startswith("verdict") or str(c) == "joint_verdict"]


def verdict_shifts(reproductions: Mapping[str, pd.DataFrame]) -> pd.DataFrame:
    """Each variant's reproduced values and verdicts beside the default's.

    Parameters
    ----------
    reproductions : mapping variant name -> DataFrame
        :func:`variant_reproduction` of every variant, the default included. Whatever
        verdict columns ``reproduction_table`` gives are carried: each as it is, as
        ``default_<column>``, and ``flipped`` is True where any of them differs.

    Returns
    -------
    DataFrame
        One row per variant and published number: statistic ("Figure N"), source,
        setting, figure, pace, walk, quantity, estimate, uncertainty, default_estimate,
        default_uncertainty, shift, shift_in_u (over the default's uncertainty), paper,
        d_over_u and default_d_over_u (|reproduced - paper| / uncertainty, what the
        verdict compares with k), the verdict columns, their defaults, flipped.
    """
    if DEFAULT not in reproductions:
        raise ValueError("the reproductions must include the default")
    ref = reproductions[DEFAULT]
    verdicts = verdict_columns(ref)
    on = [c for c in ("figure", "gait", "quantity", "setting") if c in ref.columns]
    ref = ref[on + ["reproduced", "uncertainty"] + verdicts].rename(columns={
        "reproduced": "default_estimate", "uncertainty": "default_uncertainty",
        **{c: f"default_{c}" for c in verdicts}})
    frames = []
    for name, rep in reproductions.items():
        t = rep.merge(ref, on=on, how="left").rename(columns={
            "reproduced": "estimate", "gait": "pace"})
        t.insert(0, "variant", name)
        frames.append(t)
    table = pd.concat(frames, ignore_index=True)
    table["shift"] = table.estimate - table.default_estimate
    table["shift_in_u"] = table["shift"] / table.default_uncertainty
    # |reproduced - paper| in units of the uncertainty, the number a verdict compares
    # with k: a flip from near k to near k is marginal, one from far to near is not
    table["d_over_u"] = (table.estimate - table.paper).abs() / table.uncertainty
    table["default_d_over_u"] = ((table.default_estimate - table.paper).abs()
                                 / table.default_uncertainty)
    table["statistic"] = [f"Figure {int(f)}" for f in table.figure]
    table["source"] = np.where(table.setting.isin(["paper", "fitted"]), "model", "data")
    table["walk"] = [FIGURES[int(f)].condition_walk for f in table.figure]
    flipped = np.zeros(len(table), dtype=bool)
    for c in verdicts:
        flipped |= (table[c].astype(str) != table[f"default_{c}"].astype(str)).to_numpy()
    table["flipped"] = flipped
    return table


def sensitivity_table(variants: Sequence[Variant], cohort: pd.DataFrame,
                      verdicts: pd.DataFrame | None = None) -> pd.DataFrame:
    """The tidy sensitivity table: the cohort rows, then the published numbers' rows.

    Parameters
    ----------
    variants : sequence of Variant
        The report order; each row gets its variant's key and value.
    cohort : DataFrame
        :func:`cohort_shifts`.
    verdicts : DataFrame, optional
        :func:`verdict_shifts` (absent for a database without the paper's design).

    Returns
    -------
    DataFrame
        :data:`TABLE_COLUMNS`, then d_over_u, default_d_over_u, the verdict columns,
        their ``default_`` columns and ``flipped`` when there are verdicts; sorted by
        variant, statistic, source, figure, walk, pace, quantity.
    """
    parts = [cohort] + ([verdicts] if verdicts is not None and len(verdicts) else [])
    table = pd.concat(parts, ignore_index=True)
    table = table.drop(columns=[c for c in ("key", "value") if c in table.columns]).merge(
        _variant_columns(variants), on="variant", how="inner")
    extra = []
    if verdicts is not None and len(verdicts):
        v = verdict_columns(verdicts)
        extra = ["d_over_u", "default_d_over_u"] + v + [f"default_{c}" for c in v] + [
            "flipped"]
        table["flipped"] = table["flipped"].astype("boolean")
    for c in TABLE_COLUMNS:
        if c not in table.columns:
            table[c] = np.nan
    table = table.assign(
        _s=[0 if s == "cohort mean" else 1 for s in table.statistic],
        _src=[0 if s == "data" else 1 for s in table.source],
        _f=table.figure.fillna(0),
        _p=[pace_rank(p) if p in PACES else 9 for p in table.pace],
        _w=[WALKS.index(w) if w in WALKS else 9 for w in table.walk],
        _q=[("h0", "sigma", "n_strides").index(q) if q in ("h0", "sigma", "n_strides")
            else 9 for q in table.quantity])
    table = table.sort_values(["_order", "_s", "_src", "_f", "_w", "_p", "_q"])
    return table[TABLE_COLUMNS + extra].reset_index(drop=True)


# --- Markdown summary -----------------------------------------------------------------
def _cell(text: object) -> str:
    """Text for a Markdown table cell (verdicts such as "|d| <= 2 u" hold pipes)."""
    return str(text).replace("|", "\\|")


def _fmt(x: float, digits: int = 3) -> str:
    return "n/a" if pd.isna(x) else f"{x:+.{digits}f}"


def sensitivity_markdown(table: pd.DataFrame, *, database: str,
                         notes: Sequence[str] = ()) -> str:
    """A Markdown summary of :func:`sensitivity_table`.

    Which variants move the data's cohort h0 or sigma by more than the default's
    between-subject SE in some condition, the largest shifts, and which verdicts flip.
    """
    names = list(dict.fromkeys(table.variant))
    variants = [n for n in names if n != DEFAULT]
    cohort = table[(table.statistic == "cohort mean") & (table.source == "data")]
    model = table[(table.statistic == "cohort mean") & (table.source == "model")]
    figures = table[table.statistic != "cohort mean"]
    verdicts = [c for c in verdict_columns(table)]
    has_model, has_verdicts = len(model) > 0, len(figures) > 0 and bool(verdicts)
    lines = [f"# Sensitivity to the estimator and cleaning choices: {database}", "",
             f"{len(variants)} variants, each changing one key from the run's "
             "configuration (docs/method.md §6). Shifts are of the cohort mean over "
             "subjects (data) or seeds (paper-setting model) per condition, against the "
             "default run's SE of that mean (between subjects, or between seeds).", ""]
    header = "| variant | largest data h0 shift | largest data sigma shift | " \
             "data conditions beyond 1 SE | kept strides (mean change per record) |"
    sep = "|---|---|---|---|---|"
    if has_model:
        header += " largest model h0 / sigma shift (paper settings) |"
        sep += "---|"
    if has_verdicts:
        header += " verdicts flipped |"
        sep += "---|"
    lines += [header, sep]
    moved: dict[str, list[str]] = {"h0": [], "sigma": []}
    for name in variants:
        cells = [f"`{name}`"]
        c = cohort[cohort.variant == name]
        beyond = []
        for q in ("h0", "sigma"):
            cq = c[c.quantity == q]
            if cq["shift"].notna().any():
                i = cq["shift"].abs().idxmax()
                r = cq.loc[i]
                cells.append(f"{_fmt(r['shift'])} ({r.shift_in_u:+.1f} SE, "
                             f"{r.pace}-{r.walk})")
            else:
                cells.append("n/a")
            over = int((cq.shift_in_u.abs() > 1).sum())
            beyond.append(f"{q} {over}/{len(cq)}")
            if over:
                moved[q].append(name)
        cells.append(", ".join(beyond))
        ns = c[c.quantity == "n_strides"]
        cells.append(f"{ns['shift'].mean():+.0f}" if len(ns) else "n/a")
        if has_model:
            m = model[model.variant == name]
            parts = []
            for q in ("h0", "sigma"):
                mq = m[(m.quantity == q) & m["shift"].notna()]
                parts.append(_fmt(mq.loc[mq["shift"].abs().idxmax(), "shift"]) if len(mq)
                             else "n/a")
            cells.append(" / ".join(parts))
        if has_verdicts:
            f = figures[figures.variant == name]
            cells.append(str(int(f.flipped.fillna(False).astype(bool).sum())))
        lines.append("| " + " | ".join(cells) + " |")
    lines.append("")
    for q in ("h0", "sigma"):
        what = ", ".join(f"`{n}`" for n in moved[q]) or "none"
        lines.append(f"- Choices that move the data's cohort {q} by more than one SE in "
                     f"at least one condition: {what}.")
    if has_verdicts:
        main = verdicts[0]
        ref = figures[figures.variant == DEFAULT]
        ok = ref[main].astype(str).str.startswith("reproduced").sum()
        lines += ["", f"Default: {ok} of {len(ref)} published numbers reproduced "
                  f"(`{main}`; Figures 3, 4, 5 data and 9, 10 model at the paper's "
                  "settings; the fitted-setting rows need a refit per variant and are "
                  "left out).", ""]
        flips = figures[(figures.variant != DEFAULT) & figures.flipped.fillna(False)
                        .astype(bool)]
        if len(flips):
            lines += ["Verdicts that flip (|d|/u: the distance from the paper in units of "
                      "the number's uncertainty u, which the verdict compares with "
                      "`reproduction_k`; a flip between values close to k is marginal):",
                      "",
                      "| variant | figure | gait | quantity | default | variant | "
                      "\\|d\\|/u default -> variant | "
                      + " | ".join(f"`{c}`" for c in verdicts) + " |",
                      "|---|---|---|---|---|---|---|" + "---|" * len(verdicts)]
            for r in flips.itertuples(index=False):
                rr = r._asdict()
                cells = [f"`{r.variant}`", r.statistic, r.pace, str(r.quantity),
                         f"{r.default_estimate:.3f}", f"{r.estimate:.3f}",
                         f"{r.default_d_over_u:.2f} -> {r.d_over_u:.2f}"]
                cells += [_cell(f"{rr[f'default_{c}']} -> {rr[c]}")
                          if str(rr[c]) != str(rr[f"default_{c}"]) else "same"
                          for c in verdicts]
                lines.append("| " + " | ".join(cells) + " |")
        else:
            lines.append("No verdict flips under any variant.")
    else:
        lines += ["", "No paper verdicts: this database has no pace design (the "
                  "published numbers are of the paper's paced walks)."]
    kept = ("the surrogates (Figures 3 and 5 keep the default run's fGn-surrogate SDs), "
            "the figure subject, the DFA exponent and the fit (so no fitted-setting rows)"
            if has_verdicts else "the surrogates and the DFA exponent")
    lines += ["", "## Notes", "", f"- Not recomputed per variant: {kept}."]
    lines += [f"- {n}" for n in notes]
    return "\n".join(lines).rstrip() + "\n"


def walk_of(metronome: object) -> str:
    """Walk name of a records-table ``metronome`` value (bool or text)."""
    if isinstance(metronome, str):
        metronome = metronome.strip().lower() == "true"
    return walk_name(bool(metronome))
