$schema: "https://json-schema.org/draft/2020-12/schema"
description: >
  One row of a sample sheet (config key `samples`; docs/method.md §1): one record, its file
  relative to data_dir, who walked it and in which group. Columns not listed here are
  covariates and are allowed; those listed are checked with the types declared.
type: object
properties:
  record:
    type: string
    pattern: "^[A-Za-z0-9][A-Za-z0-9_.+-]*$"
    description: record id; names the record's outputs (letters, digits, _ . + -)
  path:
    type: string
    minLength: 1
    description: the stride file, relative to data_dir
  subject:
    type: string
    pattern: "^[A-Za-z0-9][A-Za-z0-9_.+-]*$"
    description: who walked; records of one subject are not independent replicates
  group:
    type: string
    minLength: 1
    pattern: "^[^\t\n]*[^\t\n ]$"
    description: free text, e.g. young, PD, age 3-5
  pace:
    type: string
    description: slow, normal or fast (conditions.PACES); empty = the subject's own (normal) pace
  metronome:
    type: boolean
    description: true for a walk keyed to a metronome (empty = false)
  format:
    type: string
    description: the stride file's format (data.formats.FORMATS); empty = detected from the file
  age_years:
    type: ["number", "null"]
    minimum: 0
    maximum: 120
    description: age in years (covariate)
  age_months:
    type: ["number", "null"]
    minimum: 0
    maximum: 1440
    description: age in months (covariate)
  sex:
    type: ["string", "null"]
    description: sex or gender as recorded (covariate)
required: [record, path, subject, group]
additionalProperties: true
