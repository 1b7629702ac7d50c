"""Stage 4 of the data flow: the super central pattern generator (SCPG) model.

- the parameters: :class:`SCPGParams`, :func:`paper_params` and the vocabularies of
  their choices (:mod:`~gaitfractal.model.scpg`);
- the stochastic CPG: :func:`ar1_chain`, :func:`random_walk_indices`,
  :func:`inner_frequencies`;
- the forced Van der Pol oscillator and its stride intervals:
  :func:`vdp_stride_intervals`, :func:`simulate_from_frequencies`, :func:`simulate`
  (numba RK4 kernels with located zero crossings in ``model._vdp``), and the adaptive
  DOP853 reference :func:`reference_stride_intervals`;
- paired free/metronome realisations sharing a frequency series and their ensembles:
  :func:`paired_series`, :func:`paired_ensemble`, :func:`ensemble_setup`;
- the synthetic stand-in cohort of ``make demo``: :func:`cohort_truth`,
  :func:`simulate_cohort`, :func:`render_two_column`, :func:`synthetic_file`;
- the oscillator's Lyapunov exponents (:mod:`~gaitfractal.model.lyapunov`):
  :func:`lyapunov_exponents`, :func:`lyapunov_runs`, :func:`lyapunov_grid`,
  :func:`initial_state_memory`, :func:`summarise_runs`.

Names are imported from their modules on first use (PEP 562): ``import
gaitfractal.model`` is cheap, and numba and scipy load with the first simulation.
"""

import importlib

#: Public name -> the module that defines it (imported on first use).
_EXPORTS = {
    "BOUNDARIES": "gaitfractal.vocabulary",
    "C_READINGS": "gaitfractal.vocabulary",
    "CHAIN_STARTS": "gaitfractal.vocabulary",
    "DEFAULT_DT": ".scpg",
    "MIN_STEPS_PER_PERIOD": ".scpg",
    "WALKER_STARTS": "gaitfractal.vocabulary",
    "SCPGParams": ".scpg",
    "paper_params": ".scpg",
    "ar1_chain": "._chain",
    "inner_frequencies": "._chain",
    "random_walk_indices": "._chain",
    "simulate": "._oscillator",
    "simulate_from_frequencies": "._oscillator",
    "vdp_stride_intervals": "._oscillator",
    "ensemble_setup": "._ensemble",
    "paired_ensemble": "._ensemble",
    "paired_series": "._ensemble",
    "reference_stride_intervals": ".reference",
    "cohort_truth": ".synthetic",
    "render_two_column": ".synthetic",
    "simulate_cohort": ".synthetic",
    "synthetic_file": ".synthetic",
    "FORCINGS": ".lyapunov",
    "LyapunovRun": ".lyapunov",
    "initial_state_memory": ".lyapunov",
    "lyapunov_exponents": ".lyapunov",
    "lyapunov_grid": ".lyapunov",
    "lyapunov_runs": ".lyapunov",
    "summarise_runs": ".lyapunov",
}

__all__ = [
    "BOUNDARIES",
    "C_READINGS",
    "CHAIN_STARTS",
    "DEFAULT_DT",
    "FORCINGS",
    "MIN_STEPS_PER_PERIOD",
    "WALKER_STARTS",
    "ar1_chain",
    "cohort_truth",
    "ensemble_setup",
    "initial_state_memory",
    "inner_frequencies",
    "lyapunov_exponents",
    "lyapunov_grid",
    "lyapunov_runs",
    "LyapunovRun",
    "paired_ensemble",
    "paired_series",
    "paper_params",
    "random_walk_indices",
    "reference_stride_intervals",
    "render_two_column",
    "SCPGParams",
    "simulate",
    "simulate_cohort",
    "simulate_from_frequencies",
    "summarise_runs",
    "synthetic_file",
    "vdp_stride_intervals",
]

def __getattr__(name: str) -> object:
    """Import a public name's module on first use (PEP 562), so that importing the
    package costs only what a caller uses."""
    try:
        module = _EXPORTS[name]
    except KeyError:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}") from None
    value = getattr(importlib.import_module(module, __name__), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted({*globals(), *__all__})
