#!/usr/bin/env bash
# make test-slurm: the demo (database=synthetic, fit_shared=true, as `make demo` runs it,
# its shared refinement in fit_shared_jobs chunks) and a small calibration (make calibrate
# with 6 cohorts in 3 jobs) through profiles/slurm on a single-node
# SLURM started by tests/slurm/local-slurm.sh, checked against a local `snakemake -j2` run
# of the same checkout: the tables must be byte-identical (and the figures, which the
# pipeline writes without timestamps). Writes results/timings/slurm.md for `make readme`.
# Skips (exit 0, saying why) where SLURM cannot be installed or started.
set -euo pipefail

REPO=$(cd "$(dirname "$0")/../.." && pwd)
BIN=${BIN:-$REPO/.venv/bin}
WORK=${GAITFRACTAL_TEST_SLURM_DIR:-$REPO/.test-slurm}
JOBS=${JOBS:-2}
SUMMARY=$REPO/results/timings/slurm.md
SLURM_SH=$REPO/tests/slurm/local-slurm.sh

# a `snakemake -n` start of the demo (the fastest of 3, robust to other load), timed before
# SLURM is set up and after it is taken down again: the machine must be left as fast as
# it was found
dry_run_s() {
  rm -rf "$WORK/dry-run" && mkdir -p "$WORK/dry-run" && cp -r "$REPO/config" "$WORK/dry-run/"
  (cd "$WORK/dry-run" && "$BIN/python" -c '
import subprocess, sys, time
times = []
for _ in range(3):
    t0 = time.perf_counter()
    subprocess.run(sys.argv[1:], check=True, capture_output=True)
    times.append(time.perf_counter() - t0)
print(f"{min(times):.1f}")' "$BIN/snakemake" -s "$REPO/Snakefile" -n \
    --config database=synthetic)
}
mkdir -p "$WORK"
before_s=$(dry_run_s)
echo "test-slurm: a snakemake -n start of the demo takes ${before_s} s before SLURM" >&2

rc=0
bash "$SLURM_SH" start || rc=$?
if [ "$rc" -eq 77 ]; then
  echo "test-slurm: SKIPPED (the reason is above); nothing was run" >&2
  exit 0
fi
[ "$rc" -eq 0 ] || exit "$rc"
[ -n "${GAITFRACTAL_KEEP_SLURM:-}" ] || trap 'bash "$SLURM_SH" stop' EXIT

rm -rf "$WORK/local" "$WORK/slurm" "$WORK/profile"
mkdir -p "$WORK/local" "$WORK/slurm" "$WORK/profile"
cp -r "$REPO/config" "$WORK/local/"
cp -r "$REPO/config" "$WORK/slurm/"
# profiles/slurm as a user would edit it: this cluster's partition, and no account (there
# is no accounting here); every other setting is the profile's own.
sed -e "s/EDIT-ME-partition/${GAITFRACTAL_SLURM_PARTITION:-debug}/" \
    -e '/slurm_account/d' "$REPO/profiles/slurm/config.yaml" >"$WORK/profile/config.yaml"
echo "slurm-no-account: true" >>"$WORK/profile/config.yaml"

export PATH="$BIN:$PATH"
commit=$(git -C "$REPO" describe --always --dirty 2>/dev/null || echo unknown)

# the demo's targets and a small calibration (its chunk jobs spread like the records')
CALIBRATION="calibration_cohorts=4 calibration_variant_cohorts=1 calibration_chunk=2"
echo "test-slurm: local reference run ($WORK/local, -j$JOBS)" >&2
t0=$(date +%s)
(cd "$WORK/local" && snakemake -s "$REPO/Snakefile" -j"$JOBS" all calibrate \
  --config database=synthetic fit_shared=true $CALIBRATION >snakemake.log 2>&1) ||
  { tail -40 "$WORK/local/snakemake.log"; exit 1; }
local_s=$(( $(date +%s) - t0 ))

last_job=$(squeue -h --states=all -o %i | sort -n | tail -1)
echo "test-slurm: SLURM run ($WORK/slurm, profiles/slurm; local run took ${local_s} s)" >&2
t0=$(date +%s)
(cd "$WORK/slurm" && snakemake -s "$REPO/Snakefile" --workflow-profile "$WORK/profile" \
  all calibrate --config database=synthetic fit_shared=true $CALIBRATION >snakemake.log 2>&1) ||
  { tail -60 "$WORK/slurm/snakemake.log"; exit 1; }
slurm_s=$(( $(date +%s) - t0 ))
scontrol show job -o >"$WORK/scontrol-jobs.txt"

python "$REPO/tests/slurm/summarize.py" --work "$WORK" --after-job "${last_job:-0}" \
  --local-seconds "$local_s" --slurm-seconds "$slurm_s" --commit "$commit" \
  --out "$SUMMARY"

echo "test-slurm: surrogates_n=1000 on 2 records of the local run, extrapolated" >&2
python "$REPO/tests/slurm/surrogates_estimate.py" --work "$WORK/local" \
  --snakefile "$REPO/Snakefile" --surrogates 1000 --out "$REPO/results/timings/sweep.md"

if [ -z "${GAITFRACTAL_KEEP_SLURM:-}" ]; then
  trap - EXIT
  bash "$SLURM_SH" stop
  after_s=$(dry_run_s)
  {
    echo
    echo "Afterwards the daemons were stopped and the packages the test installed purged: a"
    echo "\`snakemake -n\` start of the demo (fastest of 3) took ${before_s} s before the test and"
    echo "${after_s} s after it."
  } >>"$SUMMARY"
  echo "test-slurm: a snakemake -n start takes ${after_s} s after (${before_s} s before)" >&2
  # slower by more than half and a second: the machine was not restored
  if "$BIN/python" -c "import sys; sys.exit(not $after_s > 1.5 * $before_s + 1)"; then
    echo "test-slurm: FAILED: snakemake starts slower than before the test" >&2
    exit 1
  fi
else
  echo "test-slurm: GAITFRACTAL_KEEP_SLURM is set: the cluster is left running" >&2
fi
