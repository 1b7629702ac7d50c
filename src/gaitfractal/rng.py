"""Named seed streams: every random draw of the pipeline comes from one of these.

A stream is a user seed from the configuration (``fit_seed``, ``scpg_seed``, ...) combined
with a fixed key that names what the numbers are for, so that two uses of one seed never
share their numbers by accident and a stream can be re-created anywhere from its name.
Extra integer keys (a pace index, a record's checksum) split a stream further.

Examples
--------
>>> a = generator(7, "paper_model").random()
>>> b = np.random.default_rng([7, STREAMS["paper_model"]]).random()
>>> a == b
True
>>> seeds(7, "fit", 3) == seeds(7, "fit", 3)
True
"""

from __future__ import annotations

import zlib

import numpy as np

__all__ = ["STREAMS", "generator", "record_key", "seeds"]

#: Stream name -> its fixed key (None: the user seed alone). The values are part of the
#: results: changing one changes every number drawn from that stream.
STREAMS: dict[str, int | None] = {
    "fit": None,  # fit_seed: simulation seeds and bootstraps of the A fits
    "reproduction": None,  # fit_seed: bootstrap over subjects of the cohort curves
    "paper_model": 9,  # fit_seed: ensembles and bootstrap of the paper-model fit
    "shared_fit": 11,  # fit_seed: seeds and weight bootstrap of the shared fit
    "ensemble": None,  # scpg_seed, keyed by pace index: model ensembles
    "surrogates": None,  # surrogates_seed, keyed by record: surrogate series
    "synthetic": None,  # synthetic_seed: the synthetic cohort
    "groups": None,  # groups_seed: random permutations of the comparisons of conditions
    "lyapunov": 15,  # lyapunov_seed: initial states and frequencies of the chaos check
    "estimator_check": 14,  # check_fgn_seed: exact fGn series of the estimator check
    "multifractal": 23,  # mf_seed, keyed by record: surrogates and bootstraps of the
    # multifractality check (and, keyed by pace index, of the model ensembles' check)
    "calibration": 13,  # calibration_seed, keyed by cohort index: calibration cohorts and fits
    "design": 29,  # engine_seed: the inference engine's design points and their series
    "posterior": 31,  # engine_seed: the posterior sampler's walkers
    "c2_coverage": 37,  # mf_seed: the series of the check of c2's interval
    "predictive": 41,  # engine_seed: posterior draws and series of the simulated predictive check
}


def _entropy(seed: int, stream: str, keys: tuple[int, ...]) -> list[int]:
    if stream not in STREAMS:
        raise ValueError(f"unknown seed stream {stream!r}; choose from {sorted(STREAMS)}")
    if isinstance(seed, bool) or not isinstance(seed, int | np.integer) or seed < 0:
        raise ValueError(f"seed must be a non-negative integer, got {seed!r}")
    fixed = STREAMS[stream]
    return [int(seed), *([] if fixed is None else [fixed]), *(int(k) for k in keys)]


def generator(seed: int, stream: str, *keys: int) -> np.random.Generator:
    """A fresh ``numpy.random.Generator`` of the named stream."""
    return np.random.default_rng(_entropy(seed, stream, keys))


def seeds(seed: int, stream: str, n: int, *keys: int) -> list[int]:
    """``n`` integer seeds of the named stream (one per simulated series)."""
    state = np.random.SeedSequence(_entropy(seed, stream, keys)).generate_state(n)
    return [int(s) for s in state]


def record_key(record: str) -> int:
    """A stable integer key of a record id (CRC-32 of its UTF-8 bytes)."""
    return zlib.crc32(record.encode())
