"""Control libraries: control and decorator nodes (and leaves) written in RS.

A library is an RS file that ``rs check`` accepts.  In it,

* ``schema Child1``, ``schema Child2``, ... and ``schema Rest`` are placeholders;
* a definition named by a node ID whose body uses placeholders defines that node:
  ``Child1`` ... ``ChildK`` are its first K children; if it uses ``Rest``, it takes
  more than K children and ``Rest`` is the same node over the children after the
  K-th, with ``NAME__last`` (over ``Child1`` ... ``ChildK``) for the last K;
  otherwise it takes exactly K children;
* other definitions that use placeholders are its helpers (copied with it);
* a definition named by a node ID that uses no placeholder defines a *leaf*: that
  node becomes an instance of it (its parameters are filled from the attributes);
* everything else (automata, basic schemas, port declarations) is copied once.

Parameters of a control are filled from the node's attributes (a number, a boolean
or a string), else from a ``// bt-default NODE PARAM = VALUE`` line, and a parameter
named ``tick_ms`` receives ``--tick-ms``.  Nav2's control and decorator nodes ship as
such a library (``bt/nav2.rs``, :func:`nav2_controls`).
"""

from __future__ import annotations

import re
from dataclasses import replace
from functools import cache
from importlib import resources
from typing import TYPE_CHECKING

from ..errors import RSSyntaxError, Span
from ..syntax import ast as A
from ..syntax.parser import parse_program
from ..syntax.printer import format_statement, format_term
from .model import Element
from .names import rs_literal, rs_name

if TYPE_CHECKING:
    from .nodes import Mapper, Scope

__all__ = ["Library", "expand_control", "load_controls", "nav2_controls"]

PLACEHOLDER = re.compile(r"Child(\d+)$")
PRELUDE_NAMES = ("BtHang", "BtIf", "BtPick")


class Library:
    """The parsed control library: templates, leaves and the statements to copy."""

    def __init__(self, path: str, text: str) -> None:
        prog = parse_program(text, path)
        self.path = path
        self.defs: dict[str, A.Definition] = {}
        self.copied: list[str] = []
        self.defaults: dict[str, dict[str, str]] = {}
        for line in text.splitlines():
            m = re.match(r"\s*//\s*bt-default\s+(\w+)\s+(\w+)\s*=\s*(.*?)\s*$", line)
            if m:
                self.defaults.setdefault(m.group(1), {})[m.group(2)] = m.group(3)
        holders: set[str] = set()
        for st in prog.statements:
            name = getattr(getattr(st, "head", None), "name", None) or getattr(st, "name",
                                                                              None)
            if name in PRELUDE_NAMES:
                continue  # the importer's own helpers: every program has them
            if isinstance(st, A.SchemaDecl) and (PLACEHOLDER.match(st.head.name)
                                                  or st.head.name == "Rest"):
                holders.add(st.head.name)
            elif isinstance(st, A.Definition):
                self.defs[st.head.name] = st
            elif not isinstance(st, A.Comment):
                self.copied.append(format_statement(st))
        self.holders = holders
        # templates: definitions that reach a placeholder
        uses = {n: {s.name for s in A.subterms(d.body) if isinstance(s, A.Instance)}
                for n, d in self.defs.items()}
        self.templates: set[str] = set()
        changed = True
        while changed:
            changed = False
            for n, used in uses.items():
                if n not in self.templates and (used & holders or used & self.templates):
                    self.templates.add(n)
                    changed = True
        self.uses = uses

    def arity(self, name: str) -> tuple[int, bool]:
        """How many children node ``name`` names (``Child1``..``ChildK``: K), and
        whether it takes more through ``Rest``."""
        seen: set[str] = set()
        todo = [name]
        k, rest = 0, False
        while todo:
            n = todo.pop()
            if n in seen or n not in self.defs:
                continue
            seen.add(n)
            for used in self.uses[n]:
                m = PLACEHOLDER.match(used)
                if m:
                    k = max(k, int(m.group(1)))
                elif used == "Rest":
                    rest = True
                elif used in self.templates and used != f"{name}__last":
                    todo.append(used)
        return k, rest


def load_controls(path: str, text: str) -> dict[str, Library]:
    """The nodes a control library defines (node ID -> its library)."""
    lib = Library(path, text)
    return {n: lib for n in lib.defs if not n.endswith("__last")
            and (n in lib.templates or not _helper(lib, n))}


def _helper(lib: Library, name: str) -> bool:
    """Whether ``name`` is only used by other definitions of the library."""
    return any(name in used for n, used in lib.uses.items() if n != name)


@cache
def _nav2() -> tuple[tuple[str, Library], ...]:
    text = resources.files(__package__).joinpath("nav2.rs").read_text(encoding="utf-8")
    return tuple((n, lib) for n, lib in load_controls("nav2.rs", text).items()
                 if n in lib.templates)


def nav2_controls() -> dict[str, Library]:
    """Nav2's control and decorator nodes (``bt/nav2.rs``; parsed once)."""
    return dict(_nav2())


def _rename(t: A.Term, names: dict[str, str]) -> A.Term:
    if isinstance(t, A.Instance):
        new = names.get(t.name)
        return t if new is None else replace(t, name=new, label=t.label)
    if isinstance(t, A.Compose):
        return replace(t, left=_rename(t.left, names), right=_rename(t.right, names))
    if isinstance(t, A.Network | A.Assemblage):
        return replace(t, components=tuple(_rename(c, names) for c in t.components))
    return t


def _head(d: A.Definition, name: str) -> str:
    h = d.head
    text = name + (f"[{', '.join(h.params)}]" if h.params else "")
    if h.results:
        text += " <" + ", ".join(r.name for r in h.results) + ">"
    return text


def expand_control(mapper: Mapper, el: Element, sc: Scope) -> str:
    """Map ``el``, a node defined by a control library, with its children."""
    lib = mapper.opts.controls[el.tag]
    if not isinstance(lib, Library):  # pragma: no cover - Options holds libraries
        raise TypeError(lib)
    prog = mapper.prog
    for st in lib.copied:
        if st not in prog.library_statements:
            prog.library_statements.append(st)
    args = _args(mapper, lib, el)
    if el.tag not in lib.templates:  # a leaf written in RS
        if el.children:
            raise RSSyntaxError(f"<{el.tag}> is a leaf of {lib.path}: it takes no children",
                                el.span)
        _copy_plain(mapper, lib, el.tag)
        return mapper._def(el, sc, f"{el.tag}{args}")
    k, rest = lib.arity(el.tag)
    n = len(el.children)
    if (n != k and not rest) or (rest and n < k):
        want = f"{k} or more" if rest else str(k)
        raise RSSyntaxError(f"<{el.tag}> takes {want} children ({lib.path}), it has {n}",
                            el.span)
    kids = mapper._kids(el, sc)
    base = f"{sc.prefix}_L{el.span.line}_{rs_name(el.tag)}"
    top = _instantiate(mapper, lib, el.tag, kids, k, rest, base)
    return mapper._def(el, sc, f"{top}{args}")


def _instantiate(mapper: Mapper, lib: Library, name: str, kids: list[str], k: int,
                 rest: bool, base: str) -> str:
    """Copies of ``name`` and its helpers for these children; the copy's name."""
    prog = mapper.prog
    last = f"{name}__last"
    use_last = rest and len(kids) == k and last in lib.defs
    root = last if use_last else name
    names: dict[str, str] = {f"Child{i + 1}": c for i, c in enumerate(kids[:k])}
    todo = [root]
    order: list[str] = []
    while todo:
        n = todo.pop()
        if n in names or n not in lib.templates:
            continue
        names[n] = prog.fresh(f"{base}_{n}")
        order.append(n)
        todo.extend(u for u in lib.uses[n] if u in lib.templates and u != name)
    if rest and not use_last:
        if len(kids) == k:
            raise RSSyntaxError(f"{lib.path}: '{name}' uses Rest but has no '{last}' for "
                                f"its last {k} children", Span(lib.path, 1, 1, 1, 2))
        inner = _instantiate(mapper, lib, name, kids[k:], k, rest, base)
        params = lib.defs[name].head.params or ()
        names["Rest"] = inner if not params else \
            f"{inner}[{', '.join(f'{p} = {p}' for p in params)}]"
    for n in order:
        d = lib.defs[n]
        body = _rename(d.body, {m: v for m, v in names.items() if "[" not in v})
        text = format_term(body)
        if "Rest" in names and "[" in names["Rest"]:
            text = re.sub(r"\bRest\b", names["Rest"], text)
        prog.define_as(names[n], text, f"{lib.path}: {n}", _head(d, ""))
    return names[root]


def _copy_plain(mapper: Mapper, lib: Library, name: str) -> None:
    """Copy a placeholder-free definition (and those it uses) once."""
    prog = mapper.prog
    todo = [name]
    while todo:
        n = todo.pop()
        if n in prog.copied_defs or n not in lib.defs:
            continue
        prog.copied_defs.add(n)
        prog.reserve(n)
        d = lib.defs[n]
        prog.define_as(n, format_term(d.body), f"{lib.path}: {n}", _head(d, ""))
        todo.extend(lib.uses[n])


def _args(mapper: Mapper, lib: Library, el: Element) -> str:
    params = lib.defs[el.tag].head.params or ()
    if not params:
        return ""
    defaults = lib.defaults.get(el.tag, {})
    out = []
    for p in params:
        if p == "tick_ms":
            out.append(f"tick_ms = {mapper.opts.tick_ms:g}")
            continue
        value = el.attr(p, defaults.get(p))
        if value is None:
            raise RSSyntaxError(f"<{el.tag}> needs the attribute {p} ({lib.path})", el.span)
        if "{" in value:
            raise RSSyntaxError(f"<{el.tag}> {p}=\"{value}\": a blackboard entry cannot "
                                "be read here; give a value", el.span)
        out.append(f"{p} = {rs_literal(value)}")
    return f"[{', '.join(out)}]"
