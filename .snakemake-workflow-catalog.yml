# Metadata for the Snakemake workflow catalog.
usage:
  mandatory-flags:
    desc: >-
      Run from a clone with `make reproduce` (or `make demo` offline); both build the
      hash-pinned virtual environment from environment.lock first. Plain
      `.venv/bin/snakemake -j2` works once it exists. The rules declare no conda
      environments: the supported deployment is that virtual environment.
    flags: ""
  software-stack-deployment:
    conda: false
    singularity: false
    singularity+conda: false
  report: true
