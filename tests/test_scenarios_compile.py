"""Every shipped model compiles for both targets and parses in two independent parsers."""

from __future__ import annotations

import pddl
import pytest
from unified_planning.io import PDDLReader

from tests.conftest import SCENARIO_NAMES

TARGETS = ["numeric", "classical"]


def test_the_four_paper_use_cases_are_shipped():
    assert {"rehabilitation", "blocks-game", "logistics", "blocksworld"} <= set(SCENARIO_NAMES)


@pytest.mark.parametrize("target", TARGETS)
@pytest.mark.parametrize("name", SCENARIO_NAMES)
def test_generated_files_parse_in_unified_planning(compiled_dir, name, target):
    out = compiled_dir(name, target)
    problem = PDDLReader().parse_problem(str(out / "domain.pddl"), str(out / "problem.pddl"))
    assert problem.actions and problem.goals


@pytest.mark.parametrize("target", TARGETS)
@pytest.mark.parametrize("name", SCENARIO_NAMES)
def test_generated_files_parse_in_ai_planning_pddl(compiled_dir, name, target):
    out = compiled_dir(name, target)
    domain = pddl.parse_domain(out / "domain.pddl")
    problem = pddl.parse_problem(out / "problem.pddl")
    assert domain.actions
    assert problem.domain_name == domain.name


@pytest.mark.parametrize("name", ["logistics", "blocksworld", "blocks-game"])
def test_models_without_islands_or_events_get_no_flags(compiled_dir, name):
    text = (compiled_dir(name, "numeric") / "domain.pddl").read_text()
    for flag in ("can-continue", "restore", "island-number", ":fluents"):
        assert flag not in text


@pytest.mark.parametrize("name", ["logistics", "blocksworld"])
def test_classical_ipc_domains_are_identical_in_both_targets(compiled_dir, name):
    numeric = (compiled_dir(name, "numeric") / "domain.pddl").read_text()
    classical = (compiled_dir(name, "classical") / "domain.pddl").read_text()
    assert numeric == classical
    assert "(:requirements :strips)" in numeric
