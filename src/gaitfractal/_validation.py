"""Argument checks shared by the numerical modules (private).

Each check coerces what it can and raises ``ValueError`` with a message that names the
argument, what it got, and what to pass instead. ``assert`` is kept for internal
invariants only.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from numbers import Integral, Real
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = [
    "as_finite",
    "as_rng",
    "as_series",
    "check_fraction",
    "check_int",
    "check_positive",
    "check_rng",
    "check_seeds",
    "is_int",
    "is_real",
]


def is_real(value: object) -> bool:
    """A real number that is not a bool."""
    return isinstance(value, Real) and not isinstance(value, bool)


def is_int(value: object) -> bool:
    """An integer (Python or numpy) that is not a bool."""
    return isinstance(value, Integral) and not isinstance(value, bool)


def as_series(x: ArrayLike, name: str = "x", *, min_len: int = 0) -> NDArray[np.float64]:
    """A finite 1-D float array with at least ``min_len`` values."""
    arr = np.asarray(x, dtype=float)
    if arr.ndim != 1:
        raise ValueError(f"{name} must be 1-D, got shape {arr.shape}; pass a single series.")
    if arr.size < min_len:
        raise ValueError(
            f"{name} must be 1-D with at least {min_len} values, got shape {arr.shape}."
        )
    if not np.all(np.isfinite(arr)):
        bad = int(np.flatnonzero(~np.isfinite(arr))[0])
        raise ValueError(
            f"{name} contains non-finite values (first at index {bad}: {arr[bad]}); "
            "remove or interpolate NaN/inf samples first."
        )
    return arr


def as_finite(values: ArrayLike, name: str) -> NDArray[np.float64]:
    """A non-empty flattened array of finite floats."""
    arr = np.asarray(values, dtype=float).ravel()
    if arr.size == 0:
        raise ValueError(f"{name} is empty; need at least one value.")
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{name} contains non-finite values; drop NaN/inf first.")
    return arr


def check_positive(name: str, value: Any, hint: str, *, allow_zero: bool = False) -> float:
    """A float > 0 (>= 0 with ``allow_zero``); ``hint`` says what to pass instead."""
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a number, got {value!r}; {hint}.") from None
    ok = v >= 0 if allow_zero else v > 0
    if math.isnan(v) or not ok:
        kind = "non-negative" if allow_zero else "positive"
        raise ValueError(f"{name} must be {kind}, got {value!r}; {hint}.")
    return v


def check_int(name: str, value: Any, *, minimum: int = 1, hint: str = "") -> int:
    """An integer >= ``minimum`` (bools are rejected)."""
    if not is_int(value) or value < minimum:
        kind = "a positive integer" if minimum == 1 else f"an integer >= {minimum}"
        raise ValueError(f"{name} must be {kind}, got {value!r}{'; ' + hint if hint else ''}.")
    return int(value)


def check_fraction(name: str, value: Any, *, example: float = 0.95) -> float:
    """A number strictly between 0 and 1 (e.g. an interval level)."""
    if not is_real(value) or not 0 < value < 1:
        raise ValueError(f"{name} must lie in (0, 1), got {value!r}; e.g. {example}.")
    return float(value)


def check_rng(rng: Any) -> np.random.Generator:
    """A ``numpy.random.Generator`` (no global state, no legacy RandomState)."""
    if not isinstance(rng, np.random.Generator):
        raise ValueError(
            f"rng must be a numpy.random.Generator, got {type(rng).__name__}; "
            "pass numpy.random.default_rng(seed)."
        )
    return rng


def as_rng(seed_or_rng: Any) -> np.random.Generator:
    """A Generator, made from an int seed when one is given."""
    if isinstance(seed_or_rng, np.random.Generator):
        return seed_or_rng
    if is_int(seed_or_rng):
        return np.random.default_rng(int(seed_or_rng))
    raise ValueError(
        f"seed_or_rng must be an int seed or a numpy.random.Generator, got {seed_or_rng!r}"
    )


def check_seeds(seeds: Sequence[int], minimum: int = 1) -> tuple[int, ...]:
    """Distinct non-negative integer seeds, at least ``minimum`` of them."""
    try:
        out = tuple(seeds)
    except TypeError:
        raise ValueError(
            f"seeds must be a sequence of integers, got {seeds!r}; e.g. range(20)."
        ) from None
    for s in out:
        if not is_int(s) or s < 0:
            raise ValueError(f"seeds must be non-negative integers, got {s!r}; e.g. range(20).")
    out = tuple(int(s) for s in out)
    if len(set(out)) != len(out):
        raise ValueError(f"seeds has duplicates: {out}; pass distinct seeds.")
    if len(out) < minimum:
        raise ValueError(
            f"too few seeds: got {len(out)}, need at least {minimum} "
            f"(use >= 20 for a real fit, e.g. seeds=range(20))."
        )
    return out
