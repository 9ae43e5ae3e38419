"""The editor in a real headless Chromium, driven as the therapist would: open, tick, draw, save, check.

Each case keeps a screenshot in test-output/editor/ (look at them: a page that
passes its asserts but looks broken is broken).
"""

from __future__ import annotations

import json
import re
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
import yaml
from selenium import webdriver
from selenium.webdriver.chrome.service import Service
from selenium.webdriver.common.by import By
from selenium.webdriver.common.keys import Keys
from selenium.webdriver.support.ui import Select, WebDriverWait

from compiler import compile_file
from compiler.reader import read_model
from pelea_py.app.preflight import CATALOGUES, SCENARIOS
from tests.geometry import inside, untangled

ROOT = Path(__file__).resolve().parents[1]
SHOTS = ROOT / "test-output" / "editor"
WAIT = 60  # seconds; generous for a loaded machine, never a timing assertion
CHROMIUM, DRIVER = "/usr/bin/chromium", "/usr/bin/chromedriver"


@pytest.fixture(scope="module")
def browser():
    if not (Path(CHROMIUM).exists() and Path(DRIVER).exists()):
        pytest.fail("Debian's chromium and chromium-driver are needed: `make test` installs them (see README)")
    options = webdriver.ChromeOptions()
    options.binary_location = CHROMIUM
    for flag in ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
                 "--disable-background-networking", "--disable-component-update", "--disable-sync",
                 "--disable-dev-shm-usage", "--window-size=1600,1000"):
        options.add_argument(flag)
    driver = webdriver.Chrome(service=Service(DRIVER), options=options)
    driver.set_script_timeout(WAIT)
    yield driver
    driver.quit()


class Editor:
    """One ``pelea edit`` process (stopped like Ctrl-C at the end) and the page on it."""

    def __init__(self, driver, folder: Path, model: str | None, extra: tuple[str, ...] = ()) -> None:
        self.driver, self.folder = driver, folder
        command = [sys.executable, "-u", "-m", "pelea_py.cli", "edit", "--no-browser", *extra] + ([model] if model else [])
        self.process = subprocess.Popen(command, cwd=folder, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        url = None
        deadline = time.monotonic() + WAIT
        while url is None and time.monotonic() < deadline:
            line = self.process.stdout.readline()
            if not line and self.process.poll() is not None:
                break
            found = re.search(r"open (http://127\.0\.0\.1:\d+/\?token=\S+)", line)
            url = found.group(1) if found else None
        assert url, "pelea edit printed no URL"
        self.url = url
        driver.get("about:blank")  # the previous test's page stops asking its (stopped) server
        driver.get_log("browser")
        driver.get(url)
        self.wait_for(lambda d: d.execute_script("return document.body.dataset.ready === 'true'"))
        self.settle()

    def stop(self) -> None:
        self.process.send_signal(signal.SIGINT)
        try:
            self.process.wait(timeout=WAIT)
        except subprocess.TimeoutExpired:
            self.process.kill()
            self.process.wait()

    def wait_for(self, condition):
        return WebDriverWait(self.driver, WAIT, poll_frequency=0.1).until(condition)

    def settle(self) -> None:
        """Wait until the last edit has been checked by the server and the diagram laid out."""
        self.wait_for(lambda d: d.execute_script(
            "return !document.getElementById('status').textContent.startsWith('checking')"
            " && (!S.byEngine || document.getElementById('cy').dataset.laidOut !== undefined)"))

    def js(self, script: str, *args):
        return self.driver.execute_script(script, *args)

    def css(self, selector: str, within=None):
        return (within or self.driver).find_element(By.CSS_SELECTOR, selector)

    def panel(self, name: str):
        self.css(f'#side-tabs [data-panel="{name}"]').click()
        return self.css(f"#{name}")

    def type_into(self, element, text: str) -> None:
        # select what is there and type over it: clear() would fire a change (a re-render) on its own
        element.send_keys(Keys.CONTROL, "a")
        element.send_keys(text + Keys.TAB)  # change fires on leaving the field, as a person would
        self.settle()

    def tap(self, element_id: str) -> None:
        """A click on a diagram element, through the page's own handler."""
        self.js("cy.getElementById(arguments[0]).emit('tap')", element_id)
        self.settle()

    def shot(self, name: str) -> Path:
        SHOTS.mkdir(parents=True, exist_ok=True)
        path = SHOTS / f"{name}.png"
        self.driver.save_screenshot(str(path))
        return path


@pytest.fixture
def editor(browser, tmp_path):
    opened: list[Editor] = []

    def start(model: str | None = "model.xml", scenario: str | None = "rehabilitation", extra: tuple[str, ...] = ()) -> Editor:
        if scenario:
            shutil.copy(SCENARIOS / scenario / "model.xml", tmp_path / "model.xml")
            for catalogue in (CATALOGUES / scenario).glob("*.yaml"):
                shutil.copy(catalogue, tmp_path / catalogue.name)
        opened.append(Editor(browser, tmp_path, model, extra))
        return opened[-1]

    yield start
    for each in opened:
        each.stop()


def test_the_rehabilitation_model_is_all_on_the_diagram(editor):
    page = editor()
    model = read_model(SCENARIOS / "rehabilitation" / "model.xml")
    ids = set(page.js("return cy.elements().map(e => e.id())"))
    assert {f"state:{s}" for s in model.states} <= ids
    assert {f"action:{a.name}" for a in model.actions} <= ids
    assert {"island:greeting", "island:exercise"} <= ids
    parents = page.js("return cy.nodes('.state').map(n => [n.id(), n.parent().id() || ''])")
    assert dict(parents)["state:greeted"] == "island:greeting" and dict(parents)["state:pose-shown"] == "island:exercise"
    assert page.js("return cy.getElementById('state:exercise-ready').hasClass('rp')")
    label = page.js("return cy.getElementById('action:go-to-training-area').data('label')")
    assert label == "go-to-training-area(?r ?p ?tr)"  # parameters as the compiler infers them
    page.shot("rehabilitation-flow")
    page.css('[data-tab="event:patient-left"]').click()
    page.settle()
    shown = set(page.js("return cy.nodes().map(n => n.id())"))
    assert shown == {"event:patient-left", "corrective:patient-left/search-patient"}
    assert "− at-training-area ?p ?tr" in page.js("return cy.getElementById('event:patient-left').data('label')")
    assert page.css("#inspector h3").text == "Exogenous event"  # the tab's event beside it, not the nominal flow
    page.shot("rehabilitation-patient-left-tab")


def test_each_island_says_how_it_recovers_and_a_persistent_fact_changes_it(editor, tmp_path):
    page = editor(scenario="group-quiz")
    labels = lambda: dict(page.js("return cy.nodes('.island').map(n => [n.id(), n.data('label')])"))  # noqa: E731
    assert labels() == {"island:welcome": "island welcome · restarts",
                        "island:quiz": "island quiz · resumes turn, questions-asked"}
    page.shot("group-quiz-islands")
    for loop in ("action:greet-resident", "action:say-goodbye"):  # self-loops drawn, clear of their box
        edge, box = page.js("const e = cy.getElementById(arguments[0]); return [e.boundingBox({includeLabels: false}),"
                            " e.source().boundingBox()]", loop)
        assert edge["y2"] > box["y2"] + 20, (loop, edge, box)
    cards = page.panel("predicates")
    page.css('input[data-attr="persistent"]', page.css('[data-key="predicate:greeted"]', cards)).click()  # ticked
    page.settle()
    page.wait_for(lambda d: labels()["island:welcome"] == "island welcome · resumes greeted")


def test_an_action_to_a_new_state_is_one_gesture_and_escape_cancels_the_mode(editor, tmp_path):
    from selenium.webdriver.common.action_chains import ActionChains

    page = editor()
    checked = page.css("#status").text
    page.css("#new-action").click()
    assert "new action" in page.css("#status").text
    page.driver.find_element(By.TAG_NAME, "body").send_keys(Keys.ESCAPE)
    assert page.js("return S.connectFrom") is None and page.css("#status").text == checked  # the check again
    page.tap("state:exercise-done")
    page.driver.find_element(By.XPATH, "//*[@id='inspector']//button[text()='+ action from here']").click()
    assert page.js("return S.connectFrom") == "exercise-done"
    # a click on empty canvas, below every box: the new state is made there, the action leads to it
    spot = page.js("const b = cy.elements().renderedBoundingBox(), c = cy.container();"
                   "return [(b.x1 + b.x2) / 2, Math.min(b.y2 + 60, c.clientHeight - 20), c.clientWidth, c.clientHeight]")
    canvas = page.css("#cy")
    ActionChains(page.driver).move_to_element_with_offset(canvas, spot[0] - spot[2] / 2, spot[1] - spot[3] / 2).click().perform()
    page.settle()
    page.shot("action-to-a-new-state")
    made = page.js("const a = cy.edges().filter(e => e.source().id() === 'state:exercise-done');"
                   "return a.map(e => [e.id(), e.target().id(), e.target().renderedPosition()])")
    assert len(made) == 1, made
    (action, state, where), = made
    assert action.startswith("action:action-") and state.startswith("state:state-")
    assert abs(where["x"] - spot[0]) < 5 and abs(where["y"] - spot[1]) < 5  # where the click was
    assert page.js("return S.connectFrom") is None and page.js("return S.selected") == state
    assert page.js("return cy.getElementById(arguments[0]).parent().length", state) == 0  # below every island
    page.shot("action-to-a-new-state")


def _chain_model(length: int) -> str:
    """A flow of ``length`` steps one after the other: longer than any screen, whichever way it reads."""
    predicates = "".join(f'<predicate name="done-{k}" kind="internal"><param name="r" type="robot"/></predicate>'
                         for k in range(length + 1))
    flow = "".join(f'    <state id="s{k}"><fact predicate="done-{k}" args="?r"/></state>\n'
                   f'    <action name="step-{k}" from="s{k}" to="s{k + 1}"><add predicate="done-{k + 1}" args="?r"/>'
                   '</action>\n' for k in range(length))
    return (f'<?xml version="1.0" encoding="UTF-8"?>\n<use-case name="long" format="1">\n'
            f'  <types><type name="robot"/></types>\n  <predicates>{predicates}</predicates>\n'
            f'  <workflow start="s0">\n{flow}    <state id="s{length}"><fact predicate="done-{length}" args="?r"/>'
            '</state>\n  </workflow>\n'
            '  <problems><problem name="walk"><objects><object name="r" type="robot"/></objects>'
            f'<init><fact predicate="done-0" args="r"/></init><goal><fact predicate="done-{length}" args="r"/></goal>'
            '</problem></problems>\n</use-case>\n')


def test_a_long_flow_opens_at_a_size_that_reads_and_fit_shows_all_of_it(editor, tmp_path):
    """A flow too long for the screen fitted whole would be drawn at a third of its size: it opens at a
    zoom that reads, from its start, saying the rest is out of view; Fit shows it all and the hint goes."""
    (tmp_path / "long.xml").write_text(_chain_model(30))
    page = editor(model="long.xml", scenario=None)
    noise = [e for e in page.driver.get_log("browser") if "mappings" in e["message"]]
    assert noise == []  # cytoscape warned of a size by data on every island and group, hundreds a session
    readable = page.js("return READABLE_ZOOM")
    assert page.js("return cy.zoom()") >= readable
    inside = "const v = cy.extent(), p = cy.getElementById(arguments[0]).position(); " \
             "return p.x >= v.x1 && p.x <= v.x2 && p.y >= v.y1 && p.y <= v.y2"
    assert page.js(inside, "state:s0")  # the start state, where the session begins
    assert not page.js(inside, "state:s30")
    assert page.css("#view-hint").is_displayed()
    page.shot("long-flow-opened-readable")
    page.css("#fit").click()
    assert page.js("return cy.zoom()") < readable  # all of it, on request
    assert all(page.js(inside, node) for node in page.js("return cy.nodes('.state').map(n => n.id())"))
    assert not page.css("#view-hint").is_displayed()
    page.shot("long-flow-fit-all")


def test_a_new_state_appears_in_view(editor, tmp_path):
    """New state on a flow longer than the screen, looked at near its end: the engine puts the new state
    (joined to nothing yet) with the flow's first states, out of view; the view moves to it (same zoom),
    selected, ready to be named."""
    (tmp_path / "long.xml").write_text(_chain_model(30))
    page = editor(model="long.xml", scenario=None)
    page.js("cy.center(cy.getElementById('state:s30'))")
    zoom = page.js("return cy.zoom()")
    page.css("#new-state").click()
    page.settle()
    page.shot("new-state-in-view")
    shown = "const b = cy.getElementById(arguments[0]).renderedBoundingBox(), c = cy.container(); " \
            "return b.x1 >= 0 && b.y1 >= 0 && b.x2 <= c.clientWidth && b.y2 <= c.clientHeight"
    assert page.js("return S.selected") == "state:state-1"
    assert page.js(shown, "state:state-1")
    assert page.js("return cy.zoom()") == zoom
    attrs = page.js("const find = n => n.tag === 'state' && n.attrs.id === 'state-1' ? n"
                    " : (n.children || []).map(find).find(Boolean); return find(S.tree).attrs")
    assert "x" not in attrs and "y" not in attrs  # the engine places it: no position written for it


# What the laid-out diagram looks like, read from cytoscape: boxes (states and open ends) and groups
# (islands, enabling groups) by their drawn outline, arrows by the points they are drawn through.
_GEOMETRY = """
const bb = n => n.boundingBox({includeLabels: false, includeOverlays: false});
return {
  zoom: cy.zoom(),
  boxes: cy.nodes('.state, .end').map(n => ({id: n.id(), bb: bb(n), x: n.position('x'), y: n.position('y'),
    groups: n.ancestors().map(a => a.id())})),
  groups: cy.nodes('.island, .enabling').map(n => ({id: n.id(), bb: bb(n), holds: n.ancestors().map(a => a.id())})),
  arrows: cy.edges().map(e => ({id: e.id(), source: e.source().id(), target: e.target().id(), loop: e.isLoop(),
    shown: e.visible() && parseFloat(e.style('width')) > 0 && e.style('opacity') !== '0',
    points: e.isLoop() ? [] : [e.sourceEndpoint(), ...(e.segmentPoints() || []), e.targetEndpoint()],
    loopBottom: bb(e).y2, extent: e.boundingBox({includeOverlays: false})})),
  fonts: cy.elements().filter(e => e.data('label')).map(e => [e.id(), parseFloat(e.style('font-size'))]),
};
"""


@pytest.mark.parametrize("scenario", sorted(p.parent.name for p in SCENARIOS.glob("*/model.xml")))
def test_a_shipped_flow_is_laid_out_whole_readable_and_untangled(editor, scenario):
    """Each shipped flow, laid out by the engine: Fit shows all of it with every label at least 9 pixels
    high; a state is inside an island's shading exactly when it belongs to it; islands never overlap
    unless one holds the other; every action is drawn, and no arrow passes through a box it does not
    join; the boxes are where ``pelea draw`` puts them (the same engine)."""
    from pelea_py.report.drawing import panels

    page = editor(scenario=scenario)
    page.css("#fit").click()
    page.shot(f"laid-out-{scenario}")
    seen = page.js(_GEOMETRY)
    small = [(element, size * seen["zoom"]) for element, size in seen["fonts"] if size * seen["zoom"] < 9]
    assert small == [], f"labels under 9 px at Fit: {small}"
    assert untangled(seen["boxes"], seen["groups"], seen["arrows"]) == []
    model = read_model(SCENARIOS / scenario / "model.xml")
    assert sorted(a["id"] for a in seen["arrows"]) == sorted(f"action:{a.name}" for a in model.actions)
    for arrow in seen["arrows"]:
        assert arrow["shown"], arrow["id"]
        if arrow["loop"]:
            box = next(b for b in seen["boxes"] if b["id"] == arrow["source"])
            assert arrow["loopBottom"] > box["bb"]["y2"] + 20, arrow["id"]  # below its box, not hidden under it
            for group in seen["groups"]:  # with its label, inside the groups its box is in
                assert group["id"] not in box["groups"] or inside(arrow["extent"], group["bb"]), (arrow["id"], group["id"])
    drawn = {key: (b.x, b.y) for key, b in panels(SCENARIOS / scenario / "model.xml")[0].boxes.items()}
    shown = {b["id"]: (b["x"], b["y"]) for b in seen["boxes"]}
    assert shown.keys() == drawn.keys()
    for key, (x, y) in shown.items():
        assert abs(x - drawn[key][0]) < 1 and abs(y - drawn[key][1]) < 1, (key, (x, y), drawn[key])


def test_a_smaller_window_gives_the_diagram_less_room_never_the_side_panel(editor, browser):
    """Narrowed from 1600 to 1024 pixels, the diagram shrinks; it was left 850 pixels wide, drawn over
    the side panel's tabs and fields. A long status is cut, not wrapping the toolbar."""
    page = editor()
    try:
        browser.set_window_size(1024, 700)
        page.wait_for(lambda d: page.js("return document.getElementById('cy').getBoundingClientRect().right")
                      <= page.js("return document.getElementById('side').getBoundingClientRect().left") + 1)
        assert page.css('#side-tabs [data-panel="messages"]').is_displayed()
        page.js("setStatus('a status as long as a sentence about everything the session did and why it did it')")
        toolbar = page.js("return document.getElementById('toolbar').getBoundingClientRect().height")
        assert toolbar < 80  # the buttons' rows, not one more for the status
        page.shot("window-narrowed")
    finally:
        browser.set_window_size(1600, 1000)


def test_ticking_a_category_changes_exactly_that_line(editor, tmp_path):
    page = editor()
    before = (tmp_path / "model.xml").read_text()
    cards = page.panel("predicates")
    card = page.css('[data-key="predicate:greeted-patient"]', cards)
    page.css('input[data-attr="persistent"]', card).click()
    page.settle()
    page.css("#save").click()
    page.wait_for(lambda d: "saved" in page.css("#status").text)
    page.shot("predicate-ticked-and-saved")
    after = (tmp_path / "model.xml").read_text()
    changed = [line for line in __import__("difflib").ndiff(before.splitlines(), after.splitlines()) if line[:1] in "+-"]
    assert changed == ['-     <predicate name="greeted-patient" kind="internal">',
                       '+     <predicate name="greeted-patient" kind="internal" persistent="true">']
    assert not [p for p in tmp_path.iterdir() if p.suffix == ".yaml" and p.stat().st_mtime > time.time() + 1]
    done = subprocess.run([sys.executable, "-m", "pelea_py.cli", "compile", str(tmp_path / "model.xml"), "-o",
                           str(tmp_path / "out")], capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    assert "(greeted-patient ?r ?p)" in (tmp_path / "out" / "domain.pddl").read_text()


def test_an_error_is_shown_on_its_element(editor):
    page = editor()
    page.tap("state:greeted")
    inspector = page.css("#inspector")
    facts = inspector.find_elements(By.CSS_SELECTOR, '.rows input[data-attr="args"]')
    page.type_into(facts[0], "?r ?p ?extra")
    page.wait_for(lambda d: page.js("return cy.getElementById('state:greeted').hasClass('has-error')"))
    card = page.css("#inspector .card")
    assert "has-error" in card.get_attribute("class")
    shown = card.find_element(By.CSS_SELECTOR, ".message").text
    assert "detected-patient" in shown and not shown.startswith("model.xml:")  # on its element: no file and line
    assert page.css("#message-count").text == "1"
    page.shot("error-on-state")
    page.panel("messages")
    page.css("#messages .message").click()
    assert page.js("return S.selected") == "state:greeted"
    page.css("#undo").click()
    page.settle()
    page.wait_for(lambda d: page.css("#message-count").text == "0")


def test_a_rename_to_a_name_already_taken_is_refused_and_changes_nothing(editor):
    """Two elements of one name would be one on the diagram, and renaming back would move the other."""
    page = editor()
    before = page.js("return JSON.stringify(S.tree)")
    _rename_refused(page, "action:greet-patient", "name", "identify-patient", "an action")
    _rename_refused(page, "state:greeted", "id", "detected", "a state")
    assert page.js("return JSON.stringify(S.tree)") == before
    page.shot("rename-refused")


def _rename_refused(page: Editor, element: str, field: str, taken: str, what: str) -> None:
    page.tap(element)
    page.type_into(page.css(f'#inspector input[data-attr="{field}"]'), taken)
    page.wait_for(lambda d: f"there is already {what} named '{taken}'" in page.css("#status").text)
    assert page.js("return cy.getElementById(arguments[0]).length", element) == 1
    kept = element.split(":")[1]  # the field shows the name kept
    page.wait_for(lambda d: page.css(f'#inspector input[data-attr="{field}"]').get_attribute("value") == kept)


@pytest.mark.parametrize("target", ["numeric", "classical"])
def test_the_pddl_pane_is_what_pelea_compile_writes(editor, target):
    page = editor()
    page.css('[data-tab="pddl"]').click()
    Select(page.css("#pddl-target")).select_by_visible_text(target)
    files = compile_file(SCENARIOS / "rehabilitation" / "model.xml", target=target).files
    assert page.js("return document.getElementById('pddl-domain').textContent") == files["domain.pddl"]
    assert page.js("return document.getElementById('pddl-problem-text').textContent") == files["problem.pddl"]
    page.shot(f"pddl-{target}")


def test_a_plan_is_shown_step_by_step_on_the_diagram(editor):
    page = editor()
    page.css("#plan").click()
    page.wait_for(lambda d: d.find_elements(By.CSS_SELECTOR, "#plan-panel .plan-step"))
    steps = page.driver.find_elements(By.CSS_SELECTOR, "#plan-panel .plan-step")
    assert steps[-1].text.endswith("(finish-exercise nao p1 s1 e1)")
    steps[2].click()
    assert page.js("return cy.$('.plan-current').map(e => e.id())") == ["action:greet-patient"]
    page.shot("plan-step-highlighted")


def _row_inputs(page: Editor, container, attr: str):
    return container.find_elements(By.CSS_SELECTOR, f'[data-attr="{attr}"]')


def _add_row(page: Editor, container, kind: str) -> None:
    container.find_elements(By.CSS_SELECTOR, f'button[data-add="{kind}"]')[-1].click()
    page.settle()


def _fill_last(page: Editor, panel_id: str, attr: str, value: str, select: bool = False) -> None:
    fields = page.driver.find_elements(By.CSS_SELECTOR, f'#{panel_id} [data-attr="{attr}"]')
    target = fields[-1]
    if select:
        Select(target).select_by_value(value)
        page.settle()
    else:
        page.type_into(target, value)


def test_a_new_use_case_from_a_template_checks_clean_saves_with_its_catalogues_and_runs(editor, tmp_path):
    """New from template: a shipped use case opens as a new one (no name yet, the template never
    changed), checks clean, is edited, saved under its own name with its catalogues beside it, and
    runs to its goal, recovering from an event."""
    template = SCENARIOS / "rehabilitation" / "model.xml"
    before = template.read_bytes()
    page = editor(model=None, scenario=None)
    page.css("#from-template").click()
    page.wait_for(lambda d: page.css("#template-dialog").is_displayed())
    Select(page.css("#template-name")).select_by_value("rehabilitation")
    assert "rehabilitation session" in page.css("#template-description").text
    page.shot("from-template-dialog")
    page.css("#template-confirm").click()
    page.wait_for(lambda d: "from the template rehabilitation" in page.css("#status").text)
    page.settle()
    shown = set(page.js("return cy.nodes('.state').map(n => n.id())"))
    assert shown == {f"state:{s}" for s in read_model(template).states}
    assert [m for m in page.js("return S.analysis.messages") if m["severity"] == "error"] == []
    page.tap("state:waiting")
    page.type_into(page.css('#inspector input[data-attr="label"]'), "the robot waits for the child")
    page.shot("from-template-opened")
    _save_as(page, "my-session.xml", button="#save")  # a new use case: Save asks for its name
    saved = tmp_path / "my-session.xml"
    assert 'label="the robot waits for the child"' in saved.read_text()
    assert {p.name for p in tmp_path.glob("*.yaml")} == {"high_to_low.yaml", "low_to_high.yaml"}
    assert template.read_bytes() == before
    done = subprocess.run([sys.executable, "-m", "pelea_py.cli", "run", str(saved), "--set",
                           "sim_robot.command_duration=0.05", "--inject-after", "correct-pose", "patient-left p1",
                           "--runs-dir", str(tmp_path / "runs")], capture_output=True, text=True, timeout=300, cwd=tmp_path)
    assert done.returncode == 0 and "GOAL REACHED" in done.stdout, done.stdout[-2000:]
    assert f"catalogues (from the model's folder): highToLow {tmp_path.resolve() / 'high_to_low.yaml'}" in done.stdout


def _new_island(page: Editor, start: str, joining: str) -> None:
    """A new island from state ``start`` (its restoration point), and state ``joining`` put in it from its form."""
    page.tap(f"state:{start}")
    page.css("#new-island").click()
    page.settle()
    page.tap(f"state:{joining}")
    Select(page.css('#inspector select[data-attr="island"]')).select_by_value("island-1")
    page.settle()


def _insert_pattern(page: Editor, name: str, types: dict[str, str], said: str = "") -> None:
    """Insert pattern NAME with the dialog; done when it is one more edit (or, refused, the status says SAID)."""
    edits = page.js("return S.undo.length")
    page.css("#insert-pattern").click()
    page.wait_for(lambda d: page.css("#pattern-dialog").is_displayed())
    Select(page.css("#pattern-name")).select_by_value(name)
    for kind, chosen in types.items():
        Select(page.css(f'#pattern-types select[data-pattern-type="{kind}"]')).select_by_value(chosen)
    page.shot(f"pattern-{name}-dialog")
    page.css("#pattern-confirm").click()
    if said:
        page.wait_for(lambda d: said in page.css("#status").text)
    else:
        page.wait_for(lambda d: page.js("return S.undo.length") > edits)
    page.settle()


def test_a_pattern_goes_in_at_the_chosen_state_with_its_catalogue_lines_and_undo_takes_it_back(editor, tmp_path):
    """Encourage-until-ready at the rehabilitation's last state, its person the model's patient: one edit
    that checks clean, draws its while-loop, saves with its catalogue lines, and Undo removes all of it."""
    page = editor()
    before = set(page.js("return cy.nodes('.state').map(n => n.id())"))
    _insert_pattern(page, "encourage-until-ready", {}, said="choose")  # nothing selected: it says where to start
    assert "choose the state encourage until ready: a while-loop starts from first" in page.css("#status").text
    page.tap("state:exercise-done")
    _insert_pattern(page, "encourage-until-ready", {"person": "patient"})
    shown = set(page.js("return cy.nodes('.state').map(n => n.id())"))
    assert shown - before == {"state:waiting-for-ready", "state:activity-ready"}
    assert [m["text"] for m in page.js("return S.analysis.messages")] == []
    assert page.js("return cy.edges().filter(e => e.data('source') === e.data('target')).length") >= 1  # encourage
    assert page.js("return S.selected") == "state:waiting-for-ready"
    page.shot("pattern-inserted")
    _save_as(page, "with-pattern.xml")
    saved = (tmp_path / "with-pattern.xml").read_text()
    assert '<while-loop state="waiting-for-ready" until="ready" until-args="?p" exit="begin-activity"/>' in saved
    assert '<action name="invite-person" from="exercise-done" to="waiting-for-ready">' in saved
    high = yaml.safe_load((tmp_path / "high_to_low.yaml").read_text())
    assert high["actions"]["encourage"] == {"parameters": ["r", "p"],
                                            "commands": [{"command": "say", "args": ["Come on, {p}, you can do it!"]}]}
    checked = subprocess.run([sys.executable, "-m", "pelea_py.cli", "check", str(tmp_path / "with-pattern.xml")],
                             capture_output=True, text=True, timeout=300, cwd=tmp_path)
    assert checked.returncode == 0 and "no errors" in checked.stdout, checked.stdout + checked.stderr
    page.css("#undo").click()
    page.settle()
    assert set(page.js("return cy.nodes('.state').map(n => n.id())")) == before
    assert "encourage" not in page.js("return Object.keys(S.catalogues.high_to_low.actions)")


def _guide_step(page: Editor) -> int:
    """The walk-through's step to do now (the number of steps: all done)."""
    return int(page.js("return document.getElementById('guide').dataset.step"))


def test_a_new_use_case_built_in_the_page_alone_compiles_and_solves(editor, tmp_path):
    """Built as the Guide tab says, step by step: the guide opens with the empty use case and ticks each
    step when the model has it."""
    page = editor(model=None, scenario=None)
    assert page.css("#guide").is_displayed() and _guide_step(page) == 0
    assert "First steps" in page.css("#guide").text
    page.shot("guide-at-start")
    page.panel("types")
    for name in ("robot", "child"):
        _add_row(page, page.css("#types"), "type")
        _fill_last(page, "types", "name", name)
    page.panel("predicates")
    for name, kind, params in (("child-here", "sensed", [("c", "child")]),
                               ("greeted", "internal", [("r", "robot"), ("c", "child")]),
                               ("child-gone", "sensed", [("c", "child")])):
        _add_row(page, page.css("#predicates"), "predicate")
        card = page.driver.find_elements(By.CSS_SELECTOR, "#predicates .card")[-1]
        page.type_into(_row_inputs(page, card, "name")[0], name)
        card = page.driver.find_elements(By.CSS_SELECTOR, "#predicates .card")[-1]
        card.find_element(By.CSS_SELECTOR, f'input[data-kind="{kind}"]').click()
        page.settle()
        for param, kind_ in params:
            card = page.driver.find_elements(By.CSS_SELECTOR, "#predicates .card")[-1]
            _add_row(page, card, "param")
            card = page.driver.find_elements(By.CSS_SELECTOR, "#predicates .card")[-1]
            page.type_into(_row_inputs(page, card, "name")[-1], param)
            card = page.driver.find_elements(By.CSS_SELECTOR, "#predicates .card")[-1]
            Select(_row_inputs(page, card, "type")[-1]).select_by_value(kind_)
            page.settle()
    assert _guide_step(page) == 2  # types and facts are there: the states now
    # three states, two actions: waiting -> child-arrived -> child-greeted
    for _ in range(3):
        page.css("#new-state").click()
        page.settle()
    names = {"state-1": "waiting", "state-2": "child-arrived", "state-3": "child-greeted"}
    for old, new in names.items():
        page.tap(f"state:{old}")
        page.type_into(page.css('#inspector input[data-attr="id"]'), new)
    for fact_state, predicate, args in (("child-arrived", "child-here", "?c"), ("child-greeted", "greeted", "?r ?c")):
        page.tap(f"state:{fact_state}")
        _add_row(page, page.css("#inspector"), "fact")
        _fill_last(page, "inspector", "predicate", predicate, select=True)
        # the predicate's arguments come with it, as variables named after its parameters
        filled = page.driver.find_elements(By.CSS_SELECTOR, '#inspector input[data-attr="args"]')[-1]
        assert filled.get_attribute("value") == args
        _fill_last(page, "inspector", "args", args)
    for source, target, name, predicate, args in (("waiting", "child-arrived", "see-child", "child-here", "?c"),
                                                  ("child-arrived", "child-greeted", "greet-child", "greeted", "?r ?c")):
        page.css("#new-action").click()
        page.tap(f"state:{source}")
        page.tap(f"state:{target}")
        page.type_into(page.css('#inspector input[data-attr="name"]'), name)
        _add_row(page, page.css("#inspector"), "add")
        Select(page.driver.find_elements(By.CSS_SELECTOR, '#inspector select[data-attr="predicate"]')[-1]).select_by_value(
            predicate)
        page.settle()
        _fill_last(page, "inspector", "args", args)
    assert _guide_step(page) == 4
    # an island from the arrived state, and the greeted state dragged into it (here: chosen in its form)
    _new_island(page, "child-arrived", "child-greeted")
    page.css('[data-tab="flow"]').click()
    page.shot("new-use-case-nominal-flow")
    # the event and its corrective action
    page.css("#new-event").click()
    page.settle()
    page.type_into(page.css('#inspector input[data-attr="name"]'), "child-left")
    _add_row(page, page.css("#inspector"), "param")
    _fill_last(page, "inspector", "name", "c")
    Select(page.driver.find_elements(By.CSS_SELECTOR, '#inspector select[data-attr="type"]')[-1]).select_by_value("child")
    page.settle()
    Select(page.driver.find_elements(By.CSS_SELECTOR, '#inspector select[data-attr="predicate"]')[0]).select_by_value(
        "child-gone")
    page.settle()
    _fill_last(page, "inspector", "args", "?c")
    _add_row(page, page.css("#inspector"), "add")
    rows = page.driver.find_elements(By.CSS_SELECTOR, "#inspector .rows")[1]
    Select(rows.find_elements(By.CSS_SELECTOR, 'select[data-attr="tag"]')[-1]).select_by_value("delete")
    page.settle()
    rows = page.driver.find_elements(By.CSS_SELECTOR, "#inspector .rows")[1]
    Select(rows.find_elements(By.CSS_SELECTOR, 'select[data-attr="predicate"]')[-1]).select_by_value("child-here")
    page.settle()
    rows = page.driver.find_elements(By.CSS_SELECTOR, "#inspector .rows")[1]
    page.type_into(rows.find_elements(By.CSS_SELECTOR, 'input[data-attr="args"]')[-1], "?c")
    page.tap(page.js("return cy.nodes('.corrective').id()"))
    page.type_into(page.css('#inspector input[data-attr="name"]'), "call-child")
    for section, kind, predicate, args in ((0, "fact", "child-gone", "?c"), (1, "add", "child-here", "?c"),
                                          (1, "add", "child-gone", "?c")):
        rows = page.driver.find_elements(By.CSS_SELECTOR, "#inspector .rows")[section]
        _add_row(page, rows, kind)
        rows = page.driver.find_elements(By.CSS_SELECTOR, "#inspector .rows")[section]
        Select(rows.find_elements(By.CSS_SELECTOR, 'select[data-attr="predicate"]')[-1]).select_by_value(predicate)
        page.settle()
        rows = page.driver.find_elements(By.CSS_SELECTOR, "#inspector .rows")[section]
        page.type_into(rows.find_elements(By.CSS_SELECTOR, 'input[data-attr="args"]')[-1], args)
    rows = page.driver.find_elements(By.CSS_SELECTOR, "#inspector .rows")[1]
    Select(rows.find_elements(By.CSS_SELECTOR, 'select[data-attr="tag"]')[-1]).select_by_value("delete")
    page.settle()
    page.shot("new-use-case-event-tab")
    assert _guide_step(page) == 6
    # the problem: one robot, one child, the child greeted
    page.panel("problems")
    _add_row(page, page.css("#problems"), "problem")
    for name, kind in (("nao", "robot"), ("ana", "child")):
        _add_row(page, page.css("#problems"), "object")
        _fill_last(page, "problems", "name", name)
        _fill_last(page, "problems", "type", kind, select=True)
    _add_row(page, page.css("#problems"), "fact")  # the last 'fact' button: the goals
    _fill_last(page, "problems", "predicate", "greeted", select=True)
    goal_args = page.driver.find_elements(By.CSS_SELECTOR, '#problems input[data-attr="args"]')[-1]
    assert goal_args.get_attribute("value") == ""  # a problem names objects: only the therapist knows which
    assert goal_args.get_attribute("placeholder") == "objects (nao p1)"
    _fill_last(page, "problems", "args", "nao ana")
    page.wait_for(lambda d: page.css("#status").text.startswith("no errors"))
    page.shot("new-use-case-flow-and-problem")
    assert _guide_step(page) == 7  # all there but the save
    _save_as(page, "greeting.xml", button="#save")  # a new use case: Save asks for its name in the page
    page.panel("guide")
    assert _guide_step(page) == 8 and "Done: the use case is whole" in page.css("#guide").text
    page.shot("guide-done")
    page.css("#undo").click()  # undone, its step is to do again
    page.settle()
    assert _guide_step(page) < 8
    page.css("#redo").click()
    page.settle()
    model = tmp_path / "greeting.xml"
    use_case = read_model(model)
    assert [s for s in use_case.states] == ["waiting", "child-arrived", "child-greeted"]
    assert [i.restoration_point for i in use_case.islands] == ["child-arrived"]
    assert [e.name for e in use_case.events] == ["child-left"]
    done = subprocess.run([sys.executable, "-m", "pelea_py.cli", "compile", str(model), "-o", str(tmp_path / "out")],
                          capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    from pelea_py.core.pddl_input import load_task
    from pelea_py.planners.up_engines import solve

    outcome = solve(load_task(tmp_path / "out" / "domain.pddl", tmp_path / "out" / "problem.pddl").problem)
    assert outcome.solved and [a for a, _ in outcome.steps] == ["see-child", "greet-child"]


#: Counts what a person does in the page, as the page sees it: a click (a button, a tab, a checkbox), a
#: field typed and left, a choice in a list, a tap on the diagram (a click on the canvas is its tap).
_COUNT_UI_ACTIONS = """
window.uiActions = {click: 0, typed: 0, chosen: 0, tap: 0};
document.addEventListener('click', e => {
  if (!e.target.closest('#cy') && !['SELECT', 'OPTION'].includes(e.target.tagName)) uiActions.click++;
}, true);
document.addEventListener('change', e => {
  if (e.target.tagName === 'SELECT') uiActions.chosen++;
  else if (e.target.tagName === 'INPUT' && e.target.type !== 'checkbox') uiActions.typed++;
}, true);
cy.on('tap', () => uiActions.tap++);
"""


def _saved_and_counted(page: Editor, shot: str) -> dict:
    """Fit, a clean check, Save as memory-game.xml: the UI actions the page counted, kept in test-output."""
    page.css('[data-tab="flow"]').click()
    page.css("#fit").click()
    page.settle()
    page.shot(shot)
    assert [m["text"] for m in page.js("return S.analysis.messages") if m["severity"] == "error"] == []
    _save_as(page, "memory-game.xml", button="#save")
    counted = page.js("return uiActions")
    counted["total"] = sum(counted.values())
    SHOTS.mkdir(parents=True, exist_ok=True)
    (SHOTS / f"{shot}-ui-actions.json").write_text(json.dumps(counted, indent=2))
    return counted


def _rename(page: Editor, element: str, attr: str, value: str) -> None:
    page.tap(element)
    page.type_into(page.css(f'#inspector input[data-attr="{attr}"]'), value)


def test_a_memory_game_is_built_from_a_template_and_patterns_in_few_ui_actions_and_runs(editor, tmp_path):
    """The therapist's memory game (residents take turns to find pairs of cards; the robot encourages
    one who hesitates at the end), built as a person would: New from template (the group quiz), the
    phases and moves renamed, Insert pattern (encourage until ready), an action to a new state, the
    events renamed, a goal added, Save. Every UI action is counted by the page; the game checks clean
    and runs to its goal through a resident leaving mid-round."""
    page = editor(model=None, scenario=None)
    page.js(_COUNT_UI_ACTIONS)
    page.css("#from-template").click()
    page.wait_for(lambda d: page.css("#template-dialog").is_displayed())
    Select(page.css("#template-name")).select_by_value("group-quiz")
    page.css("#template-confirm").click()
    page.wait_for(lambda d: "from the template group-quiz" in page.css("#status").text)
    page.settle()
    for old, new in (("quiz", "round"), ("asked", "cards-shown"), ("answered", "cards-turned")):
        _rename(page, f"state:{old}", "id", new)
    for old, new in (("start-quiz", "start-game"), ("ask-question", "show-cards"), ("give-feedback", "judge-pair"),
                     ("end-quiz", "end-game")):
        _rename(page, f"action:{old}", "name", new)
    _rename(page, "island:quiz", "name", "game")
    page.tap("state:closing")  # the resident who hesitates to tidy up is encouraged until ready
    _insert_pattern(page, "encourage-until-ready", {"person": "resident"})
    page.tap("state:activity-ready")
    page.driver.find_element(By.XPATH, "//*[@id='inspector']//button[text()='+ action from here']").click()
    spot = page.js("const b = cy.elements().renderedBoundingBox(), c = cy.container();"
                   "return [(b.x1 + b.x2) / 2, Math.min(b.y2 + 60, c.clientHeight - 20), c.clientWidth, c.clientHeight]")
    from selenium.webdriver.common.action_chains import ActionChains
    ActionChains(page.driver).move_to_element_with_offset(page.css("#cy"), spot[0] - spot[2] / 2,
                                                          spot[1] - spot[3] / 2).click().perform()
    page.settle()
    page.type_into(page.css('#inspector input[data-attr="id"]'), "tidied-up")
    made = page.js("return cy.edges().filter(e => e.target().id() === 'state:tidied-up').id()")
    _rename(page, made, "name", "thank-resident")
    _add_row(page, page.css("#inspector"), "add")
    Select(page.driver.find_elements(By.CSS_SELECTOR, '#inspector select[data-attr="predicate"]')[-1]).select_by_value(
        "greeted")
    page.settle()
    for old, new in (("resident-dozes", "resident-tired"), ("resident-leaves", "resident-left"), ("loud-noise", "noise")):
        page.css(f'[data-tab="event:{old}"]').click()
        page.settle()
        page.type_into(page.css('#inspector input[data-attr="name"]'), new)
    page.panel("problems")
    page.type_into(page.driver.find_elements(By.CSS_SELECTOR, '#problems input[data-attr="name"]')[0], "memory-afternoon")
    _add_row(page, page.css("#problems"), "fact")  # the last 'fact' button: a goal
    _fill_last(page, "problems", "predicate", "activity-begun", select=True)
    _fill_last(page, "problems", "args", "ann")
    counted = _saved_and_counted(page, "memory-game-from-a-template")
    assert counted["total"] <= 200, counted  # the bound, from a template (the first try from nothing took 415)
    game = read_model(tmp_path / "memory-game.xml")
    assert (len(game.states), len(game.actions), len(game.islands), len(game.events)) == (9, 12, 2, 3)
    assert len(game.for_loops) == 1 and len(game.while_loops) == 1
    done = subprocess.run([sys.executable, "-m", "pelea_py.cli", "run", str(tmp_path / "memory-game.xml"), "--set",
                           "sim_robot.command_duration=0.05", "--inject-after", "show-cards#2", "resident-left bob",
                           "--runs-dir", str(tmp_path / "runs")], capture_output=True, text=True, timeout=300, cwd=tmp_path)
    assert done.returncode == 0 and "GOAL REACHED" in done.stdout, done.stdout[-3000:]
    assert "-> (encourage nao ann)" in done.stdout and "-> (begin-activity nao ann)" in done.stdout  # the while-loop


def test_a_memory_game_is_built_from_nothing_with_patterns_in_few_ui_actions_and_runs(editor, tmp_path):
    """The same game from an empty use case, with patterns only: a greeting phase, encourage until ready,
    rounds made an island of their own, three events, a problem. Counted by the page; it checks clean
    and runs to its goal through the resident walking away mid-round."""
    page = editor(model=None, scenario=None)
    page.js(_COUNT_UI_ACTIONS)
    _insert_pattern(page, "greeting-phase", {})  # an empty model: it brings its own start
    page.panel("problems")  # the problem first: the rounds' bound goes into every problem there is
    _add_row(page, page.css("#problems"), "problem")
    for name, kind in (("nao", "robot"), ("ann", "person")):
        _add_row(page, page.css("#problems"), "object")
        _fill_last(page, "problems", "name", name)
        _fill_last(page, "problems", "type", kind, select=True)
    page.tap("state:person-greeted")
    _insert_pattern(page, "encourage-until-ready", {})
    page.tap("state:activity-ready")
    _insert_pattern(page, "rounds", {})
    _new_island(page, "round-ready", "round-over")
    for _ in range(3):
        _insert_pattern(page, "event-with-correction", {})
    for old, new in (("person-walks-away-2", "resident-tired"), ("person-walks-away-3", "noise")):
        page.css(f'[data-tab="event:{old}"]').click()
        page.settle()
        page.type_into(page.css('#inspector input[data-attr="name"]'), new)
    page.panel("problems")
    for predicate, args in (("greeted", "nao ann"), ("rounds-done", "nao")):
        _add_row(page, page.css("#problems"), "fact")  # the last 'fact' button: a goal
        _fill_last(page, "problems", "predicate", predicate, select=True)
        _fill_last(page, "problems", "args", args)
    counted = _saved_and_counted(page, "memory-game-from-nothing")
    assert counted["total"] <= 200, counted
    game = read_model(tmp_path / "memory-game.xml")
    assert (len(game.states), len(game.islands), len(game.events)) == (8, 2, 3)
    assert len(game.for_loops) == 1 and len(game.while_loops) == 1
    high = yaml.safe_load((tmp_path / "high_to_low.yaml").read_text())
    assert {"greet-person", "encourage", "play-round", "call-person-back"} <= set(high["actions"])
    done = subprocess.run([sys.executable, "-m", "pelea_py.cli", "run", str(tmp_path / "memory-game.xml"), "--set",
                           "sim_robot.command_duration=0.05", "--inject-after", "play-round#2", "person-walks-away ann",
                           "--runs-dir", str(tmp_path / "runs")], capture_output=True, text=True, timeout=300, cwd=tmp_path)
    assert done.returncode == 0 and "GOAL REACHED" in done.stdout, done.stdout[-3000:]
    assert "-> (call-person-back ann)" in done.stdout and "say \"Come on" not in done.stdout


def test_new_effects_and_loops_start_without_an_error(editor, tmp_path):
    """A new effect comes with its predicate's arguments as variables; a new for-loop takes the one action
    that leaves its state for good as its exit and the one that comes back from the round as its last;
    a while-loop is offered sensed predicates only (what it may wait for)."""
    page = editor()
    text = (tmp_path / "model.xml").read_text()
    (tmp_path / "model.xml").write_text(re.sub(r"\s*<for-loop .*?/>", "", text, flags=re.S))
    page.driver.refresh()
    page.wait_for(lambda d: d.execute_script("return document.body.dataset.ready === 'true'"))
    page.settle()
    page.tap("action:greet-patient")
    before = len(page.driver.find_elements(By.CSS_SELECTOR, '#inspector input[data-attr="args"]'))
    page.css('#inspector button[data-add="add"]').click()
    page.settle()
    args = page.driver.find_elements(By.CSS_SELECTOR, '#inspector input[data-attr="args"]')
    assert len(args) == before + 1 and args[-1].get_attribute("value") == "?r ?p"  # detected-patient (robot, patient)
    page.tap("state:exercise-ready")
    page.css('#inspector button[data-add="for-loop"]').click()
    page.settle()
    loop = page.js("return S.tree.children.find(c => c.tag === 'workflow').children.find(c => c.tag === 'for-loop').attrs")
    assert (loop["exit"], loop["last"]) == ("finish-exercise", "finish-pose")
    messages = page.js("return S.analysis.messages.map(m => m.text)")
    assert not [m for m in messages if "last=" in m or "exit" in m], messages
    page.shot("new-for-loop")
    page.tap("state:ready-to-train")
    page.css('#inspector button[data-add="while-loop"]').click()
    page.settle()
    offered = page.js("return [...document.querySelectorAll('#inspector select[data-attr=until] option')].map(o => o.value)")
    assert offered and set(offered) <= {"detected-patient", "at-training-area", "patient-left"}, offered


def _save_as(page: Editor, name: str, button: str = "#save-as") -> None:
    page.css(button).click()
    page.wait_for(lambda d: page.css("#save-dialog").is_displayed())
    assert str(page.folder.resolve()) in page.css("#save-folder").text  # where it goes, said before it goes
    field = page.css("#save-name")
    field.send_keys(Keys.CONTROL, "a")
    field.send_keys(name)
    page.css("#save-confirm").click()
    page.wait_for(lambda d: page.css("#status").text.startswith("saved"))


def test_save_as_writes_a_new_file_and_cancel_says_nothing_was_saved(editor, tmp_path):
    page = editor()
    original = (tmp_path / "model.xml").read_text()
    page.css("#save-as").click()
    page.wait_for(lambda d: page.css("#save-dialog").is_displayed())
    page.shot("save-as-dialog")
    page.css("#save-dialog button[value=cancel]").click()
    page.wait_for(lambda d: page.css("#status").text == "not saved: no file name given")
    assert sorted(p.name for p in tmp_path.glob("*.xml")) == ["model.xml"]
    page.tap("state:greeted")
    page.type_into(page.css('#inspector input[data-attr="label"]'), "the child is greeted")
    _save_as(page, "my-session.xml")
    assert "my-session.xml" in page.css("#status").text and "unsaved" not in page.css("#status").text
    assert 'label="the child is greeted"' in (tmp_path / "my-session.xml").read_text()
    assert (tmp_path / "model.xml").read_text() == original  # the file it was opened from is left as it was
    page.type_into(page.css('#inspector input[data-attr="label"]'), "greeted, ready")  # Save now goes to the new file
    page.css("#save").click()
    page.wait_for(lambda d: page.css("#status").text.startswith("saved my-session.xml"))
    assert 'label="greeted, ready"' in (tmp_path / "my-session.xml").read_text()
    page.css("#save-as").click()  # a name that is taken is refused, in words
    page.wait_for(lambda d: page.css("#save-dialog").is_displayed())
    field = page.css("#save-name")
    field.send_keys(Keys.CONTROL, "a")
    field.send_keys("model.xml")
    page.css("#save-confirm").click()
    page.wait_for(lambda d: "already exists" in page.css("#status").text)
    assert (tmp_path / "model.xml").read_text() == original


def _drag(page: Editor, node_id: str, x: float, y: float) -> None:
    """Move a box and let go of it, through the page's own drop handler."""
    page.js("const n = cy.getElementById(arguments[0]); n.position({x: arguments[1], y: arguments[2]});"
            "n.emit('dragfree')", node_id, x, y)
    page.settle()


def test_a_state_dragged_into_an_island_joins_it_and_dragged_out_leaves(editor, tmp_path):
    page = editor()
    positions = "return Object.fromEntries(cy.nodes('.state').map(n => [n.id(), n.position()]))"
    before = page.js(positions)
    inside = page.js("return cy.getElementById('state:greeted').position()")
    _drag(page, "state:detected", inside["x"], inside["y"] + 5)  # put down on another box
    assert page.js("return cy.getElementById('state:detected').parent().id()") == "island:greeting"
    after = page.js(positions)
    # every other box stays where it was drawn (the diagram was spread four times apart), the
    # dropped one just below the box it was put on
    moved = [k for k in before if k != "state:detected" and
             max(abs(after[k]["x"] - before[k]["x"]), abs(after[k]["y"] - before[k]["y"])) > 1]  # kept rounded
    assert moved == []
    assert after["state:detected"]["y"] > inside["y"] + 30
    page.shot("state-dragged-into-island")
    far = page.js("return cy.getElementById('island:exercise').boundingBox()")
    _drag(page, "state:detected", far["x1"] - 600, far["y2"] + 600)
    assert page.js("return cy.getElementById('state:detected').parent().length") == 0
    page.css("#undo").click()
    page.settle()
    assert page.js("return cy.getElementById('state:detected').parent().id()") == "island:greeting"
    page.css("#redo").click()
    page.settle()
    assert page.js("return cy.getElementById('state:detected').parent().length") == 0
    page.css("#save").click()
    page.wait_for(lambda d: "saved" in page.css("#status").text)
    model = read_model(tmp_path / "model.xml")
    assert model.states["detected"].island is None and model.states["greeted"].island == 1
    leaving = {a.name: a.island for a in model.actions}  # an action goes with the state it leaves
    assert leaving["identify-patient"] is None and leaving["greet-patient"] == 1
    compile_file(tmp_path / "model.xml")


def test_a_command_added_in_the_catalogue_table_is_saved_and_checked(editor, tmp_path):
    page = editor()
    catalogue = page.panel("catalogue")
    box = page.css('[data-action="greet-patient"]', catalogue)
    box.find_element(By.CSS_SELECTOR, 'button[data-add="command"]').click()
    page.settle()
    box = page.css('#catalogue [data-action="greet-patient"]')
    page.type_into(box.find_elements(By.CSS_SELECTOR, 'input[data-attr="command"]')[-1], "smile")
    box = page.css('#catalogue [data-action="greet-patient"]')
    page.type_into(box.find_elements(By.CSS_SELECTOR, 'textarea[data-attr="args"]')[-1], "at {p}")
    # both fields in the page's catalogue before Save (a busy machine once saved without them)
    page.wait_for(lambda d: page.js("const a = S.catalogues.high_to_low.actions['greet-patient'].commands; "
                                    "return JSON.stringify(a[a.length - 1])") == '{"command":"smile","args":["at {p}"]}')
    page.shot("catalogue-command-added")
    page.css("#save").click()
    page.wait_for(lambda d: "saved" in page.css("#status").text)


    saved = yaml.safe_load((tmp_path / "high_to_low.yaml").read_text())
    assert saved["actions"]["greet-patient"]["commands"][-1] == {"command": "smile", "args": ["at {p}"]}
    assert (tmp_path / "low_to_high.yaml").read_bytes() == (CATALOGUES / "rehabilitation" / "low_to_high.yaml").read_bytes()
    done = subprocess.run([sys.executable, "-m", "pelea_py.cli", "check", str(tmp_path / "model.xml")],
                          capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    box = page.css('#catalogue [data-action="greet-patient"]')
    page.type_into(box.find_elements(By.CSS_SELECTOR, 'textarea[data-attr="args"]')[-1], "at {patient}")
    page.wait_for(lambda d: page.css("#message-count").text == "1")
    assert "{patient}" in page.css("#catalogue .message").text


@pytest.mark.parametrize("scenario", sorted(p.parent.name for p in SCENARIOS.glob("*/model.xml")))
def test_every_shipped_model_saved_unedited_in_the_page_is_the_same_file(editor, tmp_path, scenario):
    page = editor(scenario=scenario)
    before = {p.name: p.read_bytes() for p in tmp_path.iterdir()}
    tabs = [t.get_attribute("data-tab") for t in page.driver.find_elements(By.CSS_SELECTOR, "#canvas-tabs button")]
    for tab in tabs:  # looking at every tab and table changes nothing
        page.css(f'[data-tab="{tab}"]').click()
    for panel in ("types", "predicates", "functions", "problems", "catalogue", "inspector"):
        page.panel(panel)
    page.css('[data-tab="flow"]').click()
    page.shot(f"shipped-{scenario}")
    page.css("#save").click()
    page.wait_for(lambda d: "saved" in page.css("#status").text)
    assert {p.name: p.read_bytes() for p in tmp_path.iterdir()} == before


def test_a_model_without_positions_is_laid_out_and_saved_unchanged(editor, tmp_path):
    text = (SCENARIOS / "blocksworld" / "model.xml").read_text()
    bare = re.sub(r' (x|y)="[-0-9.]+"', "", text)
    page = editor(scenario="blocksworld")
    (tmp_path / "model.xml").write_text(bare)
    page.driver.refresh()
    page.stop()
    page = editor(scenario=None)
    boxes = page.js("return cy.nodes('.state').map(n => n.boundingBox())")
    assert len(boxes) == len(read_model(tmp_path / "model.xml").states)
    for i, a in enumerate(boxes):
        for b in boxes[i + 1:]:
            assert a["x2"] <= b["x1"] or b["x2"] <= a["x1"] or a["y2"] <= b["y1"] or b["y2"] <= a["y1"]
    page.shot("automatic-layout")
    page.css("#save").click()
    page.wait_for(lambda d: "saved" in page.css("#status").text)
    assert (tmp_path / "model.xml").read_text() == bare


def test_delete_removes_the_selected_action_and_undo_brings_it_back(editor):
    page = editor()
    page.tap("action:greet-patient")
    page.css("#cy").click()  # the diagram has the focus, not a field
    page.tap("action:greet-patient")
    page.css("#delete").click()
    page.settle()
    assert not page.js("return cy.getElementById('action:greet-patient').length")
    page.wait_for(lambda d: page.css("#message-count").text != "0")  # nothing leaves the restoration point now
    assert "patient-known" in page.css("#messages .message").get_attribute("textContent")
    assert page.js("return cy.getElementById('island:greeting').hasClass('has-error')")
    page.shot("action-deleted")
    page.driver.find_element(By.TAG_NAME, "body").send_keys(Keys.CONTROL, "z")
    page.settle()
    assert page.js("return cy.getElementById('action:greet-patient').length") == 1
    page.wait_for(lambda d: page.css("#message-count").text == "0")
    # a state takes its actions with it: said in the status, not done silently
    page.tap("state:greeted")
    page.css("#delete").click()
    page.settle()
    said = page.css("#status").get_attribute("title")
    assert said.startswith("deleted state greeted and its action(s) greet-patient, go-to-training-area"), said
    page.driver.find_element(By.TAG_NAME, "body").send_keys(Keys.CONTROL, "z")
    page.settle()
    assert page.js("return cy.getElementById('action:go-to-training-area').length") == 1


def _readable_bad_models() -> list[str]:
    from tests.test_bad_models import BAD, EXPECTED

    unreadable = {"empty", "truncated", "unclosed-element", "not-a-model"}  # pelea edit refuses these in one line
    return sorted(name for name in EXPECTED if name not in unreadable and (BAD / f"{name}.xml").exists())


@pytest.mark.parametrize("name", _readable_bad_models())
def test_every_bad_model_opens_and_shows_its_message(editor, tmp_path, name):
    from tests.test_bad_models import BAD, EXPECTED

    shutil.copy(BAD / f"{name}.xml", tmp_path / f"{name}.xml")
    page = editor(model=f"{name}.xml", scenario=None)
    line, text = EXPECTED[name]
    messages = page.js("return S.analysis.messages.map(m => m.text)")
    assert f"{name}.xml:{line}: {text}" in messages
    origin = page.url.split("/?")[0]
    errors = [e for e in page.driver.get_log("browser") if e["level"] == "SEVERE" and origin in e["message"]]
    assert errors == [], errors
    page.panel("messages")
    assert page.css("#messages .message").get_attribute("textContent").startswith(text)  # in words, no file:line
    page.css("#messages .message").click()  # goes to the element, whatever it is
    page.settle()
    assert [e for e in page.driver.get_log("browser") if e["level"] == "SEVERE" and origin in e["message"]] == []
