"""Paired realisations of the SCPG model and its ensembles (private; use
:mod:`gaitfractal.model`).

The paper's metronome runs reuse the free runs' frequency series with a larger A:
:func:`paired_series` draws the frequencies once and drives each walk type with its own
A; :func:`paired_batch` does so for many runs in one call of the integrator,
:func:`paired_ensemble` per seed, and :func:`ensemble_setup` gives one pace's
parameters and amplitudes (the paper's, or fitted ones).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping, Sequence

import numpy as np
import pandas as pd
from numpy.typing import NDArray

from gaitfractal.conditions import WALKS, Condition, check_pace, is_metronome
from gaitfractal.model._chain import inner_frequencies
from gaitfractal.model._oscillator import simulate_batch, simulate_from_frequencies
from gaitfractal.model.scpg import SCPGParams, paper_params
from gaitfractal.paper import PAPER_A

__all__ = ["ensemble_setup", "paired_batch", "paired_ensemble", "paired_series"]


def paired_series(
    base: SCPGParams,
    A: Mapping[str, float],
    lengths: Mapping[str, int],
    rng: np.random.Generator,
    *,
    strict: bool = True,
) -> dict[str, NDArray[np.float64] | None]:
    """One realisation of several walk types that share one inner-frequency series.

    The paper's metronome runs reuse the free runs' frequencies with a larger A: one
    series of inner frequencies, long enough for the longest walk, is drawn from ``rng``
    (:func:`inner_frequencies`) and drives every walk type with its own amplitude; a
    shorter walk uses the start of the series.

    Parameters
    ----------
    base : SCPGParams
        The pace's parameters (its A is ignored).
    A : mapping walk -> float
        Forcing amplitude per walk type, e.g. ``{"free": 1.0, "metronome": 4.0}``.
    lengths : mapping walk -> int
        Strides per walk type (after the transient).
    rng : numpy.random.Generator
        Source of the frequency series (one draw of chain and walker).
    strict : bool, default True
        False: a walk whose simulation fails (inner frequencies <= 0 or too fast for the
        RK4 step, or an oscillator that stops) maps to None instead of raising.

    Returns
    -------
    dict walk -> NDArray[float64] or None
        Stride intervals (s), in the order of ``A``.

    Examples
    --------
    >>> out = paired_series(paper_params("normal", False), {"free": 1.0, "metronome": 4.0},
    ...                     {"free": 200, "metronome": 100}, np.random.default_rng(0))
    >>> [x.size for x in out.values()]
    [200, 100]
    """
    return paired_batch([(base, A, lengths, rng)], strict=strict)[0]


def paired_batch(
    runs: Sequence[tuple[SCPGParams, Mapping[str, float], Mapping[str, int],
                         np.random.Generator]],
    *,
    strict: bool = True,
) -> list[dict[str, NDArray[np.float64] | None]]:
    """:func:`paired_series` of many runs, their walks integrated in one batch.

    Each run ``(base, A, lengths, rng)`` draws its inner frequencies from its ``rng`` in
    the order of ``runs``, exactly as :func:`paired_series` would; then every walk of
    every run goes through one :func:`~gaitfractal.model.simulate_batch` call (the
    integrator advances several series side by side), so each walk's strides equal those
    of :func:`simulate_from_frequencies` to the last bit. The runs must share mu, p, dt
    and the initial state.

    Returns
    -------
    list of dict walk -> NDArray[float64] or None
        Per run, as :func:`paired_series` returns; with ``strict`` a failing walk raises
        the error :func:`simulate_from_frequencies` gives it.

    Examples
    --------
    >>> prm = paper_params("normal", False)
    >>> runs = [(prm, {"free": 1.0, "metronome": 4.0}, {"free": 200, "metronome": 100},
    ...          np.random.default_rng(k)) for k in range(2)]
    >>> batch = paired_batch(runs)
    >>> one = paired_series(*runs[0][:3], np.random.default_rng(0))
    >>> all(np.array_equal(batch[0][w], one[w]) for w in one)
    True
    """
    walks: list[tuple[int, str, NDArray[np.float64], SCPGParams]] = []
    for r, (base, A, lengths, rng) in enumerate(runs):
        if set(A) != set(lengths):
            raise ValueError(f"A and lengths must name the same walks, got {sorted(A)} and "
                             f"{sorted(lengths)}")
        n_max = max(int(n) for n in lengths.values())
        freqs = inner_frequencies(base, n_max + base.transient, rng)
        walks.extend((r, walk, freqs[: int(lengths[walk]) + base.transient],
                      dataclasses.replace(base, A=float(a))) for walk, a in A.items())
    strides = simulate_batch([f for _, _, f, _ in walks], [q for _, _, _, q in walks])
    out: list[dict[str, NDArray[np.float64] | None]] = [{} for _ in runs]
    for (r, walk, f, q), x in zip(walks, strides, strict=True):
        if x is None and strict:
            simulate_from_frequencies(f, q)  # raises the walk's own error
            raise RuntimeError(f"walk {walk!r} of run {r} failed in the batch but not alone")
        out[r][walk] = x
    return out


def paired_ensemble(
    base: SCPGParams,
    A: Mapping[str, float],
    lengths: Mapping[str, int],
    seeds: Sequence[int],
) -> dict[tuple[int, str], NDArray[np.float64]]:
    """:func:`paired_series` for each seed (``numpy.random.default_rng(seed)``), all
    walks in one batch (:func:`paired_batch`).

    Returns
    -------
    dict (seed, walk) -> NDArray[float64]
        Stride intervals (s).
    """
    runs = [(base, A, lengths, np.random.default_rng(seed)) for seed in seeds]
    out = {}
    for seed, walks in zip(seeds, paired_batch(runs), strict=True):
        out.update({(int(seed), walk): x for walk, x in walks.items()})
    return out


def ensemble_setup(pace: str, overrides: Mapping[str, object] | None = None,
                   fitted: pd.DataFrame | None = None, *, f0n_from_data: bool = False
                   ) -> tuple[SCPGParams, dict[str, float]]:
    """The parameters and amplitudes of one pace's model ensemble.

    Parameters
    ----------
    pace : {"slow", "normal", "fast"}
    overrides : mapping, optional
        Shared :class:`SCPGParams` fields (e.g. ``ModelSettings.overrides()``).
    fitted : DataFrame, optional
        A fit table (columns condition, A, f0, and gamma, r0, C when fitted; e.g.
        ``fit_parameters.tsv``). When given, the ensemble uses the fitted A of the free
        and metronome walks and the free walk's f0, gamma, r0 and C (the metronome walk
        shares the free walk's chain); otherwise the paper's f0 and A.
    f0n_from_data : bool
        With ``fitted``: f0n is the fitted normal free walk's f0 (as the fit used it).

    Returns
    -------
    base : SCPGParams
        The pace's parameters (its A is the free walk's).
    A : dict walk -> float
        Forcing amplitude per walk type.

    Examples
    --------
    >>> base, A = ensemble_setup("normal")
    >>> A
    {'free': 1.0, 'metronome': 4.0}
    """
    check_pace(pace)
    conditions = {walk: Condition(pace, is_metronome(walk)) for walk in WALKS}
    overrides = dict(overrides or {})
    if fitted is None:
        A = {walk: PAPER_A[c.key] for walk, c in conditions.items()}
    else:
        table = fitted.set_index("condition")
        A = {walk: float(table.loc[c.label, "A"]) for walk, c in conditions.items()}
        free = table.loc[conditions["free"].label]
        overrides["f0"] = float(free["f0"])
        if f0n_from_data:
            overrides["f0n"] = float(table.loc[Condition("normal", False).label, "f0"])
        # a fit of more than A: the free walk's fitted gamma, C and chain range r0 (set as
        # r0n at f0n = f0, so that r0 is the fitted one); the metronome walk shares them
        for name in ("gamma", "C"):
            if name in table.columns:
                overrides[name] = float(free[name])
        if "r0" in table.columns:
            overrides.update(r0n=float(free["r0"]), f0n=overrides["f0"])
    return paper_params(pace, False, **overrides), A
