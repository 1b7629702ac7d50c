"""The Markdown summary of the optional shared fit (:func:`gaitfractal.fit.fit_shared`).

The table comes from :func:`gaitfractal.fit.shared_tables`; this module only renders it.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

__all__ = ["shared_summary"]


def _g(v: float) -> str:
    return "nan" if not np.isfinite(v) else f"{v:.3g}"


def shared_summary(params: pd.DataFrame, *, wall_time: float | None = None,
                   n_seeds: int | None = None) -> str:
    """Markdown summary of the per-parameter table of :func:`~gaitfractal.fit.shared_tables`.

    Parameters
    ----------
    params : DataFrame
        The ``params`` table (with ``truth`` where known).
    wall_time : float, optional
        Seconds the fit took (with its profile).
    n_seeds : int, optional
        Seeds per candidate, for the text.

    Returns
    -------
    str
        A table (parameter, start, estimate, 95 % interval and its kind, truth) and a
        line on convergence, objective, candidates and time.

    Examples
    --------
    >>> row = {"parameter": "gamma", "start": 0.035, "estimate": 0.0201, "low": 0.017,
    ...        "high": 0.024, "interval": "profile", "interval_open": "",
    ...        "objective": 9.5, "initial_objective": 3500.0, "converged": True,
    ...        "reason": "Optimization terminated successfully.", "n_candidates": 90,
    ...        "n_profile_candidates": 60, "xatol": 0.02, "fatol": 0.5, "truth": 0.02}
    >>> print(shared_summary(pd.DataFrame([row]), wall_time=600))  # doctest: +NORMALIZE_WHITESPACE
    | parameter | start | estimate | 95 % interval | truth |
    |---|---|---|---|---|
    | gamma | 0.035 | 0.0201 | [0.017, 0.024] (profile) | 0.02 |
    <BLANKLINE>
    Converged (xatol 0.02 in log parameter, fatol 0.5): Optimization terminated successfully.
    Objective 3.5e+03 -> 9.5 after 90 candidates; 60 more for the profile; 10.0 min.
    """
    has_truth = "truth" in params.columns
    head = "| parameter | start | estimate | 95 % interval |" + (" truth |" if has_truth
                                                                  else "")
    lines = [head, "|---" * (5 if has_truth else 4) + "|"]
    for r in params.itertuples(index=False):
        if r.interval:
            lo = ("< " if r.interval_open in ("lower", "both") else "") + _g(r.low)
            hi = ("> " if r.interval_open in ("upper", "both") else "") + _g(r.high)
            iv = f"[{lo}, {hi}] ({r.interval}{', open' if r.interval_open else ''})"
        else:
            iv = "not profiled"
        cells = [r.parameter, _g(r.start), _g(r.estimate), iv]
        if has_truth:
            cells.append(_g(r.truth))
        lines.append("| " + " | ".join(map(str, cells)) + " |")
    r = params.iloc[0]
    status = "Converged" if bool(r.converged) else "Not converged"
    seeds = f" ({n_seeds} seeds per candidate)" if n_seeds else ""
    tail = f"; {wall_time / 60:.1f} min" if wall_time is not None else ""
    lines += ["", f"{status} (xatol {_g(r.xatol)} in log parameter, fatol {_g(r.fatol)}): "
              f"{r.reason}",
              f"Objective {_g(r.initial_objective)} -> {_g(r.objective)} after "
              f"{int(r.n_candidates)} candidates{seeds}; "
              f"{int(r.n_profile_candidates)} more for the profile{tail}."]
    return "\n".join(lines) + "\n"
