"""Small trees laid out as PhysioNet documents gaitdb and gaitndd, with synthetic strides.

Nothing here is real data: the file names follow the documented naming (and the names
the databases' public file lists give), the columns follow the documented column lists,
and every number is drawn from a seeded generator. Each builder writes
``<root>/<database>/<version>/...`` (the layout of a mirror and of PhysioNet's
``files/`` tree) with a ``SHA256SUMS.txt`` in PhysioNet's format, and returns that folder.

gaitdb (Gait in Aging and Disease): at the top level, ``y<k>-<age>-si.txt`` (5 healthy
young adults), ``o<k>-<age>-si.txt`` (5 healthy old adults) and ``pd<k>-si.txt`` (5 with
Parkinson's disease), two columns (time of the heel strike ending the stride, stride
interval, s); the same records in WFDB form (a header and a ``.str`` stride annotation;
their record names are not documented, the text files' stems are assumed); the
``gait-data.tar`` / ``gait-data.tar.gz`` archives of the text files; ``LICENSE.txt``.
Healthy subjects walk 15 minutes, PD subjects 6.

gaitndd (Gait Dynamics in Neuro-Degenerative Disease): at the top level, for 16
``control``, 15 ``park``, 20 ``hunt`` and 13 ``als`` subjects, ``<name>.ts`` (13
tab-separated columns, ``formats.NDD_COLUMNS``), a WFDB header ``<name>.hea`` naming the
two force signals ``<name>.let`` and ``<name>.rit`` (300 Hz, 90000 samples: the 5-minute
walk), and ``subject-description.txt`` (tab-separated, ``MISSING`` where unknown).
"""

from __future__ import annotations

import hashlib
import io
import tarfile
from pathlib import Path

import numpy as np

from gaitfractal.data.databases import preset
from gaitfractal.data.physionet import format_sha256sums

from conftest import ar1_strides

#: The ages the young and old subjects' file names give (as the public file list has them).
GAITDB_AGES = {"y": (23, 29, 23, 21, 26), "o": (76, 74, 75, 77, 71)}
#: Mean stride (s) of each group's synthetic walks.
GAITDB_MEAN = {"y": 1.05, "o": 1.1, "pd": 1.15}
GAITNDD_MEAN = {"control": 1.1, "park": 1.15, "hunt": 1.2, "als": 1.3}
RECORDER_HZ = 300.0


def write_index(base: Path) -> None:
    """Write ``SHA256SUMS.txt`` for every file under ``base`` (PhysioNet's format)."""
    digests = {p.relative_to(base).as_posix(): hashlib.sha256(p.read_bytes()).hexdigest()
               for p in sorted(base.rglob("*")) if p.is_file() and p.name != "SHA256SUMS.txt"}
    (base / "SHA256SUMS.txt").write_text(format_sha256sums(digests))


def heel_strikes(rng: np.random.Generator, mean: float, seconds: float, *,
                 start: float = 0.6) -> np.ndarray:
    """Heel-strike times (s) of a correlated walk of ``seconds``, on the 300 Hz grid."""
    n = int(seconds / mean)
    t = start + np.cumsum(ar1_strides(rng, n, mean, cv=0.025))
    return np.round(t * RECORDER_HZ) / RECORDER_HZ


def gaitdb_names() -> dict[str, str]:
    """Record file name -> group code, as the documented naming gives them."""
    names = {f"{code}{k}-{age}-si.txt": code for code, ages in GAITDB_AGES.items()
             for k, age in enumerate(ages, start=1)}
    names.update({f"pd{k}-si.txt": "pd" for k in range(1, 6)})
    return names


def two_column(t: np.ndarray) -> str:
    """Two-column text (time, interval) of heel strikes ``t``; the first stride is dropped."""
    x = np.diff(t)
    return "".join(f"{a:.4f}\t{b:.4f}\n" for a, b in zip(t[1:], x, strict=True))


def build_gaitdb_like(root: Path, *, seed: int = 11, wfdb_copies: bool = True) -> Path:
    """Write a gaitdb-like tree at ``root/gaitdb/1.0.0`` and return that folder."""
    import wfdb

    rng = np.random.default_rng(seed)
    base = root / "gaitdb" / "1.0.0"
    base.mkdir(parents=True, exist_ok=True)
    texts = {}
    for name, code in gaitdb_names().items():
        seconds = 6 * 60 if code == "pd" else 15 * 60
        t = heel_strikes(rng, GAITDB_MEAN[code], seconds)
        texts[name] = two_column(t)
        (base / name).write_text(texts[name])
        if wfdb_copies:
            stem = name.removesuffix(".txt")
            samples = np.round(t * RECORDER_HZ).astype(int)
            wfdb.wrann(stem, "str", samples, symbol=["N"] * samples.size, fs=RECORDER_HZ,
                       write_dir=str(base))
            (base / f"{stem}.hea").write_text(f"{stem} 0 300 {samples[-1] + 300}\n")
    for archive, mode in (("gait-data.tar", "w"), ("gait-data.tar.gz", "w:gz")):
        buf = io.BytesIO()
        with tarfile.open(fileobj=buf, mode=mode) as tar:
            for name, text in texts.items():
                data = text.encode()
                info = tarfile.TarInfo(f"gait-data/{name}")
                info.size = len(data)
                tar.addfile(info, io.BytesIO(data))
        (base / archive).write_bytes(buf.getvalue())
    (base / "LICENSE.txt").write_text("Open Data Commons Attribution License (test stand-in)\n")
    write_index(base)
    return base


def gaitndd_names() -> dict[str, str]:
    """Record name -> group code (16 control, 15 park, 20 hunt, 13 als)."""
    groups = preset("gaitndd")["groups"]
    return {f"{code}{k}": code for code, spec in groups.items()
            for k in range(1, spec.count + 1)}


def ndd_lines(rng: np.random.Generator, mean: float, seconds: float = 290.0) -> str:
    """The 13 tab-separated columns of a gaitndd ``.ts`` file for one synthetic walk."""
    t = heel_strikes(rng, mean, seconds, start=1.1)
    left = np.diff(np.concatenate([[t[0] - mean], t]))
    right = np.round(left * (1 + 0.01 * rng.standard_normal(left.size)) * RECORDER_HZ) \
        / RECORDER_HZ
    swing_l, swing_r = 0.37 * left, 0.37 * right
    stance_l, stance_r = left - swing_l, right - swing_r
    double = 0.21 * left
    cols = [t, left, right, swing_l, swing_r, 100 * swing_l / left, 100 * swing_r / right,
            stance_l, stance_r, 100 * stance_l / left, 100 * stance_r / right, double,
            100 * double / left]
    return "".join("\t".join(f"{v:.4f}" for v in row) + "\n" for row in zip(*cols, strict=True))


def build_gaitndd_like(root: Path, *, seed: int = 13) -> Path:
    """Write a gaitndd-like tree at ``root/gaitndd/1.0.0`` and return that folder."""
    rng = np.random.default_rng(seed)
    base = root / "gaitndd" / "1.0.0"
    base.mkdir(parents=True, exist_ok=True)
    description = ["\tGROUP\tAGE(YRS)\tHEIGHT(meters)\tWeight(kg)\tgender\tGaitSpeed(m/sec)"
                   "\tDuration/Severity"]
    for name, code in gaitndd_names().items():
        (base / f"{name}.ts").write_text(ndd_lines(rng, GAITNDD_MEAN[code]))
        (base / f"{name}.hea").write_text(
            f"{name} 2 300 90000\n{name}.let 16 1000 12 0 0 0 0 left foot force\n"
            f"{name}.rit 16 1000 12 0 0 0 0 right foot force\n")
        for suffix in (".let", ".rit"):
            (base / f"{name}{suffix}").write_bytes(rng.integers(0, 255, 64, np.uint8).tobytes())
        age = "MISSING" if name == "hunt3" else str(int(rng.integers(40, 80)))
        description.append(f"{name}\t{code}\t{age}\t1.7\t70\tm\t1.2\t"
                           f"{'MISSING' if code == 'control' else '3'}")
    (base / "subject-description.txt").write_text("\n".join(description) + "\n")
    (base / "LICENSE.txt").write_text("Open Data Commons Attribution License (test stand-in)\n")
    write_index(base)
    return base


def listed_paths(base: Path) -> list[str]:
    """The paths SHA256SUMS.txt lists, as a download's MANIFEST.tsv would."""
    return [line.split("  ", 1)[1] for line in (base / "SHA256SUMS.txt").read_text().splitlines()]
