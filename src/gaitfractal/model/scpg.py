"""The super central pattern generator (SCPG) model of West & Scafetta (2003).

B. J. West and N. Scafetta, "A nonlinear dynamical model of human gait",
Phys. Rev. E 67, 051917 (2003), section "The SCPG model for human gait"; the
stochastic part follows Ashkenazy et al., Physica A 316, 662 (2002). See
docs/method.md §3 for the choices made where the paper is silent.

The model has two parts.

1. A *stochastic CPG*: a chain of inner ("virtual") frequencies
   ``f_i = f0 + gamma X_i``, i = 0 .. chain_length - 1, with X an AR(1) process,
   ``a = exp(-1 / r0)`` and ``r0 = r0n [1 + B (f0 - f0n)^2]`` (:func:`ar1_chain`),
   read by a Gaussian random walker ``g(j + 1) = g(j) + round(C xi_j)``
   (:func:`random_walk_indices`), giving the frequency of cycle j,
   ``f_{g(j)}`` (:func:`inner_frequencies`).
2. A *hard-wired CPG*: the forced Van der Pol oscillator

       x'' + mu (x^2 - p^2) x' + (2 pi f_j)^2 x = A sin(2 pi f0 t),

   whose cycles (upward zero crossing of x to the next one) are the stride
   intervals; the inner frequency switches exactly at each crossing and the
   driver runs on in absolute time (:func:`vdp_stride_intervals`).

:func:`simulate` chains the two. The paper's metronome runs reuse the free
runs' frequency series with a larger A: :func:`paired_series` draws the frequencies
once and drives each walk type with its own A. The adaptive reference integrator is in
:mod:`gaitfractal.model.reference`.

Random draws (stable; a seed reproduces a run): :func:`inner_frequencies` first
draws the chain (``chain_length`` standard normals: one for X_0, then the
innovations), then the walker (``n - 1`` standard normals), all with
``rng.standard_normal``. The oscillator itself is deterministic.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from numbers import Integral
from typing import Literal

import numpy as np
import pandas as pd
from numpy.typing import ArrayLike, NDArray

from gaitfractal._validation import as_rng, is_real
from gaitfractal.conditions import WALKS, Condition, check_pace, is_metronome
from gaitfractal.paper import PACE_F0, PAPER_A
from gaitfractal.settings import ModelSettings
from gaitfractal.vocabulary import BOUNDARIES, C_READINGS, CHAIN_STARTS, WALKER_STARTS

__all__ = [
    "BOUNDARIES",
    "C_READINGS",
    "CHAIN_STARTS",
    "WALKER_STARTS",
    "DEFAULT_DT",
    "MIN_STEPS_PER_PERIOD",
    "SCPGParams",
    "ar1_chain",
    "inner_frequencies",
    "ensemble_setup",
    "paired_ensemble",
    "paired_series",
    "paper_params",
    "random_walk_indices",
    "simulate",
    "simulate_from_frequencies",
    "vdp_stride_intervals",
]

#: The model's defaults: the paper's settings and the choices of docs/method.md §3, kept
#: with the configuration's (config ``scpg_*``).
_DEFAULTS = ModelSettings()
#: Default RK4 step (s), about 200 steps per stride. With located crossings it
#: reproduces an adaptive DOP853 reference (rtol 1e-10) to about 2e-8 s per
#: stride at the paper's settings (3e-7 s with standardize=False), far inside
#: the 1e-5 s target; the error scales as dt^4 (see tests/test_scpg.py).
DEFAULT_DT = _DEFAULTS.dt
#: The RK4 step must resolve both the driver and the inner oscillation:
#: ``dt * max(f0, f_j) <= 1 / MIN_STEPS_PER_PERIOD``.
MIN_STEPS_PER_PERIOD = 100
# The accepted boundary conditions, walker and chain starts and readings of C are
# gaitfractal.vocabulary's BOUNDARIES, WALKER_STARTS, CHAIN_STARTS and C_READINGS.
#: Default limit on a single cycle, in inner periods 1 / f_j, before giving up.
DEFAULT_MAX_CYCLE_PERIODS = 50.0


@dataclass(frozen=True)
class SCPGParams:
    """Parameters of the SCPG model (defaults: the paper's normal free walking).

    Parameters
    ----------
    f0 : float
        Driver frequency, the mean pace (Hz); > 0. Default 1/1.1.
    A : float
        Driver amplitude (s^-2, same units as x''); >= 0. Default 1.
    f0n : float
        Normal-pace frequency (Hz) in the r0 law; > 0. Default 1/1.1.
    r0n : float
        Correlation range of the chain at the normal pace (nodes); > 0. Default 25.
    B : float
        Growth of r0 away from the normal pace (Hz^-2); >= 0. Default 50.
    gamma : float
        Scale of the frequency fluctuations, f_i = f0 + gamma X_i (Hz); >= 0.
        Default 0.02.
    C : float
        Standard deviation of the walker's Gaussian step (nodes); > 0. Default 25.
    mu : float
        Van der Pol nonlinearity (s^-1); >= 0. Default 1.
    p : float
        Van der Pol amplitude parameter; >= 0. Default 1.
    chain_length : int
        Number of nodes in the chain; >= 2. Default 20000 (not given by the paper).
    boundary : {"reflect", "periodic"}
        Walker boundary condition. Default "reflect" (not given by the paper).
    standardize : bool
        True: X has unit stationary variance. False: the literal reading of the
        paper, unit innovations, Var X = 1 / (1 - a^2). Default True.
    transient : int
        Number of initial cycles discarded by :func:`simulate`; >= 0. Default 250
        (about five e-folding times of the initial state at the normal free setting;
        docs/method.md §3).
    dt : float
        RK4 step (s); > 0 and at most ``1 / (MIN_STEPS_PER_PERIOD f0)``.
        Default :data:`DEFAULT_DT`.
    x_init, v_init : float
        Initial state (x, x') of the oscillator at t = 0. Default (1e-3, 0): near rest,
        the paper gives none.
    walker_start : {"middle", "random"}
        g(0): mid-chain (default) or a node drawn uniformly (one extra draw, after the
        walker's steps).
    chain_start : {"stationary", "zero"}
        X_0 from the chain's stationary distribution (default) or 0.
    C_reading : {"sd", "fwhm", "variance"}
        What the paper's "width C" of the walker's step distribution is: its standard
        deviation (default), its full width at half maximum (step SD C / 2.3548) or its
        variance (step SD sqrt C); see :attr:`step_sd`.

    Notes
    -----
    ``r0 = r0n [1 + B (f0 - f0n)^2]`` and ``a = exp(-1 / r0)`` are derived
    properties.

    Examples
    --------
    >>> p = SCPGParams()
    >>> round(p.r0, 6), round(p.a, 6)
    (25.0, 0.960789)
    """

    f0: float = PACE_F0["normal"]
    A: float = 1.0
    f0n: float = _DEFAULTS.f0n
    r0n: float = _DEFAULTS.r0n
    B: float = _DEFAULTS.B
    gamma: float = _DEFAULTS.gamma
    C: float = _DEFAULTS.C
    mu: float = _DEFAULTS.mu
    p: float = _DEFAULTS.p
    chain_length: int = _DEFAULTS.chain_length
    boundary: Literal["reflect", "periodic"] = _DEFAULTS.boundary  # type: ignore[assignment]
    standardize: bool = _DEFAULTS.standardize
    transient: int = _DEFAULTS.transient
    dt: float = DEFAULT_DT
    x_init: float = _DEFAULTS.x_init
    v_init: float = _DEFAULTS.v_init
    walker_start: Literal["middle", "random"] = _DEFAULTS.walker_start  # type: ignore[assignment]
    chain_start: Literal["stationary", "zero"] = _DEFAULTS.chain_start  # type: ignore[assignment]
    C_reading: Literal["sd", "fwhm", "variance"] = _DEFAULTS.C_reading  # type: ignore[assignment]

    def __post_init__(self) -> None:
        real_fields = ("f0", "A", "f0n", "r0n", "B", "gamma", "C", "mu", "p", "dt", "x_init",
                       "v_init")
        for name in real_fields:
            value = getattr(self, name)
            if not is_real(value) or not math.isfinite(float(value)):
                raise ValueError(f"{name} must be a finite real number, got {value!r}")
            object.__setattr__(self, name, float(value))
        for name in ("chain_length", "transient"):
            value = getattr(self, name)
            if not isinstance(value, Integral) or isinstance(value, bool):
                raise ValueError(f"{name} must be an integer, got {value!r}")
            object.__setattr__(self, name, int(value))
        if not isinstance(self.standardize, bool | np.bool_):
            raise ValueError(f"standardize must be True or False, got {self.standardize!r}")
        object.__setattr__(self, "standardize", bool(self.standardize))

        if self.f0 <= 0:
            raise ValueError(f"f0 must be > 0 Hz (the mean pace), got {self.f0}")
        if self.A < 0:
            raise ValueError(f"A must be >= 0 (driver amplitude), got {self.A}")
        if self.f0n <= 0:
            raise ValueError(f"f0n must be > 0 Hz, got {self.f0n}")
        if self.r0n <= 0:
            raise ValueError(f"r0n must be > 0 (correlation range in nodes), got {self.r0n}")
        if self.B < 0:
            raise ValueError(f"B must be >= 0, got {self.B}")
        if self.gamma < 0:
            raise ValueError(f"gamma must be >= 0 Hz, got {self.gamma}")
        if self.C <= 0:
            raise ValueError(f"C must be > 0 (walker step SD in nodes), got {self.C}")
        if self.mu < 0:
            raise ValueError(f"mu must be >= 0, got {self.mu}")
        if self.p < 0:
            raise ValueError(f"p must be >= 0, got {self.p}")
        if self.chain_length < 2:
            raise ValueError(f"chain_length must be >= 2 nodes, got {self.chain_length}")
        if self.boundary not in BOUNDARIES:
            raise ValueError(f"boundary must be one of {BOUNDARIES}, got {self.boundary!r}")
        if self.transient < 0:
            raise ValueError(f"transient must be >= 0 cycles, got {self.transient}")
        for name, allowed in (("walker_start", WALKER_STARTS), ("chain_start", CHAIN_STARTS),
                              ("C_reading", C_READINGS)):
            if getattr(self, name) not in allowed:
                raise ValueError(f"{name} must be one of {allowed}, got {getattr(self, name)!r}")
        _check_dt(self.dt, self.f0, "f0")

    @property
    def r0(self) -> float:
        """Correlation range of the chain, ``r0n [1 + B (f0 - f0n)^2]`` (nodes)."""
        return self.r0n * (1.0 + self.B * (self.f0 - self.f0n) ** 2)

    @property
    def a(self) -> float:
        """AR(1) coefficient ``exp(-1 / r0)``."""
        return math.exp(-1.0 / self.r0)

    @property
    def step_sd(self) -> float:
        """Standard deviation of the walker's step (nodes), from C and its reading.

        Examples
        --------
        >>> round(SCPGParams(C=25, C_reading="fwhm").step_sd, 3)
        10.617
        """
        if self.C_reading == "fwhm":
            return self.C / (2.0 * math.sqrt(2.0 * math.log(2.0)))
        if self.C_reading == "variance":
            return math.sqrt(self.C)
        return self.C


def _check_dt(dt: float, f_max: float, what: str) -> None:
    if not dt > 0:
        raise ValueError(f"dt must be > 0 s, got {dt}")
    dt_max = 1.0 / (MIN_STEPS_PER_PERIOD * f_max)
    if dt > dt_max * (1 + 1e-12):
        raise ValueError(
            f"dt={dt} s is too large for {what}={f_max:.6g} Hz: it gives "
            f"{1.0 / (dt * f_max):.1f} RK4 steps per period, at least "
            f"{MIN_STEPS_PER_PERIOD} are required; use dt <= {dt_max:.3g} s"
        )


def paper_params(pace: str, metronome: bool, **overrides: object) -> SCPGParams:
    """Parameters of one of the paper's six runs.

    Parameters
    ----------
    pace : {"slow", "normal", "fast"}
        Sets ``f0 = PACE_F0[pace]``.
    metronome : bool
        Sets ``A = PAPER_A[(pace, metronome)]`` (free: 2, 1, 2; metronome: 8, 4, 8).
    **overrides
        Any other :class:`SCPGParams` field (also f0 or A, which then win).

    Returns
    -------
    SCPGParams

    Examples
    --------
    >>> paper_params("slow", True).A
    8.0
    """
    check_pace(pace)
    if not isinstance(metronome, bool | np.bool_):
        raise ValueError(f"metronome must be True or False, got {metronome!r}")
    kwargs: dict[str, object] = {"f0": PACE_F0[pace], "A": PAPER_A[(pace, bool(metronome))]}
    kwargs.update(overrides)
    return SCPGParams(**kwargs)  # type: ignore[arg-type]


def ar1_chain(params: SCPGParams, rng: np.random.Generator) -> NDArray[np.float64]:
    """Chain of inner frequencies ``f_i = f0 + gamma X_i`` with X an AR(1) process.

    Parameters
    ----------
    params : SCPGParams
        Uses f0, gamma, chain_length, standardize and a = exp(-1/r0).
    rng : numpy.random.Generator
        Source of ``chain_length`` standard normals (one call).

    Returns
    -------
    NDArray[float64], shape (chain_length,)
        Frequencies in Hz, indexed by node.

    Notes
    -----
    ``X_0`` is drawn from the stationary distribution (or is 0 with
    ``chain_start="zero"``; the draw is made either way), then
    ``X_i = a X_{i-1} + s eps_i``. With ``standardize=True``, ``s = sqrt(1 - a^2)``
    and Var X = 1; with ``standardize=False`` (the paper's literal wording),
    ``s = 1`` and Var X = 1 / (1 - a^2). Either way the autocorrelation is
    ``a^r = exp(-r / r0)``.
    """
    a = params.a
    z = rng.standard_normal(params.chain_length)
    if params.standardize:
        innov, sd0 = math.sqrt(1.0 - a * a), 1.0
    else:
        innov, sd0 = 1.0, 1.0 / math.sqrt(1.0 - a * a)
    e = z * innov
    e[0] = z[0] * sd0 if params.chain_start == "stationary" else 0.0
    from scipy.signal import lfilter  # deferred (package docstring)

    x = lfilter([1.0], [1.0, -a], e)
    return params.f0 + params.gamma * x


def random_walk_indices(
    n: int,
    chain_length: int,
    C: float,
    rng: np.random.Generator,
    *,
    boundary: Literal["reflect", "periodic"] = "reflect",
    start: int | Literal["random"] | None = None,
) -> NDArray[np.int64]:
    """Positions g(0..n-1) of the Gaussian random walker on the chain.

    Parameters
    ----------
    n : int
        Number of positions (>= 1).
    chain_length : int
        Number of nodes (>= 2); positions lie in [0, chain_length).
    C : float
        Step standard deviation (nodes, > 0): ``g(j+1) = g(j) + round(C xi_j)``.
    rng : numpy.random.Generator
        Source of ``n - 1`` standard normals (one call).
    boundary : {"reflect", "periodic"}
        "reflect": mirror walls half a node outside the ends (-1 -> 0,
        chain_length -> chain_length - 1), folded repeatedly so steps longer
        than the chain are exact. This keeps the transition matrix symmetric,
        so every node is equally likely in the long run. "periodic": modulo
        chain_length.

    start : int or "random", optional
        g(0): a node of the chain, ``"random"`` (drawn uniformly with
        ``rng.integers``, after the steps), or by default mid-chain, ``chain_length // 2``.

    Returns
    -------
    NDArray[int64], shape (n,)
    """
    if not isinstance(n, Integral) or isinstance(n, bool) or n < 1:
        raise ValueError(f"n must be an integer >= 1, got {n!r}")
    if not isinstance(chain_length, Integral) or isinstance(chain_length, bool):
        raise ValueError(f"chain_length must be an integer, got {chain_length!r}")
    if chain_length < 2:
        raise ValueError(f"chain_length must be >= 2 nodes, got {chain_length}")
    if not is_real(C) or not math.isfinite(C) or C <= 0:
        raise ValueError(f"C must be a finite number > 0 (step SD in nodes), got {C!r}")
    if boundary not in BOUNDARIES:
        raise ValueError(f"boundary must be one of {BOUNDARIES}, got {boundary!r}")
    steps = np.rint(C * rng.standard_normal(int(n) - 1)).astype(np.int64)
    length = int(chain_length)
    if start is None:
        g0 = length // 2
    elif isinstance(start, str) and start == "random":
        g0 = int(rng.integers(length))
    elif isinstance(start, Integral) and not isinstance(start, bool):
        g0 = int(start)
    else:
        raise ValueError(f"start must be a node, 'random' or None, got {start!r}")
    if not 0 <= g0 < length:
        raise ValueError(f"start must be a node in [0, {length}), got {start!r}")
    from gaitfractal.model import _vdp  # deferred: numba (package docstring)

    return _vdp.walk_indices(steps, g0, length, boundary == "periodic")


def inner_frequencies(params: SCPGParams, n: int, rng: np.random.Generator) -> NDArray[np.float64]:
    """Inner frequency of each of n cycles: the chain read by the walker.

    Draws the chain (:func:`ar1_chain`) first, then the walker's steps
    (:func:`random_walk_indices`, step SD :attr:`SCPGParams.step_sd`), then, with
    ``walker_start="random"``, its start; returns ``f_{g(j)}``, j = 0 .. n-1 (Hz).
    """
    chain = ar1_chain(params, rng)
    start = "random" if params.walker_start == "random" else None
    idx = random_walk_indices(n, params.chain_length, params.step_sd, rng,
                              boundary=params.boundary, start=start)
    return chain[idx]


def _as_freqs(inner_freqs: ArrayLike) -> NDArray[np.float64]:
    freqs = np.ascontiguousarray(np.asarray(inner_freqs, dtype=np.float64))
    if freqs.ndim != 1 or freqs.size < 1:
        raise ValueError(
            f"inner_freqs must be a non-empty 1-D array, got shape {np.shape(inner_freqs)}"
        )
    if not np.all(np.isfinite(freqs)) or np.any(freqs <= 0):
        raise ValueError("inner_freqs must be finite and > 0 Hz")
    return freqs


def vdp_stride_intervals(
    inner_freqs: ArrayLike,
    f0: float,
    A: float,
    *,
    mu: float = 1.0,
    p: float = 1.0,
    y0: tuple[float, float] = (1e-3, 0.0),
    dt: float = DEFAULT_DT,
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
    from gaitfractal.model import _vdp  # deferred: numba (package docstring)

    out, n_done, status, _ = _vdp.integrate_cycles(
        freqs, float(f0), float(A), float(mu), float(p), x_init, v_init, float(dt),
        float(max_cycle_periods),
    )
    if status != _vdp.STATUS_OK:
        where = "before the first crossing" if n_done == 0 else f"in cycle {n_done}"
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
    >>> t = simulate(paper_params("normal", False), 100, 1)
    >>> t.shape
    (100,)
    """
    if not isinstance(n_strides, Integral) or isinstance(n_strides, bool) or n_strides < 1:
        raise ValueError(f"n_strides must be an integer >= 1, got {n_strides!r}")
    rng = as_rng(seed_or_rng)
    freqs = inner_frequencies(params, int(n_strides) + params.transient, rng)
    return simulate_from_frequencies(freqs, params)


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
    if set(A) != set(lengths):
        raise ValueError(f"A and lengths must name the same walks, got {sorted(A)} and "
                         f"{sorted(lengths)}")
    n_max = max(int(n) for n in lengths.values())
    freqs = inner_frequencies(base, n_max + base.transient, rng)
    out: dict[str, NDArray[np.float64] | None] = {}
    for walk, a in A.items():
        params = dataclasses.replace(base, A=float(a))
        try:
            out[walk] = simulate_from_frequencies(
                freqs[: int(lengths[walk]) + base.transient], params)
        except (ValueError, RuntimeError):
            if strict:
                raise
            out[walk] = None
    return out


def paired_ensemble(
    base: SCPGParams,
    A: Mapping[str, float],
    lengths: Mapping[str, int],
    seeds: Sequence[int],
) -> dict[tuple[int, str], NDArray[np.float64]]:
    """:func:`paired_series` for each seed (``numpy.random.default_rng(seed)``).

    Returns
    -------
    dict (seed, walk) -> NDArray[float64]
        Stride intervals (s).
    """
    out = {}
    for seed in seeds:
        walks = paired_series(base, A, lengths, np.random.default_rng(seed))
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
        A fit table (columns condition, A, f0; e.g. ``fit_parameters.tsv``). When given,
        the ensemble uses the fitted A of the free and metronome walks and the free
        walk's f0; otherwise the paper's f0 and A.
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
        overrides["f0"] = float(table.loc[conditions["free"].label, "f0"])
        if f0n_from_data:
            overrides["f0n"] = float(table.loc[Condition("normal", False).label, "f0"])
    return paper_params(pace, False, **overrides), A
