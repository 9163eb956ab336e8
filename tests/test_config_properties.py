"""Property: whatever document or ``--set`` override the configuration loader is given, it
either builds a valid case or raises the project's one error type with one line — never
another exception (hypothesis generates the inputs; the reference case is the starting point).
"""

from __future__ import annotations

import copy
import math
from pathlib import Path

import pytest
import yaml
from hypothesis import HealthCheck, example, given, settings
from hypothesis import strategies as st

from elastokin.errors import ElastokinError
from elastokin.model.config import build_case
from elastokin.model.settings import apply_overrides, read_settings

REFERENCE = Path(__file__).parents[1] / "config" / "reference.yaml"
BASE = read_settings(REFERENCE)


def _paths(node, prefix=()):
    """Every dotted key of the reference settings (list items by index)."""
    yield prefix
    if isinstance(node, dict):
        for key, value in node.items():
            yield from _paths(value, (*prefix, str(key)))
    elif isinstance(node, list):
        for k, value in enumerate(node):
            yield from _paths(value, (*prefix, str(k)))


KEYS = sorted(".".join(p) for p in _paths(BASE) if p)

scalars = st.one_of(
    st.none(), st.booleans(), st.integers(-10**12, 10**12),
    st.floats(allow_nan=True, allow_infinity=True), st.text(max_size=12),
    st.sampled_from(["auto", "steel", "hermite3", "circle", "static", "1e-4", ".nan", "~"]))
values = st.recursive(scalars, lambda inner: st.one_of(
    st.lists(inner, max_size=4), st.dictionaries(st.text(max_size=6), inner, max_size=3)),
    max_leaves=10)


def _yaml(value) -> str:
    return yaml.safe_dump(value, default_flow_style=True, width=10**6).strip().removesuffix(
        "\n...").removesuffix("...").strip()


def _either_a_case_or_one_line(settings_or_overrides, *, overrides=None):
    try:
        if overrides is None:
            build_case(settings_or_overrides)
        else:
            build_case(apply_overrides(settings_or_overrides, overrides))
    except ElastokinError as exc:
        message = str(exc)
        assert message and "\n" not in message and len(message) < 400, message


SETTINGS = settings(max_examples=150, deadline=None,
                    suppress_health_check=[HealthCheck.too_slow])


@SETTINGS
@given(key=st.sampled_from(KEYS), value=values)
@example(key="damping", value={"\n": 0})        # once found: a key holding a line break
def test_any_override_of_a_known_key(key, value):
    _either_a_case_or_one_line(BASE, overrides=[f"{key}={_yaml(value)}"])


@SETTINGS
@given(text=st.text(max_size=40))
@example(text="0\n0=\x1f")       # once found: a line break in the key of a bad value
def test_any_override_text(text):
    _either_a_case_or_one_line(BASE, overrides=[text])


@SETTINGS
@given(keys=st.lists(st.sampled_from(KEYS), min_size=1, max_size=3), value=values)
def test_several_overrides_of_known_keys(keys, value):
    _either_a_case_or_one_line(BASE, overrides=[f"{k}={_yaml(value)}" for k in keys])


@SETTINGS
@given(document=values)
def test_any_document(document):
    _either_a_case_or_one_line(document)


@pytest.mark.parametrize("text", ["", "[", "a: *b", "a: &a [*a]", "{a: 1, a: 2}", "\x00",
                                  "- - - - -", "? [1]\n: 2", "a: !!binary aGk=", "%YAML 9.9\n---"])
def test_a_hostile_file_is_one_line(tmp_path, text):
    path = tmp_path / "case.yaml"
    path.write_text(text)
    try:
        build_case(read_settings(path))
    except ElastokinError as exc:
        assert "\n" not in str(exc) and len(str(exc)) < 400
    else:   # pragma: no cover - none of these is a case
        pytest.fail(f"{text!r} was accepted")


@SETTINGS
@given(text=st.text(max_size=200))
def test_any_file_text(tmp_path_factory, text):
    path = tmp_path_factory.mktemp("doc") / "case.yaml"
    path.write_bytes(text.encode("utf-8", "surrogatepass") if not any(
        0xD800 <= ord(c) <= 0xDFFF for c in text) else b"\xff")
    try:
        build_case(read_settings(path))
    except ElastokinError as exc:
        assert "\n" not in str(exc) and len(str(exc)) < 400


def _set(settings, key, value):
    out = copy.deepcopy(settings)
    node = out
    *parents, last = key.split(".")
    for part in parents:
        node = node[int(part)] if isinstance(node, list) else node[part]
    node[int(last) if isinstance(node, list) else last] = value
    return out


SWEEP_VALUES = st.one_of(values, st.floats(1e-4, 1e3), st.sampled_from(
    ["steel", "aluminium", "copper", "hermite3", "rest", [1.0, 2.0], {"axial": 1e8, "lateral": 2e8},
     1e8, 0, -1, True, None, "auto"]))


@SETTINGS
@given(key=st.sampled_from(KEYS), value=SWEEP_VALUES)
def test_a_value_valid_at_its_key_keeps_the_case_valid(key, value):
    # the truth is the whole document's validation against the case schema (jsonschema):
    # the key-by-key check of a sweep's cases (valid_at) may say "cannot tell" but never
    # accept a value that makes the case invalid, and must accept every valid one at a key
    # whose schema it can read on its own
    from elastokin.errors import ConfigError
    from elastokin.model.config import case_schema, validate_settings
    from elastokin.model.schema import key_schema, valid_at

    changed = _set(BASE, key, value)
    try:
        validate_settings(changed)
        whole = True
    except ConfigError:
        whole = False
    fast = valid_at(value, key, case_schema())
    assert not fast or whole, (key, value)
    if whole and key_schema(case_schema(), key) is not None:
        assert fast, (key, value)


@given(document=values)
@settings(max_examples=200, deadline=None)
def test_plain_copy_equals_deepcopy_and_shares_nothing_mutable(document):
    # the truth is copy.deepcopy: the same tree, and no list or mapping shared with the original
    from elastokin.model.settings import plain_copy

    copied = plain_copy(document)
    assert _same(copied, copy.deepcopy(document))
    assert not _mutable_ids(copied) & _mutable_ids(document)


def test_an_override_value_is_a_fresh_object_each_time():
    # override texts are parsed once and cached: a caller that changes the value it got must
    # not change what the next caller gets
    from elastokin.model.settings import parse_override

    _, first = parse_override("mechanism.limbs.0.base_point=[0.1, 0.2, 0.3]")
    first[0] = 99.0
    _, second = parse_override("mechanism.limbs.0.base_point=[0.1, 0.2, 0.3]")
    assert second == [0.1, 0.2, 0.3]


def _same(a, b) -> bool:
    """Equal trees, NaN equal to NaN, of the same types."""
    if type(a) is not type(b):
        return False
    if isinstance(a, dict):
        return a.keys() == b.keys() and all(_same(a[k], b[k]) for k in a)
    if isinstance(a, list):
        return len(a) == len(b) and all(_same(x, y) for x, y in zip(a, b))
    return a == b or (isinstance(a, float) and math.isnan(a) and math.isnan(b))


def _mutable_ids(node) -> set[int]:
    if isinstance(node, dict):
        return {id(node)}.union(*(_mutable_ids(v) for v in node.values()))
    if isinstance(node, list):
        return {id(node)}.union(*(_mutable_ids(v) for v in node))
    return set()
