"""The RS program an import builds: definitions, basic schemas, automata, comments.

:class:`Program` collects what the mapping (``bt/nodes.py`` and the modules it
dispatches to) produces, gives every definition a fresh name (so that no two tree nodes
are ever one SI by Definition 7), remembers which XML element each name stands for, and
prints the RS text.

Examples
--------
>>> p = Program("t.xml")
>>> a = p.define("T_L3_Sequence", "NULL ; NULL", "t.xml:3:5 <Sequence>")
>>> b = p.define("T_L3_Sequence", "ABORT", "t.xml:3:9 <AlwaysFailure>")
>>> a, b, p.origin[b]
('T_L3_Sequence', 'T_L3_Sequence_2', 't.xml:3:9 <AlwaysFailure>')
>>> print(p.text().splitlines()[-1])
T_L3_Sequence_2 = ABORT
"""

from __future__ import annotations

from dataclasses import dataclass, field

from ..errors import Span

__all__ = ["LeafSchema", "Program"]

PRELUDE = """\
// helpers of the behaviour-tree mapping (docs/bt.md)
BtHang[k] = INF
automaton BtIf[c] {
    initial s0
    ok s1
    s0 -> s1 when c : tau
}
automaton BtPick[n] <pick: 0..15> {
    initial s0
    ok s1
    s0 -> s1 when n > 0 : pick := 0
    s0 -> s1 when n > 1 : pick := 1
    s0 -> s1 when n > 2 : pick := 2
    s0 -> s1 when n > 3 : pick := 3
    s0 -> s1 when n > 4 : pick := 4
    s0 -> s1 when n > 5 : pick := 5
    s0 -> s1 when n > 6 : pick := 6
    s0 -> s1 when n > 7 : pick := 7
    s0 -> s1 when n > 8 : pick := 8
    s0 -> s1 when n > 9 : pick := 9
    s0 -> s1 when n > 10 : pick := 10
    s0 -> s1 when n > 11 : pick := 11
    s0 -> s1 when n > 12 : pick := 12
    s0 -> s1 when n > 13 : pick := 13
    s0 -> s1 when n > 14 : pick := 14
    s0 -> s1 when n > 15 : pick := 15
}"""


@dataclass
class LeafSchema:
    """A leaf node type: one basic schema (or a modelled automaton) per node ID."""

    name: str
    params: list[str]
    category: str  # Action, Condition, or "" when unknown
    model: str  # abstract | instant | success | failure
    span: Span
    results: list[str] = field(default_factory=list)


class Program:
    """The RS text of one import, built up definition by definition."""

    def __init__(self, file: str) -> None:
        self.file = file
        self.defs: list[tuple[str, str, str]] = []  # (head, body, comment)
        self.automata: list[str] = []
        self.leaves: dict[str, LeafSchema] = {}
        self.used: set[str] = {"BtHang", "BtIf", "BtPick"}
        #: generated name -> the XML element it stands for ("t.xml:12:5 <Fallback>")
        self.origin: dict[str, str] = {}
        self.trees: list[str] = []
        self.warnings: list[str] = []
        #: statements of control libraries, copied once (automata, basic schemas)
        self.library_statements: list[str] = []
        self.copied_defs: set[str] = set()
        self.main: str | None = None
        self._ports = 0
        self._hangs = 0
        self._suffix: dict[str, int] = {}  # base -> the last suffix fresh() gave it

    def fresh(self, base: str) -> str:
        """``base``, or ``base_2``, ``base_3``, ... whichever is still free."""
        name, k = base, self._suffix.get(base, 1)
        while name in self.used:
            k += 1
            name = f"{base}_{k}"
        self._suffix[base] = k
        self.used.add(name)
        return name

    def reserve(self, name: str) -> None:
        self.used.add(name)

    def define(self, base: str, body: str, origin: str = "", head: str | None = None
               ) -> str:
        """Add ``NAME = body`` (``NAME`` fresh from ``base``); ``head`` may add results
        (``" <z>"``).  Returns the name."""
        name = self.fresh(base)
        self.defs.append((name + (head or ""), body, origin))
        if origin:
            self.origin[name] = origin
        return name

    def define_as(self, name: str, body: str, origin: str = "", head: str = "") -> None:
        """Add a definition under a name reserved before (recursive definitions)."""
        self.defs.append((name + head, body, origin))
        if origin:
            self.origin[name] = origin

    def set_body(self, name: str, body: str) -> None:
        """Give the definition ``name`` its body (decided after the whole tree)."""
        for i, (head, _, comment) in enumerate(self.defs):
            if head.split(" <")[0].split("[")[0] == name:
                self.defs[i] = (head, body, comment)
                return
        raise KeyError(name)

    def port(self, what: str = "k") -> str:
        """A fresh internal port name (connected inside one construct, never seen)."""
        self._ports += 1
        return f"bt_{what}{self._ports}"

    def hang(self) -> str:
        """An instance that never ends and is never one SI with another (``BtHang[k]``)."""
        self._hangs += 1
        return f"BtHang[{self._hangs}]"

    def text(self, header: str = "") -> str:
        out = [header] if header else []
        out.append(PRELUDE)
        for leaf in self.leaves.values():
            out.append(_leaf_decl(leaf))
        out.extend(self.library_statements)
        out.extend(self.automata)
        for head, body, comment in self.defs:
            if comment:
                out.append(f"// {comment}")
            out.append(f"{head} = {body}")
        return "\n".join(out) + "\n"


def _leaf_decl(leaf: LeafSchema) -> str:
    params = f"[{', '.join(leaf.params)}]" if leaf.params else ""
    results = f" <{', '.join(leaf.results)}>" if leaf.results else ""
    kind = leaf.category or "leaf"
    if leaf.model == "abstract":
        return f"// {kind} {leaf.name}: may succeed, fail or keep running\n" \
               f"schema {leaf.name}{params}{results}"
    ends = {"instant": ("s1", "s2", ["s0 -> s1 : tau", "s0 -> s2 : tau"]),
            "success": ("s1", None, ["s0 -> s1 : tau"]),
            "failure": (None, "s2", ["s0 -> s2 : tau"])}[leaf.model]
    ok, abort, moves = ends
    lines = [f"// {kind} {leaf.name}: --leaf-model {leaf.model}",
             f"automaton {leaf.name}{params} {{", "    initial s0"]
    if ok:
        lines.append(f"    ok {ok}")
    if abort:
        lines.append(f"    abort {abort}")
    lines.extend(f"    {m}" for m in moves)
    lines.append("}")
    return "\n".join(lines)
