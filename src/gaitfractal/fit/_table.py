"""Simulation tables: the statistics of simulated series over a parameter grid and seeds.

:func:`simulation_table` spans a grid of A (the one-dimensional grid fit: a cross-check
of the inference engine, and the calibration's fit).

The expensive step of every fit is simulating and analysing series; this module does it
once per condition (:func:`simulation_table`), with common random numbers: a seed fixes
the inner-frequency series, which then drives every value of A. Everything else in
:mod:`gaitfractal.fit` is arithmetic on these tables (docs/method.md §4).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Sequence
from concurrent.futures import ProcessPoolExecutor
from numbers import Integral
from typing import Any

import numpy as np
import pandas as pd
from numpy.typing import ArrayLike, NDArray

from gaitfractal._progress import Progress
from gaitfractal._validation import check_int, check_seeds
from gaitfractal.estimators.summary import process
from gaitfractal.fit._constants import (
    _DEFAULTS,
    STATS,
)
from gaitfractal.model import SCPGParams, inner_frequencies, simulate_from_frequencies
from gaitfractal.settings import (
    AnalysisSettings,
    CleaningSettings,
)

__all__ = [
    "default_A_grid",
    "refine_grid",
    "series_statistics",
    "simulation_table",
]

def check_grid(values: ArrayLike, name: str = "A_grid") -> NDArray[np.float64]:
    arr = np.atleast_1d(np.asarray(values, dtype=float))
    if arr.ndim != 1 or arr.size < 1:
        raise ValueError(f"{name} must be a non-empty 1-D sequence, got shape {arr.shape}.")
    if not np.all(np.isfinite(arr)) or np.any(arr <= 0):
        raise ValueError(
            f"{name} must be finite and positive (it is interpolated in log), got {arr}; "
            "use e.g. default_A_grid()."
        )
    if np.any(np.diff(arr) <= 0):
        raise ValueError(
            f"{name} must be strictly increasing, got {arr}; sort it and drop duplicates "
            "(numpy.unique)."
        )
    return arr


def check_lengths(n_strides: int | Sequence[int], n_seeds: int) -> tuple[int, ...]:
    if isinstance(n_strides, Integral) and not isinstance(n_strides, bool):
        lengths = (int(n_strides),) * n_seeds
    else:
        try:
            lengths = tuple(n_strides)  # type: ignore[arg-type]
        except TypeError:
            raise ValueError(
                f"n_strides must be an int or one int per seed, got {n_strides!r}."
            ) from None
        if len(lengths) != n_seeds:
            raise ValueError(
                f"n_strides has {len(lengths)} values but there are {n_seeds} seeds; "
                "pass one length per seed, or a single int."
            )
    for n in lengths:
        if not isinstance(n, Integral) or isinstance(n, bool) or n < 1:
            raise ValueError(f"n_strides must be positive integers, got {n!r}.")
    return tuple(int(n) for n in lengths)




def default_A_grid(lo: float = _DEFAULTS.A_min, hi: float = _DEFAULTS.A_max,
                   per_octave: int = _DEFAULTS.A_per_octave) -> NDArray:
    """Log-spaced A grid ``lo * 2**(k / per_octave)`` up to ``hi`` (default 15 values).

    Examples
    --------
    >>> default_A_grid(1, 4, 1)
    array([1., 2., 4.])
    """
    if not (0 < lo < hi and math.isfinite(hi)):
        raise ValueError(f"need 0 < lo < hi, got lo={lo!r}, hi={hi!r}.")
    check_int("per_octave", per_octave)
    k = np.arange(int(np.floor(per_octave * np.log2(hi / lo) + 1e-9)) + 1)
    return lo * 2.0 ** (k / per_octave)


def _nan_stats() -> dict[str, float]:
    return {k: float("nan") for k in STATS}


def series_statistics(x: NDArray | None, analysis: AnalysisSettings,
                      cleaning: CleaningSettings = CleaningSettings()) -> tuple[dict, bool]:
    """The fit's statistics (:data:`STATS`) of one simulated series, and whether it exists.

    The series is processed as the data are (:func:`~gaitfractal.estimators.process`:
    quantised at the recorder's rate, cleaned, analysed). ``x`` is None for a simulation
    that failed (inner frequencies <= 0 Hz or too fast for the RK4 step, or an oscillator
    that stopped crossing zero): its row is NaN and flagged, never fitted.
    """
    if x is None:
        return _nan_stats(), False
    s = process(x, cleaning, analysis, simulated=True).summary
    return {k: s[k] for k in STATS}, True


def _simulate_or_none(freqs: NDArray, params: SCPGParams) -> NDArray | None:
    try:
        return simulate_from_frequencies(freqs, params)
    except (ValueError, RuntimeError):
        return None


def _seed_rows(job: tuple) -> list[dict[str, Any]]:
    base, A_values, n, seed, analysis, cleaning = job
    freqs = inner_frequencies(base, n + base.transient, np.random.default_rng(seed))
    rows = []
    for A in A_values:
        x = _simulate_or_none(freqs, dataclasses.replace(base, A=float(A)))
        stats, ok = series_statistics(x, analysis, cleaning)
        rows.append({"A": float(A), "seed": seed, "n_strides": n, **stats, "ok": ok})
    return rows


def run_jobs(func: Callable[[tuple], list[dict]], jobs: list[tuple], n_jobs: int,
             progress: Progress | None = None) -> list:
    """``func`` over ``jobs`` (in worker processes when n_jobs > 1), rows in job order."""
    def count(rows):
        if progress is not None:
            progress.step()
        return rows

    if n_jobs == 1 or len(jobs) < 2:
        return [row for job in jobs for row in count(func(job))]
    with ProcessPoolExecutor(max_workers=min(n_jobs, len(jobs))) as pool:
        return [row for rows in pool.map(func, jobs) for row in count(rows)]


def simulation_table(
    base_params: SCPGParams,
    A_grid: ArrayLike,
    n_strides: int | Sequence[int],
    seeds: Sequence[int],
    *,
    analysis: AnalysisSettings = AnalysisSettings(),
    cleaning: CleaningSettings = CleaningSettings(),
    n_jobs: int = 1,
) -> pd.DataFrame:
    """Statistics of simulated series for every (A, seed), with common random numbers.

    Parameters
    ----------
    base_params : SCPGParams
        Model parameters of the condition (f0, gamma, r0n, ...); its A is ignored.
    A_grid : array_like, shape (n_A,)
        Driver amplitudes; positive and strictly increasing.
    n_strides : int or sequence of int
        Length of the simulated series (after the transient, before cleaning): one for
        all seeds, or one per seed (e.g. the subjects' raw lengths in turn).
    seeds : sequence of int
        Distinct non-negative seeds. Seed s draws the inner frequencies once, with
        ``numpy.random.default_rng(s)``, and they drive every A.
    analysis : AnalysisSettings
        Estimator settings: those of the data the table will be compared with.
    cleaning : CleaningSettings
        The data's recorder rate and cleaning rule: every series is processed as the
        records are (:func:`series_statistics`).
    n_jobs : int, default 1
        Worker processes (seeds are distributed; the result does not depend on n_jobs).

    Returns
    -------
    DataFrame
        One row per (A, seed), sorted by A then seed: A, seed, n_strides, h0, sigma, cv,
        alpha, mean, ok. ``ok`` is False (statistics NaN) where the simulation failed:
        inner frequencies <= 0 or too high for the RK4 step, or an oscillator that
        stopped. The fits drop every A at which any seed failed.

    Notes
    -----
    Row (A, s) holds the statistics of ``simulate(replace(base_params, A=A), n, s)``:
    :func:`~gaitfractal.model.simulate` draws its frequencies in the same way.
    """
    jobs = seed_jobs(base_params, A_grid, n_strides, seeds, analysis, cleaning)
    return rows_table(run_seed_jobs(jobs, check_int("n_jobs", n_jobs)))


def check_base_params(base_params: SCPGParams) -> None:
    if not isinstance(base_params, SCPGParams):
        raise ValueError(
            f"base_params must be an SCPGParams, got {type(base_params).__name__}; "
            "use e.g. scpg.paper_params(pace, metronome)."
        )


def seed_jobs(base_params: SCPGParams, A_grid: ArrayLike, n_strides: int | Sequence[int],
              seeds: Sequence[int], analysis: AnalysisSettings,
              cleaning: CleaningSettings) -> list[tuple]:
    """The checked jobs of :func:`simulation_table`, one per seed (for :func:`run_jobs`
    with the seed worker); a caller may pool the jobs of several tables in one run."""
    check_base_params(base_params)
    grid = check_grid(A_grid)
    seed_list = check_seeds(seeds)
    lengths = check_lengths(n_strides, len(seed_list))
    return [(base_params, tuple(grid), n, s, analysis, cleaning)
            for s, n in zip(seed_list, lengths, strict=True)]


def rows_table(rows: list[dict[str, Any]]) -> pd.DataFrame:
    """The rows of :func:`seed_jobs`' jobs as a :func:`simulation_table` (sorted by A,
    then seed)."""
    table = pd.DataFrame(rows, columns=["A", "seed", "n_strides", *STATS, "ok"])
    return table.sort_values(["A", "seed"], kind="stable").reset_index(drop=True)


def run_seed_jobs(jobs: list[tuple], n_jobs: int) -> list[dict[str, Any]]:
    """The rows of :func:`seed_jobs`' jobs, in job order (worker processes when
    n_jobs > 1): each seed draws its inner frequencies once and they drive every A."""
    return run_jobs(_seed_rows, jobs, n_jobs)


def refine_grid(
    table: pd.DataFrame,
    A: float,
    *,
    points_per_interval: int = 2,
) -> NDArray[np.float64]:
    """New A values around a fit, for a local refinement of the table.

    Parameters
    ----------
    table : DataFrame
        The current table (its A values form the grid).
    A : float
        The current fit.
    points_per_interval : int, default 2
        Log-spaced interior points added to each of the two grid intervals adjoining the
        grid value nearest A.

    Returns
    -------
    NDArray
        Sorted new A values not already on the grid (empty if points_per_interval is 0).
        Compute their rows with :func:`simulation_table` and the SAME seeds and lengths,
        then concatenate, so the common random numbers carry over.
    """
    check_int("points_per_interval", points_per_interval, minimum=0)
    if "A" not in table.columns or table.empty:
        raise ValueError("table must be a non-empty simulation_table() with an A column.")
    grid = np.unique(table["A"].to_numpy(dtype=float))
    if not (np.isfinite(A) and A > 0):
        raise ValueError(f"A must be finite and positive, got {A!r}.")
    i = int(np.argmin(np.abs(np.log(grid) - math.log(A))))
    new = []
    for j in (i - 1, i):
        if 0 <= j < grid.size - 1 and points_per_interval:
            pts = np.geomspace(grid[j], grid[j + 1], points_per_interval + 2)[1:-1]
            new.extend(pts)
    new_arr = np.array(sorted(new), dtype=float)
    if new_arr.size:
        keep = np.min(np.abs(np.log(new_arr)[:, None] - np.log(grid)[None, :]), axis=1) > 1e-9
        new_arr = new_arr[keep]
    return new_arr


