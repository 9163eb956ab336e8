"""Figure captions as text for Snakemake's report, which reads them as reStructuredText."""

from __future__ import annotations

import re

_SPECIAL = re.compile(r"([\\`*_|:<>\[\]#=+.!~^-])")


def rst_text(text: str) -> str:
    """``text`` as inert reStructuredText: one paragraph, every markup character escaped.

    A caption is configuration (any user can write one): unescaped, ``.. raw:: html`` at the
    start of a line would put raw HTML into the report, and ``|x|`` or a backquote would be
    read as markup. Line breaks become spaces, so no line can start a directive, and each
    markup character is backslash-escaped, which reStructuredText renders as the character.
    """
    one_line = " ".join(str(text).split())
    return _SPECIAL.sub(r"\\\1", one_line)
