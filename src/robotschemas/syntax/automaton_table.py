"""The transition table of an ``automaton`` block, read once from the AST.

The analyser (``semantics/automaton_node.py``) and the kernel (``kernel/_automaton.py``)
run the same table: the analyser with the ports renamed to the instance's and the
expressions as AST, the kernel with the expressions compiled.  ``mapped`` makes either
from the table :func:`automaton_table` reads.

>>> from robotschemas.syntax.parser import parse_program
>>> decl = parse_program("automaton A(a)(b) { initial s0  ok s1  s0 -> s1 : a?v, b!v }"
...                      ).statements[0]
>>> t = automaton_table(decl)
>>> t.initial.name, dict(t.finals), [(x.target, x.reads[0][:2]) for x in t.trans["s0"]]
('s0', {'s1': 'ok'}, [('s1', ('a', 'v'))])
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Generic, TypeVar

from . import ast as A

__all__ = ["AutoTrans", "AutomatonTable", "automaton_table"]

E = TypeVar("E")
F = TypeVar("F")


@dataclass(frozen=True)
class AutoTrans(Generic[E]):
    """``source[params] -> target[target_args] when guard : reads, writes, sets, tick``."""

    params: tuple[str, ...]
    guard: E | None
    reads: tuple[tuple[str, str | None, E | None], ...]  # port, variable, literal value
    writes: tuple[tuple[str, E], ...]  # port, value
    sets: tuple[tuple[int, E], ...]  # result index, value
    target: str
    target_args: tuple[E, ...]
    tick: bool

    def mapped(self, expr: Callable[[E], F], port: Callable[[str], str]) -> AutoTrans[F]:
        return AutoTrans(
            self.params,
            None if self.guard is None else expr(self.guard),
            tuple((port(p), v, None if lit is None else expr(lit))
                  for p, v, lit in self.reads),
            tuple((port(p), expr(e)) for p, e in self.writes),
            tuple((i, expr(e)) for i, e in self.sets),
            self.target,
            tuple(expr(a) for a in self.target_args),
            self.tick)


@dataclass(frozen=True)
class AutomatonTable(Generic[E]):
    """Initial state, final states (``"ok"`` or ``"abort"``) and transitions by source."""

    initial: A.StateRef | None
    finals: Mapping[str, str]
    trans: Mapping[str, tuple[AutoTrans[E], ...]]

    def mapped(self, expr: Callable[[E], F],
               port: Callable[[str], str] = lambda p: p) -> AutomatonTable[F]:
        return AutomatonTable(self.initial, self.finals,
                              {s: tuple(t.mapped(expr, port) for t in ts)
                               for s, ts in self.trans.items()})


def automaton_table(decl: A.AutomatonDecl) -> AutomatonTable[A.Expr]:
    """The table of ``decl``; ``r := e`` of a name that is not a result is dropped (the
    static check reports it)."""
    index = {r: i for i, r in enumerate(decl.head.result_names)}
    initial: A.StateRef | None = None
    finals: dict[str, str] = {}
    trans: dict[str, list[AutoTrans[A.Expr]]] = {}
    for item in decl.items:
        if isinstance(item, A.AutoInitial):
            initial = item.state
        elif isinstance(item, A.AutoFinal):
            for s in item.states:
                finals[s] = item.kind
        else:
            acts = item.actions
            trans.setdefault(item.source.name, []).append(AutoTrans(
                item.source.params, item.guard,
                tuple((a.port, a.var, a.value) for a in acts if isinstance(a, A.ReadAction)),
                tuple((a.port, a.value) for a in acts if isinstance(a, A.WriteAction)),
                tuple((index[a.name], a.value) for a in acts
                      if isinstance(a, A.SetAction) and a.name in index),
                item.target.name, item.target.args,
                any(isinstance(a, A.TickAction) for a in acts)))
    return AutomatonTable(initial, finals, {s: tuple(ts) for s, ts in trans.items()})
