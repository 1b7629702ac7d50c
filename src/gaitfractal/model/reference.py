"""Adaptive reference integrator of the forced Van der Pol oscillator (tests, benchmarks).

:func:`reference_stride_intervals` solves the same model as
:func:`gaitfractal.model.vdp_stride_intervals` with ``scipy.integrate.solve_ivp``
(DOP853) and event location, about a thousand times more slowly; the fixed-step RK4
kernel is checked against it (docs/method.md §3).
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.integrate import solve_ivp

from gaitfractal.model._oscillator import _as_freqs
from gaitfractal.model.scpg import DEFAULT_MAX_CYCLE_PERIODS, SCPGParams

__all__ = ["reference_stride_intervals"]

#: The model's configured defaults (``scpg_*``): the one source of this module's keyword
#: defaults.
_MODEL = SCPGParams()


def reference_stride_intervals(
    inner_freqs: ArrayLike,
    f0: float,
    A: float,
    *,
    mu: float = _MODEL.mu,
    p: float = _MODEL.p,
    y0: tuple[float, float] = (_MODEL.x_init, _MODEL.v_init),
    rtol: float = 1e-10,
    atol: float = 1e-12,
) -> NDArray[np.float64]:
    """Slow adaptive reference for :func:`vdp_stride_intervals` (tests, benchmarks).

    Same model and conventions, integrated with ``scipy.integrate.solve_ivp``
    (DOP853) and event location. Each cycle is integrated in two legs, to the
    downward and then to the upward crossing of x, each a terminal event with
    a direction, and restarted from the event state; so an integration never
    starts on the event it looks for. The inner frequency switches at the
    upward events. Roughly a thousand times slower than the RK4 kernel.

    Returns
    -------
    NDArray[float64], shape (n,)
        Cycle durations (s).
    """
    freqs = _as_freqs(inner_freqs)
    w0 = 2.0 * math.pi * f0
    p2 = p * p

    def rhs(t: float, y: NDArray[np.float64], w2: float) -> list[float]:
        return [y[1], A * math.sin(w0 * t) - mu * (y[0] * y[0] - p2) * y[1] - w2 * y[0]]

    def crossing(t: float, y: NDArray[np.float64], w2: float) -> float:
        return y[0]

    crossing.terminal = True  # type: ignore[attr-defined]

    def leg(t: float, y: NDArray[np.float64], w2: float, direction: int, f: float):
        crossing.direction = direction  # type: ignore[attr-defined]
        sol = solve_ivp(
            rhs, (t, t + DEFAULT_MAX_CYCLE_PERIODS / f), y, method="DOP853", rtol=rtol,
            atol=atol, events=crossing, args=(w2,),
        )
        if sol.status != 1:
            raise RuntimeError("reference: no zero crossing of x found")
        return float(sol.t_events[0][0]), np.asarray(sol.y_events[0][0])

    n = freqs.size
    out = np.empty(n)
    t = 0.0
    y = np.asarray(y0, dtype=np.float64)
    w2 = (2 * math.pi * freqs[0]) ** 2
    # before the first crossing: reach the next upward crossing from y0 directly
    # (y0 has x != 0 or x' == 0 in practice, so no event sits at t = 0)
    if y[0] >= 0.0:
        t, y = leg(t, y, w2, -1, freqs[0])
    t, y = leg(t, y, w2, +1, freqs[0])
    t_prev = t
    for j in range(n):
        w2 = (2 * math.pi * freqs[j]) ** 2
        t, y = leg(t, y, w2, -1, freqs[j])
        t, y = leg(t, y, w2, +1, freqs[j])
        out[j] = t - t_prev
        t_prev = t
    return out
