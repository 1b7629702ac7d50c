# Run the workflow on a SLURM cluster through snakemake-executor-plugin-slurm (pinned in
# environment.lock), from a login node, in place of the default profile:
#   snakemake --workflow-profile profiles/slurm --config database=...
# (--workflow-profile replaces profiles/default/ rather than being merged with it).
# Edit the two EDIT-ME values below (or delete the account line where the cluster has no
# accounts) before the first run. docs/cluster.md has the job sizes.
executor: slurm
# at most this many SLURM jobs queued or running at once
jobs: 50
# the CPUs one group job may use: a group's records run this many at a time inside it
# (its --cpus-per-task); raise it on nodes with more cores
cores: 2
# what a rule without its own resources asks for; every rule of this workflow declares
# threads, mem_mb and runtime (minutes) measured on the demo (workflow/rules/*.smk)
default-resources:
  slurm_partition: "EDIT-ME-partition"
  slurm_account: "EDIT-ME-account"
  mem_mb: 1000
  runtime: 15
# one SLURM job per 6 model conditions (scpg: ensemble + its Hölder analysis) and for all
# the figures together: no job is dominated by start-up (the per-record Hölder jobs are
# in no group: each is a SLURM job of its own, so that the stage spreads over nodes)
group-components:
  scpg: 6
  figures: 40
# the jobs' output files are on a shared file system: wait this long for them to appear
latency-wait: 60
# status queries: squeue, which needs slurmctld to keep finished jobs (MinJobAge of
# several minutes; the plugin falls back to sacct below 3x the first interval); use sacct
# where the cluster has an accounting database
slurm-status-command: squeue
slurm-init-seconds-before-status-checks: 20
max-status-checks-per-second: 1
# a failed job's log (and the SLURM log) on the console, as locally
show-failed-logs: true
rerun-incomplete: true
printshellcmds: false
