"""The Markdown summary of the optional shared fit (:func:`gaitfractal.fit.fit_shared`).

The table comes from :func:`gaitfractal.fit.shared_tables`; this module only renders it.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from gaitfractal.report.groups import predictive_name

__all__ = ["shared_summary"]


def _g(v: float) -> str:
    return "nan" if not np.isfinite(v) else f"{v:.3g}"


def shared_summary(params: pd.DataFrame, *, wall_time: float | None = None,
                   alpha: float = 0.05, emulator: pd.DataFrame | None = None) -> str:
    """Markdown summary of the shared fit's table (:func:`~gaitfractal.fit.shared_tables`).

    The model's adequacy comes first (conditions whose posterior predictive p is below
    ``alpha``), then one row per parameter (median, 95 % interval, whether the data
    narrowed the prior, truth where known), then the sampler's diagnostics and, given
    ``emulator`` (:func:`~gaitfractal.fit.shared_emulators`' check table), the largest
    error of the emulators at the shared posterior, before and after its refinement.

    Examples
    --------
    >>> rows = [{"param": "gamma", "condition": "", "median": 0.0201, "low": 0.017,
    ...          "high": 0.024, "prior_only": False, "predictive_p": np.nan},
    ...         {"param": "A", "condition": "slow-free", "median": 2.1, "low": 1.5,
    ...          "high": 2.9, "prior_only": False, "predictive_p": 0.4}]
    >>> t = pd.DataFrame(rows).assign(rhat=1.02, ess=900.0, acceptance=0.2)
    >>> print(shared_summary(t, wall_time=42))  # doctest: +NORMALIZE_WHITESPACE
    The shared model fits every condition (posterior predictive p: slow-free 0.4).
    <BLANKLINE>
    | parameter | median [95 % interval] |
    |---|---|
    | gamma | 0.0201 [0.017, 0.024] |
    | A (slow-free) | 2.1 [1.5, 2.9] |
    <BLANKLINE>
    Sampler: R-hat 1.02, effective sample size 900, acceptance 0.2; 42 s.
    """
    has_truth = "truth" in params.columns and params["truth"].notna().any()
    A = params[params["param"] == "A"]
    bad = A[A["predictive_p"] < alpha]
    fine = ", ".join(f"{r.condition} {r.predictive_p:.2g}" for r in A.itertuples()
                     if not r.predictive_p < alpha)
    how = predictive_name(A)
    if bad.empty:
        lines = [f"The shared model fits every condition ({how.rstrip(',')}: {fine})."]
    else:
        lines = ["The shared model does not fit " + ", ".join(
            f"{r.condition} ({how} = {r.predictive_p:.2g} < {alpha:g})"
            for r in bad.itertuples()) + ": its parameters are the closest the model "
            "comes, not estimates." + (f" It fits {fine}." if fine else "")]
    head = "| parameter | median [95 % interval] |" + (" truth |" if has_truth else "")
    lines += ["", head, "|---|---|" + ("---|" if has_truth else "")]
    for r in params.itertuples(index=False):
        name = f"A ({r.condition})" if r.param == "A" else r.param
        note = (" (prior only)" if bool(r.prior_only) else
                " (prior edge: a bound)" if bool(getattr(r, "prior_edge", False)) else "")
        cells = [name, f"{_g(r.median)} [{_g(r.low)}, {_g(r.high)}]{note}"]
        if has_truth:
            cells.append(_g(r.truth))
        lines.append("| " + " | ".join(cells) + " |")
    r = params.iloc[0]
    tail = f"; {wall_time:.0f} s" if wall_time is not None else ""
    lines += ["", f"Sampler: R-hat {r.rhat:.3g}, effective sample size {r.ess:.0f}, "
              f"acceptance {r.acceptance:.2g}{tail}."]
    if emulator is not None and len(emulator):
        worst = emulator.groupby("round")["error_sd"].max()
        before = (f" (the conditions' own emulators there: {worst[0]:.2f})"
                  if 0 in worst.index else "")
        n = emulator[emulator["round"] == worst.index.max()]
        lines += ["", f"Emulators refined around the shared posterior: largest error "
                  f"{worst.iloc[-1]:.2f} SD of one series over conditions and statistics"
                  f"{before}, measured at {int(n['points'].iloc[0])} held-out points x "
                  f"{int(n['replicates'].iloc[0])} series per condition."]
    return "\n".join(lines) + "\n"
