"""Run every benchmark (benchmarks/bench_*.py) in turn: `make bench`.

Each benchmark prints its own timings and the ratio to a reference measured in the
same run, and whether it meets its target, and writes them to results/bench/<name>.md;
this runner sequences them and joins their summaries into results/bench/summary.md (the
``bench`` block of docs/results.md, pasted by ``make readme``).
"""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path

from _summary import load, write_combined


def main() -> int:
    here = Path(__file__).resolve().parent
    names, start = [], load()
    for path in sorted(here.glob("bench_*.py")):
        print(f"=== {path.stem} ===", flush=True)
        spec = importlib.util.spec_from_file_location(path.stem, path)
        module = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(module)
        module.main([])
        names.append(path.stem)
        print(flush=True)
    print(f"summary: {write_combined(names, loads=(start, load()))}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
