"""Control libraries expanded: a node that a control library defines, with its children.

The library (``bt/library.py``) says which definitions are the node's templates and
helpers; :func:`expand_control` copies them for this node's children (``Child1`` ...
``ChildK`` renamed to the children's definitions, ``Rest`` to a copy over the
remaining children), fills the parameters from the node's attributes, and copies the
library's other statements into the program once.
"""

from __future__ import annotations

import re
from dataclasses import replace

from ..errors import RSSyntaxError, Span
from ..syntax import ast as A
from ..syntax.printer import format_term
from .blocks import NodeMapper, Scope, children, define
from .library import Library
from .model import Element
from .names import rs_literal, rs_name

__all__ = ["expand_control"]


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


def expand_control(mapper: NodeMapper, el: Element, sc: Scope) -> str:
    """Map ``el``, a node defined by a control library, with its children."""
    lib = mapper.opts.controls[el.tag]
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
        return define(mapper, el, sc, f"{el.tag}{args}")
    k, rest = lib.arity(el.tag)
    n = len(el.children)
    if (n != k and not rest) or (rest and n < k):
        want = f"{k} or more" if rest else str(k)
        raise RSSyntaxError(f"<{el.tag}> takes {want} children ({lib.path}), it has {n}",
                            el.span)
    kids = children(mapper, el, sc)
    base = f"{sc.prefix}_L{el.span.line}_{rs_name(el.tag)}"
    top = _instantiate(mapper, lib, el.tag, kids, k, rest, base)
    return define(mapper, el, sc, f"{top}{args}")


def _instantiate(mapper: NodeMapper, lib: Library, name: str, kids: list[str], k: int,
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


def _copy_plain(mapper: NodeMapper, lib: Library, name: str) -> None:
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


def _args(mapper: NodeMapper, lib: Library, el: Element) -> str:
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
