"""Run a command while every core is kept busy by another process: the suite must pass on a loaded machine.

Usage: python scripts/with_load.py COMMAND...   (``make test-loaded`` runs the whole suite so)

One busy-looping process per core, at the same priority as the command, started
before it and ended after it (SIGTERM, then SIGKILL: only our own children).
Exits with the command's exit code.
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys

BURN = "import signal, sys; signal.signal(signal.SIGTERM, lambda *_: sys.exit(0))\nwhile True: pass"


def main(command: list[str]) -> int:
    if not command:
        print(__doc__.strip().splitlines()[2], file=sys.stderr)
        return 2
    burners = [subprocess.Popen([sys.executable, "-c", BURN]) for _ in range(os.cpu_count() or 2)]
    print(f"with_load: {len(burners)} busy process(es) running beside: {' '.join(command)}", flush=True)
    try:
        return subprocess.call(command)
    finally:
        for burner in burners:
            burner.send_signal(signal.SIGTERM)
        for burner in burners:
            try:
                burner.wait(timeout=5)
            except subprocess.TimeoutExpired:
                burner.kill()
                burner.wait()


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
