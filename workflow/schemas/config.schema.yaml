$schema: "https://json-schema.org/draft/2020-12/schema"
description: gaitfractal configuration (config/config.yaml); every key is flat.
type: object
additionalProperties: false
properties:
  database:
    type: string
    enum: [umwdb, gait-maturation-db, synthetic]
    default: umwdb
    description: PhysioNet database to analyse; synthetic is the offline stand-in for umwdb.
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
  figure_subject:
    type: string
    default: auto
    description: Subject shown in Figures 1-3 and 5, or auto for the one closest to the paper's single-subject values.
required: [database, database_version, physionet_base_url]
