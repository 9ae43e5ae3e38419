"""What a drawing is made of: the shapes both the SVG and the PNG writer paint, so both pictures agree."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Shape:
    """One thing to paint: the SVG and PNG writers both paint these, so both pictures agree."""

    kind: str  # rect | text | line
    points: tuple[float, ...]  # rect: x y w h; text: x y; line: x1 y1 x2 y2 ...
    fill: str = "none"
    stroke: str = "none"
    width: float = 1.0
    dashed: bool = False
    text: str = ""
    bold: bool = False
    size: int = 11
    css: str = ""  # the element's class and key in the SVG, for readers and tests
    key: str = ""
    arrow: bool = False
    start: bool = False  # text anchored at its left end (else centred)
    rounded: float = 6.0  # a rect's corner radius
