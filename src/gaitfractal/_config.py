"""Flat configuration keys to typed, frozen settings fields.

A settings group (:class:`gaitfractal.settings.AnalysisSettings`, ...) is a frozen
dataclass deriving from :class:`ConfigGroup`: each field maps to one flat config key (the
group's prefix plus the field's name, or the field's name alone for a field marked
``unprefixed`` in its metadata (:func:`setting`)), and a value from
YAML or from ``--config key=value`` is converted to the type of the field's default
(:func:`coerce`). :func:`check_config` lists a configuration's problems against its JSON
schema and its groups. The groups themselves are in :mod:`gaitfractal.settings`.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping, Sequence
from dataclasses import asdict, fields
from typing import Any, ClassVar

__all__ = ["ConfigGroup", "check_config", "coerce", "setting", "show_default"]


def setting(default: Any, *, unprefixed: bool = False, item: type | None = None) -> Any:
    """A settings field with its default and what the configuration needs to know of it.

    ``unprefixed``: the field's config key is its name alone, not the group's prefix plus
    its name (``recorder_hz`` among the ``clean_*`` keys); ``item``: the type of a list's
    items.

    Examples
    --------
    >>> setting(3, unprefixed=True).metadata["unprefixed"]
    True
    """
    metadata: dict[str, Any] = {}
    if unprefixed:
        metadata["unprefixed"] = True
    if item is not None:
        metadata["item"] = item
    return dataclasses.field(default=default, metadata=metadata)


def coerce(default: Any, value: Any, item: type | None) -> Any:
    """Convert a config value to the type of the field's default (``item``: the type of
    a list's items).

    Examples
    --------
    >>> coerce(0.5, "3", None), coerce(False, "True", None), coerce((), "1, 2", int)
    (3.0, True, (1, 2))
    """
    if isinstance(default, bool):
        if isinstance(value, str):
            return value.strip().lower() == "true"
        return bool(value)
    if isinstance(default, tuple):
        if isinstance(value, str):
            # "" is an empty list of numbers (a list of strings keeps its one empty item)
            parts = value.split(",") if value.strip() or item in (None, str) else []
        else:  # a list, or one number (``--config key=3000`` arrives as an int)
            parts = list(value) if isinstance(value, list | tuple) else [value]
        return tuple((item or str)(p.strip() if isinstance(p, str) else p) for p in parts)
    if default is None:
        return value
    return type(default)(value)


def show_default(default: Any) -> str:
    """A default as a user would type it on the command line."""
    return ",".join(map(str, default)) if isinstance(default, tuple) else repr(default)


class ConfigGroup:
    """Mixin: a frozen dataclass whose fields map to flat config keys."""

    #: Prefix of the config keys (``holder_`` for field ``s_lo`` -> ``holder_s_lo``); a
    #: field marked ``unprefixed`` (:func:`setting`) has its name as its key.
    PREFIX: ClassVar[str] = ""

    @classmethod
    def config_key(cls, name: str) -> str:
        """The flat config key of field ``name``: the prefix plus the name, or the name
        alone for an ``unprefixed`` field."""
        f = {f.name: f for f in fields(cls)}[name]  # type: ignore[arg-type]
        return name if f.metadata.get("unprefixed") else cls.PREFIX + name

    @classmethod
    def from_config(cls, config: Mapping[str, Any]):
        """Build from flat keys; a key that is absent keeps the field's default."""
        values = {}
        for f in fields(cls):  # type: ignore[arg-type]
            key = cls.config_key(f.name)
            if key in config:
                default = f.default if f.default is not dataclasses.MISSING else f.default_factory()
                try:
                    values[f.name] = coerce(default, config[key], f.metadata.get("item"))
                except (TypeError, ValueError):
                    item = f.metadata.get("item")
                    kind = (f"a comma-separated list of {(item or str).__name__} values"
                            if isinstance(default, tuple) else type(default).__name__)
                    raise ValueError(f"config key {key}={config[key]!r} is not {kind} "
                                     f"(default: {show_default(default)})") from None
        return cls(**values)

    @classmethod
    def subset(cls, config: Mapping[str, Any]) -> dict[str, Any]:
        """The group's keys of ``config`` (what a rule passes as its param)."""
        keys = [cls.config_key(f.name) for f in fields(cls)]  # type: ignore[arg-type]
        return {k: config[k] for k in keys if k in config}

    def as_dict(self) -> dict[str, Any]:
        return asdict(self)  # type: ignore[call-overload]


def check_config(config: Mapping[str, Any], schema: Mapping[str, Any],
                 groups: Sequence[type[ConfigGroup]] = ()) -> list[str]:
    """One line per problem of a flat configuration against its JSON schema.

    Unknown keys get a "did you mean" from the known ones; a bad value names its key, the
    value, what is allowed and the key's description. When the schema finds nothing, each
    of ``groups`` is built from the configuration, so that a list key that does not parse
    is named too.

    Examples
    --------
    >>> schema = {"type": "object", "additionalProperties": False,
    ...           "properties": {"holder_s_lo": {"type": "number", "minimum": 1}}}
    >>> check_config({"holder_s_l0": 2}, schema)
    ["unknown config key 'holder_s_l0' (did you mean holder_s_lo?)"]
    >>> check_config({"holder_s_lo": 0.5}, schema)[0].startswith("config key holder_s_lo=0.5")
    True
    """
    import difflib

    import jsonschema

    known = schema.get("properties", {})
    problems = []
    for key in sorted(set(config) - set(known)):
        close = difflib.get_close_matches(key, list(known), n=3, cutoff=0.6)
        hint = f" (did you mean {' or '.join(close)}?)" if close else (
            "; the keys are described in workflow/schemas/config.schema.yaml")
        problems.append(f"unknown config key {key!r}{hint}")
    validator = jsonschema.Draft202012Validator({**schema, "additionalProperties": True})
    for err in sorted(validator.iter_errors(dict(config)), key=lambda e: list(e.path)):
        key = err.path[0] if err.path else None
        if key is None:
            problems.append(f"config: {err.message}")
            continue
        desc = known.get(key, {}).get("description", "")
        allowed = known.get(key, {}).get("enum")
        what = f"must be one of {allowed}" if allowed else err.message.removeprefix(
            f"{config[key]!r} ")
        problems.append(f"config key {key}={config[key]!r}: {what}"
                        + (f" ({desc})" if desc else ""))
    if not problems:
        for group in groups:
            try:
                group.from_config(config)
            except ValueError as err:
                problems.append(str(err))
    return problems
