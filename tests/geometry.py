"""What a laid-out diagram must look like, checked the same way on the editor's canvas and on
``pelea draw``'s panels: rectangles as ``{x1, y1, x2, y2}``, points as ``{x, y}``."""

from __future__ import annotations


def inside(inner: dict, outer: dict) -> bool:
    return outer["x1"] <= inner["x1"] and inner["x2"] <= outer["x2"] and outer["y1"] <= inner["y1"] and inner["y2"] <= outer["y2"]


def apart(a: dict, b: dict) -> bool:
    return a["x2"] <= b["x1"] or b["x2"] <= a["x1"] or a["y2"] <= b["y1"] or b["y2"] <= a["y1"]


def crosses(p: dict, q: dict, box: dict, margin: float = 2.0) -> bool:
    """Whether the segment p-q enters the box (shrunk by ``margin``): Liang-Barsky clipping."""
    x1, y1, x2, y2 = box["x1"] + margin, box["y1"] + margin, box["x2"] - margin, box["y2"] - margin
    dx, dy = q["x"] - p["x"], q["y"] - p["y"]
    low, high = 0.0, 1.0
    for step, room in ((-dx, p["x"] - x1), (dx, x2 - p["x"]), (-dy, p["y"] - y1), (dy, y2 - p["y"])):
        if step == 0:
            if room < 0:
                return False
            continue
        t = room / step
        if step < 0:
            low = max(low, t)
        else:
            high = min(high, t)
        if low > high:
            return False
    return True


def on_border(p: dict, box: dict, tolerance: float = 4.0) -> bool:
    """Whether p is on the box's outline (within ``tolerance``), where an arrow starts or ends."""
    near_x = box["x1"] - tolerance <= p["x"] <= box["x2"] + tolerance
    near_y = box["y1"] - tolerance <= p["y"] <= box["y2"] + tolerance
    on_side = min(abs(p["x"] - box["x1"]), abs(p["x"] - box["x2"])) <= tolerance
    on_top = min(abs(p["y"] - box["y1"]), abs(p["y"] - box["y2"])) <= tolerance
    return (near_y and on_side) or (near_x and on_top)


def untangled(boxes: list[dict], groups: list[dict], arrows: list[dict]) -> list[str]:
    """What is wrong with a laid-out diagram, one line each (nothing: as it should be).

    boxes: {id, bb, groups (ids of the groups holding it)}; groups: {id, bb, holds (ids of the groups
    around it)}; arrows: {id, source, target, points (empty for a self-loop)}.
    """
    wrong = []
    for box in boxes:
        for group in groups:
            member = group["id"] in box["groups"]
            if member and not inside(box["bb"], group["bb"]):
                wrong.append(f"{box['id']} is not inside its {group['id']}")
            if not member and not apart(box["bb"], group["bb"]):
                wrong.append(f"{box['id']} is drawn on {group['id']}, which does not hold it")
    for a in groups:
        for b in groups:
            if a["id"] < b["id"] and b["id"] not in a["holds"] and a["id"] not in b["holds"] and not apart(a["bb"], b["bb"]):
                wrong.append(f"{a['id']} and {b['id']} overlap")
    where = {box["id"]: box["bb"] for box in boxes}
    for arrow in arrows:
        ends = [(arrow["points"][0], arrow["source"]), (arrow["points"][-1], arrow["target"])] if arrow["points"] else []
        for point, box_id in ends:
            if box_id in where and not on_border(point, where[box_id]):
                wrong.append(f"{arrow['id']} ends at {point}, not on {box_id} {where[box_id]}")
        for p, q in zip(arrow["points"], arrow["points"][1:]):
            for box in boxes:
                if box["id"] not in (arrow["source"], arrow["target"]) and crosses(p, q, box["bb"]):
                    wrong.append(f"{arrow['id']} passes through {box['id']} ({p} to {q})")
    return wrong
