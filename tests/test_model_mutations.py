"""Property: whatever a model file becomes, the compiler compiles it or says FILE:LINE — never a traceback.

Hypothesis mutates the shipped models structurally (drop, duplicate and rename
elements, break references, change types, truncate the file). For each
mutant, ``pelea compile`` either exits 0 with every output file written, or
exits 2 with exactly one ``FILE:LINE: message`` line and no output folder.
"""

from __future__ import annotations

import contextlib
import io
import re
import shutil
from pathlib import Path

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from lxml import etree

from pelea_py.cli import main
from tests.conftest import SCENARIO_NAMES, model_path

SOURCES = {name: model_path(name).read_bytes() for name in SCENARIO_NAMES}
SOURCES["mini"] = (Path(__file__).resolve().parent / "models" / "mini.xml").read_bytes()
EXPECTED_FILES = {"domain.pddl", "high_to_low.yaml", "low_to_high.yaml", "usecase.yaml"}


def _elements(root) -> list:
    return [e for e in root.iter() if isinstance(e.tag, str)]


def _names(root) -> list[str]:
    values = {v for e in _elements(root) for k, v in e.attrib.items() if k in ("name", "id", "type", "predicate", "from", "to")}
    return sorted(values) or ["x"]


@st.composite
def mutants(draw) -> bytes:
    source = SOURCES[draw(st.sampled_from(sorted(SOURCES)))]
    if draw(st.integers(0, 9)) == 0:  # truncate the text anywhere
        return source[: draw(st.integers(0, len(source)))]
    root = etree.fromstring(source)
    for _ in range(draw(st.integers(1, 3))):
        elements = _elements(root)
        target = elements[draw(st.integers(0, len(elements) - 1))]
        operation = draw(st.sampled_from(["drop", "duplicate", "rename-tag", "swap-reference", "drop-attribute",
                                          "garble-attribute", "move"]))
        parent = target.getparent()
        if operation == "drop" and parent is not None:
            parent.remove(target)
        elif operation == "duplicate" and parent is not None:
            parent.insert(parent.index(target), etree.fromstring(etree.tostring(target)))
        elif operation == "rename-tag":
            target.tag = draw(st.sampled_from(["state", "action", "fact", "island", "param", "object", "thing"]))
        elif operation in ("swap-reference", "drop-attribute", "garble-attribute") and target.attrib:
            key = draw(st.sampled_from(sorted(target.attrib)))
            if operation == "drop-attribute":
                del target.attrib[key]
            elif operation == "swap-reference":
                target.set(key, draw(st.sampled_from(_names(root))))
            else:
                target.set(key, draw(st.sampled_from(["", "?", "0", "-1", "1e9", "a b", "true", "?x ?y ?z", "élan"])))
        elif operation == "move" and parent is not None:
            others = [e for e in _elements(root) if e is not target and not any(a is target for a in e.iterancestors())]
            new_parent = others[draw(st.integers(0, len(others) - 1))] if others else None
            if new_parent is not None:
                parent.remove(target)
                new_parent.append(target)
    return etree.tostring(root, xml_declaration=True, encoding="UTF-8")


@settings(max_examples=2000, deadline=None, suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
@given(data=mutants())
def test_any_mutant_compiles_or_gets_one_located_error(tmp_path_factory, data):
    folder = tmp_path_factory.mktemp("mutant")
    model, out = folder / "model.xml", folder / "out"
    model.write_bytes(data)
    stdout, stderr = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(stdout), contextlib.redirect_stderr(stderr):
        code = main(["compile", str(model), "-o", str(out)])  # an exception here fails the test
    if code == 0:
        written = {p.name for p in out.iterdir()}
        assert EXPECTED_FILES <= written
    else:
        assert code == 2
        lines = stderr.getvalue().splitlines()
        assert len(lines) == 1 and re.match(rf"^{re.escape(str(model))}:\d+: \S", lines[0]), lines
        assert not out.exists()
    assert sorted(p.name for p in folder.iterdir()) in (["model.xml"], ["model.xml", "out"])
    shutil.rmtree(folder)
