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
[(0, 1, 0, 0), (1, 0, 1, 1)]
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
        self.untils = sorted(g for g in core.subformulas(formula) if core.nodes[g][0] == "U")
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
        consistent = self.core.consistent
        neg_of = self.core.neg
        raw: list[tuple[int, int, frozenset[int], frozenset[int]]] = []

        def _not(f: int) -> tuple[int, ...]:
            """The negation of ``f`` if it is a literal (a cheap test of the letter)."""
            return (neg_of(f),) if nodes[f][0] == "L" else ()

        def go(todo: list[int], done: set[int], pos: int, neg: int, nxt: frozenset[int],
               put_off: frozenset[int]) -> None:
            """Expand the formulas of ``todo`` (``done``: already asserted here); the
            formulas that need no choice first, so that a branch that cannot be true
            of any letter dies before it splits."""
            todo = list(todo)
            done = set(done)
            choices: list[int] = []
            while todo or choices:
                if not todo:
                    f = choices.pop()
                    if f in done:
                        continue
                    done.add(f)
                    node = nodes[f]
                    op = node[0]
                    a = int(node[1])  # type: ignore[call-overload]
                    b = int(node[2])  # type: ignore[call-overload]
                    rest = todo + choices
                    # where the first branch is a literal, the second one asks for its
                    # negation: the branches then read different letters (a or b is
                    # a or (not a and b)), and no letter has two ways through
                    if op == "|":
                        if a in done or b in done:  # already true here
                            continue
                        if nodes[b][0] == "L" and nodes[a][0] != "L":
                            a, b = b, a
                        go([*rest, a], done, pos, neg, nxt, put_off)
                        go([*rest, *_not(a), b], done, pos, neg, nxt, put_off)
                    elif op == "U":  # b now, or a now and a U b next (put off)
                        if b in done:
                            continue
                        go([*rest, b], done, pos, neg, nxt, put_off)
                        go([*rest, *_not(b), a], done, pos, neg, nxt | {f}, put_off | {f})
                    else:  # R: a and b now (released), or b now and a R b next
                        if a in done and b in done:
                            continue
                        go([*rest, a, b], done, pos, neg, nxt, put_off)
                        go([*rest, *_not(a), b], done, pos, neg, nxt | {f}, put_off)
                    return
                f = todo.pop()
                if f in done:
                    continue
                node = nodes[f]
                op = node[0]
                if op in ("|", "U", "R"):
                    choices.append(f)
                    continue
                done.add(f)
                if op == "T":
                    continue
                if op == "F":
                    return
                if op == "L":
                    bit = 1 << int(node[1])  # type: ignore[call-overload]
                    if node[2]:
                        pos |= bit
                    else:
                        neg |= bit
                    if pos & neg or not consistent(pos, neg):
                        return
                    continue
                a = int(node[1])  # type: ignore[call-overload]
                if op == "X":
                    nxt = nxt | {a}
                    continue
                todo += [a, int(node[2])]  # type: ignore[call-overload]
            raw.append((pos, neg, nxt, put_off))

        go(sorted(self.states[q]), set(), 0, 0, frozenset(), frozenset())
        seen: dict[tuple[int, int, int], int] = {}
        for pos, neg, nxt, put_off in raw:
            marks = self.all_marks
            for u in put_off:
                marks &= ~self._until_bit.get(u, 0)
            key = (pos, neg, self._state(nxt))
            seen[key] = seen.get(key, 0) | marks  # same letter and target: union of marks
        by_target: dict[int, list[Cover]] = {}
        for (p, n, t), m in seen.items():
            by_target.setdefault(t, []).append(Cover(p, n, t, m))
        kept: list[Cover] = []
        for group in by_target.values():
            # a cover that asks more of the letter for the same target and no more
            # marks is never needed
            kept += [c for c in group if not any(
                d is not c and d.marks | c.marks == d.marks and d.pos & c.pos == d.pos
                and d.neg & c.neg == d.neg for d in group)]
        kept.sort(key=lambda c: (c.target, c.pos, c.neg, c.marks))
        return kept

    def next_level(self, level: int, marks: int) -> int:
        """The level after a transition earning ``marks`` from ``level`` (module doc)."""
        k = len(self.untils)
        j = 0 if level == k else level
        while j < k and marks >> j & 1:
            j += 1
        return j
