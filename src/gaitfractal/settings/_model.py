"""The settings of the model: the SCPG's parameters and the paper's open choices, its
ensembles, the synthetic cohort and the chaos check (docs/method.md §3)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, ClassVar

from gaitfractal._config import ConfigGroup, setting
from gaitfractal.paper import F0_NORMAL, PAPER_LENGTHS
from gaitfractal.vocabulary import (
    BOUNDARIES,
    C_READINGS,
    CHAIN_STARTS,
    WALKER_STARTS,
)

__all__ = ["EnsembleSettings", "LyapunovSettings", "ModelSettings", "SyntheticSettings"]


#: Config section of the model's choices that the paper leaves open (ModelSettings).
_MODEL_CHOICES = "SCPG model: choices the paper leaves open (docs/method.md §3)"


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
