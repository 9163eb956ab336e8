"""The report's PDF: the HTML document laid out by WeasyPrint, its figures embedded as they
are.

A PDF embeds a PNG's pixels as a FlateDecode stream with PNG predictors: the IDAT data of an
8-bit, non-interlaced PNG is such a stream already (ISO 32000-1, 7.4.4.4). WeasyPrint decodes
every PNG and encodes it again with Pillow, then embeds the IDAT data of the result; for the
report's figures, which Pillow wrote with the same settings (:func:`elastokin.present.style.save`),
that gives the same bytes, at about 0.1 s a figure, in the last job of every study.
:func:`write_pdf` therefore hands WeasyPrint the IDAT data of such a PNG as it is, and leaves
every other image (palette, alpha, 16-bit, interlaced, not PNG) to WeasyPrint's own path.
"""

from __future__ import annotations

import io
import struct
from contextlib import contextmanager
from pathlib import Path

from ...io.atomic import atomic_write

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
RGB = 2
"""PNG colour type of truecolour without alpha (PNG specification, 11.2.2)."""


def plain_rgb_idat(data: bytes) -> bytes | None:
    """The concatenated IDAT data of a PNG that a PDF can embed unchanged: 8 bits a sample,
    colour type RGB, no interlace, no transparency chunk; None for any other image."""
    if not data.startswith(PNG_SIGNATURE):
        return None
    idat, pos = [], len(PNG_SIGNATURE)
    while pos + 8 <= len(data):
        length, kind = struct.unpack_from("!I4s", data, pos)
        chunk = data[pos + 8: pos + 8 + length]
        if len(chunk) != length:
            return None                       # truncated: let WeasyPrint report it
        if kind == b"IHDR":
            _, _, depth, colour, compression, filtering, interlace = struct.unpack(
                "!IIBBBBB", chunk)
            if (depth, colour, compression, filtering, interlace) != (8, RGB, 0, 0, 0):
                return None
        elif kind == b"tRNS":
            return None
        elif kind == b"IDAT":
            idat.append(chunk)
        elif kind == b"IEND":
            break
        pos += 12 + length                    # length, type, data, CRC
    return b"".join(idat) or None


@contextmanager
def png_pass_through():
    """Within the block, WeasyPrint embeds the IDAT data of a plain RGB PNG
    (:func:`plain_rgb_idat`) instead of that of the PNG it would encode again.

    WeasyPrint's ``RasterImage._get_png_data(pillow_image)`` is given the image opened from
    the original bytes; where those bytes are at hand (``pillow_image.fp``) and qualify, they
    are used, otherwise WeasyPrint's own function runs. The original is restored on leaving.
    """
    from weasyprint.images import RasterImage

    original = RasterImage.__dict__.get("_get_png_data")
    if not isinstance(original, staticmethod):  # another WeasyPrint: leave it as it is
        yield
        return

    def png_data(pillow_image):
        # plain_rgb_idat checks the bytes themselves, whatever Pillow took them for
        fp = getattr(pillow_image, "fp", None)
        idat = plain_rgb_idat(fp.getvalue()) if isinstance(fp, io.BytesIO) else None
        return original.__func__(pillow_image) if idat is None else idat

    RasterImage._get_png_data = staticmethod(png_data)
    try:
        yield
    finally:
        RasterImage._get_png_data = original


def write_pdf(html: str, path) -> Path:
    """Render ``html`` to a PDF with WeasyPrint (its PNG figures embedded as they are,
    :func:`png_pass_through`)."""
    import logging

    import weasyprint

    logging.getLogger("weasyprint").setLevel(logging.ERROR)
    logging.getLogger("fontTools").setLevel(logging.ERROR)
    with png_pass_through():
        return atomic_write(path, lambda tmp: weasyprint.HTML(string=html).write_pdf(tmp))
