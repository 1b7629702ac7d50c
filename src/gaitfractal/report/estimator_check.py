"""The estimators on exact fGn of known H, stated in a few lines of Markdown.

:func:`fgn_check_markdown` renders the table of
:func:`gaitfractal.estimators.fgn_check` (docs/method.md §2).
"""

from __future__ import annotations

from collections.abc import Sequence

import pandas as pd

__all__ = ["fgn_check_markdown"]


def _span(values: pd.Series, fmt: str) -> str:
    lo, hi = float(values.min()), float(values.max())
    return format(lo, fmt) if format(lo, fmt) == format(hi, fmt) else (
        f"{format(lo, fmt)} to {format(hi, fmt)}")


def _range(values: Sequence[float], fmt: str) -> str:
    lo, hi = min(values), max(values)
    return format(lo, fmt) if lo == hi else f"{format(lo, fmt)}-{format(hi, fmt)}"


def fgn_check_markdown(table: pd.DataFrame, *, quote_length: int = 3000) -> str:
    """A short Markdown statement of a :func:`~gaitfractal.estimators.fgn_check` table.

    Parameters
    ----------
    table : pandas.DataFrame
        The table of :func:`~gaitfractal.estimators.fgn_check`.
    quote_length : int
        The length N at which the width of a monofractal series is quoted; the table's
        length nearest to it is used.

    Returns
    -------
    str
        A few lines: the ranges of H and N, the series per cell, the range of the h0 bias
        and of the DFA alpha bias, the range over H of the mean sigma (and of its SD
        between series) at the quoted length, and the mean sigma at each length.

    Examples
    --------
    >>> t = pd.DataFrame({"H": [0.5, 0.8], "N": [1000, 1000], "n_series": [10, 10],
    ...                   "h0_bias": [0.012, 0.025], "h0_bias_se": [0.004, 0.005],
    ...                   "sigma_mean": [0.06, 0.062], "sigma_sd": [0.005, 0.006],
    ...                   "alpha_bias": [-0.01, -0.06]})
    >>> print(fgn_check_markdown(t).splitlines()[0])
    Exact fGn, 10 series per cell, H = 0.5-0.8, N = 1000:
    """
    missing = {"H", "N", "n_series", "h0_bias", "h0_bias_se", "sigma_mean", "sigma_sd",
               "alpha_bias"} - set(table.columns)
    if missing or table.empty:
        raise ValueError(f"fgn_check_markdown needs a non-empty fgn_check table; "
                         f"missing columns: {sorted(missing)}")
    lengths = sorted(int(n) for n in table["N"].unique())
    near = min(lengths, key=lambda n: (abs(n - quote_length), n))
    at = table[table["N"] == near].sort_values("H")
    n_series = _range(table["n_series"].tolist(), "d")
    return "\n".join([
        f"Exact fGn, {n_series} series per cell, H = {_range(table['H'].tolist(), 'g')}, "
        f"N = {', '.join(map(str, lengths))}:",
        f"- Hölder h0: mean h0 − (H − 1) = {_span(table.h0_bias, '+.3f')} over the cells "
        f"(standard errors up to {table.h0_bias_se.max():.3f})",
        f"- DFA: mean α − H = {_span(table.alpha_bias, '+.3f')}",
        f"- width of a monofractal series of {near} points: σ = "
        f"{_span(at.sigma_mean, '.3f')} (mean over series, H = {_range(at.H.tolist(), 'g')}; "
        f"SD between series {_span(at.sigma_sd, '.3f')}): a width of that size is no "
        "evidence of multifractality without the surrogate comparison",
        "- mean σ by length (over H): " + ", ".join(
            f"N = {n}: {table.loc[table['N'] == n, 'sigma_mean'].mean():.3f}"
            for n in lengths),
    ]) + "\n"
