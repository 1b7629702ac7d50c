"""Numba kernels of the SCPG model (private; see :mod:`gaitfractal.model.scpg`).

Two kernels live here:

``integrate_cycles``
    Fixed-step RK4 integration of the forced Van der Pol oscillator

        x'' + mu (x^2 - p^2) x' + (2 pi f_j)^2 x = A sin(2 pi f0 t)

    cycle by cycle, where a cycle runs from one upward zero crossing of x to
    the next and the inner frequency f_j is switched exactly at the crossing.
``walk_indices``
    Integer random walk on a finite chain with reflecting or periodic ends.

Both take and return plain arrays and scalars; argument checking is done by the
public wrappers in :mod:`gaitfractal.model.scpg`.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

__all__ = ["integrate_cycles", "walk_indices", "STATUS_OK", "STATUS_NO_CROSSING"]

STATUS_OK = 0
STATUS_NO_CROSSING = 1

#: Resynchronise the driver's sin/cos recurrence with libm every this many steps.
_RESYNC_STEPS = 128
#: Maximum Newton/bisection iterations when locating a crossing inside a step.
_MAX_ROOT_ITER = 60


@njit(cache=True, inline="always")
def _acc(x, v, drive, w2, mu, p2):
    """Acceleration x'' of the forced Van der Pol oscillator."""
    # grouped for a short dependency chain (x*x and mu*v, drive - w2*x in parallel)
    return (drive - w2 * x) - (mu * v) * (x * x - p2)


@njit(cache=True)
def _rk4_partial(x, v, t, h, w0, amp, w2, mu, p2):
    """One RK4 step of size ``h`` from (x, v) at time t, driver evaluated by libm."""
    s0 = amp * math.sin(w0 * t)
    sm = amp * math.sin(w0 * (t + 0.5 * h))
    s1 = amp * math.sin(w0 * (t + h))
    k1x = v
    k1v = _acc(x, v, s0, w2, mu, p2)
    x2 = x + 0.5 * h * k1x
    v2 = v + 0.5 * h * k1v
    k2x = v2
    k2v = _acc(x2, v2, sm, w2, mu, p2)
    x3 = x + 0.5 * h * k2x
    v3 = v + 0.5 * h * k2v
    k3x = v3
    k3v = _acc(x3, v3, sm, w2, mu, p2)
    x4 = x + h * k3x
    v4 = v + h * k3v
    k4x = v4
    k4v = _acc(x4, v4, s1, w2, mu, p2)
    xn = x + (h / 6.0) * (k1x + 2.0 * k2x + 2.0 * k3x + k4x)
    vn = v + (h / 6.0) * (k1v + 2.0 * k2v + 2.0 * k3v + k4v)
    return xn, vn


@njit(cache=True)
def _hermite_root(x0, v0, x1, v1, h):
    """Root in [0, h] of the cubic Hermite interpolant of x (x0 < 0 <= x1).

    Safeguarded Newton iteration on u = tau / h in [0, 1].
    """
    lo = 0.0
    hi = 1.0
    m0 = h * v0
    m1 = h * v1
    u = x0 / (x0 - x1)  # linear guess, inside [0, 1]
    for _ in range(_MAX_ROOT_ITER):
        u2 = u * u
        u3 = u2 * u
        val = (
            (2.0 * u3 - 3.0 * u2 + 1.0) * x0
            + (u3 - 2.0 * u2 + u) * m0
            + (-2.0 * u3 + 3.0 * u2) * x1
            + (u3 - u2) * m1
        )
        der = (
            (6.0 * u2 - 6.0 * u) * x0
            + (3.0 * u2 - 4.0 * u + 1.0) * m0
            + (-6.0 * u2 + 6.0 * u) * x1
            + (3.0 * u2 - 2.0 * u) * m1
        )
        if val < 0.0:
            lo = u
        else:
            hi = u
        if der > 0.0:
            un = u - val / der
        else:
            un = -1.0
        if un <= lo or un >= hi:
            un = 0.5 * (lo + hi)
        if abs(un - u) <= 1e-15:
            u = un
            break
        u = un
    return u * h


@njit(cache=True)
def _locate_crossing(x0, v0, x1, v1, t, h, w0, amp, w2, mu, p2):
    """Locate the upward crossing of x inside the RK4 step [t, t + h].

    The cubic Hermite interpolant through (x0, v0) and (x1, v1) gives a first
    estimate; it is refined by a safeguarded Newton iteration on the x component
    of a *partial* RK4 step of size tau from the step start, so the returned
    state is the RK4 solution at the crossing, not an interpolated one.

    Returns (tau, v_at_crossing).
    """
    lo = 0.0
    hi = h
    tau = _hermite_root(x0, v0, x1, v1, h)
    vc = v1
    tol = 1e-14 * h + 1e-16
    for _ in range(_MAX_ROOT_ITER):
        xc, vc = _rk4_partial(x0, v0, t, tau, w0, amp, w2, mu, p2)
        if xc < 0.0:
            lo = tau
        else:
            hi = tau
        if vc > 0.0:
            tn = tau - xc / vc
        else:
            tn = -1.0
        if tn <= lo or tn >= hi:
            tn = 0.5 * (lo + hi)
        if abs(tn - tau) <= tol:
            tau = tn
            xc, vc = _rk4_partial(x0, v0, t, tau, w0, amp, w2, mu, p2)
            break
        tau = tn
    return tau, vc


@njit(cache=True, fastmath={"contract"})
def integrate_cycles(freqs, f0, amp, mu, p, x_init, v_init, dt, max_cycle_periods):
    """Integrate the forced Van der Pol oscillator over ``len(freqs)`` cycles.

    Parameters
    ----------
    freqs : float64[n]
        Inner frequency (Hz) of each cycle; ``freqs[0]`` is also used before the
        first upward crossing.
    f0, amp : float
        Driver frequency (Hz) and amplitude.
    mu, p : float
        Van der Pol nonlinearity and amplitude parameter.
    x_init, v_init : float
        State at t = 0.
    dt : float
        RK4 step (s).
    max_cycle_periods : float
        Give up when a cycle (or the wait for the first crossing) lasts longer
        than this many inner periods ``1 / f_j``.

    Returns
    -------
    durations : float64[n]
        Cycle durations (s); only the first ``n_done`` entries are valid.
    n_done : int
        Number of completed cycles.
    status : int
        STATUS_OK, or STATUS_NO_CROSSING if a cycle exceeded the step limit.
    t_first : float
        Time of the first upward crossing (start of cycle 0), NaN if none.
    """
    n = freqs.shape[0]
    out = np.empty(n, dtype=np.float64)
    w0 = 2.0 * math.pi * f0
    p2 = p * p
    half = 0.5 * dt
    ch = math.cos(w0 * half)
    sh = math.sin(w0 * half)
    two_pi = 2.0 * math.pi

    x = x_init
    v = v_init
    t_base = 0.0  # time of the last restart (0 or the last crossing)
    cycle = -1  # -1: waiting for the first crossing
    f = freqs[0]
    w2 = (two_pi * f) ** 2
    max_steps = int(max_cycle_periods / (f * dt)) + 1
    t_prev_cross = 0.0
    t_first = math.nan

    m = 0  # steps taken since t_base
    s = math.sin(w0 * t_base)
    c = math.cos(w0 * t_base)
    while True:
        if m >= max_steps:
            n_done = cycle if cycle > 0 else 0
            return out, n_done, STATUS_NO_CROSSING, t_first
        t = t_base + m * dt
        if m % _RESYNC_STEPS == 0:
            s = math.sin(w0 * t)
            c = math.cos(w0 * t)
        # driver at t + dt/2 and t + dt by angle addition
        sm = s * ch + c * sh
        cm = c * ch - s * sh
        s1 = sm * ch + cm * sh
        c1 = cm * ch - sm * sh
        d0 = amp * s
        dm = amp * sm
        d1 = amp * s1
        # RK4 step
        k1x = v
        k1v = _acc(x, v, d0, w2, mu, p2)
        x2 = x + half * k1x
        v2 = v + half * k1v
        k2x = v2
        k2v = _acc(x2, v2, dm, w2, mu, p2)
        x3 = x + half * k2x
        v3 = v + half * k2v
        k3x = v3
        k3v = _acc(x3, v3, dm, w2, mu, p2)
        x4 = x + dt * k3x
        v4 = v + dt * k3v
        k4x = v4
        k4v = _acc(x4, v4, d1, w2, mu, p2)
        xn = x + (dt / 6.0) * (k1x + 2.0 * k2x + 2.0 * k3x + k4x)
        vn = v + (dt / 6.0) * (k1v + 2.0 * k2v + 2.0 * k3v + k4v)

        if x < 0.0 and xn >= 0.0:
            tau, vc = _locate_crossing(x, v, xn, vn, t, dt, w0, amp, w2, mu, p2)
            t_cross = t + tau
            if cycle >= 0:
                out[cycle] = t_cross - t_prev_cross
            else:
                t_first = t_cross
            cycle += 1
            if cycle >= n:
                return out, n, STATUS_OK, t_first
            t_prev_cross = t_cross
            # restart exactly from the crossing state with the new frequency
            f = freqs[cycle]
            w2 = (two_pi * f) ** 2
            max_steps = int(max_cycle_periods / (f * dt)) + 1
            x = 0.0
            v = vc
            t_base = t_cross
            m = 0
            continue
        x = xn
        v = vn
        s = s1
        c = c1
        m += 1


@njit(cache=True)
def walk_indices(steps, start, length, periodic):
    """Positions of an integer random walk on {0, ..., length - 1}.

    ``pos[0] = start`` and ``pos[j + 1] = wrap(pos[j] + steps[j])``, where wrap
    is ``mod length`` for periodic ends, and for reflecting ends a mirror at the
    half-integer walls -1/2 and length - 1/2 (-1 -> 0, length -> length - 1),
    folded as many times as needed, so steps longer than the chain are exact.
    """
    n = steps.shape[0] + 1
    pos = np.empty(n, dtype=np.int64)
    g = start
    pos[0] = g
    period = 2 * length
    for j in range(n - 1):
        g = g + steps[j]
        if periodic:
            g = g % length  # Python semantics: result in [0, length)
        else:
            g = g % period
            if g >= length:
                g = period - 1 - g
        pos[j + 1] = g
    return pos
