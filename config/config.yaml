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

# --- records: mapping files to conditions, and cleaning ------------------------------
record_pattern: ""              # regex with named groups subject, pace[, metronome]; "" = database preset
expected_records: 0             # number of records the pattern must match; 0 = database preset
text_header_lines: 0            # header lines to skip in text stride files
wfdb_annotation: str            # extension of WFDB stride annotation files
mapping_check: error            # error | warn: what an inconsistent mapping does
mapping_length_ratio_min: 0.3   # metronome walk / free walk length (strides), lower bound
mapping_length_ratio_max: 0.75  # ... upper bound
min_strides: 100                # a record with fewer raw or kept strides is an error
clean_skip_seconds: 60          # drop strides in the first seconds of a walk
clean_max_sd: 3                 # drop strides farther than this many spreads from the median
clean_method: mad               # mad (1.4826 * median absolute deviation) | sd

# --- figures -----------------------------------------------------------------------
figure_subject: auto            # subject shown in Figures 1-3 and 5; auto = closest to the paper
