"""The diagram's shapes painted into a PNG with Pillow (no browser, no system graphics library)."""

from __future__ import annotations

import io
import math
from functools import lru_cache

from PIL import Image, ImageDraw, ImageFont

from pelea_py.report.shapes import Shape

_FONTS = ("DejaVuSansMono.ttf", "/usr/share/fonts/truetype/dejavu/DejaVuSansMono.ttf")
_BOLD = ("DejaVuSansMono-Bold.ttf", "/usr/share/fonts/truetype/dejavu/DejaVuSansMono-Bold.ttf")


@lru_cache(maxsize=16)
def _font(size: int, bold: bool) -> ImageFont.FreeTypeFont | ImageFont.ImageFont:
    for name in _BOLD if bold else _FONTS:
        try:
            return ImageFont.truetype(name, size)
        except OSError:
            continue
    return ImageFont.load_default(size=size)  # Pillow's own font when the system has none


def png(width: float, height: float, painted: list[Shape]) -> bytes:
    image = Image.new("RGB", (math.ceil(width), math.ceil(height)), "#ffffff")
    pen = ImageDraw.Draw(image)
    for shape in painted:
        if shape.kind == "rect":
            x, y, w, h = shape.points
            pen.rounded_rectangle((x, y, x + w, y + h), radius=shape.rounded, fill=shape.fill if shape.fill != "none" else None,
                                  outline=shape.stroke, width=max(1, round(shape.width)))
        elif shape.kind == "line":
            points = list(zip(shape.points[::2], shape.points[1::2]))
            pen.line(points, fill=shape.stroke, width=max(1, round(shape.width)))
            if shape.arrow:
                _head(pen, points[-2], points[-1], shape.stroke)
        else:
            font = _font(shape.size, shape.bold)
            colour = shape.fill if shape.fill != "none" else "#1d2430"
            pen.text((shape.points[0], shape.points[1]), shape.text, fill=colour, font=font,
                     anchor="ls" if shape.start else "ms", stroke_width=2, stroke_fill="#ffffff")
    out = io.BytesIO()
    image.save(out, format="PNG")
    return out.getvalue()


def _head(pen: ImageDraw.ImageDraw, start: tuple[float, float], end: tuple[float, float], colour: str) -> None:
    angle = math.atan2(end[1] - start[1], end[0] - start[0])
    left = (end[0] - 9 * math.cos(angle - 0.4), end[1] - 9 * math.sin(angle - 0.4))
    right = (end[0] - 9 * math.cos(angle + 0.4), end[1] - 9 * math.sin(angle + 0.4))
    pen.polygon([end, left, right], fill=colour)
