"""Effects tested across subjects: the metronome's effect on the fitted forcing A.

Each subject walks every pace free and with the metronome, so the fits of one subject are
not independent replicates: :func:`metronome_effect` first reduces each subject to one
number (the mean over paces of log A_metronome - log A_free) and tests those, one per
subject (docs/method.md §4).
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from gaitfractal.estimators.stats import t_quantile

__all__ = ["metronome_effect"]


def metronome_effect(subjects: pd.DataFrame, *, ci: float = 0.95) -> pd.DataFrame:
    """The metronome's effect on A, tested with one paired difference per subject.

    Parameters
    ----------
    subjects : DataFrame
        Per-subject fits (``fit_subjects.tsv``): subject, pace, metronome, A.
    ci : float
        Level of the interval of the effect.

    Returns
    -------
    DataFrame
        One row: n_subjects, n_pairs (subject-pace pairs used), n_up (subjects whose mean
        log ratio is positive), sign_p (two-sided sign test over subjects), wilcoxon_p
        (two-sided exact Wilcoxon signed-rank test over subjects), ratio (geometric mean
        over subjects of A_metronome / A_free), ratio_low, ratio_high (Student-t interval
        of the mean log ratio over subjects, back-transformed), ci.

    Examples
    --------
    >>> fits = pd.DataFrame({"subject": list("aabbcc") * 2, "pace": ["slow", "fast"] * 6,
    ...                      "metronome": [False] * 6 + [True] * 6,
    ...                      "A": [1, 2, 1, 2, 1, 2, 4, 8, 3, 6, 5, 10]})
    >>> row = metronome_effect(fits).iloc[0]
    >>> int(row.n_subjects), int(row.n_up), round(float(row.ratio), 3)
    (3, 3, 3.915)
    """
    if not 0 < ci < 1:
        raise ValueError(f"ci must lie in (0, 1), got {ci}")
    need = {"subject", "pace", "metronome", "A"}
    if not need <= set(subjects.columns):
        raise ValueError(f"subjects lacks columns {sorted(need - set(subjects.columns))}")
    wide = subjects.pivot_table(index=["subject", "pace"], columns="metronome", values="A")
    wide = wide.dropna()
    if True not in wide.columns or False not in wide.columns or wide.empty:
        raise ValueError("no subject has both a free and a metronome fit at one pace")
    log_ratio = np.log(wide[True] / wide[False]).groupby(level="subject").mean()

    d = log_ratio.to_numpy(dtype=float)
    n = d.size
    up = int((d > 0).sum())
    nonzero = int((d != 0).sum())
    from scipy.stats import binomtest, wilcoxon  # here: scipy.stats costs a second

    sign_p = binomtest(up, nonzero, 0.5).pvalue if nonzero else float("nan")
    wil_p = wilcoxon(d).pvalue if nonzero >= 1 and n >= 2 else float("nan")
    mean = float(d.mean())
    if n >= 2:
        half = float(t_quantile(0.5 + ci / 2, n - 1) * d.std(ddof=1) / np.sqrt(n))
    else:
        half = float("nan")
    return pd.DataFrame([{"n_subjects": n, "n_pairs": len(wide), "n_up": up,
                          "sign_p": float(sign_p), "wilcoxon_p": float(wil_p),
                          "ratio": float(np.exp(mean)), "ratio_low": float(np.exp(mean - half)),
                          "ratio_high": float(np.exp(mean + half)), "ci": ci}])
