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

__all__ = ["cohort_truth", "mrw_increments", "render_two_column", "simulate_cohort",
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


def mrw_increments(eps: NDArray[np.float64], lam2: float, rng: np.random.Generator, *,
                   integral_scale: int | None = None) -> NDArray[np.float64]:
    """Increments of a multifractal random walk (Bacry, Delour & Muzy), a known multifractal.

    A ground truth of the multifractality check (docs/method.md §5; E. Bacry, J. Delour,
    J.-F. Muzy, Phys. Rev. E 64, 026103 (2001)).

    Parameters
    ----------
    eps : NDArray, shape (n,)
        The Gaussian factor, n >= 2: fGn of Hurst exponent H (e.g.
        :func:`gaitfractal.estimators.fgn_davies_harte`; H = 0.5, white, for the walk
        of the reference).
    lam2 : float
        Intermittency lambda^2 >= 0: for H = 0.5 the walk has zeta(q) = (H + lam2) q -
        lam2 q^2 / 2, hence log-cumulants c1 = H + lam2 and c2 = -lam2 (lam2 = 0: eps).
    rng : numpy.random.Generator
        Source of the log-volatility.
    integral_scale : int, optional
        Correlation length L of the log-volatility (default n).

    Returns
    -------
    x : NDArray, shape (n,)
        eps_k exp(omega_k): omega Gaussian with covariance lam2 ln(L / (|k| + 1)) for
        |k| < L (0 beyond) and mean -Var(omega), drawn by circulant embedding (negative
        eigenvalues of the truncated log kernel, small, are set to 0).

    Examples
    --------
    >>> from gaitfractal.estimators import fgn_davies_harte, log_cumulants
    >>> from gaitfractal.settings import MultifractalSettings
    >>> rng = np.random.default_rng(0)
    >>> x = mrw_increments(fgn_davies_harte(4096, 0.5, rng), 0.08, rng)
    >>> bool(log_cumulants(x, **MultifractalSettings().leader_kwargs()).c[1, 0] < -0.03)
    True
    """
    eps = np.asarray(eps, dtype=float)
    if eps.ndim != 1 or eps.size < 2 or not np.isfinite(eps).all():
        raise ValueError(f"eps must be a finite 1-d series of at least 2 values, got shape "
                         f"{eps.shape}.")
    if not (np.isfinite(lam2) and lam2 >= 0):
        raise ValueError(f"lam2 must be >= 0, got {lam2!r}.")
    if not isinstance(rng, np.random.Generator):
        raise ValueError(f"rng must be a numpy.random.Generator, got {type(rng).__name__}.")
    n = eps.size
    scale = n if integral_scale is None else integral_scale
    if isinstance(scale, bool) or not isinstance(scale, int | np.integer) or scale < 1:
        raise ValueError(f"integral_scale must be a positive integer, got {integral_scale!r}.")
    if lam2 == 0:
        return eps
    k = np.arange(n + 1, dtype=float)
    cov = np.where(k < scale, lam2 * np.log(scale / (k + 1.0)), 0.0)
    row = np.concatenate([cov, cov[-2:0:-1]])
    lam = np.clip(np.fft.fft(row).real, 0.0, None)
    z = rng.standard_normal(row.size) + 1j * rng.standard_normal(row.size)
    omega = np.fft.fft(np.sqrt(lam / row.size) * z).real[:n]
    return eps * np.exp(omega - cov[0])
