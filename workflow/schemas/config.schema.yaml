$schema: "https://json-schema.org/draft/2020-12/schema"
description: gaitfractal configuration (config/config.yaml); every key is flat.
type: object
additionalProperties: false
properties:
  database:
    type: string
    enum: [umwdb, gait-maturation-db, gaitdb, gaitndd, synthetic, local]
    default: umwdb
    description: PhysioNet database to analyse (umwdb, the paper's; gait-maturation-db, the
      children; gaitdb, young, old and Parkinson's subjects; gaitndd, controls and
      Parkinson's, Huntington's and ALS patients); synthetic is the offline stand-in for
      umwdb; local reads your own stride files through a sample sheet (samples, data_dir).
  database_version:
    type: string
    pattern: "^[0-9]+\\.[0-9]+\\.[0-9]+$"
    default: "1.0.0"
    description: PhysioNet version directory of the database.
  physionet_base_url:
    type: string
    pattern: "^https?://"
    default: https://physionet.org/files
    description: Root URL under which <database>/<version>/ lives.
  mirror:
    type: string
    default: ""
    description: Local directory laid out as <mirror>/<database>/<version>/; empty to use HTTP.
  download_timeout:
    type: number
    exclusiveMinimum: 0
    default: 30
    description: Seconds allowed per connection and per read.
  download_retries:
    type: integer
    minimum: 0
    maximum: 10
    default: 3
    description: Retries per request (connection errors, HTTP 429/5xx, truncated bodies).
  download_backoff:
    type: number
    minimum: 0
    default: 0.5
    description: Backoff factor in seconds between retries (doubling).
  download_deadline:
    type: number
    minimum: 0
    default: 0
    description: Seconds allowed for the whole transfer of one file, however steadily a server trickles it; 0 for 10 times download_timeout.
  download_retry_after_max:
    type: number
    minimum: 0
    default: 60
    description: Longest wait in seconds that a server's Retry-After header may impose before a retry (longer requests are capped, and logged).
  samples:
    type: string
    default: ""
    description: Sample sheet (tab-separated; record, path, subject, group[, pace, metronome, format, covariates]; docs/method.md §1); empty for the database preset's own, written to results/<database>/samples.tsv.
  data_dir:
    type: string
    default: ""
    description: Folder the sample sheet's paths are relative to; only with database=local.
  band_covariate:
    type: string
    default: ""
    description: Numeric covariate of the sheet that splits each group into bands (conditions); empty for the preset's (age_years for gait-maturation-db), none for no bands.
  band_edges:
    type: [string, number]
    default: ""
    description: Comma-separated band edges of band_covariate, e.g. "3,6,9,14"; empty for band_count bands of about equal size.
  band_count:
    type: integer
    minimum: 1
    default: 3
    description: Number of covariate bands when band_edges is empty.
  groups_n_boot:
    type: integer
    minimum: 2
    default: 2000
    description: Bootstrap replicates over subjects of the per-condition summaries and comparisons.
  groups_ci:
    type: number
    exclusiveMinimum: 0
    exclusiveMaximum: 1
    default: 0.95
    description: Level of the per-condition and comparison intervals.
  groups_seed:
    type: integer
    minimum: 0
    default: 24
    description: Seed of the bootstrap over subjects of the per-condition summaries.
  groups_alpha:
    type: number
    exclusiveMinimum: 0
    exclusiveMaximum: 1
    default: 0.05
    description: Level at which a difference between conditions is listed in the headline.
  record_pattern:
    type: string
    default: ""
    description: Regex with named groups subject, pace and optionally metronome, searched in each file name; empty for the database preset.
  expected_records:
    type: integer
    minimum: 0
    default: 0
    description: Number of records the pattern must match; 0 for the database preset.
  text_header_lines:
    type: integer
    minimum: 0
    default: 0
    description: Header lines to skip in text stride files.
  wfdb_annotation:
    type: string
    pattern: "^[A-Za-z0-9_]+$"
    default: str
    description: Extension of WFDB stride annotation files.
  mapping_check:
    type: string
    enum: [error, warn]
    default: error
    description: Whether a mapping that disagrees with the content stops the run or is only reported.
  mapping_length_ratio_min:
    type: number
    exclusiveMinimum: 0
    default: 0.3
    description: Lowest accepted ratio of metronome to free walk length (strides).
  mapping_length_ratio_max:
    type: number
    exclusiveMinimum: 0
    default: 0.75
    description: Highest accepted ratio of metronome to free walk length (strides).
  min_strides:
    type: integer
    minimum: 1
    default: 100
    description: A record with fewer raw, or kept, strides is an error.
  time_tolerance:
    type: number
    exclusiveMinimum: 0
    default: 0.01
    description: Seconds by which a two-column file's heel-strike times may differ from the running sum of its intervals before the file is refused (PhysioNet's files agree to 1e-4 s).
  clean_skip_seconds:
    type: number
    minimum: 0
    default: 60
    description: Strides ending in the first this many seconds of a walk are dropped.
  clean_max_sd:
    type: number
    exclusiveMinimum: 0
    default: 3
    description: Strides farther than this many spreads from the median are dropped.
  clean_method:
    type: string
    enum: [mad, sd]
    default: mad
    description: Spread used by the outlier rule, scaled MAD (robust) or standard deviation.
  recorder_hz:
    type: number
    minimum: 0
    default: 0
    description: Sampling rate (Hz) of the recorder that timed the heel strikes; simulated
      series are quantised to it before they are cleaned and analysed, as the records were
      (docs/method.md §1); 0 takes the database preset (300 Hz for PhysioNet's and the
      synthetic databases).
  figure_subject:
    type: string
    default: auto
    description: Subject shown in Figures 1-3 and 5, or auto for the one closest to the paper's single-subject values.
  holder_s_lo:
    type: number
    minimum: 1
    default: 2
    description: Small scale (samples) at which local exponents are read.
  holder_voices:
    type: integer
    minimum: 1
    maximum: 64
    default: 8
    description: Scales per octave.
  holder_s_max_fraction:
    type: number
    exclusiveMinimum: 0
    maximum: 0.5
    default: 0.0625
    description: Largest scale as a fraction of the series length.
  holder_fit_min:
    type: number
    minimum: 0
    default: 0
    description: Start of the mean-field fit range in samples; 0 for s_lo.
  holder_fit_max_fraction:
    type: number
    minimum: 0
    maximum: 0.5
    default: 0
    description: End of the mean-field fit range as a fraction of the length; 0 for the largest scale.
  holder_slope_bound:
    type: number
    exclusiveMinimum: 0
    default: 2
    description: Bound on |d ln|W| / d ln s| between linked maxima.
  holder_coi:
    type: number
    minimum: 0
    default: 3
    description: Cone-of-influence factor.
  holder_bin_width:
    type: number
    exclusiveMinimum: 0
    maximum: 0.5
    default: 0.02
    description: Histogram bin width of the Gaussian fit.
  dfa_order:
    type: integer
    minimum: 1
    maximum: 3
    default: 1
    description: DFA detrending order.
  dfa_windows:
    type: integer
    minimum: 4
    default: 16
    description: Number of log-spaced DFA windows.
  dfa_min_window:
    type: integer
    minimum: 4
    default: 10
    description: Smallest DFA window (strides).
  dfa_max_window_fraction:
    type: number
    exclusiveMinimum: 0
    maximum: 0.25
    default: 0.125
    description: Largest DFA window as a fraction of the length.
  surrogates_n:
    type: integer
    minimum: 2
    default: 100
    description: Monofractal surrogates per record and kind.
  surrogates_kinds:
    type: string
    pattern: "^(fgn|phase|shuffle)(,(fgn|phase|shuffle))*$"
    default: "fgn,phase,shuffle"
    description: Comma-separated surrogate kinds.
  surrogates_seed:
    type: integer
    minimum: 0
    default: 1
    description: Seed of the surrogates (combined with the record id).
  sensitivity_variants:
    type: string
    default: "holder_s_lo=1.5,holder_s_lo=3,holder_fit_min=4,holder_fit_max_fraction=0.03125,holder_slope_bound=1,holder_slope_bound=4,holder_bin_width=0.01,holder_bin_width=0.04,holder_coi=2,holder_coi=4,clean_max_sd=2.5,clean_max_sd=4,clean_method=sd,clean_skip_seconds=0,clean_skip_seconds=120"
    description: "Variants of the sensitivity target (make sensitivity), comma-separated key=value items, each changing one holder_*, clean_* or recorder_hz key from the run's value; empty for none."
  scpg_seed:
    type: integer
    minimum: 0
    default: 2003
    description: Seed of the model ensembles.
  scpg_n_seeds:
    type: integer
    minimum: 1
    default: 20
    description: Realisations per condition.
  scpg_gamma:
    type: number
    minimum: 0
    default: 0.02
    description: Frequency scale gamma of the AR(1) chain (Hz).
  scpg_r0n:
    type: number
    exclusiveMinimum: 0
    default: 25
    description: Correlation range r0 at normal pace.
  scpg_B:
    type: number
    minimum: 0
    default: 50
    description: Pace dependence B of the correlation range.
  scpg_C:
    type: number
    exclusiveMinimum: 0
    default: 25
    description: SD of the random walker's steps.
  scpg_mu:
    type: number
    minimum: 0
    default: 1
    description: Van der Pol nonlinearity mu.
  scpg_p:
    type: number
    exclusiveMinimum: 0
    default: 1
    description: Van der Pol amplitude p.
  scpg_chain_length:
    type: integer
    minimum: 2
    default: 20000
    description: Nodes of the frequency chain.
  scpg_boundary:
    type: string
    enum: [reflect, periodic]
    default: "reflect"
    description: Ends of the chain.
  scpg_standardize:
    type: boolean
    default: true
    description: Standardised AR(1) chain (Var X = 1) or the literal unit-innovation reading.
  scpg_transient:
    type: integer
    minimum: 0
    default: 250
    description: Cycles dropped at the start of a simulation, so that the oscillator forgets its
      initial state (about 5 e-folding times at the normal free setting, docs/method.md §3).
  scpg_dt:
    type: number
    exclusiveMinimum: 0
    maximum: 0.02
    default: 0.005
    description: RK4 step (s).
  scpg_f0n:
    type: number
    exclusiveMinimum: 0
    default: 0.9090909090909091
    description: Normal-pace frequency f0n (Hz) of r0 = r0n [1 + B (f0 - f0n)^2]; the
      paper's 1/1.1 Hz (docs/method.md §3).
  scpg_f0n_from_data:
    type: boolean
    default: false
    description: The fit and the fitted ensembles take f0n from the data (1 / mean stride
      of the normal free walks) instead of scpg_f0n.
  scpg_x_init:
    type: number
    default: 0.001
    description: Initial position x(0) of the Van der Pol oscillator (the paper gives none).
  scpg_v_init:
    type: number
    default: 0.0
    description: Initial velocity x'(0) of the Van der Pol oscillator.
  scpg_walker_start:
    type: string
    enum: [middle, random]
    default: middle
    description: First node of the random walker, mid-chain or drawn uniformly.
  scpg_chain_start:
    type: string
    enum: [stationary, zero]
    default: stationary
    description: X_0 of the AR(1) chain, from its stationary distribution or 0.
  scpg_C_reading:
    type: string
    enum: [sd, fwhm, variance]
    default: sd
    description: What the paper's "Gaussian distribution of width C" of the walker's steps
      is, its standard deviation, full width at half maximum or variance.
  scpg_strides_slow:
    type: integer
    minimum: 200
    default: 2500
    description: Free-walk length (strides) of a simulated slow series; metronome is half.
  scpg_strides_normal:
    type: integer
    minimum: 200
    default: 3300
    description: Free-walk length of a simulated normal series.
  scpg_strides_fast:
    type: integer
    minimum: 200
    default: 3800
    description: Free-walk length of a simulated fast series.
  lyapunov_A:
    type: [string, number]
    pattern: "^[0-9.]+(,[0-9.]+)*$"
    default: "0.25,0.5,1,2,4,8,16,32"
    description: Driver amplitudes A of the Lyapunov-exponent grid (comma-separated, >= 0), at each pace's f0.
  lyapunov_mu:
    type: [string, number]
    pattern: "^[0-9.]+(,[0-9.]+)*$"
    default: "0.5,1,2"
    description: Van der Pol nonlinearities mu of the Lyapunov-exponent grid (comma-separated, >= 0).
  lyapunov_n_init:
    type: integer
    minimum: 2
    default: 8
    description: Independent runs per grid cell (initial states; with stochastic forcing also frequency series); the uncertainty is over these.
  lyapunov_duration:
    type: number
    exclusiveMinimum: 0
    default: 1000
    description: Seconds integrated per Lyapunov run, transient included.
  lyapunov_transient:
    type: number
    minimum: 0
    default: 200
    description: Seconds discarded at the start of each Lyapunov run; must be below lyapunov_duration.
  lyapunov_seed:
    type: integer
    minimum: 0
    default: 51917
    description: Seed of the Lyapunov runs' initial states and inner frequencies (seed stream "lyapunov").
  lyapunov_resolution:
    type: number
    minimum: 0
    default: 0.002
    description: Largest exponents within this distance of 0 (1/s) count as zero (a neutral direction's finite-time exponent decays only as 1/duration).
  lyapunov_memory_after:
    type: integer
    minimum: 0
    default: 100
    description: Cycles after which the memory of the initial state (mean |difference| of strides from two starts) is measured.
  synthetic_seed:
    type: integer
    minimum: 0
    default: 20031
    description: Seed of the synthetic cohort.
  synthetic_subjects:
    type: integer
    minimum: 1
    maximum: 99
    default: 10
    description: Subjects of the synthetic cohort.
  synthetic_jitter_A:
    type: number
    minimum: 0
    default: 0.15
    description: SD of the log-normal per-subject factor on A.
  synthetic_jitter_f0:
    type: number
    minimum: 0
    maximum: 0.2
    default: 0.03
    description: Relative SD of a subject's pace frequency.
  synthetic_pauses:
    type: integer
    minimum: 0
    default: 3
    description: Pauses inserted per synthetic record.
  fit_seed:
    type: integer
    minimum: 0
    default: 7
    description: Seed of the fit's simulations and bootstraps.
  fit_n_seeds:
    type: integer
    minimum: 2
    default: 20
    description: Simulated series per candidate A.
  fit_A_min:
    type: number
    exclusiveMinimum: 0
    default: 0.25
    description: Lowest A of the coarse grid.
  fit_A_max:
    type: number
    exclusiveMinimum: 0
    default: 32
    description: Highest A of the coarse grid.
  fit_A_per_octave:
    type: integer
    minimum: 1
    default: 2
    description: Grid points per octave of A.
  fit_refine:
    type: integer
    minimum: 0
    default: 2
    description: Points added per grid interval next to the coarse fit.
  fit_stats:
    type: string
    pattern: "^(h0|sigma|cv|alpha)(,(h0|sigma|cv|alpha))*$"
    default: "h0,sigma,cv,alpha"
    description: Statistics matched, comma-separated.
  fit_sim_noise:
    type: boolean
    default: true
    description: Add the between-seed variance of the simulated means to the weights.
  fit_n_boot:
    type: integer
    minimum: 10
    default: 200
    description: Bootstrap replicates.
  fit_ci:
    type: number
    exclusiveMinimum: 0
    exclusiveMaximum: 1
    default: 0.95
    description: Interval level.
  fit_subjects:
    type: boolean
    default: true
    description: Also fit each subject's A per condition.
  fit_paper_gammas:
    type: string
    pattern: "^[0-9.]+(,[0-9.]+)*$"
    default: "0.005,0.0075,0.01,0.015,0.02,0.03,0.04,0.06"
    description: Gamma grid of the paper-model fit.
  fit_paper_n_seeds:
    type: integer
    minimum: 2
    default: 20
    description: Seeds per gamma in the paper-model fit.
  reproduction_k:
    type: number
    exclusiveMinimum: 0
    default: 2
    description: A published value counts as reproduced when within k uncertainties.
  reproduction_alpha:
    type: number
    exclusiveMinimum: 0
    exclusiveMaximum: 1
    default: 0.05
    description: Level of the joint test of each figure's numbers (docs/method.md §7); a
      figure whose numbers give p below it is called inconsistent with the paper.
  fit_shared:
    type: boolean
    default: false
    description: Also fit the shared parameters gamma, r0n, B and C across all six conditions (slow).
  fit_shared_n_seeds:
    type: integer
    minimum: 2
    default: 8
    description: Seeds per candidate in the shared-parameter fit.
  fit_shared_start:
    type: string
    pattern: "^((gamma|r0n|B|C)=[0-9.eE+-]+(,(gamma|r0n|B|C)=[0-9.eE+-]+)*)?$"
    default: ""
    description: Start values of the shared-parameter fit overriding scpg_*, e.g. gamma=0.035,r0n=15,B=80,C=40.
  fit_shared_xatol:
    type: number
    exclusiveMinimum: 0
    default: 0.01
    description: The shared-parameter fit converges when every simplex vertex is within this of the best one in every log parameter...
  fit_shared_fatol:
    type: number
    exclusiveMinimum: 0
    default: 0.5
    description: ... and within this in objective (sum of squared z-scores).
  fit_shared_maxfev:
    type: integer
    minimum: 1
    default: 400
    description: Safety cap on objective calls of the shared-parameter fit, restarts included (reaching it means not converged).
  fit_shared_restarts:
    type: integer
    minimum: 0
    default: 1
    description: Fresh Nelder-Mead runs from the best point after convergence (the objective is jagged at small scales).
  fit_shared_profile:
    type: string
    pattern: "^((gamma|r0n|B|C)(,(gamma|r0n|B|C))*)?$"
    default: "gamma"
    description: Fitted shared parameters profiled for a 95 % likelihood-ratio interval (comma-separated; empty for none).
  fit_shared_profile_points:
    type: integer
    minimum: 1
    default: 6
    description: Profile points on each side of the estimate (a side stops at the first point above the 3.84 rise).
  fit_shared_profile_span:
    type: number
    exclusiveMinimum: 0
    default: 0.3
    description: Half-width of the profile grid in log parameter.
  fit_shared_profile_refit:
    type: boolean
    default: true
    description: Re-minimise the other fitted parameters at each profile point (false gives a cheaper conditional interval).
  fit_shared_profile_maxfev:
    type: integer
    minimum: 1
    default: 20
    description: Nelder-Mead calls allowed per profile point.
  fit_params:
    type: string
    enum: ["", "A", "A,r0n", "A,r0n,C"]
    default: ""
    description: Parameters fitted per condition; "" is the design's default (A for the paper's pace design, A,r0n for groups and covariate bands); "A" is the one-dimensional fit of A, "A,r0n" and "A,r0n,C" fit them jointly on a product grid (docs/method.md §4, Fitting more than A).
  fit_r0n_min:
    type: number
    exclusiveMinimum: 0
    default: 2
    description: Lowest r0n (nodes) of the grid of the multi-parameter fit.
  fit_r0n_max:
    type: number
    exclusiveMinimum: 0
    default: 200
    description: Highest r0n (nodes) of the grid of the multi-parameter fit.
  fit_r0n_points:
    type: integer
    minimum: 2
    default: 7
    description: Log-spaced r0n values of the grid, fit_r0n_min to fit_r0n_max.
  fit_C_min:
    type: number
    exclusiveMinimum: 0
    default: 5
    description: Lowest walker step C (nodes) of the grid of the three-parameter fit.
  fit_C_max:
    type: number
    exclusiveMinimum: 0
    default: 100
    description: Highest walker step C (nodes) of the grid of the three-parameter fit.
  fit_C_points:
    type: integer
    minimum: 2
    default: 5
    description: Log-spaced C values of the grid, fit_C_min to fit_C_max.
  check_fgn_H:
    type: [string, number]
    pattern: "^0?[.][0-9]+(,0?[.][0-9]+)*$"
    default: "0.5,0.65,0.8,0.95"
    description: Hurst exponents (comma-separated, each 0 < H < 1) of the exact fGn series on which the estimator check runs the Hölder and DFA estimators.
  check_fgn_lengths:
    type: [string, integer]
    pattern: "^[0-9]+(,[0-9]+)*$"
    default: "1000,2000,3000,4000"
    description: Series lengths N (comma-separated, each >= 256) of the estimator check.
  check_fgn_n:
    type: integer
    minimum: 2
    default: 100
    description: Exact fGn series per (H, N) in the estimator check.
  check_fgn_seed:
    type: integer
    minimum: 0
    default: 2003
    description: Seed of the estimator check's fGn series.
  mf_wavelet:
    type: string
    default: "db3"
    description: Daubechies wavelet of the wavelet leaders (pywt name).
  mf_gamint:
    type: number
    default: 1.0
    description: Fractional integration order of the leaders (>= 1 for noise-like series).
  mf_j1:
    type: integer
    minimum: 1
    default: 3
    description: Finest octave of the leader log-cumulant fit.
  mf_j2:
    type: integer
    minimum: 1
    default: 8
    description: Coarsest octave of the fit (lowered to the coarsest with mf_min_leaders leaders).
  mf_min_leaders:
    type: integer
    minimum: 1
    default: 6
    description: Fewest leaders an octave of the fit may have.
  mf_n_boot:
    type: integer
    minimum: 1
    default: 200
    description: Block-bootstrap replicates of the log-cumulants.
  mf_ci:
    type: number
    exclusiveMinimum: 0
    exclusiveMaximum: 1
    default: 0.95
    description: Coverage of c2's interval.
  mf_q:
    type: string
    default: "-3,-2,-1,1,2,3"
    description: MFDFA moments q (comma-separated, no 0); delta_h = h(min q) - h(max q).
  mf_mfdfa_order:
    type: integer
    minimum: 1
    default: 1
    description: MFDFA detrending order.
  mf_mfdfa_windows:
    type: integer
    minimum: 1
    default: 12
    description: Number of log-spaced MFDFA windows.
  mf_mfdfa_min_window:
    type: integer
    minimum: 1
    default: 16
    description: Smallest MFDFA window (strides).
  mf_mfdfa_max_window_fraction:
    type: number
    default: 0.125
    description: Largest MFDFA window as a fraction of N.
  mf_n_surrogates:
    type: integer
    minimum: 1
    default: 50
    description: Surrogates per record and kind for c2, delta_h and sigma.
  mf_kinds:
    type: string
    pattern: "^(fgn|phase|shuffle)(,(fgn|phase|shuffle))*$"
    default: "fgn,phase,shuffle"
    description: Comma-separated surrogate kinds of the multifractality check.
  mf_seed:
    type: integer
    minimum: 0
    default: 1
    description: Seed of the multifractality check (combined with the record id).
  mf_alpha:
    type: number
    exclusiveMinimum: 0
    exclusiveMaximum: 1
    default: 0.05
    description: Level of the per-record calls and Benjamini-Hochberg false discovery rate.
  fit_ci_inflation:
    type: number
    exclusiveMinimum: 0
    default: 1.24
    description: Factor on the log-A half-width of the fit's intervals (A_low, A_high), about their centre in log A; 1 = the bootstrap's percentile intervals. Set to the value make calibrate estimates (docs/method.md §4).
  calibration_cohorts:
    type: integer
    minimum: 1
    default: 50
    description: Synthetic cohorts of known truth fitted by make calibrate (one job each; >= 50 for a coverage to the nearest few per cent).
  calibration_seed:
    type: integer
    minimum: 0
    default: 2025
    description: Seed of the calibration cohorts (truth, series, pauses, and each cohort's fit seeds), keyed by the cohort index.
  calibration_band_min:
    type: number
    exclusiveMinimum: 0
    maximum: 1
    default: 0.9
    description: Lowest acceptable coverage of the nominal fit_ci intervals in the calibration.
  calibration_band_max:
    type: number
    exclusiveMinimum: 0
    maximum: 1
    default: 0.99
    description: Highest acceptable coverage of the nominal fit_ci intervals in the calibration.
required: [database, database_version, physionet_base_url]
