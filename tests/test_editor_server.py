"""The editor's server without a browser: the token, the folder it may touch, bad requests, saving.

Saving must give back the expert's file: a model opened and saved unedited is the
same bytes, an edit changes exactly its own lines, hand edits (comments, line
breaks inside tags) survive.
"""

from __future__ import annotations

import copy
import difflib
import json
import shutil
from pathlib import Path

import pytest
from starlette.testclient import TestClient

from compiler import compile_file
from pelea_py.app.preflight import CATALOGUES, SCENARIOS
from pelea_py.editor.server import MAX_BODY, EditorState, create_app

SHIPPED = sorted(p.parent.name for p in SCENARIOS.glob("*/model.xml"))


def _open(folder: Path, scenario: str = "rehabilitation") -> tuple[TestClient, EditorState]:
    shutil.copy(SCENARIOS / scenario / "model.xml", folder / "model.xml")
    for catalogue in (CATALOGUES / scenario).glob("*.yaml"):
        shutil.copy(catalogue, folder / catalogue.name)
    state = EditorState.open(folder / "model.xml")
    client = TestClient(create_app(state), base_url="http://127.0.0.1")
    assert client.get(f"/?token={state.token}", follow_redirects=False).status_code == 303
    return client, state


def _node(tree: dict, *path: tuple[str, str, str]) -> dict:
    """The element reached by (tag, attribute, value) steps, searching islands too."""
    node = tree
    for tag, attribute, value in path:
        candidates = [c for c in node["children"] if c["tag"] == tag and c["attrs"].get(attribute) == value]
        candidates += [g for c in node["children"] if c["tag"] == "island" for g in c["children"]
                       if g["tag"] == tag and g["attrs"].get(attribute) == value]
        node = candidates[0]
    return node


def _section(tree: dict, tag: str) -> dict:
    return next(c for c in tree["children"] if c["tag"] == tag)


def test_every_request_needs_the_token(tmp_path):
    state = EditorState.open(_copy_model(tmp_path))
    client = TestClient(create_app(state), base_url="http://127.0.0.1")
    assert client.get("/").status_code == 403
    assert client.get("/api/model").status_code == 403
    assert client.get("/static/editor/main.js").status_code == 403
    assert client.get("/?token=wrong").status_code == 403
    assert client.post("/api/save", json={"tree": {}}).status_code == 403
    answer = client.get(f"/?token={state.token}", follow_redirects=False)
    assert answer.status_code == 303 and "token" not in answer.headers["location"]
    assert client.get("/api/model").status_code == 200  # the cookie now carries it
    other = TestClient(create_app(state), base_url="http://127.0.0.1")
    other.cookies.set("pelea-editor-token", "guess")
    assert other.get("/api/model").status_code == 403


def test_the_pages_script_and_style_are_asked_for_again_at_each_load(tmp_path):
    """Kept by the browser, an old style beside an upgraded page drew no diagram at all."""
    state = EditorState.open(_copy_model(tmp_path))
    client = TestClient(create_app(state), base_url="http://127.0.0.1")
    client.get(f"/?token={state.token}")
    for path in ("/static/editor/main.js", "/static/editor.css", "/static/vendor/cytoscape.min.js"):
        answer = client.get(path)
        assert answer.status_code == 200 and answer.headers["cache-control"] == "no-cache", path
        again = client.get(path, headers={"if-none-match": answer.headers["etag"]})
        assert again.status_code == 304  # unchanged: not sent twice


def _copy_model(folder: Path, scenario: str = "rehabilitation") -> Path:
    shutil.copy(SCENARIOS / scenario / "model.xml", folder / "model.xml")
    return folder / "model.xml"


def test_nothing_outside_the_model_folder_is_read_or_written(tmp_path):
    folder = tmp_path / "mine"
    folder.mkdir()
    (tmp_path / "secret.txt").write_text("private")
    state = EditorState(folder, None)
    client = TestClient(create_app(state), base_url="http://127.0.0.1")
    client.get(f"/?token={state.token}")
    for path in ("/static/../../secret.txt", "/static/%2e%2e/%2e%2e/secret.txt", "/static/..%2fserver.py",
                 "/../secret.txt"):
        answer = client.get(path)
        assert answer.status_code in (400, 404) and "private" not in answer.text and "def " not in answer.text
    tree = client.get("/api/model").json()["tree"]
    for name in ("../escaped.xml", "/tmp/escaped.xml", "sub/dir.xml", "..xml", "model.txt", ""):
        answer = client.post("/api/save", json={"tree": tree, "file_name": name})
        assert answer.status_code == 400, name
        assert "not a file name" in answer.json()["error"]
    assert not (tmp_path / "escaped.xml").exists() and list(folder.iterdir()) == []
    assert client.post("/api/save", json={"tree": tree, "file_name": "play.xml"}).status_code == 200
    assert [p.name for p in folder.iterdir()] == ["play.xml"]
    for name in ("../escaped.xml", "sub/dir.xml", "play.xml"):  # Save as: the same rule, and no overwriting
        answer = client.post("/api/save", json={"tree": tree, "file_name": name, "save_as": True})
        assert answer.status_code == 400, name
    assert not (tmp_path / "escaped.xml").exists() and [p.name for p in folder.iterdir()] == ["play.xml"]


def test_malformed_requests_get_an_error_and_the_server_goes_on(tmp_path):
    client, state = _open(tmp_path)
    before = (tmp_path / "model.xml").read_bytes()
    bad = [
        client.post("/api/check", content=b"not json", headers={"content-type": "application/json"}),
        client.post("/api/check", json=[1, 2]),
        client.post("/api/check", json={"tree": 5}),
        client.post("/api/check", json={"tree": {"tag": "use-case", "attrs": {"name": 3}}}),
        client.post("/api/check", json={"tree": {"tag": "use-case", "children": [{"tag": "no spaces"}]}}),
        client.post("/api/save", json={"tree": {"tag": "other-root"}}),
        client.post("/api/check", json={"tree": client.get("/api/model").json()["tree"], "catalogues": {"x": 1}}),
        client.post("/api/check", content=b"{" + b" " * (MAX_BODY + 10) + b"}",
                    headers={"content-type": "application/json"}),
        client.post("/api/run/attach", json={"namespace": "/_room"}),  # pelea run --namespace refuses it too
        client.post("/api/run/attach", json={"namespace": 7}),
        client.get("/api/told?run=../elsewhere"),
    ]
    for answer in bad:
        assert answer.status_code == 400 and answer.json()["error"], answer.text
    assert (tmp_path / "model.xml").read_bytes() == before
    assert client.get("/api/model").status_code == 200


@pytest.mark.parametrize("scenario", SHIPPED)
def test_a_shipped_model_saved_unedited_is_the_same_file(tmp_path, scenario):
    client, state = _open(tmp_path, scenario)
    before = {p.name: p.read_bytes() for p in tmp_path.iterdir()}
    opened = client.get("/api/model").json()
    assert not [m for m in opened["analysis"]["messages"] if m["severity"] == "error"]
    answer = client.post("/api/save", json={"tree": opened["tree"], "catalogues": opened["catalogues"]})
    assert answer.status_code == 200 and answer.json()["saved"] == ["model.xml"]
    assert {p.name: p.read_bytes() for p in tmp_path.iterdir()} == before


def test_an_edit_changes_exactly_its_line_and_hand_edits_survive(tmp_path):
    model = _copy_model(tmp_path)
    text = model.read_text().replace(
        '<predicate name="greeted-patient" kind="internal">',
        '<!-- a note the therapist wrote by hand -->\n    <predicate name="greeted-patient"\n'
        '               kind="internal">')
    model.write_text(text)
    state = EditorState.open(model)
    client = TestClient(create_app(state), base_url="http://127.0.0.1")
    client.get(f"/?token={state.token}")
    tree = client.get("/api/model").json()["tree"]
    _node(_section(tree, "predicates"), ("predicate", "name", "pose-executed"))["attrs"]["persistent"] = "true"
    assert client.post("/api/save", json={"tree": tree}).status_code == 200
    after = model.read_text()
    changed = [line for line in difflib.ndiff(text.splitlines(), after.splitlines()) if line[:1] in "+-"]
    assert changed == ['-     <predicate name="pose-executed" kind="internal">',
                       '+     <predicate name="pose-executed" kind="internal" persistent="true">']
    assert "a note the therapist wrote by hand" in after and 'greeted-patient"\n               kind' in after
    compile_file(model)  # still a model


def test_each_message_names_the_element_it_concerns(tmp_path):
    client, _ = _open(tmp_path)
    tree = client.get("/api/model").json()["tree"]
    edited = copy.deepcopy(tree)
    state = _node(_section(edited, "workflow"), ("state", "id", "greeted"))
    state["children"].append({"tag": "fact", "attrs": {"predicate": "greeted-patinet", "args": "?r ?p"},
                              "text": None, "children": []})
    messages = client.post("/api/check", json={"tree": edited}).json()["messages"]
    assert len(messages) == 1 and messages[0]["severity"] == "error"
    assert "greeted-patinet" in messages[0]["text"] and messages[0]["text"].startswith("model.xml:")
    node = edited
    for index in messages[0]["path"]:
        node = node["children"][index]
    assert node["attrs"].get("predicate") == "greeted-patinet"
    assert (tmp_path / "model.xml").read_bytes() == (SCENARIOS / "rehabilitation" / "model.xml").read_bytes()


def test_a_goal_no_plan_can_reach_is_shown_on_its_problem_as_the_therapist_draws(tmp_path):
    """As pelea check says it: the goal asks for an exercise done by a patient never identified (the
    session identifies her first, for good), so the problem is flagged while drawing, not after a
    session has started every node."""
    client, _ = _open(tmp_path)
    edited = copy.deepcopy(client.get("/api/model").json()["tree"])
    problem = _node(_section(edited, "problems"), ("problem", "name", "session-1"))
    goal = next(c for c in problem["children"] if c["tag"] == "goal")
    goal["children"].append({"tag": "fact", "attrs": {"predicate": "identified-patient", "args": "nao p1",
                                                      "negated": "true"}, "text": None, "children": []})
    messages = client.post("/api/check", json={"tree": edited}).json()["messages"]
    (unreachable,) = [m for m in messages if "can never reach its goal" in m["text"]]
    assert unreachable["severity"] == "error" and unreachable["target"] is None
    assert "problem 'session-1'" in unreachable["text"]
    node = edited
    for index in unreachable["path"]:
        node = node["children"][index]
    assert node["tag"] == "problem" and node["attrs"]["name"] == "session-1"


def test_pddl_export_and_plan_are_the_compilers_and_the_planners(tmp_path):
    client, _ = _open(tmp_path)
    opened = client.get("/api/model").json()
    for target in ("numeric", "classical"):
        compiled = compile_file(SCENARIOS / "rehabilitation" / "model.xml", target=target).files
        assert opened["analysis"]["pddl"][target] == {n: t for n, t in compiled.items() if n.endswith(".pddl")}
        answer = client.post("/api/export", json={"tree": opened["tree"], "target": target}).json()
        folder = Path(answer["folder"])
        assert folder.parent == tmp_path and {p.name: p.read_text() for p in folder.iterdir()} == compiled
    assert opened["analysis"]["parameters"]["search-patient"] == [["p", "patient"], ["r", "robot"], ["tr", "location"]]
    plan = client.post("/api/plan", json={"tree": opened["tree"], "problem": "session-1"}).json()
    assert plan["solved"] and plan["steps"][-1] == {"action": "finish-exercise", "args": ["nao", "p1", "s1", "e1"]}
    assert [s["action"] for s in plan["steps"]].count("execute-pose") == 3


def test_a_model_the_editor_cannot_read_is_one_line(tmp_path):
    import subprocess
    import sys

    (tmp_path / "broken.xml").write_text('<use-case name="x" format="1">\n  <types>\n</use-case>\n')
    done = subprocess.run([sys.executable, "-m", "pelea_py.cli", "edit", str(tmp_path / "broken.xml"), "--no-browser"],
                          capture_output=True, text=True, timeout=60)
    assert done.returncode == 2 and "Traceback" not in done.stderr
    assert done.stderr.strip().count("\n") == 0 and "broken.xml:3: malformed XML" in done.stderr


def test_a_hand_edit_made_while_the_editor_is_open_is_not_overwritten(tmp_path):
    client, _ = _open(tmp_path)
    tree = client.get("/api/model").json()["tree"]
    model = tmp_path / "model.xml"
    model.write_text(model.read_text().replace("<types>", "<!-- added by hand meanwhile -->\n  <types>"))
    answer = client.post("/api/save", json={"tree": tree})
    assert answer.status_code == 409 and "changed outside the editor" in answer.json()["error"]
    assert "added by hand meanwhile" in model.read_text()
    reloaded = client.get("/api/model").json()["tree"]  # a reload reads the file as it is now
    assert client.post("/api/save", json={"tree": reloaded}).status_code == 200
    assert "added by hand meanwhile" in model.read_text()
    assert client.post("/api/save", json={"tree": tree, "force": True}).status_code == 200


def test_a_form_from_another_local_page_cannot_post(tmp_path):
    client, _ = _open(tmp_path)
    tree = json.dumps({"tree": client.get("/api/model").json()["tree"]})
    as_form = client.post("/api/save", content=tree, headers={"content-type": "text/plain"})
    other_origin = client.post("/api/save", content=tree, headers={"content-type": "application/json",
                                                                   "origin": "http://127.0.0.1:9"})
    assert as_form.status_code == 403 and other_origin.status_code == 403
    assert (tmp_path / "model.xml").read_bytes() == (SCENARIOS / "rehabilitation" / "model.xml").read_bytes()


def test_a_new_use_case_never_overwrites_a_catalogue_it_did_not_read(tmp_path):
    (tmp_path / "high_to_low.yaml").write_text("# someone's own catalogue\nformat: 1\n")
    state = EditorState(tmp_path, None)
    client = TestClient(create_app(state), base_url="http://127.0.0.1")
    client.get(f"/?token={state.token}")
    tree = client.get("/api/model").json()["tree"]
    catalogues = {"high_to_low": {"format": 1, "default": "identity", "actions": {}}}
    answer = client.post("/api/save", json={"tree": tree, "catalogues": catalogues, "file_name": "mine.xml"})
    assert answer.status_code == 400 and "not the catalogue the editor read" in answer.json()["error"]
    assert (tmp_path / "high_to_low.yaml").read_text().startswith("# someone's own catalogue")
    assert not (tmp_path / "mine.xml").exists()


def test_a_linked_model_is_saved_where_the_link_points(tmp_path):
    (tmp_path / "shared").mkdir()
    (tmp_path / "project").mkdir()
    target = tmp_path / "shared" / "use-case.xml"
    shutil.copy(SCENARIOS / "rehabilitation" / "model.xml", target)
    (tmp_path / "project" / "model.xml").symlink_to(target)
    state = EditorState.open(tmp_path / "project" / "model.xml")
    client = TestClient(create_app(state), base_url="http://127.0.0.1")
    client.get(f"/?token={state.token}")
    tree = client.get("/api/model").json()["tree"]
    tree["attrs"]["name"] = "renamed"
    assert client.post("/api/save", json={"tree": tree}).status_code == 200
    assert 'name="renamed"' in target.read_text() and (tmp_path / "project" / "model.xml").is_symlink()
    assert sorted(p.name for p in (tmp_path / "shared").iterdir()) == ["use-case.xml"]


def test_the_live_socket_needs_the_token_and_the_page_origin(tmp_path):
    from starlette.websockets import WebSocketDisconnect

    client, state = _open(tmp_path)
    cookie = f"pelea-editor-token-80={state.token}"
    ws = "ws://127.0.0.1/ws"  # the editor's own address (the test client's websockets go to "testserver" else)
    with client.websocket_connect(ws, headers={"origin": "http://127.0.0.1", "cookie": cookie}) as socket:
        assert socket.receive_json() == {"kind": "attached", "session": None, "records": []}
    stranger = TestClient(client.app, base_url="http://127.0.0.1")  # no cookie of the token
    for who, url, headers in ((client, ws, {"origin": "http://evil.example", "cookie": cookie}),
                              (client, ws, {"cookie": cookie}),
                              (client, ws, {"origin": "http://127.0.0.1", "cookie": "pelea-editor-token-80=guess"}),
                              (stranger, ws, {"origin": "http://127.0.0.1"}),
                              (client, "/ws", {"origin": "http://testserver", "cookie": cookie})):  # another host
        with pytest.raises(WebSocketDisconnect):
            with who.websocket_connect(url, headers=headers) as socket:
                socket.receive_json()
    assert client.post("/api/run/inject", json={"event": "patient-left", "args": ["p1"]}).status_code == 400
    assert stranger.post("/api/run/stop", json={}).status_code == 403


@pytest.mark.parametrize("name", ["empty", "truncated", "not-a-model"])
def test_a_file_that_is_no_model_is_refused_in_one_line(name):
    import subprocess
    import sys

    from tests.test_bad_models import BAD

    done = subprocess.run([sys.executable, "-m", "pelea_py.cli", "edit", str(BAD / f"{name}.xml"), "--no-browser"],
                          capture_output=True, text=True, timeout=60)
    assert done.returncode == 2 and "Traceback" not in done.stderr and done.stderr.count("\n") == 1
    assert f"{name}.xml:" in done.stderr


def test_the_page_is_told_where_the_plan_leaves_the_drawn_flow(tmp_path):
    """As pelea check does, on the element the therapist drew: the second invitation of free play before
    its robot-free fact is a warning on 'invite-child'."""
    trap = Path(__file__).resolve().parent / "models" / "flow_traps" / "two-invitations-at-once.xml"
    shutil.copy(trap, tmp_path / "model.xml")
    state = EditorState.open(tmp_path / "model.xml")
    client = TestClient(create_app(state), base_url="http://127.0.0.1")
    assert client.get(f"/?token={state.token}", follow_redirects=False).status_code == 303
    opened = client.get("/api/model").json()
    flow = [m for m in opened["analysis"]["messages"] if "leaves the drawn flow" in m["text"]]
    assert len(flow) == 1 and flow[0]["severity"] == "warning", opened["analysis"]["messages"]
    tree = opened["tree"]
    element = tree
    for index in flow[0]["path"]:
        element = element["children"][index]
    assert (element["tag"], element["attrs"]["name"]) == ("action", "invite-child")


def test_the_page_is_told_how_each_island_recovers(tmp_path):
    """The island's title says restarts, or what a restore leaves as it is (the persistent facts and
    counters the island changes): the group quiz's welcome restarts, its quiz resumes."""
    client, _ = _open(tmp_path, "group-quiz")
    assert client.get("/api/model").json()["analysis"]["islands"] == {
        "welcome": "restarts", "quiz": "resumes turn, questions-asked"}
