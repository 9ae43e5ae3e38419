"""A run split over two hosts: the robot side on the robot's computer, the server side on the server.

Both hosts run ``pelea run`` with the same model, ``--session``, ``--key`` and
each other's address (``--peer``), one with ``--side server`` and one with
``--side robot``. Nothing is shared but what the user copies: the model and the
key file (``pelea pair``). What the two must agree on is derived from what both
are given: the ROS domain from the session id, the seal from the key. Discovery
stays on this host, plus the peer (``ROS_STATIC_PEERS``): a split run is found by
its two hosts only.

A session id is used once per runs folder: the envelopes a run sealed carry its
session id, so a captured one replayed into a later session of the same key is
another run's message, refused as such.
"""

from __future__ import annotations

import hashlib
import ipaddress
import re
from dataclasses import dataclass
from pathlib import Path

from pelea_py.errors import PeleaError

SIDES = ("server", "robot")
#: One per line: the session ids that have run from a runs folder (kept when run folders are pruned).
USED_SESSIONS = "sessions-used"
_SESSION = re.compile(r"[A-Za-z0-9][A-Za-z0-9_.-]{0,59}")


class SplitError(PeleaError):
    """A split run that cannot start as asked (a session id used before, a bad address)."""


@dataclass(frozen=True)
class Split:
    side: str  # "server" or "robot": the nodes this host starts
    peer: str  # the other host's address
    key: Path  # the pair's key file (owner-only), from ``pelea pair``
    session: str  # the session id both sides were given

    def __post_init__(self) -> None:
        if self.side not in SIDES:
            raise SplitError(f"--side {self.side}: one of {', '.join(SIDES)}")
        if not _SESSION.fullmatch(self.session):
            raise SplitError(f"--session '{self.session[:80]}': letters, digits, '.', '_' and '-', at most 60")
        try:
            ipaddress.ip_address(self.peer)
        except ValueError:
            raise SplitError(f"--peer '{self.peer[:80]}' is not an IP address") from None

    @property
    def other_side(self) -> str:
        return "robot" if self.side == "server" else "server"

    def domain_id(self) -> int:
        """The ROS domain both sides compute from the session id alone (1..100, as a local run's)."""
        return 1 + int(hashlib.sha256(self.session.encode()).hexdigest()[:8], 16) % 100

    def refuse_used(self, runs_root: Path) -> None:
        """:class:`SplitError` if this runs folder has run this session id before."""
        try:
            used = (runs_root / USED_SESSIONS).read_text(encoding="utf-8").split()
        except FileNotFoundError:
            used = []
        if self.session in used:
            raise SplitError(f"--session {self.session}: already run from {runs_root}; give each session a new id "
                             "(on both sides)")

    def claim_session(self, runs_root: Path) -> None:
        """Refuse a session id this runs folder has run before; record it otherwise."""
        self.refuse_used(runs_root)
        runs_root.mkdir(parents=True, exist_ok=True)
        with open(runs_root / USED_SESSIONS, "a", encoding="utf-8") as out:
            out.write(self.session + "\n")
