"""One series in, the pipeline's statistics out: Hölder exponents, their Gaussian fit, DFA.

The estimator settings live in one frozen :class:`AnalysisSettings`, built from the flat
configuration keys (``holder_*``, ``dfa_*``), so that real records, simulated series and
surrogates are all analysed the same way.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import asdict, dataclass, fields

import numpy as np
import pandas as pd
from numpy.typing import ArrayLike, NDArray

from gaitfractal.dfa import dfa_alpha
from gaitfractal.holder import (
    HolderResult,
    cohort_histogram,
    fit_gaussian_histogram,
    gaussian_fit,
    local_holder_exponents,
)

__all__ = [
    "AnalysisSettings",
    "analyse_series",
    "cohort_bootstrap",
    "condition_histograms",
    "diagnostics_table",
    "ensemble_histograms",
    "summarise",
]

PACES = ("slow", "normal", "fast")
Panel = tuple[NDArray[np.float64], NDArray[np.float64], float, float]


@dataclass(frozen=True)
class AnalysisSettings:
    """Estimator settings (method.md §2 defaults); scale limits relative to the length N.

    Attributes
    ----------
    s_lo : float
        Small scale (samples) at which local exponents are read.
    voices : int
        Scales per octave.
    s_max_fraction : float
        Largest scale as a fraction of N (1/16).
    fit_min, fit_max_fraction : float
        Fit range of the mean-field exponent: from ``fit_min`` samples (0: s_lo) to
        ``fit_max_fraction * N`` (0: the largest scale).
    slope_bound : float
        Bound on |d ln|W| / d ln s| between linked maxima.
    coi : float
        Cone-of-influence factor: maxima within ``coi * s`` of an end are dropped.
    bin_width : float
        Histogram bin of the Gaussian fit.
    dfa_order, dfa_windows, dfa_min_window, dfa_max_window_fraction
        DFA cross-check: detrending order, number of log-spaced windows, smallest window
        (strides), largest window as a fraction of N.
    """

    s_lo: float = 2.0
    voices: int = 8
    s_max_fraction: float = 1 / 16
    fit_min: float = 0.0
    fit_max_fraction: float = 0.0
    slope_bound: float = 2.0
    coi: float = 3.0
    bin_width: float = 0.02
    dfa_order: int = 1
    dfa_windows: int = 16
    dfa_min_window: int = 10
    dfa_max_window_fraction: float = 1 / 8

    @classmethod
    def from_config(cls, config: Mapping[str, object]) -> AnalysisSettings:
        """Build from flat keys ``holder_<field>`` and ``dfa_<field>`` (missing: default)."""
        values = {}
        for f in fields(cls):
            key = f.name if f.name.startswith("dfa_") else f"holder_{f.name}"
            if key in config:
                values[f.name] = type(f.default)(config[key])
        return cls(**values)

    def holder_kwargs(self, n: int) -> dict[str, object]:
        """Keyword arguments of :func:`local_holder_exponents` for a series of length n."""
        s_max = max(2 * self.s_lo, n * self.s_max_fraction)
        lo = self.fit_min or self.s_lo
        hi = self.fit_max_fraction * n if self.fit_max_fraction else None
        return {"s_lo": self.s_lo, "voices": self.voices, "s_max": s_max,
                "fit_range": None if (lo == self.s_lo and hi is None) else (lo, hi or s_max),
                "slope_bound": self.slope_bound, "coi": self.coi}

    def dfa_kwargs(self, n: int) -> dict[str, object]:
        """Keyword arguments of :func:`dfa_alpha` for a series of length n."""
        return {"order": self.dfa_order, "n_windows": self.dfa_windows,
                "min_window": self.dfa_min_window,
                "max_window": int(n * self.dfa_max_window_fraction)}

    def as_dict(self) -> dict[str, object]:
        return asdict(self)


def analyse_series(x: ArrayLike, settings: AnalysisSettings = AnalysisSettings(), *,
                   dfa: bool = True) -> tuple[HolderResult, dict[str, float]]:
    """Local Hölder exponents of a stride series and its summary statistics.

    Parameters
    ----------
    x : array_like, shape (N,)
        Stride intervals (s).
    settings : AnalysisSettings
    dfa : bool
        Also compute the DFA exponent (``alpha``; NaN when False).

    Returns
    -------
    result : HolderResult
        The exponents and the mean-field fit.
    summary : dict
        n_strides, mean_s, cv, h0 and sigma (Gaussian fit of the histogram), h_mean and
        h_sd (sample mean and SD of the exponents), n_h, hbar, alpha.
    """
    x = np.asarray(x, dtype=float)
    return summarise(x, holder_kwargs=settings.holder_kwargs(x.size),
                     bin_width=settings.bin_width,
                     dfa_kwargs=settings.dfa_kwargs(x.size) if dfa else None)


def summarise(x: ArrayLike, *, holder_kwargs: Mapping[str, object], bin_width: float,
              dfa_kwargs: Mapping[str, object] | None
              ) -> tuple[HolderResult, dict[str, float]]:
    """The statistics of one series for explicit estimator keyword arguments.

    The one place where a series becomes (h0, sigma, cv, alpha, ...): used by
    :func:`analyse_series` and by the fit's simulations. ``dfa_kwargs=None`` skips DFA.
    """
    x = np.asarray(x, dtype=float)
    result = local_holder_exponents(x, **holder_kwargs)
    fit = gaussian_fit(result.h, bin_width=bin_width)
    alpha = dfa_alpha(x, **dfa_kwargs) if dfa_kwargs is not None else float("nan")
    summary = {"n_strides": int(x.size), "mean_s": float(x.mean()),
               "cv": float(x.std(ddof=1) / x.mean()), "h0": fit.h0, "sigma": fit.sigma,
               "h_mean": fit.mean, "h_sd": fit.sd, "n_h": int(fit.n), "hbar": result.hbar,
               "alpha": float(alpha)}
    return result, summary


def condition_histograms(h_by_record: Mapping[str, ArrayLike], records: pd.DataFrame, *,
                         metronome: bool, subject: str | None = None,
                         bin_width: float = 0.02) -> dict[str, Panel]:
    """Histograms and Gaussian fits of one walk type, slow / normal / fast.

    Parameters
    ----------
    h_by_record : mapping record -> array_like
        Local Hölder exponents of each record.
    records : DataFrame
        Records table (record, subject, pace, metronome).
    metronome : bool
        Walk type.
    subject : str or None
        One subject (Figures 3, 5); None for the cohort curve (Figures 4, 6): the
        average of the subjects' normalised histograms on a common grid, then fitted.
    bin_width : float

    Returns
    -------
    dict pace -> (centers, density, h0, sigma)
    """
    sel = records[records.metronome == metronome]
    if subject is not None:
        sel = sel[sel.subject == subject]
    panels = {}
    for pace in PACES:
        recs = sel.loc[sel.pace == pace, "record"].tolist()
        if not recs:
            raise ValueError(f"no {pace} {'metronome' if metronome else 'free'} record"
                             + (f" for subject {subject}" if subject else ""))
        if subject is not None:
            fit = gaussian_fit(h_by_record[recs[0]], bin_width=bin_width)
            panels[pace] = (fit.centers, fit.density, fit.h0, fit.sigma)
        else:
            centers, density = cohort_histogram([h_by_record[r] for r in recs],
                                                bin_width=bin_width)
            panels[pace] = (centers, density, *fit_gaussian_histogram(centers, density))
    return panels


def ensemble_histograms(h: Mapping[str, pd.DataFrame], *, walk: str, index: int = 0,
                        bin_width: float = 0.02) -> dict[str, Panel]:
    """Histogram and Gaussian fit of one model realisation per pace (Figures 9, 10).

    ``h`` maps pace -> table with columns seed, walk, h; ``index`` picks the realisation
    (the index-th seed of each pace's table, in order of appearance).
    """
    panels = {}
    for pace in PACES:
        t = h[pace]
        seed = t.seed.unique()[index]
        fit = gaussian_fit(t.loc[(t.seed == seed) & (t.walk == walk), "h"].to_numpy(),
                           bin_width=bin_width)
        panels[pace] = (fit.centers, fit.density, fit.h0, fit.sigma)
    return panels


def cohort_bootstrap(h_by_record: Mapping[str, ArrayLike], records: pd.DataFrame, *,
                     metronome: bool, n_boot: int, rng: np.random.Generator,
                     bin_width: float = 0.02) -> dict[str, tuple[float, float]]:
    """Between-subject uncertainty of the cohort curve's (h0, sigma), per pace.

    Resamples subjects with replacement ``n_boot`` times, rebuilds the cohort curve
    (average of normalised histograms, then a Gaussian fit) and returns the bootstrap
    SD of h0 and of sigma for each pace.
    """
    if n_boot < 2:
        raise ValueError(f"n_boot must be at least 2, got {n_boot}")
    sel = records[records.metronome == metronome]
    out = {}
    for pace in PACES:
        recs = sel.loc[sel.pace == pace, "record"].to_numpy()
        draws = []
        for _ in range(n_boot):
            pick = rng.choice(recs, size=recs.size, replace=True)
            centers, density = cohort_histogram([h_by_record[r] for r in pick],
                                                bin_width=bin_width)
            draws.append(fit_gaussian_histogram(centers, density))
        draws = np.asarray(draws)
        out[pace] = (float(draws[:, 0].std(ddof=1)), float(draws[:, 1].std(ddof=1)))
    return out


def diagnostics_table(observed: pd.DataFrame, simulated: Mapping[str, pd.DataFrame], *,
                      stats: tuple[str, ...] = ("h0", "sigma", "cv", "alpha")) -> pd.DataFrame:
    """Observed against simulated statistics per condition (the fit-diagnostics figure).

    Parameters
    ----------
    observed : DataFrame
        Per-record summaries of the data: pace, metronome and the ``stats`` columns.
    simulated : mapping setting -> DataFrame
        Per-series summaries of model ensembles (pace, walk and the ``stats`` columns),
        e.g. ``{"paper": ..., "fitted": ...}``.

    Returns
    -------
    DataFrame
        One row per (setting, condition, stat): observed (mean over subjects),
        observed_sd (standard error of that mean), simulated (mean over seeds),
        simulated_sd (SD between seeds: the spread of a single realisation).
    """
    obs = observed.assign(walk=np.where(observed.metronome.astype(bool), "metronome", "free"))
    rows = []
    for setting, sim in simulated.items():
        for pace in PACES:
            for walk in ("free", "metronome"):
                o = obs[(obs.pace == pace) & (obs.walk == walk)]
                s = sim[(sim.pace == pace) & (sim.walk == walk)]
                for stat in stats:
                    rows.append({"setting": setting, "condition": f"{pace}-{walk}",
                                 "stat": stat, "observed": o[stat].mean(),
                                 "observed_sd": o[stat].std(ddof=1) / np.sqrt(len(o)),
                                 "simulated": s[stat].mean(),
                                 "simulated_sd": s[stat].std(ddof=1)})
    return pd.DataFrame(rows)
