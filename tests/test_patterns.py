"""The editor's patterns inserted into real models: each one checks clean where it goes, its names never
clash with the model's, its types are the model's own as chosen, and what it cannot do is said in a line."""

from __future__ import annotations

import pytest
import yaml
from lxml import etree

from compiler.document import ModelDocument
from pelea_py.app.preflight import SCENARIOS
from pelea_py.editor.patterns import PatternError, insert, patterns
from pelea_py.editor.server import BadRequest, _insert_pattern

CATALOGUES = SCENARIOS.parent / "catalogues"


def _rehabilitation() -> tuple[ModelDocument, dict]:
    document = ModelDocument.parse((SCENARIOS / "rehabilitation" / "model.xml").read_bytes())
    catalogues = {key: yaml.safe_load((CATALOGUES / "rehabilitation" / f"{key}.yaml").read_text())
                  for key in ("high_to_low", "low_to_high")}
    return document, catalogues


def _errors(answer: dict) -> list[str]:
    return [m["text"] for m in answer["analysis"]["messages"] if m["severity"] == "error"]


@pytest.mark.parametrize("name", list(patterns()))
def test_each_pattern_goes_into_the_rehabilitation_and_checks_clean_with_its_catalogue_lines(name):
    document, catalogues = _rehabilitation()
    pattern = patterns()[name]
    types = {"person": "patient"} if "person" in pattern.types else {}
    answer = _insert_pattern(document, catalogues, name, "exercise-done" if pattern.starts_at_a_state else None, types,
                             "model.xml")
    assert answer["analysis"]["messages"] == [], answer["analysis"]["messages"]
    lines = answer["catalogues"]["high_to_low"]["actions"]
    for action in answer["actions"]:
        if action in lines:  # named with the parameters the compiler gives it, in its order
            assert lines[action]["parameters"] == [p for p, _ in answer["analysis"]["parameters"][action]]
    assert set(answer["actions"]) <= set(answer["analysis"]["parameters"])
    assert "detect-patient" in lines  # the model's own lines stay


@pytest.mark.parametrize("name", [n for n, p in patterns().items() if p.starts_at_a_state])
def test_each_pattern_that_starts_at_a_state_makes_a_new_use_case_of_its_own(name):
    document = ModelDocument.new("new-one")
    inserted = insert(document.tree.getroot(), name, None)
    assert inserted.states[0] == "start"  # its own start, in an empty model
    answer = _insert_pattern(ModelDocument.new("new-one"), {}, name, None, {}, "model.xml")
    assert _errors(answer) == []
    assert set(answer["catalogues"]["high_to_low"]["actions"]) <= set(answer["actions"])


def test_a_pattern_inserted_twice_gets_new_names_and_shares_its_facts():
    document, catalogues = _rehabilitation()
    first = _insert_pattern(document, catalogues, "greeting-phase", "exercise-done", {"person": "patient"}, "model.xml")
    second = _insert_pattern(document, first["catalogues"], "greeting-phase", "person-greeted", {"person": "patient"},
                             "model.xml")
    assert second["states"] == ["person-ready-2", "person-greeted-2"]
    assert "greeting → greeting-3" in second["message"]  # the rehabilitation has one already, the first took -2
    assert _errors(second) == []
    root = document.tree.getroot()
    assert [p.get("name") for p in root.iter("predicate")].count("greeted") == 1  # the same fact, once


def test_a_pattern_type_can_be_one_of_the_models_or_a_new_one():
    document, _ = _rehabilitation()
    insert(document.tree.getroot(), "group-turn", "exercise-done")  # member: a new type
    assert "member" in [t.get("name") for t in document.tree.getroot().iter("type")]
    document, _ = _rehabilitation()
    insert(document.tree.getroot(), "group-turn", "exercise-done", {"member": "patient"})
    params = {p.get("type") for p in document.tree.getroot().iterfind("predicates/predicate/param")}
    assert "member" not in params and "member" not in [t.get("name") for t in document.tree.getroot().iter("type")]


@pytest.mark.parametrize(("name", "at", "types", "said"), [
    ("rounds", None, {}, "choose the state rounds: a for-loop starts from first"),
    ("rounds", "nowhere", {}, "there is no state 'nowhere'"),
    ("no-such", "waiting", {}, "'no-such' is not a pattern: choose one of"),
    ("group-turn", "waiting", {"member": "teacher"}, "the model has no type 'teacher'"),
    ("group-turn", "waiting", {"chair": "patient"}, "the pattern has no type 'chair'"),
])
def test_a_pattern_that_cannot_go_in_as_asked_says_why_and_changes_nothing(name, at, types, said):
    document, catalogues = _rehabilitation()
    before = document.normal_form()
    with pytest.raises(PatternError, match=said):
        insert(document.tree.getroot(), name, at, types)
    assert document.normal_form() == before
    with pytest.raises(BadRequest, match=said):
        _insert_pattern(document, catalogues, name, at, types, "model.xml")


def test_a_patterns_catalogue_lines_come_while_a_problem_is_still_half_written():
    """A problem with its objects and nothing else yet is an error of its own: the pattern's lines still get the
    parameters the workflow gives them."""
    document = ModelDocument.new("x")
    first = _insert_pattern(document, {}, "greeting-phase", None, {}, "model.xml")
    problems = document.tree.getroot().find("problems")
    objects = etree.SubElement(etree.SubElement(problems, "problem", name="p1"), "objects")
    etree.SubElement(objects, "object", name="nao", type="robot")
    answer = _insert_pattern(document, first["catalogues"], "encourage-until-ready", "person-greeted", {}, "model.xml")
    assert _errors(answer)  # the half-written problem
    lines = answer["catalogues"]["high_to_low"]["actions"]
    assert lines["encourage"]["parameters"] == ["r", "p"] and "greet-person" in lines


def test_rounds_inserted_twice_count_with_counters_of_their_own():
    """The second rounds are other states and another counter and bound (numbered), on the same facts."""
    document, catalogues = _rehabilitation()
    first = _insert_pattern(document, catalogues, "rounds", "exercise-done", {}, "model.xml")
    second = _insert_pattern(document, first["catalogues"], "rounds", "rounds-finished", {}, "model.xml")
    assert second["analysis"]["messages"] == [], second["analysis"]["messages"]
    loops = list(document.tree.getroot().iter("for-loop"))
    assert [(loop.get("state"), loop.get("counter"), loop.get("bound")) for loop in loops][-2:] == [
        ("round-ready", "round-counter", "rounds"), ("round-ready-2", "round-counter-2", "rounds-2")]
    values = [v.get("function") for v in document.tree.getroot().iterfind("problems/problem/init/value")]
    assert {"rounds", "rounds-2"} <= set(values)
