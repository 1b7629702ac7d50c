"""Compare the SLURM run of `make test-slurm` with the local run and write its summary.

Reads WORK/local and WORK/slurm (two runs of the demo from the same checkout), the
`scontrol show job -o` listing taken after the SLURM run (slurmctld keeps finished jobs
for MinJobAge, there being no accounting database for sacct), the Snakemake logs and the
rules' benchmark files; writes a Markdown summary (pasted into docs/cluster.md by
`make readme`, block `slurm`). Exits 1 when a table differs.
"""

from __future__ import annotations

import argparse
import csv
import filecmp
import re
import sys
from datetime import datetime
from pathlib import Path

TABLES = ("results/synthetic/tables/*.tsv", "results/model/*.tsv",
          "results/model/calibration/*.tsv")
FIGURES = ("results/synthetic/figures/*", "results/model/figures/*")


def slurm_jobs(listing: Path, after: int) -> list[dict[str, str]]:
    """The jobs of `scontrol show job -o` with an id above ``after`` (this run's)."""
    jobs = []
    for line in listing.read_text().splitlines():
        fields = dict(re.findall(r"(\w+)=(\S*)", line))
        if fields.get("JobId", "").isdigit() and int(fields["JobId"]) > after:
            jobs.append(fields)
    return jobs


def seconds(job: dict[str, str]) -> int:
    start, end = (datetime.fromisoformat(job[k]) for k in ("StartTime", "EndTime"))
    return int((end - start).total_seconds())


def compare(work: Path, patterns: tuple[str, ...]) -> tuple[list[str], list[str]]:
    """Files equal in both runs, and files that differ or exist in one run only."""
    same, differ = [], []
    for pattern in patterns:
        local = {p.relative_to(work / "local") for p in (work / "local").glob(pattern)}
        slurm = {p.relative_to(work / "slurm") for p in (work / "slurm").glob(pattern)}
        for rel in sorted(local | slurm):
            a, b = work / "local" / rel, work / "slurm" / rel
            ok = a.is_file() and b.is_file() and filecmp.cmp(a, b, shallow=False)
            (same if ok else differ).append(str(rel))
    return same, differ


def benchmarks(run: Path) -> list[tuple[str, float]]:
    """(rule directory/file, wall seconds) of every benchmark file of a run."""
    out = []
    for path in sorted((run / "logs" / "benchmarks").rglob("*.tsv")):
        with path.open() as fh:
            row = next(csv.DictReader(fh, delimiter="\t"))
        out.append((str(path.relative_to(run / "logs" / "benchmarks")), float(row["s"])))
    return out


def fmt(s: float) -> str:
    s = round(s)
    return f"{s // 60} min {s % 60:02d} s" if s >= 60 else f"{s} s"


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--work", type=Path, required=True)
    ap.add_argument("--after-job", type=int, default=0)
    ap.add_argument("--local-seconds", type=int, required=True)
    ap.add_argument("--slurm-seconds", type=int, required=True)
    ap.add_argument("--commit", default="unknown")
    ap.add_argument("--out", type=Path, required=True)
    args = ap.parse_args(argv)
    work = args.work

    jobs = slurm_jobs(work / "scontrol-jobs.txt", args.after_job)
    failed = [j for j in jobs if j.get("JobState") != "COMPLETED"]
    durations = sorted((seconds(j), j.get("Comment", j.get("JobName", "?"))) for j in jobs)
    log = (work / "slurm" / "snakemake.log").read_text()
    local_rules = len(re.findall(r"^localrule \w+:", log, flags=re.M))
    groups = re.findall(r"[Gg]roup job (\w+) \(jobs in lexicogr\. order\):", log)
    bench = benchmarks(work / "slurm")
    same_t, differ_t = compare(work, TABLES)
    same_f, differ_f = compare(work, FIGURES)

    lines = [
        f"Measured by `make test-slurm` (checkout {args.commit}; single-node SLURM on this "
        f"machine, {sys_cpus()} CPUs; shared with other work, so times vary):",
        "",
        f"- the demo through `profiles/slurm`: {fmt(args.slurm_seconds)} wall time, against "
        f"{fmt(args.local_seconds)} for `snakemake -j2` on the same machine just before",
        f"- {len(jobs)} SLURM jobs ({len(groups)} of them group jobs: "
        + ", ".join(f"{g} x{groups.count(g)}" for g in sorted(set(groups)))
        + f") for {len(bench)} rule jobs; {local_rules} light rule jobs ran on the "
        "submitting host (localrules)",
    ]
    holder = [j for j in jobs if "holder_subject" in j.get("Comment", j.get("JobName", ""))]
    lines.append(f"- the Hölder stage (`holder_subject`, one job per subject) reached SLURM as "
                 f"{len(holder)} jobs")
    if durations:
        lines.append(
            f"- SLURM job durations: shortest {durations[0][0]} s ({durations[0][1]}), "
            f"median {durations[len(durations) // 2][0]} s, longest {durations[-1][0]} s "
            f"({durations[-1][1]})"
        )
    if failed:
        lines.append(f"- {len(failed)} SLURM job(s) did not complete")
    lines.append(
        f"- tables: {len(same_t)} of {len(same_t) + len(differ_t)} byte-identical to the "
        "local run (`results/synthetic/tables/*.tsv`, `results/model/*.tsv`, "
        "`results/model/calibration/*.tsv`)"
        + (f"; differing: {', '.join(differ_t)}" if differ_t else "")
    )
    lines.append(
        f"- figures: {len(same_f)} of {len(same_f) + len(differ_f)} byte-identical"
        + (f"; differing: {', '.join(differ_f)}" if differ_f else "")
    )
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text("\n".join(lines) + "\n")
    print("\n".join(lines))
    with (work / "slurm-jobs.tsv").open("w") as fh:
        fh.write("job_id\tseconds\tcomment\tstate\n")
        for j in jobs:
            fh.write(f"{j['JobId']}\t{seconds(j)}\t{j.get('Comment', '')}\t{j.get('JobState')}\n")
    spread = len(holder) >= 3  # the per-record stage spreads over nodes
    if not spread:
        print(f"test-slurm: FAILED: the Hölder stage reached SLURM as {len(holder)} jobs",
              file=sys.stderr)
    return 1 if differ_t or failed or not jobs or not same_t or not spread else 0


def sys_cpus() -> int:
    import os

    return os.cpu_count() or 0


if __name__ == "__main__":
    sys.exit(main())
