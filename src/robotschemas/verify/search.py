"""The product of a plan's LTS with the automaton of a property's negation, searched on
the fly; the search stops at the first violation.

A letter is what a position of a run shows: the state atoms of its LTS state and the
label of the step taken from it (:class:`Letters` gives both as bit masks).  A
product state is ``(LTS state, automaton state)`` (and, for liveness, a level of the
degeneralised automaton), packed into one ``int`` as ``lts << 32 | rest``.

* :func:`search_safety`: for a property whose violations are finite (the automaton of
  its negation has no release, so every accepted run reaches the empty obligation set,
  which accepts any continuation), breadth-first: the counterexample is a shortest
  *bad prefix*.  A state with no moves continues by :data:`~.space.STUTTER` for ever;
  the search decides that continuation at once (it takes no step of the plan).
* :func:`search_liveness`: nested depth-first search (Courcoubetis, Vardi, Wolper and
  Yannakakis, in the variant of Schwoon and Esparza 2005 that also stops when a cycle
  closes on the first search's stack) for an accepting cycle: the counterexample is a
  lasso, a prefix and a cycle.

Both report ``holds=None`` (inconclusive) when they met a frontier state and found no
violation; a violation found is a violation whatever the frontier.

Examples
--------
>>> from robotschemas.semantics.lts import LTS, OK
>>> from .buchi import Automaton
>>> from .ltl import Core
>>> from .parse import parse_ltl
>>> from .space import explicit
>>> lts = LTS.from_edges(3, [(0, "a?1", 1), (1, "b!1", 2)], status=[0, 0, OK])
>>> core = Core()
>>> phi = core.translate(parse_ltl("never b!1"))
>>> r = search_safety(explicit(lts), Automaton(core, core.neg(phi)), Letters(core))
>>> r.holds, [lts.labels[a] for _, a, _ in r.counterexample.prefix]
(False, ['a?1', 'b!1'])
"""

from __future__ import annotations

from collections import deque
from collections.abc import Callable
from dataclasses import dataclass, field

from ..semantics.lts import ABORT, OK, RUNNING
from .buchi import Automaton
from .ltl import Core
from .space import STUTTER, Moves, Space

__all__ = ["Lasso", "Letters", "SearchResult", "Step", "search_liveness", "search_safety"]

Step = tuple[int, int, int]  # (LTS source, label id or STUTTER, LTS target)
SHIFT = 32
LOW = (1 << SHIFT) - 1


@dataclass
class Lasso:
    """A run: ``prefix`` then, for a lasso, ``cycle`` repeated for ever (it starts and
    ends in the state that the prefix reaches); ``kind`` is ``finite`` or ``lasso``."""

    kind: str
    prefix: list[Step]
    cycle: list[Step] = field(default_factory=list)


@dataclass
class SearchResult:
    holds: bool | None
    complete: bool
    states: int  # product states visited
    counterexample: Lasso | None = None


class Letters:
    """The atoms of ``core`` as bit masks: :meth:`state_bits` of an LTS state and
    :meth:`label_bits` of a label (0 for :data:`~.space.STUTTER`)."""

    def __init__(self, core: Core) -> None:
        self.state_masks: dict[str, int] = {}
        self.label_atoms: list[tuple[int, str, str]] = []
        for i, (kind, text) in enumerate(core.atoms):
            if kind == "state":
                self.state_masks[text] = self.state_masks.get(text, 0) | 1 << i
            else:
                self.label_atoms.append((1 << i, kind, text))
        self.stuck_mask = self.state_masks.get("@stuck", 0)
        self._by_status = {
            RUNNING: 0,
            OK: self.state_masks.get("@ok", 0) | self.state_masks.get("@end", 0),
            ABORT: self.state_masks.get("@abort", 0) | self.state_masks.get("@end", 0),
        }
        self._labels: dict[str, int] = {}

    def label_bits(self, text: str) -> int:
        found = self._labels.get(text)
        if found is None:
            found = 0
            for bit, kind, want in self.label_atoms:
                if (kind == "label" and text == want) or (kind == "prefix" and
                                                          text.startswith(want)) or (
                        kind == "word" and (want == "any" or want == text)):
                    found |= bit
            self._labels[text] = found
        return found

    def state_bits(self, space: Space, s: int, moves: Moves) -> int:
        bits = self._by_status[space.statuses[s]]
        if self.stuck_mask and space.stuck(s, moves):
            bits |= self.stuck_mask
        return bits


class _Product:
    """Successors of product states (shared by both searches).

    ``rest`` (the low bits of a key) is ``q * width + level``; its transitions are
    kept as ``(pos, neg, rest of the target)`` triples, the label bits of the plan's
    labels in a list indexed like ``space.labels``.
    """

    def __init__(self, space: Space, aut: Automaton, letters: Letters, levels: bool) -> None:
        self.space = space
        self.aut = aut
        self.letters = letters
        self.k = aut.levels if levels else 0
        self.width = self.k + 1 if levels else 1
        self.frontier = False
        self.label_bits: list[int] = []
        self.uses_state = bool(letters.state_masks)
        self._out: dict[int, tuple[tuple[int, int, int], ...]] = {}

    def sync_labels(self) -> list[int]:
        """The label bits, for every label found so far."""
        lb = self.label_bits
        labels = self.space.labels
        while len(lb) < len(labels):
            lb.append(self.letters.label_bits(labels[len(lb)]))
        return lb

    def transitions(self, rest: int) -> tuple[tuple[int, int, int], ...]:
        found = self._out.get(rest)
        if found is None:
            q, lvl = divmod(rest, self.width)
            k, width = self.k, self.width
            nl = self.aut.next_level
            found = self._out[rest] = tuple(
                (c.pos, c.neg, c.target * width + (nl(lvl, c.marks) if k else 0))
                for c in self.aut.covers(q))
        return found

    def post(self, key: int) -> list[tuple[int, int]] | None:
        """``(successor key, label id)`` pairs, or None on the frontier."""
        s = key >> SHIFT
        space = self.space
        moves = space.moves(s)
        if moves is None:
            self.frontier = True
            return None
        sbits = self.letters.state_bits(space, s, moves) if self.uses_state else 0
        lb = self.sync_labels()
        out: list[tuple[int, int]] = []
        push = out.append
        trans = self.transitions(key & LOW)
        if not moves:
            for pos, neg, low in trans:
                if sbits & pos == pos and not sbits & neg:
                    push((key & ~LOW | low, STUTTER))
            return out
        for a, t in moves:
            v = sbits | lb[a]
            base = t << SHIFT
            for pos, neg, low in trans:
                if v & pos == pos and not v & neg:
                    push((base | low, a))
        return out


def _steps(keys: list[int], labels: list[int]) -> list[Step]:
    """The steps between consecutive product keys (``labels[i]`` reaches ``keys[i]``)."""
    return [(keys[i - 1] >> SHIFT, labels[i], keys[i] >> SHIFT) for i in range(1, len(keys))]


def search_safety(space: Space, aut: Automaton, letters: Letters) -> SearchResult:
    """Breadth-first search for a shortest bad prefix (module doc)."""
    prod = _Product(space, aut, letters, levels=False)
    empty = aut.empty
    start = aut.initial
    if start == empty:  # the property is false: any run violates it at once
        return SearchResult(False, True, 1, Lasso("finite", []))
    parent: dict[int, tuple[int, int]] = {start: (-1, -1)}
    queue = deque([start])
    stutter_cache: dict[tuple[int, int], bool] = {}

    def path(key: int, last: tuple[int, int] | None) -> Lasso:
        keys, labels = [], []
        k = key
        while k != -1:
            prev, a = parent[k]
            keys.append(k)
            labels.append(a)
            k = prev
        keys.reverse()
        labels.reverse()
        steps = _steps(keys, labels)
        if last is not None:
            steps.append((key >> SHIFT, last[1], last[0] >> SHIFT))
        return Lasso("finite", steps)

    moves_of = space.moves
    transitions = prod.transitions
    uses_state = prod.uses_state
    lb = prod.sync_labels()
    append = queue.append
    popleft = queue.popleft
    while queue:
        key = popleft()
        s = key >> SHIFT
        moves = moves_of(s)
        if moves is None:
            prod.frontier = True
            continue
        if not moves:  # the run stays here: decide its continuation at once
            bits = letters.state_bits(space, s, moves)
            q = key & LOW
            found = stutter_cache.get((q, bits))
            if found is None:
                found = stutter_cache[(q, bits)] = _stutter_reaches(aut, q, bits)
            if found:
                return SearchResult(False, not prod.frontier, len(parent), path(key, None))
            continue
        if len(lb) < len(space.labels):
            lb = prod.sync_labels()
        sbits = letters.state_bits(space, s, moves) if uses_state else 0
        trans = transitions(key & LOW)
        for a, t in moves:
            v = sbits | lb[a]
            base = t << SHIFT
            for pos, neg, low in trans:
                if v & pos == pos and not v & neg:
                    if low == empty:
                        return SearchResult(False, not prod.frontier, len(parent),
                                            path(key, (base | low, a)))
                    nk = base | low
                    if nk not in parent:
                        parent[nk] = (key, a)
                        append(nk)
    done = not prod.frontier
    return SearchResult(True if done else None, done, len(parent))


def _stutter_reaches(aut: Automaton, q: int, bits: int) -> bool:
    """Whether the automaton, reading the letter ``bits`` for ever from ``q``, reaches
    its empty obligation set (accepts every continuation)."""
    seen = {q}
    todo = [q]
    while todo:
        p = todo.pop()
        if p == aut.empty:
            return True
        for c in aut.covers(p):
            if bits & c.pos == c.pos and not bits & c.neg and c.target not in seen:
                seen.add(c.target)
                todo.append(c.target)
    return False


CYAN, BLUE, RED = 1, 2, 3


def search_liveness(space: Space, aut: Automaton, letters: Letters) -> SearchResult:
    """Nested depth-first search for an accepting lasso (module doc)."""
    prod = _Product(space, aut, letters, levels=True)
    k = prod.k
    width = prod.width
    post = prod.post

    def accepting(key: int) -> bool:
        return (key & LOW) % width == k

    init = aut.initial * width
    color: dict[int, int] = {init: CYAN}
    # blue stack: [key, successors, next index, label that reached it]
    blue: list[list[object]] = [[init, post(init), 0, -1]]
    where: dict[int, int] = {init: 0}  # cyan key -> its index on the blue stack

    def lasso(j: int, tail_keys: list[int], tail_labels: list[int]) -> Lasso:
        keys = [int(f[0]) for f in blue]  # type: ignore[call-overload]
        labels = [int(f[3]) for f in blue]  # type: ignore[call-overload]
        prefix = _steps(keys[:j + 1], labels[:j + 1])
        cyc_keys = keys[j:] + tail_keys
        cyc_labels = labels[j:] + tail_labels
        return Lasso("lasso", prefix, _steps(cyc_keys, cyc_labels))

    while blue:
        frame = blue[-1]
        key = int(frame[0])  # type: ignore[call-overload]
        succs = frame[1]
        i = int(frame[2])  # type: ignore[call-overload]
        if isinstance(succs, list) and i < len(succs):
            frame[2] = i + 1
            nk, a = succs[i]
            c = color.get(nk)
            if c == CYAN and (accepting(key) or accepting(nk)):
                return SearchResult(False, not prod.frontier, len(color),
                                    lasso(where[nk], [nk], [a]))
            if c is None:
                color[nk] = CYAN
                where[nk] = len(blue)
                blue.append([nk, post(nk), 0, a])
            continue
        if accepting(key):
            found = _red(key, post, color)
            if found is not None:
                r_keys, r_labels = found
                return SearchResult(False, not prod.frontier, len(color),
                                    lasso(where[r_keys[-1]], r_keys[1:], r_labels[1:]))
            color[key] = RED
        else:
            color[key] = BLUE
        blue.pop()
        del where[key]
    done = not prod.frontier
    return SearchResult(True if done else None, done, len(color))


Post = Callable[[int], "list[tuple[int, int]] | None"]


def _red(seed: int, post: Post, color: dict[int, int]) -> tuple[list[int], list[int]] | None:
    """The second search: from ``seed`` through blue states to a cyan one (the keys
    and labels of the path, the cyan key last), or None (and the states turn red)."""
    stack: list[list[object]] = [[seed, post(seed), 0, -1]]
    while stack:
        frame = stack[-1]
        succs = frame[1]
        i = int(frame[2])  # type: ignore[call-overload]
        if isinstance(succs, list) and i < len(succs):
            frame[2] = i + 1
            nk, a = succs[i]
            c = color.get(nk)
            if c == CYAN:
                keys = [int(f[0]) for f in stack] + [nk]  # type: ignore[call-overload]
                labels = [int(f[3]) for f in stack] + [a]  # type: ignore[call-overload]
                return keys, labels
            if c == BLUE:
                color[nk] = RED
                stack.append([nk, post(nk), 0, a])
            continue
        stack.pop()
    return None
