"""The Markdown block of the fit's calibration (README block ``calibration``).

The numbers come from :mod:`gaitfractal.fit` (``calibration_table``,
``estimate_inflation``, ``verdict``); this module only renders them.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from gaitfractal.fit import verdict

__all__ = ["calibration_markdown"]


def calibration_markdown(table: pd.DataFrame, *, cohorts: int, ci: float, factor: float,
                         estimated: float, band: tuple[float, float]) -> str:
    """The Markdown block of the calibration (README block ``calibration``).

    Parameters
    ----------
    table : DataFrame
        :func:`~gaitfractal.fit.calibration_table` (with the inflated rows when ``factor != 1``).
    cohorts : int
        K, the number of cohorts fitted.
    ci : float
        Nominal level of the intervals (``fit_ci``).
    factor : float
        ``fit_ci_inflation`` of the run (the factor the fit applies).
    estimated : float
        :func:`~gaitfractal.fit.estimate_inflation` on the estimation half.
    band : (float, float)
        Acceptable coverage (config ``calibration_band_min``, ``_max``).

    Examples
    --------
    >>> t = pd.DataFrame({"condition": "slow-free", "target": ["condition", "gmean"],
    ...                   "intervals": "raw", "cohorts": "all", "n": 50, "covered": 47,
    ...                   "coverage": 0.94, "coverage_low": 0.84, "coverage_high": 0.98,
    ...                   "mean_log_bias": 0.01, "median_log_bias": 0.0, "rel_bias": 0.02,
    ...                   "width": 1.5, "factor_needed": 0.9})
    >>> md = calibration_markdown(t, cohorts=50, ci=0.95, factor=1.0, estimated=1.0,
    ...                           band=(0.90, 0.99))
    >>> "| slow-free | 0.94 [0.84, 0.98] | 0.94 [0.84, 0.98] | +0.0 % | 1.50 |" in md
    True
    >>> "**Verdict: calibrated**" in md
    True
    """
    lo, hi = band
    inflated = factor != 1
    kind = "inflated" if inflated else "raw"

    def cell(target: str, intervals: str, cond: str) -> str:
        r = table[(table.target == target) & (table.intervals == intervals)
                  & (table.condition == cond)]
        if r.empty:
            return "–"
        r = r.iloc[0]
        return f"{r.coverage:.2f} [{r.coverage_low:.2f}, {r.coverage_high:.2f}]"

    conds = list(pd.unique(table["condition"]))
    ok = verdict(table, band=band, target="condition", intervals=kind)
    n_score = int(table[(table.intervals == kind)].n.iloc[0]) if len(table) else 0
    lines = [f"Calibration of the fit's {ci:.0%} intervals of A on {cohorts} synthetic "
             "cohorts of known truth (`make calibrate`; docs/method.md §4). Coverage "
             "(Wilson 95 % interval) of the condition's A (`A_condition`) and of the "
             "geometric mean of the subjects' A; bias = median of ln(A_hat / A_condition) "
             "as a percentage; width = median A_high / A_low.", ""]
    header = ["condition", f"coverage, A_condition ({kind})", f"coverage, subject gmean ({kind})"]
    if inflated:
        header.insert(1, "coverage, A_condition (raw)")
    lines += ["| " + " | ".join([*header, "bias of A", "width"]) + " |",
              "|" + "---|" * (len(header) + 2)]
    for cond in conds:
        cells = [cond]
        if inflated:
            cells.append(cell("condition", "raw", cond))
        cells += [cell("condition", kind, cond), cell("gmean", kind, cond)]
        r = table[(table.target == "condition") & (table.intervals == "raw")
                  & (table.condition == cond)].iloc[0]
        w = table[(table.target == "condition") & (table.intervals == kind)
                  & (table.condition == cond)].iloc[0]
        cells += [f"{100 * np.expm1(r.median_log_bias):+.1f} %", f"{w.width:.2f}"]
        lines.append("| " + " | ".join(cells) + " |")
    lines.append("")
    band_s = f"[{lo:.2f}, {hi:.2f}]"
    if inflated:
        lines.append(f"Widening rule: the fit multiplies each interval's half-width in ln A "
                     f"by `fit_ci_inflation` = {factor:.3g} about its centre; the factor "
                     f"estimated on the even cohorts is {estimated:.3g}, and the widened "
                     f"intervals are scored on the {n_score} odd cohorts only.")
    else:
        lines.append(f"Intervals as bootstrapped (`fit_ci_inflation` = 1); the widening "
                     f"factor the even cohorts would call for is {estimated:.3g}.")
    lines.append("")
    if ok:
        lines.append(f"**Verdict: calibrated** — every condition's coverage of A_condition "
                     f"lies in {band_s}.")
    else:
        sel = table[(table.target == "condition") & (table.intervals == kind)]
        low = sel[sel.coverage < lo].condition.tolist()
        high = sel[sel.coverage > hi].condition.tolist()
    if not ok and not low and (sel.coverage_low <= hi).all():
        # no condition undercovers, and where a point estimate exceeds the band its Wilson
        # interval still reaches into it: with n scored cohorts coverage moves in steps of
        # 1 / n (24 / 25 = 0.96 and 25 / 25 = 1.00 are the values near the band's top), and
        # a true 0.95 gives n of n with probability 0.95^n (0.28 for n = 25)
        lines.append(f"**Verdict: calibrated within sampling error** — no condition's "
                     f"coverage of A_condition is below {lo:.2f}; above {hi:.2f} in "
                     f"{', '.join(high)}, where the Wilson interval still overlaps {band_s} "
                     f"(coverage is measured in steps of 1/{n_score}).")
    elif not ok:
        advice = ""
        if low and not inflated and estimated > 1:
            advice = f"; set `fit_ci_inflation` to {estimated:.3g} and rerun"
        elif high and not low:
            advice = "; the intervals are too wide there, which the widening rule cannot mend"
        lines.append("**Verdict: not calibrated** — coverage of A_condition "
                     + "; ".join(part for part in (
                         f"below {lo:.2f} in {', '.join(low)}" if low else "",
                         f"above {hi:.2f} in {', '.join(high)}" if high else "") if part)
                     + advice + ".")
    return "\n".join(lines) + "\n"
