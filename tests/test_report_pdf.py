"""The report's PDF embeds a plain RGB PNG's IDAT data as it is.

The truths: ISO 32000-1, 7.4.4.4 (a FlateDecode stream with PNG predictors, Predictor ≥ 10,
is the zlib stream of a PNG's IDAT chunks, each row led by its filter byte), checked by
wrapping the embedded data in a PNG again and decoding it with Pillow; and WeasyPrint itself,
whose own path re-encodes the image: for a figure that Pillow wrote, its bytes are the same.
"""

import io
import struct
import zlib

import numpy as np
import pytest
from PIL import Image

from elastokin.present.report.pdf import (
    PNG_SIGNATURE,
    plain_rgb_idat,
    png_pass_through,
    write_pdf,
)

weasyprint = pytest.importorskip("weasyprint")
from weasyprint.images import RasterImage


def _png(image: Image.Image, **options) -> bytes:
    buffer = io.BytesIO()
    image.save(buffer, format="png", **options)
    return buffer.getvalue()


def _jpeg(image: Image.Image) -> bytes:
    buffer = io.BytesIO()
    image.save(buffer, format="jpeg")
    return buffer.getvalue()


def _chunk(kind: bytes, data: bytes) -> bytes:
    return struct.pack("!I", len(data)) + kind + data + struct.pack(
        "!I", zlib.crc32(kind + data))


def _rgb(height=37, width=53, seed=0) -> Image.Image:
    pixels = np.random.default_rng(seed).integers(0, 256, (height, width, 3), dtype=np.uint8)
    pixels[:, : width // 2] = (30, 120, 200)          # flat areas as in a figure, and noise
    return Image.fromarray(pixels, mode="RGB")


def _png_of(ihdr: bytes, *idat: bytes) -> bytes:
    """A PNG file of the IHDR data ``ihdr`` and the IDAT chunks ``idat``."""
    return (PNG_SIGNATURE + _chunk(b"IHDR", ihdr) + b"".join(_chunk(b"IDAT", d) for d in idat)
            + _chunk(b"IEND", b""))


def _ihdr(png: bytes) -> bytes:
    """The IHDR data of a PNG that Pillow wrote (its first chunk)."""
    return png[16:29]


def _as_png_again(idat: bytes, width: int, height: int) -> Image.Image:
    """What a PDF reader decodes from the embedded stream: the same bytes under a PNG header."""
    ihdr = struct.pack("!IIBBBBB", width, height, 8, 2, 0, 0, 0)
    return Image.open(io.BytesIO(_png_of(ihdr, idat)))


def test_a_figure_written_by_pillow_embeds_the_bytes_weasyprint_would_make(tmp_path):
    import matplotlib

    matplotlib.use("Agg")
    from elastokin.present.style import new_figure, save

    fig, axes = new_figure(1, 1, (4, 3))
    axes[0, 0].plot([0, 1, 2], [0, 1, 4])
    axes[0, 0].set(xlabel="time (s)", ylabel="error (m)")
    (png,) = save(fig, tmp_path / "f.png", None, dpi=100)
    data = png.read_bytes()
    theirs = RasterImage._get_png_data(Image.open(io.BytesIO(data)))
    assert plain_rgb_idat(data) == theirs


@pytest.mark.parametrize("compress_level", [1, 9])
def test_the_embedded_data_decodes_to_the_images_pixels(compress_level):
    # another zlib level gives other bytes than WeasyPrint's re-encoding, but the same pixels
    image = _rgb()
    idat = plain_rgb_idat(_png(image, compress_level=compress_level))
    decoded = _as_png_again(idat, image.width, image.height)
    assert np.array_equal(np.asarray(decoded), np.asarray(image))


def test_idat_split_over_several_chunks_is_joined():
    image = _rgb(height=200, width=300)
    data = _png(image)
    idat = plain_rgb_idat(data)
    # 200 rows of 1 filter byte and 300 RGB pixels
    assert len(zlib.decompress(idat)) == 200 * (1 + 3 * 300)
    pieces = [idat[i:i + 1000] for i in range(0, len(idat), 1000)]
    assert plain_rgb_idat(_png_of(_ihdr(data), *pieces)) == idat


def _with_ihdr_byte(data: bytes, index: int, value: int) -> bytes:
    ihdr = bytearray(_ihdr(data))
    ihdr[index] = value
    return PNG_SIGNATURE + _chunk(b"IHDR", bytes(ihdr)) + data[33:]


@pytest.mark.parametrize("make", [
    pytest.param(lambda: _png(_rgb().convert("P")), id="palette"),
    pytest.param(lambda: _png(_rgb().convert("RGBA")), id="alpha"),
    pytest.param(lambda: _png(_rgb().convert("L")), id="grey"),
    pytest.param(lambda: _png(_rgb(), transparency=(30, 120, 200)), id="tRNS"),
    pytest.param(lambda: _with_ihdr_byte(_png(_rgb()), 8, 16), id="16-bit"),
    pytest.param(lambda: _with_ihdr_byte(_png(_rgb()), 12, 1), id="interlaced"),
    pytest.param(lambda: _png(_rgb())[:200], id="truncated"),
    pytest.param(lambda: _jpeg(_rgb()), id="jpeg"),
])
def test_any_other_image_is_left_to_weasyprint(make):
    assert plain_rgb_idat(make()) is None


def _html(*pngs: bytes) -> str:
    import base64

    images = "".join(f'<img style="width: 40mm" src="data:image/png;base64,'
                     f'{base64.b64encode(p).decode()}">' for p in pngs)
    return f"<html><body>{images}</body></html>"


def test_the_pdf_is_weasyprints_own_file_byte_for_byte(tmp_path):
    # a plain figure, one with alpha and a palette one (WeasyPrint's path) in one document;
    # no text, so no font subsetting that could differ between the two renderings
    html = _html(_png(_rgb(seed=1)), _png(_rgb(seed=2).convert("RGBA")),
                 _png(_rgb(seed=3).convert("P")))
    ours = write_pdf(html, tmp_path / "ours.pdf").read_bytes()
    own = weasyprint.HTML(string=html).write_pdf()
    assert ours == own


def test_the_pdf_holds_the_pngs_own_data_where_weasyprint_would_make_other_bytes(tmp_path):
    png = _png(_rgb(seed=4), compress_level=1)
    idat = plain_rgb_idat(png)
    assert idat != RasterImage._get_png_data(Image.open(io.BytesIO(png)))
    ours = write_pdf(_html(png), tmp_path / "ours.pdf").read_bytes()
    assert idat in ours
    assert idat not in weasyprint.HTML(string=_html(png)).write_pdf()


def test_weasyprints_function_is_restored_after_the_block_even_on_error():
    original = RasterImage.__dict__["_get_png_data"]
    with pytest.raises(RuntimeError), png_pass_through():
        assert RasterImage.__dict__["_get_png_data"] is not original
        raise RuntimeError
    assert RasterImage.__dict__["_get_png_data"] is original
