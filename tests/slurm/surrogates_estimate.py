"""How long surrogates_n=N takes on the demo's umwdb-sized cohort: measured on a few
records, extrapolated to all of them (part of `make test-slurm`).

In WORK (a directory where the demo has run), reruns holder_subject (one job per subject)
for the subjects with the fewest and the most kept strides with surrogates_n=N, side by
side (-j2, as a local run has them), reads each job's benchmark file, fits seconds =
a * strides through the origin and sums it over every record of records.tsv. Writes a
Markdown note (docs/cluster.md block `sweep`).
"""

from __future__ import annotations

import argparse
import csv
import subprocess
import sys
from pathlib import Path


def read_tsv(path: Path) -> list[dict[str, str]]:
    with path.open() as fh:
        return list(csv.DictReader(fh, delimiter="\t"))


def fmt(s: float) -> str:
    if s >= 3600:
        return f"{s / 3600:.1f} h"
    return f"{s / 60:.0f} min" if s >= 60 else f"{s:.0f} s"


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--work", type=Path, required=True)
    ap.add_argument("--snakefile", type=Path, required=True)
    ap.add_argument("--surrogates", type=int, default=1000)
    ap.add_argument("--database", default="synthetic")
    ap.add_argument("--out", type=Path, required=True)
    args = ap.parse_args(argv)
    db = args.database
    records = read_tsv(args.work / f"results/{db}/tables/records.tsv")
    strides: dict[str, int] = {}
    for r in records:
        strides[r["subject"]] = strides.get(r["subject"], 0) + int(r["n_kept"])
    subjects = sorted(strides, key=strides.get)
    picked = [subjects[0], subjects[-1]]
    targets = [f"results/{db}/holder/summary/{s}.tsv" for s in picked]
    cmd = [str(Path(sys.executable).with_name("snakemake")), "-s", str(args.snakefile),
           "-j2", "--force", *targets, "--config", f"database={db}",
           f"surrogates_n={args.surrogates}"]
    subprocess.run(cmd, cwd=args.work, check=True, capture_output=True, text=True)
    measured = []
    for subject in picked:
        bench = args.work / f"logs/benchmarks/holder/{db}-{subject}.tsv"
        measured.append((strides[subject], float(read_tsv(bench)[0]["s"]), subject))
    # seconds per kept stride, least squares through the origin
    a = sum(n * s for n, s, _ in measured) / sum(n * n for n, _, _ in measured)
    total = a * sum(strides.values())
    longest = a * strides[subjects[-1]]
    n_kept = sorted(int(r["n_kept"]) for r in records)
    lines = [
        f"`surrogates_n={args.surrogates}` (default 100) on the demo's umwdb-sized cohort "
        f"({len(records)} records of {n_kept[0]}-{n_kept[-1]} kept strides, "
        f"{len(subjects)} subjects), measured by `make test-slurm` on {len(picked)} "
        "subjects' jobs and extrapolated linearly in strides:",
        "",
        "- measured, the two jobs side by side on 2 cores: "
        + "; ".join(f"subject {subj} ({n} strides) {s:.0f} s" for n, s, subj in measured),
        f"- extrapolated: {fmt(total)} of job time for the {len(records)} records, so about "
        f"{fmt(total / 2)} of wall time on 2 cores (the holder stage alone; the rest of the "
        "demo does not depend on surrogates_n)",
        f"- on a cluster: one SLURM job per subject (the Hölder jobs are in no group), "
        f"{len(subjects)} jobs of up to {fmt(longest)} each, all at once if the queue "
        "allows",
    ]
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text("\n".join(lines) + "\n")
    print("\n".join(lines))
    return 0


if __name__ == "__main__":
    sys.exit(main())
