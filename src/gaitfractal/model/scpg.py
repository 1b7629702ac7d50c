"""The super central pattern generator (SCPG) model of West & Scafetta (2003).

B. J. West and N. Scafetta, "A nonlinear dynamical model of human gait",
Phys. Rev. E 67, 051917 (2003), section "The SCPG model for human gait"; the
stochastic part follows Ashkenazy et al., Physica A 316, 662 (2002). See
docs/method.md §3 for the choices made where the paper is silent.

The model has two parts.

1. A *stochastic CPG*: a chain of inner ("virtual") frequencies
   ``f_i = f0 + gamma X_i``, i = 0 .. chain_length - 1, with X an AR(1) process,
   ``a = exp(-1 / r0)`` and ``r0 = r0n [1 + B (f0 - f0n)^2]``
   (:func:`~gaitfractal.model.ar1_chain`), read by a Gaussian random walker
   ``g(j + 1) = g(j) + round(C xi_j)`` (:func:`~gaitfractal.model.random_walk_indices`),
   giving the frequency of cycle j,
   ``f_{g(j)}`` (:func:`~gaitfractal.model.inner_frequencies`).
2. A *hard-wired CPG*: the forced Van der Pol oscillator

       x'' + mu (x^2 - p^2) x' + (2 pi f_j)^2 x = A sin(2 pi f0 t),

   whose cycles (upward zero crossing of x to the next one) are the stride
   intervals; the inner frequency switches exactly at each crossing and the
   driver runs on in absolute time (:func:`~gaitfractal.model.vdp_stride_intervals`).

:func:`~gaitfractal.model.simulate` chains the two. The paper's metronome runs reuse the
free runs' frequency series with a larger A: :func:`~gaitfractal.model.paired_series`
draws the frequencies once and drives each walk type with its own A.

This module holds the model's parameters (:class:`SCPGParams`, :func:`paper_params` and
the vocabularies of their choices); the stochastic CPG is in ``model._chain``, the
oscillator in ``model._oscillator`` (over the numba kernels of ``model._vdp``), the
paired realisations and ensembles in ``model._ensemble``, the adaptive reference
integrator in :mod:`gaitfractal.model.reference`; use them through
:mod:`gaitfractal.model`.

Random draws (stable; a seed reproduces a run):
:func:`~gaitfractal.model.inner_frequencies` first draws the chain (``chain_length``
standard normals: one for X_0, then the innovations), then the walker (``n - 1``
standard normals), all with ``rng.standard_normal``. The oscillator itself is deterministic.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from numbers import Integral
from typing import Literal

import numpy as np

from gaitfractal._validation import is_real
from gaitfractal.conditions import check_pace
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
    "paper_params",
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
