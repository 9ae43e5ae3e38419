"""The editor's web server: one model folder, one token, on 127.0.0.1 only.

The page is trusted with nothing: every request needs the token made at start
(in the URL once, then a same-site cookie) or gets 403; no request names a path
the server would open — it reads and writes the opened model and its two
catalogues in the model's folder, and a new model's file name is a bare
``NAME.xml`` there; bodies are size-limited; a malformed request gets an error
for the page, never a server crash.
"""

from __future__ import annotations

import asyncio
import copy
import hmac
import json
import mimetypes
import os
import re
import secrets
import tempfile
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path
from typing import Any

import yaml
from starlette.applications import Starlette
from starlette.concurrency import run_in_threadpool
from starlette.middleware import Middleware
from starlette.requests import Request
from starlette.responses import FileResponse, JSONResponse, RedirectResponse, Response
from starlette.routing import Mount, Route, WebSocketRoute
from starlette.staticfiles import StaticFiles
from starlette.types import ASGIApp, Receive, Scope, Send
from starlette.websockets import WebSocket, WebSocketDisconnect

from compiler.document import EditError, ModelDocument
from compiler.output import write_outputs
from pelea_py.app.preflight import SCENARIOS, find_catalogues
from pelea_py.app.runs import as_namespace, current_run
from pelea_py.core.files import write_atomically
from pelea_py.editor.analysis import CATALOGUE_FILES, action_parameters, analyse, catalogue_texts
from pelea_py.editor.live import LiveError, RunControl
from pelea_py.editor.patterns import PatternError, insert, patterns
from pelea_py.errors import PeleaError
from pelea_py.report.page import told_in_words
from pelea_py.report.story import read_trace, tell, timeline_svg

COOKIE = "pelea-editor-token"
MAX_BODY = 2 * 1024 * 1024  # a model of 10 000 states is ~1.5 MB as a page tree
MAX_MODEL = 16 * 1024 * 1024
_FILE_NAME = re.compile(r"^[A-Za-z0-9][A-Za-z0-9._-]{0,100}\.xml$")
STATIC = Path(str(resources.files("pelea_py.editor").joinpath("static")))
LAYOUT = Path(str(resources.files("pelea_py.layout")))  # the layout engine pelea draw runs too
# The page's scripts are ES modules, which a browser runs only if they come as JavaScript: said here, not
# left to the system's table of types (a mime.types file, or the Windows registry, can say text/plain).
mimetypes.add_type("text/javascript", ".js")


class _Revalidated(StaticFiles):
    """The page's script, style and libraries, asked for again at each load (answered "not modified"
    when unchanged): after an upgrade the browser kept the old style beside the new page, and drew
    no diagram at all."""

    def file_response(self, *args: Any, **kwargs: Any) -> Response:
        response = super().file_response(*args, **kwargs)
        response.headers["Cache-Control"] = "no-cache"
        return response


class BadRequest(PeleaError):
    """A request the page should not have sent: answered 400 with the reason."""


@dataclass
class EditorState:
    """The model being edited: its folder, file and the document as last read or saved."""

    folder: Path
    file_name: str | None  # None: a new use case, named at its first save
    token: str = field(default_factory=lambda: secrets.token_urlsafe(24))
    document: ModelDocument = field(default_factory=ModelDocument.new)
    catalogues: dict[str, Any] = field(default_factory=dict)
    catalogue_files: dict[str, Path] = field(default_factory=dict)  # where each catalogue was read from
    template_catalogues: dict[str, Any] = field(default_factory=dict)  # a template's, for the page to edit
    runs_root: Path = field(default_factory=lambda: Path(os.environ.get("PELEA_RUNS_DIR", "runs")).resolve())
    control: RunControl = field(init=False)

    def __post_init__(self) -> None:
        self.control = RunControl(self.runs_root)

    @classmethod
    def open(cls, model: Path) -> EditorState:
        """The model's file (a new use case if it does not exist yet) and its catalogues."""
        model = model.resolve()  # a link is followed: the file it points to is the one saved
        state = cls(model.parent, model.name)
        if not model.exists():
            return state
        state.document = ModelDocument.parse(_read(model, MAX_MODEL), model.name)
        root = state.document.tree.getroot()
        if root.tag != "use-case":
            raise EditError(f"{model}:{root.sourceline or 1}: <{root.tag}> is not a use-case model: the root element "
                            'must be <use-case name=... format="1">')
        name = root.get("name", "")
        found = find_catalogues(model, name, None, {})  # a shipped scenario's own pair is read, never written
        for key, path in (("high_to_low", found.high_to_low), ("low_to_high", found.low_to_high)):
            if path is not None:
                state.catalogues[key] = _yaml(path)
                state.catalogue_files[key] = path.resolve()
        return state

    def start_from(self, template: Path) -> None:
        """A new use case, not saved yet, made from a shipped scenario's model and catalogues: its first
        Save asks for a name and writes the model and the catalogues beside it in this folder."""
        self.file_name = None
        self.document = ModelDocument.parse(_read(template, MAX_MODEL), "model.xml")
        found = find_catalogues(template, self.document.tree.getroot().get("name", ""), None, {})
        self.catalogues, self.catalogue_files = {}, {}  # the page's copy differs: Save writes them
        self.template_catalogues = {key: _yaml(path) for key, path in (("high_to_low", found.high_to_low),
                                                                          ("low_to_high", found.low_to_high)) if path}

    def reread(self) -> None:
        """The file as it is on disk now, if it was changed outside the editor."""
        if self.model is not None and self.model.is_file():
            data = _read(self.model, MAX_MODEL)
            if data != self.document.original:
                self.document = ModelDocument.parse(data, self.model.name)

    def changed_on_disk(self) -> bool:
        return (self.model is not None and self.model.is_file()
                and _read(self.model, MAX_MODEL) != self.document.original)

    @property
    def model(self) -> Path | None:
        return self.folder / self.file_name if self.file_name else None


def _templates() -> dict[str, str]:
    """Each shipped scenario's name and the first line of its description."""
    found = {}
    for model in sorted(SCENARIOS.glob("*/model.xml")):
        described = re.search(r"<description>(.*?)</description>", model.read_text(encoding="utf-8"), re.S)
        found[model.parent.name] = " ".join(described.group(1).split()) if described else ""
    return found


def _read(path: Path, limit: int) -> bytes:
    if not path.is_file():
        raise EditError(f"{path}: not a regular file")
    with path.open("rb") as handle:
        data = handle.read(limit + 1)
    if len(data) > limit:
        raise EditError(f"{path}: larger than {limit // (1024 * 1024)} MB")
    return data


def _yaml(path: Path) -> Any:
    try:
        return yaml.safe_load(_read(path, MAX_BODY)) or {}
    except yaml.YAMLError as error:
        mark = getattr(error, "problem_mark", None)
        line = f":{mark.line + 1}" if mark else ""
        raise EditError(f"{path}{line}: malformed YAML; fix it by hand first") from None


class TokenGate:
    """403 for any request without the start's token; the URL's token becomes a cookie."""

    def __init__(self, app: ASGIApp, token: str) -> None:
        self.app, self.token = app, token

    @staticmethod
    def cookie(scope: Scope) -> str:
        """One cookie per port: browsers share cookies across ports, and two editors may be open."""
        host = dict(scope.get("headers") or []).get(b"host", b"").decode("latin-1")
        port = host.rpartition(":")[2] if ":" in host else "80"
        return f"{COOKIE}-{port if port.isdigit() else '80'}"

    @staticmethod
    def host_is_ours(scope: Scope) -> bool:
        """Whether the request names this editor: ``127.0.0.1`` or ``localhost`` with its own port. A page
        of another site that a DNS rebinding pointed at 127.0.0.1 names its own host, and is refused."""
        host = dict(scope.get("headers") or []).get(b"host", b"").decode("latin-1").lower()
        name, colon, port = host.rpartition(":") if host.rpartition(":")[2].isdigit() else (host, "", "")
        server = scope.get("server") or ("", 80)
        return name in ("127.0.0.1", "localhost") and (int(port) if colon else 80) == server[1]

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] in ("http", "websocket") and not self.host_is_ours(scope):
            if scope["type"] == "websocket":
                await WebSocket(scope, receive, send).close(code=1008)
            else:
                await Response("forbidden: the editor answers only to the address pelea edit printed (127.0.0.1)",
                               403)(scope, receive, send)
            return
        if scope["type"] == "websocket":
            await self._websocket(scope, receive, send)
            return
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return
        request = Request(scope)
        given = request.query_params.get("token")
        if given is not None and hmac.compare_digest(given, self.token):
            response: Response = RedirectResponse(request.url.path, status_code=303)
            response.set_cookie(self.cookie(scope), self.token, httponly=True, samesite="strict")
            await response(scope, receive, send)
            return
        cookie = request.cookies.get(self.cookie(scope), "")
        if not hmac.compare_digest(cookie, self.token):
            await Response("forbidden: open the editor with the URL pelea edit printed", 403)(scope, receive, send)
            return
        if request.method == "POST" and not self._same_page(request):
            await Response("forbidden: requests come from the editor's own page, as JSON", 403)(scope, receive, send)
            return
        await self.app(scope, receive, send)

    @staticmethod
    def _same_page(request: Request) -> bool:
        """A form posted by another local page (another port is the same site) is not the editor."""
        origin = request.headers.get("origin")
        json_body = request.headers.get("content-type", "").split(";")[0].strip() == "application/json"
        return json_body and (origin is None or origin == f"http://{request.headers.get('host', '')}")

    async def _websocket(self, scope: Scope, receive: Receive, send: Send) -> None:
        """A websocket needs the token's cookie and must come from the editor's own page."""
        socket = WebSocket(scope, receive, send)
        host = socket.headers.get("host", "")
        origin_ok = socket.headers.get("origin") == f"http://{host}"
        if not (origin_ok and hmac.compare_digest(socket.cookies.get(self.cookie(scope), ""), self.token)):
            await socket.close(code=1008)
            return
        await self.app(scope, receive, send)


def _count(request: Request, name: str, default: int | None) -> int | None:
    """A whole-number query parameter (``default`` when absent); 400 for anything else, however long."""
    text = request.query_params.get(name)
    if text is None or text == "":
        return default
    if not (text.isascii() and text.isdigit() and len(text) <= 9):
        raise BadRequest(f"{name} must be a whole number of at most 9 digits")
    return int(text)


async def _body(request: Request) -> dict[str, Any]:
    declared = request.headers.get("content-length")
    if declared is not None and (not declared.isdigit() or int(declared) > MAX_BODY):
        raise BadRequest(f"request larger than {MAX_BODY // (1024 * 1024)} MB")
    chunks, size = [], 0
    async for chunk in request.stream():
        size += len(chunk)
        if size > MAX_BODY:
            raise BadRequest(f"request larger than {MAX_BODY // (1024 * 1024)} MB")
        chunks.append(chunk)
    try:
        body = json.loads(b"".join(chunks) or b"{}")
    except (ValueError, UnicodeDecodeError, RecursionError):
        raise BadRequest("the request is not JSON (or nested too deeply)") from None
    if not isinstance(body, dict):
        raise BadRequest("the request must be a JSON object")
    return body


def _edited(state: EditorState, body: dict[str, Any]) -> tuple[ModelDocument, dict[str, Any]]:
    if "tree" not in body:
        raise BadRequest("the request has no model tree")
    catalogues = body.get("catalogues", state.catalogues)
    if not isinstance(catalogues, dict) or any(k not in CATALOGUE_FILES for k in catalogues):
        raise BadRequest(f"catalogues must be a map with keys {', '.join(CATALOGUE_FILES)}")
    try:
        return state.document.edited(body["tree"]), catalogues
    except EditError as error:
        raise BadRequest(str(error)) from None


def _insert_pattern(document: ModelDocument, catalogues: dict[str, Any], pattern: str, at: str | None,
                    types: dict[str, str], file_name: str) -> dict[str, Any]:
    """A pattern inserted into the page's model; its actions' catalogue lines named with the parameters
    the compiler gives them (in the order a catalogue must list them), once the model compiles."""
    try:
        inserted = insert(document.tree.getroot(), pattern, at, types)
    except PatternError as error:
        raise BadRequest(str(error)) from None
    high = copy.deepcopy(catalogues.get("high_to_low") or {})
    known = action_parameters(document, file_name)  # from the workflow alone: a slip elsewhere does not matter
    waiting = [action for action in inserted.commands if action not in known]
    if inserted.commands and not waiting:
        high.setdefault("format", 1)
        high.setdefault("domain", document.tree.getroot().get("name", "use-case"))
        high.setdefault("default", "identity")
        actions = high.setdefault("actions", {}) or {}
        high["actions"] = actions
        for action, commands in inserted.commands.items():
            actions[action] = {"parameters": known[action], "commands": commands}
        catalogues = {**catalogues, "high_to_low": high}
    analysis = analyse(document, file_name, catalogues)  # once, with the pattern's catalogue lines
    said = f"inserted {pattern}: {', '.join(inserted.states + inserted.actions)}"
    if inserted.renamed:
        said += f" (renamed: {', '.join(f'{a} → {b}' for a, b in inserted.renamed.items())})"
    if waiting:
        said += "; its catalogue lines wait for a model that reads (fix the error first, then insert it again)"
    return {"tree": document.page_tree(), "catalogues": catalogues, "analysis": analysis.as_json(),
            "states": inserted.states, "actions": inserted.actions, "message": said}


def create_app(state: EditorState) -> Starlette:
    """The editor's routes for one model; every one behind the token."""

    def name() -> str:
        return state.file_name or "model.xml"

    async def index(request: Request) -> Response:
        return FileResponse(STATIC / "index.html", headers={"Cache-Control": "no-store"})

    async def model(request: Request) -> Response:
        state.reread()  # a reload shows the file as it is now, hand edits included
        analysis = await run_in_threadpool(analyse, state.document, name(), state.catalogues)
        return JSONResponse({"file": state.file_name, "folder": str(state.folder),
                             "tree": state.document.page_tree(), "catalogues": state.catalogues,
                             "analysis": analysis.as_json()})

    async def templates(request: Request) -> Response:
        """The use cases a new one may start from: the shipped scenarios, with their descriptions."""
        return JSONResponse({"templates": [{"name": name, "description": text} for name, text in _templates().items()]})

    async def from_template(request: Request) -> Response:
        body = await _body(request)
        chosen, known = body.get("name"), _templates()
        if not isinstance(chosen, str) or chosen not in known:
            raise BadRequest(f"'{chosen}' is not a template: choose one of {', '.join(known)}")
        await run_in_threadpool(state.start_from, SCENARIOS / chosen / "model.xml")
        analysis = await run_in_threadpool(analyse, state.document, name(), state.template_catalogues)
        return JSONResponse({"file": None, "folder": str(state.folder), "tree": state.document.page_tree(),
                             "catalogues": state.template_catalogues, "analysis": analysis.as_json()})

    async def pattern_list(request: Request) -> Response:
        """The patterns a use case is built from (see pelea_py/editor/patterns.py)."""
        return JSONResponse({"patterns": [p.as_json() for p in patterns().values()]})

    async def insert_pattern(request: Request) -> Response:
        body = await _body(request)
        document, catalogues = _edited(state, body)
        at, types = body.get("at"), body.get("types") or {}
        if at is not None and not isinstance(at, str) or not isinstance(types, dict):
            raise BadRequest("'at' is a state's id (or null), 'types' maps a pattern's type to one of the model's")
        return JSONResponse(await run_in_threadpool(_insert_pattern, document, catalogues, str(body.get("name")), at,
                                                    {str(k): str(v) for k, v in types.items()}, name()))

    async def check(request: Request) -> Response:
        document, catalogues = _edited(state, await _body(request))
        return JSONResponse((await run_in_threadpool(analyse, document, name(), catalogues)).as_json())

    async def save(request: Request) -> Response:
        body = await _body(request)
        if state.changed_on_disk() and body.get("force") is not True and body.get("save_as") is not True:
            return JSONResponse({"error": f"{state.file_name} was changed outside the editor since it was opened: "
                                 "reload to see those changes (your edits here are then lost), or save anyway "
                                 "(the changes on disk are then lost)", "conflict": True}, status_code=409)
        return JSONResponse(await run_in_threadpool(_save, state, body))

    async def export(request: Request) -> Response:
        return JSONResponse(await run_in_threadpool(_export, state, await _body(request)))

    async def plan(request: Request) -> Response:
        return JSONResponse(await run_in_threadpool(_plan, state, await _body(request)))

    async def runs(request: Request) -> Response:
        """What the Run panel shows: the running session (attached or not) and the finished runs."""
        running = current_run(state.runs_root)
        link = state.control.link
        folders = sorted((p for p in state.runs_root.glob("*/trace.jsonl")), key=lambda p: p.parent.name, reverse=True)
        namespaced = [run.get("namespace") for path in sorted(state.runs_root.glob("current-run.*.json"))
                      if (run := current_run(state.runs_root, namespace="/" + path.name[len("current-run."):-5]))]
        ended = state.control.ended()
        if ended and link is not None and int(link.run.get("pid", -1)) == ended["pid"]:
            ended["session"] = link.session  # the attached session is the one that ended
        return JSONResponse({"runs_root": str(state.runs_root), "running": running and running.get("session"),
                             "ended": ended, "namespaces": namespaced, "attached": link.session if link else None,
                             "runs": [p.parent.name for p in folders][:50]})

    async def run_start(request: Request) -> Response:
        body = await _body(request)
        if state.model is None or not state.model.exists():
            raise BadRequest("save the use case first: a session runs the saved model")
        settings = body.get("settings") or []
        if not isinstance(settings, list) or not all(isinstance(x, str) and "=" in x for x in settings):
            raise BadRequest("node settings are lines of NODE.PARAMETER=VALUE")
        target = str(body.get("target", "numeric"))
        problem = str(body.get("problem") or "") or None
        timeout = body.get("timeout", 600)
        if not isinstance(timeout, (int, float)) or not 0 < timeout <= 86400:
            raise BadRequest("timeout must be a number of seconds")
        run = await run_in_threadpool(state.control.start, state.model, problem, target, settings, float(timeout))
        return JSONResponse({"session": run["session"], "run_dir": run["run_dir"]})

    async def run_attach(request: Request) -> Response:
        body = await _body(request) if await request.body() else {}
        namespace = body.get("namespace") or ""
        wanted = (as_namespace(namespace) if namespace else "") if isinstance(namespace, str) else None
        if wanted is None:  # the rule pelea run --namespace has (app/runs.as_namespace)
            raise BadRequest("namespace must be a ROS namespace such as /room1")
        namespace = wanted
        run = await run_in_threadpool(state.control.attach, None, namespace)
        return JSONResponse({"session": run["session"], "run_dir": run["run_dir"], "model": run.get("model")})

    async def run_stop(request: Request) -> Response:
        return JSONResponse({"message": await run_in_threadpool(state.control.stop)})

    async def run_inject(request: Request) -> Response:
        body = await _body(request)
        link = state.control.link
        if link is None:
            raise BadRequest("no session attached: start or attach one first")
        event, args = str(body.get("event", "")), body.get("args") or []
        if not isinstance(args, list) or not all(isinstance(a, str) for a in args):
            raise BadRequest("the event's arguments must be a list of object names")
        return JSONResponse({"message": link.inject(event, args)})

    def records_of(name: str | None) -> list[dict]:
        if not name:
            return list(state.control.link.records) if state.control.link else []
        if not re.fullmatch(r"[A-Za-z0-9][A-Za-z0-9._-]{0,200}", name) or name.startswith(".."):
            raise BadRequest(f"'{name}' is not a run folder of {state.runs_root}")
        return read_trace(state.runs_root / name / "trace.jsonl")

    async def trace(request: Request) -> Response:
        try:
            return JSONResponse({"records": records_of(request.query_params.get("run"))})
        except FileNotFoundError as error:
            raise BadRequest(str(error).replace(str(state.runs_root) + "/", "")) from None

    async def timeline(request: Request) -> Response:
        records = records_of(request.query_params.get("run"))
        upto = _count(request, "upto", None)
        if upto is not None:
            records = records[:upto]
        width_px = min(4000, max(400, _count(request, "width", 1000) or 1000))
        return Response(timeline_svg(tell(records), width=width_px), media_type="image/svg+xml",
                        headers={"Cache-Control": "no-store"})

    async def told(request: Request) -> Response:
        """Each event's recovery in words, from the run's own model (a replayed run, or the attached one)."""
        name = request.query_params.get("run")
        records = records_of(name)
        upto = _count(request, "upto", None)
        if upto is not None:
            records = records[:upto]
        link = state.control.link
        run_dir = state.runs_root / name if name else Path(link.run["run_dir"]) if link else None
        story = tell(records)
        start = story.start or 0.0
        return JSONResponse({"told": [{"at": round(t - start, 2), "text": text, "why": why}
                                      for t, text, why in told_in_words(story, run_dir)]})

    async def live(socket: WebSocket) -> None:
        """Every record of the attached session, first those already seen, then as they come."""
        await socket.accept()
        loop = asyncio.get_running_loop()
        queue: asyncio.Queue = asyncio.Queue()
        link: Any = queue  # anything that is no link: the first turn always tells the page what is attached

        def listener(record: dict) -> None:
            loop.call_soon_threadsafe(queue.put_nowait, record)

        async def until_closed() -> None:  # the page sends nothing; its leaving must still be noticed
            try:
                while (await socket.receive())["type"] != "websocket.disconnect":
                    pass
            except RuntimeError:
                pass

        closed = asyncio.create_task(until_closed())
        try:
            while not closed.done():
                if state.control.link is not link:
                    if link is not queue and link is not None:
                        link.unsubscribe(listener)
                    link = state.control.link
                    backlog = link.subscribe(listener) if link else []
                    await socket.send_json({"kind": "attached", "session": link.session if link else None,
                                            "records": backlog})
                try:
                    record = await asyncio.wait_for(queue.get(), timeout=0.5)
                except TimeoutError:
                    continue
                await socket.send_json({"kind": "record", "record": record})
        except (WebSocketDisconnect, RuntimeError):
            pass
        finally:
            closed.cancel()
            if link is not queue and link is not None:
                link.unsubscribe(listener)

    routes = [
        Route("/", index),
        Route("/api/runs", runs),
        Route("/api/run/start", run_start, methods=["POST"]),
        Route("/api/run/attach", run_attach, methods=["POST"]),
        Route("/api/run/stop", run_stop, methods=["POST"]),
        Route("/api/run/inject", run_inject, methods=["POST"]),
        Route("/api/trace", trace),
        Route("/api/timeline", timeline),
        Route("/api/told", told),
        WebSocketRoute("/ws", live),
        Route("/api/model", model),
        Route("/api/templates", templates),
        Route("/api/template", from_template, methods=["POST"]),
        Route("/api/patterns", pattern_list),
        Route("/api/pattern", insert_pattern, methods=["POST"]),
        Route("/api/check", check, methods=["POST"]),
        Route("/api/save", save, methods=["POST"]),
        Route("/api/export", export, methods=["POST"]),
        Route("/api/plan", plan, methods=["POST"]),
        Mount("/static", _Revalidated(directory=STATIC), name="static"),
        Mount("/layout", _Revalidated(directory=LAYOUT), name="layout"),
    ]

    async def bad_request(request: Request, error: Exception) -> Response:
        return JSONResponse({"error": str(error)}, status_code=400)

    async def failed(request: Request, error: Exception) -> Response:
        return JSONResponse({"error": f"the editor could not do that: {error}"}, status_code=500)

    return Starlette(routes=routes, middleware=[Middleware(TokenGate, token=state.token)],
                     exception_handlers={BadRequest: bad_request, EditError: bad_request, LiveError: bad_request,
                                         OSError: failed})


def _save(state: EditorState, body: dict[str, Any]) -> dict[str, Any]:
    """Write the model (and each catalogue the page changed) next to where it was read."""
    document, catalogues = _edited(state, body)
    file_name = state.file_name
    if file_name is None or body.get("save_as") is True:  # a new use case, or Save as: a new file
        file_name = str(body.get("file_name", ""))
        if not _FILE_NAME.match(file_name):
            raise BadRequest(f"'{file_name}' is not a file name for the model: letters, digits, - _ . and .xml")
        if (state.folder / file_name).exists():
            raise BadRequest(f"{file_name} already exists in {state.folder}; choose another name")
    changed = _catalogue_changes(state, catalogues)
    for key in changed:
        target = state.folder / CATALOGUE_FILES[key]
        if target.exists() and state.catalogue_files.get(key) != target.resolve():
            raise BadRequest(f"{target.name} already exists in {state.folder} and is not the catalogue the editor "
                             "read: move it away or edit it by hand; nothing saved")
    state.file_name = file_name
    saved = [file_name]
    data = document.to_bytes()
    write_atomically(state.folder / file_name, data)
    for key, text in changed.items():
        write_atomically(state.folder / CATALOGUE_FILES[key], text)
        state.catalogue_files[key] = (state.folder / CATALOGUE_FILES[key]).resolve()
        saved.append(CATALOGUE_FILES[key])
    state.document = ModelDocument.parse(data, file_name)
    state.catalogues = catalogues
    return {"saved": saved, "folder": str(state.folder), "file": file_name,
            "analysis": analyse(state.document, file_name, catalogues).as_json()}


def _catalogue_changes(state: EditorState, catalogues: dict[str, Any]) -> dict[str, str]:
    """The catalogues the page changed, as the text to write (a table left empty is not written)."""
    texts = catalogue_texts(catalogues)
    return {key: texts[file] for key, file in CATALOGUE_FILES.items()
            if file in texts and catalogues.get(key) != state.catalogues.get(key)}


def _export(state: EditorState, body: dict[str, Any]) -> dict[str, Any]:
    """The PDDL of one target written as ``pelea compile`` writes it, into ``pddl-TARGET/`` of the folder."""
    document, catalogues = _edited(state, body)
    target = str(body.get("target", "numeric"))
    name = state.file_name or "model.xml"
    analysis = analyse(document, name, catalogues)
    if target not in analysis.pddl:
        raise BadRequest(f"the {target} target does not compile: fix the errors first")
    folder = state.folder / f"pddl-{target}"
    written = write_outputs(folder, _compiled_files(document, name, target))
    return {"folder": str(folder), "written": written}


def _plan(state: EditorState, body: dict[str, Any]) -> dict[str, Any]:
    """The chosen problem solved by decision support's own planner."""
    document, catalogues = _edited(state, body)
    target = str(body.get("target", "numeric"))
    analysis = analyse(document, state.file_name or "model.xml", catalogues)
    files = analysis.pddl.get(target)
    if not files:
        raise BadRequest(f"the {target} target does not compile: fix the errors first")
    problem = str(body.get("problem") or "")
    problem_file = "problem.pddl" if "problem.pddl" in files else f"problem-{problem}.pddl"
    if problem_file not in files:
        raise BadRequest(f"no problem '{problem}' in the model (problems: {', '.join(analysis.problems)})")
    return _solve(files["domain.pddl"], files[problem_file])


def _compiled_files(document: ModelDocument, file_name: str, target: str) -> dict[str, str]:
    from compiler import compile_file

    with tempfile.TemporaryDirectory(prefix="pelea-editor-") as folder:
        model = Path(folder) / file_name
        model.write_bytes(document.to_bytes())
        return compile_file(model, target=target).files


def _solve(domain: str, problem: str) -> dict[str, Any]:
    """The plan for the problem's initial state, by decision support's own planner."""
    from pelea_py.planners.chain import PlannerChain

    with tempfile.TemporaryDirectory(prefix="pelea-editor-") as folder:
        paths = Path(folder) / "domain.pddl", Path(folder) / "problem.pddl"
        paths[0].write_text(domain, encoding="utf-8")
        paths[1].write_text(problem, encoding="utf-8")
        replanner = PlannerChain(*paths, timeout=30.0)
        outcome = replanner.plan(replanner.task.initial_state())
    steps = [{"action": action, "args": list(args)} for action, args in outcome.steps or ()]
    return {"solved": outcome.steps is not None, "status": outcome.status, "why": outcome.why,
            "engine": outcome.engine, "seconds": round(outcome.seconds, 3), "steps": steps}
