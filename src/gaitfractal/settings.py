"""Settings objects, one per group of flat configuration keys.

The configuration (``config/config.yaml``) is flat so that any key can be overridden with
``--config key=value``; the code takes one frozen settings object per group instead of
loose keyword arguments. Each class knows its keys: :meth:`from_config` builds it from a
flat mapping (missing keys keep their defaults) and :meth:`subset` picks its keys out of a
configuration, which is what a Snakemake rule passes as a param, so that changing an
unrelated key reruns nothing.

==============================  ========================================  ====================
class                           keys                                      used by
==============================  ========================================  ====================
:class:`DownloadSettings`       database, database_version, mirror, ...   data.physionet
:class:`RecordSettings`         record_pattern, ..., min_strides          data.mapping, data.tables
:class:`SampleSettings`         samples, data_dir, band_*                 data.samples, data.tables
:class:`GroupSettings`          groups_*                                  estimators.groups
:class:`CleaningSettings`       clean_*, recorder_hz                      data.cleaning
:class:`AnalysisSettings`       holder_*, dfa_*                           estimators
:class:`SurrogateSettings`      surrogates_*                              estimators.summary
:class:`ModelSettings`          scpg_* (model parameters)                 model
:class:`EnsembleSettings`       scpg_seed, scpg_n_seeds, scpg_strides_*   model ensembles
:class:`SyntheticSettings`      synthetic_*                               model.synthetic
:class:`FigureSettings`         figure_subject                            report.reproduction
:class:`FitSettings`            fit_*, reproduction_*                     fit, report
:class:`LyapunovSettings`       lyapunov_*                                model.lyapunov
:class:`EstimatorCheckSettings` check_fgn_*                               estimators.validation
:class:`SensitivitySettings`    sensitivity_*                             report.sensitivity
:class:`MultifractalSettings`   mf_*                                      estimators.multifractal
:class:`CalibrationSettings`    calibration_*                             fit.calibration
==============================  ========================================  ====================

Examples
--------
>>> AnalysisSettings.from_config({"holder_s_lo": 3, "dfa_order": 2}).s_lo
3.0
>>> FitSettings.from_config({"fit_stats": "h0,cv"}).stats
('h0', 'cv')
>>> sorted(SurrogateSettings.subset({"surrogates_n": 10, "fit_seed": 1}))
['surrogates_n']
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any, ClassVar

from gaitfractal import _config
from gaitfractal._config import ConfigGroup, setting
from gaitfractal.model.scpg import SCPGParams
from gaitfractal.paper import PAPER_LENGTHS

__all__ = [
    "FIT_PARAM_SETS",
    "AnalysisSettings",
    "CalibrationSettings",
    "check_config",
    "CleaningSettings",
    "DownloadSettings",
    "EnsembleSettings",
    "EstimatorCheckSettings",
    "FigureSettings",
    "FitSettings",
    "GroupSettings",
    "LyapunovSettings",
    "ModelSettings",
    "MultifractalSettings",
    "RecordSettings",
    "SampleSettings",
    "SensitivitySettings",
    "SurrogateSettings",
    "SyntheticSettings",
    "parse_fit_params",
]


#: The model's defaults (the paper's settings, and the choices of docs/method.md §3).
_MODEL = SCPGParams()

#: The parameter sets a fit may estimate (config ``fit_params``): A alone, or A with the
#: chain's correlation range r0n, or with r0n and the walker's step C (docs/method.md §4).
FIT_PARAM_SETS = ("A", "A,r0n", "A,r0n,C")


def parse_fit_params(value: object, key: str = "fit_params") -> tuple[str, ...]:
    """The fitted parameters named by ``value``: a comma-separated string or a sequence.

    The allowed sets are :data:`FIT_PARAM_SETS` (A always first, then r0n, then C);
    anything else raises a ValueError naming ``key`` and the allowed values.

    Examples
    --------
    >>> parse_fit_params("A, r0n")
    ('A', 'r0n')
    >>> parse_fit_params(("A",))
    ('A',)
    >>> parse_fit_params("r0n,A")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    ValueError: fit_params='r0n,A' is not allowed; choose one of 'A', 'A,r0n', 'A,r0n,C' ...
    """
    if isinstance(value, str):
        names = tuple(part.strip() for part in value.split(","))
    elif isinstance(value, list | tuple):
        names = tuple(str(part).strip() for part in value)
    else:
        names = ()
    if ",".join(names) not in FIT_PARAM_SETS:
        allowed = ", ".join(repr(v) for v in FIT_PARAM_SETS)
        shown = value if isinstance(value, str) or not names else ",".join(names)
        raise ValueError(f"{key}={shown!r} is not allowed; choose one of {allowed} "
                         "(A always first, then r0n, then C)")
    return names


def check_config(config: Mapping[str, Any], schema: Mapping[str, Any]) -> list[str]:
    """One line per problem of a flat configuration: against its JSON schema, then by
    building every settings group of this module (:func:`gaitfractal._config.check_config`).

    Examples
    --------
    >>> schema = {"type": "object", "properties": {"fit_stats": {"type": "string"}}}
    >>> check_config({"fit_stats": "h0,cv"}, schema)
    []
    """
    return _config.check_config(config, schema, _GROUPS)


@dataclass(frozen=True)
class DownloadSettings(ConfigGroup):
    """Where and how files are fetched (docs/method.md §1)."""

    PREFIX: ClassVar[str] = "download_"

    database: str = setting("umwdb", unprefixed=True)
    database_version: str = setting("1.0.0", unprefixed=True)
    physionet_base_url: str = setting("https://physionet.org/files", unprefixed=True)
    mirror: str = setting("", unprefixed=True)
    timeout: float = 30.0
    retries: int = 3
    backoff: float = 0.5
    deadline: float = 0.0
    retry_after_max: float = 60.0


@dataclass(frozen=True)
class RecordSettings(ConfigGroup):
    """How files map to records and are parsed (docs/method.md §1).

    ``record_pattern`` and ``expected_records`` left empty / 0 take the database preset.
    """

    PREFIX: ClassVar[str] = ""

    record_pattern: str = ""
    expected_records: int = 0
    text_header_lines: int = 0
    wfdb_annotation: str = "str"
    mapping_check: str = "error"
    mapping_length_ratio_min: float = 0.3
    mapping_length_ratio_max: float = 0.75
    min_strides: int = 100
    time_tolerance: float = 0.01

    @property
    def length_ratio(self) -> tuple[float, float]:
        """(min, max) length of a metronome walk relative to the free walk."""
        return (self.mapping_length_ratio_min, self.mapping_length_ratio_max)


@dataclass(frozen=True)
class SampleSettings(ConfigGroup):
    """Which records a run analyses, and the design's covariate bands (docs/method.md §1).

    ``samples`` names a hand-written sample sheet (empty: the database preset generates
    one into ``results/<database>/samples.tsv``); ``data_dir`` is the folder its paths are
    relative to (empty: the database's download folder; required for ``database: local``).
    ``band_covariate`` (empty: the preset's, e.g. ``age_years`` for the children; ``none``:
    no bands) splits every group into bands with edges ``band_edges`` (empty: ``band_count``
    bands of about equal size).

    Examples
    --------
    >>> SampleSettings.from_config({"band_edges": "3,6,9,15"}).band_edges
    (3.0, 6.0, 9.0, 15.0)
    """

    PREFIX: ClassVar[str] = ""

    samples: str = ""
    data_dir: str = ""
    band_covariate: str = ""
    band_edges: tuple[float, ...] = field(default=(), metadata={"item": float})
    band_count: int = 3

    def __post_init__(self) -> None:
        if self.band_count < 1:
            raise ValueError(f"band_count must be >= 1, got {self.band_count}")
        if any(b <= a for a, b in zip(self.band_edges, self.band_edges[1:], strict=False)):
            raise ValueError(f"band_edges must increase, got {','.join(map(str, self.band_edges))}")


@dataclass(frozen=True)
class GroupSettings(ConfigGroup):
    """The per-condition summaries and comparisons over subjects (docs/method.md §2)."""

    PREFIX: ClassVar[str] = "groups_"

    n_boot: int = 2000
    ci: float = 0.95
    seed: int = 24
    alpha: float = 0.05


@dataclass(frozen=True)
class CleaningSettings(ConfigGroup):
    """How a stride series is observed before it is analysed (docs/method.md §1).

    Real records and simulated series pass the same steps: a simulated series is first
    quantised as the database's recorder quantises heel strikes (``recorder_hz``; 0 =
    continuous, no quantisation), then both are cleaned Hausdorff-style (warm-up and
    outlier strides dropped).
    """

    PREFIX: ClassVar[str] = "clean_"

    skip_seconds: float = 60.0
    max_sd: float = 3.0
    method: str = "mad"
    recorder_hz: float = setting(0.0, unprefixed=True)

    def __post_init__(self) -> None:
        if self.method not in ("mad", "sd"):
            raise ValueError(f"clean_method must be 'mad' or 'sd', got {self.method!r}")
        if self.skip_seconds < 0 or self.max_sd <= 0 or self.recorder_hz < 0:
            raise ValueError("need clean_skip_seconds >= 0, clean_max_sd > 0 and "
                             f"recorder_hz >= 0, got {self.skip_seconds}, {self.max_sd}, "
                             f"{self.recorder_hz}")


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

    s_lo: float = 2.0
    voices: int = 8
    s_max_fraction: float = 1 / 16
    fit_min: float = 0.0
    fit_max_fraction: float = 0.0
    slope_bound: float = 2.0
    coi: float = 3.0
    bin_width: float = 0.02
    dfa_order: int = setting(1, unprefixed=True)
    dfa_windows: int = setting(16, unprefixed=True)
    dfa_min_window: int = setting(10, unprefixed=True)
    dfa_max_window_fraction: float = setting(1 / 8, unprefixed=True)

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

    n: int = 100
    kinds: tuple[str, ...] = ("fgn", "phase", "shuffle")
    seed: int = 1


@dataclass(frozen=True)
class ModelSettings(ConfigGroup):
    """The shared SCPG parameters and model choices (config ``scpg_<field>``;
    docs/method.md §3).

    f0 and A are set per condition; :meth:`overrides` gives the fields to pass to
    ``SCPGParams`` or ``paper_params``. ``f0n_from_data``: the fit and the fitted
    ensembles take f0n, the normal pace of the r0 law, from the data's normal free walks
    instead of the paper's 1/1.1 Hz.
    """

    PREFIX: ClassVar[str] = "scpg_"

    f0n: float = _MODEL.f0n
    f0n_from_data: bool = False
    gamma: float = _MODEL.gamma
    r0n: float = _MODEL.r0n
    B: float = _MODEL.B
    C: float = _MODEL.C
    mu: float = _MODEL.mu
    p: float = _MODEL.p
    chain_length: int = _MODEL.chain_length
    boundary: str = _MODEL.boundary
    standardize: bool = _MODEL.standardize
    transient: int = _MODEL.transient
    dt: float = _MODEL.dt
    x_init: float = _MODEL.x_init
    v_init: float = _MODEL.v_init
    walker_start: str = _MODEL.walker_start
    chain_start: str = _MODEL.chain_start
    C_reading: str = _MODEL.C_reading

    def overrides(self) -> dict[str, Any]:
        """Field -> value, for ``SCPGParams(**...)`` (all but ``f0n_from_data``, which
        tells the fit and the fitted ensembles to set f0n from the data)."""
        return {k: v for k, v in self.as_dict().items() if k != "f0n_from_data"}


@dataclass(frozen=True)
class EnsembleSettings(ConfigGroup):
    """Model ensembles: seed, realisations per condition, free-walk lengths per pace."""

    PREFIX: ClassVar[str] = "scpg_"

    seed: int = 2003
    n_seeds: int = 20
    strides_slow: int = PAPER_LENGTHS["slow"]
    strides_normal: int = PAPER_LENGTHS["normal"]
    strides_fast: int = PAPER_LENGTHS["fast"]

    def lengths(self, pace: str) -> dict[str, int]:
        """walk -> strides of a simulated series at ``pace`` (metronome: half)."""
        n = getattr(self, f"strides_{pace}")
        return {"free": n, "metronome": n // 2}


@dataclass(frozen=True)
class SyntheticSettings(ConfigGroup):
    """The synthetic stand-in cohort of ``make demo`` (docs/method.md §1)."""

    PREFIX: ClassVar[str] = "synthetic_"

    seed: int = 20031
    subjects: int = 10
    jitter_A: float = 0.15
    jitter_f0: float = 0.03
    pauses: int = 3


@dataclass(frozen=True)
class FigureSettings(ConfigGroup):
    """Which subject the single-subject figures (1, 2, 3 and 5) show (docs/method.md §6)."""

    PREFIX: ClassVar[str] = "figure_"

    subject: str = "auto"


@dataclass(frozen=True)
class FitSettings(ConfigGroup):
    """The simulation-based fits (docs/method.md §4) and the reproduction verdict.

    ``params`` (config ``fit_params``) names the parameters fitted per condition, one of
    :data:`FIT_PARAM_SETS`; with more than A the r0n and C grids are log-spaced from
    ``r0n_min`` to ``r0n_max`` in ``r0n_points`` values, and likewise for C (§4.1).

    Examples
    --------
    >>> FitSettings.from_config({"fit_params": "A,r0n", "fit_r0n_points": 5}).fitted
    ('A', 'r0n')
    """

    PREFIX: ClassVar[str] = "fit_"

    seed: int = 7
    n_seeds: int = 20
    A_min: float = 0.25
    A_max: float = 32.0
    A_per_octave: int = 2
    refine: int = 2
    stats: tuple[str, ...] = ("h0", "sigma", "cv", "alpha")
    sim_noise: bool = True
    n_boot: int = 200
    ci: float = 0.95
    subjects: bool = True
    paper_gammas: tuple[float, ...] = field(
        default=(0.005, 0.0075, 0.01, 0.015, 0.02, 0.03, 0.04, 0.06),
        metadata={"item": float})
    paper_n_seeds: int = 20
    reproduction_k: float = setting(2.0, unprefixed=True)
    reproduction_alpha: float = setting(0.05, unprefixed=True)
    shared: bool = False
    shared_n_seeds: int = 8
    shared_start: tuple[str, ...] = ()
    shared_xatol: float = 0.01
    shared_fatol: float = 0.5
    shared_maxfev: int = 400
    shared_restarts: int = 1
    shared_profile: tuple[str, ...] = ("gamma",)
    shared_profile_points: int = 6
    shared_profile_span: float = 0.3
    shared_profile_refit: bool = True
    shared_profile_maxfev: int = 20
    ci_inflation: float = 1.0
    params: str = ""
    r0n_min: float = 2.0
    r0n_max: float = 200.0
    r0n_points: int = 7
    C_min: float = 5.0
    C_max: float = 100.0
    C_points: int = 5

    #: Keys that matter only when more than A is fitted (``fit_params`` other than "A").
    SURFACE_KEYS: ClassVar[tuple[str, ...]] = (
        "fit_params", "fit_r0n_min", "fit_r0n_max", "fit_r0n_points", "fit_C_min",
        "fit_C_max", "fit_C_points")

    def __post_init__(self) -> None:
        if not self.ci_inflation > 0:
            raise ValueError(f"fit_ci_inflation must be > 0, got {self.ci_inflation!r}")
        if self.params:  # "" = the design's default (fitted_for)
            parse_fit_params(self.params)
        for name in ("r0n", "C"):
            lo, hi, n = (getattr(self, f"{name}_{end}") for end in ("min", "max", "points"))
            if not (0 < lo < hi and hi < float("inf")) or n < 2:
                raise ValueError(f"need 0 < fit_{name}_min < fit_{name}_max and "
                                 f"fit_{name}_points >= 2, got {lo}, {hi}, {n}")

    @property
    def fitted(self) -> tuple[str, ...]:
        """The fitted parameters of the paper's pace design (``fit_params``; "" = A)."""
        return self.fitted_for("pace")

    def fitted_for(self, design: str) -> tuple[str, ...]:
        """The fitted parameters of a design: ``fit_params``, or where it is "" the
        design's default, A for the paper's pace design and A and r0n for groups and
        covariate bands (their question is what differs between groups, and r0n is the
        paper's candidate; docs/method.md §4).

        Examples
        --------
        >>> FitSettings().fitted_for("groups"), FitSettings(params="A").fitted_for("groups")
        (('A', 'r0n'), ('A',))
        """
        if self.params:
            return parse_fit_params(self.params)
        return ("A",) if design == "pace" else ("A", "r0n")

    @classmethod
    def subset(cls, config: Mapping[str, Any], *, shared: bool = False,
               surface: bool | None = None) -> dict[str, Any]:
        """The fit keys; the ``fit_shared*`` keys only when ``shared`` (so that switching
        the optional shared fit on reruns nothing else), and the keys of the
        multi-parameter fit (:attr:`SURFACE_KEYS`) only when ``surface``; by default
        (None) when the configuration fits more than A, so that with ``fit_params`` = A
        their values rerun nothing."""
        out = super().subset(config)
        if not shared:
            out = {k: v for k, v in out.items() if not k.startswith("fit_shared")}
        if surface is None:
            surface = parse_fit_params(config.get("fit_params") or "A") != ("A",)
        if not surface:
            out = {k: v for k, v in out.items() if k not in cls.SURFACE_KEYS}
        return out


@dataclass(frozen=True)
class LyapunovSettings(ConfigGroup):
    """The chaos check: Lyapunov exponents of the forced oscillator (docs/method.md §3).

    The grid is paces x A x mu x {deterministic, stochastic}; the other model parameters
    come from :class:`ModelSettings`.

    Examples
    --------
    >>> LyapunovSettings.from_config({"lyapunov_A": "1,4"}).A
    (1.0, 4.0)
    """

    PREFIX: ClassVar[str] = "lyapunov_"

    A: tuple[float, ...] = field(default=(0.25, 0.5, 1.0, 2.0, 4.0, 8.0, 16.0, 32.0),
                                 metadata={"item": float})
    mu: tuple[float, ...] = field(default=(0.5, 1.0, 2.0), metadata={"item": float})
    n_init: int = 8
    duration: float = 1000.0
    transient: float = 200.0
    seed: int = 51917
    resolution: float = 0.002
    memory_after: int = 100

    def grid_kwargs(self) -> dict[str, Any]:
        """Keyword arguments of ``model.lyapunov.lyapunov_grid`` (all but ``base``)."""
        return self.as_dict()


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

    H: tuple[float, ...] = field(default=(0.5, 0.65, 0.8, 0.95), metadata={"item": float})
    lengths: tuple[int, ...] = field(default=(1000, 2000, 3000, 4000),
                                     metadata={"item": int})
    n: int = 100
    seed: int = 2003


@dataclass(frozen=True)
class SensitivitySettings(ConfigGroup):
    """The one-at-a-time sensitivity analysis (``make sensitivity``; docs/method.md §6).

    ``variants`` lists ``key=value`` items, each changing one estimator (``holder_*``) or
    cleaning (``clean_*``, ``recorder_hz``) key from the run's value; they are parsed and
    checked by :func:`gaitfractal.report.sensitivity.parse_variants`.
    """

    PREFIX: ClassVar[str] = "sensitivity_"

    variants: tuple[str, ...] = (
        "holder_s_lo=1.5", "holder_s_lo=3",
        "holder_fit_min=4", "holder_fit_max_fraction=0.03125",
        "holder_slope_bound=1", "holder_slope_bound=4",
        "holder_bin_width=0.01", "holder_bin_width=0.04",
        "holder_coi=2", "holder_coi=4",
        "clean_max_sd=2.5", "clean_max_sd=4", "clean_method=sd",
        "clean_skip_seconds=0", "clean_skip_seconds=120",
    )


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

    wavelet: str = "db3"
    gamint: float = 1.0
    j1: int = 3
    j2: int = 8
    min_leaders: int = 6
    n_boot: int = 200
    ci: float = 0.95
    q: tuple[float, ...] = field(default=(-3.0, -2.0, -1.0, 1.0, 2.0, 3.0),
                                 metadata={"item": float})
    mfdfa_order: int = 1
    mfdfa_windows: int = 12
    mfdfa_min_window: int = 16
    mfdfa_max_window_fraction: float = 1 / 8
    n_surrogates: int = 50
    kinds: tuple[str, ...] = ("fgn", "phase", "shuffle")
    seed: int = 1
    alpha: float = 0.05

    def __post_init__(self) -> None:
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


@dataclass(frozen=True)
class CalibrationSettings(ConfigGroup):
    """Coverage of the fit's intervals on synthetic cohorts of known truth (docs/method.md §4).

    Cohort k (0, 1, ..., ``cohorts - 1``) is a synthetic cohort as ``database=synthetic``
    draws one (:class:`SyntheticSettings`' subjects, jitters and pauses), from the
    ``"calibration"`` seed stream of ``seed`` keyed by k; ``band_min`` and ``band_max``
    bound the acceptable coverage of the nominal 95 % intervals.
    """

    PREFIX: ClassVar[str] = "calibration_"

    cohorts: int = 50
    seed: int = 2025
    band_min: float = 0.90
    band_max: float = 0.99

    def __post_init__(self) -> None:
        if self.cohorts < 1 or self.seed < 0 or not 0 < self.band_min < self.band_max <= 1:
            raise ValueError("need calibration_cohorts >= 1, calibration_seed >= 0 and "
                             "0 < calibration_band_min < calibration_band_max <= 1, got "
                             f"{self.cohorts}, {self.seed}, {self.band_min}, {self.band_max}")


_GROUPS = (DownloadSettings, RecordSettings, SampleSettings, GroupSettings, CleaningSettings,
           AnalysisSettings, SurrogateSettings, ModelSettings, EnsembleSettings,
           SyntheticSettings, FigureSettings, FitSettings,
           LyapunovSettings, EstimatorCheckSettings, SensitivitySettings,
           MultifractalSettings, CalibrationSettings)
