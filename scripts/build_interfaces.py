"""Build a ROS 2 interface package (``.msg``/``.action`` files) into this Python environment.

The ``ros-jazzy-*`` wheels make the virtual environment a ROS prefix (``include/``,
``lib/``, ``share/`` with its ament index), and the generators come as wheels too,
so a package builds as it would in a ROS workspace: CMake with
``rosidl_generate_interfaces``, installed into the environment's own prefix. Its
Python module then imports like ``std_msgs`` (the wheels' bootstrapper puts the
prefix's ``lib/`` on the library path). Usage::

    python scripts/build_interfaces.py interfaces/pelea_skills
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path


def build(package: Path, prefix: Path) -> None:
    """Configure, build and install ``package`` into ``prefix`` (the running interpreter's environment)."""
    for tool in ("cmake", "c++"):
        if shutil.which(tool) is None:
            sys.exit(f"build_interfaces: '{tool}' is not installed (make installs cmake and g++ from Debian)")
    env = {**os.environ, "AMENT_PREFIX_PATH": str(prefix), "PATH": f"{prefix / 'bin'}{os.pathsep}{os.environ['PATH']}"}
    with tempfile.TemporaryDirectory(prefix=f"build-{package.name}-") as build_dir:
        steps = [
            ["cmake", str(package.resolve()), f"-DCMAKE_PREFIX_PATH={prefix}", f"-DCMAKE_INSTALL_PREFIX={prefix}",
             f"-DPython3_EXECUTABLE={sys.executable}", "-DBUILD_TESTING=OFF", "-DCMAKE_BUILD_TYPE=Release"],
            ["cmake", "--build", ".", "--parallel", "2"],
            ["cmake", "--install", "."],
        ]
        for step in steps:
            done = subprocess.run(step, cwd=build_dir, env=env, capture_output=True, text=True)
            if done.returncode != 0:
                sys.stderr.write(done.stdout[-4000:] + done.stderr[-4000:])
                sys.exit(f"build_interfaces: '{' '.join(step[:2])}' failed for {package} (output above)")
    print(f"built the ROS 2 interface package {package.name} into {prefix}")


def main() -> None:
    if len(sys.argv) != 2 or not (Path(sys.argv[1]) / "package.xml").is_file():
        sys.exit("usage: python scripts/build_interfaces.py PACKAGE_DIR (a folder with package.xml and CMakeLists.txt)")
    build(Path(sys.argv[1]), Path(sys.prefix))


if __name__ == "__main__":
    main()
