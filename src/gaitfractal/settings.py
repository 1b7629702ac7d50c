"""Settings objects, one per group of flat configuration keys.

The configuration (``config/config.yaml``) is flat so that any key can be overridden with
``--config key=value``; the code takes one frozen settings object per group instead of
loose keyword arguments. Each class knows its keys: :meth:`from_config` builds it from a
flat mapping (missing keys keep their defaults) and :meth:`subset` picks its keys out of a
configuration, which is what a Snakemake rule passes as a param, so that changing an
unrelated key reruns nothing.

These classes are the one source of every key: a field is named as its key less the
group's prefix (or as the whole key, marked ``unprefixed``) and carries its default,
description, range, vocabulary (from :mod:`gaitfractal.vocabulary`) and config section
(:func:`gaitfractal._config.setting`). ``make config`` renders the schema
(``workflow/schemas/config.schema.yaml``) and ``config/config.yaml`` from them, and
``tests/test_settings.py`` fails when the three disagree.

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
:class:`EstimatorCheckSettings` check_fgn_*                               estimators.estimator_check
:class:`SensitivitySettings`    sensitivity_*                             report.sensitivity
:class:`MultifractalSettings`   mf_*                                      estimators.multifractal
:class:`CalibrationSettings`    calibration_*                             fit.calibration
:class:`EngineSettings`         engine_*                                  fit (the engine)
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
from dataclasses import dataclass
from typing import Any, ClassVar

from gaitfractal import _config
from gaitfractal._config import ConfigGroup, cli_value, setting
from gaitfractal.paper import F0_NORMAL, PAPER_LENGTHS
from gaitfractal.vocabulary import (
    BOUNDARIES,
    C_READINGS,
    CHAIN_STARTS,
    CLEAN_METHODS,
    DATABASE_CHOICES,
    ENGINE_PARAMS,
    FIT_PARAM_SETS,
    FIT_STATS,
    MAPPING_CHECKS,
    SURROGATE_KINDS,
    WALKER_STARTS,
    list_pattern,
)

__all__ = [
    "FIT_PARAM_SETS",
    "GROUPS",
    "AnalysisSettings",
    "CalibrationSettings",
    "EngineSettings",
    "check_config",
    "cli_value",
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



#: Config sections of the model's choices that the paper leaves open, and of the fit of
#: more than A (fields of ModelSettings and FitSettings).
_MODEL_CHOICES = "SCPG model: choices the paper leaves open (docs/method.md §3)"
_SURFACE = "the parameters the inference engine fits (docs/method.md §4.3)"


def parse_fit_params(value: object, key: str = "fit_params") -> tuple[str, ...]:
    """The fitted parameters named by ``value``: a comma-separated string or a sequence.

    The allowed sets are :data:`FIT_PARAM_SETS` (A, then any of gamma, r0 and C in that
    order); anything else raises a ValueError naming ``key`` and the allowed values.

    Examples
    --------
    >>> parse_fit_params("A, gamma")
    ('A', 'gamma')
    >>> parse_fit_params(("A",))
    ('A',)
    >>> parse_fit_params("gamma,A")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    ValueError: fit_params='gamma,A' is not allowed; choose one of 'A', 'A,gamma', ...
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
                         "(A first, then any of gamma, r0, C in that order)")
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
    return _config.check_config(config, schema, GROUPS)


@dataclass(frozen=True)
class DownloadSettings(ConfigGroup):
    """Where and how files are fetched (docs/method.md §1)."""

    PREFIX: ClassVar[str] = "download_"
    SECTION: ClassVar[str] = "data source"

    database: str = setting(
        "umwdb", unprefixed=True, enum=DATABASE_CHOICES, required=True,
        description=("PhysioNet database to analyse (umwdb, the paper's; gait-maturation-db, "
                     "the children; gaitdb, young, old and Parkinson's subjects; gaitndd, "
                     "controls and Parkinson's, Huntington's and ALS patients); synthetic is "
                     "the offline stand-in for umwdb; local reads your own stride files "
                     "through a sample sheet (samples, data_dir)."),
        comment=("umwdb (the paper's data), gait-maturation-db, gaitdb, gaitndd, synthetic, "
                 "local (your own files: samples, data_dir)"))
    database_version: str = setting(
        "1.0.0", unprefixed=True, pattern=r"^[0-9]+\.[0-9]+\.[0-9]+$", required=True,
        description="PhysioNet version directory of the database.",
        comment="PhysioNet version directory")
    physionet_base_url: str = setting(
        "https://physionet.org/files", unprefixed=True, pattern="^https?://", required=True,
        description="Root URL under which <database>/<version>/ lives.")
    mirror: str = setting(
        "", unprefixed=True,
        description=("Local directory laid out as <mirror>/<database>/<version>/; empty to use "
                     "HTTP."),
        comment="local directory laid out as <mirror>/<database>/<version>/")
    timeout: float = setting(
        30.0, exclusive_minimum=0,
        description="Seconds allowed per connection and per read.",
        comment="seconds, per connection and per read")
    retries: int = setting(
        3, minimum=0, maximum=10,
        description="Retries per request (connection errors, HTTP 429/5xx, truncated bodies).",
        comment="retries per request (connection errors, 5xx, truncation)")
    backoff: float = setting(
        0.5, minimum=0,
        description="Backoff factor in seconds between retries (doubling).",
        comment="backoff factor, seconds (waits 0.5, 1, 2, ...)")
    deadline: float = setting(
        0.0, minimum=0,
        description=("Seconds allowed for the whole transfer of one file, however steadily a "
                     "server trickles it; 0 for 10 times download_timeout."),
        comment="seconds allowed for one file however it trickles; 0 = 10 x timeout")
    retry_after_max: float = setting(
        60.0, minimum=0,
        description=("Longest wait in seconds that a server's Retry-After header may impose "
                     "before a retry (longer requests are capped, and logged)."),
        comment="longest wait a server's Retry-After may impose, seconds")


@dataclass(frozen=True)
class RecordSettings(ConfigGroup):
    """How files map to records and are parsed (docs/method.md §1).

    ``record_pattern`` and ``expected_records`` left empty / 0 take the database preset.
    """

    PREFIX: ClassVar[str] = ""
    SECTION: ClassVar[str] = "records: mapping files to conditions, and cleaning"

    record_pattern: str = setting(
        "",
        description=("Regex with named groups subject, pace and optionally metronome, searched "
                     "in each file name; empty for the database preset."),
        comment="regex with named groups subject, pace[, metronome]; \"\" = database preset")
    expected_records: int = setting(
        0, minimum=0,
        description="Number of records the pattern must match; 0 for the database preset.",
        comment="number of records the pattern must match; 0 = database preset")
    text_header_lines: int = setting(
        0, minimum=0,
        description=("At most this many lines that are not numeric, before a text stride "
                     "file's first numeric line, are its header and skipped (a numeric line "
                     "is never skipped, so files without a header lose no stride)."),
        comment="header: up to this many non-numeric first lines skipped per text file")
    wfdb_annotation: str = setting(
        "str", pattern="^[A-Za-z0-9_]+$",
        description="Extension of WFDB stride annotation files.",
        comment="extension of WFDB stride annotation files")
    mapping_check: str = setting(
        "error", enum=MAPPING_CHECKS,
        description=("Whether a mapping that disagrees with the content stops the run or is "
                     "only reported."),
        comment="error | warn: what an inconsistent mapping does")
    mapping_length_ratio_min: float = setting(
        0.3, exclusive_minimum=0,
        description="Lowest accepted ratio of metronome to free walk length (strides).",
        comment="metronome walk / free walk length (strides), lower bound")
    mapping_length_ratio_max: float = setting(
        0.75, exclusive_minimum=0,
        description="Highest accepted ratio of metronome to free walk length (strides).",
        comment="... upper bound")
    min_strides: int = setting(
        100, minimum=1,
        description="A record with fewer raw, or kept, strides is an error.",
        comment="a record with fewer raw or kept strides is an error")
    time_tolerance: float = setting(
        0.01, exclusive_minimum=0,
        description=("Seconds by which a two-column file's heel-strike times may differ from "
                     "the running sum of its intervals before the file is refused (PhysioNet's "
                     "files agree to 1e-4 s)."),
        comment="s: two-column files' times must follow their intervals this closely")

    def check(self) -> None:
        if not self.mapping_length_ratio_min < self.mapping_length_ratio_max:
            raise ValueError("config: mapping_length_ratio_min must be below "
                             "mapping_length_ratio_max, got "
                             f"{self.mapping_length_ratio_min} and "
                             f"{self.mapping_length_ratio_max}")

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
    SECTION: ClassVar[str] = "the sample sheet and the design (docs/method.md §1)"

    samples: str = setting(
        "",
        description=("Sample sheet (tab-separated; record, path, subject, group[, pace, "
                     "metronome, format, covariates]; docs/method.md §1); empty for the "
                     "database preset's own, written to results/<database>/samples.tsv."),
        comment=("sample sheet (TSV: record, path, subject, group[, pace, metronome, format, "
                 "covariates]); \"\" = the preset's, written to results/<db>/samples.tsv"))
    data_dir: str = setting(
        "",
        description="Folder the sample sheet's paths are relative to; only with database=local.",
        comment="folder the sheet's paths are relative to (database=local only)")
    band_covariate: str = setting(
        "",
        description=("Numeric covariate of the sheet that splits each group into bands "
                     "(conditions); empty for the preset's (age_years for gait-maturation-db), "
                     "none for no bands."),
        comment=("covariate splitting groups into bands; \"\" = preset's (children: "
                 "age_years); none"))
    band_edges: tuple[float, ...] = setting(
        (), item=float,
        description=("Comma-separated band edges of band_covariate, e.g. \"3,6,9,14\"; empty "
                     "for band_count bands of about equal size."),
        comment="band edges, e.g. \"3,6,9,14\"; \"\" = band_count bands of about equal size")
    band_count: int = setting(
        3, minimum=1,
        description="Number of covariate bands when band_edges is empty.")

    def check(self) -> None:
        if any(b <= a for a, b in zip(self.band_edges, self.band_edges[1:], strict=False)):
            raise ValueError(f"band_edges must increase, got {','.join(map(str, self.band_edges))}")


@dataclass(frozen=True)
class GroupSettings(ConfigGroup):
    """The per-condition summaries and comparisons over subjects (docs/method.md §2)."""

    PREFIX: ClassVar[str] = "groups_"
    SECTION: ClassVar[str] = "the sample sheet and the design (docs/method.md §1)"

    n_perm: int = setting(
        9999, minimum=19,
        description=("Permutations over subjects of a comparison of two conditions: every "
                     "arrangement when there are at most this many (an exact test), else "
                     "this many random ones."),
        comment="permutations over subjects of a comparison (exact when fewer exist)")
    min_subjects: int = setting(
        3, minimum=2,
        description=("A condition with fewer subjects is described, not compared: no "
                     "interval of a difference, no p-value, no verdict."),
        comment="a condition with fewer subjects is described, not compared")
    ci: float = setting(
        0.95, exclusive_minimum=0, exclusive_maximum=1,
        description="Level of the per-condition and comparison intervals (Student's t).",
        comment="their interval level")
    seed: int = setting(
        24, minimum=0,
        description="Seed of the random permutations of the comparisons.",
        comment="their seed")
    alpha: float = setting(
        0.05, exclusive_minimum=0, exclusive_maximum=1,
        description="Level at which a difference between conditions is listed in the headline.",
        comment="level at which the headline lists a difference between conditions")


@dataclass(frozen=True)
class CleaningSettings(ConfigGroup):
    """How a stride series is observed before it is analysed (docs/method.md §1).

    Real records and simulated series pass the same steps: a simulated series is first
    quantised as the database's recorder quantises heel strikes (``recorder_hz``; 0 =
    continuous, no quantisation), then both are cleaned Hausdorff-style (warm-up and
    outlier strides dropped).
    """

    PREFIX: ClassVar[str] = "clean_"
    SECTION: ClassVar[str] = "records: mapping files to conditions, and cleaning"

    skip_seconds: float = setting(
        60.0, minimum=0,
        description="Strides ending in the first this many seconds of a walk are dropped.",
        comment="drop strides in the first seconds of a walk")
    max_sd: float = setting(
        3.0, exclusive_minimum=0,
        description="Strides farther than this many spreads from the median are dropped.",
        comment="drop strides farther than this many spreads from the median")
    method: str = setting(
        "mad", enum=CLEAN_METHODS,
        description="Spread used by the outlier rule, scaled MAD (robust) or standard deviation.",
        comment="mad (1.4826 * median absolute deviation) | sd")
    recorder_hz: float = setting(
        0.0, unprefixed=True, minimum=0,
        description=("Sampling rate (Hz) of the recorder that timed the heel strikes; "
                     "simulated series are quantised to it before they are cleaned and "
                     "analysed, as the records were (docs/method.md §1); 0 takes the database "
                     "preset (300 Hz for PhysioNet's and the synthetic databases)."),
        comment=("Hz at which the recorder timed heel strikes; model series are quantised to "
                 "it before cleaning; 0 = database preset (300)"))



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
class ModelSettings(ConfigGroup):
    """The shared SCPG parameters and model choices (config ``scpg_<field>``;
    docs/method.md §3).

    f0 and A are set per condition; :meth:`overrides` gives the fields to pass to
    ``SCPGParams`` or ``paper_params``. ``f0n_from_data``: the fit and the fitted
    ensembles take f0n, the normal pace of the r0 law, from the data's normal free walks
    instead of the paper's 1/1.1 Hz.
    """

    PREFIX: ClassVar[str] = "scpg_"
    SECTION: ClassVar[str] = "SCPG model (docs/method.md §3)"

    f0n: float = setting(
        F0_NORMAL, exclusive_minimum=0, section=_MODEL_CHOICES,
        description=("Normal-pace frequency f0n (Hz) of r0 = r0n [1 + B (f0 - f0n)^2]; the "
                     "paper's 1/1.1 Hz (docs/method.md §3)."),
        comment="normal-pace frequency of the r0 law (Hz; the paper's 1/1.1)")
    f0n_from_data: bool = setting(
        False, section=_MODEL_CHOICES,
        description=("The fit and the fitted ensembles take f0n from the data (1 / mean stride "
                     "of the normal free walks) instead of scpg_f0n."),
        comment="true: the fit and fitted ensembles take f0n from the data")
    gamma: float = setting(
        0.02, minimum=0,
        description="Frequency scale gamma of the AR(1) chain (Hz).",
        comment="frequency scale of the AR(1) chain")
    r0n: float = setting(
        25.0, exclusive_minimum=0,
        description="Correlation range r0 at normal pace.",
        comment="correlation range at normal pace")
    B: float = setting(
        50.0, minimum=0,
        description="Pace dependence B of the correlation range.",
        comment="r0 = r0n [1 + B (f0 - f0n)^2]")
    C: float = setting(
        25.0, exclusive_minimum=0,
        description="SD of the random walker's steps.",
        comment="SD of the random walker's steps")
    mu: float = setting(
        1.0, minimum=0,
        description="Van der Pol nonlinearity mu.",
        comment="Van der Pol nonlinearity")
    p: float = setting(
        1.0, exclusive_minimum=0,
        description="Van der Pol amplitude p.",
        comment="Van der Pol amplitude")
    chain_length: int = setting(
        20000, minimum=2,
        description="Nodes of the frequency chain.",
        comment="nodes of the frequency chain")
    boundary: str = setting(
        "reflect", enum=BOUNDARIES,
        description="Ends of the chain.",
        comment="reflect | periodic ends of the chain")
    standardize: bool = setting(
        True,
        description="Standardised AR(1) chain (Var X = 1) or the literal unit-innovation reading.",
        comment="true: Var X = 1; false: literal unit innovations")
    transient: int = setting(
        250, minimum=0,
        description=("Cycles dropped at the start of a simulation, so that the oscillator "
                     "forgets its initial state (about 5 e-folding times at the normal free "
                     "setting, docs/method.md §3)."),
        comment="cycles dropped at the start")
    dt: float = setting(
        0.005, maximum=0.02, exclusive_minimum=0,
        description="RK4 step (s).",
        comment="RK4 step (s)")
    x_init: float = setting(
        0.001, section=_MODEL_CHOICES,
        description="Initial position x(0) of the Van der Pol oscillator (the paper gives none).",
        comment="initial state of the oscillator: x(0) ...")
    v_init: float = setting(
        0.0, section=_MODEL_CHOICES, literal="0.0",
        description="Initial velocity x'(0) of the Van der Pol oscillator.",
        comment="... and x'(0)")
    walker_start: str = setting(
        "middle", enum=WALKER_STARTS, section=_MODEL_CHOICES,
        description="First node of the random walker, mid-chain or drawn uniformly.",
        comment="middle | random: the walker's first node")
    chain_start: str = setting(
        "stationary", enum=CHAIN_STARTS, section=_MODEL_CHOICES,
        description="X_0 of the AR(1) chain, from its stationary distribution or 0.",
        comment="stationary | zero: how X_0 of the AR(1) chain is drawn")
    C_reading: str = setting(
        "sd", enum=C_READINGS, section=_MODEL_CHOICES,
        description=("What the paper's \"Gaussian distribution of width C\" of the walker's "
                     "steps is, its standard deviation, full width at half maximum or "
                     "variance."),
        comment="sd | fwhm | variance: what the walker's \"width C\" is")

    def overrides(self) -> dict[str, Any]:
        """Field -> value, for ``SCPGParams(**...)`` (all but ``f0n_from_data``, which
        tells the fit and the fitted ensembles to set f0n from the data)."""
        return {k: v for k, v in self.as_dict().items() if k != "f0n_from_data"}


@dataclass(frozen=True)
class EnsembleSettings(ConfigGroup):
    """Model ensembles: seed, realisations per condition, free-walk lengths per pace."""

    PREFIX: ClassVar[str] = "scpg_"
    SECTION: ClassVar[str] = "SCPG model (docs/method.md §3)"

    seed: int = setting(
        2003, minimum=0,
        description="Seed of the model ensembles.",
        comment="seed of the model ensembles")
    n_seeds: int = setting(
        20, minimum=1,
        description="Realisations per condition.",
        comment="realisations per condition")
    strides_slow: int = setting(
        PAPER_LENGTHS["slow"], minimum=200,
        description="Free-walk length (strides) of a simulated slow series; metronome is half.",
        comment="free-walk length (strides) of a simulated series; metronome = half")
    strides_normal: int = setting(
        PAPER_LENGTHS["normal"], minimum=200,
        description="Free-walk length of a simulated normal series.")
    strides_fast: int = setting(
        PAPER_LENGTHS["fast"], minimum=200,
        description="Free-walk length of a simulated fast series.")

    def lengths(self, pace: str) -> dict[str, int]:
        """walk -> strides of a simulated series at ``pace`` (metronome: half)."""
        n = getattr(self, f"strides_{pace}")
        return {"free": n, "metronome": n // 2}


@dataclass(frozen=True)
class SyntheticSettings(ConfigGroup):
    """The synthetic stand-in cohort of ``make demo`` (docs/method.md §1)."""

    PREFIX: ClassVar[str] = "synthetic_"
    SECTION: ClassVar[str] = "synthetic cohort (database=synthetic, make demo)"

    seed: int = setting(
        20031, minimum=0,
        description="Seed of the synthetic cohort.",
        comment="seed of the synthetic cohort")
    subjects: int = setting(
        10, minimum=1, maximum=99,
        description="Subjects of the synthetic cohort.",
        comment="subjects (each walks the six conditions)")
    jitter_A: float = setting(
        0.15, minimum=0,
        description="SD of the log-normal per-subject factor on A.",
        comment="SD of the log-normal per-subject factor on A")
    jitter_f0: float = setting(
        0.03, minimum=0, maximum=0.2,
        description="Relative SD of a subject's pace frequency.",
        comment="relative SD of a subject's pace frequency")
    pauses: int = setting(
        3, minimum=0,
        description="Pauses inserted per synthetic record.",
        comment="pauses (turns, stops) inserted per record, cleaned away later")


@dataclass(frozen=True)
class FigureSettings(ConfigGroup):
    """Which subject the single-subject figures (1, 2, 3 and 5) show (docs/method.md §6)."""

    PREFIX: ClassVar[str] = "figure_"
    SECTION: ClassVar[str] = "figures"

    subject: str = setting(
        "auto",
        description=("Subject shown in Figures 1-3 and 5, or auto for the one closest to the "
                     "paper's single-subject values."),
        comment="subject shown in Figures 1-3 and 5; auto = closest to the paper")


@dataclass(frozen=True)
class FitSettings(ConfigGroup):
    """The simulation-based fits (docs/method.md §4) and the reproduction verdict.

    ``params`` (config ``fit_params``) names the parameters the inference engine fits per
    condition, one of :data:`FIT_PARAM_SETS` ("" = all four; §4.3); the A grid, seeds and
    bootstraps are the one-dimensional grid fit's (a cross-check and the calibration's).

    Examples
    --------
    >>> FitSettings.from_config({"fit_params": "A,gamma"}).free
    ('A', 'gamma')
    """

    PREFIX: ClassVar[str] = "fit_"
    SECTION: ClassVar[str] = (
        "fit of the model to the data (simulation-based; common random numbers)")

    seed: int = setting(
        7, minimum=0,
        description="Seed of the fit's simulations and bootstraps.",
        comment="seed of the fit's simulations and bootstraps")
    n_seeds: int = setting(
        20, minimum=2,
        description="Simulated series per candidate A.",
        comment="simulated series per candidate A (>= 20 recommended)")
    A_min: float = setting(
        0.25, exclusive_minimum=0,
        description="Lowest A of the coarse grid.",
        comment="coarse A grid: log-spaced from fit_A_min ...")
    A_max: float = setting(
        32.0, exclusive_minimum=0,
        description="Highest A of the coarse grid.",
        comment="... to fit_A_max,")
    A_per_octave: int = setting(
        2, minimum=1,
        description="Grid points per octave of A.",
        comment="... this many points per octave")
    refine: int = setting(
        2, minimum=0,
        description="Points added per grid interval next to the coarse fit.",
        comment="points added per grid interval next to the coarse fit")
    stats: tuple[str, ...] = setting(
        ("h0", "sigma", "cv", "alpha"), pattern=list_pattern(FIT_STATS),
        description="Statistics matched, comma-separated.",
        comment="statistics matched (comma-separated)")
    sim_noise: bool = setting(
        True,
        description="Add the between-seed variance of the simulated means to the weights.",
        comment="add the between-seed variance to the weights")
    n_boot: int = setting(
        200, minimum=10,
        description="Bootstrap replicates.",
        comment="bootstrap replicates (subjects and seeds)")
    ci: float = setting(
        0.95, exclusive_minimum=0, exclusive_maximum=1,
        description="Interval level.",
        comment="interval level")
    subjects: bool = setting(
        True,
        description="Also fit each subject's A per condition.",
        comment="also fit every subject's A per condition")
    paper_gammas: tuple[float, ...] = setting(
        (0.005, 0.0075, 0.01, 0.015, 0.02, 0.03, 0.04, 0.06), item=float,
        pattern="^[0-9.]+(,[0-9.]+)*$",
        description="Gamma grid of the paper-model fit.",
        comment="gamma grid of the paper-model fit")
    paper_n_seeds: int = setting(
        20, minimum=2,
        description="Seeds per gamma in the paper-model fit.",
        comment="seeds per gamma in the paper-model fit")
    reproduction_k: float = setting(
        2.0, unprefixed=True, exclusive_minimum=0,
        description="A published value counts as reproduced when within k uncertainties.",
        comment="reproduced when |reproduced - paper| <= k * uncertainty")
    reproduction_alpha: float = setting(
        0.05, unprefixed=True, exclusive_minimum=0, exclusive_maximum=1,
        description=("Level of the joint test of each figure's numbers (docs/method.md §6); a "
                     "figure whose numbers give p below it is called inconsistent with the "
                     "paper."),
        comment="joint test per figure: inconsistent when p < alpha")
    shared: bool = setting(
        False,
        description=("Also fit the shared parameters gamma, r0n, B and C across all six "
                     "conditions, A per condition, as one joint likelihood (docs/method.md "
                     "§4.3)."),
        comment="also fit gamma, r0n, B, C common to the six conditions, A per condition")
    shared_B_max: float = setting(
        200.0, exclusive_minimum=0,
        description=("Upper end of the shared fit's uniform prior on B (from 0; the pace law "
                     "r0 = r0n [1 + B (f0 - f0n)^2])."),
        comment="shared fit: B uniform on [0, fit_shared_B_max]")
    ci_inflation: float = setting(
        1.24, exclusive_minimum=0,
        description=("Factor on the log-A half-width of the fit's intervals (A_low, A_high), "
                     "about their centre in log A; 1 = the bootstrap's percentile intervals. "
                     "Set to the value make calibrate estimates (docs/method.md §4)."),
        comment=("widens A_low..A_high in log A about its centre: the factor make calibrate "
                 "estimated (docs/method.md §4)"))
    params: str = setting(
        "", enum=("", *FIT_PARAM_SETS), section=_SURFACE,
        description=("Parameters fitted per condition by the inference engine; \"\" fits all "
                     "four (A, gamma, r0, C; r0 and C are identified only as r0 / C); \"A\" "
                     "alone, or A with some of gamma, r0 and C, holds the others at the "
                     "scpg_* values (docs/method.md §4.3)."),
        comment=("fitted parameters: \"\" = A,gamma,r0,C; or \"A\", \"A,gamma\", ... (the "
                 "others at scpg_*)"))
    def check(self) -> None:
        if self.params:  # "" = all four
            parse_fit_params(self.params)

    @property
    def free(self) -> tuple[str, ...]:
        """The parameters the engine fits (``fit_params``; "" = all four).

        Examples
        --------
        >>> FitSettings().free, FitSettings(params="A,gamma").free
        (('A', 'gamma', 'r0', 'C'), ('A', 'gamma'))
        """
        return parse_fit_params(self.params) if self.params else ENGINE_PARAMS

    @classmethod
    def subset(cls, config: Mapping[str, Any], *, shared: bool = False) -> dict[str, Any]:
        """The fit keys; the ``fit_shared*`` keys only when ``shared`` (so that switching
        the optional shared fit on reruns nothing else)."""
        out = super().subset(config)
        if not shared:
            out = {k: v for k, v in out.items() if not k.startswith("fit_shared")}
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
    SECTION: ClassVar[str] = (
        "chaos check: Lyapunov exponents of the forced oscillator (docs/method.md §3)")

    A: tuple[float, ...] = setting(
        (0.25, 0.5, 1.0, 2.0, 4.0, 8.0, 16.0, 32.0), item=float, pattern="^[0-9.]+(,[0-9.]+)*$",
        description=("Driver amplitudes A of the Lyapunov-exponent grid (comma-separated, >= "
                     "0), at each pace's f0."),
        comment="driver amplitudes of the grid (at each pace's f0)")
    mu: tuple[float, ...] = setting(
        (0.5, 1.0, 2.0), item=float, pattern="^[0-9.]+(,[0-9.]+)*$",
        description=("Van der Pol nonlinearities mu of the Lyapunov-exponent grid "
                     "(comma-separated, >= 0)."),
        comment="Van der Pol nonlinearities of the grid")
    n_init: int = setting(
        8, minimum=2,
        description=("Independent runs per grid cell (initial states; with stochastic forcing "
                     "also frequency series); the uncertainty is over these."),
        comment="independent runs per cell (initial states, frequency series)")
    duration: float = setting(
        1000.0, exclusive_minimum=0,
        description="Seconds integrated per Lyapunov run, transient included.",
        comment="seconds integrated per run ...")
    transient: float = setting(
        200.0, minimum=0,
        description=("Seconds discarded at the start of each Lyapunov run; must be below "
                     "lyapunov_duration."),
        comment="... of which the first are discarded")
    seed: int = setting(
        51917, minimum=0,
        description=("Seed of the Lyapunov runs' initial states and inner frequencies (seed "
                     "stream \"lyapunov\")."),
        comment="seed of the runs' initial states and frequencies")
    resolution: float = setting(
        0.002, minimum=0,
        description=("Largest exponents within this distance of 0 (1/s) count as zero (a "
                     "neutral direction's finite-time exponent decays only as 1/duration)."),
        comment="|exponent| (1/s) below which it counts as zero")
    memory_after: int = setting(
        100, minimum=0,
        description=("Cycles after which the memory of the initial state (mean |difference| of "
                     "strides from two starts) is measured."),
        comment="cycles after which the initial state's memory is measured")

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


@dataclass(frozen=True)
class CalibrationSettings(ConfigGroup):
    """Coverage of the engine's intervals on cohorts of known truth (docs/method.md §4.4).

    ``cohorts`` cohorts of the model the fit assumes, then ``variant_cohorts`` under each
    of ``variants`` (model readings the fit does not assume), each of ``subjects``
    subjects whose (A, gamma, r0, C) are drawn from the engine's prior and f0 uniformly
    from [``f0_min``, ``f0_max``], from the ``"calibration"`` stream of ``seed`` keyed by
    the cohort index; ``chunk`` cohorts per job. The verdict (written in §4.4 before the
    run): for A, gamma and r0 / C the Wilson interval of the 95 % intervals' coverage
    overlaps [``band_min``, ``band_max``] and the coverage is at least ``floor``; under
    each variant A's coverage is at least ``variant_floor``.

    Examples
    --------
    >>> CalibrationSettings.from_config({"calibration_variants": "standardize=false"}).variants
    ('standardize=false',)
    """

    PREFIX: ClassVar[str] = "calibration_"
    SECTION: ClassVar[str] = (
        "calibration of the engine's intervals (make calibrate; docs/method.md §4.4)")

    cohorts: int = setting(
        100, minimum=1,
        description="Cohorts of the assumed model, truths drawn from the engine's prior.",
        comment="cohorts of the assumed model (truth drawn from the engine's prior)")
    variants: tuple[str, ...] = setting(
        ("C_reading=fwhm", "standardize=false"), pattern="^([A-Za-z_0-9]+=[A-Za-z0-9.]+"
        "(,[A-Za-z_0-9]+=[A-Za-z0-9.]+)*)?$",
        description=("Model readings the fit does not assume (scpg field=value), each "
                     "calibrated on its own cohorts."),
        comment="model variants the fit does not assume (field=value, comma-separated)")
    variant_cohorts: int = setting(
        10, minimum=0,
        description="Cohorts per variant.", comment="cohorts per variant")
    chunk: int = setting(
        10, minimum=1,
        description="Cohorts per job (the jobs spread over a cluster).",
        comment="cohorts per job")
    subjects: int = setting(
        10, minimum=2,
        description="Subjects per cohort.", comment="subjects per cohort ...")
    length_min: int = setting(
        1500, minimum=100,
        description="Shortest subject series (strides).", comment="... of lengths from ...")
    length_max: int = setting(
        3500, minimum=100,
        description="Longest subject series (strides).", comment="... to")
    f0_min: float = setting(
        0.75, exclusive_minimum=0,
        description="Lowest cohort pace f0 (Hz).", comment="cohort pace f0 (Hz) from ...")
    f0_max: float = setting(
        1.05, exclusive_minimum=0,
        description="Highest cohort pace f0 (Hz).", comment="... to")
    seed: int = setting(
        2025, minimum=0,
        description="Seed of the cohorts' truths and series, keyed by the cohort index.",
        comment="seed of the cohorts (keyed by cohort index)")
    band_min: float = setting(
        0.93, maximum=1, exclusive_minimum=0,
        description=("The coverage band the Wilson interval must overlap: from ..."),
        comment="verdict: coverage's Wilson interval overlaps [band_min, ...")
    band_max: float = setting(
        0.97, maximum=1, exclusive_minimum=0,
        description="... to.", comment="... band_max]")
    floor: float = setting(
        0.90, maximum=1, exclusive_minimum=0,
        description="Lowest acceptable coverage of A, gamma and r0 / C.",
        comment="... and the coverage is at least this")
    variant_floor: float = setting(
        0.85, maximum=1, exclusive_minimum=0,
        description="Lowest acceptable coverage of A under each variant.",
        comment="under each variant, A's coverage at least this")

    def check(self) -> None:
        if not self.band_min < self.band_max:
            raise ValueError("need calibration_band_min < calibration_band_max, got "
                             f"{self.band_min}, {self.band_max}")
        if not self.length_min <= self.length_max:
            raise ValueError("need calibration_length_min <= calibration_length_max")
        if not self.f0_min <= self.f0_max:
            raise ValueError("need calibration_f0_min <= calibration_f0_max")

    @property
    def n_cohorts(self) -> int:
        """Every cohort: the assumed model's and the variants'."""
        return self.cohorts + self.variant_cohorts * len(self.variants)


@dataclass(frozen=True)
class EngineSettings(ConfigGroup):
    """The inference engine: design, emulator, refinement and sampler (docs/method.md §4.3).

    The prior is log-uniform on [``A_min``, ``A_max``] x [``gamma_min``, ``gamma_max``] x
    [``r0_min``, ``r0_max``] x [``C_min``, ``C_max``]; the global design also spans the
    series lengths [``length_min``, ``length_max``] and paces [``f0_min``, ``f0_max``].

    Examples
    --------
    >>> EngineSettings.from_config({"engine_rounds": 1}).bounds()["gamma"]
    (0.003, 0.1)
    """

    PREFIX: ClassVar[str] = "engine_"
    SECTION: ClassVar[str] = (
        "inference engine: emulated synthetic likelihood (make engine; docs/method.md §4.3)")

    seed: int = setting(
        7, minimum=0,
        description="Seed of the engine's design points and of its posterior sampler.",
        comment="seed of the design points and the sampler")
    design_points: int = setting(
        1024, minimum=64,
        description="Points of the global design (one model series each).",
        comment="global design: points (one model series each) ...")
    chunk: int = setting(
        256, minimum=1,
        description="Design points per job (the design's jobs spread over a cluster).",
        comment="... simulated this many per job")
    A_min: float = setting(
        0.25, exclusive_minimum=0,
        description="Lowest A of the prior (log-uniform).",
        comment="prior, log-uniform: A from ...")
    A_max: float = setting(
        32.0, exclusive_minimum=0,
        description="Highest A of the prior.", comment="... to")
    gamma_min: float = setting(
        0.003, exclusive_minimum=0,
        description="Lowest gamma of the prior (Hz).", comment="gamma (Hz) from ...")
    gamma_max: float = setting(
        0.1, exclusive_minimum=0,
        description="Highest gamma of the prior (Hz).", comment="... to")
    r0_min: float = setting(
        2.0, exclusive_minimum=0,
        description="Lowest r0 of the prior (nodes; the chain's range at the series' pace).",
        comment="r0 (nodes, at the series' own pace) from ...")
    r0_max: float = setting(
        400.0, exclusive_minimum=0,
        description="Highest r0 of the prior (nodes).", comment="... to")
    C_min: float = setting(
        5.0, exclusive_minimum=0,
        description="Lowest walker step C of the prior (nodes).", comment="C (nodes) from ...")
    C_max: float = setting(
        100.0, exclusive_minimum=0,
        description="Highest walker step C of the prior (nodes).", comment="... to")
    length_min: float = setting(
        200.0, exclusive_minimum=0,
        description="Shortest series (strides) of the global design.",
        comment="global design: series lengths (strides) from ...")
    length_max: float = setting(
        5000.0, exclusive_minimum=0,
        description="Longest series (strides) of the global design.", comment="... to")
    f0_min: float = setting(
        0.5, exclusive_minimum=0,
        description="Lowest pace f0 (Hz) of the global design.",
        comment="global design: paces f0 (Hz) from ...")
    f0_max: float = setting(
        1.6, exclusive_minimum=0,
        description="Highest pace f0 (Hz) of the global design.", comment="... to")
    degree: int = setting(
        3, minimum=1, maximum=5,
        description="Total degree of the global emulator's polynomial.",
        comment="total degree of the global emulator's polynomial")
    local_degree: int = setting(
        2, minimum=1, maximum=5,
        description="Total degree of the local emulators' polynomial.",
        comment="... and of the local emulators'")
    rounds: int = setting(
        1, minimum=0, maximum=30,
        description=("Refinements per fit: design points drawn around the posterior, a local "
                     "emulator, the posterior again."),
        comment="refinements: points around the posterior, local emulator, posterior")
    local_points: int = setting(
        384, minimum=16,
        description="Design points per refinement.", comment="design points per refinement")
    spread: float = setting(
        1.5, minimum=1,
        description=("How much wider than the posterior the refinement's points spread "
                     "(ratio of covariances)."),
        comment="their spread over the posterior's (covariance ratio)")
    global_error: float = setting(
        0.5, minimum=0,
        description=("The global emulator's error, in SDs of one series, added to the first "
                     "posterior's likelihood (the one that places the refinement design)."),
        comment="global emulator's error (one-series SDs) in the first posterior")
    check_points: int = setting(
        16, minimum=2,
        description="Held-out posterior draws per refinement that measure the emulator's error.",
        comment="held-out points (posterior draws) measuring the emulator's error ...")
    check_replicates: int = setting(
        8, minimum=2,
        description="Series per held-out point.", comment="... with this many series each")
    walkers: int = setting(
        32, minimum=8,
        description="emcee walkers.", comment="sampler: emcee walkers ...")
    steps: int = setting(
        2000, minimum=10,
        description="Steps per walker.", comment="... steps per walker ...")
    burn: int = setting(
        700, minimum=0,
        description="Steps discarded per walker.", comment="... of which discarded")
    covariance: str = setting(
        "", enum=("", "data", "model"),
        description=("Covariance of a condition's observed mean: data (the subjects' own; the "
                     "t likelihood), model (the emulator's), or \"\" for data from k + 2 "
                     "subjects on."),
        comment="covariance of the observed mean: data, model, or \"\" (data from k + 2 subjects)")

    #: The keys the global design depends on: changing any other engine key (the
    #: emulator, refinement or sampler) reuses the simulated design.
    DESIGN_KEYS: ClassVar[tuple[str, ...]] = (
        "engine_seed", "engine_design_points", "engine_chunk", "engine_A_min", "engine_A_max",
        "engine_gamma_min", "engine_gamma_max", "engine_r0_min", "engine_r0_max",
        "engine_C_min", "engine_C_max", "engine_length_min", "engine_length_max",
        "engine_f0_min", "engine_f0_max")

    @classmethod
    def design_subset(cls, config: Mapping[str, Any]) -> dict[str, Any]:
        """The design's keys of ``config`` (:attr:`DESIGN_KEYS`).

        Examples
        --------
        >>> sorted(EngineSettings.design_subset({"engine_seed": 1, "engine_steps": 9}))
        ['engine_seed']
        """
        return {k: v for k, v in cls.subset(config).items() if k in cls.DESIGN_KEYS}

    def check(self) -> None:
        for name in ("A", "gamma", "r0", "C", "length", "f0"):
            lo, hi = getattr(self, f"{name}_min"), getattr(self, f"{name}_max")
            if not lo < hi:
                raise ValueError(f"need engine_{name}_min < engine_{name}_max, got {lo}, {hi}")
        if not self.burn < self.steps:
            raise ValueError(f"need engine_burn < engine_steps, got {self.burn}, {self.steps}")

    def bounds(self) -> dict[str, tuple[float, float]]:
        """The global design's box (:data:`~gaitfractal.vocabulary.ENGINE_INPUTS`)."""
        return {"A": (self.A_min, self.A_max), "gamma": (self.gamma_min, self.gamma_max),
                "r0": (self.r0_min, self.r0_max), "C": (self.C_min, self.C_max),
                "n_strides": (self.length_min, self.length_max),
                "f0": (self.f0_min, self.f0_max)}

#: Every settings group, in the order of config/config.yaml's sections.
GROUPS: tuple[type[ConfigGroup], ...] = (
    DownloadSettings, SampleSettings, GroupSettings, RecordSettings, CleaningSettings,
    FigureSettings, AnalysisSettings, SurrogateSettings, SensitivitySettings,
    EnsembleSettings, ModelSettings, LyapunovSettings, SyntheticSettings, FitSettings,
    EngineSettings, EstimatorCheckSettings, MultifractalSettings, CalibrationSettings)
