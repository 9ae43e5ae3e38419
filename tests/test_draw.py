"""``pelea draw`` on every shipped model: a valid picture with every state, island and event in it."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest
from lxml import etree

from compiler.reader import read_model
from pelea_py.app.preflight import SCENARIOS
from pelea_py.report.drawing import panels
from tests.geometry import untangled

SHIPPED = sorted(p.parent.name for p in SCENARIOS.glob("*/model.xml"))
SVG = "{http://www.w3.org/2000/svg}"


def _draw(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "pelea_py.cli", "draw", *args], capture_output=True, text=True,
                          timeout=120)


@pytest.mark.parametrize("scenario", SHIPPED)
def test_every_state_island_and_event_is_drawn(tmp_path, scenario):
    model = read_model(SCENARIOS / scenario / "model.xml")
    out = tmp_path / f"{scenario}.svg"
    done = _draw(scenario, "-o", str(out))
    assert done.returncode == 0, done.stderr
    picture = etree.parse(str(out)).getroot()
    assert picture.tag == f"{SVG}svg" and float(picture.get("width")) > 100
    keys = {r.get("data-key") for r in picture.iter(f"{SVG}rect") if r.get("data-key")}
    assert {f"state:{s}" for s in model.states} <= keys
    assert {f"event:{e.name}" for e in model.events} <= keys
    islands = [r for r in picture.iter(f"{SVG}rect") if r.get("class") == "island"]
    assert len(islands) == len(model.islands)
    labels = {p.get("data-key", "").split("(")[0] for p in picture.iter(f"{SVG}polyline")}
    assert {a.name for a in model.actions} <= labels
    texts = " ".join(t.text or "" for t in picture.iter(f"{SVG}text"))
    for island in model.islands:
        assert f"↺ {island.restoration_point}" in texts


def test_png_and_bad_output_names(tmp_path):
    out = tmp_path / "pictures" / "rehabilitation.png"
    assert _draw("rehabilitation", "-o", str(out)).returncode == 0
    data = out.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 10_000
    wrong = _draw("rehabilitation", "-o", str(tmp_path / "picture.jpg"))
    assert wrong.returncode == 2 and "writes .svg or .png" in wrong.stderr and "Traceback" not in wrong.stderr
    missing = _draw(str(tmp_path / "none.xml"), "-o", str(tmp_path / "x.svg"))
    assert missing.returncode == 2 and "none.xml" in missing.stderr and "Traceback" not in missing.stderr


def test_the_documentation_pictures_are_current(tmp_path):
    """docs/model-format.md shows what pelea draw draws today (scripts/docs-pictures.sh redraws them)."""
    docs = SCENARIOS.parent / "docs"
    script = (SCENARIOS.parent / "scripts" / "docs-pictures.sh").read_text()
    drawn = 0
    for line in script.splitlines():
        if not line.startswith("$pelea draw "):
            continue
        words = line.split()[2:]
        picture = Path(words[words.index("-o") + 1])
        words[words.index("-o") + 1] = str(tmp_path / picture.name)
        assert _draw(*words).returncode == 0
        assert (tmp_path / picture.name).read_text() == (SCENARIOS.parent / picture).read_text(), (
            f"{picture} is stale: run scripts/docs-pictures.sh")
        assert f"images/{picture.name}" in (docs / "model-format.md").read_text()
        drawn += 1
    assert drawn >= 4


def test_each_island_says_how_it_recovers_and_holds_its_self_loops(tmp_path):
    out = tmp_path / "quiz.svg"
    assert _draw("group-quiz", "-o", str(out)).returncode == 0
    picture = etree.parse(str(out)).getroot()
    titles = {t.text: float(t.get("y")) for t in picture.iter(f"{SVG}text") if (t.text or "").startswith("island ")}
    assert set(titles) == {"island welcome · restarts", "island quiz · resumes turn, questions-asked"}
    loop = next(p for p in picture.iter(f"{SVG}polyline") if p.get("data-key", "").startswith("greet-resident"))
    ys = [float(v) for v in loop.get("points").replace(",", " ").split()[1::2]]
    welcome = next(r for r in picture.iter(f"{SVG}rect") if r.get("data-key") == "island welcome · restarts")
    assert titles["island welcome · restarts"] < min(ys)  # the loop is below its box, clear of the title
    assert max(ys) < float(welcome.get("y")) + float(welcome.get("height"))  # and inside its island


@pytest.mark.parametrize("scenario", SHIPPED)
def test_a_flow_without_positions_is_drawn_untangled(scenario):
    """The shipped flows carry no positions: the layout engine draws each island and enabling group
    as a frame holding exactly its boxes, frames apart unless nested, every arrow from its box's
    outline to the other's and through no other box (what the editor shows, see test_editor_browser)."""
    flow = panels(SCENARIOS / scenario / "model.xml")[0]
    assert flow.frames and flow.routes or not flow.groups  # laid out by the engine, not by hand
    boxes = [{"id": key, "bb": {"x1": b.x - b.w / 2, "y1": b.y - b.h / 2, "x2": b.x + b.w / 2, "y2": b.y + b.h / 2},
              "groups": [g.key for g in flow.groups if key in g.members]} for key, b in flow.boxes.items()]
    keys = [g.key for g in flow.groups]

    def around(number: int | None) -> list[str]:
        out = []
        while number is not None:
            out.append(keys[number])
            number = flow.groups[number].parent
        return out

    groups = [{"id": g.key, "bb": {"x1": x, "y1": y, "x2": x + w, "y2": y + h}, "holds": around(g.parent)}
              for (x, y, w, h), g in ((flow.frames[n], g) for n, g in enumerate(flow.groups))]
    arrows = [{"id": a.label, "source": a.source, "target": a.target,
               "points": [] if a.source == a.target else [{"x": x, "y": y} for x, y in flow.routes[n][0]]}
              for n, a in enumerate(flow.arrows)]
    assert len(arrows) == len(read_model(SCENARIOS / scenario / "model.xml").actions)
    assert untangled(boxes, groups, arrows) == []
