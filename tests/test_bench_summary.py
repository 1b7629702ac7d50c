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
