"""The hard-wired CPG of the SCPG model: the forced Van der Pol oscillator and its stride
intervals (private; use :mod:`gaitfractal.model`).

The oscillator is integrated by the numba RK4 kernel of ``model._vdp``, cycle by cycle,
switching the inner frequency at each upward zero crossing of x.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from numbers import Integral

import numpy as np
from numpy.typing import ArrayLike, NDArray

from gaitfractal._validation import as_rng, is_real
from gaitfractal.model import _vdp
from gaitfractal.model._chain import inner_frequencies
from gaitfractal.model.scpg import (
    DEFAULT_MAX_CYCLE_PERIODS,
    SCPGParams,
    _check_dt,
)

__all__ = ["LANES", "simulate", "simulate_batch", "simulate_from_frequencies",
           "vdp_stride_intervals"]

#: The model's configured defaults (``scpg_*``): the one source of this module's keyword
#: defaults.
_MODEL = SCPGParams()


def _as_freqs(inner_freqs: ArrayLike) -> NDArray[np.float64]:
    freqs = np.ascontiguousarray(np.asarray(inner_freqs, dtype=np.float64))
    if freqs.ndim != 1 or freqs.size < 1:
        raise ValueError(
            f"inner_freqs must be a non-empty 1-D array, got shape {np.shape(inner_freqs)}"
        )
    if not np.all(np.isfinite(freqs)) or np.any(freqs <= 0):
        raise ValueError("inner_freqs must be finite and > 0 Hz")
    return freqs


def _check_oscillator(freqs: NDArray[np.float64], f0: float, A: float, mu: float, p: float,
                      y0: tuple[float, float], dt: float, max_cycle_periods: float
                      ) -> tuple[float, float]:
    """ValueError for an oscillator the integrator cannot run; else the initial state."""
    for name, value in (("f0", f0), ("A", A), ("mu", mu), ("p", p), ("dt", dt)):
        if not is_real(value) or not math.isfinite(value):
            raise ValueError(f"{name} must be a finite real number, got {value!r}")
    if f0 <= 0:
        raise ValueError(f"f0 must be > 0 Hz, got {f0}")
    if A < 0:
        raise ValueError(f"A must be >= 0 (driver amplitude), got {A}")
    f_hi = max(float(f0), float(freqs.max()))
    _check_dt(float(dt), f_hi, "max(f0, inner_freqs)")
    x_init, v_init = (float(v) for v in y0)
    if not (math.isfinite(x_init) and math.isfinite(v_init)):
        raise ValueError(f"y0 must be finite, got {y0!r}")
    if not max_cycle_periods > 0:
        raise ValueError(f"max_cycle_periods must be > 0, got {max_cycle_periods!r}")
    return x_init, v_init


def vdp_stride_intervals(
    inner_freqs: ArrayLike,
    f0: float,
    A: float,
    *,
    mu: float = _MODEL.mu,
    p: float = _MODEL.p,
    y0: tuple[float, float] = (_MODEL.x_init, _MODEL.v_init),
    dt: float = _MODEL.dt,
    max_cycle_periods: float = DEFAULT_MAX_CYCLE_PERIODS,
) -> NDArray[np.float64]:
    """Cycle durations of the forced Van der Pol oscillator, one per inner frequency.

    Integrates ``x'' + mu (x^2 - p^2) x' + (2 pi f_j)^2 x = A sin(2 pi f0 t)``
    from t = 0 in state ``y0 = (x, x')`` with fixed-step RK4 (numba).

    Parameters
    ----------
    inner_freqs : array_like, shape (n,)
        Inner frequency f_j of cycle j (Hz, > 0). ``inner_freqs[0]`` is also
        used before the first crossing.
    f0 : float
        Driver frequency (Hz, > 0).
    A : float
        Driver amplitude (>= 0).
    mu, p : float
        Van der Pol nonlinearity and amplitude parameter (finite).
    y0 : (float, float)
        Initial state (x, x') at t = 0.
    dt : float
        RK4 step (s); needs ``dt * max(f0, max f_j) <= 1 / MIN_STEPS_PER_PERIOD``.
    max_cycle_periods : float
        Raise if a cycle (or the wait for the first crossing) lasts longer than
        this many inner periods 1 / f_j.

    Returns
    -------
    NDArray[float64], shape (n,)
        Duration of cycle j (s), in order.

    Raises
    ------
    RuntimeError
        If the oscillator stops crossing zero upward.

    Notes
    -----
    The first upward zero crossing of x after t = 0 starts cycle 0 (a crossing
    exactly at t = 0 is not counted); cycle j runs with ``inner_freqs[j]`` and
    ends at the next upward crossing, where the next frequency takes over. The
    driver phase runs in absolute time and is never reset. In the step that
    contains a crossing, the crossing time is estimated from the cubic Hermite
    interpolant of x (x and x' at both ends) and refined by safeguarded Newton
    iterations on a partial RK4 step from the step start; the integration then
    restarts from that partial-step state (x set to 0) with the new frequency.
    """
    freqs = _as_freqs(inner_freqs)
    x_init, v_init = _check_oscillator(freqs, f0, A, mu, p, y0, dt, max_cycle_periods)
    out, n_done, status, _ = _vdp.integrate_cycles(
        freqs, np.array([0, freqs.size], dtype=np.int64), np.array([float(f0)]),
        np.array([float(A)]), float(mu), float(p), x_init, v_init, float(dt),
        float(max_cycle_periods), 1,
    )
    if status[0] != _vdp.STATUS_OK:
        where = "before the first crossing" if n_done[0] == 0 else f"in cycle {n_done[0]}"
        raise RuntimeError(
            f"the Van der Pol oscillator did not cross zero upward within "
            f"{max_cycle_periods} inner periods {where} (f0={f0}, A={A}, mu={mu}, p={p}); "
            "check the parameters or raise max_cycle_periods"
        )
    return out


def simulate_from_frequencies(inner_freqs: ArrayLike, params: SCPGParams) -> NDArray[np.float64]:
    """Stride intervals driven by a given inner-frequency series.

    Parameters
    ----------
    inner_freqs : array_like, shape (m,)
        Inner frequencies (Hz), e.g. from :func:`inner_frequencies`; m must
        exceed ``params.transient``.
    params : SCPGParams
        Uses f0, A, mu, p, dt and transient (the stochastic fields are ignored).

    Returns
    -------
    NDArray[float64], shape (m - params.transient,)
        Stride intervals (s) after dropping the first ``params.transient`` cycles.

    Notes
    -----
    The paper's free and metronome runs share a frequency series: call this
    twice with the same ``inner_freqs`` and ``dataclasses.replace(params, A=...)``
    (e.g. A = 1 then 4 at the normal pace).
    """
    freqs = _as_freqs(inner_freqs)
    if freqs.size <= params.transient:
        raise ValueError(
            f"inner_freqs has {freqs.size} values but transient={params.transient}; "
            "pass more than transient frequencies"
        )
    out = vdp_stride_intervals(freqs, params.f0, params.A, mu=params.mu, p=params.p,
                               y0=(params.x_init, params.v_init), dt=params.dt)
    return out[params.transient:]


#: Series the integrator advances side by side in :func:`simulate_batch` (on this
#: project's 2-core machine three lanes ran the paper's settings 2.1x as fast as one at a
#: time, four no faster: ``benchmarks/bench_scpg.py``).
LANES = 3


def simulate_batch(inner_freqs: Sequence[ArrayLike], params: Sequence[SCPGParams], *,
                   lanes: int = LANES) -> list[NDArray[np.float64] | None]:
    """:func:`simulate_from_frequencies` of many series in one call of the integrator.

    The integrator advances ``lanes`` series side by side (their steps are independent,
    so a core overlaps them); each series gets exactly the operations it gets alone, so
    every result equals :func:`simulate_from_frequencies`'s to the last bit.

    Parameters
    ----------
    inner_freqs : sequence of array_like
        Each series' inner frequencies (Hz), as for :func:`simulate_from_frequencies`.
    params : sequence of SCPGParams
        Each series' model (f0, A and transient may differ; mu, p, dt and the initial
        state must be the same for all: ValueError otherwise).
    lanes : int
        Series integrated side by side (>= 1).

    Returns
    -------
    list
        Per series its stride intervals after the transient, or None where
        :func:`simulate_from_frequencies` would raise (frequencies <= 0 Hz or too fast for
        the step, too few of them, an oscillator that stops crossing zero).

    Examples
    --------
    >>> from gaitfractal.model import paper_params
    >>> prm = paper_params("normal", False)
    >>> freqs = [inner_frequencies(prm, 400, np.random.default_rng(k)) for k in range(3)]
    >>> batch = simulate_batch(freqs, [prm] * 3)
    >>> all(np.array_equal(b, simulate_from_frequencies(f, prm)) for b, f in zip(batch, freqs))
    True
    """
    if isinstance(lanes, bool) or not isinstance(lanes, Integral) or lanes < 1:
        raise ValueError(f"lanes must be an integer >= 1, got {lanes!r}")
    params = list(params)
    if len(params) != len(inner_freqs):
        raise ValueError(f"got {len(inner_freqs)} frequency series but {len(params)} params")
    if not params:
        return []
    shared = {(q.mu, q.p, q.dt, q.x_init, q.v_init) for q in params}
    if len(shared) > 1:
        raise ValueError("the series of a batch must share mu, p, dt and the initial state; "
                         "simulate the others in their own batch")
    mu, p, dt, x_init, v_init = shared.pop()
    ok: list[tuple[int, NDArray[np.float64]]] = []
    for i, (f, q) in enumerate(zip(inner_freqs, params, strict=True)):
        try:
            freqs = _as_freqs(f)
            if freqs.size <= q.transient:
                raise ValueError("fewer frequencies than the transient")
            _check_oscillator(freqs, q.f0, q.A, mu, p, (x_init, v_init), dt,
                              DEFAULT_MAX_CYCLE_PERIODS)
        except ValueError:
            continue
        ok.append((i, freqs))
    out: list[NDArray[np.float64] | None] = [None] * len(params)
    if not ok:
        return out
    starts = np.concatenate([[0], np.cumsum([f.size for _, f in ok])]).astype(np.int64)
    durations, n_done, status, _ = _vdp.integrate_cycles(
        np.concatenate([f for _, f in ok]), starts,
        np.array([float(params[i].f0) for i, _ in ok]),
        np.array([float(params[i].A) for i, _ in ok]), float(mu), float(p), float(x_init),
        float(v_init), float(dt), float(DEFAULT_MAX_CYCLE_PERIODS), int(lanes))
    for j, (i, _) in enumerate(ok):
        if status[j] == _vdp.STATUS_OK:
            out[i] = durations[starts[j] + params[i].transient:starts[j + 1]].copy()
    return out


def simulate(
    params: SCPGParams, n_strides: int, seed_or_rng: int | np.random.Generator
) -> NDArray[np.float64]:
    """Stride intervals of the full SCPG model.

    Parameters
    ----------
    params : SCPGParams
    n_strides : int
        Number of stride intervals returned (>= 1).
    seed_or_rng : int or numpy.random.Generator
        An int is passed to ``numpy.random.default_rng``.

    Returns
    -------
    NDArray[float64], shape (n_strides,)
        Stride intervals (s), after ``params.transient`` discarded cycles.

    Notes
    -----
    Draws ``n_strides + transient`` inner frequencies with
    :func:`inner_frequencies` (chain, then walker) and integrates them with
    :func:`simulate_from_frequencies`.

    Examples
    --------
    >>> from gaitfractal.model import paper_params
    >>> t = simulate(paper_params("normal", False), 100, 1)
    >>> t.shape
    (100,)
    """
    if not isinstance(n_strides, Integral) or isinstance(n_strides, bool) or n_strides < 1:
        raise ValueError(f"n_strides must be an integer >= 1, got {n_strides!r}")
    rng = as_rng(seed_or_rng)
    freqs = inner_frequencies(params, int(n_strides) + params.transient, rng)
    return simulate_from_frequencies(freqs, params)
