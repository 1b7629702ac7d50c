"""The settings of the fit: the figure subject, the fit and reproduction keys, the
inference engine and its calibration (docs/method.md §4, §6)."""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any, ClassVar

from gaitfractal._config import ConfigGroup, setting
from gaitfractal.vocabulary import (
    A_PRIORS,
    ENGINE_PARAMS,
    FIT_PARAM_SETS,
    FIT_STATS,
    list_pattern,
)

__all__ = ["CalibrationSettings", "EngineSettings", "FigureSettings", "FitSettings",
           "parse_fit_params"]


#: Config section of the fit of more than A (FitSettings).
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
    shared_walkers: int = setting(
        64, minimum=22,
        description=("emcee walkers of the shared fit (its 10 parameters mix more slowly "
                     "than a condition's 4: docs/method.md §4.3)."),
        comment="shared fit's sampler: walkers ...")
    shared_steps: int = setting(
        6000, minimum=10,
        description="Steps per walker of the shared fit.", comment="... steps per walker ...")
    shared_burn: int = setting(
        2000, minimum=0,
        description="Steps per walker of the shared fit discarded as burn-in.",
        comment="... of which discarded")
    shared_points: int = setting(
        2048, minimum=16,
        description=("Design points per condition of the shared refinement (drawn around the "
                     "first shared posterior; docs/method.md §4.3)."),
        comment="shared refinement: design points per condition ...")
    shared_check_points: int = setting(
        24, minimum=2,
        description=("Held-out posterior draws per condition measuring the shared emulators' "
                     "error."),
        comment="... held-out points per condition ...")
    shared_check_replicates: int = setting(
        40, minimum=2,
        description="Series per held-out point of the shared refinement.",
        comment="... with this many series each")
    shared_jobs: int = setting(
        8, minimum=1,
        description=("One-core jobs the shared refinement's series are simulated in (a "
                     "cluster spreads them; no result depends on the split)."),
        comment="... simulated in this many one-core jobs")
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
    predictive_draws: int = setting(
        20, minimum=0, section=_SURFACE,
        description=("Posterior draws of every fit's predictive check, each simulated as a "
                     "cohort of the condition's subjects (one series each, at its length); 0: "
                     "the emulator's check alone (docs/method.md §4.3)."),
        comment="predictive check: posterior draws, each simulated as a cohort (0: emulator's)")

    def check(self) -> None:
        if self.params:  # "" = all four
            parse_fit_params(self.params)
        if not self.shared_burn < self.shared_steps:
            raise ValueError(f"need fit_shared_burn < fit_shared_steps, got "
                             f"{self.shared_burn}, {self.shared_steps}")

    @property
    def free(self) -> tuple[str, ...]:
        """The parameters the engine fits (``fit_params``; "" = all four).

        Examples
        --------
        >>> FitSettings().free, FitSettings(params="A,gamma").free
        (('A', 'gamma', 'r0', 'C'), ('A', 'gamma'))
        """
        return parse_fit_params(self.params) if self.params else ENGINE_PARAMS

    def shared_sampler(self, engine: EngineSettings) -> EngineSettings:
        """``engine`` with the shared fit's sampler (walkers, steps, burn-in)."""
        return dataclasses.replace(engine, walkers=self.shared_walkers,
                                   steps=self.shared_steps, burn=self.shared_burn)

    def shared_design(self, engine: EngineSettings) -> EngineSettings:
        """``engine`` with the shared refinement's design sizes (points, held-out points,
        their replicates).

        Examples
        --------
        >>> FitSettings().shared_design(EngineSettings()).local_points
        2048
        """
        return dataclasses.replace(engine, local_points=self.shared_points,
                                   check_points=self.shared_check_points,
                                   check_replicates=self.shared_check_replicates)

    #: Keys that split the work into jobs without changing a result: left out of
    #: :meth:`subset` (the rules that split take them from the config themselves).
    SCHEDULING_KEYS: ClassVar[tuple[str, ...]] = ("fit_shared_jobs",)

    @classmethod
    def subset(cls, config: Mapping[str, Any], *, shared: bool = False) -> dict[str, Any]:
        """The fit keys but :attr:`SCHEDULING_KEYS`; the ``fit_shared*`` keys only when
        ``shared`` (so that switching the optional shared fit on reruns nothing else).

        Examples
        --------
        >>> sorted(FitSettings.subset({"fit_shared_points": 9, "fit_shared_jobs": 4,
        ...                            "fit_ci": 0.9}, shared=True))
        ['fit_ci', 'fit_shared_points']
        """
        out = {k: v for k, v in super().subset(config).items()
               if k not in cls.SCHEDULING_KEYS}
        if not shared:
            out = {k: v for k, v in out.items() if not k.startswith("fit_shared")}
        return out


@dataclass(frozen=True)
class EngineSettings(ConfigGroup):
    """The inference engine: design, emulator, refinement and sampler (docs/method.md §4.3).

    The prior is log-uniform on [``A_min``, ``A_max``] (``A_prior``; or uniform in A) and
    on [``gamma_min``, ``gamma_max``] x [``r0_min``, ``r0_max``] x [``C_min``,
    ``C_max``]; the global design also spans the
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
        description="Lowest A of the prior.",
        comment="prior: A from ...")
    A_max: float = setting(
        32.0, exclusive_minimum=0,
        description="Highest A of the prior.", comment="... to")
    A_prior: str = setting(
        "log-uniform", enum=A_PRIORS,
        description=("Shape of A's prior on [A_min, A_max]: \"log-uniform\" (uniform in log "
                     "A, as the other parameters), or \"uniform\" in A. Below A of about 2 "
                     "the free walks' statistics hardly depend on A, so the choice moves "
                     "their A and, through A's correlation with gamma, the shared gamma; "
                     "log-uniform is the calibrated one (docs/method.md §4.3-4.4)."),
        comment="... log-uniform, or uniform in A (docs/method.md §4.3)")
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

    def linear_prior(self, names: Sequence[str]) -> tuple[bool, ...]:
        """For sampled log parameters ``names``: whether each one's prior is uniform in the
        parameter itself (A with ``A_prior`` "uniform"), not in its log.

        Examples
        --------
        >>> EngineSettings(A_prior="uniform").linear_prior(("A", "gamma"))
        (True, False)
        >>> EngineSettings().linear_prior(("A",))
        (False,)
        """
        return tuple(n == "A" and self.A_prior == "uniform" for n in names)

    def bounds(self) -> dict[str, tuple[float, float]]:
        """The global design's box (:data:`~gaitfractal.vocabulary.ENGINE_INPUTS`)."""
        return {"A": (self.A_min, self.A_max), "gamma": (self.gamma_min, self.gamma_max),
                "r0": (self.r0_min, self.r0_max), "C": (self.C_min, self.C_max),
                "n_strides": (self.length_min, self.length_max),
                "f0": (self.f0_min, self.f0_max)}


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
