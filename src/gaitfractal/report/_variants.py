"""The variants of the sensitivity analysis (config ``sensitivity_variants``), parsed and
checked: the workflow reads them when it is parsed, so this module stays light (no
pandas, no estimators); :mod:`gaitfractal.report.sensitivity` does the analysis.

Examples
--------
>>> [v.name for v in parse_variants("holder_s_lo=3,clean_method=sd")]
['default', 'holder_s_lo=3', 'clean_method=sd']
>>> parse_variants("holder_s_l0=3")  # doctest: +ELLIPSIS
Traceback (most recent call last):
...
ValueError: sensitivity variant 'holder_s_l0=3': unknown key 'holder_s_l0' (did you mean...
"""

from __future__ import annotations

import difflib
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, fields
from typing import Any

from gaitfractal._config import cli_value
from gaitfractal.settings import AnalysisSettings, CleaningSettings, SensitivitySettings

__all__ = ["DEFAULT", "VARIANT_KEYS", "Variant", "parse_variants"]

#: Name of the variant that changes nothing (the run's own settings).
DEFAULT = "default"

#: Config keys a variant may change: those of the Hölder estimator (not DFA's: alpha is
#: not recomputed) and of the cleaning (recorder_hz acts on the model series only).
VARIANT_KEYS: tuple[str, ...] = tuple(
    [AnalysisSettings.config_key(f.name) for f in fields(AnalysisSettings)
     if AnalysisSettings.config_key(f.name).startswith("holder_")]
    + [CleaningSettings.config_key(f.name) for f in fields(CleaningSettings)])


@dataclass(frozen=True)
class Variant:
    """One setting of the sensitivity analysis: ``key`` set to ``value`` (text as given).

    The default variant has ``key`` and ``value`` empty and changes nothing.
    """

    name: str
    key: str = ""
    value: str = ""

    def config(self, base: Mapping[str, Any]) -> dict[str, Any]:
        """The flat configuration of the variant: ``base`` with its one key changed (a
        number given as text becomes a number, as on the command line)."""
        return {**base, self.key: cli_value(self.value)} if self.key else dict(base)

    def settings(self, base: Mapping[str, Any]) -> tuple[CleaningSettings, AnalysisSettings]:
        """The variant's cleaning and estimator settings (``recorder_hz`` not resolved:
        pass the cleaning through :func:`gaitfractal.data.cleaning_for`)."""
        cfg = self.config(base)
        return CleaningSettings.from_config(cfg), AnalysisSettings.from_config(cfg)


def parse_variants(spec: str | Sequence[str] | None = None, *,
                   base: Mapping[str, Any] | None = None) -> list[Variant]:
    """The default variant followed by those of a ``key=value,...`` specification.

    Parameters
    ----------
    spec : str or sequence of str, optional
        Comma-separated ``key=value`` items (or a list of them); default: the
        ``sensitivity_variants`` default of :class:`~gaitfractal.settings.SensitivitySettings`.
    base : mapping, optional
        The run's flat configuration: each variant must build valid settings from it.

    Returns
    -------
    list of Variant
        ``default`` first, then one per item, named ``key=value``.

    Raises
    ------
    ValueError
        An item that is not ``key=value``, a key no variant may change (named, with the
        close ones and the allowed ones), a value its settings reject, or a duplicate.
    """
    if spec is None:
        spec = SensitivitySettings().variants
    items = spec.split(",") if isinstance(spec, str) else list(spec)
    base = dict(base or {})
    out = [Variant(DEFAULT)]
    seen: dict[tuple[str, object], str] = {}
    for raw in (i.strip() for i in items):
        if not raw:
            continue
        key, sep, value = (s.strip() for s in raw.partition("="))
        if not sep or not key or not value:
            raise ValueError(f"sensitivity variant {raw!r} is not key=value")
        if key not in VARIANT_KEYS:
            close = difflib.get_close_matches(key, VARIANT_KEYS, n=1, cutoff=0.75)
            hint = f" (did you mean {' or '.join(close)}?)" if close else ""
            raise ValueError(f"sensitivity variant {raw!r}: unknown key {key!r}{hint}; a "
                             f"variant may change one of {', '.join(VARIANT_KEYS)}")
        variant = Variant(f"{key}={value}", key, value)
        try:
            cleaning, analysis = variant.settings(base)
        except ValueError as err:
            raise ValueError(f"sensitivity variant {raw!r}: {err}") from None
        group = cleaning if key in CleaningSettings.subset({key: 0}) else analysis
        name = next(f.name for f in fields(group) if group.config_key(f.name) == key)
        coerced = getattr(group, name)
        if (key, coerced) in seen:
            raise ValueError(f"sensitivity variant {raw!r} repeats {seen[key, coerced]!r}")
        seen[key, coerced] = raw
        out.append(variant)
    return out
