"""The figures' shared style: markers, colours, rc settings, stamps, saving and checks.

Private to :mod:`gaitfractal.figures`. The paper's histogram figures mark slow walking
with a star, normal with a triangle and fast with a circle.
"""

from __future__ import annotations

import os
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
from numpy.typing import ArrayLike  # noqa: E402

from gaitfractal.conditions import PACES, check_pace  # noqa: E402
from gaitfractal.io import atomic_path  # noqa: E402

__all__ = ["COLORS", "MARKERS", "STYLE", "SYNTHETIC_NOTE", "save_figure"]

#: Markers of the paper's histogram figures.
MARKERS = {"slow": "*", "normal": "^", "fast": "o"}


COLORS = {"slow": "#1b6ca8", "normal": "#2a9d3f", "fast": "#c0392b"}


#: The style file of every figure (a path: use it with ``matplotlib.style.context``).
STYLE = str(Path(__file__).with_name("gaitfractal.mplstyle"))


SYNTHETIC_NOTE = "SYNTHETIC DATA (model-generated stand-in, not PhysioNet umwdb)"


def save_figure(fig, path: str | os.PathLike) -> None:
    """Save a matplotlib figure atomically, in the project's style, without timestamps.

    The style file (:data:`STYLE`) is applied at save time too, so its ``savefig.dpi``
    and font types (TrueType in PDF) take effect; the format follows the file's suffix.
    The file is written beside its target and moved into place
    (:func:`gaitfractal.io.atomic_path`), so an interrupted run leaves no partial figure.
    """
    path = Path(path)
    fmt = path.suffix.lstrip(".")
    metadata = {"pdf": {"CreationDate": None, "ModDate": None, "Producer": None},
                "png": {"Software": None}, "svg": {"Date": None}}.get(fmt, {})
    tmp = atomic_path(path)
    with plt.style.context(STYLE):
        fig.savefig(tmp, format=fmt, metadata=metadata)
    os.replace(tmp, path)


#: Marker sizes that make the three paper markers look equally large.
_MARKER_SIZE = {"*": 7.0, "^": 5.0, "o": 4.5}


#: Box behind in-axes text, so that data behind it stay visible.
_TEXT_BOX = {"boxstyle": "round,pad=0.3", "fc": "white", "ec": "0.8", "alpha": 0.8}


_LEGEND = {"framealpha": 0.85}


def _stamp(fig, synthetic: bool) -> None:
    if synthetic:
        fig.text(0.5, 0.995, SYNTHETIC_NOTE, ha="center", va="top", color="#b00020",
                 fontsize=8, fontweight="bold")


def _top(synthetic: bool) -> float:
    """Top of the layout rectangle: leave room for the synthetic-data stamp."""
    return 0.97 if synthetic else 1.0


def _check_columns(table: pd.DataFrame, columns: tuple[str, ...], name: str) -> None:
    if not isinstance(table, pd.DataFrame):
        raise ValueError(f"{name} needs a pandas DataFrame, got {type(table).__name__}.")
    missing = [c for c in columns if c not in table.columns]
    if missing:
        raise ValueError(f"{name}: table lacks columns {missing}; it has "
                         f"{list(table.columns)}.")
    if table.empty:
        raise ValueError(f"{name}: table is empty; pass at least one row.")


def _pearson(x: ArrayLike, y: ArrayLike) -> float:
    """Pearson correlation, NaN when undefined (fewer than 3 points or no spread)."""
    a = np.asarray(x, dtype=float)
    b = np.asarray(y, dtype=float)
    ok = np.isfinite(a) & np.isfinite(b)
    a, b = a[ok], b[ok]
    if a.size < 3 or np.ptp(a) == 0 or np.ptp(b) == 0:
        return float("nan")
    a = a - a.mean()
    b = b - b.mean()
    return float(np.sum(a * b) / np.sqrt(np.sum(a * a) * np.sum(b * b)))


def _gauss_pdf(x: np.ndarray, mu: float, sigma: float) -> np.ndarray:
    return np.exp(-0.5 * ((x - mu) / sigma) ** 2) / (np.sqrt(2.0 * np.pi) * sigma)



def _check_pace(pace: str) -> str:
    try:
        return check_pace(pace)
    except ValueError:
        raise ValueError(f"pace must be one of {PACES}, got {pace!r}.") from None
