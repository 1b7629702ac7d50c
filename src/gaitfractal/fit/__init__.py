"""Stage 5 of the data flow: the fit of the SCPG model to the data, with uncertainty.

West & Scafetta (2003) chose the SCPG parameters by hand. This package estimates them by
an emulated synthetic likelihood, the inference engine (docs/method.md §4.3): one path
from a condition's observed statistics to a posterior.

* ``fit._emulator``: a Sobol design of model series over the prior box of (A, gamma, r0,
  C, length, f0) (:func:`design_points`), each simulated and processed as records are
  (:func:`simulate_design`), and a ridge-polynomial emulator of the mean and covariance
  of their statistics (:func:`fit_emulator`);
* ``fit._posterior``: a condition's likelihood, with the subjects' own covariance or the
  emulator's, plus the emulator's measured error (:func:`condition_loglik`), emcee
  sampling with diagnostics (:func:`sample_posterior`);
* ``fit._predictive``: the predictive checks, the emulator's (:func:`predictive_check`)
  and the one simulated at posterior draws (:func:`simulated_predictive_check`,
  :func:`simulated_checks`);
* ``fit._engine``: one condition's refinement design around its posterior
  (:func:`local_design`), its fit from the designs (:func:`fit_from_design`), each
  subject's A (:func:`subject_fits`), and every condition of an observed table
  (:func:`local_designs`, :func:`fit_data_engine`; the conditions are the groups of
  ``by``, :func:`split_conditions` in ``fit._design``);
* ``fit._engine_tables``: the tables the pipeline writes (:func:`fit_tables`);
* ``fit._shared``: the shared fit, gamma, r0n, B and C common to the conditions and A per
  condition, as one joint likelihood (:func:`fit_shared`): first on the conditions' own
  emulators (:func:`first_shared_fit`), then on emulators refined around that posterior
  (:func:`shared_refinement`: :func:`shared_points`, then :func:`refinement_table`, in
  jobs :func:`refinement_chunk` and :func:`join_refinement`; :func:`shared_emulators`);
* ``fit._calibration``: the calibration of the engine's intervals on cohorts of known
  truth (:func:`calibrate_cohort`, :func:`coverage_table`, :func:`calibration_verdict`;
  docs/method.md §4.4);
* ``fit._effects``: the metronome's effect on the per-subject A (:func:`metronome_effect`).

The grid fit of A alone by the simulated method of moments (``fit._table``,
``fit._curve``, ``fit._per_condition``: :func:`simulation_table`, :func:`fit_condition`,
:func:`fit_cohort`, :func:`fit_data`) is no longer the pipeline's fit; it stays as a
cross-check in the benchmarks (§4.5). :func:`paper_model_table` / :func:`fit_paper_model`
fit gamma to the paper's own model figures (9, 10; ``fit._paper_model``), a
data-independent grid fit.

Names are imported from their (private) modules on first use (PEP 562), so
``import gaitfractal.fit`` is cheap.
"""

from __future__ import annotations

from gaitfractal._lazy import exports

#: Module -> the public names it holds (every name of ``__all__``, once).
_HOMES = {
    "._per_condition": (
        "fit_cohort", "fit_condition", "fit_data", "fit_subjects", "objective_curve",
        "simulated_means",
    ),
    "._design": ("DEFAULT_BY", "ConditionData", "data_f0n", "model_base", "split_conditions"),
    "._effects": ("metronome_effect",),
    "._paper_model": ("PAPER_MODEL_LENGTHS", "fit_paper", "fit_paper_model", "paper_model_table"),
    "._results": (
        "CohortFit", "FitResult", "PaperModelFit", "cohort_tables",
    ),
    "._shared": (
        "SharedFit", "condition_emulator", "condition_medians", "first_fit_table",
        "first_shared_fit", "fit_shared", "join_refinement", "read_first_fit",
        "refinement_chunk", "refinement_table",
        "shared_problem", "shared_conditions", "shared_emulators", "shared_n_free",
        "shared_points", "shared_r0", "shared_refinement", "shared_simulated_check",
        "shared_start", "shared_tables",
    ),
    "._table": ("default_A_grid", "refine_grid", "series_statistics", "simulation_table"),
    "._constants": ("DEFAULT_STATS", "FINE_POINTS", "MIN_SEEDS", "SHARED_PARAMS", "STATS"),
    "._curve": ("inflate_interval",),
    "._calibration": (
        "CALIBRATION_PARAMS", "VARIANT_TRUTHS", "calibrate_cohort", "calibration_plan",
        "calibration_stamp",
        "calibration_verdict", "check_stamps", "coverage_table", "variant_params",
    ),
    "._emulator": (
        "Emulator", "check_design", "design_points", "design_simulator", "design_stamp",
        "fit_emulator",
        "read_design", "simulate_design", "stat_vector",
    ),
    "._posterior": (
        "ConditionStats", "Posterior", "Problem", "condition_loglik", "condition_stats",
        "emulator_error", "profile_interval", "sample_posterior",
    ),
    "._predictive": (
        "PREDICTIVE_ALPHA", "cohort_points", "predictive_check", "predictive_points",
        "simulated_checks", "simulated_p_values", "simulated_predictive_check",
    ),
    "._engine": (
        "EngineFit", "engine_conditions",
        "fit_condition_engine", "fit_data_engine", "fit_from_design", "fixed_values",
        "local_design", "local_designs", "refinement_designs",
        "subject_fits",
    ),
    "._engine_tables": ("TABLE_PARAMS", "engine_tables", "fit_tables", "identified",
                        "posterior_draws"),
}

__all__, __getattr__, __dir__ = exports(__name__, _HOMES)
