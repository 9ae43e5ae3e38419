"""Watching and steering a session in the editor: live on the diagram, events by button, attach, replay.

Real sessions (the six nodes over DDS on a private, localhost-only domain, started
by ``pelea run``) and the real page in headless Chromium. The page's view of the
session is compared with the run's own trace, read here with an independent rule:
the state reached is the target of the last nominal action that succeeded, or the
restoration point of the island a restorer restarted.
"""

from __future__ import annotations

import json
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from selenium.webdriver.common.by import By

from compiler.reader import read_model
from pelea_py.app.preflight import SCENARIOS
from pelea_py.report.story import read_trace
from tests.test_editor_browser import WAIT, browser, editor  # noqa: F401  (fixtures)

REHAB = read_model(SCENARIOS / "rehabilitation" / "model.xml")
SLOW = "sim_robot.command_duration=0.4"


def expected_state(records: list[dict], session: str) -> str | None:
    targets = {a.name: a.target for a in REHAB.actions}
    state = REHAB.start
    for record in records:
        message = record.get("message") or {}
        if record["topic"] != "/pelea/action_result" or message.get("session") != session:
            continue
        body = message["body"]
        if body["status"] != "succeeded":
            continue
        name = body["step"]["name"]
        if targets.get(name):
            state = targets[name]
        elif name.startswith("restore-island-"):
            state = REHAB.islands[int(name.rsplit("-", 1)[1]) - 1].restoration_point
    return state


def _normal(value):
    """JSON as the browser gives it back: 3.0 is 3."""
    if isinstance(value, float) and value.is_integer():
        return int(value)
    if isinstance(value, dict):
        return {k: _normal(v) for k, v in value.items()}
    if isinstance(value, list):
        return [_normal(v) for v in value]
    return value


def _keys(records: list[dict], session: str) -> set[str]:
    return {json.dumps(_normal([r["topic"], r["message"]]), sort_keys=True) for r in records
            if isinstance(r.get("message"), dict) and r["message"].get("session") == session}


def _stop(process: subprocess.Popen) -> None:
    if process.poll() is None:
        process.send_signal(signal.SIGINT)
        try:
            process.wait(timeout=WAIT)
        except subprocess.TimeoutExpired:
            process.kill()
            process.wait()


def test_a_session_run_from_the_page_is_followed_steered_and_recovers(editor, tmp_path):
    page = editor()
    page.panel("run-panel")
    page.css("#run-settings").send_keys(SLOW)
    page.css("#run-start").click()
    page.wait_for(lambda d: page.js("return S.live.session"))
    session = page.js("return S.live.session")
    samples = []
    page.wait_for(lambda d: samples.append(page.js(
        "return [S.live.records.length, S.live.view && S.live.view.state, S.live.view && S.live.view.running]"))
        or samples[-1][2] in ("execute-pose", "correct-pose"))
    in_view = ("const b = cy.$('edge.live-running').boundingBox(), v = cy.extent(); "
               "return cy.$('edge.live-running').nonempty() && b.x1 >= v.x1 && b.x2 <= v.x2 && b.y1 >= v.y1 && b.y2 <= v.y2")
    page.wait_for(lambda d: page.js(in_view))  # the action in flight is kept in view (the flow opens at its start)
    page.shot("live-exercise-loop")
    page.css('[data-inject="patient-left"]').click()
    page.wait_for(lambda d: "published patient-left p1" in page.css("#status").text)
    page.wait_for(lambda d: page.js("return S.live.view && S.live.view.outcome"))
    page.settle()
    assert page.js("return S.live.view.outcome") == "goal-reached"
    assert "goal-reached" in page.css("#run-status").text
    page.wait_for(lambda d: "ended: goal reached" in page.css("#status").text)  # not "published …" still
    page.wait_for(lambda d: "pelea run exited 0: the goals hold" in page.css("#run-status").text)  # how it ended
    told = page.wait_for(lambda d: "patient-left p1:" in page.css("#run-told").text and page.css("#run-told").text)
    assert "the robot does search-patient" in told and "island exercise starts again" in told  # live, in words
    assert not page.js("return cy.$('.plan-current').length")
    done = page.js("return [...S.live.view.done]")
    assert {"search-patient", "restore-island-2", "finish-exercise"} <= set(done)
    assert page.js("return S.live.view.state") == "exercise-done"
    page.css('[data-tab="event:patient-left"]').click()
    assert page.js("return cy.getElementById('corrective:patient-left/search-patient').hasClass('live-done')")
    page.shot("live-recovered")
    page.css('[data-tab="flow"]').click()
    page.wait_for(lambda d: page.css("#timeline").get_attribute("hidden") is None)
    # read in the page in one go: the strip is redrawn as records arrive, an element fetched first can go stale
    event = page.js("const e = document.querySelector('#timeline svg .event'); return e ? e.textContent : ''")
    assert event.strip().startswith("⚡ patient-left p1")
    # what the page saw is the run's trace, and its highlighted state followed it
    run_dir = next((tmp_path / "runs").glob(f"{session}"))
    trace = read_trace(run_dir / "trace.jsonl")
    page_records = page.js("return S.live.records")
    assert _keys(trace, session) <= _keys(page_records, session)  # the page misses nothing the trace has
    steps = ("/pelea/action_dispatch", "/pelea/action_result", "/robot/events")
    assert (_keys([r for r in page_records if r["topic"] in steps], session)
            == _keys([r for r in trace if r["topic"] in steps], session))
    for count, shown, _ in samples:
        assert shown == expected_state(page_records[:count], session)
    dispatched = [r["message"]["body"]["step"]["name"] for r in trace if r["topic"] == "/pelea/action_dispatch"]
    assert "search-patient" in dispatched and "restore-island-2" in dispatched
    events = [r for r in trace if r["topic"] == "/robot/events"]
    assert [e["message"]["body"] for e in events] == [{"name": "patient-left", "args": ["p1"]}]


def test_the_page_attaches_to_a_session_started_by_pelea_run(editor, tmp_path):
    runs = tmp_path / "runs"
    run = subprocess.Popen([sys.executable, "-m", "pelea_py.cli", "run", "rehabilitation", "--set", SLOW,
                            "--runs-dir", str(runs)], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    try:
        deadline = time.monotonic() + WAIT
        while not (runs / "current-run.json").exists() and time.monotonic() < deadline:
            time.sleep(0.1)
        session = json.loads((runs / "current-run.json").read_text())["session"]
        page = editor(model=None, scenario=None, extra=("--attach", "--runs-dir", str(runs)))
        assert page.css("#title").text.startswith("rehabilitation — model.xml")
        page.wait_for(lambda d: page.js("return S.live.session") == session)
        page.wait_for(lambda d: page.js("return S.live.view && S.live.view.outcome"))
        assert page.js("return S.live.view.outcome") == "goal-reached"
        assert page.js("return S.live.view.state") == "exercise-done"
        page.panel("run-panel")
        page.shot("attached-session")
        assert run.wait(timeout=WAIT) == 0
    finally:
        _stop(run)


def test_the_page_attaches_to_the_chosen_one_of_two_namespaced_sessions(editor, tmp_path):
    """Two rooms run from one runs folder on one domain; the editor follows room2 only."""
    runs = tmp_path / "runs"
    started = [subprocess.Popen([sys.executable, "-m", "pelea_py.cli", "run", "rehabilitation", "--set", SLOW,
                                 "--runs-dir", str(runs), "--namespace", room, *extra],
                                stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
               for room, extra in (("room1", ("--set", "sim_robot.delay_once=finish-exercise=8")),
                                   ("room2", ("--inject-after", "greet-patient", "patient-left p1")))]
    try:
        deadline = time.monotonic() + WAIT
        while not all((runs / f"current-run.{r}.json").exists() for r in ("room1", "room2")) and time.monotonic() < deadline:
            time.sleep(0.1)
        sessions = {r: json.loads((runs / f"current-run.{r}.json").read_text())["session"] for r in ("room1", "room2")}
        page = editor(model=None, scenario=None, extra=("--attach", "--namespace", "room2", "--runs-dir", str(runs)))
        page.wait_for(lambda d: page.js("return S.live.session") == sessions["room2"])
        page.wait_for(lambda d: page.js("return S.live.view && S.live.view.outcome"))
        assert page.js("return S.live.view.outcome") == "goal-reached"
        heard = page.js("return S.live.records.filter(r => r.message).map(r => r.message.session)")
        assert heard and set(heard) == {sessions["room2"]}, set(heard)  # room1's messages never reached it
        events = page.js("return S.live.records.filter(r => r.topic === '/robot/events').length")
        assert events == 1  # room2's own event
        page.shot("attached-namespaced-session")
        # From the page itself: room1 (still running, slower) chosen in the Run panel's list and attached.
        page.panel("run-panel")
        page.wait_for(lambda d: "/room1" in page.js("return [...document.getElementById('run-namespace').options]"
                                                    ".map(o => o.value)"))
        page.js("document.getElementById('run-namespace').value = '/room1'")
        page.css("#run-attach").click()
        page.wait_for(lambda d: page.js("return S.live.session") == sessions["room1"])
        page.wait_for(lambda d: page.js("return S.live.view && S.live.view.outcome"))
        heard = page.js("return S.live.records.filter(r => r.message).map(r => r.message.session)")
        assert heard and set(heard) == {sessions["room1"]}, set(heard)
        page.shot("attached-from-the-page-to-room1")
        assert all(p.wait(timeout=WAIT) == 0 for p in started)
    finally:
        for process in started:
            _stop(process)


def test_a_finished_run_replayed_to_its_middle_shows_that_moment(editor, tmp_path):
    runs = tmp_path / "runs"
    done = subprocess.run([sys.executable, "-m", "pelea_py.cli", "run", "rehabilitation", "--set",
                           "sim_robot.command_duration=0.2", "--inject-after", "correct-pose", "patient-left p1",
                           "--runs-dir", str(runs)], capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stdout[-2000:]
    (run_dir,) = [p.parent for p in runs.glob("*/trace.jsonl")]
    trace = read_trace(run_dir / "trace.jsonl")
    session = next(r["message"]["session"] for r in trace if r["topic"] == "/pelea/status")
    page = editor(extra=("--runs-dir", str(runs)))
    page.panel("run-panel")
    page.wait_for(lambda d: run_dir.name in page.css("#replay-run").get_attribute("innerHTML"))
    page.css("#replay-load").click()
    page.wait_for(lambda d: page.js("return S.live.replay && S.live.replay.records.length") == len(trace))
    # the recovery in the therapist's words, from the run's own model; the planner's names never in it
    told = page.wait_for(lambda d: "patient-left p1:" in page.css("#run-told").text and page.css("#run-told").text)
    assert "the robot does search-patient p1" in told and "then island exercise starts again at exercise-ready" in told
    assert "restore-island" not in told and "can-continue" not in told
    assert "can-continue" in page.css("#run-told li").get_attribute("title")  # the planner's reason, on hover
    plan = page.js("return [...document.querySelectorAll('#run-plan .plan-step')].map(s => [s.textContent, s.title])")
    assert any(text.endswith("island exercise starts again at exercise-ready") and "restore-island-2" in title
            for text, title in plan), plan  # the bookkeeping step in words, its PDDL name on hover
    page.shot("replay-told-in-words")
    # the slider moves by the session's steps (each action done, the event, the end), not by records
    steps = page.js("return S.live.replay.steps.map(s => s.said)")
    assert len(steps) < len(trace) / 3 and steps[-1] == "the end: goal reached" and "⚡ patient-left p1" in steps
    assert sum(s.endswith(" succeeded") for s in steps) == len({r["message"]["body"]["dispatch_id"] for r in trace
                                                               if r["topic"] == "/pelea/action_result"})
    middle = next(k for k in range(len(steps) // 2, len(steps)) if steps[k].endswith(" succeeded")) + 1
    page.js("const s = document.getElementById('replay-slider'); s.value = arguments[0];"
            "s.dispatchEvent(new Event('input'))", middle)
    page.settle()
    assert f"step {middle} of {len(steps)} — {steps[middle - 1]}" in page.css("#run-status").text
    expected = expected_state(trace[:page.js("return S.live.replay.at")], session)
    assert expected not in (REHAB.start, "exercise-done")
    assert page.js("return S.live.view.state") == expected
    assert page.js(f"return cy.getElementById('state:{expected}').hasClass('live-state')")
    page.wait_for(lambda d: page.css("#timeline").get_attribute("hidden") is None)
    buttons = page.js("return [...document.querySelectorAll('#run-events button')].map(b => b.disabled)")
    assert buttons and all(buttons)  # an event during a replay would go nowhere: its buttons are off
    page.shot("replay-middle")
    report = tmp_path / "report.html"
    made = subprocess.run([sys.executable, "-m", "pelea_py.cli", "report", str(run_dir), "-o", str(report)],
                          capture_output=True, text=True, timeout=120)
    assert made.returncode == 0, made.stderr
    html = report.read_text()
    assert "goal-reached" in html and "⚡ patient-left p1" in html and "search-patient" in html
    assert "The session reached its goal." in html
    assert html.index("The flow, and the path the session took") < html.index("What happened") < html.index("For engineers")
    assert 'data-key="state:exercise-ready"' in html  # the flow drawn, its states outlined where the session went
    assert "waiting → detected → patient-known" in html  # the path, and the event where it came: the pose
    assert re.search(r"⚡ patient-left p1 → (pose-checked → )?exercise-ready", html)  # in flight may end first
    assert "then island exercise starts again at exercise-ready" in html
    assert "<script" not in html and "http" not in html.replace('xmlns="http://www.w3.org/2000/svg"', "")
    picture = tmp_path / "timeline.svg"
    assert subprocess.run([sys.executable, "-m", "pelea_py.cli", "report", str(run_dir), "-o", str(picture)],
                          timeout=120).returncode == 0
    from lxml import etree

    spans = etree.parse(str(picture)).getroot().findall(".//{http://www.w3.org/2000/svg}rect[@class='span succeeded']")
    dispatches = {r["message"]["body"]["dispatch_id"] for r in trace if r["topic"] == "/pelea/action_dispatch"}
    assert len(spans) == len(dispatches)


def test_stop_ends_the_session_like_ctrl_c_and_leaves_nothing_running(editor, tmp_path):
    page = editor()
    page.panel("run-panel")
    page.css("#run-settings").send_keys("sim_robot.command_duration=2")
    page.css("#run-start").click()
    page.wait_for(lambda d: page.js("return S.live.view && S.live.view.running"))
    run = json.loads((tmp_path / "runs" / "current-run.json").read_text())
    pids = [run["pid"], *run["nodes"].values()]
    page.css("#run-stop").click()
    page.wait_for(lambda d: "stopped the session" in page.css("#status").text)
    assert not (tmp_path / "runs" / "current-run.json").exists()
    log = (tmp_path / "runs" / "editor-run.log").read_text()
    assert "interrupted: stopping every node" in log
    for pid in pids:
        assert not Path(f"/proc/{pid}").exists() or "zombie" in Path(f"/proc/{pid}/status").read_text().lower()
    assert page.js("return S.live.view.outcome") is None  # stopped, not reached: the page does not say goal
    # the ended session is steered no more: an event is not "published" to whatever robot listens
    page.css('[data-inject="patient-left"]').click()
    page.wait_for(lambda d: "has ended; nothing published" in page.css("#status").text)
    page.css("#run-stop").click()
    page.wait_for(lambda d: "has already ended; nothing to stop" in page.css("#status").text)
