"""Case names: a case is named from what it changes with respect to the base case
(``platform.mass=26.28`` → ``platform_mass-26.28``), so a case shared by several sweeps is one
file."""

from __future__ import annotations

import json
import re
from typing import Any

from ..errors import ConfigError

#: What a case or sweep name may hold: the case schema's ``name`` (it becomes a file name).
CASE_NAME = re.compile(r"^[A-Za-z0-9_.-]+$")

BASE = "base"
"""Name of the base case."""


def _override(key: str, value) -> str:
    """``key=value`` as :func:`~elastokin.model.settings.apply_overrides` reads it: strings verbatim (read
    as YAML 1.2 like ``--set``, so ``1e-4`` is a number), anything else as JSON."""
    return f"{key}={value if isinstance(value, str) else json.dumps(value)}"


def format_value(value) -> str:
    """A parameter value as it appears in a case name: numbers to 6 significant digits, a
    positive exponent without its sign (a case name holds no '+').

    >>> format_value(26.28), format_value(0.016), format_value(0.30000000000000004), format_value(5)
    ('26.28', '0.016', '0.3', '5')
    >>> format_value(2.06e11), format_value(5e-05)
    ('2.06e11', '5e-05')
    """
    if isinstance(value, bool):
        return str(value).lower()
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        return f"{value:.6g}".replace("e+", "e")
    text = str(value)
    if not CASE_NAME.match(text):
        raise ConfigError(f"sweep value {value!r}: expected a number or a name of letters, "
                          "digits, '_', '.', '-' (it becomes part of a file name)")
    return text


def case_name(changes: dict[str, Any]) -> str:
    """The case name of the changes ``{dotted key: value}`` to the base case (sorted by key).

    >>> case_name({}), case_name({"platform.mass": 26.28})
    ('base', 'platform_mass-26.28')
    >>> case_name({"materials.platform": "steel", "materials.links": "copper"})
    'materials_links-copper__materials_platform-steel'
    """
    if not changes:
        return BASE
    return "__".join(f"{key.replace('.', '_')}-{format_value(value)}"
                     for key, value in sorted(changes.items()))


def _get(settings, key: str):
    node = settings
    for part in key.split("."):
        if isinstance(node, list) and part.lstrip("-").isdigit() and \
                -len(node) <= int(part) < len(node):
            node = node[int(part)]
        elif isinstance(node, dict) and part in node:
            node = node[part]
        else:
            return _MISSING
    return node


_MISSING = object()
