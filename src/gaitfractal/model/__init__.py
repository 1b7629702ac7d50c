"""Stage 4 of the data flow: the super central pattern generator (SCPG) model.

- :mod:`~gaitfractal.model.scpg`: parameters, the AR(1) chain of inner frequencies, the
  Gaussian random walker, the forced Van der Pol oscillator and its stride intervals;
  paired free/metronome realisations that share a frequency series;
- :mod:`~gaitfractal.model._vdp`: the numba RK4 kernel with located zero crossings;
- :mod:`~gaitfractal.model.reference`: the adaptive DOP853 reference integrator;
- :mod:`~gaitfractal.model.synthetic`: the synthetic stand-in cohort of ``make demo``.
"""

from gaitfractal.model.reference import reference_stride_intervals
from gaitfractal.model.scpg import (
    BOUNDARIES,
    C_READINGS,
    CHAIN_STARTS,
    DEFAULT_DT,
    MIN_STEPS_PER_PERIOD,
    WALKER_STARTS,
    SCPGParams,
    ar1_chain,
    ensemble_setup,
    inner_frequencies,
    paired_ensemble,
    paired_series,
    paper_params,
    random_walk_indices,
    simulate,
    simulate_from_frequencies,
    vdp_stride_intervals,
)
from gaitfractal.model.synthetic import (
    cohort_truth,
    render_two_column,
    simulate_cohort,
    synthetic_file,
)

__all__ = [
    "BOUNDARIES",
    "C_READINGS",
    "CHAIN_STARTS",
    "WALKER_STARTS",
    "DEFAULT_DT",
    "MIN_STEPS_PER_PERIOD",
    "SCPGParams",
    "ar1_chain",
    "cohort_truth",
    "ensemble_setup",
    "inner_frequencies",
    "paired_ensemble",
    "paired_series",
    "paper_params",
    "random_walk_indices",
    "reference_stride_intervals",
    "render_two_column",
    "simulate",
    "simulate_cohort",
    "simulate_from_frequencies",
    "synthetic_file",
    "vdp_stride_intervals",
]
