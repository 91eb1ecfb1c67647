"""Control libraries read: control and decorator nodes (and leaves) written in RS.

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
such a library (``bt/nav2.rs``, :func:`nav2_controls`).  A node of a library is
expanded by :func:`robotschemas.bt.controls.expand_control`.

Examples
--------
>>> text = '''schema Child1
... Twice = Child1 : Child1'''
>>> sorted(load_controls("twice.rs", text)), Library("twice.rs", text).arity("Twice")
(['Twice'], (1, False))
"""

from __future__ import annotations

import re
from functools import cache
from importlib import resources

from ..syntax import ast as A
from ..syntax.parser import parse_program
from ..syntax.printer import format_statement

__all__ = ["PLACEHOLDER", "Library", "load_controls", "nav2_controls"]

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
            name = None if isinstance(st, A.PortDecl | A.PropertyDecl) else st.head.name
            if name in PRELUDE_NAMES:
                continue  # the importer's own helpers: every program has them
            if isinstance(st, A.SchemaDecl) and (PLACEHOLDER.match(st.head.name)
                                                  or st.head.name == "Rest"):
                holders.add(st.head.name)
            elif isinstance(st, A.Definition):
                self.defs[st.head.name] = st
            else:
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
