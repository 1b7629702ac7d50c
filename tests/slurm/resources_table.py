"""The rules' measured sizes, from the benchmark files of a run (logs/benchmarks/), and
the resources they suggest: mem_mb = max RSS x 2 rounded up to 100 MB (at least 500),
runtime = max wall time x 3 rounded up to whole minutes (at least 5).

    python tests/slurm/resources_table.py DIR [DIR ...]   # run directories

Each benchmark file is named after its log (logs/<stage>/<name>.log ->
logs/benchmarks/<stage>/<name>.tsv); the rule is read from the Snakemake log of the run
(`snakemake.log` in DIR, or the newest .snakemake/log/*.log).
"""

from __future__ import annotations

import csv
import math
import re
import sys
from collections import defaultdict
from pathlib import Path


def rule_of_benchmarks(run: Path) -> dict[str, str]:
    """benchmark path -> rule, from the job listings of the run's Snakemake log."""
    logs = [run / "snakemake.log"] if (run / "snakemake.log").is_file() else sorted(
        (run / ".snakemake" / "log").glob("*.log"))
    out: dict[str, str] = {}
    for log in logs:
        rule = None
        for line in log.read_text().splitlines():
            m = re.match(r"^(?:local)?(?:rule|checkpoint) (\w+):", line)
            if m:
                rule = m.group(1)
            m = re.match(r"^\s+benchmark: (\S+)", line)
            if m and rule:
                out[m.group(1)] = rule
    return out


def main(argv: list[str]) -> int:
    sizes: dict[str, list[tuple[float, float]]] = defaultdict(list)
    for run in map(Path, argv):
        rules = rule_of_benchmarks(run)
        for path in (run / "logs" / "benchmarks").rglob("*.tsv"):
            rel = str(path.relative_to(run))
            with path.open() as fh:
                row = next(csv.DictReader(fh, delimiter="\t"))
            rss = float(row["max_rss"]) if row["max_rss"] not in ("", "NA", "-") else 0.0
            sizes[rules.get(rel, "?" + rel)].append((float(row["s"]), rss))
    print("rule\tn\tmax_s\tmax_rss_mb\tmem_mb\truntime_min")
    for rule, v in sorted(sizes.items()):
        s = max(x for x, _ in v)
        rss = max(r for _, r in v)
        mem = max(500, math.ceil(2 * rss / 100) * 100)
        runtime = max(5, math.ceil(3 * s / 60))
        print(f"{rule}\t{len(v)}\t{s:.1f}\t{rss:.0f}\t{mem}\t{runtime}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
