"""The model file the editor works on: its XML tree as the page sees it, and edits applied back.

The page edits a plain tree of the model (tag, attributes, text, children: the
XML format itself, without comments). Saving does not rewrite the file from
that tree: the tree is *reconciled* into the document as it was read, element by
element, so whatever the page did not change stays byte for byte — comments,
line breaks, attribute order and the expert's own layout of the file. A model
opened and saved unedited is the same file; a model edited by hand between two
sessions keeps every hand edit.

The diagram's layout is kept in the model itself, as the ``x``/``y`` attributes
the format already has on states, actions and corrective actions; the compiler
ignores them.
"""

from __future__ import annotations

import copy
import difflib
from dataclasses import dataclass
from typing import Any

from lxml import etree

Tree = dict[str, Any]  # {"tag": str, "attrs": {str: str}, "text": str | None, "children": [Tree]}
INDENT = "  "
# Attributes that name an element among its siblings: a change of any other attribute keeps the element.
_IDENTITY = ("id", "name", "predicate", "function", "state")


class EditError(ValueError):
    """An edit from the page that is not a model tree: answered in the page, the document untouched."""


@dataclass
class ModelDocument:
    """One model file's bytes and their parsed tree; every edit is applied to a copy.

    lxml writes what it parsed in its own normal form (a start tag on one line, its
    quotes); ``original`` and ``base`` (the normal form of the file as read) let
    :meth:`to_bytes` give back every unchanged line exactly as the file had it.
    """

    prologue: bytes  # everything before the root element as written: declaration, comments
    tree: etree._ElementTree
    epilogue: bytes  # whatever follows the root element (usually one newline)
    original: bytes = b""
    base: bytes = b""

    @classmethod
    def parse(cls, data: bytes, file: str = "model.xml") -> ModelDocument:
        parser = etree.XMLParser(resolve_entities=False, no_network=True, remove_blank_text=False)
        try:
            root = etree.fromstring(data, parser)
        except etree.XMLSyntaxError as error:
            raise EditError(f"{file}:{error.lineno or 1}: malformed XML: {error.msg}") from None
        end = data.rstrip().rfind(b">") + 1
        document = cls(data[:_root_start(data)], root.getroottree(), data[end:], data)
        document.base = document.normal_form()
        return document

    @classmethod
    def new(cls, name: str = "my-use-case") -> ModelDocument:
        """An empty use case: the sections the format asks for, nothing in them."""
        text = (f'<?xml version="1.0" encoding="UTF-8"?>\n<use-case name="{name}" format="1">\n'
                "  <types/>\n  <predicates/>\n  <workflow/>\n  <problems/>\n</use-case>\n")
        return cls.parse(text.encode())

    def normal_form(self) -> bytes:
        body = etree.tostring(self.tree.getroot(), encoding="UTF-8", xml_declaration=False, with_tail=False)
        return self.prologue + body + self.epilogue

    def to_bytes(self) -> bytes:
        edited = self.normal_form()
        if edited == self.base:
            return self.original
        return _splice(self.original, self.base, edited)

    def page_tree(self) -> Tree:
        return to_tree(self.tree.getroot())

    def edited(self, page: Tree) -> ModelDocument:
        """A new document: this one with the page's tree reconciled into it."""
        wanted = from_tree(page)
        root = copy.deepcopy(self.tree.getroot())
        if wanted.tag != root.tag:
            raise EditError(f"the model's root must stay <{root.tag}>, got <{wanted.tag}>")
        reconcile(root, wanted, depth=0)
        return ModelDocument(self.prologue, root.getroottree(), self.epilogue, self.original, self.base)


def _splice(original: bytes, base: bytes, edited: bytes) -> bytes:
    """The edited document, with every line the edit left alone taken from the original.

    ``base`` is the original in lxml's normal form. Each of its lines belongs to a
    *unit*: the original lines it stands for (a start tag written over three lines
    is one unit). A run of lines the edit kept gives back whole units as written.
    """
    old, normal, new = (text.splitlines(keepends=True) for text in (original, base, edited))
    units: list[list[int]] = [[0, 0] for _ in normal]  # each normal line -> [first, end) original lines
    for op, i1, i2, j1, j2 in difflib.SequenceMatcher(None, old, normal, autojunk=False).get_opcodes():
        if op == "equal":
            for k in range(i2 - i1):
                units[j1 + k] = [i1 + k, i1 + k + 1]
        elif j1 < j2:
            unit = [i1, i2]
            for j in range(j1, j2):
                units[j] = unit
        elif normal:  # original lines lxml does not write: they go with the line before them
            owner = units[j1 - 1] if j1 > 0 else units[0]
            owner[0], owner[1] = min(owner[0], i1), max(owner[1], i2)
    out: list[bytes] = []
    for op, i1, i2, j1, j2 in difflib.SequenceMatcher(None, normal, new, autojunk=False).get_opcodes():
        if op != "equal":
            out += new[j1:j2]
            continue
        j = i1
        while j < i2:
            unit = units[j]
            span = [k for k in range(i1, i2) if units[k] is unit]
            if span and span[0] == j and len(span) == sum(1 for u in units if u is unit):
                out += old[unit[0]:unit[1]]
                j = span[-1] + 1
            else:
                out.append(normal[j])
                j += 1
    return b"".join(out)


def _root_start(data: bytes) -> int:
    """Where the root element's start tag begins, after the declaration, comments and doctype."""
    at = 0
    while True:
        at = len(data) - len(data[at:].lstrip()) if data[at:].strip() else len(data)
        for opening, closing in ((b"<?", b"?>"), (b"<!--", b"-->"), (b"<!", b">")):
            if data.startswith(opening, at):
                at = data.index(closing, at) + len(closing)
                break
        else:
            return at


def to_tree(element: etree._Element) -> Tree:
    """The page's view of an element: comments and layout whitespace left out."""
    children = [to_tree(child) for child in element if isinstance(child.tag, str)]
    text = element.text.strip() if element.text and element.text.strip() and not children else None
    return {"tag": element.tag, "attrs": dict(element.attrib), "text": text, "children": children}


def from_tree(tree: Any, where: str = "model") -> etree._Element:
    """The element a page tree describes, checked shape by shape (the page is not trusted)."""
    if not isinstance(tree, dict) or not isinstance(tree.get("tag"), str):
        raise EditError(f"{where}: an element needs a tag")
    tag = tree["tag"]
    attrs, children, text = tree.get("attrs") or {}, tree.get("children") or [], tree.get("text")
    if not isinstance(attrs, dict) or not isinstance(children, list) or not isinstance(text, (str, type(None))):
        raise EditError(f"{where}/{tag}: attrs must be a map, children a list, text a string")
    try:
        element = etree.Element(tag)
        for key, value in attrs.items():
            if not isinstance(value, str):
                raise EditError(f"{where}/{tag}: attribute {key} must be a string")
            element.set(key, value)
    except (ValueError, TypeError) as error:
        raise EditError(f"{where}/{tag}: {error}") from None
    element.text = text
    for index, child in enumerate(children):
        element.append(from_tree(child, f"{where}/{tag}[{index}]"))
    return element


def _key(element: etree._Element) -> tuple:
    identity = next((element.get(a) for a in _IDENTITY if element.get(a) is not None), None)
    return element.tag, identity, element.get("args")


def reconcile(old: etree._Element, new: etree._Element, depth: int) -> None:
    """Make ``old`` say what ``new`` says, touching only what differs."""
    for key in [k for k in old.attrib if k not in new.attrib]:
        del old.attrib[key]
    for key, value in new.attrib.items():
        if old.get(key) != value:
            old.set(key, value)
    kids = [c for c in old if isinstance(c.tag, str)]
    wanted = list(new)
    if not kids and not wanted:
        if (old.text or "").strip() != (new.text or "").strip():
            old.text = new.text
        return
    matcher = difflib.SequenceMatcher(None, [_key(k) for k in kids], [_key(w) for w in wanted], autojunk=False)
    inserts: list[tuple[etree._Element | None, etree._Element]] = []
    for op, i1, i2, j1, j2 in matcher.get_opcodes():
        pairs = list(zip(kids[i1:i2], wanted[j1:j2]))
        if op == "replace":  # same place, same tag: the element was renamed or re-pointed
            pairs = [(k, w) for k, w in pairs if k.tag == w.tag]
            if len(pairs) != i2 - i1 or len(pairs) != j2 - j1:
                pairs = []
        kept = {id(k) for k, _ in pairs}
        for k, w in pairs:
            reconcile(k, w, depth + 1)
        for k in kids[i1:i2]:
            if id(k) not in kept:
                _remove(k)
        done = {id(w) for _, w in pairs}
        anchor = kids[i1 - 1] if i1 > 0 else None
        for w in wanted[j1:j2]:
            if id(w) not in done:
                inserts.append((anchor, w))
    _insert_all(old, inserts, depth)


def _insert_all(parent: etree._Element, inserts: list, depth: int) -> None:
    """Insert new elements after their anchors (None: first), in the page's order."""
    last_after: dict[int, etree._Element] = {}
    for anchor, element in inserts:
        placed = copy.deepcopy(element)
        etree.indent(placed, space=INDENT, level=depth + 1)
        after = last_after.get(id(anchor), anchor)
        if after is not None and after.getparent() is not parent:
            after = None
        _place(parent, after, placed, depth)
        last_after[id(anchor)] = placed


def _place(parent: etree._Element, after: etree._Element | None, element: etree._Element, depth: int) -> None:
    inner = "\n" + INDENT * (depth + 1)
    if len(parent) == 0:
        parent.text = inner
        element.tail = "\n" + INDENT * depth
        parent.append(element)
    elif after is None:
        element.tail = parent.text if parent.text and not parent.text.strip() else inner
        parent.text = inner
        parent.insert(0, element)
    else:
        element.tail = after.tail if after.tail and not after.tail.strip() else "\n" + INDENT * depth
        after.tail = inner
        after.addnext(element)


def _remove(element: etree._Element) -> None:
    """Take an element out with its own line: the whitespace that closed the list stays."""
    parent = element.getparent()
    previous = element.getprevious()
    if element.getnext() is None:
        if previous is not None:
            previous.tail = element.tail
        else:
            parent.text = element.tail
    parent.remove(element)


def element_at(root: etree._Element, line: int) -> list[int] | None:
    """The path (child indices, comments not counted) of the first element written on ``line``.

    Every check names a line; the page shows the message on the element this path leads to.
    """
    best: etree._Element | None = None
    for element in root.iter(tag=etree.Element):
        if element.sourceline == line:
            best = element
            break
        if element.sourceline is not None and element.sourceline < line:
            best = element
    if best is None:
        return None
    path: list[int] = []
    while best is not None and best.getparent() is not None:
        parent = best.getparent()
        path.insert(0, [c for c in parent if isinstance(c.tag, str)].index(best))
        best = parent
    return path
