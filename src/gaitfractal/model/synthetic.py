"""A synthetic stand-in for ``umwdb``: a cohort simulated by the SCPG model, with known truth.

Each subject gets its own pace frequencies and forcing amplitudes, jittered around the
paper's settings; the free and metronome walks at one pace share a frequency series, as
in the paper. The series are rendered as umwdb-like text files (``data/<subject>[m]<s|n|f>
.txt``: heel-strike time, stride interval) with warm-up and a few pauses, so that the
demo goes through the same verification, parsing and cleaning code as real data.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pandas as pd
from numpy.typing import NDArray

from gaitfractal.conditions import PACES, WALKS, is_metronome, record_id
from gaitfractal.data.cleaning import quantise
from gaitfractal.model._ensemble import paired_series
from gaitfractal.model.scpg import paper_params
from gaitfractal.paper import PACE_F0, PAPER_A, PAPER_LENGTHS

__all__ = ["cohort_truth", "render_two_column", "simulate_cohort",
           "synthetic_file"]


def cohort_truth(n_subjects: int, rng: np.random.Generator, *, jitter_A: float,
                 jitter_f0: float, overrides: dict | None = None) -> pd.DataFrame:
    """Draw each subject's true parameters for the six conditions.

    Parameters
    ----------
    n_subjects : int
        Cohort size (umwdb has 10).
    rng : numpy.random.Generator
    jitter_A : float
        SD of the log-normal factor on the paper's A of each condition.
    jitter_f0 : float
        Relative SD of a subject's pace frequency around the paper's f0 (shared by the
        free and metronome walk of that pace).
    overrides : dict or None
        SCPGParams fields applied to every condition (e.g. ``{"gamma": 0.03}``).

    Returns
    -------
    DataFrame
        One row per (subject, pace, metronome): subject, pace, metronome, record, f0, A,
        A_condition (the paper's A, the cohort-level truth), r0 and the shared SCPG
        parameters.
    """
    if n_subjects < 1 or jitter_A < 0 or jitter_f0 < 0:
        raise ValueError(f"need n_subjects >= 1 and non-negative jitters, got {n_subjects}, "
                         f"{jitter_A}, {jitter_f0}")
    rows = []
    for k in range(1, n_subjects + 1):
        for pace in PACES:
            f0 = PACE_F0[pace] * (1 + jitter_f0 * rng.standard_normal())
            for metronome in (False, True):
                a_cond = PAPER_A[(pace, metronome)]
                A = a_cond * float(np.exp(jitter_A * rng.standard_normal()))
                p = paper_params(pace, metronome, **{**(overrides or {}), "f0": f0, "A": A})
                rows.append({"subject": str(k), "pace": pace, "metronome": metronome,
                             "record": record_id(str(k), pace, metronome),
                             "f0": f0, "A": A, "A_condition": a_cond, "r0": p.r0,
                             **{f.name: getattr(p, f.name) for f in dataclasses.fields(p)
                                if f.name not in ("f0", "A")}})
    return pd.DataFrame(rows)


def simulate_cohort(truth: pd.DataFrame, rng: np.random.Generator, *,
                    lengths: dict[str, int] | None = None) -> dict[str, NDArray[np.float64]]:
    """Simulate every record of ``truth`` (see :func:`cohort_truth`).

    For each subject and pace one inner-frequency series is drawn and drives both the
    free and the metronome walk (which uses its first half). Returns record -> intervals.
    """
    lengths = lengths or PAPER_LENGTHS
    out = {}
    fields = {f.name for f in dataclasses.fields(paper_params("normal", False))}
    for (_subject, pace), grp in truth.groupby(["subject", "pace"], sort=False):
        free = grp[~grp.metronome].iloc[0]
        params = {k: (v.item() if hasattr(v, "item") else v) for k, v in free.items()
                  if k in fields}
        base = paper_params(pace, False, **params)
        by_walk = {walk: grp[grp.metronome == is_metronome(walk)].iloc[0] for walk in WALKS}
        series = paired_series(base, {w: float(r.A) for w, r in by_walk.items()},
                               {"free": lengths[pace], "metronome": lengths[pace] // 2}, rng)
        out.update({r.record: series[w] for w, r in by_walk.items()})
    return out


def synthetic_file(subject: str, pace: str, metronome: bool) -> str:
    """The umwdb-like relative path of a synthetic record, ``data/<subject>[m]<p>.txt``.

    Examples
    --------
    >>> synthetic_file("3", "fast", True)
    'data/3mf.txt'
    """
    return f"data/{subject}{'m' if metronome else ''}{pace[0]}.txt"


def render_two_column(intervals: NDArray[np.float64], rng: np.random.Generator, *,
                      pauses: int, rate_hz: float,
                      pause_s: tuple[float, float] = (3.0, 8.0)) -> str:
    """Render a stride series as umwdb-like two-column text with a few artefacts.

    ``pauses`` strides (after the first 100) are replaced by pauses of ``pause_s``
    seconds, as turns and stops appear in real recordings; the heel strikes are then
    timed by a recorder sampling at ``rate_hz`` (:func:`~gaitfractal.data.quantise`, as
    PhysioNet's 300 Hz footswitch recordings; 0 = continuous), and both columns are
    written with 4 decimals (as PhysioNet's gait files).

    Examples
    --------
    >>> text = render_two_column(np.full(200, 1.0021), np.random.default_rng(0), pauses=0,
    ...                          rate_hz=300.0)
    >>> text.split()[:4]
    ['1.0033', '1.0033', '2.0033', '1.0000']
    """
    x = np.asarray(intervals, dtype=float).copy()
    if pauses:
        where = rng.choice(np.arange(100, x.size), size=pauses, replace=False)
        x[where] = rng.uniform(*pause_s, size=pauses)
    # continuous: the 4 written decimals are the only rounding, applied before summing
    t, x = quantise(x, rate_hz) if rate_hz else (np.cumsum(np.round(x, 4)), np.round(x, 4))
    return "".join(f"{a:.4f}\t{b:.4f}\n" for a, b in zip(t, x, strict=True))


