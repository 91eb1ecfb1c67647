"""A Büchi automaton for an LTL formula, built by a tableau, state by state on demand.

The construction is the declarative tableau of Gerth, Peled, Vardi and Wolper (1995)
in its transition-based form (as in Couvreur 1999): a state is a set of *obligations*
(formulas of :class:`~.ltl.Core` that must hold from the next position on); expanding
a set gives its *covers*, each a consistent choice of literals for the current letter,
the obligations passed on to the next position, and the acceptance marks it earns.
An ``a U b`` that a cover puts off (``a`` now, ``a U b`` next) earns no mark for that
until; a run is accepted when it earns the mark of every until infinitely often.  The
empty obligation set accepts every continuation.

For the emptiness check by nested depth-first search the marks are counted off
(degeneralisation): a state of the search carries a level ``0..k`` (``k`` untils); a
transition raises the level past every mark it earns in order, and level ``k`` is
accepting.

Examples
--------
>>> from .ltl import Core
>>> from .parse import parse_ltl
>>> core = Core()
>>> aut = Automaton(core, core.neg(core.translate(parse_ltl("always not @ok"))))
>>> core.atoms
[('state', '@ok')]
>>> [(c.pos, c.neg, c.target, c.marks) for c in aut.covers(aut.initial)]
[(0, 0, 0, 0), (1, 0, 1, 1)]
>>> aut.covers(1)[0].target == aut.empty
True
"""

from __future__ import annotations

from dataclasses import dataclass

from .ltl import Core

__all__ = ["Automaton", "Cover"]


@dataclass(frozen=True)
class Cover:
    """One transition of the automaton: it reads a letter in which every atom of
    ``pos`` holds and none of ``neg`` (bit masks over ``Core.atoms``), goes to state
    ``target`` and earns the acceptance ``marks`` (a bit per until)."""

    pos: int
    neg: int
    target: int
    marks: int


class Automaton:
    """The automaton of ``formula`` (an id of ``core``): its runs are the words that
    satisfy it."""

    def __init__(self, core: Core, formula: int) -> None:
        self.core = core
        self.formula = formula
        self.untils = sorted(_untils(core, formula))
        self._until_bit = {u: 1 << i for i, u in enumerate(self.untils)}
        self.all_marks = (1 << len(self.untils)) - 1
        self.states: list[frozenset[int]] = []
        self._index: dict[frozenset[int], int] = {}
        self._covers: dict[int, list[Cover]] = {}
        self.initial = self._state(frozenset([formula]))
        self.empty = self._state(frozenset())

    @property
    def levels(self) -> int:
        """Number of untils: the accepting level of the degeneralised automaton."""
        return len(self.untils)

    def _state(self, obligations: frozenset[int]) -> int:
        found = self._index.get(obligations)
        if found is None:
            found = self._index[obligations] = len(self.states)
            self.states.append(obligations)
        return found

    def covers(self, q: int) -> list[Cover]:
        """The transitions out of state ``q`` (computed once)."""
        found = self._covers.get(q)
        if found is None:
            found = self._covers[q] = self._expand(q)
        return found

    def _expand(self, q: int) -> list[Cover]:
        nodes = self.core.nodes
        raw: list[tuple[int, int, frozenset[int], frozenset[int]]] = []

        def go(todo: list[int], done: frozenset[int], pos: int, neg: int,
               nxt: frozenset[int], put_off: frozenset[int]) -> None:
            while todo:
                f = todo.pop()
                if f in done:
                    continue
                done = done | {f}
                node = nodes[f]
                op = node[0]
                if op == "T":
                    continue
                if op == "F":
                    return
                if op == "L":
                    bit = 1 << int(node[1])  # type: ignore[call-overload]
                    if node[2]:
                        if neg & bit:
                            return
                        pos |= bit
                    else:
                        if pos & bit:
                            return
                        neg |= bit
                    continue
                a = int(node[1])  # type: ignore[call-overload]
                if op == "X":
                    nxt = nxt | {a}
                    continue
                b = int(node[2])  # type: ignore[call-overload]
                if op == "&":
                    todo = [*todo, a, b]
                    continue
                if op == "|":
                    go([*todo, a], done, pos, neg, nxt, put_off)
                    go([*todo, b], done, pos, neg, nxt, put_off)
                    return
                if op == "U":  # b now, or a now and a U b next (put off)
                    go([*todo, b], done, pos, neg, nxt, put_off)
                    go([*todo, a], done, pos, neg, nxt | {f}, put_off | {f})
                    return
                # R: a and b now (released), or b now and a R b next
                go([*todo, a, b], done, pos, neg, nxt, put_off)
                go([*todo, b], done, pos, neg, nxt | {f}, put_off)
                return
            raw.append((pos, neg, nxt, put_off))

        go(sorted(self.states[q]), frozenset(), 0, 0, frozenset(), frozenset())
        seen: dict[tuple[int, int, int], int] = {}
        for pos, neg, nxt, put_off in raw:
            marks = self.all_marks
            for u in put_off:
                marks &= ~self._until_bit.get(u, 0)
            key = (pos, neg, self._state(nxt))
            seen[key] = seen.get(key, 0) | marks  # same letter and target: union of marks
        covers = [Cover(p, n, t, m) for (p, n, t), m in seen.items()]
        # a cover that asks more of the letter for the same target and marks is useless
        kept = [c for c in covers if not any(
            d is not c and d.target == c.target and d.marks | c.marks == d.marks
            and d.pos & c.pos == d.pos and d.neg & c.neg == d.neg
            and (d.pos, d.neg, d.marks) != (c.pos, c.neg, c.marks) for d in covers)]
        kept.sort(key=lambda c: (c.target, c.pos, c.neg, c.marks))
        return kept

    def next_level(self, level: int, marks: int) -> int:
        """The level after a transition earning ``marks`` from ``level`` (module doc)."""
        k = len(self.untils)
        j = 0 if level == k else level
        while j < k and marks >> j & 1:
            j += 1
        return j


def _untils(core: Core, f: int) -> set[int]:
    out: set[int] = set()
    seen: set[int] = set()
    todo = [f]
    while todo:
        g = todo.pop()
        if g in seen:
            continue
        seen.add(g)
        node = core.nodes[g]
        if node[0] == "U":
            out.add(g)
        if node[0] in ("&", "|", "U", "R"):
            todo += [int(node[1]), int(node[2])]  # type: ignore[call-overload]
        elif node[0] == "X":
            todo.append(int(node[1]))  # type: ignore[call-overload]
    return out
