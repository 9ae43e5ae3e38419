"""Reading a use-case model: XML syntax, then the schema, then the model classes.

lxml keeps the source line of every element, so each later check can say
``FILE:LINE``. The schema (``schema/usecase.xsd``) catches structural mistakes;
:mod:`compiler.checks` catches the ones a schema cannot express.
"""

from __future__ import annotations

from functools import lru_cache
from importlib import resources
from pathlib import Path

from lxml import etree

from compiler.errors import ModelError, SourceRef
from compiler.inputs import InputError, read_regular
from compiler.model import (
    Action,
    CorrectiveAction,
    Effects,
    ExogenousEvent,
    Fact,
    FactKind,
    ForLoop,
    InitialValue,
    Island,
    NumericEffect,
    Parameter,
    Problem,
    ProblemObject,
    Signature,
    State,
    TypeDecl,
    UseCase,
    WhileLoop,
)
from compiler.schema_words import in_model_words

_FORMAT_HINT = "see docs/model-format.md for the expected structure"


@lru_cache(maxsize=1)
def _schema() -> etree.XMLSchema:
    text = resources.files("compiler").joinpath("schema/usecase.xsd").read_bytes()
    return etree.XMLSchema(etree.fromstring(text))


def read_model(path: str | Path) -> UseCase:
    """Parse, validate and convert one model file; raise ModelError on any problem."""
    file = str(path)
    root = _parse_xml(file)
    _validate(file, root)
    return _Builder(file).use_case(root)


def _parse_xml(file: str) -> etree._Element:
    try:
        data = read_regular(file, "model")
    except InputError as error:
        raise ModelError(SourceRef(file, 1), str(error).removeprefix(f"{file}: ")) from None
    parser = etree.XMLParser(resolve_entities=False, no_network=True, huge_tree=False)
    try:
        return etree.fromstring(data, parser)
    except etree.XMLSyntaxError as exc:
        line = exc.lineno or 1
        reason = exc.msg.split(", line ")[0] if exc.msg else "malformed XML"
        raise ModelError(
            SourceRef(file, line),
            f"malformed XML: {reason}; fix the markup (every element closed, attributes quoted)",
        ) from None


def _validate(file: str, root: etree._Element) -> None:
    if root.tag != "use-case":
        raise ModelError(
            SourceRef(file, root.sourceline or 1),
            f"<{root.tag}> is not a use-case model: the root element must be <use-case name=... format=\"1\">",
        )
    schema = _schema()
    if schema.validate(root):
        return
    first = schema.error_log[0]
    message = first.message.replace("{", "").replace("}", "").rstrip(".")
    said = in_model_words(root, first.line or 1, message)
    raise ModelError(SourceRef(file, first.line or 1), f"{said}; {_FORMAT_HINT}")


def _args(element: etree._Element, attribute: str = "args") -> tuple[str, ...]:
    return tuple((element.get(attribute) or "").split())


def _bool(element: etree._Element, attribute: str) -> bool:
    return (element.get(attribute) or "false") in ("true", "1")


class _Builder:
    """Turns validated XML elements into model objects, remembering their lines."""

    def __init__(self, file: str) -> None:
        self.file = file
        self.island: int | None = None
        self.enabling: Fact | None = None
        self.states: dict[str, State] = {}
        self.actions: list[Action] = []
        self.islands: list[Island] = []
        self.for_loops: list[ForLoop] = []
        self.while_loops: list[WhileLoop] = []

    def where(self, element: etree._Element) -> SourceRef:
        return SourceRef(self.file, element.sourceline or 1)

    def use_case(self, root: etree._Element) -> UseCase:
        types = tuple(
            TypeDecl(t.get("name"), t.get("parent"), self.where(t)) for t in root.iterfind("types/type")
        )
        workflow = root.find("workflow")
        self.workflow_children(workflow)
        return UseCase(
            name=root.get("name"),
            file=self.file,
            types=types,
            predicates=self.signatures(root.iterfind("predicates/predicate")),
            functions=self.signatures(root.iterfind("functions/function")),
            states=self.states,
            actions=tuple(self.actions),
            islands=tuple(self.islands),
            for_loops=tuple(self.for_loops),
            while_loops=tuple(self.while_loops),
            events=tuple(self.event(e) for e in root.iterfind("events/event")),
            problems=tuple(self.problem(p) for p in root.iterfind("problems/problem")),
            start=workflow.get("start"),
            where=self.where(root),
            start_where=self.where(workflow),
            type_parents={t.name: t.parent for t in types},
        )

    def signatures(self, elements) -> dict[str, Signature]:
        result: dict[str, Signature] = {}
        for element in elements:
            name = element.get("name")
            if name in result:
                raise ModelError(
                    self.where(element),
                    f"'{name}' is declared twice (first at line {result[name].where.line}); keep one",
                )
            result[name] = Signature(
                name=name,
                params=tuple(self.param(p) for p in element.iterfind("param")),
                kind=FactKind(element.get("kind")),
                persistent=_bool(element, "persistent"),
                where=self.where(element),
            )
        return result

    def param(self, element: etree._Element) -> Parameter:
        return Parameter(element.get("name"), element.get("type"))

    def workflow_children(self, parent: etree._Element) -> None:
        for child in parent:
            if not isinstance(child.tag, str):
                continue
            handler = {
                "state": self.state,
                "action": self.action,
                "island": self.island_group,
                "enabling": self.enabling_group,
                "for-loop": self.for_loop,
                "while-loop": self.while_loop,
            }[child.tag]
            handler(child)

    def state(self, element: etree._Element) -> None:
        state_id = element.get("id")
        if state_id in self.states:
            first = self.states[state_id].where.line
            raise ModelError(
                self.where(element), f"state '{state_id}' is defined twice (first at line {first}); rename one"
            )
        facts = tuple(self.fact(f) for f in element.iterfind("fact"))
        self.states[state_id] = State(state_id, facts, self.where(element), self.island, self.enabling)

    def action(self, element: etree._Element) -> None:
        self.actions.append(
            Action(
                name=element.get("name"),
                source=element.get("from"),
                target=element.get("to"),
                effects=self.effects(element),
                where=self.where(element),
                island=self.island,
                enabling=self.enabling,
            )
        )

    def island_group(self, element: etree._Element) -> None:
        number = len(self.islands) + 1
        self.islands.append(
            Island(
                number=number,
                name=element.get("name") or f"island-{number}",
                restoration_point=element.get("restoration-point"),
                where=self.where(element),
            )
        )
        self.island = number
        self.workflow_children(element)
        self.island = None

    def enabling_group(self, element: etree._Element) -> None:
        outer = self.enabling
        self.enabling = Fact(element.get("predicate"), _args(element), self.where(element))
        self.workflow_children(element)
        self.enabling = outer

    def for_loop(self, element: etree._Element) -> None:
        self.for_loops.append(
            ForLoop(
                state=element.get("state"),
                counter=element.get("counter"),
                counter_args=_args(element, "counter-args"),
                bound=element.get("bound"),
                bound_args=_args(element, "bound-args"),
                last=element.get("last"),
                exit=element.get("exit"),
                where=self.where(element),
            )
        )

    def while_loop(self, element: etree._Element) -> None:
        until = Fact(element.get("until"), _args(element, "until-args"), self.where(element))
        self.while_loops.append(WhileLoop(element.get("state"), until, element.get("exit"), self.where(element)))

    def fact(self, element: etree._Element) -> Fact:
        return Fact(element.get("predicate"), _args(element), self.where(element), _bool(element, "negated"))

    def effects(self, element: etree._Element) -> Effects:
        add, delete, numeric = [], [], []
        for child in element:
            if child.tag == "add":
                add.append(self.fact(child))
            elif child.tag == "delete":
                delete.append(self.fact(child))
            elif child.tag in ("increase", "decrease", "assign"):
                numeric.append(
                    NumericEffect(
                        child.tag, child.get("function"), _args(child), float(child.get("value")), self.where(child)
                    )
                )
        return Effects(tuple(add), tuple(delete), tuple(numeric))

    def event(self, element: etree._Element) -> ExogenousEvent:
        unexpected = self.effects(element.find("unexpected"))
        return ExogenousEvent(
            name=element.get("name"),
            params=tuple(self.param(p) for p in element.iterfind("param")),
            adds=unexpected.add,
            deletes=unexpected.delete,
            corrective_actions=tuple(
                CorrectiveAction(
                    name=c.get("name"),
                    preconditions=tuple(self.fact(f) for f in c.iterfind("fact")) or unexpected.add,
                    effects=self.effects(c),
                    where=self.where(c),
                )
                for c in element.iterfind("corrective-action")
            ),
            where=self.where(element),
        )

    def problem(self, element: etree._Element) -> Problem:
        return Problem(
            name=element.get("name"),
            objects=tuple(
                ProblemObject(o.get("name"), o.get("type"), self.where(o)) for o in element.iterfind("objects/object")
            ),
            init_facts=tuple(self.fact(f) for f in element.iterfind("init/fact")),
            init_values=tuple(
                InitialValue(v.get("function"), _args(v), float(v.get("value")), self.where(v))
                for v in element.iterfind("init/value")
            ),
            goals=tuple(self.fact(f) for f in element.iterfind("goal/fact")),
            where=self.where(element),
        )
