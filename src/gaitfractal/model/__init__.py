"""Stage 4 of the data flow: the super central pattern generator (SCPG) model.

- the parameters: :class:`SCPGParams`, :func:`paper_params` and the vocabularies of
  their choices (:mod:`~gaitfractal.model.scpg`);
- the stochastic CPG: :func:`ar1_chain`, :func:`random_walk_indices`,
  :func:`inner_frequencies`;
- the forced Van der Pol oscillator and its stride intervals:
  :func:`vdp_stride_intervals`, :func:`simulate_from_frequencies`, :func:`simulate`,
  :func:`simulate_batch` (many series side by side, as fast as a few; numba RK4 kernels
  with located zero crossings in ``model._vdp``), and the adaptive
  DOP853 reference :func:`reference_stride_intervals`;
- paired free/metronome realisations sharing a frequency series and their ensembles:
  :func:`paired_series`, :func:`paired_batch`, :func:`paired_ensemble`, :func:`ensemble_setup`;
- the synthetic stand-in cohort of ``make demo``: :func:`cohort_truth`,
  :func:`simulate_cohort`, :func:`render_two_column`, :func:`synthetic_file` (the
  multifractal random walk of the multifractality check is
  :func:`gaitfractal.estimators.mrw_increments`, beside the fGn it multiplies);
- the oscillator's Lyapunov exponents (:mod:`~gaitfractal.model.lyapunov`):
  :func:`lyapunov_exponents`, :func:`lyapunov_runs`, :func:`lyapunov_grid`,
  :func:`initial_state_memory`, :func:`summarise_runs`.

Names are imported from their modules on first use (PEP 562): ``import
gaitfractal.model`` is cheap, and numba and scipy load with the first simulation.
"""

from __future__ import annotations

from gaitfractal._lazy import exports

#: Module -> the public names it holds (every name of ``__all__``, once).
_HOMES = {
    "gaitfractal.vocabulary": ("BOUNDARIES", "C_READINGS", "CHAIN_STARTS", "WALKER_STARTS"),
    ".scpg": ("DEFAULT_DT", "MIN_STEPS_PER_PERIOD", "SCPGParams", "paper_params"),
    "._chain": ("ar1_chain", "inner_frequencies", "random_walk_indices"),
    "._oscillator": ("LANES", "simulate", "simulate_batch", "simulate_from_frequencies",
                     "vdp_stride_intervals"),
    "._ensemble": ("ensemble_setup", "paired_batch", "paired_ensemble", "paired_series"),
    ".reference": ("reference_stride_intervals",),
    ".synthetic": (
        "cohort_truth", "render_two_column", "simulate_cohort", "synthetic_file",
    ),
    ".lyapunov": (
        "FORCINGS", "LyapunovRun", "initial_state_memory", "lyapunov_exponents", "lyapunov_grid",
        "lyapunov_runs", "summarise_runs",
    ),
}

__all__, __getattr__, __dir__ = exports(__name__, _HOMES)
