"""Starting the editor's server: a socket on 127.0.0.1, the URL with its token, the browser."""

from __future__ import annotations

import socket
import webbrowser
from pathlib import Path

import uvicorn

from pelea_py.editor.server import EditorState, create_app


def serve(model: Path | None, port: int, open_browser: bool) -> int:
    """Serve until Ctrl-C. The socket is bound before the URL is printed, so the URL works at once."""
    state = EditorState.open(model) if model is not None else EditorState(Path.cwd(), None)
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
    config = uvicorn.Config(app, log_level="warning", access_log=False, lifespan="off")
    uvicorn.Server(config).run(sockets=[listener])
    return 0
