"""A schema error in the model's words: which element, what is wrong with it, what it may be.

libxml2 says what the XSD says ("Element 'fact': The attribute 'predicate' is
required but missing", "[facet 'pattern'] … '[A-Za-z][A-Za-z0-9_\\-]*'"): the
words of a schema, not of someone drawing a session, and with no hint of which
of the model's many ``<fact>`` elements it means. Each kind of error the schema
can raise on this format is said here of the element itself — named by its
``name``/``id``, or by the named element it is in — with what would be right
(the values allowed, a close name, the attributes the element has). An error of a
kind not listed keeps libxml2's words.
"""

from __future__ import annotations

import re
from collections.abc import Callable
from functools import cache, lru_cache
from importlib import resources

from lxml import etree

from compiler.errors import did_you_mean

_XS = "{http://www.w3.org/2001/XMLSchema}"
_HEAD = r"^Element '(?P<tag>[\w-]+)'(?:, attribute '(?P<attr>[\w-]+)')?: "
_NUMBER_TYPES = {"xs:decimal": "a number (such as 3 or 0.5)", "xs:integer": "a whole number",
                 "xs:nonNegativeInteger": "a whole number, 0 or more", "xs:positiveInteger": "a whole number, 1 or more",
                 "xs:boolean": "true or false"}


def in_model_words(root: etree._Element, line: int, message: str) -> str:
    """``message`` (one of libxml2's, braces and final stop removed) said of the element at ``line``."""
    head = re.match(_HEAD, message)
    if head is None:
        return message
    element = _element_at(root, head["tag"], line)
    rest = message[head.end():]
    for pattern, say in _SAYINGS:
        found = re.fullmatch(pattern, rest)
        if found:
            return say(_Slip(element, head["tag"], head["attr"] or "", found))
    return message


class _Slip:
    """The element a schema error is about, and the parts of libxml2's message."""

    def __init__(self, element: etree._Element | None, tag: str, attr: str, found: re.Match[str]) -> None:
        self.element, self.tag, self.attr, self.found = element, tag, attr, found

    @property
    def where(self) -> str:
        return _described(self.element) if self.element is not None else f"<{self.tag}>"

    @property
    def value(self) -> str:
        return self.found.groupdict().get("value") or ""


def _required(slip: _Slip) -> str:
    attr = slip.found["missing"]
    return f"{slip.where} needs {attr}=\"…\", which it does not have"


def _not_allowed(slip: _Slip) -> str:
    parent = slip.element.getparent() if slip.element is not None else None
    known = sorted(_attributes_at(slip.tag, parent.tag if parent is not None else None))
    listed = f"; its attributes are {', '.join(known)}" if known else "; it has no attributes"
    return f"{slip.where} has {slip.attr}=\"…\", which the format does not have{did_you_mean(slip.attr, known)}{listed}"


def _not_in_set(slip: _Slip) -> str:
    allowed = re.findall(r"'([^']*)'", slip.found["set"])
    return (f"{slip.where}: {slip.attr}=\"{slip.value}\" is not one of {', '.join(allowed)}"
            f"{did_you_mean(slip.value, allowed)}")


def _wrong_type(slip: _Slip) -> str:
    wanted = _NUMBER_TYPES.get(slip.found["type"])
    if wanted is None:
        return f"{slip.where}: {slip.attr}=\"{slip.value}\" is not a valid {slip.found['type']}"
    return f"{slip.where}: {slip.attr}=\"{slip.value}\" must be {wanted}"


def _not_a_name(slip: _Slip) -> str:
    if not slip.value.strip():
        return f"{slip.where} has an empty {slip.attr}=\"\": fill it in"
    rule = "a name starts with a letter and has only letters, digits, '-' and '_'"
    if "\\s" in slip.found["pattern"]:  # a list of arguments
        return (f"{slip.where}: {slip.attr}=\"{slip.value}\" is not a list of names or ?variables separated by "
                f"spaces, such as \"?r p1\" ({rule})")
    return f"{slip.where}: {slip.attr}=\"{slip.value}\" is not a name: {rule}, and no spaces"


def _unexpected(slip: _Slip) -> str:
    expected = [name.strip() for name in (slip.found["expected"] or "").split(",") if name.strip()]
    if slip.tag not in _homes():
        close = did_you_mean(slip.tag, expected) or did_you_mean(slip.tag, _homes())  # what goes here first
        return f"<{slip.tag}> is not an element of the format{close}"
    parent = slip.element.getparent() if slip.element is not None else None
    homes = _homes()[slip.tag]
    if parent is not None and homes and parent.tag not in homes:
        places = ", ".join(f"<{home}>" for home in sorted(homes))
        return f"<{slip.tag}> cannot be inside <{parent.tag}>: it goes directly in {'one of ' * (len(homes) > 1)}{places}"
    said = _out_of_order(slip, parent, expected) if slip.element is not None and parent is not None else None
    if said:
        return said
    if expected:
        return f"{slip.where} is out of place: here the format expects {' or '.join(f'<{e}>' for e in expected)}"
    return f"{slip.where} is out of place (elements of this kind go in a fixed order; see the format)"


def _out_of_order(slip: _Slip, parent: etree._Element, expected: list[str]) -> str | None:
    """Where an element of a fixed order goes: written twice where one is allowed, after one it must
    precede, or before one it must follow (the schema's first required element not written yet)."""
    assert slip.element is not None
    order = _sequence(parent.tag)
    names = [name for name, _, _ in order]
    if slip.tag not in names:
        return None
    listed = f"(their order: {', '.join(f'<{e}>' for e in names)})"
    before = [e for e in slip.element.itersiblings(preceding=True) if isinstance(e.tag, str)]
    repeatable = dict((name, many) for name, _, many in order)
    if not repeatable[slip.tag] and any(e.tag == slip.tag for e in before):
        return f"<{slip.tag}> is written twice in {_described(parent)}: keep one and put everything it holds in it"
    later = next((e for e in reversed(before) if e.tag in names and names.index(e.tag) > names.index(slip.tag)), None)
    if later is not None:
        return f"<{slip.tag}> must come before <{later.tag}> in <{parent.tag}> {listed}"
    written = {e.tag for e in before}
    required = [name for name, least, _ in order if least > 0 and names.index(name) < names.index(slip.tag)
                and name not in written and (name in expected or not expected)]
    if not required:
        return None
    after = {e.tag for e in slip.element.itersiblings() if isinstance(e.tag, str)}
    if required[0] in after:
        return f"<{slip.tag}> must come after <{required[0]}> in <{parent.tag}> {listed}"
    return f"{_described(parent)} needs <{required[0]}> before <{slip.tag}> {listed}"


def _missing_child(slip: _Slip) -> str:
    expected = [name.strip() for name in slip.found["expected"].split(",") if name.strip()]
    return f"{slip.where} needs {' or '.join(f'<{e}>' for e in expected)} inside it"


_SAYINGS: list[tuple[str, Callable[[_Slip], str]]] = [
    (r"The attribute '(?P<missing>[\w-]+)' is required but missing", _required),
    (r"The attribute '[\w-]+' is not allowed", _not_allowed),
    (r"\[facet 'enumeration'\] The value '(?P<value>[^']*)' is not an element of the set (?P<set>.*)", _not_in_set),
    (r"'(?P<value>[^']*)' is not a valid value of the atomic type '(?P<type>[\w:]+)'", _wrong_type),
    (r"\[facet 'pattern'\] The value '(?P<value>[^']*)' is not accepted by the pattern '(?P<pattern>.*)'", _not_a_name),
    (r"This element is not expected(?:\. Expected is (?:one of )?\( (?P<expected>[^)]*) \))?", _unexpected),
    (r"Missing child element\(s\)\. Expected is (?:one of )?\( (?P<expected>[^)]*) \)", _missing_child),
]


def _element_at(root: etree._Element, tag: str, line: int) -> etree._Element | None:
    """The element libxml2 means: of that tag, written at (or its start tag ending at) ``line``."""
    candidates = [e for e in root.iter(tag) if e.sourceline is not None and e.sourceline <= line]
    return max(candidates, key=lambda e: e.sourceline or 0, default=None)


def _described(element: etree._Element) -> str:
    """``<predicate name="greeted">``; an element without a name, by the named one it is in:
    ``<fact> in <state id="ready">``, ``<fact> in <goal> of <problem name="session-1">``."""
    own = _named(element)
    if own:
        return own
    parent = element.getparent()
    if parent is None:
        return f"<{element.tag}>"
    if _named(parent) and parent.getparent() is not None:
        return f"<{element.tag}> in {_named(parent)}"
    owner = next((a for a in parent.iterancestors() if _named(a) and a.getparent() is not None), None)  # not the root
    return f"<{element.tag}> in <{parent.tag}>" + (f" of {_named(owner)}" if owner is not None else "")


def _named(element: etree._Element) -> str:
    for key in ("name", "id"):
        if element.get(key):
            return f"<{element.tag} {key}=\"{element.get(key)}\">"
    return ""


@lru_cache(maxsize=1)
def _schema_tree() -> etree._Element:
    return etree.fromstring(resources.files("compiler").joinpath("schema/usecase.xsd").read_bytes())


@cache
def _sequence(tag: str) -> list[tuple[str, int, bool]]:
    """The elements ``tag`` holds in a fixed order (its content's xs:sequence): each with how many it
    needs at least and whether it may repeat; [] if its content has no fixed order."""
    schema = _schema_tree()
    types = {t.get("name"): t for t in schema.iter(f"{_XS}complexType") if t.get("name")}
    for element in schema.iter(f"{_XS}element"):
        if element.get("name") != tag:
            continue
        inline = element.find(f"{_XS}complexType")
        content = inline if inline is not None else types.get(element.get("type", ""))
        sequence = content.find(f"{_XS}sequence") if content is not None else None
        if sequence is not None:
            return [(e.get("name"), int(e.get("minOccurs", "1")), e.get("maxOccurs", "1") != "1")
                    for e in sequence.iterchildren(f"{_XS}element") if e.get("name")]
    return []


@lru_cache(maxsize=1)
def _declarations() -> list[tuple[str, frozenset[str], frozenset[str]]]:
    """Every element declaration of the schema: its name, the elements it may be directly inside,
    and the attributes it has there (one name can be two elements: a goal's <fact> may be negated,
    an initial one may not)."""
    schema = _schema_tree()
    types = {t.get("name"): t for t in schema.iter(f"{_XS}complexType") if t.get("name")}
    groups = {g.get("name"): g for g in schema.iter(f"{_XS}attributeGroup") if g.get("name")}
    named_type_users: dict[str, set[str]] = {}
    for element in schema.iter(f"{_XS}element"):
        if element.get("name") and element.get("type"):
            named_type_users.setdefault(element.get("type"), set()).add(element.get("name"))

    def owners(node: etree._Element) -> set[str]:
        """The elements whose content ``node`` (an element declaration or a group use) is part of."""
        for ancestor in node.iterancestors():
            if ancestor.tag == f"{_XS}complexType":
                if ancestor.get("name"):
                    return named_type_users.get(ancestor.get("name"), set())
                holder = ancestor.getparent()
                return {holder.get("name")} if holder is not None and holder.get("name") else set()
            if ancestor.tag == f"{_XS}group" and ancestor.get("name"):
                uses = schema.iter(f"{_XS}group")
                return set().union(*(owners(use) for use in uses if use.get("ref") == ancestor.get("name")))
        return set()

    def attributes(element: etree._Element) -> set[str]:
        inline = element.find(f"{_XS}complexType")
        content = inline if inline is not None else types.get(element.get("type", ""))
        if content is None:
            return set()
        names = {a.get("name") for a in content.iterchildren(f"{_XS}attribute") if a.get("name")}
        for use in content.iterchildren(f"{_XS}attributeGroup"):
            group = groups.get(use.get("ref", ""))
            names |= {a.get("name") for a in group.iterchildren(f"{_XS}attribute")} if group is not None else set()
        return names

    return [(e.get("name"), frozenset(owners(e)), frozenset(attributes(e)))
            for e in schema.iter(f"{_XS}element") if e.get("name")]


@lru_cache(maxsize=1)
def _homes() -> dict[str, set[str]]:
    """Each element of the format -> the elements it may be directly inside, read from the schema."""
    homes: dict[str, set[str]] = {}
    for name, inside, _ in _declarations():
        homes.setdefault(name, set()).update(inside)
    return homes


def _attributes_at(tag: str, parent: str | None) -> set[str]:
    """The attributes ``tag`` has inside ``parent`` (anywhere, when the place is not known)."""
    here = [attrs for name, inside, attrs in _declarations() if name == tag and parent in inside]
    anywhere = [attrs for name, _, attrs in _declarations() if name == tag]
    return set().union(*(here or anywhere))
