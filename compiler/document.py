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
from functools import lru_cache
from typing import Any

from lxml import etree

from pelea_py.errors import PeleaError

Tree = dict[str, Any]  # {"tag": str, "attrs": {str: str}, "text": str | None, "children": [Tree]}
INDENT = "  "
# Attributes that name an element among its siblings: a change of any other attribute keeps the element.
_IDENTITY = ("id", "name", "predicate", "function", "state")


class EditError(PeleaError, ValueError):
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
    indent: str = INDENT  # the file's own indentation step, for the lines an edit adds
    crlf: bool = False  # the file's lines end in CR LF (lxml reads and writes LF)

    @classmethod
    def parse(cls, data: bytes, file: str = "model.xml") -> ModelDocument:
        parser = etree.XMLParser(resolve_entities=False, no_network=True, remove_blank_text=False)
        try:
            root = etree.fromstring(data, parser)
        except (etree.XMLSyntaxError, ValueError) as error:
            line = getattr(error, "lineno", None) or 1
            raise EditError(f"{file}:{line}: malformed XML: {getattr(error, 'msg', error)}") from None
        crlf = b"\r\n" in data
        lines = data.replace(b"\r\n", b"\n") if crlf else data
        end = lines.rstrip().rfind(b">") + 1
        document = cls(lines[:_root_start(lines)], root.getroottree(), lines[end:], data, crlf=crlf)
        document.indent = _indent_of(root)
        document.base = document.normal_form()
        return document

    @classmethod
    def new(cls, name: str = "my-use-case") -> ModelDocument:
        """An empty use case: the sections the format asks for, nothing in them."""
        text = (f'<?xml version="1.0" encoding="UTF-8"?>\n<use-case name="{name}" format="1">\n'
                "  <types/>\n  <predicates/>\n  <workflow/>\n  <problems/>\n</use-case>\n")
        return cls.parse(text.encode())

    def normal_form(self) -> bytes:
        encoding = self.tree.docinfo.encoding or "UTF-8"  # the file's own (ISO-8859-1 stays ISO-8859-1)
        body = etree.tostring(self.tree.getroot(), encoding=encoding, xml_declaration=False, with_tail=False)
        return self.prologue + body + self.epilogue

    def to_bytes(self) -> bytes:
        edited = self.normal_form()
        if edited == self.base:
            return self.original
        original = self.original.replace(b"\r\n", b"\n") if self.crlf else self.original
        spliced = _splice(original, self.base, edited)
        return spliced.replace(b"\n", b"\r\n") if self.crlf else spliced

    def page_tree(self) -> Tree:
        return to_tree(self.tree.getroot())

    def edited(self, page: Tree) -> ModelDocument:
        """A new document: this one with the page's tree reconciled into it."""
        wanted = from_tree(page)
        root = copy.deepcopy(self.tree.getroot())
        if wanted.tag != root.tag:
            raise EditError(f"the model's root must stay <{root.tag}>, got <{wanted.tag}>")
        reconcile(root, wanted, depth=0, indent=self.indent)
        return ModelDocument(self.prologue, root.getroottree(), self.epilogue, self.original, self.base,
                             self.indent, self.crlf)


def _splice(original: bytes, base: bytes, edited: bytes) -> bytes:
    """The edited document, with every line the edit left alone taken from the original.

    ``base`` is the original in lxml's normal form. Each of its lines belongs to a
    *unit*: the original lines it stands for (a start tag written over three lines
    is one unit). A run of lines the edit kept gives back whole units as written.
    """
    old, normal, units, first, size = _units(original, base)
    new = edited.splitlines(keepends=True)
    out: list[bytes] = []
    for op, i1, i2, j1, j2 in _opcodes(normal, new):
        if op != "equal":
            out += new[j1:j2]
            continue
        j = i1
        while j < i2:
            unit = units[j]
            if first[id(unit)] == j and j + size[id(unit)] <= i2:  # the whole unit kept: as written
                out += old[unit[0]:unit[1]]
                j += size[id(unit)]
            else:
                out.append(normal[j])
                j += 1
    return b"".join(out)


@lru_cache(maxsize=4)
def _units(original: bytes, base: bytes) -> tuple[list[bytes], list[bytes], list[list[int]], dict, dict]:
    """Which original lines each normal line stands for; the same for every edit of one file."""
    old, normal = original.splitlines(keepends=True), base.splitlines(keepends=True)
    units: list[list[int]] = [[0, 0] for _ in normal]  # each normal line -> [first, end) original lines
    for op, i1, i2, j1, j2 in _opcodes(old, normal):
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
    first: dict[int, int] = {}  # each unit's first normal line and how many it has (units are contiguous)
    size: dict[int, int] = {}
    for j, unit in enumerate(units):
        first.setdefault(id(unit), j)
        size[id(unit)] = size.get(id(unit), 0) + 1
    return old, normal, units, first, size


def _opcodes(a: list[bytes], b: list[bytes]) -> list[tuple[str, int, int, int, int]]:
    """difflib's opcodes, with the common head and tail taken off first (an edit is local)."""
    head = 0
    while head < len(a) and head < len(b) and a[head] == b[head]:
        head += 1
    tail = 0
    while tail < len(a) - head and tail < len(b) - head and a[-1 - tail] == b[-1 - tail]:
        tail += 1
    middle = difflib.SequenceMatcher(None, a[head:len(a) - tail], b[head:len(b) - tail], autojunk=False)
    ops = [("equal", 0, head, 0, head)] if head else []
    ops += [(op, i1 + head, i2 + head, j1 + head, j2 + head) for op, i1, i2, j1, j2 in middle.get_opcodes()]
    if tail:
        ops.append(("equal", len(a) - tail, len(a), len(b) - tail, len(b)))
    return ops


def _indent_of(root: etree._Element) -> str:
    """The indentation step the file uses (two spaces, four, a tab), read off its first child."""
    text = root.text or ""
    step = text.rsplit("\n", 1)[-1] if "\n" in text else ""
    return step if step and not step.strip() else INDENT


def _root_start(data: bytes) -> int:
    """Where the root element's start tag begins, after the declaration, comments and doctype."""
    at = 3 if data.startswith(b"\xef\xbb\xbf") else 0  # a byte-order mark stays with the prologue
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
    try:
        element.text = text
    except ValueError as error:  # control characters XML cannot hold
        raise EditError(f"{where}/{tag}: {error}") from None
    for index, child in enumerate(children):
        element.append(from_tree(child, f"{where}/{tag}[{index}]"))
    return element


def _key(element: etree._Element) -> tuple:
    identity = next((element.get(a) for a in _IDENTITY if element.get(a) is not None), None)
    return element.tag, identity, element.get("args")


def reconcile(old: etree._Element, new: etree._Element, depth: int, indent: str = INDENT) -> None:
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
            reconcile(k, w, depth + 1, indent)
        for k in kids[i1:i2]:
            if id(k) not in kept:
                _remove(k)
        done = {id(w) for _, w in pairs}
        anchor = kids[i1 - 1] if i1 > 0 else None
        for w in wanted[j1:j2]:
            if id(w) not in done:
                inserts.append((anchor, w))
    _insert_all(old, inserts, depth, indent)


def _insert_all(parent: etree._Element, inserts: list, depth: int, indent: str) -> None:
    """Insert new elements after their anchors (None: first), in the page's order."""
    last_after: dict[int, etree._Element] = {}
    for anchor, element in inserts:
        placed = copy.deepcopy(element)
        etree.indent(placed, space=indent, level=depth + 1)
        after = last_after.get(id(anchor), anchor)
        if after is not None and after.getparent() is not parent:
            after = None
        _place(parent, after, placed, depth, indent)
        last_after[id(anchor)] = placed


def _place(parent: etree._Element, after: etree._Element | None, element: etree._Element, depth: int,
           indent: str) -> None:
    inner = "\n" + indent * (depth + 1)
    if len(parent) == 0:
        parent.text = inner
        element.tail = "\n" + indent * depth
        parent.append(element)
    elif after is None:
        element.tail = parent.text if parent.text and not parent.text.strip() else inner
        parent.text = inner
        parent.insert(0, element)
    else:
        element.tail = after.tail if after.tail and not after.tail.strip() else "\n" + indent * depth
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
