"""Each multifractality statistic against its surrogate nulls, in its own direction.

:data:`ESTIMATORS` names the statistic of each estimator and :data:`DIRECTION` its
multifractal direction (c2 lower, delta_h or sigma higher); :func:`null_tests` turns an
observed row and the statistics of its surrogates into z-scores and one-sided empirical
p-values (:func:`~gaitfractal.estimators.stats.empirical_test`; docs/method.md §5).
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
from numpy.typing import ArrayLike

from gaitfractal.estimators.stats import empirical_test

__all__ = ["DIRECTION", "ESTIMATORS", "ESTIMATOR_LABELS", "null_tests"]

#: The statistic of each estimator.
ESTIMATORS = {"leaders": "c2", "mfdfa": "delta_h", "struzik": "sigma"}
#: +1: a larger value is more multifractal; -1: a smaller one (c2 < 0).
DIRECTION = {"c2": -1.0, "delta_h": 1.0, "sigma": 1.0}
#: The name of each estimator's statistic in tables and figures.
ESTIMATOR_LABELS = {"leaders": "wavelet-leader c2", "mfdfa": "MFDFA Δh", "struzik": "Struzik σ"}


def null_tests(observed: Mapping[str, float],
               null: Mapping[str, Mapping[str, ArrayLike]]) -> dict[str, float]:
    """z-scores and one-sided empirical p-values of each statistic against each null.

    Parameters
    ----------
    observed : mapping
        The observed c2, delta_h and sigma (e.g.
        :func:`~gaitfractal.estimators.multifractal_statistics`).
    null : mapping
        kind -> statistic -> surrogate values
        (:func:`~gaitfractal.estimators.multifractal_null`); a statistic missing from a
        kind is not tested.

    Returns
    -------
    dict
        ``z_<stat>_<kind>`` and ``p_<stat>_<kind>``, in the multifractal direction of
        :data:`DIRECTION`: z > 0 and a small p mean "more multifractal than the null"
        (c2 more negative, delta_h or sigma larger); also ``null_<stat>_<kind>`` (the
        surrogates' mean).

    Examples
    --------
    >>> null = {"phase": {"c2": [0.01, -0.01, 0.0, 0.02], "delta_h": [0.1, 0.2, 0.1, 0.15],
    ...                   "sigma": [0.06, 0.07, 0.065, 0.06]}}
    >>> t = null_tests({"c2": -0.05, "delta_h": 0.1, "sigma": 0.09}, null)
    >>> t["p_c2_phase"], t["p_sigma_phase"], bool(t["z_c2_phase"] > 0)
    (0.2, 0.2, True)
    """
    out = {}
    for kind, stats in null.items():
        for stat, sign in DIRECTION.items():
            if stat not in stats:
                continue
            values = np.asarray(stats[stat], dtype=float)
            z, p = empirical_test(sign * float(observed[stat]), sign * values)
            out.update({f"null_{stat}_{kind}": float(values.mean()), f"z_{stat}_{kind}": z,
                        f"p_{stat}_{kind}": p})
    return out
