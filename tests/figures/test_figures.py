"""Smoke tests of the figure functions: structure, labels, markers, stamp, determinism."""

from __future__ import annotations

import io

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
import pytest  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402

from gaitfractal import figures  # noqa: E402
from gaitfractal.estimators import gaussian_fit  # noqa: E402

PACES = ("slow", "normal", "fast")
PAPER_FIG3 = {"slow": (0.105, 0.060), "normal": (-0.125, 0.063), "fast": (-0.012, 0.056)}
KINDS = ("fgn", "phase", "shuffle")


@pytest.fixture(autouse=True)
def _close_figures():
    yield
    plt.close("all")


# --------------------------------------------------------------------------------------
# Inputs
# --------------------------------------------------------------------------------------
def holder_panels(seed: int = 0, shift: float = 0.0) -> dict:
    rng = np.random.default_rng(seed)
    panels = {}
    for pace, (h0, sigma) in PAPER_FIG3.items():
        fit = gaussian_fit(rng.normal(h0 + shift, sigma, 400), bin_width=0.02)
        panels[pace] = (fit.centers, fit.density, fit.h0, fit.sigma)
    return panels


def surrogate_table(n_subjects: int, seed: int = 1) -> pd.DataFrame:
    rng = np.random.default_rng(seed)
    rows = []
    for s in range(n_subjects):
        for metronome in (True, False):  # deliberately out of the plotting order
            for pace in PACES[::-1]:
                sigma = 0.065 + rng.normal(0, 0.008)
                row = {"record": f"s{s:02d}-{pace}-{'m' if metronome else 'f'}", "pace": pace,
                       "metronome": metronome, "sigma": sigma}
                for kind in KINDS:
                    mean, sd = 0.062 + rng.normal(0, 0.003), 0.004
                    row |= {f"sigma_{kind}_mean": mean, f"sigma_{kind}_sd": sd,
                            f"sigma_{kind}_q05": mean - 1.645 * sd,
                            f"sigma_{kind}_q95": mean + 1.645 * sd,
                            f"z_{kind}": (sigma - mean) / sd, f"p_{kind}": 0.5}
                rows.append(row)
    return pd.DataFrame(rows)


def maturation_table(seed: int = 2, n: int = 30) -> pd.DataFrame:
    rng = np.random.default_rng(seed)
    age = rng.uniform(36, 170, n)
    h0 = -0.2 + 0.01 * age / 12 + rng.normal(0, 0.08, n)
    return pd.DataFrame({"age_months": age, "h0": h0,
                         "alpha": h0 + 1 + rng.normal(0, 0.05, n),
                         "sigma": rng.uniform(0.05, 0.1, n)})


def fit_table(seed: int = 3, stats=("h0", "sigma", "cv", "alpha")) -> pd.DataFrame:
    rng = np.random.default_rng(seed)
    rows = []
    for walk in ("metronome", "free"):
        for pace in PACES:
            for stat in stats:
                observed = rng.normal(0.5, 0.1)
                for setting in ("paper", "fitted"):
                    rows.append({"condition": f"{pace}-{walk}", "stat": stat,
                                 "observed": observed, "observed_sd": 0.05,
                                 "simulated": observed + rng.normal(0, 0.1),
                                 "simulated_sd": 0.04, "setting": setting})
    return pd.DataFrame(rows)


def dfa_table(seed: int = 4) -> pd.DataFrame:
    table = surrogate_table(2, seed)[["record", "pace", "metronome"]]
    rng = np.random.default_rng(seed)
    alpha = rng.uniform(0.3, 1.1, len(table))
    return table.assign(alpha=alpha, h0=alpha - 1 + rng.normal(0.02, 0.05, len(table)))


def legend_texts(fig: Figure) -> list[str]:
    legends = [ax.get_legend() for ax in fig.axes if ax.get_legend() is not None]
    legends += fig.legends
    return [t.get_text() for leg in legends for t in leg.get_texts()]


def png_bytes(fig: Figure) -> bytes:
    buf = io.BytesIO()
    fig.savefig(buf, format="png")
    plt.close(fig)
    return buf.getvalue()


# --------------------------------------------------------------------------------------
# Hölder histograms
# --------------------------------------------------------------------------------------
@pytest.mark.parametrize("pace, marker", [("slow", "*"), ("normal", "^"), ("fast", "o")])
def test_plot_holder_histogram_uses_paper_marker_and_label(pace, marker):
    centers, density, h0, sigma = holder_panels()[pace]
    ax = figures.plot_holder_histogram(centers, density, h0, sigma, pace=pace)
    points, curve = ax.get_lines()
    assert points.get_marker() == marker == figures.MARKERS[pace]
    assert points.get_linestyle() == "None"
    assert points.get_color() == figures.COLORS[pace] == curve.get_color()
    assert curve.get_marker() == "None"
    assert points.get_label() == f"{pace}: h0 = {h0:.3f}, σ = {sigma:.3f}"
    # the curve is the fitted normal pdf
    x, y = curve.get_data()
    peak = 1 / (np.sqrt(2 * np.pi) * sigma)
    np.testing.assert_allclose(y.max(), peak, rtol=1e-3)
    assert abs(x[np.argmax(y)] - h0) < 0.01
    assert ax.get_xlabel() == "local Hölder exponent h"
    assert ax.get_ylabel() == "probability density"


def test_plot_holder_histogram_draws_on_given_axes_with_custom_label():
    fig, ax = plt.subplots()
    centers, density, h0, sigma = holder_panels()["fast"]
    out = figures.plot_holder_histogram(centers, density, h0, sigma, pace="fast", ax=ax,
                                        label="subject 3")
    assert out is ax
    assert ax.get_lines()[0].get_label() == "subject 3"


def test_plot_holder_histogram_rejects_bad_input():
    with pytest.raises(ValueError, match="pace must be one of"):
        figures.plot_holder_histogram([0, 1, 2], [1, 2, 1], 0.0, 0.1, pace="jog")
    with pytest.raises(ValueError, match="sigma > 0"):
        figures.plot_holder_histogram([0, 1, 2], [1, 2, 1], 0.0, 0.0, pace="slow")
    with pytest.raises(ValueError, match="equal, non-zero length"):
        figures.plot_holder_histogram([0, 1, 2], [1, 2], 0.0, 0.1, pace="slow")


def test_holder_histogram_figure_legend_paper_note_and_stamp():
    panels = holder_panels()
    fig = figures.holder_histogram_figure(panels, title="Figure 3", synthetic=True,
                                          note="subject s03\nmedian h0", paper=PAPER_FIG3)
    assert isinstance(fig, Figure)
    assert len(fig.axes) == 1
    (ax,) = fig.axes
    texts = legend_texts(fig)
    assert len(texts) == 6
    for pace, (_, _, h0, sigma) in panels.items():
        assert f"{pace}: h0 = {h0:.3f}, σ = {sigma:.3f}" in texts
    for pace, (h0, sigma) in PAPER_FIG3.items():
        assert f"paper {pace}: h0 = {h0:.3f}, σ = {sigma:.3f}" in texts
    # paper curves are thin dashed lines in the pace's colour
    dashed = [line for line in ax.get_lines() if line.get_linestyle() == "--"]
    assert sorted(line.get_color() for line in dashed) == sorted(figures.COLORS.values())
    assert any(t.get_text() == "subject s03\nmedian h0" for t in ax.texts)
    assert figures.SYNTHETIC_NOTE in [t.get_text() for t in fig.texts]
    assert ax.get_title() == "Figure 3"
    lo, hi = ax.get_xlim()
    assert lo <= -1.2 and hi >= 0.8


def test_holder_histogram_figure_without_paper_or_stamp_adapts_range():
    rng = np.random.default_rng(5)
    fit = gaussian_fit(rng.normal(-1.3, 0.08, 300), bin_width=0.02)
    fig = figures.holder_histogram_figure({"slow": fit}, title="one pace")
    (ax,) = fig.axes
    assert legend_texts(fig) == [f"slow: h0 = {fit.h0:.3f}, σ = {fit.sigma:.3f}"]
    assert not fig.texts
    lo, _ = ax.get_xlim()
    assert lo < fit.centers[fit.density > 0].min()


def test_holder_histogram_figure_rejects_unknown_pace():
    with pytest.raises(ValueError, match="unknown pace"):
        figures.holder_histogram_figure({"jog": holder_panels()["slow"]}, title="x")


# --------------------------------------------------------------------------------------
# Surrogates, maturation, fit diagnostics, DFA
# --------------------------------------------------------------------------------------
@pytest.mark.parametrize("n_subjects", [2, 10])
def test_surrogate_width_figure_orders_records_and_marks_threshold(n_subjects):
    table = surrogate_table(n_subjects)
    fig = figures.surrogate_width_figure(table)
    assert len(fig.axes) == 2
    ax, axz = fig.axes
    assert fig.get_suptitle() == "Observed Hölder width vs same-length monofractal surrogates"
    labels = [t.get_text() for t in axz.get_xticklabels()]
    assert len(labels) == len(table) == 6 * n_subjects
    expected = table.assign(w=table.metronome.astype(int),
                            p=table.pace.map({p: i for i, p in enumerate(PACES)}))
    expected = expected.sort_values(["w", "p", "record"]).record.tolist()
    assert labels == expected
    assert any(np.allclose(line.get_ydata(), 1.645) for line in axz.get_lines())
    z_text = " ".join(legend_texts(fig))
    for kind in KINDS:
        above = int((table[f"z_{kind}"] > 1.645).sum())
        assert f"in {above}/{len(table)}" in z_text
    # observed sigma drawn with the paper's pace markers, in black
    markers = {line.get_marker() for line in ax.get_lines() if line.get_color() == "k"}
    assert set(figures.MARKERS.values()) <= markers


def test_surrogate_width_figure_needs_surrogate_columns():
    table = surrogate_table(1)[["record", "pace", "metronome", "sigma"]]
    with pytest.raises(ValueError, match="no surrogate kind"):
        figures.surrogate_width_figure(table)


def test_maturation_figure_reports_slope_and_r():
    table = maturation_table()
    fig = figures.maturation_figure(table)
    assert len(fig.axes) == 2
    texts = legend_texts(fig)
    years = table.age_months / 12
    for col in ("h0", "alpha"):
        slope = np.polyfit(years, table[col], 1)[0]
        r = np.corrcoef(years, table[col])[0, 1]
        assert f"least squares: slope = {slope:+.3f} / yr, r = {r:.2f}" in texts
    assert all(ax.get_xlabel() == "age (years)" for ax in fig.axes)


def test_fit_diagnostics_figure_panels_and_legend():
    fig = figures.fit_diagnostics_figure(fit_table(), synthetic=True)
    assert len(fig.axes) == 4
    assert [ax.get_ylabel() for ax in fig.axes][0].startswith("h0")
    conditions = [t.get_text() for t in fig.axes[-1].get_xticklabels()]
    assert conditions == ["slow-free", "normal-free", "fast-free", "slow-metronome",
                          "normal-metronome", "fast-metronome"]
    assert legend_texts(fig) == ["observed (mean ± s.e. over subjects)",
                                 "simulated, paper settings (± SD between seeds)",
                                 "simulated, fitted settings (± SD between seeds)"]
    assert figures.SYNTHETIC_NOTE in [t.get_text() for t in fig.texts]
    fig3 = figures.fit_diagnostics_figure(fit_table(stats=("h0", "sigma", "alpha")))
    assert len(fig3.axes) == 3


def test_fit_diagnostics_figure_rejects_unknown_setting():
    table = fit_table().assign(setting="guess")
    with pytest.raises(ValueError, match="setting must be"):
        figures.fit_diagnostics_figure(table)


def test_dfa_holder_figure_markers_fill_and_r():
    table = dfa_table()
    fig = figures.dfa_holder_figure(table)
    assert len(fig.axes) == 1
    (ax,) = fig.axes
    r = np.corrcoef(table.alpha - 1, table.h0)[0, 1]
    assert f"Pearson r = {r:.3f} (n = {len(table)})" in ax.get_title()
    points = {line.get_label(): line for line in ax.get_lines()}
    for pace in PACES:
        free, metro = points[f"{pace}, free"], points[f"{pace}, metronome"]
        assert free.get_marker() == metro.get_marker() == figures.MARKERS[pace]
        assert free.get_markerfacecolor() == figures.COLORS[pace]
        assert metro.get_markerfacecolor() == "white"
    identity = points["h0 = α − 1"]
    x, y = identity.get_data()
    np.testing.assert_array_equal(x, y)


def test_missing_columns_are_named():
    with pytest.raises(ValueError, match=r"lacks columns \['alpha'\]"):
        figures.maturation_figure(maturation_table().drop(columns="alpha"))


def test_stride_series_label_has_translucent_box():
    fig = figures.stride_series_figure(
        {p: np.random.default_rng(6).normal(m, 0.03, 200)
         for p, m in zip(PACES, (1.45, 1.1, 0.95), strict=True)}, title="s")
    patch = fig.axes[0].texts[0].get_bbox_patch()
    assert patch is not None and 0 < patch.get_alpha() < 1


# --------------------------------------------------------------------------------------
# Rendering and determinism
# --------------------------------------------------------------------------------------
BUILDERS = {
    "holder_histogram": lambda: figures.holder_histogram_figure(
        holder_panels(), title="Figure 3", synthetic=True, note="a note", paper=PAPER_FIG3),
    "surrogate_12": lambda: figures.surrogate_width_figure(surrogate_table(2)),
    "surrogate_60": lambda: figures.surrogate_width_figure(surrogate_table(10),
                                                           synthetic=True),
    "maturation": lambda: figures.maturation_figure(maturation_table()),
    "fit_diagnostics": lambda: figures.fit_diagnostics_figure(fit_table()),
    "dfa_holder": lambda: figures.dfa_holder_figure(dfa_table()),
}


@pytest.mark.parametrize("name", sorted(BUILDERS))
def test_png_render_is_byte_identical(name):
    first = png_bytes(BUILDERS[name]())
    second = png_bytes(BUILDERS[name]())
    assert first.startswith(b"\x89PNG")
    assert first == second


def subject_table(raise_A: bool = True) -> pd.DataFrame:
    rows = []
    for pace in ("slow", "normal", "fast"):
        for k in range(4):
            free = 1.0 + 0.1 * k
            rows += [{"subject": str(k), "pace": pace, "metronome": False, "A": free,
                      "A_true": 1.0},
                     {"subject": str(k), "pace": pace, "metronome": True,
                      "A": free * (3 if raise_A or k else 0.5), "A_true": 4.0}]
    return pd.DataFrame(rows)


def test_subject_A_figure_counts_subjects_whose_A_rises():
    fig = figures.subject_A_figure(subject_table(raise_A=False), synthetic=True)
    texts = [t.get_text() for t in fig.axes[0].texts]
    assert texts == [f"{p}: metronome > free in 3/4" for p in ("slow", "normal", "fast")]
    assert fig.axes[0].get_yscale() == "log"
    assert figures.SYNTHETIC_NOTE in [t.get_text() for t in fig.texts]
    assert png_bytes(fig) == png_bytes(figures.subject_A_figure(subject_table(False),
                                                                synthetic=True))


def test_subject_A_figure_rings_fits_at_the_grid_edge():
    table = subject_table().assign(at_boundary="")
    table.loc[(table.subject == "0") & table.metronome & (table.pace == "fast"),
              "at_boundary"] = "upper"
    table.loc[(table.subject == "2") & ~table.metronome & (table.pace == "slow"),
              "at_boundary"] = "lower"
    fig = figures.subject_A_figure(table)
    ax = fig.axes[0]
    rings = [line for line in ax.get_lines() if line.get_markeredgecolor() == "#b00020"]
    assert len(rings) == 2
    legend = [t.get_text() for t in ax.get_legend().get_texts()]
    assert "fit at the edge of the A grid (2): only a bound" in legend
    # no edge fits: no rings and no such legend entry
    fig = figures.subject_A_figure(subject_table().assign(at_boundary=np.nan))
    legend = [t.get_text() for t in fig.axes[0].get_legend().get_texts()]
    assert not any("edge" in t for t in legend)


def _shared_table(edge: list[bool]) -> pd.DataFrame:
    return pd.DataFrame({
        "param": ["gamma", "r0n/C", "B", "A", "A", "A"], "condition": ["", "", "", "a", "b", "c"],
        "median": [0.02, 1.0, 50.0, 2.0, 0.5, 8.0], "low": [0.018, 0.7, 30.0, 1.0, 0.25, 6.0],
        "high": [0.022, 1.3, 70.0, 3.0, 1.2, 10.0], "predictive_p": [np.nan] * 3 + [0.5] * 3,
        "prior_edge": [False] * 3 + edge})


def test_shared_fit_figure_marks_intervals_that_reach_the_prior_end():
    draws = pd.DataFrame({"gamma": [0.019, 0.021], "r0n/C": [0.9, 1.1], "B": [40.0, 60.0]})
    fig = figures.shared_fit_figure(_shared_table([False, True, False]), draws)
    ax = fig.axes[0]
    hollow = [line for line in ax.get_lines()
              if line.get_marker() == "o" and line.get_markerfacecolor() == "white"]
    assert [list(line.get_xdata()) for line in hollow] == [[1.0]]
    legend = [t.get_text() for t in ax.get_legend().get_texts()]
    assert "interval reaches the prior's end (a bound)" in legend
    # no bound: every marker filled, no such legend entry
    fig = figures.shared_fit_figure(_shared_table([False] * 3), draws)
    ax = fig.axes[0]
    assert not [line for line in ax.get_lines() if line.get_markerfacecolor() == "white"]
    assert ax.get_legend() is None


def test_engine_figure_labels_a_log_axis_that_spans_less_than_a_decade():
    """gamma's intervals on the demo lie between 0.01 and 0.05: no power of ten inside, so
    1-2-3-5 ticks carry the numbers (the axis was bare before)."""
    t = pd.DataFrame({"condition": ["a", "a", "b", "b"], "param": ["A", "gamma"] * 2,
                      "median": [1.5, 0.018, 9.0, 0.021], "low": [0.3, 0.012, 4.0, 0.016],
                      "high": [5.0, 0.038, 17.0, 0.034], "prior_only": [False] * 4,
                      "predictive_p": [0.5, 0.5, 0.4, 0.4]})
    fig = figures.engine_figure(t, ("A", "gamma"))
    fig.canvas.draw()
    for ax in fig.axes:
        lo, hi = ax.get_ylim()
        ticks = zip(ax.get_yticklabels(), ax.get_yticks(), strict=True)
        shown = [tick.get_text() for tick, v in ticks if lo <= v <= hi and tick.get_text()]
        assert len(shown) >= 2, (ax.get_title(), shown)
    plt.close(fig)
