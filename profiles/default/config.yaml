# Snakemake reads profiles/default/ beside the Snakefile when no --profile is given.
# The default profile, picked up by plain `snakemake` from the repository: a failed job
# shows its log on the console, so the reason of a failure is seen without opening logs/.
show-failed-logs: true
