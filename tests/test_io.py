"""Writing outputs: atomic tables, and figures saved in the project's style."""

from __future__ import annotations

import io
import struct
import sys

import matplotlib

matplotlib.use("Agg")
import pandas as pd  # noqa: E402
import pytest  # noqa: E402

from gaitfractal.figures import holder_histogram_figure, save_figure  # noqa: E402
from gaitfractal.io import (  # noqa: E402
    exit_job,
    read_handoff,
    read_table,
    write_handoff,
    write_table,
)


def panels():
    import numpy as np

    from gaitfractal.estimators import gaussian_fit

    rng = np.random.default_rng(0)
    return {pace: gaussian_fit(rng.normal(c, 0.06, 500), bin_width=0.02)
            for pace, c in (("slow", 0.1), ("normal", -0.1), ("fast", 0.0))}


def png_size(path):
    head = path.read_bytes()[:24]
    assert head[:8] == b"\x89PNG\r\n\x1a\n"
    return struct.unpack(">II", head[16:24])


def test_png_is_saved_at_the_styles_dpi(tmp_path):
    fig = holder_histogram_figure(panels(), title="t")
    save_figure(fig, tmp_path / "f.png")
    width, height = fig.get_size_inches()
    assert png_size(tmp_path / "f.png") == (round(150 * width), round(150 * height))


def test_pdf_embeds_truetype_fonts_and_no_timestamp(tmp_path):
    save_figure(holder_histogram_figure(panels(), title="Hölder"), tmp_path / "f.pdf")
    pdf = (tmp_path / "f.pdf").read_bytes()
    assert b"/FontFile2" in pdf  # Type 42: the TrueType program is embedded
    assert b"/Subtype /Type3" not in pdf
    assert b"/CreationDate" not in pdf


def test_same_figure_gives_the_same_bytes(tmp_path):
    for name in ("a", "b"):
        save_figure(holder_histogram_figure(panels(), title="t"), tmp_path / f"{name}.png")
        save_figure(holder_histogram_figure(panels(), title="t"), tmp_path / f"{name}.pdf")
    for ext in ("png", "pdf"):
        assert (tmp_path / f"a.{ext}").read_bytes() == (tmp_path / f"b.{ext}").read_bytes()


def test_tables_round_trip_with_text_subjects_and_no_temporary_left(tmp_path):
    t = pd.DataFrame({"subject": ["01", "2"], "x": [0.1, 1 / 3]})
    write_table(t, tmp_path / "t.tsv")
    back = read_table(tmp_path / "t.tsv")
    assert back.subject.tolist() == ["01", "2"]
    assert back.x.iloc[1] == float("%.10g" % (1 / 3))
    assert [p.name for p in tmp_path.iterdir()] == ["t.tsv"]


def test_a_handoff_reads_back_equal_with_no_temporary_left(tmp_path):
    import numpy as np

    obj = {"samples": np.random.default_rng(1).normal(size=(50, 4)),
           "summary": pd.DataFrame({"param": ["gamma"], "median": [0.02]}),
           "covariance": {"slow-free": "data"}}
    write_handoff(obj, tmp_path / "fit.pickle")
    back = read_handoff(tmp_path / "fit.pickle")
    assert np.array_equal(back["samples"], obj["samples"])  # the same floats, bit for bit
    pd.testing.assert_frame_equal(back["summary"], obj["summary"])
    assert back["covariance"] == obj["covariance"]
    assert [p.name for p in tmp_path.iterdir()] == ["fit.pickle"]


def test_stamps_read_back_as_text_even_when_all_digits(tmp_path):
    t = pd.DataFrame({"settings_hash": ["0123456789012345", "00ab"], "commit": ["0001", "x"]})
    write_table(t, tmp_path / "t.tsv")
    back = read_table(tmp_path / "t.tsv")
    assert back.settings_hash.tolist() == ["0123456789012345", "00ab"]
    assert back.commit.tolist() == ["0001", "x"]


def test_exit_job_writes_the_reason_to_the_log_and_the_console(capfd, monkeypatch) -> None:
    # a job's stderr is its log; the console is the process's own error stream
    log = io.StringIO()
    monkeypatch.setattr(sys, "stderr", log)
    with pytest.raises(SystemExit) as exit_info:
        exit_job("error in the fit of umwdb", ValueError("no subjects in condition slow-free"))
    assert exit_info.value.code == 1
    assert log.getvalue() == "error: no subjects in condition slow-free\n"
    console = capfd.readouterr().err
    assert console == "\nerror in the fit of umwdb:\nno subjects in condition slow-free\n"
    assert "Traceback" not in console
