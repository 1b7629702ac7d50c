"""Time the pipeline's per-series work in the jobs' environment against the plain one.

Run ``python benchmarks/bench_jobenv.py``. A child process simulates and processes
``POINTS`` design series (the engine's path: simulate, clean, Hölder, DFA) and estimates
the Hölder exponents of ``SURROGATES`` same-length fGn series (a record's surrogates);
it runs alternately with :func:`gaitfractal._jobenv.job_environment` (what the Snakefile
gives every job) and without ``GLIBC_TUNABLES``, ``ROUNDS`` times each, and the fastest
of each is kept. It prints both times, their ratio, whether the two environments' outputs
are byte-identical (they must be: the allocator does not change the arithmetic), and
writes them to results/bench/bench_jobenv.md. It informs, it does not gate (exit 0).
"""

from __future__ import annotations

import hashlib
import json
import os
import subprocess
import sys
import time

from _summary import write_summary

POINTS = 60
SURROGATES = 60
N_STRIDES = 3000
ROUNDS = 3
SEED = 2003


def child() -> None:
    """The measured work; prints its times and a digest of its outputs as JSON."""
    import numpy as np
    import pandas as pd

    from gaitfractal.data import cleaning_for
    from gaitfractal.estimators import fgn_davies_harte, local_holder_exponents
    from gaitfractal.fit import simulate_design
    from gaitfractal.model import SCPGParams
    from gaitfractal.settings import AnalysisSettings, CleaningSettings

    rng = np.random.default_rng(SEED)
    points = pd.DataFrame({
        "A": rng.uniform(0.5, 8.0, POINTS), "gamma": rng.uniform(0.01, 0.05, POINTS),
        "r0": rng.uniform(0.5, 2.0, POINTS), "C": rng.uniform(0.5, 2.0, POINTS),
        "f0": rng.uniform(0.8, 1.1, POINTS), "n_strides": N_STRIDES,
        "seed": np.arange(POINTS)})
    analysis = AnalysisSettings()
    cleaning = cleaning_for("synthetic", CleaningSettings())
    simulate_design(points.iloc[:2], SCPGParams(), analysis=analysis, cleaning=cleaning)
    t0 = time.perf_counter()
    table = simulate_design(points, SCPGParams(), analysis=analysis, cleaning=cleaning)
    t1 = time.perf_counter()
    series = [fgn_davies_harte(N_STRIDES, 0.8, np.random.default_rng(k))
              for k in range(SURROGATES)]
    kwargs = analysis.holder_kwargs(N_STRIDES)
    t2 = time.perf_counter()
    h = [local_holder_exponents(x, **kwargs).h for x in series]
    t3 = time.perf_counter()
    digest = hashlib.sha256(table.to_csv(float_format="%.17g").encode())
    for v in h:
        digest.update(np.ascontiguousarray(v).tobytes())
    print(json.dumps({"design_s": t1 - t0, "holder_s": t3 - t2,
                      "digest": digest.hexdigest()}))


def run(env: dict[str, str]) -> dict:
    out = subprocess.run([sys.executable, __file__, "--child"], env=env, check=True,
                         capture_output=True, text=True)
    return json.loads(out.stdout.strip().splitlines()[-1])


def main(argv: list[str] | None = None) -> int:
    from gaitfractal._jobenv import job_environment

    plain = {k: v for k, v in os.environ.items() if k != "GLIBC_TUNABLES"}
    tuned = {**plain, **job_environment(plain)}
    if tuned == plain:
        print("the jobs' environment adds nothing on this platform: nothing to compare")
        return 0
    runs = {"tuned": [], "plain": []}
    for _ in range(ROUNDS):
        runs["tuned"].append(run(tuned))
        runs["plain"].append(run(plain))
    best = {k: {s: min(r[s] for r in v) for s in ("design_s", "holder_s")}
            for k, v in runs.items()}
    same = len({r["digest"] for v in runs.values() for r in v}) == 1
    per = {k: (1e3 * b["design_s"] / POINTS, 1e3 * b["holder_s"] / SURROGATES)
           for k, b in best.items()}
    ratio = [per["tuned"][i] / per["plain"][i] for i in range(2)]
    print(f"design series ({N_STRIDES} strides): {per['tuned'][0]:.1f} ms tuned, "
          f"{per['plain'][0]:.1f} ms plain, ratio {ratio[0]:.2f}")
    print(f"Hölder of one surrogate: {per['tuned'][1]:.2f} ms tuned, "
          f"{per['plain'][1]:.2f} ms plain, ratio {ratio[1]:.2f}")
    print(f"outputs byte-identical across the {2 * ROUNDS} runs: {same}")
    path = write_summary(
        "bench_jobenv", "Jobs' environment",
        f"glibc's allocator keeping large blocks (`{tuned['GLIBC_TUNABLES']}`) against "
        f"the defaults; fastest of {ROUNDS} child processes each",
        [f"one design series ({N_STRIDES} strides: simulate, clean, Hölder, DFA): "
         f"{per['tuned'][0]:.1f} ms against {per['plain'][0]:.1f} ms "
         f"(ratio {ratio[0]:.2f}, over {POINTS} points)",
         f"Hölder exponents of one {N_STRIDES}-point surrogate: {per['tuned'][1]:.2f} ms "
         f"against {per['plain'][1]:.2f} ms (ratio {ratio[1]:.2f})",
         f"outputs byte-identical in both environments: {'yes' if same else 'NO'}"])
    print(f"summary: {path}")
    return 0


if __name__ == "__main__":
    if sys.argv[1:] == ["--child"]:
        child()
        sys.exit(0)
    sys.exit(main())
