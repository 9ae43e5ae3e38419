"""``pelea draw``: the editor's diagram as an SVG or PNG file, without a browser.

The same picture as the editor's: the nominal flow with states as boxes listing
their facts, actions as arrows labelled with their inferred parameters, islands
as shaded groups with the restoration point marked (↺), loops noted on their
state and drawn dashed; then one panel per exogenous event with what it changes
and its corrective actions. Positions are the model's own ``x``/``y`` when every
state has them (spread out until no boxes overlap), else the editor's own
layout (``pelea_py.layout``: ELK's layered algorithm on nested groups, the long
flow wrapped into rows), with its routes for the arrows, so both draw the same.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from html import escape
from pathlib import Path

from compiler import checks
from compiler.document import ModelDocument, Tree
from compiler.formalize import Formalizer
from compiler.reader import read_model
from compiler.recovery import after_an_event
from pelea_py.core.files import write_atomically
from pelea_py.errors import PeleaError
from pelea_py.layout.engine import lay_out
from pelea_py.report.raster import png
from pelea_py.report.shapes import Shape

CHAR_W, LINE_H, PAD = 6.6, 15.0, 10.0
GAP_X = 110.0  # between an event panel's boxes
SPREAD_X, SPREAD_Y = 30.0, 20.0  # the least room between boxes placed by hand (an arrow's label: more)
STUB = 100.0  # an action with no next state: an arrow this long, to the right
SELF_LOOP = 50.0  # how far a self-loop and its label reach below its box
END = 14.0  # the dot at an arrow's open end
LABEL_CHAR_W = CHAR_W  # an arrow's label is as large as a box's text (11 px)
EFFECTS = ("add", "delete", "increase", "decrease", "assign")


class DrawError(PeleaError, ValueError):
    """A picture that cannot be made: an unknown file type."""


@dataclass
class Box:
    key: str  # state:ID, corrective:EVENT/NAME, event:NAME
    lines: list[str]
    x: float = 0.0  # centre
    y: float = 0.0
    kind: str = "state"  # state | rp | event | corrective | end (an arrow's open end, a dot)

    @property
    def w(self) -> float:
        if self.kind == "end":
            return END
        return max(70.0, max(len(line) for line in self.lines) * CHAR_W + 2 * PAD)

    @property
    def h(self) -> float:
        return END if self.kind == "end" else len(self.lines) * LINE_H + 2 * PAD


@dataclass
class Arrow:
    source: str
    target: str
    label: str
    kind: str = "action"  # action | loop-back | loop-exit | then


@dataclass
class Group:
    """An island or an enabling group: its title, the boxes inside it (nested groups' too), how deep it
    is nested and the group holding it (an index into the panel's groups)."""

    title: str
    members: list[str]
    depth: int
    parent: int | None = None
    key: str = ""  # as the editor names it: island:NAME, or enabling:N (its place among the flow's elements)


@dataclass
class Panel:
    title: str
    boxes: dict[str, Box] = field(default_factory=dict)
    arrows: list[Arrow] = field(default_factory=list)
    groups: list[Group] = field(default_factory=list)
    top: float = 0.0
    # Laid out by the engine: each group's frame (left, top, width, height) and each arrow's route
    # (its points and its label's centre), by index; a layout by hand has neither.
    frames: dict[int, tuple[float, float, float, float]] = field(default_factory=dict)
    routes: dict[int, tuple[list[tuple[float, float]], tuple[float, float] | None]] = field(default_factory=dict)

    def bounds(self) -> tuple[float, float, float, float]:
        xs = [b.x - b.w / 2 for b in self.boxes.values()] + [b.x + b.w / 2 for b in self.boxes.values()]
        looped = {a.source for a in self.arrows if a.source == a.target} if not self.routes else set()
        ys = [b.y - b.h / 2 for b in self.boxes.values()]
        ys += [b.y + b.h / 2 + (SELF_LOOP if b.key in looped else 0) for b in self.boxes.values()]
        for left, top, width, height in self.frames.values():
            xs += [left, left + width]
            ys += [top, top + height]
        for points, label in self.routes.values():
            xs += [x for x, _ in points]
            ys += [y for _, y in points] + ([label[1] + 8] if label else [])
        return (min(xs, default=0), min(ys, default=0), max(xs, default=100), max(ys, default=40))


def _kids(node: Tree, tag: str) -> list[Tree]:
    return [c for c in node["children"] if c["tag"] == tag]


def _child(node: Tree, tag: str) -> Tree | None:
    found = _kids(node, tag)
    return found[0] if found else None


def _fact(node: Tree) -> str:
    text = f"{node['attrs'].get('predicate', '')} {node['attrs'].get('args', '')}".strip()
    return f"¬ {text}" if node["attrs"].get("negated") == "true" else text


def _effect(node: Tree) -> str:
    a = node["attrs"]
    if node["tag"] in ("add", "delete"):
        return f"{'+' if node['tag'] == 'add' else '−'} {a.get('predicate', '')} {a.get('args', '')}".strip()
    return " ".join(f"{node['tag']} {a.get('function', '')} {a.get('args', '')} {a.get('value', '')}".split())


def _flow(node: Tree, groups: tuple[Tree, ...] = ()):
    """Every workflow element with the groups (islands, enabling groups) it is inside, outermost first."""
    for c in node["children"]:
        yield c, groups
        if c["tag"] in ("island", "enabling"):
            yield from _flow(c, (*groups, c))


def panels(model: Path) -> list[Panel]:
    """The nominal flow and one panel per event, laid out; the model is checked as ``pelea check``
    checks it first (a misspelt fact is its message, never a crash of the drawing)."""
    use_case = read_model(model)
    checks.check(use_case)
    parameters = {a.name: " ".join(p for p, _ in a.parameters) for a in Formalizer(use_case).domain().actions}
    tree = ModelDocument.parse(model.read_bytes(), str(model)).page_tree()
    styles = {i.name: after_an_event(use_case, i) for i in use_case.islands} if use_case.events else {}
    result = [_nominal_flow(tree, parameters, styles)]
    events = _child(tree, "events")
    for event in _kids(events, "event") if events else []:
        result.append(_event_panel(event, parameters))
    top = 0.0
    for panel in result:
        x1, y1, x2, y2 = panel.bounds()
        panel.top = top - y1 + 70
        top = panel.top + y2 + 30
    return result


def _nominal_flow(tree: Tree, parameters: dict[str, str], styles: dict[str, str]) -> Panel:
    """``styles``: each island's way of recovering after an event (restarts, resumes ...), in its title."""
    workflow = _child(tree, "workflow") or {"children": [], "attrs": {}}
    panel = Panel("nominal flow")
    items = list(_flow(workflow))
    points = {n["attrs"].get("restoration-point") for n, _ in items if n["tag"] == "island"}
    loops = [n for n, _ in items if n["tag"] in ("for-loop", "while-loop")]
    members: dict[int, list[str]] = {}
    index: dict[int, int] = {}  # a group's node -> its place in panel.groups
    for node, groups in items:
        if node["tag"] != "state":
            continue
        sid = node["attrs"]["id"]
        lines = [("↺ " if sid in points else "") + sid]
        if node["attrs"].get("label"):
            lines.append(f"“{node['attrs']['label']}”")
        lines += [_fact(f) for f in _kids(node, "fact")]
        lines += [_loop_note(loop) for loop in loops if loop["attrs"].get("state") == sid]
        box = Box(f"state:{sid}", lines, kind="rp" if sid in points else "state")
        if "x" in node["attrs"] and "y" in node["attrs"]:
            box.x, box.y = float(node["attrs"]["x"]), float(node["attrs"]["y"])
        panel.boxes[box.key] = box
        for group in groups:
            members.setdefault(id(group), []).append(box.key)
    islands = 0
    for place, (node, groups) in enumerate(items):
        if node["tag"] not in ("island", "enabling"):
            continue
        if node["tag"] == "island":
            islands += 1
            name = node["attrs"].get("name", "")
            title = " · ".join(part for part in (f"island {name}".strip(), styles.get(name, "")) if part)
            key = f"island:{name or f'#{islands}'}"
        else:
            title = f"enabled by {node['attrs'].get('predicate', '')} {node['attrs'].get('args', '')}".strip()
            key = f"enabling:{place}"
        index[id(node)] = len(panel.groups)
        parent = index.get(id(groups[-1])) if groups else None
        panel.groups.append(Group(title, members.get(id(node), []), len(groups), parent, key))
    last = {loop["attrs"].get("last") for loop in loops if loop["tag"] == "for-loop"}
    exits = {loop["attrs"].get("exit") for loop in loops}
    for node, _ in items:
        if node["tag"] == "action":
            name = node["attrs"]["name"]
            kind = "loop-back" if name in last else "loop-exit" if name in exits else "action"
            target = node["attrs"].get("to")
            panel.arrows.append(Arrow(f"state:{node['attrs']['from']}", f"state:{target}" if target else "",
                                      f"{name}({parameters.get(name, '')})", kind))
    if all("x" in n["attrs"] and "y" in n["attrs"] for n, _ in items if n["tag"] == "state"):
        _spread(panel)  # drawn by hand
    else:
        _by_engine(panel)
    return panel


def _loop_note(loop: Tree) -> str:
    a = loop["attrs"]
    if loop["tag"] == "for-loop":
        return f"↻ for {a.get('counter')} < {a.get('bound')} {a.get('bound-args', '')}".strip()
    return f"↻ while not {a.get('until')} {a.get('until-args', '')}".strip()


def _event_panel(event: Tree, parameters: dict[str, str]) -> Panel:
    name = event["attrs"]["name"]
    panel = Panel(f"exogenous event {name}")
    params = " ".join(f"?{p['attrs']['name']} - {p['attrs'].get('type', 'object')}" for p in _kids(event, "param"))
    unexpected = _child(event, "unexpected")
    lines = [f"⚡ {name}" + (f" ({params})" if params else "")]
    lines += [_effect(e) for e in (unexpected["children"] if unexpected else [])]
    head = Box(f"event:{name}", lines, kind="event")
    panel.boxes[head.key] = head
    previous, x = head, head.w / 2
    for index, action in enumerate(_kids(event, "corrective-action")):
        label = action["attrs"]["name"]
        lines = [f"{label}({parameters.get(label, '')})", *(_fact(f) for f in _kids(action, "fact")),
                 *(_effect(e) for e in action["children"] if e["tag"] in EFFECTS)]
        box = Box(f"corrective:{name}/{label}", lines, kind="corrective")
        x += previous.w / 2 + GAP_X + box.w / 2 if index else head.w / 2 + GAP_X + box.w / 2
        box.x = x
        panel.boxes[box.key] = box
        panel.arrows.append(Arrow(previous.key, box.key, "corrected by" if index == 0 else "then", "then"))
        previous = box
    head.x = head.w / 2
    return panel


def _by_engine(panel: Panel) -> None:
    """Boxes, group frames and arrow routes from the shared layout (``pelea_py.layout``), described as
    the editor describes its diagram: boxes in the model's order, then an open end's dot per arrow
    that has one; groups and arrows in the model's order; the editor's names for all of them."""
    innermost: dict[str, str] = {}
    for group in sorted(panel.groups, key=lambda g: g.depth):
        for key in group.members:
            innermost[key] = group.key
    for arrow in panel.arrows:
        if arrow.target not in panel.boxes:
            arrow.target = f"end:{_name(arrow)}"
            panel.boxes[arrow.target] = Box(arrow.target, [], kind="end")
            if arrow.source in innermost:  # drawn in the groups its arrow is drawn in
                innermost[arrow.target] = innermost[arrow.source]
                for group in panel.groups:
                    if arrow.source in group.members:
                        group.members.append(arrow.target)
    arrows = [(n, a) for n, a in enumerate(panel.arrows) if a.source in panel.boxes]
    parents = [panel.groups[g.parent].key if g.parent is not None else None for g in panel.groups]
    laid = lay_out({
        "boxes": [{"id": k, "w": b.w, "h": b.h, "group": innermost.get(k)} for k, b in panel.boxes.items()],
        "groups": [{"id": g.key, "parent": parent, "titleW": len(g.title) * CHAR_W + 24}
                   for g, parent in zip(panel.groups, parents)],
        "arrows": [{"id": f"action:{_name(a)}", "source": a.source, "target": a.target,
                    "labelW": len(a.label) * LABEL_CHAR_W + 8} for _, a in arrows]})
    for key, box in panel.boxes.items():
        box.x, box.y = laid["boxes"][key]["x"], laid["boxes"][key]["y"]
    for number, group in enumerate(panel.groups):
        frame = laid["groups"][group.key]
        panel.frames[number] = (frame["x"], frame["y"], frame["w"], frame["h"])
    for number, arrow in arrows:
        route = laid["arrows"][f"action:{_name(arrow)}"]
        label = route["label"]
        panel.routes[number] = ([(x, y) for x, y in route["points"]], (label["x"], label["y"]) if label else None)


def _name(arrow: Arrow) -> str:
    return arrow.label.split("(")[0]


def _spread(panel: Panel) -> None:
    """The editor's rule: scale the arrangement up until no two boxes overlap."""
    boxes = list(panel.boxes.values())
    labels: dict[frozenset, float] = {}  # two boxes an arrow joins: room for its label between them
    for arrow in panel.arrows:
        pair = frozenset((arrow.source, arrow.target))
        labels[pair] = max(labels.get(pair, 0.0), len(arrow.label) * 6.0 + 24)
    scale = 1.0
    for i, a in enumerate(boxes):
        for b in boxes[i + 1:]:
            dx, dy = abs(a.x - b.x), abs(a.y - b.y)
            gap = max(SPREAD_X, labels.get(frozenset((a.key, b.key)), 0.0))
            need_x, need_y = (a.w + b.w) / 2 + gap, (a.h + b.h) / 2 + SPREAD_Y
            if dx >= need_x or dy >= need_y:
                continue
            scale = max(scale, min(need_x / dx if dx else float("inf"), need_y / dy if dy else float("inf")))
    scale = min(scale, 8.0)
    for box in boxes:
        box.x, box.y = box.x * scale, box.y * scale


_FILL = {"state": "#ffffff", "rp": "#ffffff", "event": "#fff1e6", "corrective": "#fff8ec"}
_STROKE = {"state": "#5b6b80", "rp": "#1d6b3a", "event": "#b35c00", "corrective": "#b35c00"}
_LINE = {"action": "#5b6b80", "loop-back": "#6a3fb5", "loop-exit": "#1d6b3a", "then": "#b35c00"}


def shapes(panels_: list[Panel]) -> tuple[float, float, list[Shape]]:
    """The picture's size and its shapes, panel after panel."""
    width = max((p.bounds()[2] - min(0, p.bounds()[0]) for p in panels_), default=200) + 80 + STUB
    height = max((p.top + p.bounds()[3] for p in panels_), default=100) + 40
    out: list[Shape] = []
    for panel in panels_:
        out += _panel_shapes(panel)
    return width, height, out


def _panel_shapes(panel: Panel) -> list[Shape]:
    x0, y0 = 40 - min(0, panel.bounds()[0]), panel.top
    x1, y1 = panel.bounds()[:2]
    out = [Shape("text", (x0 + x1 - 20, y0 + y1 - 44), text=panel.title, bold=True, size=14, css="panel-title",
                 start=True)]
    for number, group in sorted(enumerate(panel.groups), key=lambda g: g[1].depth):  # the outer group first
        frame = panel.frames.get(number) or _frame_by_hand(panel, group)
        if frame is None:
            continue
        left, top, width, height = frame
        island = group.title.startswith("island")
        fill, stroke = ("#e4f1fe", "#6d9bd1") if island else ("#f6f0df", "#a08a4a")
        out.append(Shape("rect", (left + x0, top + y0, width, height), fill, stroke, dashed=True,
                         css="island" if island else "enabling", key=group.title))
        out.append(Shape("text", (left + x0 + width / 2, top + y0 + 15), fill="#1f4f8a" if island else "#6b5a22",
                         text=group.title, bold=True))
    for arrow in panel.arrows:
        out += _arrow_shapes(panel, arrow, x0, y0)
    for box in panel.boxes.values():
        left, top = box.x - box.w / 2 + x0, box.y - box.h / 2 + y0
        if box.kind == "end":
            out.append(Shape("rect", (left, top, box.w, box.h), "#5b6b80", "#5b6b80", 1, css="end", key=box.key,
                             rounded=box.w / 2))
            continue
        out.append(Shape("rect", (left, top, box.w, box.h), _FILL[box.kind], _STROKE[box.kind],
                         3 if box.kind == "rp" else 1.5, css=box.kind, key=box.key))
        for i, line in enumerate(box.lines):
            out.append(Shape("text", (box.x + x0, top + PAD + (i + 0.75) * LINE_H), fill="#1d2430", text=line,
                             bold=i == 0))
    return out


def _frame_by_hand(panel: Panel, group: Group) -> tuple[float, float, float, float] | None:
    """A group's frame around its boxes as placed by hand: outer groups wider, titles never cut."""
    boxes = [panel.boxes[k] for k in group.members if k in panel.boxes]
    if not boxes:
        return None
    deepest = max((g.depth for g in panel.groups), default=0)
    looped = {a.source for a in panel.arrows if a.source == a.target}  # a group holds their loop too
    margin = 18 + 24 * (deepest - group.depth)
    left = min(b.x - b.w / 2 for b in boxes) - margin
    top = min(b.y - b.h / 2 for b in boxes) - margin - 8
    right = max(b.x + b.w / 2 for b in boxes) + margin
    bottom = max(b.y + b.h / 2 + (SELF_LOOP if b.key in looped else 0) for b in boxes) + margin
    short = len(group.title) * CHAR_W + 24 - (right - left)  # the title never wider than its group
    if short > 0:
        left, right = left - short / 2, right + short / 2
    return left, top, right - left, bottom - top


def _arrow_shapes(panel: Panel, arrow: Arrow, x0: float, y0: float) -> list[Shape]:
    source, target = panel.boxes.get(arrow.source), panel.boxes.get(arrow.target)
    if source is None:
        return []
    points: tuple[float, ...]
    route = panel.routes.get(panel.arrows.index(arrow))
    if route is not None:  # the engine's route, its label where the engine left room for it
        line, label = route
        points = tuple(v for x, y in line for v in (x + x0, y + y0))
        shapes_ = [Shape("line", points, stroke=_LINE[arrow.kind], width=1.6, css=f"arrow {arrow.kind}",
                         dashed=arrow.kind in ("loop-back", "then"), key=arrow.label, arrow=True)]
        if label is not None:
            shapes_.append(Shape("text", (label[0] + x0, label[1] + y0 + 4), fill="#1d2430", text=arrow.label))
        return shapes_
    if target is source:  # a self-loop below the box, as the editor draws it (the group titles are above)
        bottom = source.y + source.h / 2 + y0
        points = (source.x + x0 - 15, bottom, source.x + x0 - 25, bottom + SELF_LOOP - 8, source.x + x0 + 25,
                  bottom + SELF_LOOP - 8, source.x + x0 + 15, bottom)
    elif target is None:  # an open end: a short stub to the right, one below the other
        ends = [a for a in panel.arrows if a.source == arrow.source and a.target not in panel.boxes]
        y = source.y + y0 + (ends.index(arrow) - (len(ends) - 1) / 2) * 16
        points = (source.x + source.w / 2 + x0, y, source.x + source.w / 2 + x0 + STUB, y)
    else:
        (x1, y1), (x2, y2) = _edge_point(source, target.x, target.y), _edge_point(target, source.x, source.y)
        nx, ny = _offset(panel, arrow)
        points = (x1 + x0 + nx, y1 + y0 + ny, x2 + x0 + nx, y2 + y0 + ny)
    if target is source:  # the label below the loop, not on its line
        return [Shape("line", points, stroke=_LINE[arrow.kind], width=1.6, dashed=arrow.kind in ("loop-back", "then"),
                      css=f"arrow {arrow.kind}", key=arrow.label, arrow=True),
                Shape("text", (source.x + x0, points[3] + 12), fill="#1d2430", text=arrow.label, size=10)]
    middle = len(points) // 4 * 2
    mid_x = (points[middle - 2] + points[middle]) / 2 if len(points) > 4 else (points[0] + points[2]) / 2
    mid_y = (points[middle - 1] + points[middle + 1]) / 2 if len(points) > 4 else (points[1] + points[3]) / 2
    return [Shape("line", points, stroke=_LINE[arrow.kind], width=1.6, dashed=arrow.kind in ("loop-back", "then"),
                  css=f"arrow {arrow.kind}", key=arrow.label, arrow=True),
            Shape("text", (mid_x, mid_y - 4), fill="#1d2430", text=arrow.label, size=10)]


def _offset(panel: Panel, arrow: Arrow) -> tuple[float, float]:
    """Arrows between the same two states side by side, not on top of each other."""
    pair = sorted((arrow.source, arrow.target))
    same = [a for a in panel.arrows if sorted((a.source, a.target)) == pair]
    if len(same) < 2:
        return 0.0, 0.0
    a, b = panel.boxes[pair[0]], panel.boxes[pair[1]]
    length = math.hypot(b.x - a.x, b.y - a.y) or 1.0
    shift = (same.index(arrow) - (len(same) - 1) / 2) * 18
    return -(b.y - a.y) / length * shift, (b.x - a.x) / length * shift


def _edge_point(box: Box, towards_x: float, towards_y: float) -> tuple[float, float]:
    dx, dy = towards_x - box.x, towards_y - box.y
    if dx == 0 and dy == 0:
        return box.x, box.y - box.h / 2
    scale = min((box.w / 2) / abs(dx) if dx else float("inf"), (box.h / 2) / abs(dy) if dy else float("inf"))
    return box.x + dx * scale, box.y + dy * scale


def svg(panels_: list[Panel]) -> str:
    width, height, painted = shapes(panels_)
    out = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{width:.0f}" height="{height:.0f}" '
           f'viewBox="0 0 {width:.0f} {height:.0f}" font-family="DejaVu Sans Mono, monospace">',
           '<defs><marker id="arrow" viewBox="0 0 10 10" refX="10" refY="5" markerWidth="8" markerHeight="8" '
           'orient="auto"><path d="M0,0 L10,5 L0,10 z" fill="#5b6b80"/></marker></defs>',
           f'<rect width="{width:.0f}" height="{height:.0f}" fill="#ffffff"/>']
    for shape in painted:
        out.append(_svg_shape(shape))
    out.append("</svg>")
    return "\n".join(out) + "\n"


def _svg_shape(shape: Shape) -> str:
    named = (f' class="{escape(shape.css)}"' if shape.css else "") + (f' data-key="{escape(shape.key)}"' if shape.key else "")
    dash = ' stroke-dasharray="6 4"' if shape.dashed else ""
    if shape.kind == "rect":
        x, y, w, h = shape.points
        return (f'<rect{named} x="{x:.1f}" y="{y:.1f}" width="{w:.1f}" height="{h:.1f}" rx="{shape.rounded:g}" '
                f'fill="{shape.fill}" stroke="{shape.stroke}" stroke-width="{shape.width}"{dash}/>')
    if shape.kind == "line":
        points = " ".join(f"{shape.points[i]:.1f},{shape.points[i + 1]:.1f}" for i in range(0, len(shape.points), 2))
        marker = ' marker-end="url(#arrow)"' if shape.arrow else ""
        return (f'<polyline{named} points="{points}" fill="none" stroke="{shape.stroke}" '
                f'stroke-width="{shape.width}"{dash}{marker}/>')
    weight = ' font-weight="bold"' if shape.bold else ""
    anchor = "start" if shape.start else "middle"
    return (f'<text{named} x="{shape.points[0]:.1f}" y="{shape.points[1]:.1f}" text-anchor="{anchor}" '
            f'font-size="{shape.size}" fill="{shape.fill if shape.fill != "none" else "#1d2430"}"{weight} '
            f'stroke="#ffffff" stroke-width="3" paint-order="stroke">{escape(shape.text)}</text>')


def draw_file(model: Path, output: Path, only: str | None = None) -> Path:
    """Write the picture; the file type follows the name (.svg or .png).

    ``only``: one panel, ``flow`` (the nominal flow) or an event's name (its tab).
    """
    suffix = output.suffix.lower()
    if suffix not in (".svg", ".png"):
        raise DrawError(f"{output}: draw writes .svg or .png files")
    drawn = panels(model)
    if only is not None:
        titles = {"flow": drawn[0], **{p.title.removeprefix("exogenous event "): p for p in drawn[1:]}}
        if only not in titles:
            raise DrawError(f"--panel {only}: choose flow or an event of the model ({', '.join(titles)})")
        drawn = [titles[only]]
        x1, y1, x2, y2 = drawn[0].bounds()
        drawn[0].top = -y1 + 70
    if suffix == ".svg":
        _write(output, svg(drawn).encode())
    else:
        _write(output, png(*shapes(drawn)))
    return output


def _write(path: Path, data: bytes) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    write_atomically(path, data)
