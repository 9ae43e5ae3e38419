"""Starting the editor's server: a socket on 127.0.0.1, the URL with its token, the browser."""

from __future__ import annotations

import os
import socket
import webbrowser
from pathlib import Path

import uvicorn

from pelea_py.app.runs import current_run
from pelea_py.editor.live import LiveError, RunControl
from pelea_py.editor.server import EditorState, create_app


def serve(model: Path | None, port: int, open_browser: bool, attach: bool = False, runs_root: Path | None = None,
          namespace: str = "") -> int:
    """Serve until Ctrl-C. The socket is bound before the URL is printed, so the URL works at once.

    ``attach``: follow the session running in the runs folder (the one in ``namespace``, if given), editing
    the model it runs when none is given.
    """
    runs_root = (runs_root or Path(os.environ.get("PELEA_RUNS_DIR", "runs"))).resolve()
    run = current_run(runs_root, namespace=namespace) if attach else None
    if attach and run is None:
        where = f" in namespace {namespace}" if namespace else ""
        raise LiveError(f"pelea edit --attach: no running session{where} in {runs_root} (start one with pelea run)")
    if model is None and run is not None and run.get("model"):
        model = Path(run["model"])
    state = EditorState.open(model) if model is not None else EditorState(Path.cwd(), None)
    state.runs_root = runs_root
    state.control = RunControl(runs_root)
    if run is not None:
        state.control.attach(run)
    app = create_app(state)
    listener = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
    listener.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
    listener.bind(("127.0.0.1", port))
    listener.listen(64)
    url = f"http://127.0.0.1:{listener.getsockname()[1]}/?token={state.token}"
    what = model if model is not None else f"a new use case (saved in {state.folder})"
    print(f"editing {what}\nopen {url}\n(Ctrl-C to stop)", flush=True)
    if open_browser:
        webbrowser.open(url)
    config = uvicorn.Config(app, log_level="warning", access_log=False, lifespan="off", timeout_graceful_shutdown=3)
    try:
        uvicorn.Server(config).run(sockets=[listener])
    finally:
        state.control.close()  # a session the editor started ends with it
    return 0
