"""The stochastic CPG of the SCPG model: the AR(1) chain of inner frequencies, read by a
Gaussian random walker (private; use :mod:`gaitfractal.model`).

Random draws (stable; a seed reproduces a run): :func:`inner_frequencies` first draws
the chain (``chain_length`` standard normals: one for X_0, then the innovations), then
the walker (``n - 1`` standard normals), all with ``rng.standard_normal``.
"""

from __future__ import annotations

import math
from numbers import Integral
from typing import Literal

import numpy as np
from numpy.typing import NDArray

from gaitfractal._validation import is_real
from gaitfractal.model import _vdp
from gaitfractal.model.scpg import SCPGParams
from gaitfractal.vocabulary import BOUNDARIES

__all__ = ["ar1_chain", "inner_frequencies", "random_walk_indices"]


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
    x = _vdp.ar1_filter(e, a)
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
