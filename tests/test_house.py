"""The house's rules: no import circle anywhere, and a core that reaches no ROS, checked as `make lint` does."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
CHECK = ROOT / "scripts" / "check_imports.py"


def _check(root: Path) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, str(CHECK), str(root)], capture_output=True, text=True, timeout=60)


def _tree(root: Path, files: dict[str, str]) -> Path:
    for name in ("compiler/__init__.py", "pelea_py/__init__.py", "pelea_py/core/__init__.py", "sim_robot/__init__.py"):
        (root / name).parent.mkdir(parents=True, exist_ok=True)
        (root / name).write_text("")
    for name, text in files.items():
        (root / name).parent.mkdir(parents=True, exist_ok=True)
        (root / name).write_text(text)
    return root


def test_the_project_has_no_circle_and_its_core_no_ros():
    done = _check(ROOT)
    assert done.returncode == 0, done.stdout
    assert "each room imports only the rooms below it, no import circle, the core imports no ROS" in done.stdout


def test_a_circle_hidden_in_a_function_is_found(tmp_path):
    root = _tree(tmp_path, {
        "pelea_py/app/a.py": "from pelea_py.app.b import thing\n",
        "pelea_py/app/b.py": "def thing():\n    from pelea_py.app.c import other\n    return other\n",
        "pelea_py/app/c.py": "import pelea_py.app.a\nother = 1\n",
        "pelea_py/app/typing_only.py": ("from typing import TYPE_CHECKING\nif TYPE_CHECKING:\n"
                                        "    from pelea_py.app.a import thing\n"),
    })
    done = _check(root)
    assert done.returncode == 1
    (line,) = done.stdout.splitlines()
    assert line.startswith("import circle of 3 modules:") and "pelea_py.app.b -> pelea_py.app.c (line 2)" in line
    assert "typing_only" not in line  # never runs: no circle


@pytest.mark.parametrize("ros", ["import rclpy", "from std_msgs.msg import String", "from rclpy.node import Node"])
def test_the_core_reaching_ros_through_another_module_is_found(tmp_path, ros):
    root = _tree(tmp_path, {
        "pelea_py/core/decisions.py": "from pelea_py.core.helpers import helper\n",
        "pelea_py/core/helpers.py": "def helper():\n    from pelea_py.ros.wire import send\n",
        "pelea_py/ros/wire.py": f"{ros}\n\ndef send():\n    pass\n",
    })
    done = _check(root)
    assert done.returncode == 1
    assert ("pelea_py/core/decisions.py: the core imports ROS: pelea_py.core.decisions -> pelea_py.core.helpers -> "
            "pelea_py.ros.wire -> ") in done.stdout


def test_a_room_reaching_up_the_house_is_found(tmp_path):
    root = _tree(tmp_path, {
        "pelea_py/core/decisions.py": "def plan():\n    from pelea_py.planners.fast import solve\n",
        "pelea_py/planners/fast.py": "from pelea_py.core.decisions import plan\n\ndef solve():\n    pass\n",
        "pelea_py/report/story.py": "from pelea_py.core.decisions import plan\n",  # downwards: fine
    })
    done = _check(root)
    assert done.returncode == 1
    assert ("an import up the house: pelea_py.core.decisions (line 2) imports pelea_py.planners.fast: "
            "pelea_py.core is below pelea_py.planners") in done.stdout.splitlines()
    assert "report" not in done.stdout


def test_importing_every_core_module_loads_no_ros():
    modules = sorted(f"pelea_py.core.{p.stem}" for p in (ROOT / "pelea_py" / "core").glob("*.py") if p.stem != "__init__")
    code = (f"import sys\nfor m in {modules!r}: __import__(m)\n"
            "print(sorted(m for m in sys.modules if m.split('.')[0] in ('rclpy', 'std_msgs', 'rosidl_runtime_py')))")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120, cwd=ROOT)
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip() == "[]"


def test_every_error_pelea_raises_for_its_user_derives_from_one_base():
    import importlib
    import inspect

    from pelea_py.errors import PeleaError

    strays = []
    for path in sorted([*ROOT.glob("compiler/*.py"), *ROOT.glob("pelea_py/**/*.py"), *ROOT.glob("sim_robot/*.py")]):
        parts = path.relative_to(ROOT).with_suffix("").parts
        module = importlib.import_module(".".join(parts[:-1] if parts[-1] == "__init__" else parts))
        for name, value in vars(module).items():
            if (inspect.isclass(value) and issubclass(value, Exception) and value.__module__ == module.__name__
                    and not name.startswith("_") and not issubclass(value, PeleaError)):
                strays.append(f"{module.__name__}.{name}")
    assert strays == []
