"""Time local_holder_exponents on a 3000-point fGn series against a plain pywt CWT.

Run ``python benchmarks/bench_holder.py``. It prints the median times, their ratio and
PASS/FAIL against the target (median <= 30 ms), writes them to
results/bench/bench_holder.md (for the ``bench`` block of docs/results.md), and always exits 0: it
informs, it does not gate.
"""

from __future__ import annotations

import sys
import time
from collections.abc import Callable

import numpy as np
import pywt
from _summary import write_summary

from gaitfractal.estimators import fgn_davies_harte, local_holder_exponents
from gaitfractal.estimators.holder import _filter_bank
from gaitfractal.settings import AnalysisSettings

N = 3000
HURST = 0.8
SEED = 2003
TARGET_MS = 30.0
RUNS = 30
REFERENCE_RUNS = RUNS
BUDGET_S = 20.0  # stop the reference early if it would exceed this


def median_ms(func: Callable[[], object], runs: int,
              budget_s: float = BUDGET_S) -> tuple[float, int]:
    """Median wall time of ``func`` in ms over up to ``runs`` calls (fewer if they exceed
    ``budget_s``), after one warm-up call, and the number of calls timed."""
    func()
    times = []
    start = time.perf_counter()
    for _ in range(runs):
        t0 = time.perf_counter()
        func()
        times.append(time.perf_counter() - t0)
        if time.perf_counter() - start > budget_s:
            break
    return 1e3 * float(np.median(times)), len(times)


def main(argv: list[str] | None = None) -> int:
    x = fgn_davies_harte(N, HURST, np.random.default_rng(SEED))
    kwargs = AnalysisSettings().holder_kwargs(x.size)
    scales = local_holder_exponents(x, **kwargs).scales
    ours, n_ours = median_ms(lambda: local_holder_exponents(x, **kwargs), RUNS)
    ref, n_ref = median_ms(lambda: pywt.cwt(x, scales, "mexh", method="conv"), REFERENCE_RUNS)

    def fresh() -> object:  # the filter bank computed anew, as on a series of a new length
        _filter_bank.cache_clear()
        return local_holder_exponents(x, **kwargs)

    cold, n_cold = median_ms(fresh, RUNS)
    print(f"series: fGn H={HURST}, N={N}; {scales.size} scales {scales[0]:g}..{scales[-1]:g}")
    print(f"local_holder_exponents (CWT + maxima + fit): {ours:8.2f} ms  (median of {n_ours})")
    print(
        f"pywt.cwt 'mexh' method='conv' (CWT only):    {ref:8.2f} ms  (median of {n_ref})"
    )
    print(f"ratio ours / pywt: {ours / ref:.3f}")
    print(f"with the filter bank computed anew each call: {cold:8.2f} ms  (median of {n_cold}); "
          f"cached / anew {ours / cold:.3f}")
    verdict = "PASS" if ours <= TARGET_MS else "FAIL"
    print(f"target: median <= {TARGET_MS:g} ms -> {verdict}")
    path = write_summary(
        "bench_holder", "Hölder estimator",
        f"one fGn series (H = {HURST}, N = {N}), {scales.size} scales "
        f"{scales[0]:.0f}-{scales[-1]:.0f} samples",
        [f"local_holder_exponents (FFT transform + maxima + fit): {ours:.1f} ms, median of "
         f"{n_ours} runs (target <= {TARGET_MS:g} ms: {verdict})",
         f"pywt.cwt 'mexh', method='conv' (the transform alone): {ref:.1f} ms, median of "
         f"{n_ref} runs; ratio ours / pywt {ours / ref:.3f}",
         f"the filter bank computed anew each call (a series of a new length): {cold:.1f} ms, "
         f"median of {n_cold} runs; the cached bank's ratio {ours / cold:.3f}"])
    print(f"summary: {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
