# gaitfractal configuration. Every key is flat, so any of them can be overridden on the
# command line: snakemake -j2 --config database=gait-maturation-db mirror=/path/to/files
# The schema (workflow/schemas/config.schema.yaml) describes and checks each key.

# --- data source -------------------------------------------------------------------
database: umwdb                 # umwdb (the paper's data), gait-maturation-db, synthetic
database_version: "1.0.0"       # PhysioNet version directory
physionet_base_url: https://physionet.org/files
mirror: ""                      # local directory laid out as <mirror>/<database>/<version>/
download_timeout: 30            # seconds, per connection and per read
download_retries: 3             # retries per request (connection errors, 5xx, truncation)
download_backoff: 0.5           # backoff factor, seconds (waits 0.5, 1, 2, ...)
download_deadline: 0            # seconds allowed for one file however it trickles; 0 = 10 x timeout
download_retry_after_max: 60    # longest wait a server's Retry-After may impose, seconds

# --- records: mapping files to conditions, and cleaning ------------------------------
record_pattern: ""              # regex with named groups subject, pace[, metronome]; "" = database preset
expected_records: 0             # number of records the pattern must match; 0 = database preset
text_header_lines: 0            # header lines to skip in text stride files
wfdb_annotation: str            # extension of WFDB stride annotation files
mapping_check: error            # error | warn: what an inconsistent mapping does
mapping_length_ratio_min: 0.3   # metronome walk / free walk length (strides), lower bound
mapping_length_ratio_max: 0.75  # ... upper bound
min_strides: 100                # a record with fewer raw or kept strides is an error
time_tolerance: 0.01            # s: two-column files' times must follow their intervals this closely
clean_skip_seconds: 60          # drop strides in the first seconds of a walk
clean_max_sd: 3                 # drop strides farther than this many spreads from the median
clean_method: mad               # mad (1.4826 * median absolute deviation) | sd
recorder_hz: 0                  # Hz at which the recorder timed heel strikes; model series are
                                # quantised to it before cleaning; 0 = database preset (300)

# --- figures -----------------------------------------------------------------------
figure_subject: auto            # subject shown in Figures 1-3 and 5; auto = closest to the paper

# --- local Hölder exponents (Struzik's mean-field estimator; docs/method.md §2) --------
holder_s_lo: 2                  # small scale (samples) at which local exponents are read
holder_voices: 8                # scales per octave
holder_s_max_fraction: 0.0625   # largest scale = N / 16
holder_fit_min: 0               # mean-field fit range start (samples); 0 = s_lo
holder_fit_max_fraction: 0      # mean-field fit range end as a fraction of N; 0 = largest scale
holder_slope_bound: 2           # bound on |d ln|W| / d ln s| between linked maxima
holder_coi: 3                   # cone of influence: drop maxima within coi * s of an end
holder_bin_width: 0.02          # histogram bin of the Gaussian fit
dfa_order: 1                    # DFA cross-check: detrending order
dfa_windows: 16                 # number of log-spaced windows
dfa_min_window: 10              # smallest window (strides)
dfa_max_window_fraction: 0.125  # largest window = N / 8
surrogates_n: 100               # monofractal surrogates per record and kind
surrogates_kinds: "fgn,phase,shuffle"  # fgn (Davies-Harte, H = h0 + 1), phase-randomised, shuffled
surrogates_seed: 1              # seed of the surrogates (combined with the record id)

# --- SCPG model (docs/method.md §3) -----------------------------------------------------
scpg_seed: 2003                 # seed of the model ensembles
scpg_n_seeds: 20                # realisations per condition
scpg_gamma: 0.02                # frequency scale of the AR(1) chain
scpg_r0n: 25                    # correlation range at normal pace
scpg_B: 50                      # r0 = r0n [1 + B (f0 - f0n)^2]
scpg_C: 25                      # SD of the random walker's steps
scpg_mu: 1                      # Van der Pol nonlinearity
scpg_p: 1                       # Van der Pol amplitude
scpg_chain_length: 20000        # nodes of the frequency chain
scpg_boundary: reflect          # reflect | periodic ends of the chain
scpg_standardize: true          # true: Var X = 1; false: literal unit innovations
scpg_transient: 50              # cycles dropped at the start
scpg_dt: 0.005                  # RK4 step (s)
scpg_strides_slow: 2500         # free-walk length (strides) of a simulated series; metronome = half
scpg_strides_normal: 3300
scpg_strides_fast: 3800

# --- synthetic cohort (database=synthetic, make demo) -----------------------------------
synthetic_seed: 20031           # seed of the synthetic cohort
synthetic_subjects: 10          # subjects (each walks the six conditions)
synthetic_jitter_A: 0.15        # SD of the log-normal per-subject factor on A
synthetic_jitter_f0: 0.03       # relative SD of a subject's pace frequency
synthetic_pauses: 3             # pauses (turns, stops) inserted per record, cleaned away later

# --- fit of the model to the data (simulation-based; common random numbers) -----------
fit_seed: 7                     # seed of the fit's simulations and bootstraps
fit_n_seeds: 20                 # simulated series per candidate A (>= 20 recommended)
fit_A_min: 0.25                 # coarse A grid: log-spaced from fit_A_min ...
fit_A_max: 32                   # ... to fit_A_max,
fit_A_per_octave: 2             # ... this many points per octave
fit_refine: 2                   # points added per grid interval next to the coarse fit
fit_stats: "h0,sigma,cv,alpha"  # statistics matched (comma-separated)
fit_sim_noise: true             # add the between-seed variance to the weights
fit_n_boot: 200                 # bootstrap replicates (subjects and seeds)
fit_ci: 0.95                    # interval level
fit_subjects: true              # also fit every subject's A per condition
fit_paper_gammas: "0.005,0.0075,0.01,0.015,0.02,0.03,0.04,0.06"  # gamma grid of the paper-model fit
fit_paper_n_seeds: 20           # seeds per gamma in the paper-model fit
reproduction_k: 2               # reproduced when |reproduced - paper| <= k * uncertainty
fit_shared: false               # also fit gamma, r0n, B, C across all six conditions (slow, minutes)
fit_shared_n_seeds: 8           # seeds per candidate in the shared-parameter fit
fit_shared_maxfev: 40           # Nelder-Mead candidates of the shared-parameter fit
fit_ci_inflation: 1             # factor on the log-A half-width of A_low..A_high (1 = bootstrap's); see make calibrate

# --- calibration of the fit's intervals (make calibrate; docs/method.md §4) -------------
calibration_cohorts: 50         # synthetic cohorts of known truth, each fitted as the data are
calibration_seed: 2025          # seed of the cohorts (keyed by cohort index)
calibration_band_min: 0.9       # acceptable coverage of the nominal 95 % intervals: from ...
calibration_band_max: 0.99      # ... to
