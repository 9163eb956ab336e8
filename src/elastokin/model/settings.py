"""Reading configurations: YAML files and ``--set`` overrides, into plain data.

Files are read defensively (a regular file of at most :data:`MAX_FILE_BYTES`, UTF-8), parsed
with a loader that refuses aliases, duplicate keys and deep nesting, and every error is one line
(:class:`~elastokin.errors.ConfigError`) that never repeats more than a few dozen characters of
the input. Validation against the case schema is :mod:`elastokin.model.config`'s.
"""

from __future__ import annotations

import copy
import re
from functools import lru_cache
from pathlib import Path
from typing import Any

import yaml

from ..errors import ConfigError


def _key(path) -> str:
    """A dotted key for a message; a key with control characters is shown escaped, so that
    the message stays one line."""
    return ".".join(str(p).encode("unicode_escape").decode("ascii") if any(
        ord(c) < 32 or ord(c) == 127 for c in str(p)) else str(p) for p in path) or "<top level>"


MAX_FILE_BYTES = 1 << 20
"""The largest configuration file read (1 MiB; the reference case is 4 kB)."""
MAX_DEPTH = 32
"""The deepest nesting of lists and mappings accepted in a configuration."""


class _Loader(yaml.SafeLoader):
    """YAML loader for configurations: ``1e-4`` and ``72.0e9`` read as numbers (YAML 1.2), not
    strings; no aliases (so no expansion: an alias bomb stops at the first ``*``), no duplicate
    keys (the last one would win in silence), at most :data:`MAX_DEPTH` levels of nesting."""

    def compose_node(self, parent, index):
        if self.check_event(yaml.AliasEvent):
            event = self.peek_event()
            raise ConfigError(f"line {event.start_mark.line + 1}: aliases (*{event.anchor}) are "
                              "not allowed in a configuration; write the value out")
        self._depth = getattr(self, "_depth", 0) + 1
        try:
            if self._depth > MAX_DEPTH:
                mark = self.peek_event().start_mark
                raise ConfigError(f"line {mark.line + 1}: nested deeper than {MAX_DEPTH} levels")
            return super().compose_node(parent, index)
        finally:
            self._depth -= 1

    def construct_mapping(self, node, deep=False):
        seen = set()
        for key_node, _ in node.value:
            key = self.construct_object(key_node, deep=True)
            try:
                duplicate = key in seen
            except TypeError:        # an unhashable key: the base class refuses it
                break
            if duplicate:
                raise ConfigError(f"line {key_node.start_mark.line + 1}: duplicate key "
                                  f"{_short(key)} (the last one would silently win)")
            seen.add(key)
        return super().construct_mapping(node, deep=deep)


_Loader.add_implicit_resolver(
    "tag:yaml.org,2002:float",
    re.compile(r"""^[-+]?(?:[0-9][0-9_]*)(?:\.[0-9_]*)?[eE][-+]?[0-9]+$"""),
    list("-+0123456789"),
)


def _short(value, limit: int = 60) -> str:
    """``repr(value)``, cut to ``limit`` characters: an error message never dumps a document."""
    text = repr(value)
    return text if len(text) <= limit else text[:limit - 1] + "…"


def load_yaml(text: str):
    """Parse YAML text with numbers in exponent notation read as floats; refuse aliases,
    duplicate keys and deep nesting (:class:`ConfigError`, one line)."""
    return yaml.load(text, Loader=_Loader)


def plain_copy(data):
    """A copy of settings data (mappings, lists and scalars, as YAML reads them): the same as
    ``copy.deepcopy`` for such trees, about ten times faster (a study copies its base settings
    three times a case; 10,000 cases spent 15 s in deepcopy). Anything else is deep-copied."""
    if isinstance(data, dict):
        return {key: plain_copy(value) for key, value in data.items()}
    if isinstance(data, list):
        return [plain_copy(value) for value in data]
    if data is None or isinstance(data, (str, int, float, bool)):
        return data
    return copy.deepcopy(data)


@lru_cache(maxsize=4096)
def _yaml_value(text: str):
    # a sweep's cases repeat a few values many times: each text is parsed once
    return load_yaml(text)


def parse_override(text: str) -> tuple[list[str], Any]:
    """Split ``"dotted.key=value"``; the value is read as YAML (``0.002``, ``[1, 2]``, ``auto``)."""
    key, sep, value = text.partition("=")
    if not sep or not key.strip():
        raise ConfigError(f"--set: expected dotted.key=value, got {text!r}")
    try:
        parsed = plain_copy(_yaml_value(value))   # a copy: the cached value is shared
    except ConfigError as exc:
        raise ConfigError(f"--set {_key(key.strip().split('.'))}: {exc}") from None
    except yaml.YAMLError as exc:
        raise ConfigError(f"--set {_key(key.strip().split('.'))}: value {_short(value)} is not "
                          "valid YAML "
                          f"({getattr(exc, 'problem', None) or 'unreadable'})") from None
    return key.strip().split("."), parsed


def apply_overrides(settings: dict, overrides: list[str] | tuple[str, ...]) -> dict:
    """A copy of ``settings`` with each ``dotted.key=value`` override applied.

    List items are addressed by their index, e.g. ``mechanism.limbs.0.base_point=[0, -0.5, 0]``.
    """
    result = plain_copy(settings)
    for text in overrides:
        path, value = parse_override(text)
        node = result
        for depth, part in enumerate(path[:-1]):
            node = _child(node, part, path[: depth + 1], create=True)
        last = path[-1]
        if isinstance(node, list):
            node[_index(node, last, path)] = value
        elif isinstance(node, dict):
            node[last] = value
        else:
            raise ConfigError(f"--set {_key(path)}: {_key(path[:-1])} is not a mapping")
    return result


def _index(node: list, part: str, path: list[str]) -> int:
    if not part.lstrip("-").isdigit() or not -len(node) <= int(part) < len(node):
        raise ConfigError(f"--set {_key(path)}: expected a list index in "
                          f"0..{len(node) - 1}, got {part!r}")
    return int(part)


def _child(node, part: str, path: list[str], create: bool):
    if isinstance(node, list):
        return node[_index(node, part, path)]
    if isinstance(node, dict):
        if part not in node and create:
            node[part] = {}
        return node[part]
    raise ConfigError(f"--set {_key(path)}: {_key(path[:-1])} is not a mapping")


def read_settings(path: str | Path) -> dict:
    """Read a YAML configuration file into plain data (no validation): a regular file of at
    most :data:`MAX_FILE_BYTES`, UTF-8, without aliases or duplicate keys."""
    path = Path(path)
    where = f"configuration file {str(path)!r}"
    if not path.exists():
        raise ConfigError(f"{where} does not exist")
    if path.is_dir():
        raise ConfigError(f"{where} is a directory; expected a YAML file")
    if not path.is_file():
        raise ConfigError(f"{where} is not a regular file (a device or a pipe); expected a YAML "
                          "file")
    size = path.stat().st_size
    if size > MAX_FILE_BYTES:
        raise ConfigError(f"{where} is larger than {MAX_FILE_BYTES >> 20} MiB ({size} bytes); "
                          "expected a configuration")
    try:
        text = path.read_bytes().decode("utf-8")
    except UnicodeDecodeError as exc:
        raise ConfigError(f"{where} is not UTF-8 text (byte {exc.start})") from None
    try:
        return load_yaml(text)
    except ConfigError as exc:
        raise ConfigError(f"{where}: {exc}") from None
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        at = f" at line {mark.line + 1}" if mark else ""
        raise ConfigError(f"{where} is not valid YAML{at}") from None
