"""What the editor shows beside the diagram: the checks of ``pelea check``, inferred parameters, PDDL.

Every check is the one a run makes (:func:`pelea_py.preflight.check_model`), on
the model as the page has it, written to a private folder under the model's
own file name so that every message reads as ``pelea check`` would print it.
Each message is then tied to the element on its line, for the page to show it
there.
"""

from __future__ import annotations

import copy
import re
import tempfile
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from lxml import etree

from compiler import ModelError
from compiler.document import ModelDocument, element_at
from compiler.formalize import Formalizer
from compiler.pipeline import TARGETS
from compiler.reader import read_model
from compiler.recovery import after_an_event
from compiler.yaml_text import dump
from pelea_py.app.preflight import HIGH, LOW, Catalogues, PreflightError, check_goals_reachable, check_model
from pelea_py.core.recovery_words import bookkeeping_in_words
from pelea_py.core.usecase import UseCaseInfo

_WHERE = re.compile(r"^(?P<file>[^:\n]+):(?P<line>\d+): (?P<warning>warning: )?(?P<text>.*)$", re.S)
CATALOGUE_FILES = {"high_to_low": HIGH, "low_to_high": LOW}


@dataclass
class Message:
    """One error or warning, where the page shows it."""

    severity: str  # "error" | "warning"
    text: str  # as pelea check prints it: FILE:LINE: ...
    target: str | None  # the target that said it (None: both)
    path: list[int] | None = None  # the model element it concerns
    catalogue: str | None = None  # or the catalogue it concerns
    line: int | None = None

    def as_json(self) -> dict[str, Any]:
        return dict(self.__dict__)


@dataclass
class Analysis:
    messages: list[Message] = field(default_factory=list)
    parameters: dict[str, list[list[str]]] = field(default_factory=dict)  # action -> [[name, type], ...]
    pddl: dict[str, dict[str, str]] = field(default_factory=dict)  # target -> file -> text
    problems: list[str] = field(default_factory=list)
    islands: dict[str, str] = field(default_factory=dict)  # island -> how it recovers (restarts, resumes ...)
    step_words: dict[str, str] = field(default_factory=dict)  # a bookkeeping step's name -> it in words

    def as_json(self) -> dict[str, Any]:
        return {"messages": [m.as_json() for m in self.messages], "parameters": self.parameters,
                "pddl": self.pddl, "problems": self.problems, "islands": self.islands,
                "step_words": self.step_words}


def catalogue_texts(catalogues: dict[str, Any]) -> dict[str, str]:
    """The catalogue files the page's tables stand for (a table left empty: no file, identity)."""
    return {CATALOGUE_FILES[key]: dump(data) for key, data in catalogues.items()
            if key in CATALOGUE_FILES and data}


def action_parameters(document: ModelDocument, file_name: str) -> dict[str, list[str]]:
    """Each action's parameters in the compiler's order, from the workflow alone (no problem, no check): a
    model whose problems or checks are not right yet still has them (a pattern's catalogue lines need them); {} when the
    model cannot be read at all."""
    root = copy.deepcopy(document.tree.getroot())
    for problem in root.findall("problems/problem"):  # an action's parameters never depend on a problem
        problem.getparent().remove(problem)
    with tempfile.TemporaryDirectory(prefix="pelea-editor-") as folder:
        model = Path(folder) / file_name
        model.write_bytes(etree.tostring(root))
        try:
            domain = Formalizer(read_model(model)).domain()
        except (ModelError, ValueError, KeyError):
            return {}
    return {a.name: [name.lstrip("?") for name, _ in a.parameters] for a in domain.actions}


#: Every edit is checked: the planner gets a second to prove a goal unreachable (a few ms is usual).
GOAL_PROOF_IN_EDITOR = 1.0


def analyse(document: ModelDocument, file_name: str, catalogues: dict[str, Any]) -> Analysis:
    """Both targets checked and compiled; each message tied to its element or catalogue line."""
    analysis = Analysis()
    data = document.to_bytes()
    root = ModelDocument.parse(data, file_name).tree.getroot()
    analysis.problems = [p.get("name", "") for p in root.iter("problem")]
    with tempfile.TemporaryDirectory(prefix="pelea-editor-") as folder:
        work = Path(folder)
        model = work / file_name
        model.write_bytes(data)
        texts = catalogue_texts(catalogues)
        for name, text in texts.items():
            (work / name).write_text(text, encoding="utf-8")
        found = Catalogues(work / HIGH if HIGH in texts else None, work / LOW if LOW in texts else None,
                           "from the model's folder")
        seen: dict[str, Message] = {}
        for target in TARGETS:
            for message in _check(analysis, model, target, found, root):
                text = message.text.replace(f"{work}/", "")
                if text in seen:
                    seen[text].target = None
                    continue
                message.text = text
                seen[text] = message
                analysis.messages.append(message)
    return analysis


def _check(analysis: Analysis, model: Path, target: str, catalogues: Catalogues, root) -> list[Message]:
    try:
        checked = check_model(model, target, None, catalogues)
    except (ModelError, PreflightError) as error:
        text = str(error).removesuffix(f" ({target} target)")  # the page says which target, once for both
        return [_located("error", text, target, root)]
    analysis.pddl[target] = {name: text for name, text in checked.compiled.files.items() if name.endswith(".pddl")}
    found = [_located("warning", w, target, root) for w in checked.warnings]
    if target == "numeric":
        domain = Formalizer(checked.compiled.model).domain()
        analysis.parameters = {a.name: [[name.lstrip("?"), kind or "object"] for name, kind in a.parameters]
                               for a in domain.actions}
        model_ = checked.compiled.model
        analysis.islands = {i.name: after_an_event(model_, i) for i in model_.islands} if model_.events else {}
        analysis.step_words = bookkeeping_in_words(UseCaseInfo.parse(checked.compiled.files["usecase.yaml"]))
        try:  # as pelea check does, on the problem's card as the therapist draws (a proof only, in 1 s)
            found += [_located("warning", w, None, root)
                      for w in check_goals_reachable(checked.compiled, GOAL_PROOF_IN_EDITOR)]
        except ModelError as error:
            found.insert(0, _located("error", str(error), None, root))
    return found


def _located(severity: str, text: str, target: str | None, root) -> Message:
    message = Message(severity, text, target)
    match = _WHERE.match(text)
    if not match:
        return message
    file, line = Path(match["file"]).name, int(match["line"])
    message.line = line
    catalogue = next((key for key, name in CATALOGUE_FILES.items() if name == file), None)
    if catalogue:
        message.catalogue = catalogue
    else:
        message.path = element_at(root, line)
    return message
