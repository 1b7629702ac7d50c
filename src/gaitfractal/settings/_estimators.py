"""The settings of the estimators: Struzik's Hölder exponents and DFA, the surrogates, the
estimator check, the sensitivity variants and the multifractality check (docs/method.md
§2, §5)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

from gaitfractal._config import ConfigGroup, setting
from gaitfractal.vocabulary import SURROGATE_KINDS, list_pattern

__all__ = ["AnalysisSettings", "EstimatorCheckSettings", "MultifractalSettings",
           "SensitivitySettings", "SurrogateSettings"]


@dataclass(frozen=True)
class AnalysisSettings(ConfigGroup):
    """Estimator settings (docs/method.md §2); scale limits relative to the length N.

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

    PREFIX: ClassVar[str] = "holder_"
    SECTION: ClassVar[str] = (
        "local Hölder exponents (Struzik's mean-field estimator; docs/method.md §2)")

    s_lo: float = setting(
        2.0, minimum=1,
        description="Small scale (samples) at which local exponents are read.",
        comment="small scale (samples) at which local exponents are read")
    voices: int = setting(
        8, minimum=1, maximum=64,
        description="Scales per octave.",
        comment="scales per octave")
    s_max_fraction: float = setting(
        1 / 16, maximum=0.5, exclusive_minimum=0,
        description="Largest scale as a fraction of the series length.",
        comment="largest scale = N / 16")
    fit_min: float = setting(
        0.0, minimum=0,
        description="Start of the mean-field fit range in samples; 0 for s_lo.",
        comment="mean-field fit range start (samples); 0 = s_lo")
    fit_max_fraction: float = setting(
        0.0, minimum=0, maximum=0.5,
        description=("End of the mean-field fit range as a fraction of the length; 0 for the "
                     "largest scale."),
        comment="mean-field fit range end as a fraction of N; 0 = largest scale")
    slope_bound: float = setting(
        2.0, exclusive_minimum=0,
        description="Bound on |d ln|W| / d ln s| between linked maxima.",
        comment="bound on |d ln|W| / d ln s| between linked maxima")
    coi: float = setting(
        3.0, minimum=0,
        description="Cone-of-influence factor.",
        comment="cone of influence: drop maxima within coi * s of an end")
    bin_width: float = setting(
        0.02, maximum=0.5, exclusive_minimum=0,
        description="Histogram bin width of the Gaussian fit.",
        comment="histogram bin of the Gaussian fit")
    dfa_order: int = setting(
        1, unprefixed=True, minimum=1, maximum=3,
        description="DFA detrending order.",
        comment="DFA cross-check: detrending order")
    dfa_windows: int = setting(
        16, unprefixed=True, minimum=4,
        description="Number of log-spaced DFA windows.",
        comment="number of log-spaced windows")
    dfa_min_window: int = setting(
        10, unprefixed=True, minimum=4,
        description="Smallest DFA window (strides).",
        comment="smallest window (strides)")
    dfa_max_window_fraction: float = setting(
        1 / 8, unprefixed=True, maximum=0.25, exclusive_minimum=0,
        description="Largest DFA window as a fraction of the length.",
        comment="largest window = N / 8")

    def holder_kwargs(self, n: int) -> dict[str, object]:
        """Keyword arguments of ``local_holder_exponents`` for a series of length n."""
        s_max = max(2 * self.s_lo, n * self.s_max_fraction)
        lo = self.fit_min or self.s_lo
        hi = self.fit_max_fraction * n if self.fit_max_fraction else None
        return {"s_lo": self.s_lo, "voices": self.voices, "s_max": s_max,
                "fit_range": None if (lo == self.s_lo and hi is None) else (lo, hi or s_max),
                "slope_bound": self.slope_bound, "coi": self.coi}

    def dfa_kwargs(self, n: int) -> dict[str, object]:
        """Keyword arguments of ``dfa_alpha`` for a series of length n."""
        return {"order": self.dfa_order, "n_windows": self.dfa_windows,
                "min_window": self.dfa_min_window,
                "max_window": int(n * self.dfa_max_window_fraction)}


@dataclass(frozen=True)
class SurrogateSettings(ConfigGroup):
    """The monofractal null of the width test (docs/method.md §5)."""

    PREFIX: ClassVar[str] = "surrogates_"
    SECTION: ClassVar[str] = (
        "local Hölder exponents (Struzik's mean-field estimator; docs/method.md §2)")

    n: int = setting(
        100, minimum=2,
        description="Monofractal surrogates per record and kind.",
        comment="monofractal surrogates per record and kind")
    kinds: tuple[str, ...] = setting(
        ("fgn", "phase", "shuffle"), pattern=list_pattern(SURROGATE_KINDS),
        description="Comma-separated surrogate kinds.",
        comment="fgn (Davies-Harte, H = h0 + 1), phase-randomised, shuffled")
    seed: int = setting(
        1, minimum=0,
        description="Seed of the surrogates (combined with the record id).",
        comment="seed of the surrogates (combined with the record id)")


@dataclass(frozen=True)
class EstimatorCheckSettings(ConfigGroup):
    """The estimator on exact fGn of known H (docs/method.md §2).

    Attributes
    ----------
    H : tuple of float
        Hurst exponents of the fGn series (0 < H < 1).
    lengths : tuple of int
        Series lengths N.
    n : int
        Series per (H, N).
    seed : int
        Seed of the series (stream ``estimator_check`` of :mod:`gaitfractal.rng`).
    """

    PREFIX: ClassVar[str] = "check_fgn_"
    SECTION: ClassVar[str] = (
        "the estimator on exact fGn of known H (data-independent; docs/method.md §2)")

    H: tuple[float, ...] = setting(
        (0.5, 0.65, 0.8, 0.95), item=float, pattern="^0?[.][0-9]+(,0?[.][0-9]+)*$",
        description=("Hurst exponents (comma-separated, each 0 < H < 1) of the exact fGn "
                     "series on which the estimator check runs the Hölder and DFA estimators."),
        comment="Hurst exponents of the fGn series")
    lengths: tuple[int, ...] = setting(
        (1000, 2000, 3000, 4000), item=int, pattern="^[0-9]+(,[0-9]+)*$",
        description="Series lengths N (comma-separated, each >= 256) of the estimator check.",
        comment="series lengths N")
    n: int = setting(
        100, minimum=2,
        description="Exact fGn series per (H, N) in the estimator check.",
        comment="series per (H, N)")
    seed: int = setting(
        2003, minimum=0,
        description="Seed of the estimator check's fGn series.",
        comment="seed of the series")


@dataclass(frozen=True)
class SensitivitySettings(ConfigGroup):
    """The one-at-a-time sensitivity analysis (``make sensitivity``; docs/method.md §6).

    ``variants`` lists ``key=value`` items, each changing one estimator (``holder_*``) or
    cleaning (``clean_*``, ``recorder_hz``) key from the run's value; they are parsed and
    checked by :func:`gaitfractal.report.sensitivity.parse_variants`.
    """

    PREFIX: ClassVar[str] = "sensitivity_"
    SECTION: ClassVar[str] = (
        "one-at-a-time variants of `make sensitivity` (off by default; docs/method.md §6)")

    variants: tuple[str, ...] = setting(
        (
        "holder_s_lo=1.5", "holder_s_lo=3",
        "holder_fit_min=4", "holder_fit_max_fraction=0.03125",
        "holder_slope_bound=1", "holder_slope_bound=4",
        "holder_bin_width=0.01", "holder_bin_width=0.04",
        "holder_coi=2", "holder_coi=4",
        "clean_max_sd=2.5", "clean_max_sd=4", "clean_method=sd",
        "clean_skip_seconds=0", "clean_skip_seconds=120",
    ),
        description=("Variants of the sensitivity target (make sensitivity), comma-separated "
                     "key=value items, each changing one holder_*, clean_* or recorder_hz key "
                     "from the run's value; empty for none."))


@dataclass(frozen=True)
class MultifractalSettings(ConfigGroup):
    """The three-estimator multifractality check (docs/method.md §5).

    Attributes
    ----------
    wavelet : str
        Daubechies wavelet of the leaders (pywt name, e.g. "db3").
    gamint : float
        Fractional integration order of the leaders (>= 1 for noise-like series).
    j1, j2 : int
        Octaves of the log-cumulant fit; j2 is lowered to the coarsest octave with at
        least ``min_leaders`` leaders, then j1 if fewer than three octaves remain.
    min_leaders : int
        Fewest leaders an octave of the fit may have.
    n_boot : int
        Block-bootstrap replicates of the log-cumulants' intervals.
    ci : float
        Coverage of those intervals.
    q : tuple of float
        MFDFA moments; delta_h = h(min q) - h(max q).
    mfdfa_order, mfdfa_windows, mfdfa_min_window, mfdfa_max_window_fraction
        MFDFA detrending order, number of log-spaced windows, smallest window (strides),
        largest window as a fraction of N.
    n_surrogates : int
        Surrogates per record and kind for the three statistics.
    kinds : tuple of str
        Surrogate kinds (fgn, phase, shuffle).
    seed : int
        Seed of the surrogates and bootstraps (stream ``multifractal``).
    alpha : float
        Level of the per-record calls and of the Benjamini-Hochberg false discovery rate.
    """

    PREFIX: ClassVar[str] = "mf_"
    SECTION: ClassVar[str] = (
        "multifractality check: wavelet leaders, MFDFA, Struzik (docs/method.md §5)")

    wavelet: str = setting(
        "db3",
        description="Daubechies wavelet of the wavelet leaders (pywt name).")
    gamint: float = setting(
        1.0, literal="1.0",
        description="Fractional integration order of the leaders (>= 1 for noise-like series).")
    j1: int = setting(
        3, minimum=1,
        description="Finest octave of the leader log-cumulant fit.")
    j2: int = setting(
        8, minimum=1,
        description=("Coarsest octave of the fit (lowered to the coarsest with mf_min_leaders "
                     "leaders)."))
    min_leaders: int = setting(
        6, minimum=1,
        description="Fewest leaders an octave of the fit may have.")
    n_boot: int = setting(
        200, minimum=1,
        description="Block-bootstrap replicates of the log-cumulants (c1 and c3 intervals).")
    n_model: int = setting(
        200, minimum=20,
        description=("Series of the record's model (a multifractal random walk of its length "
                     "and h0) per grid value of c2's interval."))
    model_grid: int = setting(
        21, minimum=2,
        description="Values of lambda^2 = -c2, from 0, on which c2's interval is inverted.")
    model_lam2_max: float = setting(
        0.2, exclusive_minimum=0,
        description="The largest lambda^2 = -c2 of that grid.")
    coverage_series: int = setting(
        200, minimum=2,
        description=("Series per truth and length of the check of c2's interval "
                     "(results/model/c2_coverage.md)."))
    coverage_lengths: tuple[int, ...] = setting(
        (500, 3000), item=int,
        description="Comma-separated series lengths of that check.")
    ci: float = setting(
        0.95, exclusive_minimum=0, exclusive_maximum=1,
        description="Coverage of c2's interval.")
    q: tuple[float, ...] = setting(
        (-3.0, -2.0, -1.0, 1.0, 2.0, 3.0), item=float,
        description="MFDFA moments q (comma-separated, no 0); delta_h = h(min q) - h(max q).")
    mfdfa_order: int = setting(
        1, minimum=1,
        description="MFDFA detrending order.")
    mfdfa_windows: int = setting(
        12, minimum=1,
        description="Number of log-spaced MFDFA windows.")
    mfdfa_min_window: int = setting(
        16, minimum=1,
        description="Smallest MFDFA window (strides).")
    mfdfa_max_window_fraction: float = setting(
        1 / 8,
        description="Largest MFDFA window as a fraction of N.")
    n_surrogates: int = setting(
        199, minimum=1,
        description=("Surrogates per record and kind for c2, delta_h and sigma (the smallest "
                     "p is 1 / (n + 1): with 199, Benjamini-Hochberg at FDR 0.05 can call "
                     "records once 10 % of them beat every surrogate)."))
    kinds: tuple[str, ...] = setting(
        ("fgn", "phase", "shuffle"), pattern=list_pattern(SURROGATE_KINDS),
        description="Comma-separated surrogate kinds of the multifractality check.")
    seed: int = setting(
        1, minimum=0,
        description="Seed of the multifractality check (combined with the record id).")
    alpha: float = setting(
        0.05, exclusive_minimum=0, exclusive_maximum=1,
        description="Level of the per-record calls and Benjamini-Hochberg false discovery rate.")

    def check(self) -> None:
        if not 1 <= self.j1 < self.j2:
            raise ValueError(f"need 1 <= mf_j1 < mf_j2, got {self.j1}, {self.j2}")
        if len(self.q) < 2 or min(self.q) >= max(self.q):
            raise ValueError(f"mf_q needs at least two distinct moments, got {self.q}")

    def mfdfa_kwargs(self, n: int) -> dict[str, object]:
        """Keyword arguments of ``mfdfa_exponents`` for a series of length n."""
        return {"q": self.q, "order": self.mfdfa_order, "n_windows": self.mfdfa_windows,
                "min_window": self.mfdfa_min_window,
                "max_window": int(n * self.mfdfa_max_window_fraction)}

    def leader_kwargs(self) -> dict[str, object]:
        """Keyword arguments of ``log_cumulants`` (all but the bootstrap's)."""
        return {"j1": self.j1, "j2": self.j2, "wavelet": self.wavelet,
                "gamint": self.gamint, "min_leaders": self.min_leaders}
