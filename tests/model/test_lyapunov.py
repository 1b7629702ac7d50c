"""Ground truths of the Lyapunov exponents of the forced Van der Pol oscillator."""

import math

import numpy as np
import pandas as pd
import pytest

from gaitfractal.figures import lyapunov_figure
from gaitfractal.io import read_table, write_table
from gaitfractal.model import SCPGParams, _vdp, inner_frequencies, paper_params
from gaitfractal.model import lyapunov as ly
from gaitfractal.model.lyapunov import (
    lyapunov_exponents,
    lyapunov_grid,
    lyapunov_runs,
    summarise_runs,
)
from gaitfractal.report import chaos_markdown


def test_unforced_limit_cycle_has_a_zero_exponent():
    # autonomous: the phase along the limit cycle is neutral, the amplitude contracts
    run = lyapunov_exponents(1 / 1.1, 0.0, mu=1.0, duration=1500.0, transient=100.0)
    assert abs(run.lambda1) < 2e-3
    assert run.lambda2 < -0.5
    assert run.lambda1 + run.lambda2 == pytest.approx(run.divergence, abs=1e-6)


@pytest.mark.parametrize("c", [0.4, -0.2])
def test_linear_oscillator_analytic_exponents(c):
    # x'' + c x' + w^2 x = A sin(w0 t), underdamped: both exponents are -c/2, whatever A
    runs = [lyapunov_exponents(1.0, a, f_inner=0.8, _linear_damping=c, duration=800.0,
                               transient=10.0) for a in (0.0, 3.0)]
    for run in runs:
        assert (run.lambda1 + run.lambda2) / 2 == pytest.approx(-c / 2, abs=1e-7)
        assert run.lambda1 == pytest.approx(-c / 2, abs=5e-3)
        assert run.lambda1 >= run.lambda2
    assert runs[0].lambda1 == pytest.approx(runs[1].lambda1, abs=1e-12)


def test_known_chaotic_forced_van_der_pol_is_positive():
    # x'' - 8.53 (1 - x^2) x' + x = 1.2 sin(2 pi t / 10): chaotic (Shaw 1981), a positive
    # control that the method can detect chaos at all
    lam = [lyapunov_exponents(0.1, 1.2, mu=8.53, f_inner=1 / (2 * math.pi), y0=y,
                              duration=5000.0, transient=200.0, dt=0.002).lambda1
           for y in ((0.1, 0.0), (1.0, 1.0), (-1.0, 0.5))]
    s = summarise_runs(lam)
    assert s["low"] > 0


@pytest.mark.parametrize("forcing", ly.FORCINGS)
@pytest.mark.parametrize("metronome", [False, True])
def test_paper_normal_setting_is_entrained(forcing, metronome):
    params = paper_params("normal", metronome)
    runs = lyapunov_runs(params, forcing, list(range(1, 9)), duration=1000.0,
                         transient=100.0)
    s = summarise_runs([r.lambda1 for r in runs])
    assert s["high"] < 0
    for r in runs:  # one stride per driver period
        assert r.mean_cycle_s == pytest.approx(1 / params.f0, rel=0.02)
        assert r.lambda1_per_cycle == pytest.approx(r.lambda1 * r.mean_cycle_s)


@pytest.mark.parametrize("forcing", ly.FORCINGS)
def test_renormalisation_interval_does_not_matter(forcing):
    params = paper_params("normal", False)
    lam = {k: lyapunov_runs(params, forcing, [5], duration=300.0, transient=50.0,
                            renorm_steps=k)[0] for k in (1, 37, 200, 2000)}
    for run in lam.values():
        assert run.lambda1 == pytest.approx(lam[200].lambda1, abs=1e-10)
        assert run.lambda2 == pytest.approx(lam[200].lambda2, abs=1e-10)


def test_tangent_matches_finite_differences_across_frequency_switches():
    # With stochastic frequencies the tangent is carried unchanged through each switch
    # (the saltation matrix is the identity because the jump in w^2 x vanishes at x = 0).
    # Check against two trajectories a small distance apart: over 30 s (about 27
    # switches) the log growth of the separation must equal that of the tangent vector.
    params = SCPGParams(A=1.0, gamma=0.05)
    freqs = inner_frequencies(params, 200, np.random.default_rng(3))
    w0, eps = 2 * math.pi * params.f0, 1e-6

    def run(x0, v0):
        s1, _, _, n, _, status, x, v, t = _vdp.tangent_spectrum(
            freqs, True, params.f0, params.A, 1.0, 1.0, 1.0, x0, v0, params.dt, 30.0, 0.0,
            50)
        assert status == _vdp.STATUS_OK
        return s1, n, np.array([x, v]), t

    s1, n, end, t = run(0.3, 1.0)
    assert n > 20 and np.ptp(freqs[:n]) > 0.01
    _, n2, end2, t2 = run(0.3 + eps, 1.0)
    assert n2 == n
    # the runs end at slightly different times (their crossings moved): compare at one
    acc = params.A * math.sin(w0 * t) - (2 * math.pi * freqs[n - 1]) ** 2 * end[0] - (
        end[0] ** 2 - 1) * end[1]
    delta = end2 - end - (t2 - t) * np.array([end[1], acc])
    assert math.log(np.hypot(*delta) / eps) == pytest.approx(s1, abs=1e-4)
    # and the frequencies matter: the same start with constant f0 grows differently
    s1_const = _vdp.tangent_spectrum(freqs[:1], False, params.f0, params.A, 1.0, 1.0, 1.0,
                                     0.3, 1.0, params.dt, 30.0, 0.0, 50)[0]
    assert abs(s1_const - s1) > 0.05


def test_grid_is_reproducible_and_tidy():
    kw = {"paces": ["normal"], "n_init": 2, "duration": 120.0, "transient": 20.0,
          "memory_after": 100, "resolution": 0.002}
    a = lyapunov_grid([1.0, 4.0], [0.5, 1.0], seed=3, **kw)
    b = lyapunov_grid([1.0, 4.0], [0.5, 1.0], seed=3, **kw)
    pd.testing.assert_frame_equal(a, b)
    c = lyapunov_grid([1.0, 4.0], [0.5, 1.0], seed=4, **kw)
    stoch = a.forcing == "stochastic"
    assert not np.allclose(a.lambda_mean[stoch], c.lambda_mean[stoch])
    assert len(a) == 2 * 2 * 2
    assert {"forcing", "A", "mu", "f0", "lambda_mean", "lambda_se", "lambda_low",
            "lambda_high", "lambda_cycle_mean", "n_init", "duration_s"} <= set(a.columns)
    assert (a.lambda_low <= a.lambda_mean).all() and (a.lambda_mean <= a.lambda_high).all()
    assert set(a.paper[a.mu == 1.0]) == {"normal free", "normal metronome"}
    assert set(a.paper[a.mu == 0.5]) == {""}


def test_summarise_runs_t_interval():
    s = summarise_runs([0.0, 1.0, 2.0, 3.0])
    assert s["mean"] == 1.5 and s["n"] == 4
    assert s["se"] == pytest.approx(s["sd"] / 2)
    assert s["high"] - s["mean"] == pytest.approx(3.182446 * s["se"], rel=1e-6)


@pytest.mark.parametrize(("kwargs", "match"), [
    ({"A": [-1.0]}, "A values must be"),
    ({"A": []}, "A grid is empty"),
    ({"mu": []}, "mu grid is empty"),
    ({"n_init": 1}, "n_init must be an integer >= 2"),
    ({"transient": 200.0}, "must be shorter than duration"),
    ({"forcings": ["chaotic"]}, "forcing must be one of"),
    ({"paces": ["jogging"]}, "pace"),
])
def test_bad_grid_inputs(kwargs, match):
    args = {"A": [1.0], "mu": [1.0], "n_init": 8, "duration": 100.0, "transient": 10.0,
            "seed": 0, "memory_after": 100, "resolution": 0.002, **kwargs}
    with pytest.raises(ValueError, match=match):
        lyapunov_grid(args.pop("A"), args.pop("mu"), **args)


def test_bad_run_inputs():
    with pytest.raises(ValueError, match="A must be >= 0"):
        lyapunov_exponents(1.0, -0.5, duration=600.0, transient=100.0)
    with pytest.raises(ValueError, match="at least 2 independent runs"):
        summarise_runs([1.0])
    with pytest.raises(ValueError, match="too coarse"):
        lyapunov_exponents(1.0, 1.0, dt=0.05, duration=600.0, transient=100.0)
    with pytest.raises(RuntimeError, match="ran out"):
        lyapunov_exponents(1.0, 1.0, inner_freqs=[1.0] * 10, duration=100.0, transient=1.0)


def test_chaos_markdown_and_figure_from_a_table(tmp_path):
    t = lyapunov_grid([1.0, 4.0], [1.0], paces=["normal"], n_init=2, duration=120.0,
                      transient=20.0, seed=0, memory_after=100, resolution=0.002)
    write_table(t, tmp_path / "l.tsv")
    back = read_table(tmp_path / "l.tsv")  # the empty "paper" labels come back as NaN
    md = chaos_markdown(back, transient_cycles=50)
    assert md == chaos_markdown(t, transient_cycles=50)
    assert "not chaotic anywhere on the grid" in md
    assert "| normal free | 1 |" in md and "| normal metronome | 4 |" in md
    assert "50-cycle transient leaves" in md
    # a positive cell changes the verdict
    flipped = t.assign(sign=["positive"] + ["negative"] * (len(t) - 1))
    assert "positive largest Lyapunov exponent in 1 of 4" in chaos_markdown(flipped)
    fig = lyapunov_figure(back)
    assert len(fig.axes) == 2
