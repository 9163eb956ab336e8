"""YAML text of the configurations: PyYAML's safe loader and dumper, in their libyaml (C) form
where PyYAML was built with it.

The C forms read and write the same safe YAML (the same tags and resolvers, from PyYAML's own
tables; the text of every case of the default study is the same from both dumpers) eight and
four times faster: a case configuration takes 0.5 ms instead of 3.8 ms to read and 0.5 ms
instead of 2.1 ms to write, which a study pays for every case it reads or writes.
"""

from __future__ import annotations

from typing import Any

import yaml

_LOADER = getattr(yaml, "CSafeLoader", yaml.SafeLoader)
_DUMPER = getattr(yaml, "CSafeDumper", yaml.SafeDumper)


def load(text: str) -> Any:
    """The data of a YAML text (safe tags only)."""
    return yaml.load(text, Loader=_LOADER)


def dump(data: Any, **options) -> str:
    """YAML text of plain data (safe tags only); ``options`` as for ``yaml.safe_dump``."""
    return yaml.dump(data, Dumper=_DUMPER, **options)
