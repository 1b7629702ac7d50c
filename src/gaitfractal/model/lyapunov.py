"""Lyapunov exponents of the forced Van der Pol oscillator of the SCPG model.

Is the hard-wired CPG of West & Scafetta (2003),

    x'' + mu (x^2 - p^2) x' + (2 pi f_j)^2 x = A sin(2 pi f0 t),

chaotic? The answer is the sign of its largest Lyapunov exponent, the mean exponential
rate (1/s) at which nearby trajectories separate. This module computes both exponents of
the (x, x') plane, for deterministic forcing (every inner frequency equal to f0, i.e.
gamma = 0) and for the SCPG model's stochastic inner frequencies (a new f_j takes over at
each upward zero crossing of x, as in :func:`gaitfractal.model.vdp_stride_intervals`).

Method
------
The variational (tangent) equations

    da/dt = b,    db/dt = -[(2 pi f_j)^2 + 2 mu x x'] a - mu (x^2 - p^2) b

are integrated alongside the state with the same fixed-step RK4 as the stride kernel
(:mod:`gaitfractal.model._vdp`; numba, ``cache=True``), on the augmented six-dimensional
system, so the tangent is the exact derivative of the discrete RK4 map. Two tangent
vectors are re-orthonormalised (Gram-Schmidt) every ``renorm_steps`` steps (Benettin et
al., 1980); the exponents are the accumulated log stretch factors divided by the measured
time, after a transient whose log growth is discarded. The tangent method was chosen over
two nearby trajectories because it has no separation size to tune (too small: round-off;
too large: nonlinearity), gives the second exponent as well (their sum must equal the
time average of the divergence, -mu <x^2 - p^2>, an internal check) and costs about as
much.

Frequency switches. The switch is a jump of the parameter w^2 = (2 pi f)^2 at a
state-dependent time, the event x = 0. The saltation matrix of such a switch is
``I + (F+ - F-) n^T / (n . F-)`` with n = (1, 0) the event normal and F-, F+ the vector
fields just before and after; here ``F+ - F- = (0, -(w+^2 - w-^2) x)``, which vanishes
because x = 0 on the event surface. The saltation matrix is therefore the identity, the
flow is continuously differentiable across a switch, and the tangent is carried through
unchanged. Numerically the crossing is located as in the stride kernel (a partial RK4
step from the step start, refined by Newton iterations) and the tangent follows the same
partial step. With deterministic forcing there is nothing to switch and the steps run on
a fixed grid.

Uncertainty. Every cell is run from ``n_init`` independent initial states (and, with
stochastic forcing, as many independent frequency series); the table gives the mean, SD,
standard error and a Student-t interval of the mean. The initial states and frequency
series of run k are the same in every cell of a grid (common random numbers).

Reading the result. For a periodically forced plane oscillator a negative largest
exponent means the oscillator is entrained (it forgets its initial state at that rate);
an exponent indistinguishable from 0 means quasi-periodic motion (or, unforced, the limit
cycle's neutral phase); a positive one means chaos.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import pandas as pd
from numpy.typing import ArrayLike

from gaitfractal import rng as streams
from gaitfractal._validation import check_int, is_real
from gaitfractal.conditions import PACES, WALKS, check_pace, is_metronome
from gaitfractal.estimators.stats import t_quantile
from gaitfractal.model import _vdp
from gaitfractal.model._chain import inner_frequencies
from gaitfractal.model._oscillator import vdp_stride_intervals
from gaitfractal.model.scpg import MIN_STEPS_PER_PERIOD, SCPGParams
from gaitfractal.paper import PACE_F0, PAPER_A

__all__ = [
    "FORCINGS",
    "LyapunovRun",
    "initial_state_memory",
    "lyapunov_exponents",
    "lyapunov_grid",
    "lyapunov_runs",
    "summarise_runs",
]

#: The model's configured defaults (``scpg_*``): the one source of this module's keyword
#: defaults.
_MODEL = SCPGParams()

#: The two kinds of inner frequencies: constant f0 (gamma = 0), or the SCPG chain's.
FORCINGS = ("deterministic", "stochastic")

# --------------------------------------------------------------------------------------
# one run
# --------------------------------------------------------------------------------------
@dataclass(frozen=True)
class LyapunovRun:
    """The Lyapunov exponents of one trajectory.

    Attributes
    ----------
    lambda1, lambda2 : float
        Largest and second exponent (1/s).
    divergence : float
        Time average of the divergence of the flow, -mu <x^2 - p^2> (1/s); equals
        lambda1 + lambda2 up to the integration error.
    window_s : float
        Length of the measured window (s), after the transient.
    n_cycles : int
        Upward zero crossings of x in the window.
    """

    lambda1: float
    lambda2: float
    divergence: float
    window_s: float
    n_cycles: int

    @property
    def mean_cycle_s(self) -> float:
        """Mean cycle (stride) duration in the window (s); NaN without crossings."""
        return self.window_s / self.n_cycles if self.n_cycles else math.nan

    @property
    def lambda1_per_cycle(self) -> float:
        """The largest exponent per cycle (dimensionless): lambda1 times the mean cycle."""
        return self.lambda1 * self.mean_cycle_s


def _check_real(name: str, value: object, *, low: float | None = None,
                strict: bool = False) -> float:
    if not is_real(value) or not math.isfinite(value):  # type: ignore[arg-type]
        raise ValueError(f"{name} must be a finite real number, got {value!r}")
    value = float(value)  # type: ignore[arg-type]
    if low is not None and (value <= low if strict else value < low):
        raise ValueError(f"{name} must be {'>' if strict else '>='} {low}, got {value}")
    return value


def _check_times(duration: float, transient: float) -> tuple[float, float]:
    duration = _check_real("duration", duration, low=0.0, strict=True)
    transient = _check_real("transient", transient, low=0.0)
    if transient >= duration:
        raise ValueError(f"transient ({transient} s) must be shorter than duration "
                         f"({duration} s): nothing would be measured")
    return duration, transient


def lyapunov_exponents(
    f0: float,
    A: float,
    *,
    mu: float = _MODEL.mu,
    p: float = _MODEL.p,
    inner_freqs: ArrayLike | None = None,
    f_inner: float | None = None,
    y0: tuple[float, float] = (_MODEL.x_init, _MODEL.v_init),
    duration: float,
    transient: float,
    dt: float = _MODEL.dt,
    renorm_steps: int = 200,
    _linear_damping: float | None = None,
) -> LyapunovRun:
    """Both Lyapunov exponents of the forced Van der Pol oscillator along one trajectory.

    Parameters
    ----------
    f0 : float
        Driver frequency (Hz, > 0).
    A : float
        Driver amplitude (>= 0).
    mu, p : float
        Van der Pol nonlinearity (>= 0) and amplitude parameter.
    inner_freqs : array_like, optional
        Inner frequencies f_j (Hz, > 0), switched at the upward crossings of x as in
        :func:`~gaitfractal.model.vdp_stride_intervals` (``inner_freqs[0]`` also
        before the first crossing); it must outlast ``duration``. None: deterministic
        forcing, f_j = ``f_inner`` throughout.
    f_inner : float, optional
        The constant inner frequency of deterministic forcing (Hz, > 0); default f0 (the
        SCPG model with gamma = 0).
    y0 : (float, float)
        Initial state (x, x') at t = 0.
    duration, transient : float
        Integrate over [0, duration] s and measure after ``transient`` s.
    dt : float
        RK4 step (s); ``dt * max(f0, f_j) <= 1 / MIN_STEPS_PER_PERIOD``.
    renorm_steps : int
        Re-orthonormalise the tangent vectors every this many steps (>= 1).
    _linear_damping : float, optional
        Test hook: replace the damping ``mu (x^2 - p^2)`` by this constant c (mu and p
        are then ignored): the linear oscillator x'' + c x' + w^2 x = A sin(w0 t),
        whose exponents are both -c / 2 when underdamped. Deterministic forcing only.

    Returns
    -------
    LyapunovRun

    Raises
    ------
    RuntimeError
        If ``inner_freqs`` runs out before ``duration``.

    Examples
    --------
    The paper's normal metronome setting is entrained: both exponents are negative.

    >>> run = lyapunov_exponents(1 / 1.1, 4.0, duration=200.0, transient=50.0)
    >>> run.lambda1 < 0, round(run.lambda1 + run.lambda2 - run.divergence, 4)
    (True, 0.0)
    """
    f0 = _check_real("f0", f0, low=0.0, strict=True)
    A = _check_real("A", A, low=0.0)
    mu = _check_real("mu", mu, low=0.0)
    p = _check_real("p", p)
    dt = _check_real("dt", dt, low=0.0, strict=True)
    duration, transient = _check_times(duration, transient)
    renorm_steps = check_int("renorm_steps", renorm_steps, minimum=1)
    x0, v0 = (float(c) for c in y0)
    if not (math.isfinite(x0) and math.isfinite(v0)):
        raise ValueError(f"y0 must be finite, got {y0!r}")
    if inner_freqs is None:
        freqs = np.array([f0 if f_inner is None else
                          _check_real("f_inner", f_inner, low=0.0, strict=True)])
        switch = False
    else:
        if f_inner is not None:
            raise ValueError("pass inner_freqs (stochastic) or f_inner (deterministic), "
                             "not both")
        if _linear_damping is not None:
            raise ValueError("_linear_damping is for deterministic forcing only")
        freqs = np.ascontiguousarray(np.asarray(inner_freqs, dtype=np.float64))
        if freqs.ndim != 1 or freqs.size < 1:
            raise ValueError(f"inner_freqs must be a non-empty 1-D array, got shape "
                             f"{freqs.shape}")
        if not np.all(np.isfinite(freqs)) or np.any(freqs <= 0):
            raise ValueError("inner_freqs must be finite and > 0 Hz")
        switch = True
    f_hi = max(f0, float(freqs.max()))
    if dt * f_hi > 1.0 / MIN_STEPS_PER_PERIOD:
        raise ValueError(f"dt={dt} s is too coarse for frequencies up to {f_hi:.4g} Hz: "
                         f"need dt <= {1.0 / (MIN_STEPS_PER_PERIOD * f_hi):.4g} s")
    c3, p2 = 1.0, p * p
    if _linear_damping is not None:  # damping mu (c3 x^2 - p2) = c
        mu, c3, p2 = 1.0, 0.0, -_check_real("_linear_damping", _linear_damping)
    s1, s2, window, n_cross, div, status, *_ = _vdp.tangent_spectrum(
        freqs, switch, f0, A, mu, c3, p2, x0, v0, dt, duration, transient, renorm_steps)
    if status != _vdp.STATUS_OK:
        raise RuntimeError(f"inner_freqs ({freqs.size} values) ran out after "
                           f"{window + transient:.1f} s of the {duration} s; pass more")
    return LyapunovRun(s1 / window, s2 / window, div / window, window, int(n_cross))


# --------------------------------------------------------------------------------------
# ensembles and grids
# --------------------------------------------------------------------------------------
def _n_freqs(params: SCPGParams, duration: float) -> int:
    """Inner frequencies enough for ``duration`` s (three times the driver's cycles)."""
    return int(3.0 * duration * params.f0) + 100


def _initial_state(rng: np.random.Generator, f0: float) -> tuple[float, float]:
    """x uniform on [-2, 2], x' / (2 pi f0) uniform on [-2, 2]."""
    x, y = rng.uniform(-2.0, 2.0, size=2)
    return float(x), float(y * 2.0 * math.pi * f0)


def lyapunov_runs(
    params: SCPGParams,
    forcing: str,
    seeds: Sequence[int],
    *,
    duration: float,
    transient: float,
    renorm_steps: int = 200,
) -> list[LyapunovRun]:
    """One :class:`LyapunovRun` per seed, at ``params`` (f0, A, mu, p, dt; stochastic:
    also the chain's fields).

    Run k draws, from ``numpy.random.default_rng(seeds[k])``, its initial state (two
    uniforms: x and x' / (2 pi f0) on [-2, 2]) and then, with stochastic forcing, its
    inner frequencies (:func:`~gaitfractal.model.inner_frequencies`).

    Examples
    --------
    >>> runs = lyapunov_runs(SCPGParams(A=4.0), "stochastic", [1, 2], duration=100.0,
    ...                      transient=20.0)
    >>> [r.lambda1 < 0 for r in runs]
    [True, True]
    """
    if forcing not in FORCINGS:
        raise ValueError(f"forcing must be one of {FORCINGS}, got {forcing!r}")
    if len(seeds) < 1:
        raise ValueError("seeds must not be empty")
    out = []
    for seed in seeds:
        rng = np.random.default_rng(seed)
        y0 = _initial_state(rng, params.f0)
        freqs = (inner_frequencies(params, _n_freqs(params, duration), rng)
                 if forcing == "stochastic" else None)
        out.append(lyapunov_exponents(params.f0, params.A, mu=params.mu, p=params.p,
                                      inner_freqs=freqs, y0=y0, duration=duration,
                                      transient=transient, dt=params.dt,
                                      renorm_steps=renorm_steps))
    return out


def summarise_runs(values: ArrayLike, ci: float = 0.95) -> dict[str, float]:
    """Mean, SD, standard error and Student-t interval of the mean of independent runs.

    Parameters
    ----------
    values : array_like, shape (K,)
        One estimate per run; K >= 2.
    ci : float
        Interval level, in (0, 1).

    Returns
    -------
    dict with keys mean, sd, se, low, high, n

    Examples
    --------
    >>> s = summarise_runs([1.0, 2.0, 3.0])
    >>> s["mean"], s["sd"], round(s["se"], 4), round(s["high"] - s["mean"], 3)
    (2.0, 1.0, 0.5774, 2.484)
    """
    x = np.asarray(values, dtype=float)
    if x.ndim != 1 or x.size < 2:
        raise ValueError(f"need at least 2 independent runs for an uncertainty, got "
                         f"{x.size}")
    if not 0 < ci < 1:
        raise ValueError(f"ci must be in (0, 1), got {ci!r}")
    mean = float(x.mean())
    sd = float(x.std(ddof=1))
    se = sd / math.sqrt(x.size)
    half = t_quantile(0.5 + ci / 2, x.size - 1) * se
    return {"mean": mean, "sd": sd, "se": se, "low": mean - half, "high": mean + half,
            "n": int(x.size)}


def _as_grid(name: str, values: ArrayLike, low: float) -> list[float]:
    arr = np.atleast_1d(np.asarray(values, dtype=float))
    if arr.ndim != 1 or arr.size == 0:
        raise ValueError(f"the {name} grid is empty; pass at least one value")
    if not np.all(np.isfinite(arr)) or np.any(arr < low):
        raise ValueError(f"{name} values must be finite and >= {low}, got {arr.tolist()}")
    return [float(a) for a in arr]


def lyapunov_grid(
    A: ArrayLike,
    mu: ArrayLike,
    *,
    n_init: int,
    duration: float,
    transient: float,
    seed: int,
    memory_after: int,
    resolution: float,
    paces: Sequence[str] = PACES,
    forcings: Sequence[str] = FORCINGS,
    base: SCPGParams | None = None,
    renorm_steps: int = 200,
    ci: float = 0.95,
) -> pd.DataFrame:
    """The largest Lyapunov exponent over a grid of paces x A x mu x forcings.

    The configured arguments (A, mu, n_init, duration, transient, seed, memory_after,
    resolution: config ``lyapunov_*``) have no defaults here: pass
    ``**LyapunovSettings(...).grid_kwargs()``, as the pipeline does.

    Parameters
    ----------
    A, mu : array_like
        Driver amplitudes (>= 0) and Van der Pol nonlinearities (>= 0).
    paces : sequence of {"slow", "normal", "fast"}
        Driver frequency f0 = ``PACE_F0[pace]``; the stochastic chain uses the pace's f0
        too (its r0 law).
    forcings : sequence of {"deterministic", "stochastic"}
    base : SCPGParams, optional
        The other model parameters (p, dt, gamma, chain...); default ``SCPGParams()``.
    n_init : int
        Independent runs per cell (initial states; stochastic: also frequency series);
        >= 2.
    duration, transient : float
        Seconds integrated and seconds discarded per run.
    seed : int
        Seed of the ``"lyapunov"`` stream (:mod:`gaitfractal.rng`); run k uses the k-th
        of its seeds in every cell.
    renorm_steps : int
        Steps between re-orthonormalisations.
    ci : float
        Level of the interval of the mean.
    memory_after : int
        Cycles after which :func:`initial_state_memory` measures what is left of the
        initial state (same seeds; deterministic forcing: gamma = 0).
    resolution : float
        Exponents closer to 0 than this (1/s) count as zero: along a neutral
        (quasi-periodic) direction the finite-time exponent decays only as 1 / window,
        so a small positive interval is not yet chaos.

    Returns
    -------
    pandas.DataFrame
        One row per cell: pace, forcing, A, mu, f0, paper (the paper's condition at
        this pace and A when mu = p = 1, else ""), lambda_mean, lambda_sd, lambda_se,
        lambda_low, lambda_high (largest exponent, 1/s), lambda_cycle_mean,
        lambda_cycle_low, lambda_cycle_high (per cycle), lambda2_mean (second
        exponent, 1/s), divergence_mean (1/s), mean_cycle_s, sign ("negative" or
        "positive": the whole interval below -resolution or above +resolution; else
        "zero"), resolution, memory_after, memory_s
        (mean |difference| of strides from two initial states after ``memory_after``
        cycles, s), n_init, duration_s, transient_s.

    Examples
    --------
    >>> t = lyapunov_grid([4.0], [1.0], paces=["normal"], forcings=["deterministic"],
    ...                   n_init=2, duration=100.0, transient=20.0, seed=0,
    ...                   memory_after=100, resolution=0.002)
    >>> t[["forcing", "A", "paper", "sign"]].to_dict("records")
    [{'forcing': 'deterministic', 'A': 4.0, 'paper': 'normal metronome', 'sign': 'negative'}]
    """
    A_values = _as_grid("A", A, 0.0)
    mu_values = _as_grid("mu", mu, 0.0)
    if len(paces) == 0 or len(forcings) == 0:
        raise ValueError("paces and forcings must not be empty")
    for pace in paces:
        check_pace(pace)
    for forcing in forcings:
        if forcing not in FORCINGS:
            raise ValueError(f"forcing must be one of {FORCINGS}, got {forcing!r}")
    n_init = check_int("n_init", n_init, minimum=2)
    duration, transient = _check_times(duration, transient)
    memory_after = check_int("memory_after", memory_after, minimum=0)
    resolution = _check_real("resolution", resolution, low=0.0)
    base = base or SCPGParams()
    seeds = streams.seeds(seed, "lyapunov", n_init)
    rows = []
    for pace in paces:
        for forcing in forcings:
            for mu_value in mu_values:
                for a in A_values:
                    params = dataclasses.replace(base, f0=PACE_F0[pace], A=a, mu=mu_value)
                    runs = lyapunov_runs(params, forcing, seeds, duration=duration,
                                         transient=transient, renorm_steps=renorm_steps)
                    lam = summarise_runs([r.lambda1 for r in runs], ci)
                    cyc = summarise_runs([r.lambda1_per_cycle for r in runs], ci)
                    sign = ("positive" if lam["low"] > resolution else
                            "negative" if lam["high"] < -resolution else "zero")
                    rows.append({
                        "pace": pace, "forcing": forcing, "A": a, "mu": mu_value,
                        "f0": params.f0, "paper": _paper_label(pace, a, params),
                        "lambda_mean": lam["mean"], "lambda_sd": lam["sd"],
                        "lambda_se": lam["se"], "lambda_low": lam["low"],
                        "lambda_high": lam["high"], "lambda_cycle_mean": cyc["mean"],
                        "lambda_cycle_low": cyc["low"], "lambda_cycle_high": cyc["high"],
                        "lambda2_mean": float(np.mean([r.lambda2 for r in runs])),
                        "divergence_mean": float(np.mean([r.divergence for r in runs])),
                        "mean_cycle_s": float(np.mean([r.mean_cycle_s for r in runs])),
                        "sign": sign, "resolution": resolution, "memory_after": memory_after,
                        "memory_s": initial_state_memory(
                            params if forcing == "stochastic" else
                            dataclasses.replace(params, gamma=0.0),
                            seeds, after=memory_after),
                        "n_init": n_init, "duration_s": duration,
                        "transient_s": transient,
                    })
    return pd.DataFrame(rows)


def _paper_label(pace: str, A: float, params: SCPGParams) -> str:
    """The paper's condition at (pace, A) when mu = p = 1, else ""."""
    if params.mu != 1.0 or params.p != 1.0:
        return ""
    for walk in WALKS:
        if PAPER_A[(pace, is_metronome(walk))] == A:
            return f"{pace} {walk}"
    return ""


def initial_state_memory(
    params: SCPGParams,
    seeds: Sequence[int],
    *,
    after: int,
    y0: tuple[tuple[float, float], tuple[float, float]] = ((1e-3, 0.0), (1.5, -2.0)),
    window: int = 10,
) -> float:
    """How much of its initial state the oscillator remembers after ``after`` cycles.

    For each seed, one series of inner frequencies (:func:`inner_frequencies`, from
    ``numpy.random.default_rng(seed)``) drives the oscillator from the two initial states
    ``y0``; the result is the mean, over seeds and over the ``window`` cycles from cycle
    ``after`` on, of the absolute difference of the two stride series (s).

    Examples
    --------
    >>> d = initial_state_memory(SCPGParams(A=1.0), [1], after=100)
    >>> 1e-6 < d < 1e-2
    True
    """
    after = check_int("after", after, minimum=0)
    window = check_int("window", window, minimum=1)
    if len(seeds) < 1:
        raise ValueError("seeds must not be empty")
    diffs = []
    for seed in seeds:
        freqs = inner_frequencies(params, after + window, np.random.default_rng(seed))
        a, b = (vdp_stride_intervals(freqs, params.f0, params.A, mu=params.mu, p=params.p,
                                     y0=y, dt=params.dt) for y in y0)
        diffs.append(np.abs(a[after:] - b[after:]).mean())
    return float(np.mean(diffs))
