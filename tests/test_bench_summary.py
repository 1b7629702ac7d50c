"""The benchmarks' Markdown summaries (benchmarks/_summary.py), without running them."""

from __future__ import annotations

import importlib.util

from conftest import REPO


def _summary_module():
    spec = importlib.util.spec_from_file_location("_summary", REPO / "benchmarks" / "_summary.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_summaries_are_written_atomically_and_joined_in_order(tmp_path):
    m = _summary_module()
    a = m.write_summary("bench_a", "A", "setup a", ["x: 1 ms", "y: 2x"], directory=tmp_path)
    m.write_summary("bench_b", "B", "setup b", ["z: 3 s"], directory=tmp_path)
    assert a.read_text() == "- **A** (`benchmarks/bench_a.py`): setup a\n  - x: 1 ms\n  - y: 2x\n"
    combined = m.write_combined(["bench_b", "bench_a"], loads=(0.5, None),
                                directory=tmp_path).read_text()
    assert combined.startswith("Measured by `make bench` (")
    assert "load average 0.5 over the run" in combined
    assert combined.index("**B**") < combined.index("**A**")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["bench_a.md", "bench_b.md",
                                                         "summary.md"]  # no temp files


def _time_demo_module():
    import sys

    sys.path.insert(0, str(REPO / "benchmarks"))  # time_demo imports _summary beside it
    try:
        spec = importlib.util.spec_from_file_location("time_demo",
                                                      REPO / "benchmarks" / "time_demo.py")
        module = importlib.util.module_from_spec(spec)
        sys.modules["time_demo"] = module  # its dataclass looks its module up there
        spec.loader.exec_module(module)
    finally:
        sys.path.remove(str(REPO / "benchmarks"))
    return module


def test_time_demo_alternates_abba_and_sums_each_side():
    m = _time_demo_module()
    assert m.order(1) == ["base", "head"]
    assert m.order(3) == ["base", "head", "head", "base", "base", "head"]
    runs = [m.Run("base", "b", 300.0, 60.0, 240.0), m.Run("head", "h", 420.0, 20.0, 400.0),
            m.Run("head", "h", 400.0, 20.0, 380.0), m.Run("base", "b", 340.0, 70.0, 270.0)]
    text = m.summary(runs, head="h", base="b", n_cores=2)
    # the ratios are of sums over each side's runs, not of single runs
    assert f"head / base: {820 / 640:.3f}" in text
    assert f"(no install), head / base: {780 / 510:.3f}" in text
    assert "| 2 | h | 7:00 | 0:20 | 6:40 |" in text
    # a run that wrote no demo time gives no demo ratio
    partial = [*runs[:3], m.Run("base", "b", 340.0, None, None)]
    assert "no install" not in m.summary(partial, head="h", base="b", n_cores=2)


def test_time_demo_runs_without_the_outer_make_or_venv(tmp_path, monkeypatch):
    m = _time_demo_module()
    monkeypatch.setenv("MAKEFLAGS", "BASE=x")
    monkeypatch.setenv("PATH", f"{REPO / '.venv' / 'bin'}{':'}/usr/bin")
    env = m.run_environment(tmp_path, "1-base")
    assert "MAKEFLAGS" not in env
    assert env["PATH"] == "/usr/bin"
    assert env["UV_CACHE_DIR"] == str(tmp_path / "1-base-uv-cache")
