"""The Markdown summary of the calibration of the engine's intervals (docs/method.md §4.4)."""

from __future__ import annotations

import pandas as pd

__all__ = ["calibration_markdown"]


def calibration_markdown(table: pd.DataFrame, verdict: tuple[bool, list[str]], *,
                         cohorts: int, stamp: str, commit: str,
                         minutes: float | None = None) -> str:
    """The verdict (the rule of docs/method.md §4.4) and the coverage per variant and
    parameter.

    Examples
    --------
    >>> t = pd.DataFrame({"variant": ["none"], "param": ["A"], "n": [100], "covered": [95],
    ...                   "coverage": [0.95], "coverage_low": [0.89], "coverage_high": [0.98],
    ...                   "prior_only": [0.1], "rhat_median": [1.02], "failed": [0]})
    >>> text = calibration_markdown(t, (True, ["A: pass"]), cohorts=100, stamp="ab12",
    ...                             commit="c0ffee").splitlines()
    >>> text[0], text[4], text[-1]  # doctest: +NORMALIZE_WHITESPACE
    ('**Verdict: pass** (docs/method.md §4.4): A: pass.',
     '| none | A | 100 | 95 | 0.95 [0.89, 0.98] | 10 % | 1.02 | 0 |',
     '100 cohorts; settings hash ab12, commit c0ffee.')
    """
    ok, lines = verdict
    out = [f"**Verdict: {'pass' if ok else 'fail'}** (docs/method.md §4.4): "
           + "; ".join(lines) + ".", "",
           "| variant | parameter | cohorts | intervals holding the truth | coverage "
           "[Wilson 95 %] | prior-only | median R-hat | failed |",
           "|---|---|---|---|---|---|---|---|"]
    for r in table.itertuples():
        out.append(f"| {r.variant} | {r.param} | {int(r.n)} | {int(r.covered)} | "
                   f"{r.coverage:.2f} [{r.coverage_low:.2f}, {r.coverage_high:.2f}] | "
                   f"{100 * r.prior_only:.0f} % | {r.rhat_median:.3g} | {int(r.failed)} |")
    tail = f"; {minutes:.1f} min of jobs" if minutes is not None else ""
    out += ["", f"{cohorts} cohorts; settings hash {stamp}, commit {commit}{tail}."]
    return "\n".join(out) + "\n"
