"""A corpus of hand-written bad models, each pinned to its exact one-line message.

Every mistake an expert can make gets ``FILE:LINE: what is wrong, and how to fix it``,
exit code 2, no traceback, and no output folder; an existing folder is left untouched.
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

from compiler.errors import ModelError
from pelea_py.report.drawing import draw_file

BAD = Path(__file__).resolve().parent / "bad_models"

EXPECTED = {
    "action-without-from": (20, '<action name="look"> needs from="…", which it does not have; see docs/model-format.md for the expected structure'),
    "bad-name": (20, '<action name="look around">: name="look around" is not a name: a name starts with a letter and has only letters, digits, \'-\' and \'_\', and no spaces; see docs/model-format.md for the expected structure'),
    "counter-not-internal": (27, 'for-loop counter \'waves\' must be an internal function; declare it kind="internal"'),
    "duplicate-action": (24, "action 'wave' is defined twice (first at line 23); rename one"),
    "duplicate-predicate": (12, "'seen' is declared twice (first at line 9); keep one"),
    "duplicate-state": (25, "state 'idle' is defined twice (first at line 19); rename one"),
    "empty": (1, 'malformed XML: Document is empty; fix the markup (every element closed, attributes quoted)'),
    "event-fact-unbound": (32, "event 'person-left' adds a fact with ?q, which is not one of its <param>s; add <param name='q'>"),
    "event-without-island": (28, "event 'person-left' has no way back to an island: put the nominal flow in an <island> with a restoration point"),
    "goal-unproducible": (42, "no state can produce goal (gone ann): no action adds 'gone' and the initial state lacks it; add an action that adds it or put it in <init>"),
    "loop-exit-undefined": (27, "the loop at state 'seen-person' has no exit: exit='leave' must be an action leaving it; no action is named 'leave'"),
    "loop-without-exit": (27, "the loop at state 'seen-person' has no exit: exit='wave' must be an action leaving it"),
    "not-a-model": (2, '<project> is not a use-case model: the root element must be <use-case name=... format="1">'),
    "object-in-state": (22, "'ann' in (seen ...) must be a variable like ?ann: the model speaks of any objects, and each problem says which ones (name the object there)"),
    "object-of-wrong-type": (42, "'robbie' is a robot, but 'done' expects a person there"),
    "reserved-name": (11, "'restore' is reserved by the compiler; rename the predicate"),
    "restoration-point-outside-island": (21, "restoration point 'idle' of island 'meeting' must be a state inside that island, and it is outside every island; move it into the island or name one of the island's states (seen-person, end)"),
    "restoration-point-misspelt": (21, "restoration point 'seen-persn' of island 'meeting' names no state (did you mean 'seen-person'?); name one of the island's states"),
    "start-misspelt": (18, "workflow start='idel' names no state (did you mean 'idle'?); define it"),  # at <workflow>, not <use-case>
    "duplicate-island": (26, "island 'meeting' is defined twice (first at line 21); rename one"),
    "static-predicate-changed": (23, "'wave' changes static predicate 'greeted'; mark it sensed or internal"),
    "truncated": (30, "malformed XML: AttValue: ' expected; fix the markup (every element closed, attributes quoted)"),
    "unclosed-element": (28, 'malformed XML: Opening and ending tag mismatch: state line 19 and workflow; fix the markup (every element closed, attributes quoted)'),
    "undefined-function": (27, "undefined function 'pulses'; declare it in <functions>"),
    "undefined-object": (42, "'bob' is not an object of the problem; add <object name='bob'>"),
    "mistyped-predicate": (22, "undefined predicate 'greetd' (did you mean 'greeted'?); declare it in <predicates>"),
    "undefined-predicate": (22, "undefined predicate 'spotted'; declare it in <predicates>"),
    "undefined-state": (20, "action 'look' to='seen-persn' names no state (did you mean 'seen-person'?); define <state id='seen-persn'>"),
    "undefined-type": (12, "'gone' uses undefined type 'human'; declare it in <types>"),
    "loop-in-island": (26, "<for-loop> cannot be inside <island>: it goes directly in <workflow>; see docs/model-format.md for the expected structure"),
    "unknown-element": (20, "<transition> is not an element of the format (did you mean 'action'?); see docs/model-format.md for the expected structure"),
    "unknown-fact-kind": (11, '<predicate name="done">: kind="remembered" is not one of sensed, internal, static; see docs/model-format.md for the expected structure'),
    # the schema's slips, said of the element in the model's words (libxml2 said "[facet 'pattern']", "xs:boolean")
    "blank-goal-fact": (42, '<fact> in <goal> of <problem name="one"> has an empty predicate="": fill it in; see docs/model-format.md for the expected structure'),
    "goal-fact-without-predicate": (42, '<fact> in <goal> of <problem name="one"> needs predicate="…", which it does not have; see docs/model-format.md for the expected structure'),
    "misspelt-attribute": (20, '<action name="look"> has form="…", which the format does not have (did you mean \'from\'?); its attributes are from, name, to, x, y; see docs/model-format.md for the expected structure'),
    "not-a-boolean": (10, '<predicate name="greeted">: persistent="yes" must be true or false; see docs/model-format.md for the expected structure'),
    "not-a-number": (41, '<value> in <init> of <problem name="one">: value="two" must be a number (such as 3 or 0.5); see docs/model-format.md for the expected structure'),
    "args-with-commas": (20, '<add> in <action name="look">: args="?r, ?p" is not a list of names or ?variables separated by spaces, such as "?r p1" (a name starts with a letter and has only letters, digits, \'-\' and \'_\'); see docs/model-format.md for the expected structure'),
    "events-after-problems": (36, "<events> must come before <problems> in <use-case> (their order: <description>, <types>, <predicates>, <functions>, <workflow>, <events>, <problems>); see docs/model-format.md for the expected structure"),
    "problem-without-objects": (40, '<problem name="one"> needs <objects> before <init> (their order: <objects>, <init>, <goal>); see docs/model-format.md for the expected structure'),
    "event-without-unexpected": (32, '<event name="person-left"> needs <unexpected> before <corrective-action> (their order: <param>, <unexpected>, <corrective-action>); see docs/model-format.md for the expected structure'),
    "init-fact-negated": (41, '<fact> in <init> of <problem name="one"> has negated="…", which the format does not have; its attributes are args, predicate; see docs/model-format.md for the expected structure'),
    "predicates-twice": (14, '<predicates> is written twice in <use-case name="mini">: keep one and put everything it holds in it; see docs/model-format.md for the expected structure'),
    "misspelt-element": (19, "<stat> is not an element of the format (did you mean 'state'?); see docs/model-format.md for the expected structure"),
    "unreachable-state": (20, "no action reaches state 'forgotten' from start 'idle'; connect it or remove it"),
    "variable-type-conflict": (24, "in 'finish', ?r is a robot in (seen ...) but a person in (done ...); use two variables or fix the predicate types"),
    "wrong-arity": (24, "'done' takes 1 argument(s) (done ?p), got 2; fix the args"),
    # slips that used to compile without a word, then misbehaved at run time
    "bound-is-counter": (27, "the for-loop at state 'seen-person' counts 'waves' up to itself, so it would run no round; give a static function as bound, e.g. bound=\"rounds\""),
    "bound-not-static": (27, "for-loop bound 'wave-goal' must be a static function (how many rounds, given in the problem); 'wave-goal' is internal: declare it kind=\"static\""),
    "event-senses-nothing": (30, "event 'person-left' adds no sensed fact, so monitoring could never notice it: the robot reports sensed facts only; add the sensed fact that tells it happened (like (patient-left ?p))"),
    "while-never-true": (27, "the while-loop at state 'seen-person' waits for (ready ?p), but no action adds 'ready' and no problem starts with it, so the plan could never leave the loop; add it to the effects of the action after which it should hold (the sensors then confirm or deny it)"),
    "duplicate-problem": (44, "problem 'one' is defined twice (first at line 39); rename one"),
    "persistent-sensed": (12, "'gone' is sensed, and only internal facts can be persistent (the sensors say whether it holds); remove persistent=\"true\" or make it internal"),
    "persistent-static": (16, "'wave-goal' is static, and only internal facts can be persistent (it never changes); remove persistent=\"true\" or make it internal"),
    "keyword-predicate": (11, "'and' is a PDDL keyword; rename the predicate"),
    "generated-action-name": (20, "'restore-island-1' is the name the compiler gives the restorer action of an island; rename the action"),
    "count-object-name": (40, "'n2' is the name the classical target gives a counter value; rename the object"),
    "action-like-predicate": (23, "the action 'greeted' has the name of the predicate at line 10; types, predicates, functions, actions and objects share one name space: rename one"),
    "object-like-type": (40, "the object 'person' has the name of the type at line 6; objects share one name space with types, predicates, functions and actions: rename one"),
    "duplicate-event": (37, "event 'person-left' is defined twice (first at line 30); rename one"),
    "type-named-object": (7, "'object' is reserved by the compiler; rename the type"),
    "function-like-action": (24, "the action 'waves' has the name of the function at line 15; types, predicates, functions, actions and objects share one name space: rename one"),
    "corrective-like-keyword": (33, "'forall' is a PDDL keyword; rename the corrective action"),
    "function-without-value": (39, "problem 'one' gives no value to (wave-goal ann), and every function needs one in each problem (only loop counters start at 0); add <value function=\"wave-goal\" args=\"ann\" value=\"...\"/> to its <init>"),
    "event-param-undefined-type": (30, "event 'person-left' uses undefined type 'human'; declare it in <types>"),
    # recovery that a model makes impossible
    "persistent-fact-lost-in-island": (28, "'finish' deletes (welcome ?p), which restoration point 'seen-person' of island 'meeting' needs, and it is persistent, so restoring the island leaves it deleted and the session could never start the island again after an event; make 'welcome' not persistent (the restorer then gives it back), or let an action of the island add it again"),
    "event-breaks-restoration-point": (32, "event 'person-left' deletes (seen ?r ?p), which island 'meeting' needs at its restoration point 'seen-person', and no corrective action of 'person-left' adds it back: after 'person-left' in that island the session could not be recovered; add it to a corrective action's effects"),
    "restoration-point-needs-island-fact": (22, "restoration point 'seen-person' of island 'meeting' needs (greeted ?r ?p), which the island's own actions add, so restoring the island removes it and the session could never start the island again; mark 'greeted' persistent, or let an action before the island add it"),
}

#: Compiled, but no plan reaches the goal: ``pelea check`` says so when it plans each problem.
FOUND_BY_PLANNING = {"goal-never-reached"}

#: Wrong for one target only: the numeric target takes them.
CLASSICAL_ONLY = {
    "classical-untyped-counter": (11, "the classical target writes the values of 'waves' as objects n0, n1, …, and in an untyped model an action could take one of them for any of its parameters; declare <types>, or use --target numeric"),
    "classical-bound-too-large": (41, "'wave-goal' is 5000, more than the classical target's limit of 200 (it writes one object per counter value and a fact per pair of values); use a smaller number or --target numeric"),
}

WARNINGS = Path(__file__).resolve().parent / "warning_models"
#: Compiled, with a warning on stderr: what the model might mean after all.
EXPECTED_WARNINGS = {
    "typo-variable": (24, "in 'finish', ?pp is used once, so it becomes a parameter the planner may bind to any object; no other action uses it: is it a typo?"),
    "near-variable": (24, "in 'finish', ?ppe is used once, so it becomes a parameter the planner may bind to any object; is it a typo of ?pep?"),
    "event-internal-fact": (32, "event 'person-left' changes internal fact 'greeted', which the robot cannot sense: monitoring never learns of it (the island's restorer undoes internal facts); make it sensed, or leave it to the corrective action"),
    "untyped-parameter": (11, "parameter 'p' of predicate 'done' has no type, so any object fits there, whatever its type (robot, person); give it type=\"…\""),
    "effect-misses-target": (24, "in 'finish', the effect (done ?g) never makes state 'end', which has (done ?p): is ?g meant to be ?p?"),
    "action-changes-nothing": (25, "action 'look-again' changes no fact, so no plan needs it and the robot is never sent to do it; give it the effects of going from state 'end' to state 'seen-person', or remove it"),
}



def _pelea(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "pelea_py.cli", *args], capture_output=True, text=True, timeout=60)


def _compile(model: Path, outdir: Path, target: str = "numeric") -> subprocess.CompletedProcess:
    return _pelea("compile", str(model), "-o", str(outdir), "--target", target)


def test_the_corpus_covers_every_bad_model_file():
    assert sorted(p.stem for p in BAD.glob("*.xml")) == sorted([*EXPECTED, *CLASSICAL_ONLY, *FOUND_BY_PLANNING])
    assert len(EXPECTED) + len(CLASSICAL_ONLY) >= 40
    assert sorted(p.stem for p in WARNINGS.glob("*.xml")) == sorted(EXPECTED_WARNINGS)


@pytest.mark.parametrize("name", sorted(EXPECTED))
def test_bad_model_gives_one_line_and_writes_nothing(name, tmp_path):
    line, message = EXPECTED[name]
    outdir = tmp_path / "out"
    result = _compile(BAD / f"{name}.xml", outdir)
    assert result.returncode == 2
    assert result.stdout == ""
    assert result.stderr == f"{BAD / name}.xml:{line}: {message}\n"
    assert not outdir.exists()
    assert list(tmp_path.iterdir()) == []  # no staging folder left behind either


def test_a_bad_model_leaves_an_existing_output_folder_untouched(tmp_path):
    outdir = tmp_path / "out"
    outdir.mkdir()
    (outdir / "domain.pddl").write_text("previous domain")
    result = _compile(BAD / "wrong-arity.xml", outdir)
    assert result.returncode == 2
    assert [p.name for p in outdir.iterdir()] == ["domain.pddl"]
    assert (outdir / "domain.pddl").read_text() == "previous domain"


def test_a_missing_model_file_is_reported_not_raised(tmp_path):
    result = _compile(tmp_path / "nowhere.xml", tmp_path / "out")
    assert result.returncode == 2
    assert result.stderr == f"{tmp_path / 'nowhere.xml'}:1: cannot read the model: No such file or directory\n"


@pytest.mark.parametrize("name", sorted(EXPECTED))
def test_pelea_check_reports_the_same_line_and_writes_nothing(name, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    line, message = EXPECTED[name]
    result = _pelea("check", str(BAD / f"{name}.xml"))
    assert (result.returncode, result.stdout) == (2, "")
    assert result.stderr == f"{BAD / name}.xml:{line}: {message}\n"
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("name", sorted(EXPECTED))
def test_pelea_draw_of_a_bad_model_says_what_check_says_or_draws_it(name, tmp_path):
    """A slip is the message ``pelea check`` gives, never a crash of the drawing (a misspelt fact was a
    KeyError traceback); a model whose slip is in its recovery only can still be drawn."""
    line, message = EXPECTED[name]
    try:
        draw_file(BAD / f"{name}.xml", tmp_path / "picture.svg")
    except ModelError as error:
        assert str(error) == f"{BAD / name}.xml:{line}: {message}"
    else:
        assert (tmp_path / "picture.svg").read_text().startswith("<svg")


def test_pelea_draw_of_a_misspelt_fact_is_one_line_and_exit_2(tmp_path):
    result = _pelea("draw", str(BAD / "mistyped-predicate.xml"), "-o", str(tmp_path / "picture.svg"))
    assert (result.returncode, result.stdout) == (2, "")
    assert result.stderr == f"{BAD / 'mistyped-predicate'}.xml:22: {EXPECTED['mistyped-predicate'][1]}\n"
    assert not (tmp_path / "picture.svg").exists()


def test_a_goal_no_plan_can_reach_is_a_check_error_at_its_problem(tmp_path, monkeypatch):
    """It compiled, and the session ended in "no plan" once every node had started; the check plans
    each problem and says why, at the problem, in one line."""
    monkeypatch.chdir(tmp_path)
    result = _pelea("check", str(BAD / "goal-never-reached.xml"))
    assert (result.returncode, result.stdout) == (2, "")
    assert result.stderr == (f"{BAD / 'goal-never-reached'}.xml:40: problem 'one' can never reach its goal: (done ann) "
                             "can never be reached: finish adds it, but needs (seen ?r ann), which never holds: look "
                             "adds it, but needs (allowed ann), which never holds: no action adds it, and the initial "
                             "state does not have it\n")


def test_the_unreachable_goal_is_named_at_its_own_problem_whichever_is_chosen(tmp_path, monkeypatch):
    """Two problems, the first fine: with --problem, the one chosen is planned and named (with it alone
    compiled, every problem of the model was mapped to its file, and the first one blamed)."""
    monkeypatch.chdir(tmp_path)
    text = (BAD / "goal-never-reached.xml").read_text()
    fine = ('    <problem name="fine">\n      <objects><object name="robbie" type="robot"/><object name="ann" type="person"/>'
            '</objects>\n      <init><fact predicate="allowed" args="ann"/><value function="wave-goal" args="ann" value="2"/>'
            '</init>\n      <goal><fact predicate="done" args="ann"/></goal>\n    </problem>\n')
    model = tmp_path / "two.xml"
    model.write_text(text.replace("  <problems>\n", "  <problems>\n" + fine, 1))
    line = next(i for i, row in enumerate(model.read_text().splitlines(), 1) if '<problem name="one">' in row)
    for chosen in ([], ["--problem", "one"]):
        result = _pelea("check", str(model), *chosen)
        assert result.returncode == 2 and result.stderr.startswith(f"{model}:{line}: problem 'one' can never reach"), \
            (chosen, result.stderr)
    assert _pelea("check", str(model), "--problem", "fine").returncode == 0


@pytest.mark.parametrize("name", sorted(CLASSICAL_ONLY))
def test_a_model_wrong_for_the_classical_target_only(name, tmp_path):
    line, message = CLASSICAL_ONLY[name]
    assert _compile(BAD / f"{name}.xml", tmp_path / "numeric").returncode == 0
    result = _compile(BAD / f"{name}.xml", tmp_path / "classical", target="classical")
    assert result.returncode == 2
    assert result.stderr == f"{BAD / name}.xml:{line}: {message}\n"
    assert not (tmp_path / "classical").exists()
    checked = _pelea("check", str(BAD / f"{name}.xml"))  # both targets unless one is named
    assert (checked.returncode, checked.stderr) == (2, result.stderr)
    assert _pelea("check", str(BAD / f"{name}.xml"), "--target", "numeric").returncode == 0


@pytest.mark.parametrize("name", sorted(EXPECTED_WARNINGS))
def test_a_slip_the_model_might_mean_is_a_warning(name, tmp_path):
    line, message = EXPECTED_WARNINGS[name]
    expected = f"{WARNINGS / name}.xml:{line}: warning: {message}\n"
    compiled = _compile(WARNINGS / f"{name}.xml", tmp_path / "out")
    assert (compiled.returncode, compiled.stderr) == (0, expected)
    assert (tmp_path / "out" / "domain.pddl").is_file()
    checked = _pelea("check", str(WARNINGS / f"{name}.xml"))
    assert (checked.returncode, checked.stderr) == (0, expected)  # said once, though both targets see it
    assert "no errors, 1 warning(s)" in checked.stdout


def test_an_action_the_compiler_gives_effects_is_not_said_to_change_nothing(tmp_path):
    """get-ready writes no effect, but leaving the restoration point sets the flow's flags: after a
    restore the plan needs it. Only an action whose PDDL has no effect is warned of."""
    checked = _pelea("check", str(Path(__file__).resolve().parent / "models" / "leaves-restoration-point.xml"))
    assert checked.returncode == 0, checked.stderr
    assert "changes no fact" not in checked.stderr  # ('ready' looks like 'seen-person': the plan skips the loop)


def test_shipped_models_check_clean():
    for model in sorted((Path(__file__).resolve().parents[1] / "scenarios").glob("*/model.xml")):
        result = _pelea("check", str(model))
        assert (result.returncode, result.stderr) == (0, ""), model
