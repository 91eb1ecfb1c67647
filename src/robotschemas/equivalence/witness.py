"""Distinguishing witnesses: built from a refinement history, replayed independently.

For strong and branching bisimulation the witness is a modal formula (see
:mod:`.formula`) derived from a :class:`~.history.SplitHistory` in the manner of
Cleaveland (1990) and Korver (1991).  Two blocks ``X``, ``Y`` were separated when their
last common ancestor ``C`` (a block of ``P_T``) was split in round ``T``: the parts
holding ``X`` and ``Y`` differ in some signature pair ``(a, C')``, owned by the part of
``X`` say.  The formula ::

    strong:     <a> AND{ d(C', Z) : Z an a-target block of C, Z != C' }
    branching:  (AND{ d(C, E) : E a tau-exit block of C })
                <<a>> AND{ d(C', Z) : Z an a-target block of C, Z != C' (and C if a = tau) }

then holds in every state of ``C`` whose signature has ``(a, C')`` and in no other
state of ``C``, so it holds in all of ``X`` and none of ``Y``; ``d(U, V)`` is the same
construction one level down (or the status atom of ``U`` when ``U`` and ``V`` differ
in status, at the root).  The guard keeps the ``tau``-path inside ``C``, which makes it
inert.  The raw formula can be large, so conjuncts are then dropped greedily as long as
the formula still tells the two initial states apart.  For trace equivalence the
witness is a trace.  :func:`replay` re-parses the printed formula and evaluates it on
each LTS on its own.

Examples
--------
>>> from robotschemas.semantics.lts import LTS, OK
>>> left = LTS.from_edges(2, [(0, "a", 1)], status=[0, OK])
>>> right = LTS.from_edges(1, [])
>>> w = Witness(("a", "ok"), "<a>ok", 0, "", "strong")
>>> replay(w, left, right)
True
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from robotschemas.equivalence._common import END_ACTIONS, check_lts, status_atom
from robotschemas.equivalence.formula import (
    TRUE,
    And,
    Atom,
    Diamond,
    Formula,
    Not,
    Until,
    _children,
    _Evaluator,
    is_true,
    parse_formula,
    render,
    size,
)
from robotschemas.equivalence.history import SplitHistory
from robotschemas.semantics.lts import LTS, TAU

from ..errors import RSTypeError

__all__ = ["Witness", "distinguishing_formula", "replay"]


@dataclass(frozen=True)
class Witness:
    """Evidence that two LTSs are not equivalent.

    Attributes
    ----------
    trace : tuple of str
        Labels along the formula's main diamond chain (the distinguishing trace for
        trace equivalence), ending with ``ok``/``abort``/``ended`` when the difference
        is an end status.
    formula : str
        The distinguishing formula (for traces: the trace written with ``.``).
    holds_in : int
        0 if the formula holds in the first LTS only, 1 if in the second only.
    explanation : str
        The difference in plain words.
    equivalence : str
        ``"strong"``, ``"branching"`` or ``"trace"``: the logic of ``formula``.
    ignore_status : bool
        Whether ok and abort were identified.
    """

    trace: tuple[str, ...]
    formula: str
    holds_in: int
    explanation: str
    equivalence: str = "strong"
    ignore_status: bool = False


def replay(witness: Witness, lts1: LTS, lts2: LTS) -> bool:
    """Check the witness on both LTSs separately: true iff it holds on exactly its side.

    Examples
    --------
    >>> from robotschemas.semantics.lts import LTS
    >>> a, b = LTS.from_edges(2, [(0, "a", 1)]), LTS.from_edges(1, [])
    >>> replay(Witness(("a",), "<a>true", 1, "", "strong"), a, b)
    False
    """
    if not isinstance(witness, Witness):
        raise RSTypeError(f"witness must be a Witness, not {type(witness).__name__}")
    check_lts(lts1, "lts1")
    check_lts(lts2, "lts2")
    if witness.holds_in not in (0, 1):
        return False
    if witness.equivalence == "trace":
        from robotschemas.equivalence.traces import has_trace

        if witness.formula != trace_text(witness.trace):
            return False
        got = [has_trace(x, witness.trace, witness.ignore_status) for x in (lts1, lts2)]
    else:
        f = parse_formula(witness.formula)
        if not _fits_logic(f, witness.equivalence == "branching"):
            return False
        got = [bool(_Evaluator(x).sat(f)[x.initial]) for x in (lts1, lts2)]
    return got[witness.holds_in] and not got[1 - witness.holds_in]


def trace_text(trace: tuple[str, ...]) -> str:
    return " . ".join(trace) if trace else "(empty trace)"


def _fits_logic(f: Formula, branching: bool) -> bool:
    stack = [f]
    while stack:
        g = stack.pop()
        if (isinstance(g, Diamond) and branching) or (isinstance(g, Until) and not branching):
            return False
        stack.extend(_children(g))
    return True


def distinguishing_formula(hist: SplitHistory, x: int, y: int) -> tuple[Formula, int]:
    """A small formula true in exactly one of states ``x``, ``y`` of ``hist.lts``.

    Returns the formula and 0 if it holds in ``x``, 1 if in ``y``.
    """
    builder = _Builder(hist)
    f = builder.dist(int(hist.leaf[x]), int(hist.leaf[y]))
    holds = 0
    if isinstance(f, Not):
        f, holds = f.arg, 1
    if isinstance(f, Atom) and f.name == "running":
        f = Atom(status_atom(int(hist.lts.status[y if holds == 0 else x]), hist.ignore_status))
        holds = 1 - holds
    roots = (x, y) if holds == 0 else (y, x)
    return _shrink(f, hist.lts, roots), holds


Key = tuple[int, int, int]  # (split block, label id, target block): one split formula


class _Builder:
    """Formulas ``F(C, a, C')`` for the splits of a :class:`SplitHistory`."""

    def __init__(self, hist: SplitHistory) -> None:
        self.h = hist
        self.memo: dict[Key, Formula] = {}
        self.choice: dict[tuple[int, int], tuple[Key, bool]] = {}
        self.members: dict[int, list[int]] = {}
        lts = hist.lts
        self.succ = lts.successors()
        self.tau = lts.label_id(TAU) if hist.branching else -1
        self.ended = (lts.status != 0).tolist()
        for s, b in enumerate(hist.leaf.tolist()):
            self.members.setdefault(b, []).append(s)

    def members_of(self, b: int) -> list[int]:
        stack = [b]
        while stack:
            c = stack[-1]
            if c in self.members:
                stack.pop()
                continue
            kids = self.h.children[c]
            todo = [k for k in kids if k not in self.members]
            if todo:
                stack.extend(todo)
                continue
            self.members[c] = [s for k in kids for s in self.members[k]]
            stack.pop()
        return self.members[b]

    def signature(self, state: int, block: int, time: int) -> set[tuple[int, int]]:
        """``(label, block in P_time)`` pairs ``state`` reaches along inert moves."""
        h, seen, todo = self.h, {state}, [state]
        out: set[tuple[int, int]] = set()
        while todo:
            for a, t in self.succ[todo.pop()]:
                b = h.block_at(t, time)
                if a == self.tau and b == block:
                    if t not in seen:
                        seen.add(t)
                        todo.append(t)
                else:
                    out.add((a, b))
        return out

    def split_of(self, x: int, y: int) -> tuple[Key, bool] | None:
        """The split formula telling blocks x and y apart, and whether it holds in x."""
        if (x, y) in self.choice:
            return self.choice[(x, y)]
        ax, ay = self.h.ancestors(x), self.h.ancestors(y)
        on_y = {c: i for i, c in enumerate(ay)}
        i = next((i for i, c in enumerate(ax) if c in on_y), -1)
        if i < 0:
            return None
        c = ax[i]
        time = self.h.split_time[c]
        sx = self.signature(self.members_of(ax[i - 1])[0], c, time)
        sy = self.signature(self.members_of(ay[on_y[c] - 1])[0], c, time)

        def rank(p: tuple[int, int]) -> tuple[bool, int, int]:
            return (not self.ended[self.members_of(p[1])[0]], p[0], p[1])

        if sx - sy:
            a, target = min(sx - sy, key=rank)
            result = ((c, a, target), True)
        else:
            a, target = min(sy - sx, key=rank)
            result = ((c, a, target), False)
        self.choice[(x, y)] = result
        return result

    def dist(self, x: int, y: int) -> Formula:
        """A formula true in all of block ``x`` and in none of block ``y``."""
        found = self.split_of(x, y)
        if found is None:
            state = self.members_of(x)[0]
            return Atom(status_atom(int(self.h.lts.status[state]), self.h.ignore_status))
        key, in_x = found
        f = self.formula(key)
        return f if in_x else Not(f)

    def _needs(self, key: Key) -> tuple[list[tuple[int, int]], list[tuple[int, int]]]:
        c, label, target = key
        time = self.h.split_time[c]
        exits: set[int] = set()
        targets: set[int] = set()
        for s in self.members_of(c):
            for a, t in self.succ[s]:
                if a == label:
                    targets.add(self.h.block_at(t, time))
                if a == self.tau:
                    e = self.h.block_at(t, time)
                    if e != c:
                        exits.add(e)
        targets.discard(target)
        if self.h.branching and label == self.tau:
            targets.add(c)
        return [(c, e) for e in sorted(exits)], [(target, z) for z in sorted(targets)]

    def formula(self, key: Key) -> Formula:
        stack = [key]
        while stack:
            k = stack[-1]
            if k in self.memo:
                stack.pop()
                continue
            guard, after = self._needs(k)
            todo = []
            for x, y in guard + after:
                found = self.split_of(x, y)
                if found is not None and found[0] not in self.memo:
                    todo.append(found[0])
            if todo:
                stack.extend(todo)
                continue
            label = self.h.lts.labels[k[1]]
            psi = _conj([self.dist(x, y) for x, y in after])
            if self.h.branching:
                self.memo[k] = Until(_conj([self.dist(x, y) for x, y in guard]), label, psi)
            else:
                self.memo[k] = Diamond(label, psi)
            stack.pop()
        return self.memo[key]


def _conj(parts: list[Formula]) -> Formula:
    flat: list[Formula] = []
    for p in parts:
        if isinstance(p, And):
            flat.extend(p.args)
        else:
            flat.append(p)
    return flat[0] if len(flat) == 1 else And(tuple(flat))


def _shrink(f: Formula, lts: LTS, roots: tuple[int, int], budget: int = 400) -> Formula:
    """Drop conjuncts and guards while ``f`` still holds in roots[0] and not roots[1]."""
    if size(f) * (lts.num_states + lts.num_transitions) > 5 * 10**7:
        return f
    tests = [0]

    def good(g: Formula) -> bool:
        tests[0] += 1
        sat = _Evaluator(lts).sat(g)
        return bool(sat[roots[0]]) and not bool(sat[roots[1]])

    def walk(node: Formula, rebuild: Callable[[Formula], Formula]) -> Formula:
        if tests[0] >= budget:
            return node
        if isinstance(node, And):
            kept = list(node.args)
            i = 0
            while i < len(kept) and tests[0] < budget:
                trial = kept[:i] + kept[i + 1 :]
                if len(kept) > 1 and good(rebuild(_conj(trial) if trial else TRUE)):
                    kept = trial
                else:
                    i += 1
            for i in range(len(kept)):

                def sub(g: Formula, i: int = i) -> Formula:
                    return rebuild(_conj([*kept[:i], g, *kept[i + 1 :]]))

                kept[i] = walk(kept[i], sub)
            return _conj(kept) if kept else TRUE
        if isinstance(node, Not):
            return Not(walk(node.arg, lambda g: rebuild(Not(g))))
        if isinstance(node, Diamond):
            return Diamond(node.label, walk(node.arg, lambda g: rebuild(Diamond(node.label, g))))
        if isinstance(node, Until):
            guard = node.guard
            if not is_true(guard) and good(rebuild(Until(TRUE, node.label, node.arg))):
                guard = TRUE
            g2 = guard
            arg = walk(node.arg, lambda g: rebuild(Until(g2, node.label, g)))
            guard = walk(guard, lambda g: rebuild(Until(g, node.label, arg)))
            return Until(guard, node.label, arg)
        return node

    out = walk(f, lambda g: g)
    return out if good(out) else f


def main_trace(f: Formula, branching: bool) -> tuple[str, ...]:
    """Labels along the main diamond chain, ending with an end status if any."""
    out: list[str] = []
    node: Formula | None = f
    while node is not None:
        if isinstance(node, Diamond | Until):
            if not (branching and node.label == TAU):
                out.append(node.label)
            node = node.arg
        elif isinstance(node, And):
            positive = [a for a in node.args if not isinstance(a, Not)]
            node = max(positive, key=lambda a: len(main_trace(a, branching)), default=None)
        elif isinstance(node, Atom) and node.name in END_ACTIONS:
            out.append(node.name)
            node = None
        else:
            node = None
    return tuple(out)


def describe(f: Formula) -> str:
    """Plain words for what a formula asks of a state."""
    if isinstance(f, Atom):
        return {"running": "still be running", "ended": "have ended"}.get(f.name, f"end {f.name}")
    if isinstance(f, Not):
        inner = f.arg
        if isinstance(inner, Diamond | Until) and is_true(inner.arg) and is_true(_guard(inner)):
            return f"be unable to do {inner.label}"
        if isinstance(inner, Atom):
            return {"running": "have ended", "ended": "still be running"}.get(
                inner.name, f"not end {inner.name}"
            )
        return f"fail to {describe(inner)}"
    if isinstance(f, And):
        return (
            "do nothing in particular" if not f.args else " and ".join(describe(a) for a in f.args)
        )
    tail = "" if is_true(f.arg) else f", then {describe(f.arg)}"
    if isinstance(f, Diamond):
        return f"do {f.label}{tail}"
    lead = "move internally" if f.label == TAU else f"do {f.label} (after internal moves"
    if not is_true(f.guard):
        lead += f"{',' if f.label == TAU else ''} through states that all {describe(f.guard)}"
    return f"{lead}{'' if f.label == TAU else ')'}{tail}"


def _guard(f: Diamond | Until) -> Formula:
    return f.guard if isinstance(f, Until) else TRUE


def explain(f: Formula, holds_in: int) -> str:
    sides = ("left", "right")
    yes, no = sides[holds_in], sides[1 - holds_in]
    return (
        f"the {yes} process can {describe(f)}; the {no} process cannot "
        f"(it does not satisfy {render(f)})"
    )
