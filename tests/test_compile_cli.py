"""`pelea compile` as a user runs it: what it writes, what it keeps, what it selects."""

from __future__ import annotations

import shutil

import yaml
from unified_planning.io import PDDLReader

from compiler.catalogue_skeleton import unedited
from compiler.output import is_edited
from pelea_py.cli import main
from tests.conftest import model_path

MINI = model_path("rehabilitation").parents[2] / "tests" / "models" / "mini.xml"


def test_compile_writes_domain_problem_catalogues_and_manifest(tmp_path, capsys):
    assert main(["compile", str(model_path("rehabilitation")), "-o", str(tmp_path / "out")]) == 0
    names = sorted(p.name for p in (tmp_path / "out").iterdir())
    assert names == ["domain.pddl", "high_to_low.yaml", "low_to_high.yaml", "problem.pddl", "usecase.yaml"]
    high = yaml.safe_load((tmp_path / "out" / "high_to_low.yaml").read_text())
    assert high["actions"]["greet-patient"] == {
        "parameters": ["r", "p"],
        "commands": [{"command": "greet-patient", "args": ["{r}", "{p}"]}],
    }
    low = yaml.safe_load((tmp_path / "out" / "low_to_high.yaml").read_text())
    assert set(low["predicates"]) == {"detected-patient", "at-training-area", "patient-left"}
    assert "numeric target" in capsys.readouterr().out


def test_recompiling_keeps_edited_catalogues(tmp_path, capsys):
    out = tmp_path / "out"
    assert main(["compile", str(MINI), "-o", str(out)]) == 0
    (out / "high_to_low.yaml").write_text("# edited by the engineer\n")
    (out / "domain.pddl").write_text("stale")
    assert main(["compile", str(MINI), "-o", str(out), "--target", "classical"]) == 0
    assert (out / "high_to_low.yaml").read_text() == "# edited by the engineer\n"
    assert "(:constants n0 - count)" in (out / "domain.pddl").read_text()
    assert "kept your edited high_to_low.yaml" in capsys.readouterr().out


def test_an_untouched_skeleton_follows_the_model_and_only_the_edited_one_is_kept(tmp_path, capsys):
    """A new action after the first compile reaches an untouched high_to_low.yaml; an edited
    low_to_high.yaml stays as the engineer left it, and only it is said to be kept."""
    out, model = tmp_path / "out", tmp_path / "model.xml"
    assert main(["compile", str(MINI), "-o", str(out)]) == 0
    edited = (out / "low_to_high.yaml").read_text() + "# the lab's sensor names\n"
    (out / "low_to_high.yaml").write_text(edited)
    look = '<action name="look" from="idle" to="seen-person"><add predicate="seen" args="?r ?p"/></action>'
    model.write_text(MINI.read_text().replace(look, look + look.replace('"look"', '"look-around"'), 1))
    capsys.readouterr()
    assert main(["compile", str(model), "-o", str(out)]) == 0
    printed = capsys.readouterr().out
    assert "look-around" in yaml.safe_load((out / "high_to_low.yaml").read_text())["actions"]
    assert (out / "low_to_high.yaml").read_text() == edited
    assert "kept your edited low_to_high.yaml (delete it to regenerate)" in printed, printed


def test_a_skeleton_counts_as_edited_when_any_line_but_its_stamp_changed(tmp_path):
    assert main(["compile", str(MINI), "-o", str(tmp_path / "out")]) == 0
    text = (tmp_path / "out" / "high_to_low.yaml").read_text()
    header, stamp, body = text.split("\n", 2)
    crlf = tmp_path / "saved-on-windows.yaml"
    crlf.write_bytes(text.replace("\n", "\r\n").encode())
    assert unedited(text) and not is_edited(crlf)  # line ends are no edit
    assert unedited(f"{header}\n{stamp} (reworded)\n{body}")  # the stamp's words are not the user's
    assert not unedited(f"{header} Lab A.\n{stamp}\n{body}")
    assert not unedited(f"{header}\n{stamp}\n{body}# a note\n")
    assert not unedited(f"{header}\n{body}")  # no stamp: someone's own file


def test_several_problems_get_one_file_each_and_can_be_selected(tmp_path):
    model = tmp_path / "two.xml"
    text = MINI.read_text()
    second = text[text.index("    <problem name=\"one\">") : text.index("  </problems>")].replace('"one"', '"two"')
    model.write_text(text.replace("  </problems>", second + "  </problems>"))
    assert main(["compile", str(model), "-o", str(tmp_path / "all")]) == 0
    assert sorted(p.name for p in (tmp_path / "all").glob("problem*")) == ["problem-one.pddl", "problem-two.pddl"]
    for problem in ("problem-one.pddl", "problem-two.pddl"):
        PDDLReader().parse_problem(str(tmp_path / "all" / "domain.pddl"), str(tmp_path / "all" / problem))
    assert main(["compile", str(model), "-o", str(tmp_path / "one"), "--problem", "two"]) == 0
    assert [p.name for p in (tmp_path / "one").glob("problem*")] == ["problem.pddl"]
    assert "(define (problem two)" in (tmp_path / "one" / "problem.pddl").read_text()


def test_an_unknown_problem_name_is_an_error(tmp_path, capsys):
    assert main(["compile", str(MINI), "-o", str(tmp_path / "out"), "--problem", "three"]) == 2
    assert "no problem named 'three' in the model (problems: one)" in capsys.readouterr().err
    assert not (tmp_path / "out").exists()


def test_mini_model_solves_in_both_targets(tmp_path):
    from pelea_py.core.task import Task
    from pelea_py.planners.up_engines import solve

    for target in ("numeric", "classical"):
        out = tmp_path / target
        assert main(["compile", str(MINI), "-o", str(out), "--target", target]) == 0
        outcome = solve(Task.from_files(out / "domain.pddl", out / "problem.pddl").problem)
        assert [name for name, _ in outcome.steps] == ["look", "wave", "wave", "finish"]


def test_output_folder_in_a_read_only_place_is_a_clear_error(tmp_path, capsys):
    blocked = tmp_path / "file"
    blocked.write_text("not a folder")
    assert main(["compile", str(MINI), "-o", str(blocked / "out")]) == 2
    assert "cannot write the output" in capsys.readouterr().err
    shutil.rmtree(tmp_path / "file", ignore_errors=True)
