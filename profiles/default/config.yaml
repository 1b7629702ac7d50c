# Snakemake reads profiles/default/ beside the Snakefile when no --workflow-profile is given.
# The default profile, picked up by plain `snakemake` from the repository: a failed job
# shows its log on the console, so the reason of a failure is seen without opening logs/.
show-failed-logs: true
# What a rule without its own resources gets (every rule of this workflow declares
# threads, mem_mb and runtime; rules added on other branches may not yet). Locally they
# limit nothing unless --resources is given; profiles/slurm has the cluster's.
default-resources:
  mem_mb: 1000
  runtime: 15
