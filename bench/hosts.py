"""Two "hosts" on this machine: two network namespaces joined by a veth pair, made and removed here.

The robot-on-its-own-host test and benchmark run one side of a split session in each.
Addresses are private (``10.<net>.<subnet>.1`` and ``.2``) and the namespaces have
no other link: nothing sent in them leaves the machine. Needs root and iproute2.
"""

from __future__ import annotations

import contextlib
import os
import subprocess
from collections.abc import Iterator
from dataclasses import dataclass


class HostsUnavailable(RuntimeError):
    """Network namespaces cannot be made here (not root, no iproute2, no kernel support)."""


@dataclass(frozen=True)
class Hosts:
    server: str  # network namespace names
    robot: str
    server_address: str
    robot_address: str
    server_link: str  # the server's end of the veth pair

    def link(self, up: bool) -> None:
        """Take the link between the two hosts down, or bring it back."""
        _ip("-n", self.server, "link", "set", self.server_link, "up" if up else "down")

    def run_in(self, host: str) -> tuple[str, ...]:
        """The prefix that runs a command on ``host`` (a namespace name)."""
        return ("ip", "netns", "exec", host)


def _ip(*args: str) -> None:
    subprocess.run(["ip", *args], check=True, capture_output=True, timeout=30)


@contextlib.contextmanager
def two_hosts(net: int = 231) -> Iterator[Hosts]:
    """Two namespaces and their veth pair, named after this process; removed on the way out."""
    tag = f"{os.getpid() % 100000}"
    server, robot, subnet = f"pelea-srv{tag}", f"pelea-rob{tag}", 10 + os.getpid() % 200
    made: list[str] = []
    try:
        try:
            for name in (server, robot):
                _ip("netns", "add", name)
                made.append(name)
            _ip("link", "add", f"pv{tag}s", "type", "veth", "peer", "name", f"pv{tag}r")
            for name, end, host in ((server, f"pv{tag}s", 1), (robot, f"pv{tag}r", 2)):
                _ip("link", "set", end, "netns", name)
                _ip("-n", name, "addr", "add", f"10.{net}.{subnet}.{host}/24", "dev", end)
                _ip("-n", name, "link", "set", end, "up")
                _ip("-n", name, "link", "set", "lo", "up")
        except (subprocess.CalledProcessError, OSError) as error:
            raise HostsUnavailable(f"network namespaces cannot be made here: "
                                   f"{getattr(error, 'stderr', b'') or error}") from None
        yield Hosts(server, robot, f"10.{net}.{subnet}.1", f"10.{net}.{subnet}.2", f"pv{tag}s")
    finally:
        for name in made:  # the veth pair goes with its namespaces
            subprocess.run(["ip", "netns", "del", name], capture_output=True, timeout=30)
