"""Only the session's own processes speak in it: every message sealed with the run's secret.

The DDS domain is open to every process on the machine (and ``1 + pid % 100``
is easy to guess), so a session id alone stops nobody. Each run makes a random
secret, kept in its run folder readable by its owner only; it never travels on a
topic or on a command line (nodes get the file's path). Every envelope ends with
an HMAC-SHA256 over its whole text and the topic, so a message cannot be forged,
altered or moved to another topic. Each sender (one process: node name + a random
id) numbers its messages per topic; a receiver takes only numbers above the last it
took from that sender on that topic, so a captured message replayed is refused.

What this does not stop (``docs/trust-boundary.md``): a process on the domain can
still drop nothing but can flood, and one that can read the run folder (the same
user, or root) holds the secret.
"""

from __future__ import annotations

import hashlib
import hmac
import os
import re
import secrets
import stat
from pathlib import Path

from pelea_py.errors import PeleaError

SECRET_NAME = "secret"
_MAC_FIELD = ',"mac":"'
#: ``…,"mac":"<64 hex digits>"}``: the encoder always ends an envelope so.
_TAIL = re.compile(r',"mac":"([0-9a-f]{64})"\}\Z')


class AuthError(PeleaError, ValueError):
    """A message that is not sealed with this run's secret, or one already taken."""


class SecretError(PeleaError, RuntimeError):
    """The run's secret is missing, unreadable, or readable by others."""


def make_secret(run_dir: Path, secret: bytes | None = None) -> Path:
    """A secret in ``run_dir`` (a new random one, or a split run's key), created owner-only from its
    first byte (never widened)."""
    return write_secret(run_dir / SECRET_NAME, secret if secret is not None else secrets.token_bytes(32))


def write_secret(path: Path, secret: bytes) -> Path:
    """``secret`` in a new owner-only file at ``path`` (an existing file is never overwritten)."""
    descriptor = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o600)
    with os.fdopen(descriptor, "w", encoding="ascii") as out:
        out.write(secret.hex())
    return path


def make_key(path: Path) -> Path:
    """A new key for the two hosts of a split run (``pelea pair``): a secret the user copies to both."""
    try:
        return write_secret(path, secrets.token_bytes(32))
    except FileExistsError:
        raise SecretError(f"{path}: already exists (a key is never overwritten: remove it, or choose another name)") from None
    except OSError as error:
        raise SecretError(f"{path}: cannot write the key ({error.strerror})") from None


def read_secret(path: Path | str) -> bytes:
    """The secret of a run: a regular file of ours that only we can read, checked on the descriptor
    it is read from (never a symbolic link, nothing swapped between the check and the read)."""
    path = Path(path)
    try:
        descriptor = os.open(path, os.O_RDONLY | os.O_NOFOLLOW)
    except OSError as error:
        raise SecretError(f"{path}: the run's secret cannot be read ({error.strerror})") from None
    with os.fdopen(descriptor, "rb") as handle:
        info = os.fstat(handle.fileno())
        if not stat.S_ISREG(info.st_mode) or info.st_uid != os.geteuid() or info.st_mode & 0o077:
            raise SecretError(f"{path}: the run's secret must be a file of yours only you can read (chmod 600)")
        try:
            text = handle.read(1024).decode("ascii").strip()
        except (OSError, UnicodeDecodeError):
            text = ""
    if not re.fullmatch(r"[0-9a-f]{64}", text):
        raise SecretError(f"{path}: not a pelea run secret")
    return bytes.fromhex(text)


def _mac(secret: bytes, topic: str, sealed_part: str) -> str:
    return hmac.new(secret, f"{topic}\n{sealed_part}".encode(), hashlib.sha256).hexdigest()


def seal(secret: bytes, topic: str, envelope_text: str) -> str:
    """``envelope_text`` (a JSON object) with its MAC as the last field."""
    return f"{envelope_text[:-1]}{_MAC_FIELD}{_mac(secret, topic, envelope_text)}\"}}"


def strip_mac(text: str) -> str | None:
    """The envelope text without its MAC when it ends as a sealed one does (None: it does not);
    nothing is checked: a message of another run, sealed with its own secret, is read so."""
    match = _TAIL.search(text)
    return None if match is None else text[: match.start()] + "}"


def unseal(secret: bytes, topic: str, text: str) -> str:
    """The envelope text without its MAC; :class:`AuthError` unless the MAC is right."""
    match = _TAIL.search(text)
    if match is None:
        raise AuthError("not sealed with the run's secret (no MAC)")
    envelope_text = text[: match.start()] + "}"
    if not hmac.compare_digest(match.group(1), _mac(secret, topic, envelope_text)):
        raise AuthError("not sealed with the run's secret (wrong MAC)")
    return envelope_text


class ReplayGuard:
    """Per sender and topic, only sequence numbers above the last one taken."""

    def __init__(self) -> None:
        self._last: dict[tuple[str, str], int] = {}

    def state(self) -> dict[str, int]:
        """The numbers taken so far (JSON), for a node's memory."""
        return {f"{sender}|{topic}": seq for (sender, topic), seq in self._last.items()}

    def restore(self, state: dict[str, int]) -> None:
        """Numbers taken by a previous run of this node: anything older is refused, and the last one
        itself is taken once more — DDS hands a restarted reader the latest message of a latched
        topic again, and that copy is the state, not a replay. Only the latest sender of each node
        on each topic is still there to hand it: a node that restarted since (a new sender of the same
        name, heard after it) took its latched copies with it, so a copy of its last message can only
        be a replay, and is refused. (``state`` lists senders in the order they were first heard.)"""
        latest: dict[tuple[str, str], str] = {}
        for key in state:
            sender, _, topic = key.partition("|")
            latest[(_node(sender), topic)] = sender
        for key, seq in state.items():
            sender, _, topic = key.partition("|")
            once_more = latest[(_node(sender), topic)] == sender
            self._last[(sender, topic)] = max(self._last.get((sender, topic), 0), int(seq) - once_more)

    def take(self, sender: str, topic: str, seq: int) -> None:
        key = (sender, topic)
        last = self._last.get(key, 0)
        if seq <= last:
            raise AuthError(f"replayed: message {seq} of {sender} on {topic} (last taken: {last})")
        self._last[key] = seq


def _node(sender: str) -> str:
    """The node a sender speaks for: ``monitoring`` of ``monitoring.1a2b3c4d``."""
    return sender.rpartition(".")[0] or sender


def sender_id(name: str) -> str:
    """One process's name on the wire: a restarted node is a new sender with its own numbering."""
    return f"{name}.{secrets.token_hex(4)}"
