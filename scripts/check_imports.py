"""The house's rules, checked from the code's own imports: rooms in layers, no import circle, a core without ROS.

Every ``import`` and ``from … import`` of the project's packages is read with
:mod:`ast` — imports inside functions too, since they run as soon as the function
does (only those under ``if TYPE_CHECKING:`` never run, and are left out). Two
modules that import each other, through any number of others, are a circle: one
of them cannot be understood, tested or moved without the other. And nothing
under ``pelea_py/core`` may import ``rclpy`` or a ROS message package, directly
or through another module of the project: the core's decisions are plain classes,
unit-tested without DDS. And each room imports only the rooms below it
(:data:`LAYERS`): the core never reaches up into the ROS ring or the application.

Usage: ``python scripts/check_imports.py [ROOT]`` (ROOT: the checkout, by default
the folder above this script). Prints one line per broken rule and exits 1, or
says what it checked and exits 0.
"""

from __future__ import annotations

import ast
import sys
from collections.abc import Iterator
from pathlib import Path

PACKAGES = ("compiler", "pelea_py", "sim_robot", "skill_robot")
#: Packages that stand apart: a robot of standard ROS 2 parts that knows nothing of pelea.
APART = ("skill_robot",)
CORE = "pelea_py.core"
#: The rooms from the bottom up: a module may import its own room and the rooms before it.
LAYERS = ("pelea_py.errors", "compiler", "pelea_py.core", "pelea_py.ports", "pelea_py.planners", "sim_robot",
          "pelea_py.ros", "pelea_py.layout", "pelea_py.report", "pelea_py.app", "pelea_py.editor", "pelea_py.cli")
#: Top-level modules that are ROS: the client library and the interface packages.
ROS_PREFIXES = ("rclpy", "rcl_", "rosidl", "rmw", "rpyutils")


def is_ros(module: str) -> bool:
    top = module.split(".")[0]
    return top.startswith(ROS_PREFIXES) or top.endswith(("_msgs", "_interfaces", "_srvs"))


def modules(root: Path) -> dict[str, Path]:
    """Every module of the project's packages: dotted name -> file."""
    found = {}
    for package in PACKAGES:
        for path in sorted((root / package).rglob("*.py")):
            parts = path.relative_to(root).with_suffix("").parts
            found[".".join(parts[:-1] if parts[-1] == "__init__" else parts)] = path
    return found


def _type_checking_only(node: ast.If) -> bool:
    test = node.test
    return (isinstance(test, ast.Name) and test.id == "TYPE_CHECKING") or (
        isinstance(test, ast.Attribute) and test.attr == "TYPE_CHECKING")


def _imports(tree: ast.AST) -> Iterator[tuple[str, list[str], int]]:
    """(module, names taken from it, line) for each import that can run."""
    stack = [tree]
    while stack:
        node = stack.pop()
        if isinstance(node, ast.If) and _type_checking_only(node):
            stack.extend(node.orelse)
            continue
        if isinstance(node, ast.Import):
            for alias in node.names:
                yield alias.name, [], node.lineno
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            yield node.module, [alias.name for alias in node.names], node.lineno
        stack.extend(ast.iter_child_nodes(node))


def graph(root: Path) -> tuple[dict[str, dict[str, int]], dict[str, dict[str, int]]]:
    """(project edges: module -> {module it imports: line}, outside imports: module -> {top module: line})."""
    known = modules(root)
    inside: dict[str, dict[str, int]] = {name: {} for name in known}
    outside: dict[str, dict[str, int]] = {name: {} for name in known}
    for name, path in known.items():
        for module, names, line in _imports(ast.parse(path.read_text(encoding="utf-8"), str(path))):
            targets = [f"{module}.{n}" for n in names if f"{module}.{n}" in known] or [module]
            for target in targets:
                if target in known:
                    if target != name:
                        inside[name].setdefault(target, line)
                else:
                    outside[name].setdefault(target, line)
    return inside, outside


def circles(edges: dict[str, dict[str, int]]) -> list[list[str]]:
    """The import circles: each strongly connected set of two or more modules (Tarjan's algorithm)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    on_stack: set[str] = set()
    stack: list[str] = []
    found: list[list[str]] = []

    def visit(start: str) -> None:  # iterative, so that a deep chain never hits the recursion limit
        work = [(start, iter(sorted(edges[start])))]
        index[start] = low[start] = len(index)
        stack.append(start)
        on_stack.add(start)
        while work:
            node, targets = work[-1]
            for target in targets:
                if target not in index:
                    index[target] = low[target] = len(index)
                    stack.append(target)
                    on_stack.add(target)
                    work.append((target, iter(sorted(edges[target]))))
                    break
                if target in on_stack:
                    low[node] = min(low[node], index[target])
            else:
                work.pop()
                if work:
                    low[work[-1][0]] = min(low[work[-1][0]], low[node])
                if low[node] == index[node]:
                    members = []
                    while True:
                        member = stack.pop()
                        on_stack.discard(member)
                        members.append(member)
                        if member == node:
                            break
                    if len(members) > 1:
                        found.append(sorted(members))

    for module in sorted(edges):
        if module not in index:
            visit(module)
    return found


def ros_reached_from_core(edges: dict[str, dict[str, int]], outside: dict[str, dict[str, int]]) -> list[str]:
    """For each core module that reaches ROS: the chain of imports, ``a -> b -> rclpy``."""
    broken = []
    for module in sorted(m for m in edges if m == CORE or m.startswith(CORE + ".")):
        seen, queue = {module: [module]}, [module]
        while queue:
            current = queue.pop(0)
            ros = sorted(t for t in outside[current] if is_ros(t))
            if ros:
                broken.append(" -> ".join([*seen[current], ros[0]]))
                break
            for target in sorted(edges[current]):
                if target not in seen:
                    seen[target] = [*seen[current], target]
                    queue.append(target)
    return broken


def layer(module: str) -> int | None:
    """The room's place in :data:`LAYERS` (None: a package's own ``__init__``, in no room)."""
    for index, room in enumerate(LAYERS):
        if module == room or module.startswith(room + "."):
            return index
    return None


def upward(edges: dict[str, dict[str, int]]) -> list[str]:
    """Imports that reach a room above their own: ``a (room) -> b (room), line N``."""
    found = []
    for module in sorted(edges):
        own = layer(module)
        for target, line in sorted(edges[module].items()):
            theirs = layer(target)
            if own is not None and theirs is not None and theirs > own:
                found.append(f"{module} (line {line}) imports {target}: {LAYERS[own]} is below {LAYERS[theirs]}")
    return found


def apart_reaching_in(edges: dict[str, dict[str, int]]) -> list[str]:
    """Imports from a package that stands apart (:data:`APART`) into the rest of the project."""
    return [f"{module} (line {line}) imports {target}: {module.split('.')[0]} knows nothing of pelea"
            for module in sorted(edges) if module.split(".")[0] in APART
            for target, line in sorted(edges[module].items()) if target.split(".")[0] != module.split(".")[0]]


def problems(root: Path) -> list[str]:
    edges, outside = graph(root)
    known = modules(root)
    said = [f"a package apart imports the project: {line}" for line in apart_reaching_in(edges)]
    for members in circles(edges):
        ties = [f"{a} -> {b} (line {edges[a][b]})" for a in members for b in sorted(edges[a]) if b in members]
        said.append(f"import circle of {len(members)} modules: {'; '.join(ties)}")
    for line in upward(edges):
        said.append(f"an import up the house: {line}")
    for chain in ros_reached_from_core(edges, outside):
        first = chain.split(" -> ")[0]
        said.append(f"{known[first].relative_to(root)}: the core imports ROS: {chain}")
    return said


def main(argv: list[str]) -> int:
    root = Path(argv[1]) if len(argv) > 1 else Path(__file__).resolve().parent.parent
    said = problems(root)
    for line in said:
        print(line)
    if said:
        return 1
    print(f"imports: {len(modules(root))} modules, each room imports only the rooms below it, no import circle, "
          "the core imports no ROS")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
