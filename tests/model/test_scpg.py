"""Tests of the SCPG model (gaitfractal.model): accuracy, statistics, reproducibility."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from gaitfractal import model
from gaitfractal.model import (
    SCPGParams,
    ar1_chain,
    inner_frequencies,
    paired_batch,
    paired_series,
    paper_params,
    random_walk_indices,
    reference_stride_intervals,
    simulate,
    simulate_batch,
    simulate_from_frequencies,
    vdp_stride_intervals,
)
from gaitfractal.paper import PACE_F0, PAPER_A

PACES = ("slow", "normal", "fast")
AMPLITUDES = (1.0, 2.0, 4.0, 8.0)


class StubRng:
    """Stands in for a Generator: returns prescribed standard normals, in order."""

    def __init__(self, values):
        self._values = np.asarray(values, dtype=float)
        self._pos = 0

    def standard_normal(self, size):
        out = self._values[self._pos:self._pos + size]
        assert out.size == size
        self._pos += size
        return out.copy()


# --------------------------------------------------------------------------- parameters


def test_paper_presets():
    assert PACE_F0 == {"slow": 1 / 1.45, "normal": 1 / 1.1, "fast": 1 / 0.95}
    assert {k: paper_params(*k).A for k in PAPER_A} == PAPER_A
    p = paper_params("normal", False)
    assert p == SCPGParams()
    assert p.r0 == pytest.approx(25.0)
    assert p.a == pytest.approx(math.exp(-1 / 25))
    slow = paper_params("slow", True, C=10, standardize=False)
    assert (slow.A, slow.C, slow.standardize) == (8.0, 10.0, False)
    assert slow.r0 == pytest.approx(25 * (1 + 50 * (1 / 1.45 - 1 / 1.1) ** 2))
    assert paper_params("fast", False, A=3).A == 3.0


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"f0": 0.0}, "f0 must be > 0"),
        ({"f0": -1.0}, "f0 must be > 0"),
        ({"A": -0.5}, "A must be >= 0"),
        ({"C": 0.0}, "C must be > 0"),
        ({"C": -3.0}, "C must be > 0"),
        ({"gamma": -0.01}, "gamma must be >= 0"),
        ({"chain_length": 1}, "chain_length must be >= 2"),
        ({"chain_length": 10.5}, "chain_length must be an integer"),
        ({"boundary": "absorbing"}, "boundary must be one of"),
        ({"dt": 0.02}, "dt=0.02 s is too large for f0"),
        ({"dt": 0.0}, "dt must be > 0"),
        ({"r0n": 0.0}, "r0n must be > 0"),
        ({"transient": -1}, "transient must be >= 0"),
        ({"f0": float("nan")}, "f0 must be a finite real number"),
        ({"standardize": "yes"}, "standardize must be True or False"),
    ],
)
def test_invalid_params_raise(kwargs, match):
    with pytest.raises(ValueError, match=match):
        SCPGParams(**kwargs)


def test_dt_limit_scales_with_f0():
    # at least 100 steps per period: dt <= 1/(100 f0) = 9.09 ms at 1.1 Hz, 5 ms at 2 Hz
    SCPGParams(f0=1.1, dt=0.009)
    with pytest.raises(ValueError, match="at least 100 are required"):
        SCPGParams(f0=2.0, dt=0.009)


def test_invalid_calls_raise():
    p = SCPGParams()
    with pytest.raises(ValueError, match="n_strides must be an integer >= 1"):
        simulate(p, 0, 1)
    with pytest.raises(ValueError, match="seed_or_rng must be an int seed or a numpy"):
        simulate(p, 10, "seed")
    with pytest.raises(ValueError, match="pace must be one of"):
        paper_params("brisk", False)
    with pytest.raises(ValueError, match="n must be an integer >= 1"):
        random_walk_indices(0, 100, 5.0, np.random.default_rng(0))
    with pytest.raises(ValueError, match="C must be a finite number > 0"):
        random_walk_indices(10, 100, 0.0, np.random.default_rng(0))
    with pytest.raises(ValueError, match="inner_freqs must be finite and > 0"):
        vdp_stride_intervals([1.0, -1.0], 1.0, 1.0)
    with pytest.raises(ValueError, match="non-empty 1-D"):
        vdp_stride_intervals([], 1.0, 1.0)
    with pytest.raises(ValueError, match="A must be >= 0"):
        vdp_stride_intervals([1.0], 1.0, -1.0)
    with pytest.raises(ValueError, match="f0 must be > 0"):
        vdp_stride_intervals([1.0], 0.0, 1.0)
    with pytest.raises(ValueError, match="too large for max"):
        vdp_stride_intervals([3.0], 1.0, 1.0, dt=0.005)
    with pytest.raises(ValueError, match="transient=250"):
        simulate_from_frequencies(np.ones(50), p)


# --------------------------------------------------------------------------- oscillator


@pytest.fixture(scope="module")
def realistic_freqs():
    """60 inner frequencies per pace, as the model draws them (standardised chain)."""
    return {
        pace: inner_frequencies(paper_params(pace, False), 60, np.random.default_rng(20030517))
        for pace in PACES
    }


@pytest.mark.parametrize("A", AMPLITUDES)
@pytest.mark.parametrize("pace", PACES)
def test_matches_adaptive_reference(realistic_freqs, pace, A):
    """RK4 with located crossings vs DOP853 (rtol 1e-10) with event location."""
    freqs = realistic_freqs[pace]
    f0 = PACE_F0[pace]
    got = vdp_stride_intervals(freqs, f0, A)
    ref = reference_stride_intervals(freqs, f0, A)
    assert got.shape == ref.shape == (60,)
    assert np.max(np.abs(got - ref)) <= 1e-5
    # the durations are real cycles: about one driver period each
    assert np.all(np.abs(got * f0 - 1) < 0.3)


def test_literal_chain_matches_reference():
    """The wide swings of the unstandardised chain are integrated as accurately."""
    p = paper_params("slow", True, standardize=False)
    freqs = inner_frequencies(p, 40, np.random.default_rng(7))
    got = vdp_stride_intervals(freqs, p.f0, p.A)
    ref = reference_stride_intervals(freqs, p.f0, p.A)
    assert np.max(np.abs(got - ref)) <= 1e-5


def test_error_converges_at_fourth_order(realistic_freqs):
    freqs = realistic_freqs["fast"][:30]
    f0 = PACE_F0["fast"]
    ref = reference_stride_intervals(freqs, f0, 1.0)
    e1 = np.max(np.abs(vdp_stride_intervals(freqs, f0, 1.0, dt=0.008) - ref))
    e2 = np.max(np.abs(vdp_stride_intervals(freqs, f0, 1.0, dt=0.004) - ref))
    assert 8 < e1 / e2 < 32  # 2^4 = 16


def test_harmonic_limit_closed_form():
    """mu = 0, A = 0: each cycle restarts a sine at x = 0, so T_j = 1 / f_j exactly."""
    freqs = np.random.default_rng(3).uniform(0.6, 1.2, 40)
    got = vdp_stride_intervals(freqs, 1.0, 0.0, mu=0.0)
    np.testing.assert_allclose(got, 1 / freqs, rtol=0, atol=1e-7)


def test_never_crossing_raises():
    # overdamped near x = 0 (negative mu), no driver: x decays without crossing
    with pytest.raises(RuntimeError, match="did not cross zero upward .* before the first"):
        vdp_stride_intervals([1.0, 1.0], 1.0, 0.0, mu=-100.0)
    # a cycle limit shorter than a period
    with pytest.raises(RuntimeError, match="did not cross zero upward within 0.3"):
        vdp_stride_intervals([1.0, 1.0], 1.0, 1.0, max_cycle_periods=0.3)


def _alone(freqs, params):
    try:
        return simulate_from_frequencies(freqs, params)
    except (ValueError, RuntimeError):
        return None


@pytest.mark.parametrize("lanes", [1, 2, 3, 5])
def test_a_batch_gives_each_series_the_bytes_it_gets_alone(lanes):
    # series of different lengths, paces, amplitudes and transients side by side, with
    # ones the integrator refuses (no frequencies, a frequency <= 0, one too fast for the
    # step, fewer frequencies than the transient) in between: None there, as alone it raises
    rng = np.random.default_rng(11)
    params, freqs = [], []
    for k in range(9):
        prm = dataclasses.replace(paper_params(("slow", "normal", "fast")[k % 3], k % 2 == 1),
                                  A=float(rng.uniform(0.0, 8.0)), transient=int(10 + 5 * k))
        params.append(prm)
        freqs.append(inner_frequencies(prm, int(rng.integers(60, 400)), rng))
    freqs[2] = np.zeros(0)
    freqs[4] = np.r_[freqs[4][:5], -1.0, freqs[4][6:]]
    freqs[6] = np.r_[freqs[6][:5], 500.0, freqs[6][6:]]
    freqs[7] = freqs[7][:params[7].transient]
    alone = [_alone(f, q) for f, q in zip(freqs, params, strict=True)]
    assert [a is None for a in alone] == [k in (2, 4, 6, 7) for k in range(9)]
    batch = simulate_batch(freqs, params, lanes=lanes)
    for a, b in zip(alone, batch, strict=True):
        assert (a is None and b is None) or (a.tobytes() == b.tobytes())


def test_a_batch_whose_oscillators_stall_gives_none_for_those_alone():
    # at rest without a driver the oscillator never crosses zero; driven it does: both in
    # one batch, as each alone
    base = dataclasses.replace(paper_params("normal", False), x_init=0.0, v_init=0.0,
                               transient=0)
    params = [dataclasses.replace(base, A=0.0), base]
    freqs = [np.full(5, 1.0), np.full(5, 1.0)]
    alone = [_alone(f, q) for f, q in zip(freqs, params, strict=True)]
    batch = simulate_batch(freqs, params, lanes=2)
    assert batch[0] is None and alone[0] is None
    assert alone[1] is not None and alone[1].tobytes() == batch[1].tobytes()


def _paired_one_by_one(base, A, lengths, rng, strict=True):
    # the pairing as it was before the batch: one frequency draw, then each walk alone
    freqs = inner_frequencies(base, max(lengths.values()) + base.transient, rng)
    return {w: (simulate_from_frequencies if strict else _alone)(
        freqs[:lengths[w] + base.transient], dataclasses.replace(base, A=a))
        for w, a in A.items()}


def test_paired_runs_in_one_batch_get_the_bytes_of_each_walk_alone():
    # runs of several paces, two of them drawing from one generator (so the order of the
    # draws matters), and one whose metronome walk stalls (at rest, undriven): None
    # there, as alone
    def make_runs():
        shared = np.random.default_rng(3)
        runs = []
        for k, pace in enumerate(["slow", "normal", "fast", "normal"]):
            base = dataclasses.replace(paper_params(pace, False), transient=20 + k,
                                       x_init=0.0, v_init=0.0)
            A = {"free": PAPER_A[(pace, False)], "metronome": PAPER_A[(pace, True)]}
            runs.append((base, A, {"free": 300 + 50 * k, "metronome": 150},
                         shared if k % 2 else np.random.default_rng(k)))
        runs.append((runs[0][0], {"free": 1.0, "metronome": 0.0},
                     {"free": 50, "metronome": 40}, np.random.default_rng(9)))
        return runs

    batch = paired_batch(make_runs(), strict=False)
    alone = [_paired_one_by_one(*run, strict=False) for run in make_runs()]
    assert alone[4]["metronome"] is None and alone[4]["free"] is not None
    for b, a in zip(batch, alone, strict=True):
        assert list(b) == list(a)
        for w in a:
            assert (a[w] is None and b[w] is None) or a[w].tobytes() == b[w].tobytes()
    # strict: the failing walk raises, as alone; paired_series is a batch of one run
    with pytest.raises((ValueError, RuntimeError)):
        paired_batch(make_runs()[4:])
    with pytest.raises((ValueError, RuntimeError)):
        _paired_one_by_one(*make_runs()[4])
    one = paired_series(*make_runs()[2])
    assert all(one[w].tobytes() == batch[2][w].tobytes() for w in one)
    with pytest.raises(ValueError, match="must name the same walks"):
        paired_batch([(paper_params("slow", False), {"free": 1.0}, {"metronome": 10},
                       np.random.default_rng(0))])


def test_a_batch_needs_one_oscillator_and_valid_lanes():
    prm = paper_params("normal", False)
    f = inner_frequencies(prm, 300, np.random.default_rng(1))
    with pytest.raises(ValueError, match="share mu, p, dt"):
        simulate_batch([f, f], [prm, dataclasses.replace(prm, mu=2.0)])
    with pytest.raises(ValueError, match="lanes must be an integer >= 1"):
        simulate_batch([f], [prm], lanes=0)
    with pytest.raises(ValueError, match="1 frequency series but 2 params"):
        simulate_batch([f], [prm, prm])
    assert simulate_batch([], []) == []


# --------------------------------------------------------------------------- chain


def _acf(x, lags):
    d = x - x.mean()
    v = d @ d / d.size
    return np.array([d[:-r] @ d[r:] / d.size / v for r in lags])


def _bartlett_sd(a, r, n):
    """Large-sample SD of the sample autocorrelation of an AR(1) at lag r."""
    a2 = a * a
    var = ((1 + a2) * (1 - a2**r) / (1 - a2) - 2 * r * a2**r) / n
    return math.sqrt(var)


@pytest.mark.parametrize("pace", PACES)
def test_chain_autocorrelation_is_exponential(pace):
    n = 400_000
    p = paper_params(pace, False, chain_length=n)
    x = (ar1_chain(p, np.random.default_rng(11)) - p.f0) / p.gamma
    lags = np.arange(1, int(3 * p.r0) + 1)
    z = (_acf(x, lags) - np.exp(-lags / p.r0)) / np.array([_bartlett_sd(p.a, r, n) for r in lags])
    assert np.max(np.abs(z)) < 5


def test_the_chain_filter_is_lfilter_to_the_bit():
    """The chain's AR(1) recursion (a numba kernel, so that simulating jobs need not import
    scipy.signal) gives the very numbers of scipy's direct-form filter."""
    from scipy.signal import lfilter

    from gaitfractal.model import _vdp

    rng = np.random.default_rng(3)
    for r0 in (1.0, 25.0, 400.0, 1e5):
        a = math.exp(-1.0 / r0)
        for n in (1, 2, 1000):
            e = rng.standard_normal(n) * math.sqrt(1 - a * a)
            e[0] = 0.0 if n == 2 else e[0]
            np.testing.assert_array_equal(_vdp.ar1_filter(e, a).view(np.int64),
                                          lfilter([1.0], [1.0, -a], e).view(np.int64))
    assert _vdp.ar1_filter(np.empty(0), 0.5).size == 0


@pytest.mark.parametrize("standardize", [True, False])
def test_chain_variance(standardize):
    n = 400_000
    p = SCPGParams(chain_length=n, standardize=standardize)
    f = ar1_chain(p, np.random.default_rng(5))
    expected = 1.0 if standardize else 1 / (1 - p.a**2)
    # Var of the sample variance of an AR(1): 2 s^4 (1 + a^2) / ((1 - a^2) n)
    rel_sd = math.sqrt(2 * (1 + p.a**2) / ((1 - p.a**2) * n))
    assert np.var((f - p.f0) / p.gamma) / expected == pytest.approx(1, abs=5 * rel_sd)
    assert np.var(f) / (p.gamma**2 * expected) == pytest.approx(1, abs=5 * rel_sd)
    assert np.mean(f) == pytest.approx(p.f0, abs=5 * p.gamma * math.sqrt(expected * p.r0 * 2 / n))


@pytest.mark.parametrize("standardize", [True, False])
def test_chain_starts_stationary(standardize):
    p = SCPGParams(chain_length=2, standardize=standardize)
    rng = np.random.default_rng(8)
    x0 = np.array([(ar1_chain(p, rng)[0] - p.f0) / p.gamma for _ in range(5000)])
    expected = 1.0 if standardize else 1 / (1 - p.a**2)
    assert np.var(x0) / expected == pytest.approx(1, abs=5 * math.sqrt(2 / 5000))


# --------------------------------------------------------------------------- walker


def test_walker_step_sd_is_C():
    n, length, C = 200_000, 20_000, 25.0
    g = random_walk_indices(n, length, C, np.random.default_rng(2))
    assert g.dtype == np.int64 and g[0] == length // 2
    interior = (g[:-1] > 8 * C) & (g[:-1] < length - 1 - 8 * C)
    steps = np.diff(g)[interior]
    assert steps.size > 0.9 * (n - 1)
    sd_expected = math.sqrt(C**2 + 1 / 12)  # Gaussian rounded to integers
    tol = 5 * sd_expected / math.sqrt(2 * steps.size)
    assert np.std(steps) == pytest.approx(sd_expected, abs=tol)
    assert abs(np.mean(steps)) < 5 * sd_expected / math.sqrt(steps.size)


@pytest.mark.parametrize("boundary", ["reflect", "periodic"])
@pytest.mark.parametrize(("length", "C"), [(20_000, 25.0), (50, 1000.0), (2, 3.0)])
def test_walker_stays_on_chain(boundary, length, C):
    g = random_walk_indices(100_000, length, C, np.random.default_rng(4), boundary=boundary)
    assert g.min() >= 0 and g.max() < length


def test_reflection_folds_long_steps():
    """Mirrors half a node outside the ends: -1 -> 0, L -> L - 1, repeatedly."""
    C, length = 1.0, 10
    # walk: 5 -> 10 -> 9 ; 9 - 11 = -2 -> 1 ; 1 + 25 = 26 -> (26 mod 20 = 6) 6 ; 6 - 47 = -41 -> 0
    steps = [5, 0, -11, 25, -47]
    g = random_walk_indices(6, length, C, StubRng(steps))
    np.testing.assert_array_equal(g, [5, 9, 9, 1, 6, 0])
    g = random_walk_indices(6, length, C, StubRng(steps), boundary="periodic")
    np.testing.assert_array_equal(g, [5, 0, 0, 9, 4, 7])


def test_reflecting_walker_visits_nodes_uniformly():
    """The symmetric mirror keeps the uniform law stationary (ends not under-weighted)."""
    length = 20
    g = random_walk_indices(200_000, length, 500.0, np.random.default_rng(9))
    counts = np.bincount(g, minlength=length)
    expected = g.size / length
    assert np.max(np.abs(counts - expected)) < 5 * math.sqrt(expected)


# --------------------------------------------------------------------------- full model


@pytest.mark.parametrize("metronome", [False, True])
@pytest.mark.parametrize("pace", PACES)
def test_mean_stride_is_driver_period(pace, metronome):
    p = paper_params(pace, metronome)
    t = simulate(p, 1000, 123)
    assert t.shape == (1000,)
    assert np.all(np.isfinite(t)) and np.all(t > 0)
    assert t.mean() * p.f0 == pytest.approx(1, abs=0.01)


def test_fixed_seed_reproducible_and_seeds_differ():
    p = paper_params("fast", False)
    a = simulate(p, 300, 42)
    b = simulate(p, 300, 42)
    assert a.tobytes() == b.tobytes()
    assert simulate(p, 300, np.random.default_rng(42)).tobytes() == a.tobytes()
    assert not np.array_equal(a, simulate(p, 300, 43))


def test_draw_order_chain_then_walker():
    p = SCPGParams()
    rng = np.random.default_rng(99)
    chain = ar1_chain(p, rng)
    idx = random_walk_indices(80, p.chain_length, p.C, rng, boundary=p.boundary)
    np.testing.assert_array_equal(inner_frequencies(p, 80, np.random.default_rng(99)), chain[idx])
    freqs = inner_frequencies(p, 80 + p.transient, np.random.default_rng(5))
    np.testing.assert_array_equal(simulate(p, 80, 5), simulate_from_frequencies(freqs, p))


def test_free_and_metronome_share_frequencies():
    free = paper_params("normal", False)
    metro = paper_params("normal", True)
    assert dataclasses.replace(free, A=metro.A) == metro
    freqs = inner_frequencies(free, 500 + free.transient, np.random.default_rng(17))
    t_free = simulate_from_frequencies(freqs, free)
    t_metro = simulate_from_frequencies(freqs, metro)
    assert t_free.shape == t_metro.shape == (500,)
    assert not np.allclose(t_free, t_metro)
    # both follow the same frequency series; the stronger driver damps the variability
    assert np.corrcoef(t_free, t_metro)[0, 1] > 0.5
    assert np.std(t_metro) < np.std(t_free)


def test_module_exports():
    for name in model.__all__:
        assert hasattr(model, name)
    assert sorted(dir(model)) == sorted(set(dir(model)))
    with pytest.raises(AttributeError, match="no attribute 'nonexistent'"):
        model.nonexistent  # noqa: B018


@pytest.mark.parametrize("pace", ["slow", "normal", "fast"])
@pytest.mark.parametrize("metronome", [False, True])
def test_no_sensitive_dependence_on_initial_state(pace, metronome):
    # The paper attributes the stride variability to chaos of the forced oscillator. At its
    # settings the oscillator forgets its initial state instead: two very different
    # starts, driven by the same frequencies, end up within 1e-5 s (stride SD ~ 0.02 s),
    # so all the variability comes from the stochastic chain.
    params = paper_params(pace, metronome)
    freqs = inner_frequencies(params, 500, np.random.default_rng(11))
    a = vdp_stride_intervals(freqs, params.f0, params.A, y0=(1e-3, 0.0))
    b = vdp_stride_intervals(freqs, params.f0, params.A, y0=(1.5, -2.0))
    assert np.abs(a[:20] - b[:20]).max() > 1e-3  # the starts do differ
    assert np.abs(a[300:] - b[300:]).max() < 1e-5


# Model choices the paper leaves open (config scpg_*; docs/method.md §3)
# --------------------------------------------------------------------------------------
def test_default_choices_keep_the_documented_draw_order():
    """Chain (chain_length normals), then walker steps (n - 1 normals), from mid-chain."""
    p = dataclasses.replace(paper_params("normal", False), chain_length=500)
    rng = np.random.default_rng(5)
    z = rng.standard_normal(500)
    steps = np.rint(p.C * rng.standard_normal(99)).astype(int)
    got = inner_frequencies(p, 100, np.random.default_rng(5))
    # the first cycle reads the middle node, whose value is set by the first 251 draws
    a = p.a
    x = np.empty(500)
    x[0] = z[0]
    for i in range(1, 500):
        x[i] = a * x[i - 1] + math.sqrt(1 - a * a) * z[i]
    assert got[0] == pytest.approx(p.f0 + p.gamma * x[250], abs=1e-12)
    if abs(steps[0]) < 200:
        assert got[1] == pytest.approx(p.f0 + p.gamma * x[250 + steps[0]], abs=1e-12)


def test_chain_start_zero_starts_the_chain_at_f0():
    p = SCPGParams(chain_start="zero", chain_length=100)
    chain = ar1_chain(p, np.random.default_rng(1))
    assert chain[0] == p.f0
    ref = ar1_chain(dataclasses.replace(p, chain_start="stationary"), np.random.default_rng(1))
    assert chain[0] != ref[0]
    # the same innovations follow: the two chains converge geometrically
    np.testing.assert_allclose(chain[1:] - ref[1:], (chain[1] - ref[1]) * p.a ** np.arange(99),
                               rtol=1e-9, atol=1e-15)


def test_walker_start_random_is_a_seeded_uniform_node():
    p = SCPGParams(walker_start="random", chain_length=1000, gamma=0.05)
    starts = set()
    for seed in range(20):
        g = random_walk_indices(5, 1000, 1.0, np.random.default_rng(seed), start="random")
        starts.add(int(g[0]))
    assert len(starts) > 15  # not mid-chain every time
    a = inner_frequencies(p, 50, np.random.default_rng(3))
    b = inner_frequencies(p, 50, np.random.default_rng(3))
    np.testing.assert_array_equal(a, b)
    with pytest.raises(ValueError, match="start"):
        random_walk_indices(5, 1000, 1.0, np.random.default_rng(0), start=1000)


@pytest.mark.parametrize(("reading", "sd"), [("sd", 25.0), ("fwhm", 25.0 / 2.35482),
                                             ("variance", 5.0)])
def test_C_reading_sets_the_walker_step_sd(reading, sd):
    p = SCPGParams(C=25.0, C_reading=reading, chain_length=10**6)
    assert p.step_sd == pytest.approx(sd, rel=1e-5)
    # the walker's steps (far from the walls) have that SD
    g = random_walk_indices(20000, p.chain_length, p.step_sd, np.random.default_rng(2))
    assert np.diff(g).std() == pytest.approx(sd, rel=0.03)


def test_initial_state_reaches_the_oscillator():
    p = paper_params("normal", False, transient=0)
    freqs = inner_frequencies(p, 400, np.random.default_rng(4))
    a = simulate_from_frequencies(freqs, p)
    b = simulate_from_frequencies(freqs, dataclasses.replace(p, x_init=1.5, v_init=-2.0))
    assert abs(a[0] - b[0]) > 1e-3  # the start differs
    direct = vdp_stride_intervals(freqs, p.f0, p.A, mu=p.mu, p=p.p, y0=(1.5, -2.0), dt=p.dt)
    np.testing.assert_array_equal(b, direct)


@pytest.mark.parametrize(("field", "value"), [("walker_start", "left"),
                                              ("chain_start", "one"), ("C_reading", "iqr")])
def test_unknown_model_choices_are_rejected(field, value):
    with pytest.raises(ValueError, match=field):
        SCPGParams(**{field: value})


_COMPILE_ORDER = """
import hashlib, sys
import numpy as np
from gaitfractal.model import SCPGParams, simulate
from gaitfractal.paper import PACE_F0, PAPER_A
if sys.argv[1] == "tangent-first":
    from gaitfractal.model.lyapunov import lyapunov_exponents
    lyapunov_exponents(1 / 1.1, 4.0, duration=50.0, transient=10.0)
x = np.concatenate([simulate(SCPGParams(A=PAPER_A[(p, m)], f0=PACE_F0[p], mu=mu), 3000, s)
                    for p in PACE_F0 for m in (False, True) for s in (1, 2)
                    for mu in (0.5, 1.0)])
print(hashlib.sha256(x.tobytes()).hexdigest())
"""


@pytest.mark.slow
def test_strides_do_not_depend_on_which_kernel_compiled_first(tmp_path):
    """The stride and tangent kernels share the crossing locator. A numba callee without
    its own fastmath option takes its first caller's, and the compiled code is cached on
    disk by signature alone, so an unpinned helper made every later job's strides depend on
    which job compiled it first. Two fresh processes, each with an empty cache, compile in
    the two orders: the strides of 24 series of 3000 are the same bytes (with the helper
    unpinned, 12 of the 72000 differed, by up to 5e-13 s)."""
    import os
    import subprocess
    import sys

    out = {}
    for order in ("stride-first", "tangent-first"):
        env = dict(os.environ, NUMBA_CACHE_DIR=str(tmp_path / order))
        proc = subprocess.run([sys.executable, "-c", _COMPILE_ORDER, order], env=env,
                              capture_output=True, text=True, check=True)
        out[order] = proc.stdout.strip()
    assert out["stride-first"] == out["tangent-first"], out
