"""Patterns a use case is built from: the editor's "Insert pattern…".

A pattern is a small use case written in the model's own elements (``patterns/*.xml``):
the types, facts, states, actions, loops, islands and events of one idea the docs teach
— a greeting phase with its restoration point, rounds as a for-loop, "encourage until
ready", an event with its corrective action, a group turn — and the highToLow catalogue
lines of its actions. Inserted into a model, it starts at the state the expert chose
(``@here`` in the pattern is that state), its types become the model's (each one the
type the expert picks, or a new one), and every name it brings that the model already
uses for something else gets a number (``greet-person-2``); a fact the model already
has, with the same arguments and kind, is shared. The expert then edits it like the rest.

A pattern file is ``<pattern name="…" title="…">`` with a ``<description>``, then the
model's own sections (``types``, ``predicates``, ``functions``, ``workflow``, ``events``),
``<problem-values>`` (``<value>`` elements added to every problem's initial state: a
for-loop's bound) and ``<catalogue>`` (``<action name><command name args/></action>``,
highToLow's commands; the parameters are the compiler's, filled in on insertion).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from lxml import etree

from pelea_py.errors import PeleaError

PATTERNS = Path(__file__).resolve().parent / "patterns"
#: In a pattern, the state it starts from: the chosen one, or (in an empty model) a state of its own.
HERE = "@here"
#: The model's sections in the order the format writes them.
SECTIONS = ("description", "types", "predicates", "functions", "workflow", "events", "problems")
#: What each kind of name is called on its own element, and the attributes that refer to it elsewhere.
NAMED = {"state": ("id", ("from", "to", "state", "restoration-point", "start")),
         "action": ("name", ("last", "exit")),
         "corrective-action": ("name", ()),
         "predicate": ("name", ("predicate", "until")),
         "function": ("name", ("function", "counter", "bound")),
         "island": ("name", ()),
         "event": ("name", ())}
#: Actions and corrective actions share one space of names (both are the domain's actions).
SPACE = {"corrective-action": "action"}


class PatternError(PeleaError, ValueError):
    """A pattern that cannot go in as asked: one line saying what to choose."""


@dataclass(frozen=True)
class Pattern:
    name: str
    title: str
    description: str
    types: tuple[str, ...]
    starts_at_a_state: bool  # whether it is inserted at a chosen state (an event is not)
    path: Path

    def as_json(self) -> dict:
        return {"name": self.name, "title": self.title, "description": self.description, "types": list(self.types),
                "at_state": self.starts_at_a_state}


def patterns() -> dict[str, Pattern]:
    """The shipped patterns, by name, in the order of their titles."""
    found = [_read(path) for path in sorted(PATTERNS.glob("*.xml"))]
    return {p.name: p for p in sorted(found, key=lambda p: p.title)}


def _read(path: Path) -> Pattern:
    root = etree.parse(str(path)).getroot()
    description = " ".join((root.findtext("description") or "").split())
    types = tuple(t.get("name", "") for t in root.iterfind("types/type"))
    here = any(s.get("id") == HERE for s in root.iterfind("workflow/state"))
    return Pattern(root.get("name", path.stem), root.get("title", path.stem), description, types, here, path)


@dataclass
class Inserted:
    """What a pattern brought in, under the names it got: for the page to show and the catalogue to say."""

    states: list[str] = field(default_factory=list)
    actions: list[str] = field(default_factory=list)
    commands: dict[str, list[dict]] = field(default_factory=dict)  # action -> its highToLow commands
    renamed: dict[str, str] = field(default_factory=dict)  # a name of the pattern -> the one it got


def insert(model: etree._Element, name: str, at: str | None, types: dict[str, str] | None = None) -> Inserted:
    """Insert pattern ``name`` into ``model`` (a ``<use-case>`` root, changed in place) at state ``at``."""
    known = patterns()
    if name not in known:
        raise PatternError(f"'{name}' is not a pattern: choose one of {', '.join(known)}")
    pattern = etree.parse(str(known[name].path)).getroot()
    states = {s.get("id") for s in model.iter("state")}
    here = known[name].starts_at_a_state
    if here and at is not None and at not in states:
        raise PatternError(f"there is no state '{at}' to insert {known[name].title.lower()} at")
    if here and at is None and states:
        raise PatternError(f"choose the state {known[name].title.lower()} starts from first (click it), then insert")
    type_of = _types(model, pattern, types or {})
    names = _names(model, pattern, type_of)
    names["state"][HERE] = at if at is not None else _unique("start", states)
    inserted = Inserted(renamed={old: new for space in names.values() for old, new in space.items()
                                 if old != new and old != HERE})
    _rename(pattern, names, type_of)
    if at is not None:
        for state in list(pattern.iterfind("workflow/state")):
            if state.get("id") == at:  # the chosen state stays as the model has it
                state.getparent().remove(state)
    _merge(model, pattern, inserted)
    return inserted


def _types(model: etree._Element, pattern: etree._Element, chosen: dict[str, str]) -> dict[str, str]:
    """Each pattern type to the model's type the expert chose (by default the one of the same name)."""
    existing = {t.get("name") for t in model.iterfind("types/type")}
    mapping = {}
    for kind in (t.get("name", "") for t in pattern.iterfind("types/type")):
        target = chosen.get(kind) or kind
        if not target.replace("-", "a").replace("_", "a").isalnum():
            raise PatternError(f"type '{target}' for the pattern's {kind}: letters, digits, - and _ only")
        mapping[kind] = target
    for kind, target in chosen.items():
        if kind not in mapping:
            raise PatternError(f"the pattern has no type '{kind}' (its types: {', '.join(mapping) or 'none'})")
        if target not in existing and target != kind:
            raise PatternError(f"the model has no type '{target}' for the pattern's {kind}: choose one it has, or a new one")
    return mapping


def _signature(predicate: etree._Element, type_of: dict[str, str]) -> tuple:
    params = tuple(type_of.get(p.get("type", ""), p.get("type", "")) for p in predicate.iterfind("param"))
    return params, predicate.get("kind", ""), predicate.get("persistent", "false")


def _names(model: etree._Element, pattern: etree._Element, type_of: dict[str, str]) -> dict[str, dict[str, str]]:
    """The name each of the pattern's names gets in the model, per kind (a state and a fact may share a
    name): its own, or numbered where the model has it already; a fact of the same signature is shared."""
    names: dict[str, dict[str, str]] = {kind: {} for kind in ("state", "action", "predicate", "function", "island",
                                                              "event")}
    theirs = {p.get("name"): p for p in model.iterfind("predicates/predicate")}
    for fact in pattern.iterfind("predicates/predicate"):
        own = fact.get("name", "")
        same = own in theirs and _signature(theirs[own], type_of) == _signature(fact, type_of)
        names["predicate"][own] = own if same or own not in theirs else _unique(own, set(theirs))
    for kind, (key, _) in NAMED.items():
        if kind == "predicate":
            continue
        space = SPACE.get(kind, kind)
        taken = {e.get(key) for tag, (k, _) in NAMED.items() if SPACE.get(tag, tag) == space for e in model.iter(tag)}
        for element in pattern.iter(kind):
            own = element.get(key, "")
            if own != HERE and element.getparent().tag != "catalogue":
                names[space][own] = _unique(own, taken | set(names[space].values()) - {own})
    return names


def _unique(name: str, taken: set) -> str:
    if name not in taken:
        return name
    number = 2
    while f"{name}-{number}" in taken:
        number += 1
    return f"{name}-{number}"


def _rename(pattern: etree._Element, names: dict[str, dict[str, str]], type_of: dict[str, str]) -> None:
    for element in pattern.iter(etree.Element):
        for kind, (key, refs) in NAMED.items():
            space = names[SPACE.get(kind, kind)]
            for attr in refs:
                if element.get(attr) in space:
                    element.set(attr, space[element.get(attr)])
            if element.tag == kind and element.get(key) in space:  # a catalogue's <action> too
                element.set(key, space[element.get(key)])
        if element.tag in ("type", "param") and element.get("type" if element.tag == "param" else "name") in type_of:
            key = "type" if element.tag == "param" else "name"
            element.set(key, type_of[element.get(key)])


def _section(model: etree._Element, tag: str) -> etree._Element:
    """The model's section ``tag``, made (empty, in the format's order) when it has none."""
    found = model.find(tag)
    if found is not None:
        return found
    made = etree.Element(tag)
    later = [c for c in model if c.tag in SECTIONS[SECTIONS.index(tag) + 1:]]
    if later:
        later[0].addprevious(made)
    else:
        model.append(made)
    return made


def _merge(model: etree._Element, pattern: etree._Element, inserted: Inserted) -> None:
    inserted.states = [s.get("id", "") for s in pattern.iter("state")]
    inserted.actions = [a.get("name", "") for a in pattern.iter("action", "corrective-action")
                        if a.getparent().tag != "catalogue"]
    for tag, child, key in (("types", "type", "name"), ("predicates", "predicate", "name"),
                            ("functions", "function", "name")):
        section = pattern.find(tag)
        if section is None:
            continue
        into = _section(model, tag)
        have = {e.get(key) for e in into.iterfind(child)}
        for element in section.iterfind(child):
            if element.get(key) not in have:
                into.append(element)
    for tag in ("workflow", "events"):
        section = pattern.find(tag)
        if section is None:
            continue
        into = _section(model, tag)
        for element in list(section):
            if isinstance(element.tag, str):
                into.append(element)
    values = pattern.find("problem-values")
    for problem in model.iterfind("problems/problem") if values is not None else ():
        init = problem.find("init")
        if init is None:
            init = etree.SubElement(problem, "init")
        given = {(v.get("function"), v.get("args", "")) for v in init.iterfind("value")}
        for value in values.iterfind("value"):
            if (value.get("function"), value.get("args", "")) not in given:
                init.append(etree.fromstring(etree.tostring(value)))
    for action in pattern.iterfind("catalogue/action"):
        own = action.get("name", "")
        inserted.commands[own] = [  # its name in the model already
            {"command": c.get("name", ""), "args": [c.get("args", "")] if c.get("args") else []}
            for c in action.iterfind("command")]
