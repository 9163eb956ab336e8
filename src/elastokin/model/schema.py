"""Plain data against a JSON schema, with one-line errors.

The first violation becomes one :class:`~elastokin.errors.ConfigError` naming the dotted key, the
value given (cut short) and what was expected. Types are exact (2.0 is not an integer, ``true``
is not a number), and before the schema every number must be finite and no string may hold a
control character — rules a schema cannot state.
"""

from __future__ import annotations

import math
from typing import Any

import jsonschema

from ..errors import ConfigError
from .settings import _key, _short


def _describe(error: jsonschema.ValidationError) -> str:
    """One line: the key, the value given and what was expected."""
    key, value, rule, expected = (
        _key(error.absolute_path), error.instance, error.validator, error.validator_value
    )
    shown = _short(value)
    if rule == "additionalProperties":
        extra = sorted(set(value) - set(error.schema.get("properties", {})))
        known = ", ".join(sorted(error.schema.get("properties", {})))
        return f"{key}: unknown key {extra[0]!r}; expected one of: {known}"
    if rule == "required":
        missing = [k for k in expected if k not in value]
        return f"{key}: missing key {missing[0]!r}"
    if rule == "const":
        return f"{key}: expected {expected!r}, got {shown}"
    if rule == "enum":
        return f"{key}: expected one of {', '.join(map(repr, expected))}, got {shown}"
    if rule == "type":
        if isinstance(expected, list):          # ["number", "null"]: "a number or null"
            names = [("a " if t in ("number", "integer", "string") else "") + t for t in expected]
            expected = " or ".join(names)
        return f"{key}: expected {expected}, got {shown}"
    if rule in ("minimum", "exclusiveMinimum", "maximum", "exclusiveMaximum"):
        relation = {"minimum": ">=", "exclusiveMinimum": ">", "maximum": "<=",
                    "exclusiveMaximum": "<"}[rule]
        return f"{key}: expected a number {relation} {expected}, got {shown}"
    if rule in ("minItems", "maxItems"):
        return f"{key}: expected a list of {'at least' if rule == 'minItems' else 'at most'} "\
               f"{expected} items, got {shown}"
    if rule == "oneOf" and key.endswith("frequencies"):
        return f"{key}: expected 'auto' or a list of two positive frequencies in Hz, got {shown}"
    if rule == "oneOf" and key.endswith("chunk_size"):
        return f"{key}: expected 'auto' or an integer >= 1, got {shown}"
    if rule in ("oneOf", "anyOf") and error.context:
        # the alternative that came closest: one whose type matched (its error is not a type
        # mismatch), and within it the deepest error, described at its own key
        # (a value of the right type that misses a constant alternative, 0 for 'cowper' or
        # a number, is told against the alternative of its type)
        matched = ([e for e in error.context if e.validator not in ("type", "const", "enum")]
                   or [e for e in error.context if e.validator != "type"]
                   or list(error.context))
        return _describe(max(matched, key=lambda e: len(e.absolute_path)))
    if rule == "minProperties":
        return f"{key}: expected at least {expected} entr{'y' if expected == 1 else 'ies'}, " \
               f"got {shown}"
    if rule == "pattern":
        return f"{key}: expected a name of letters, digits, '_', '.', '-', got {shown}"
    if rule == "uniqueItems":
        return f"{key}: expected distinct items, got {shown}"
    return f"{key}: {_short(error.message, 200)}"


def _is_integer(_checker, value) -> bool:
    return isinstance(value, int) and not isinstance(value, bool)


def _is_number(_checker, value) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool)


_Validator = jsonschema.validators.extend(
    jsonschema.Draft202012Validator,
    type_checker=jsonschema.Draft202012Validator.TYPE_CHECKER.redefine_many(
        {"integer": _is_integer, "number": _is_number}))
"""The schema's validator with exact types: 2.0 is not an integer, True is not a number."""

_KINDS = {type(None): "nothing (an empty document)", list: "a list", str: "a string",
          int: "a number", float: "a number", bool: "a boolean"}


def check_values(node, path=()) -> None:
    """Refuse what no schema rule catches, anywhere in a configuration: NaN and ±inf (every
    number must be finite), control characters in strings and keys."""
    if isinstance(node, float) and not math.isfinite(node):
        raise ConfigError(f"{_key(path)}: expected a finite number, got {node!r}")
    if isinstance(node, str) and any(ord(c) < 32 or ord(c) == 127 for c in node):
        raise ConfigError(f"{_key(path)}: expected a name without control characters, got "
                          f"{_short(node)}")
    if isinstance(node, dict):
        for key, value in node.items():
            check_values(key, (*path, key))
            check_values(value, (*path, key))
    elif isinstance(node, list):
        for k, value in enumerate(node):
            check_values(value, (*path, k))




_VALIDATORS: dict[int, Any] = {}


def _validator(schema: dict):
    """One validator a schema (the schemas are cached, so their identity is stable)."""
    if id(schema) not in _VALIDATORS:
        _VALIDATORS[id(schema)] = (schema, _Validator(schema))
    return _VALIDATORS[id(schema)][1]


def validate_against(data: Any, schema: dict, what: str = "configuration") -> None:
    """Check ``data`` against ``schema``; raise ConfigError (one line) on the first violation
    (``what`` names the document in the message about its top level)."""
    if not isinstance(data, dict):
        kind = _KINDS.get(type(data), type(data).__name__)
        raise ConfigError(f"{what}: expected a mapping of keys, got {kind}")
    check_values(data)
    validator = _validator(schema)
    errors = sorted(validator.iter_errors(data), key=lambda e: (list(map(str, e.path)),
                                                                e.validator))
    if errors:
        raise ConfigError(_describe(errors[0]))


#: Keywords by which an object's schema relates its members to one another. Where none of
#: them is on the way to a key, the object is valid with a new value at that key whenever it
#: was valid before and the value is valid against the key's own schema.
_RELATING = ("oneOf", "anyOf", "allOf", "not", "if", "then", "else", "dependentRequired",
             "dependentSchemas", "dependencies", "minProperties", "maxProperties",
             "propertyNames", "unevaluatedProperties", "patternProperties")


def _resolved(node, root: dict):
    """``node`` with its local ``$ref`` (``#/…``) followed; None for another reference."""
    while isinstance(node, dict) and "$ref" in node:
        ref = node["$ref"]
        if not ref.startswith("#/"):
            return None
        node = root
        for part in ref[2:].split("/"):
            node = node.get(part) if isinstance(node, dict) else None
    return node


def key_schema(root: dict, key: str) -> dict | None:
    """The schema of the value at dotted ``key`` of a document of schema ``root``, if no
    schema on the way relates the members of an object (:data:`_RELATING`); otherwise None
    (the key then needs the whole document validated)."""
    node = _resolved(root, root)
    for part in key.split("."):
        if (not isinstance(node, dict) or any(k in node for k in _RELATING)
                or part not in node.get("properties", {})):
            return None
        node = _resolved(node["properties"][part], root)
    return node if isinstance(node, dict) else None


_KEY_VALIDATORS: dict[int, tuple[dict, dict]] = {}
"""Per schema (by identity, kept alive with it): the validator of each key's own schema, or None
where :func:`key_schema` cannot tell."""


def valid_at(value: Any, key: str, root: dict) -> bool:
    """Whether ``value`` is valid at dotted ``key`` of a document of schema ``root`` that is
    valid with another value there, without validating the document: False where that cannot
    be told from the key's own schema (:func:`key_schema`) or the value is invalid (the
    whole document's validation then says why)."""
    cache = _KEY_VALIDATORS.setdefault(id(root), (root, {}))[1]
    if key not in cache:
        schema = key_schema(root, key)
        # the key's schema with the document's definitions, for its references
        cache[key] = None if schema is None else _Validator(
            {**schema, "$defs": root.get("$defs", {})})
    if cache[key] is None:
        return False
    try:
        check_values(value)
    except ConfigError:
        return False
    return cache[key].is_valid(value)

