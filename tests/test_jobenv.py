"""The jobs' environment (glibc's allocator keeping large blocks): what it sets, that the
Snakefile's jobs inherit it, and that it leaves the numbers alone."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

from gaitfractal._jobenv import MALLOC_TUNABLES, job_environment

ROOT = Path(__file__).resolve().parents[1]


def test_the_tunables_are_added_after_the_users_own_and_never_replace_them():
    env = job_environment({"GLIBC_TUNABLES": "glibc.malloc.mmap_threshold=1:glibc.x=2"},
                          platform="linux")
    items = env["GLIBC_TUNABLES"].split(":")
    assert items[:2] == ["glibc.malloc.mmap_threshold=1", "glibc.x=2"]
    trim = MALLOC_TUNABLES["glibc.malloc.trim_threshold"]
    assert items[2:] == [f"glibc.malloc.trim_threshold={trim}"]
    fresh = job_environment({}, platform="linux")["GLIBC_TUNABLES"]
    assert fresh == ":".join(f"{k}={v}" for k, v in MALLOC_TUNABLES.items())
    again = job_environment({"GLIBC_TUNABLES": fresh}, platform="linux")
    assert again == {"GLIBC_TUNABLES": fresh}
    assert job_environment({}, platform="darwin") == {}


def test_the_snakefile_gives_its_jobs_the_environment():
    text = (ROOT / "Snakefile").read_text()
    assert "os.environ.update(job_environment())" in text


_CHILD = """
import numpy as np
from gaitfractal.data import cleaning_for
from gaitfractal.estimators import process
from gaitfractal.settings import AnalysisSettings, CleaningSettings
x = 1.0 + 0.03 * np.random.default_rng(4).standard_normal(2500)
s = process(x, cleaning_for("synthetic", CleaningSettings()), AnalysisSettings(),
            simulated=True).summary
print(repr(sorted(s.items())))
"""


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="glibc's tunables: Linux only")
def test_a_series_statistics_are_byte_identical_with_and_without_the_tunables():
    plain = {k: v for k, v in os.environ.items() if k != "GLIBC_TUNABLES"}
    outs = [subprocess.run([sys.executable, "-c", _CHILD], env=env, check=True,
                           capture_output=True, text=True).stdout
            for env in (plain, {**plain, **job_environment(plain)})]
    assert outs[0] == outs[1] and "h0" in outs[0]
