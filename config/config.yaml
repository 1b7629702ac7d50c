# gaitfractal configuration. Every key is flat, so any of them can be overridden on the
# command line: snakemake -j2 --config database=gait-maturation-db mirror=/path/to/files
# The schema (workflow/schemas/config.schema.yaml) describes and checks each key.

# --- data source -------------------------------------------------------------------
database: umwdb                 # umwdb (the paper's data), gait-maturation-db, gaitdb,
                                # gaitndd, synthetic, local (your own files: samples, data_dir)
database_version: "1.0.0"       # PhysioNet version directory
physionet_base_url: https://physionet.org/files
mirror: ""                      # local directory laid out as <mirror>/<database>/<version>/
download_timeout: 30            # seconds, per connection and per read
download_retries: 3             # retries per request (connection errors, 5xx, truncation)
download_backoff: 0.5           # backoff factor, seconds (waits 0.5, 1, 2, ...)
download_deadline: 0            # seconds allowed for one file however it trickles; 0 = 10 x timeout
download_retry_after_max: 60    # longest wait a server's Retry-After may impose, seconds

# --- the sample sheet and the design (docs/method.md §1) -------------------------------
samples: ""                     # sample sheet (TSV: record, path, subject, group[, pace, metronome,
                                # format, covariates]); "" = the preset's, written to results/<db>/samples.tsv
data_dir: ""                    # folder the sheet's paths are relative to (database=local only)
band_covariate: ""              # covariate splitting groups into bands; "" = preset's (children: age_years); none
band_edges: ""                  # band edges, e.g. "3,6,9,14"; "" = band_count bands of about equal size
band_count: 3
groups_n_boot: 2000             # bootstrap over subjects of the per-condition summaries
groups_ci: 0.95                 # their interval level
groups_seed: 24                 # their seed
groups_alpha: 0.05              # level at which the headline lists a difference between conditions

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
# one-at-a-time variants of `make sensitivity` (off by default; docs/method.md §6): key=value, ...
sensitivity_variants: "holder_s_lo=1.5,holder_s_lo=3,holder_fit_min=4,holder_fit_max_fraction=0.03125,holder_slope_bound=1,holder_slope_bound=4,holder_bin_width=0.01,holder_bin_width=0.04,holder_coi=2,holder_coi=4,clean_max_sd=2.5,clean_max_sd=4,clean_method=sd,clean_skip_seconds=0,clean_skip_seconds=120"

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
scpg_transient: 250             # cycles dropped at the start
scpg_dt: 0.005                  # RK4 step (s)
# model choices the paper leaves open (docs/method.md §3)
scpg_f0n: 0.9090909090909091    # normal-pace frequency of the r0 law (Hz; the paper's 1/1.1)
scpg_f0n_from_data: false       # true: the fit and fitted ensembles take f0n from the data
scpg_x_init: 0.001              # initial state of the oscillator: x(0) ...
scpg_v_init: 0.0                # ... and x'(0)
scpg_walker_start: middle       # middle | random: the walker's first node
scpg_chain_start: stationary    # stationary | zero: how X_0 of the AR(1) chain is drawn
scpg_C_reading: sd              # sd | fwhm | variance: what the walker's "width C" is
scpg_strides_slow: 2500         # free-walk length (strides) of a simulated series; metronome = half
scpg_strides_normal: 3300
scpg_strides_fast: 3800

# --- chaos check: Lyapunov exponents of the forced oscillator (docs/method.md §3) -------
lyapunov_A: "0.25,0.5,1,2,4,8,16,32"  # driver amplitudes of the grid (at each pace's f0)
lyapunov_mu: "0.5,1,2"          # Van der Pol nonlinearities of the grid
lyapunov_n_init: 8              # independent runs per cell (initial states, frequency series)
lyapunov_duration: 1000         # seconds integrated per run ...
lyapunov_transient: 200         # ... of which the first are discarded
lyapunov_seed: 51917            # seed of the runs' initial states and frequencies
lyapunov_resolution: 0.002      # |exponent| (1/s) below which it counts as zero
lyapunov_memory_after: 100      # cycles after which the initial state's memory is measured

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
reproduction_alpha: 0.05        # joint test per figure: inconsistent when p < alpha
fit_shared: false               # also fit gamma, r0n, B, C across all six conditions (slow, minutes)
fit_shared_n_seeds: 8           # seeds per candidate in the shared-parameter fit
fit_shared_start: ""            # start values overriding scpg_*, e.g. "gamma=0.035,r0n=15,B=80,C=40"
fit_shared_xatol: 0.01          # Nelder-Mead stops when its simplex spans < this in every log parameter
fit_shared_fatol: 0.5           # ... and < this in objective (sum of squared z)
fit_shared_maxfev: 400          # safety cap on objective calls of the shared-parameter fit
fit_shared_restarts: 1          # fresh Nelder-Mead runs from the best point once converged
fit_shared_profile: gamma       # parameters profiled for a 95 % interval (comma-separated; "" none)
fit_shared_profile_points: 6    # profile points on each side of the estimate
fit_shared_profile_span: 0.3    # half-width of the profile grid, in log parameter
fit_shared_profile_refit: true  # re-minimise the other parameters at each point (false: conditional)
fit_shared_profile_maxfev: 20   # Nelder-Mead calls per profile point
# fitting more than A per condition (docs/method.md §4, "Fitting more than A"): the
# simulated method of moments on a product grid A x r0n [x C], common random numbers
fit_params: ""                  # fitted parameters: "A" (the fit above), "A,r0n" or "A,r0n,C";
                                # "" = the design's: A (paces), A,r0n (groups, covariate bands)
fit_r0n_min: 2                  # r0n grid: log-spaced from fit_r0n_min ...
fit_r0n_max: 200                # ... to fit_r0n_max (nodes; the paper's r0n is 25),
fit_r0n_points: 7               # ... this many values
fit_C_min: 5                    # C grid: log-spaced from fit_C_min ...
fit_C_max: 100                  # ... to fit_C_max (nodes; the paper's C is 25),
fit_C_points: 5                 # ... this many values

# --- the estimator on exact fGn of known H (data-independent; docs/method.md §2) -------
check_fgn_H: "0.5,0.65,0.8,0.95"         # Hurst exponents of the fGn series
check_fgn_lengths: "1000,2000,3000,4000" # series lengths N
check_fgn_n: 100                         # series per (H, N)
check_fgn_seed: 2003                     # seed of the series

# --- multifractality check: wavelet leaders, MFDFA, Struzik (docs/method.md §5) -------
mf_wavelet: "db3"  # Daubechies wavelet of the wavelet leaders (pywt name).
mf_gamint: 1.0  # Fractional integration order of the leaders (>= 1 for noise-like series).
mf_j1: 3  # Finest octave of the leader log-cumulant fit.
mf_j2: 8  # Coarsest octave of the fit (lowered to the coarsest with mf_min_leaders leaders).
mf_min_leaders: 6  # Fewest leaders an octave of the fit may have.
mf_n_boot: 200  # Block-bootstrap replicates of the log-cumulants.
mf_ci: 0.95  # Coverage of c2's interval.
mf_q: "-3,-2,-1,1,2,3"  # MFDFA moments q (comma-separated, no 0); delta_h = h(min q) - h(max q).
mf_mfdfa_order: 1  # MFDFA detrending order.
mf_mfdfa_windows: 12  # Number of log-spaced MFDFA windows.
mf_mfdfa_min_window: 16  # Smallest MFDFA window (strides).
mf_mfdfa_max_window_fraction: 0.125  # Largest MFDFA window as a fraction of N.
mf_n_surrogates: 50  # Surrogates per record and kind for c2, delta_h and sigma.
mf_kinds: "fgn,phase,shuffle"  # Comma-separated surrogate kinds of the multifractality check.
mf_seed: 1  # Seed of the multifractality check (combined with the record id).
mf_alpha: 0.05  # Level of the per-record calls and Benjamini-Hochberg false discovery rate.
fit_ci_inflation: 1.24          # widens A_low..A_high in log A about its centre: the factor make calibrate estimated (docs/method.md §4)

# --- calibration of the fit's intervals (make calibrate; docs/method.md §4) -------------
calibration_cohorts: 50         # synthetic cohorts of known truth, each fitted as the data are
calibration_seed: 2025          # seed of the cohorts (keyed by cohort index)
calibration_band_min: 0.9       # acceptable coverage of the nominal 95 % intervals: from ...
calibration_band_max: 0.99      # ... to
