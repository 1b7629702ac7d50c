"""The Wilson score interval of a binomial proportion (the calibration's coverages)."""

from __future__ import annotations

import numpy as np
from scipy.stats import norm

from gaitfractal._validation import check_int

__all__ = ["wilson_interval"]


def wilson_interval(successes: int, n: int, level: float = 0.95) -> tuple[float, float]:
    """Wilson score interval of a binomial proportion.

    Examples
    --------
    >>> lo, hi = wilson_interval(45, 50)
    >>> round(lo, 4), round(hi, 4)
    (0.7864, 0.9565)
    >>> wilson_interval(0, 0)
    (nan, nan)
    """
    n = check_int("n", n, minimum=0)
    successes = check_int("successes", successes, minimum=0)
    if successes > n:
        raise ValueError(f"successes ({successes}) exceeds n ({n})")
    if not 0 < level < 1:
        raise ValueError(f"level must lie in (0, 1), got {level!r}")
    if n == 0:
        return float("nan"), float("nan")
    z = float(norm.ppf((1 + level) / 2))
    p = successes / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z / (1 + z * z / n) * np.sqrt(p * (1 - p) / n + z * z / (4 * n * n))
    return float(max(0.0, centre - half)), float(min(1.0, centre + half))
