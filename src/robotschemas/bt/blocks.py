"""What every node's mapping builds with: options, scopes, the mapper, the constructions.

Each group of nodes is mapped by free functions ``(m, el, sc) -> name`` (``bt/sequences.py``,
``bt/parallel.py``, ``bt/decorators.py``, ``bt/conditions.py``, ``bt/leaves.py``,
``bt/controls.py``): ``m`` is the mapper as a :class:`NodeMapper` (the
:class:`robotschemas.bt.nodes.Mapper` that dispatches on the element's tag), ``el`` the
element, ``sc`` the :class:`Scope`; the result is the name of the definition that
stands for the node.

Two constructions recur:

* **status branch** :func:`status_branch` ``(A, X, Y)`` = ``(IN[k]<v> : X) # ((A : OUT[k, 1] :
  Hang) ; Y)``: when A ends ok it signals on the internal port k and X runs; when A
  aborts, Y runs at once.  This is how an abort leads somewhere else than to an abort
  (Fallback, Inverter, RetryUntilSuccessful, IfThenElse): RS's operators alone cannot
  (``:`` propagates an abort, ``;`` forgets the status).
* **re-check loop** ``L = DELAY[1] ; (C : L)``: C again at every tick, for the
  reactive nodes, beside the running child (``child # L``).

Examples
--------
>>> p = Program("t.xml")
>>> status_branch(p, "A", "X", "ABORT")
'(IN[bt_k1]<bt_k1_v> : X) # ((A : OUT[bt_k1, 1] : BtHang[1]) ; ABORT)'
>>> first_success(p, ["A"], "NULL")
'IN[bt_k2]<bt_k2_v> # ((A : OUT[bt_k2, 1] : BtHang[2]) ; NULL)'
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from typing import Protocol

from ..errors import RSSyntaxError
from .blackboard import Board, Site
from .library import Library
from .model import Document, Element, NodeModel
from .names import parse_number, rs_name
from .program import Program
from .script import Script, ScriptError, parse_script

__all__ = ["Handler", "NodeMapper", "Options", "Scope", "attr_value", "children", "define",
           "err", "first_success", "int_attr", "memory_write", "one_child", "parse_attr",
           "report", "site_def", "status_branch", "units"]


@dataclass(frozen=True)
class Options:
    """What the importer is told (``--models``, ``--controls``, ``--tick-ms``,
    ``--leaf-model``)."""

    tick_ms: float = 100.0
    models: dict[str, NodeModel] = field(default_factory=dict)
    leaf_model: dict[str, str] = field(default_factory=dict)
    controls: dict[str, Library] = field(default_factory=dict)


@dataclass
class Scope:
    """Where a node is being mapped: the prefix of generated names, the enclosing
    subtrees (against recursion), how a skipped child counts for its parent, and how
    the subtree's blackboard entries map to the tree's (port remapping)."""

    prefix: str
    stack: tuple[str, ...]
    neutral: str = "NULL"
    keys: dict[str, str] = field(default_factory=dict)  # inner entry -> the tree's
    parent: Scope | None = None
    auto: bool = True
    private: str = ""

    def entry(self, key: str) -> str:
        """The tree-level name of entry ``key`` (``@key``: the root blackboard's)."""
        if key.startswith("@"):
            return key[1:]
        if key in self.keys:
            return self.keys[key]
        if self.parent is None:
            return key
        if self.auto:
            return self.parent.entry(key)
        return f"{self.private}.{key}"

    def text(self, value: str) -> str:
        """An attribute value with a ``{key}`` reference renamed to the tree's entry."""
        v = value.strip()
        if v.startswith("{") and v.endswith("}") and len(v) > 2:
            return "{" + self.entry(v[1:-1]) + "}"
        return value


class NodeMapper(Protocol):
    """The mapper as a node's mapping sees it: the document, the options, the node
    models, the program being built, the current tree's blackboard, and
    :meth:`node`, which maps a child (with its pre- and post-conditions)."""

    doc: Document
    opts: Options
    models: dict[str, NodeModel]
    prog: Program
    board: Board

    def node(self, el: Element, sc: Scope) -> str:
        """The name of the definition that stands for ``el`` (mapped on the way)."""
        ...


#: how a node is mapped: ``(mapper, element, scope) -> the name standing for it``
Handler = Callable[[NodeMapper, Element, Scope], str]


def attr_value(text: str) -> object:
    """An attribute value as a blackboard value (a number, a boolean, a string)."""
    n = parse_number(text)
    if n is not None:
        return n
    if text.strip() in ("true", "false"):
        return text.strip() == "true"
    return text


def err(el: Element, message: str) -> RSSyntaxError:
    """The located error ``message`` at ``el``."""
    return RSSyntaxError(message, el.span)


def define(m: NodeMapper, el: Element, sc: Scope, body: str, what: str | None = None,
           head: str | None = None) -> str:
    """A definition ``TREE_LLINE_WHAT = body`` for ``el``, commented with its element."""
    base = f"{sc.prefix}_L{el.span.line}_{rs_name(what or el.tag)}"
    label = el.attr("name")
    shown = f"<{el.tag}" + (f' name="{label}"' if label else "") + ">"
    return m.prog.define(base, body, f"{el.where} {shown}", head)


def children(m: NodeMapper, el: Element, sc: Scope, neutral: str = "NULL") -> list[str]:
    """``el``'s children mapped, a skipped child counting as ``neutral``."""
    inner = replace(sc, neutral=neutral)
    return [m.node(c, inner) for c in el.children]


def one_child(m: NodeMapper, el: Element, sc: Scope) -> str:
    """The only child of a decorator, mapped."""
    if len(el.children) != 1:
        raise err(el, f"<{el.tag}> must have exactly one child, it has "
                  f"{len(el.children)}")
    return m.node(el.children[0], sc)


def int_attr(el: Element, attr: str, default: int | None = None) -> int:
    """A whole-number attribute (``default`` when absent; required without one)."""
    text = el.attr(attr)
    if text is None:
        if default is None:
            raise err(el, f"<{el.tag}> needs the attribute {attr}")
        return default
    value = parse_number(text)
    if not isinstance(value, int):
        raise err(el, f"<{el.tag}> {attr}=\"{text}\": expected a whole number"
                  + (" (blackboard values are not read here)" if "{" in text else ""))
    return value


def units(m: NodeMapper, el: Element, attr: str) -> int:
    """A time attribute in milliseconds as whole RS time units (ticks), rounded
    up: ``--tick-ms`` milliseconds per unit."""
    ms = int_attr(el, attr)
    if ms < 0:
        raise err(el, f"<{el.tag}> {attr}=\"{ms}\": must not be negative")
    return math.ceil(ms / m.opts.tick_ms - 1e-9) if ms > 0 else 0


def parse_attr(el: Element, attr: str, text: str | None = None) -> Script:
    """The script in attribute ``attr`` (or ``text``), parsed; a located error."""
    code = el.attr(attr) if text is None else text
    if code is None:
        raise err(el, f"<{el.tag}> needs the attribute {attr}")
    try:
        return parse_script(code)
    except ScriptError as e:
        raise err(el, f"<{el.tag}> {attr}=\"{code}\": {e}") from None


def site_def(m: NodeMapper, el: Element, sc: Scope, site: Site, branches: dict[str, str],
             what: str) -> str:
    """A definition for ``site`` (its body is given when the tree is done)."""
    site.branches = branches
    site.name = m.prog.define(f"{sc.prefix}_L{el.span.line}_{what}", "NULL",
                              f"{el.where} <{el.tag}> {what.lower()}")
    return site.name


def memory_write(m: NodeMapper, el: Element, sc: Scope, key: str, value: object,
                 what: str) -> str:
    """A site that sets the hidden entry ``key`` to ``value``."""

    def evaluate(env: dict[str, object]) -> tuple[str, dict[str, object]]:
        return "ok", {**env, key: value}

    site = m.board.add(("ok",), (), (key,), evaluate, el.where)
    return site_def(m, el, sc, site, {"ok": "NULL"}, what)


def status_branch(prog: Program, a: str, x: str, y: str) -> str:
    """A then X, else Y: ``(IN[k]<v> : X) # ((A : OUT[k, 1] : Hang) ; Y)``."""
    k = prog.port()
    left = f"IN[{k}]<{k}_v>" if x == "NULL" else f"(IN[{k}]<{k}_v> : {x})"
    return f"{left} # (({a} : OUT[{k}, 1] : {prog.hang()}) ; {y})"


def first_success(prog: Program, children: list[str], last: str = "ABORT") -> str:
    """Each child in turn until one succeeds (ok); ``last`` when all have failed."""
    k = prog.port()
    tries = [f"({c} : OUT[{k}, 1] : {prog.hang()})" for c in children]
    return f"IN[{k}]<{k}_v> # ({' ; '.join([*tries, last])})"


def report(prog: Program, child: str, ok: str, ko: str) -> str:
    """``child``, then a report on port ``ok`` or ``ko``; it never ends."""
    return (f"(({child} : OUT[{ok}, 1] : {prog.hang()}) ; "
            f"(OUT[{ko}, 1] : {prog.hang()}))")
