"""Speed and accuracy benchmark of the SCPG model (gaitfractal.model).

Times one hour of simulated gait (3000 strides, normal pace, A = 1, plus the
transient) with the numba RK4 kernel, as the median of several runs after
compilation, and in the same run the adaptive scipy reference
(:func:`gaitfractal.model.reference_stride_intervals`, DOP853 with event
location) on a shorter series, scaled per stride. Prints the time per 3000
strides against the target, PASS/FAIL, the speed ratio and the maximum stride
difference between the two on the shorter series, and writes them to
results/bench/bench_scpg.md (for the ``bench`` block of docs/results.md).

It also times :func:`gaitfractal.model.simulate_batch` (series side by side in 2, 3 and
4 lanes) against the same series one at a time, and checks that they are byte-identical.

Run: ``.venv/bin/python benchmarks/bench_scpg.py`` (about 20 s). Exit code 0.
"""

from __future__ import annotations

import time

import numpy as np
from _summary import write_summary

from gaitfractal.model import (
    LANES,
    inner_frequencies,
    paper_params,
    reference_stride_intervals,
    simulate,
    simulate_batch,
    simulate_from_frequencies,
    vdp_stride_intervals,
)

N_STRIDES = 3000
N_REF = 100
REPEATS = 15
TARGET_S = 0.020
SEED = 20030517
BATCH = 12  # series of the batch timing (the three paces, free and paced, A 1 to 8)
BATCH_REPEATS = 3


def _median_time(func, repeats: int) -> float:
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        func()
        times.append(time.perf_counter() - t0)
    return float(np.median(times))


def main(argv: list[str] | None = None) -> int:
    params = paper_params("normal", False)
    n_total = N_STRIDES + params.transient
    freqs = inner_frequencies(params, n_total, np.random.default_rng(SEED))

    simulate(params, 10, 0)  # compile (or load the numba cache) outside the timing
    minutes = float(np.sum(simulate(params, N_STRIDES, SEED))) / 60  # simulated gait

    t_full = _median_time(lambda: simulate(params, N_STRIDES, SEED), REPEATS)
    t_ode = _median_time(lambda: simulate_from_frequencies(freqs, params), REPEATS)

    # many series side by side against the same series one at a time
    grid = [paper_params(pace, m) for pace in ("slow", "normal", "fast") for m in (False, True)]
    batch_params = [grid[k % len(grid)] for k in range(BATCH)]
    batch_freqs = [inner_frequencies(q, n_total, np.random.default_rng(SEED + k))
                   for k, q in enumerate(batch_params)]
    pairs = list(zip(batch_freqs, batch_params, strict=True))
    t_one = _median_time(lambda: [simulate_from_frequencies(f, q) for f, q in pairs],
                         BATCH_REPEATS)
    lane_times = {k: _median_time(lambda k=k: simulate_batch(batch_freqs, batch_params, lanes=k),
                                  BATCH_REPEATS) for k in (2, 3, 4)}
    same = all(a.tobytes() == b.tobytes() for a, b in zip(
        simulate_batch(batch_freqs, batch_params),
        [simulate_from_frequencies(f, q) for f, q in pairs], strict=True))
    lanes_text = ", ".join(f"{k} lanes {t_one / t:.2f}x" for k, t in lane_times.items())

    short = freqs[:N_REF]
    t0 = time.perf_counter()
    ref = reference_stride_intervals(short, params.f0, params.A, mu=params.mu, p=params.p)
    t_ref = (time.perf_counter() - t0) / N_REF * n_total
    fast = vdp_stride_intervals(short, params.f0, params.A, mu=params.mu, p=params.p,
                                dt=params.dt)
    max_dt = float(np.max(np.abs(fast - ref)))

    verdict = "PASS" if t_full <= TARGET_S else "FAIL"
    print(f"SCPG benchmark: normal pace, A={params.A:g}, dt={params.dt:g} s, "
          f"{N_STRIDES} strides + {params.transient} transient, median of {REPEATS} runs")
    print(f"  simulate (chain + walker + RK4): {t_full * 1e3:8.2f} ms per {N_STRIDES} strides "
          f"(target <= {TARGET_S * 1e3:.0f} ms) {verdict}")
    print(f"  RK4 integration only           : {t_ode * 1e3:8.2f} ms per {N_STRIDES} strides")
    print(f"  scipy DOP853 reference         : {t_ref * 1e3:8.0f} ms per {N_STRIDES} strides "
          f"(from {N_REF} strides, scaled)")
    print(f"  speed ratio reference / RK4    : {t_ref / t_ode:8.0f}x")
    print(f"  max |dT| vs reference ({N_REF} strides): {max_dt:.2e} s (target <= 1e-5 s)")
    print(f"  {BATCH} series in one batch against one at a time ({t_one:.2f} s): {lanes_text} "
          f"(default {LANES}); byte-identical: {same}")
    path = write_summary(
        "bench_scpg", "SCPG model",
        f"normal pace, A = {params.A:g}, dt = {params.dt:g} s, {N_STRIDES} strides "
        f"({minutes:.0f} min of simulated gait) + {params.transient} transient cycles, "
        f"median of {REPEATS} runs",
        [f"simulate (chain + walker + RK4): {t_full * 1e3:.1f} ms per {N_STRIDES} strides "
         f"(target <= {TARGET_S * 1e3:.0f} ms: {verdict})",
         f"RK4 integration only: {t_ode * 1e3:.1f} ms; the adaptive scipy DOP853 reference "
         f"with event location: {t_ref * 1e3:.0f} ms (timed on {N_REF} strides, scaled), "
         f"{t_ref / t_ode:.0f}x slower",
         f"max |dT| between RK4 and the reference over {N_REF} strides: {max_dt:.1e} s "
         f"(target <= 1e-5 s: {'PASS' if max_dt <= 1e-5 else 'FAIL'})",
         f"{BATCH} series ({N_STRIDES} strides each, the six paper settings) integrated side "
         f"by side (`simulate_batch`) against one at a time ({t_one:.2f} s): {lanes_text} as "
         f"fast (default {LANES} lanes); byte-identical: {'yes' if same else 'NO'}"])
    print(f"  summary: {path}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
