"""Numba kernels of the SCPG model (private; see :mod:`gaitfractal.model`).

Four kernels live here:

``integrate_cycles``
    Fixed-step RK4 integration of the forced Van der Pol oscillator

        x'' + mu (x^2 - p^2) x' + (2 pi f_j)^2 x = A sin(2 pi f0 t)

    cycle by cycle, where a cycle runs from one upward zero crossing of x to
    the next and the inner frequency f_j is switched exactly at the crossing;
    several series side by side in "lanes" (one RK4 step of each in turn).
``tangent_spectrum``
    The same oscillator integrated with its variational (tangent) equations, for
    the Lyapunov exponents of :mod:`gaitfractal.model.lyapunov`: RK4 of the state
    and two tangent vectors, re-orthonormalised periodically, with the crossings
    located by the stride kernel's :func:`_locate_crossing`.
``walk_indices``
    Integer random walk on a finite chain with reflecting or periodic ends.
``ar1_filter``
    The AR(1) recursion ``y[n] = a y[n-1] + e[n]`` of the chain of inner frequencies
    (the same numbers as ``scipy.signal.lfilter([1], [1, -a], e)``, without importing
    scipy.signal, about a second in every simulating job).

They take and return plain arrays and scalars; argument checking is done by the
public wrappers (:func:`gaitfractal.model.vdp_stride_intervals`,
:func:`gaitfractal.model.lyapunov.lyapunov_exponents`,
:func:`gaitfractal.model.random_walk_indices`).

The tangent step keeps its own grouping of the acceleration,
``drive - w2 x - mu (c3 x^2 - p^2) x'`` (``c3`` = 0: the linear test oscillator), and
evaluates the driver by libm at every stage, while the stride kernel groups it as
``(drive - w2 x) - (mu x') (x^2 - p^2)``, contracts to FMA and runs the driver by angle
addition: the two agree to rounding, and each keeps the last bits it always had. The
crossing locator they share is pinned to the stride kernel's contraction
(``_SHARED_MATH``), so that no kernel's numbers depend on which was compiled first.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

__all__ = ["ar1_filter", "integrate_cycles", "tangent_spectrum", "walk_indices", "STATUS_OK",
           "STATUS_NO_CROSSING", "STATUS_EXHAUSTED"]

STATUS_OK = 0
STATUS_NO_CROSSING = 1
#: ``tangent_spectrum``: the inner frequencies ran out before the end of the window.
STATUS_EXHAUSTED = 1

#: Resynchronise the driver's sin/cos recurrence with libm every this many steps.
_RESYNC_STEPS = 128
#: Maximum Newton/bisection iterations when locating a crossing inside a step.
_MAX_ROOT_ITER = 60
#: The floating-point contraction of the helpers both kernels call (the crossing locator and
#: what it calls). A numba callee without its own fastmath option compiles with the first
#: caller's, and its cache entry is keyed by signature alone: unpinned, the stride
#: kernel's results depended on whether a job that compiled the tangent kernel had run
#: first. Pinned to the stride kernel's own contraction (the bits every simulation had).
_SHARED_MATH = {"contract"}


@njit(cache=True, inline="always")
def _acc(x, v, drive, w2, mu, p2):
    """Acceleration x'' of the forced Van der Pol oscillator."""
    # grouped for a short dependency chain (x*x and mu*v, drive - w2*x in parallel)
    return (drive - w2 * x) - (mu * v) * (x * x - p2)


@njit(cache=True, inline="always")
def _rk4_step(x, v, d0, dm, d1, h, w2, mu, p2):
    """One RK4 step of size ``h`` from (x, v), given the driver at the step's start,
    middle and end (the one RK4 of the stride kernel: whole steps and partial ones)."""
    half = 0.5 * h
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
    x4 = x + h * k3x
    v4 = v + h * k3v
    k4x = v4
    k4v = _acc(x4, v4, d1, w2, mu, p2)
    xn = x + (h / 6.0) * (k1x + 2.0 * k2x + 2.0 * k3x + k4x)
    vn = v + (h / 6.0) * (k1v + 2.0 * k2v + 2.0 * k3v + k4v)
    return xn, vn


@njit(cache=True, fastmath=_SHARED_MATH)
def _rk4_partial(x, v, t, h, w0, amp, w2, mu, p2):
    """One RK4 step of size ``h`` from (x, v) at time t, driver evaluated by libm."""
    return _rk4_step(x, v, amp * math.sin(w0 * t), amp * math.sin(w0 * (t + 0.5 * h)),
                     amp * math.sin(w0 * (t + h)), h, w2, mu, p2)


@njit(cache=True, fastmath=_SHARED_MATH)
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


@njit(cache=True, fastmath=_SHARED_MATH)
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


# A lane's state in integrate_cycles: floats (a row of ``st``) ...
_X, _V, _T0, _W2, _T_FIRST, _S, _C, _W0, _CH, _SH, _AMP = range(11)
# ... and integers (a row of ``ist``): the series (-1: idle), its cycle (-1: before the
# first crossing), the steps since t0 and their limit
_SERIES, _CYCLE, _STEP, _MAX_STEPS = range(4)


@njit(cache=True, inline="always")
def _start_lane(k, i, starts, freqs, f0s, amps, x_init, v_init, dt, max_cycle_periods, half,
                st, ist):
    """Put series ``i`` in lane ``k``: its state at t = 0, waiting for the first crossing.

    ``st[k]``: x, v, t0 (the last crossing, or 0), w2 = (2 pi f_j)^2, the first crossing's
    time, the driver's sin and cos carried between steps (set at step 0), w0, cos and sin
    of w0 dt / 2, the amplitude; ``ist[k]``: see ``_SERIES`` .. ``_MAX_STEPS``."""
    w0 = 2.0 * math.pi * f0s[i]
    f = freqs[starts[i]]
    st[k, _X] = x_init
    st[k, _V] = v_init
    st[k, _T0] = 0.0
    st[k, _W2] = (2.0 * math.pi * f) ** 2
    st[k, _T_FIRST] = math.nan
    st[k, _W0] = w0
    st[k, _CH] = math.cos(w0 * half)
    st[k, _SH] = math.sin(w0 * half)
    st[k, _AMP] = amps[i]
    ist[k, _SERIES] = i
    ist[k, _CYCLE] = -1
    ist[k, _STEP] = 0
    ist[k, _MAX_STEPS] = int(max_cycle_periods / (f * dt)) + 1


@njit(cache=True, fastmath={"contract"})
def integrate_cycles(freqs, starts, f0s, amps, mu, p, x_init, v_init, dt, max_cycle_periods,
                     lanes):
    """Integrate the forced Van der Pol oscillator for several series, ``lanes`` at a time.

    Series ``i`` has the inner frequencies ``freqs[starts[i]:starts[i + 1]]`` (one per
    cycle; the first also before the first upward crossing), driver frequency ``f0s[i]``
    (Hz) and amplitude ``amps[i]``; all share ``mu``, ``p``, the state ``(x_init,
    v_init)`` at t = 0, the RK4 step ``dt`` (s) and ``max_cycle_periods`` (give up when a
    cycle, or the wait for the first crossing, lasts longer than this many inner periods
    ``1 / f_j``).

    The lanes take one RK4 step each in turn, and a lane whose series ends takes the
    next one. Their steps are independent chains of dependent floating-point operations,
    so the processor overlaps them: two to four lanes run in about the time of one
    (``benchmarks/bench_scpg.py``). Every series gets exactly the operations it gets
    alone, in the same order, whatever ``lanes`` and whichever series share the call
    (``tests/model/test_scpg.py`` checks the bytes).

    Returns
    -------
    durations : float64[len(freqs)]
        Cycle durations (s), at the series' offsets; only the first ``n_done[i]`` of
        series ``i`` are valid.
    n_done : int64[n_series]
        Completed cycles per series.
    status : int64[n_series]
        STATUS_OK, or STATUS_NO_CROSSING if a cycle exceeded the step limit.
    t_first : float64[n_series]
        Time of each series' first upward crossing (start of cycle 0), NaN if none.
    """
    n_series = starts.shape[0] - 1
    out = np.empty(freqs.shape[0], dtype=np.float64)
    n_done = np.zeros(n_series, dtype=np.int64)
    status = np.zeros(n_series, dtype=np.int64)
    t_first = np.full(n_series, np.nan)
    p2 = p * p
    half = 0.5 * dt
    two_pi = 2.0 * math.pi
    st = np.zeros((lanes, 11))
    ist = np.full((lanes, 4), -1, dtype=np.int64)
    queued = 0
    active = 0
    for k in range(lanes):
        if queued < n_series:
            _start_lane(k, queued, starts, freqs, f0s, amps, x_init, v_init, dt,
                        max_cycle_periods, half, st, ist)
            queued += 1
            active += 1
    while active > 0:
        for k in range(lanes):
            i = ist[k, _SERIES]
            if i < 0:
                continue
            m = ist[k, _STEP]
            cycle = ist[k, _CYCLE]
            finished = False
            if m >= ist[k, _MAX_STEPS]:
                n_done[i] = cycle if cycle > 0 else 0
                status[i] = STATUS_NO_CROSSING
                t_first[i] = st[k, _T_FIRST]
                finished = True
            else:
                x = st[k, _X]
                v = st[k, _V]
                w0 = st[k, _W0]
                amp = st[k, _AMP]
                w2 = st[k, _W2]
                t = st[k, _T0] + m * dt
                if m % _RESYNC_STEPS == 0:
                    s = math.sin(w0 * t)
                    c = math.cos(w0 * t)
                else:
                    s = st[k, _S]
                    c = st[k, _C]
                ch = st[k, _CH]
                sh = st[k, _SH]
                # driver at t + dt/2 and t + dt by angle addition
                sm = s * ch + c * sh
                cm = c * ch - s * sh
                s1 = sm * ch + cm * sh
                c1 = cm * ch - sm * sh
                xn, vn = _rk4_step(x, v, amp * s, amp * sm, amp * s1, dt, w2, mu, p2)
                if x < 0.0 and xn >= 0.0:
                    tau, vc = _locate_crossing(x, v, xn, vn, t, dt, w0, amp, w2, mu, p2)
                    t_cross = t + tau
                    if cycle >= 0:
                        out[starts[i] + cycle] = t_cross - st[k, _T0]
                    else:
                        st[k, _T_FIRST] = t_cross
                    cycle += 1
                    ist[k, _CYCLE] = cycle
                    if cycle >= starts[i + 1] - starts[i]:
                        n_done[i] = cycle
                        status[i] = STATUS_OK
                        t_first[i] = st[k, _T_FIRST]
                        finished = True
                    else:
                        # restart exactly from the crossing state with the new frequency
                        f = freqs[starts[i] + cycle]
                        st[k, _W2] = (two_pi * f) ** 2
                        ist[k, _MAX_STEPS] = int(max_cycle_periods / (f * dt)) + 1
                        st[k, _X] = 0.0
                        st[k, _V] = vc
                        st[k, _T0] = t_cross
                        ist[k, _STEP] = 0
                else:
                    st[k, _X] = xn
                    st[k, _V] = vn
                    st[k, _S] = s1
                    st[k, _C] = c1
                    ist[k, _STEP] = m + 1
            if finished:
                ist[k, _SERIES] = -1
                active -= 1
                if queued < n_series:
                    _start_lane(k, queued, starts, freqs, f0s, amps, x_init, v_init, dt,
                                max_cycle_periods, half, st, ist)
                    queued += 1
                    active += 1
    return out, n_done, status, t_first


# --------------------------------------------------------------------------------------
@njit(cache=True, inline="always")
def _tangent_rhs(x, v, drive, w2, mu, c3, p2):
    """Acceleration and the Jacobian's second row (d/dx, d/dv of the acceleration)."""
    damp = mu * (c3 * x * x - p2)
    return drive - w2 * x - damp * v, -w2 - 2.0 * mu * c3 * x * v, -damp


@njit(cache=True)
def _tangent_step(x, v, a1, b1, a2, b2, t, h, w0, amp, w2, mu, c3, p2):
    """One RK4 step of size h of the state and two tangent vectors (a, b)."""
    d0 = amp * math.sin(w0 * t)
    dm = amp * math.sin(w0 * (t + 0.5 * h))
    d1 = amp * math.sin(w0 * (t + h))
    hh = 0.5 * h
    # stage 1
    k1v, jx, jv = _tangent_rhs(x, v, d0, w2, mu, c3, p2)
    k1x = v
    k1a1, k1b1 = b1, jx * a1 + jv * b1
    k1a2, k1b2 = b2, jx * a2 + jv * b2
    # stage 2
    xs, vs = x + hh * k1x, v + hh * k1v
    s_a1, s_b1, s_a2, s_b2 = a1 + hh * k1a1, b1 + hh * k1b1, a2 + hh * k1a2, b2 + hh * k1b2
    k2v, jx, jv = _tangent_rhs(xs, vs, dm, w2, mu, c3, p2)
    k2x = vs
    k2a1, k2b1 = s_b1, jx * s_a1 + jv * s_b1
    k2a2, k2b2 = s_b2, jx * s_a2 + jv * s_b2
    # stage 3
    xs, vs = x + hh * k2x, v + hh * k2v
    s_a1, s_b1, s_a2, s_b2 = a1 + hh * k2a1, b1 + hh * k2b1, a2 + hh * k2a2, b2 + hh * k2b2
    k3v, jx, jv = _tangent_rhs(xs, vs, dm, w2, mu, c3, p2)
    k3x = vs
    k3a1, k3b1 = s_b1, jx * s_a1 + jv * s_b1
    k3a2, k3b2 = s_b2, jx * s_a2 + jv * s_b2
    # stage 4
    xs, vs = x + h * k3x, v + h * k3v
    s_a1, s_b1, s_a2, s_b2 = a1 + h * k3a1, b1 + h * k3b1, a2 + h * k3a2, b2 + h * k3b2
    k4v, jx, jv = _tangent_rhs(xs, vs, d1, w2, mu, c3, p2)
    k4x = vs
    k4a1, k4b1 = s_b1, jx * s_a1 + jv * s_b1
    k4a2, k4b2 = s_b2, jx * s_a2 + jv * s_b2
    g = h / 6.0
    return (x + g * (k1x + 2.0 * k2x + 2.0 * k3x + k4x),
            v + g * (k1v + 2.0 * k2v + 2.0 * k3v + k4v),
            a1 + g * (k1a1 + 2.0 * k2a1 + 2.0 * k3a1 + k4a1),
            b1 + g * (k1b1 + 2.0 * k2b1 + 2.0 * k3b1 + k4b1),
            a2 + g * (k1a2 + 2.0 * k2a2 + 2.0 * k3a2 + k4a2),
            b2 + g * (k1b2 + 2.0 * k2b2 + 2.0 * k3b2 + k4b2))


@njit(cache=True, inline="always")
def _orthonormalise(a1, b1, a2, b2):
    """Gram-Schmidt of two tangent vectors: the unit vectors and the two stretch factors."""
    r1 = math.hypot(a1, b1)
    a1 /= r1
    b1 /= r1
    d = a2 * a1 + b2 * b1
    a2 -= d * a1
    b2 -= d * b1
    r2 = math.hypot(a2, b2)
    return a1, b1, a2 / r2, b2 / r2, r1, r2


@njit(cache=True)
def tangent_spectrum(freqs, switch, f0, amp, mu, c3, p2, x, v, dt, t_end, t_transient,
                     renorm_steps):
    """Both Lyapunov exponents' log sums over [t_start, t_final].

    ``switch``: take a new frequency at every upward crossing after the first (located,
    restart from the crossing, as :func:`integrate_cycles`); else ``freqs[0]``
    throughout on a fixed step grid. ``c3`` multiplies x^2 in the damping (1 for Van der
    Pol; 0 gives the linear oscillator of the tests, deterministic only).

    Returns (sum log r1, sum log r2, window (s), upward crossings in the window,
    integral of the divergence over the window, status, final x, final x', final t).
    """
    two_pi = 2.0 * math.pi
    w0 = two_pi * f0
    n = freqs.shape[0]
    k = 0
    w2 = (two_pi * freqs[0]) ** 2
    a1, b1, a2, b2 = 1.0, 0.0, 0.0, 1.0
    s1 = 0.0
    s2 = 0.0
    div = 0.0
    measuring = t_transient <= 0.0
    t_start = 0.0
    n_cross = 0
    seen_first = False
    t_base = 0.0
    m = 0
    since = 0
    t = 0.0
    while True:
        t = t_base + m * dt
        if not measuring and t >= t_transient:
            # start of the window: discard the growth so far
            a1, b1, a2, b2, r1, r2 = _orthonormalise(a1, b1, a2, b2)
            measuring = True
            t_start = t
            since = 0
        if t >= t_end:
            break
        xn, vn, a1n, b1n, a2n, b2n = _tangent_step(x, v, a1, b1, a2, b2, t, dt, w0, amp,
                                                   w2, mu, c3, p2)
        if x < 0.0 and xn >= 0.0:
            if measuring:
                n_cross += 1
            if switch:
                tau, vc = _locate_crossing(x, v, xn, vn, t, dt, w0, amp, w2, mu, p2)
                xn, vn, a1n, b1n, a2n, b2n = _tangent_step(x, v, a1, b1, a2, b2, t, tau,
                                                           w0, amp, w2, mu, c3, p2)
                if measuring:
                    div -= 0.5 * tau * mu * ((c3 * x * x - p2) + (-p2))
                x = 0.0
                v = vc
                a1, b1, a2, b2 = a1n, b1n, a2n, b2n
                t_base = t + tau
                m = 0
                if seen_first:
                    k += 1
                    if k >= n:
                        return (s1, s2, t_base - t_start, n_cross, div,
                                STATUS_EXHAUSTED, x, v, t_base)
                    w2 = (two_pi * freqs[k]) ** 2
                seen_first = True
                since += 1
                if since >= renorm_steps:
                    since = 0
                    a1, b1, a2, b2, r1, r2 = _orthonormalise(a1, b1, a2, b2)
                    if measuring:
                        s1 += math.log(r1)
                        s2 += math.log(r2)
                continue
        if measuring:
            div -= 0.5 * dt * mu * ((c3 * x * x - p2) + (c3 * xn * xn - p2))
        x, v, a1, b1, a2, b2 = xn, vn, a1n, b1n, a2n, b2n
        m += 1
        since += 1
        if since >= renorm_steps:
            since = 0
            a1, b1, a2, b2, r1, r2 = _orthonormalise(a1, b1, a2, b2)
            if measuring:
                s1 += math.log(r1)
                s2 += math.log(r2)
    # the growth since the last renormalisation
    a1, b1, a2, b2, r1, r2 = _orthonormalise(a1, b1, a2, b2)
    s1 += math.log(r1)
    s2 += math.log(r2)
    return s1, s2, t - t_start, n_cross, div, STATUS_OK, x, v, t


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


@njit(cache=True)
def ar1_filter(e, a):
    """``y[0] = e[0]``, ``y[n] = a y[n-1] + e[n]``: one multiplication and one addition a
    step, in this order and not fused, as lfilter's direct form computes them."""
    y = np.empty_like(e)
    if e.size == 0:
        return y
    y[0] = e[0]
    for n in range(1, e.size):
        y[n] = a * y[n - 1] + e[n]
    return y
