"""Stage 5 of the data flow: simulation-based fits of the SCPG model, with uncertainty.

West & Scafetta (2003) chose the SCPG parameters by hand and showed one realisation.
This module estimates them by the simulated method of moments (docs/method.md §4):
the summary statistics of the cleaned stride series (Hölder h0 and sigma from the
Gaussian fit of the local-exponent histogram, stride CV, DFA alpha) are matched to those
of simulated series of the same lengths.

Architecture
------------
The expensive step is simulating and analysing series. :func:`simulation_table`
(``fit._table``) does it once per condition: for each A on a grid and each
seed, the statistics of one simulated series. Everything else is arithmetic on that table
(``fit._curve``): :func:`fit_condition` (cohort fit), :func:`fit_subjects`
(one fit per subject), and their bootstrap replicates over subjects and over seeds.
:func:`fit_cohort` runs every condition (coarse grid, local refinement, fits;
``fit._per_condition``). A condition is a group of the observed table's rows
sharing the values of the columns ``by``: the paper's six (pace, metronome) conditions by
default, or any grouping, e.g. ``by=("condition",)`` for named groups or age bands
(``fit._design``: :func:`split_conditions`; without ``pace`` in ``by`` a
group walks at its own pace, so f0n = f0 and r0 = r0n).
:func:`fit_surface_cohort` (``fit._surface``) fits more than A: A with the
chain's correlation range r0n, and optionally the walker's step C, on a product grid
(:func:`surface_table`, common random numbers across every node), interpolated by
tensor-product PCHIP in the log parameters (:class:`Surface`), with the same objective,
weights and bootstraps (:func:`fit_surface`, :func:`fit_surface_subjects`); ``fit_data``
chooses it when ``fit_params`` is "A,r0n" or "A,r0n,C".
:func:`paper_model_table` / :func:`fit_paper_model` fit the paper's own model figures
(9, 10; ``fit._paper_model``);
:func:`fit_shared` is the optional global fit of (gamma, r0n, B, C;
``fit._shared``). Results are frozen objects
(``fit._results``); :func:`metronome_effect` tests the metronome's effect
on the per-subject fits with one difference per subject (``fit._effects``).
The ``fit_data``, ``fit_paper`` and
``fit_shared_data`` functions run them from the settings, as the pipeline does.

Common random numbers (CRN)
---------------------------
A seed fixes the inner-frequency series: :func:`~gaitfractal.model.inner_frequencies` is
drawn once per seed and reused (through
:func:`~gaitfractal.model.simulate_from_frequencies`) for every A. A changes only the
deterministic oscillator, so each seed's statistics are a smooth-ish function of A and
the objective does not jitter between candidate values. The same seed list is used for
every condition and every candidate of the shared parameters, and for every node of a
surface fit's grid: a seed's draws are the same whatever r0n and C, which only filter
the same chain innovations and scale the same walker steps.

Aggregation (the same on both sides)
------------------------------------
* cohort statistic  = mean over subjects of the per-subject statistics;
* simulated statistic = mean over seeds of the per-seed statistics, where the seeds'
  series lengths cycle through the subjects' lengths (seed i gets the length of subject
  i mod n_subjects), so the ensemble has the cohort's mix of lengths.
The simulated means are interpolated in log A by a monotone cubic (PCHIP, exact for
statistics linear in log A) between grid values; they are never extrapolated.

Objective and weights
---------------------
``D(A) = sum_k w_k (obs_k - sim_k(A))^2`` over the chosen statistics k, with
``w_k = 1 / (Var_boot(obs_k) + Var_seeds(k) / n_seeds)``: the bootstrap variance over
subjects of the cohort mean (``n_boot < 2``: its infinite-replicate value
``Var(ddof=0) / n``) plus the variance of the simulated mean over n_seeds seeds (the
between-seed variance of one series, median over the grid; ``sim_noise=False`` drops
this term). Where the bootstrap variance is zero or undefined (one subject) the model's
between-seed variance divided by the number of subjects replaces it, and
``weight_source`` says so. With these weights D is roughly chi-square with
(n_stats - 1) degrees of freedom when the model fits; the statistics are strongly
correlated (h0, alpha and cv all fall with A), so read it as a rough guide.

The minimum is found on a fine grid (:data:`FINE_POINTS` per grid interval) of the
interpolated objective and polished by bounded Brent; a fit at the first or last grid
value is flagged in ``at_boundary``, and its interval is truncated by the grid.

Uncertainty
-----------
Percentile intervals from bootstrap replicates: resampling subjects (observed side),
resampling seeds (simulated side), and both at once (the reported ``A_low, A_high``).
Per-subject fits use a parametric bootstrap (see :func:`fit_subjects`).

Calibration
-----------
:func:`calibration_cohort` draws, processes and fits one synthetic cohort of known truth
as the pipeline would; :func:`coverage`, :func:`estimate_inflation`,
:func:`calibration_table` and :func:`verdict` score the intervals over many cohorts and
estimate the widening factor ``fit_ci_inflation`` (:func:`inflate_interval`;
``fit._calibration`` and ``fit._coverage``; the Markdown is
:mod:`gaitfractal.report.calibration`'s).

The inference engine (docs/method.md §4.3; not yet the pipeline's production fit) fits
every parameter of a model series, (A, gamma, r0, C), by an emulated synthetic
likelihood: a Sobol design of model series (:func:`design_points`,
:func:`simulate_design`), an emulator of their statistics' mean and covariance
(:func:`fit_emulator`), the likelihood of a condition's observed mean
(:func:`condition_loglik`), emcee sampling with diagnostics (:func:`sample_posterior`)
and a predictive check; :func:`fit_condition_engine` runs one condition's whole path
(``fit._emulator``, ``fit._posterior``, ``fit._engine``).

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
        "SharedFit", "condition_emulator", "fit_shared", "shared_conditions", "shared_r0",
        "shared_start", "shared_tables",
    ),
    "._table": ("default_A_grid", "refine_grid", "series_statistics", "simulation_table"),
    "._constants": ("DEFAULT_STATS", "FINE_POINTS", "MIN_SEEDS", "SHARED_PARAMS", "STATS"),
    "._curve": ("inflate_interval",),
    "._calibration": (
        "CALIBRATION_PARAMS", "calibrate_cohort", "calibration_plan", "calibration_stamp",
        "calibration_verdict", "check_stamps", "coverage_table", "variant_params",
    ),
    "._emulator": ("Emulator", "design_points", "fit_emulator", "simulate_design", "stat_vector"),
    "._posterior": (
        "ConditionStats", "Posterior", "Problem", "condition_loglik", "condition_stats",
        "emulator_error", "predictive_check", "sample_posterior",
    ),
    "._engine": (
        "EngineFit", "check_design", "design_stamp", "engine_conditions",
        "fit_condition_engine", "fit_data_engine", "fit_from_design", "fixed_values",
        "local_design", "local_designs", "posterior_draws", "subject_fits",
    ),
    "._engine_tables": ("TABLE_PARAMS", "engine_tables", "fit_tables", "identified"),
    "._coverage": ("wilson_interval",),
}

__all__, __getattr__, __dir__ = exports(__name__, _HOMES)
