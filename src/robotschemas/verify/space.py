"""The LTS a property is checked on, as integer states expanded on demand.

:class:`Space` is what the searches need: an initial state ``0``, the moves of a state
(``(label id, target)`` pairs, computed once and kept), its status, and the bits of
the state atoms.  :func:`on_the_fly` makes one from a compiled plan through the same
successor function that ``rs analyze`` explores (``semantics.explore.successors``);
:func:`explicit` from an :class:`~robotschemas.semantics.lts.LTS` already built.

A state that a bound keeps from being expanded is on the *frontier*: ``moves`` gives
None for it, and every verdict that depends on it is inconclusive.  A state with no
moves at all has *ended* (or is stuck for good, untimed): a run that reaches it stays
there, by the continuation step :data:`STUTTER`, which matches no action atom.

Examples
--------
>>> from robotschemas.semantics.lts import LTS, OK
>>> sp = explicit(LTS.from_edges(2, [(0, "a?1", 1)], status=[0, OK]))
>>> sp.moves(0), sp.moves(1), sp.labels[0], sp.status(1) == OK
(((0, 1),), (), 'a?1', True)
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

from ..semantics.explore import DEEP, RootState, Successors, Unexpandable, root_status
from ..semantics.lts import LTS, RUNNING, TICK

__all__ = ["STUTTER", "Space", "explicit", "on_the_fly"]

#: the label id of the step that continues a run in a state with no moves
STUTTER = -1

Moves = tuple[tuple[int, int], ...]


@dataclass
class Space:
    """States ``0..n-1`` discovered so far; ``moves(s)`` expands ``s`` on first use.

    Invariant: ``len(statuses) == len(roots)`` when the space comes from a plan (then
    ``roots[s]`` is the state of the semantics); ``labels`` grows as moves are found.
    """

    expand: Callable[[int], Moves | None]
    statuses: list[int]
    labels: list[str] = field(default_factory=list)
    roots: list[RootState] = field(default_factory=list)
    ports: tuple[str, ...] = ()
    complete: bool = True
    reason: str | None = None
    _moves: dict[int, Moves | None] = field(default_factory=dict)

    def moves(self, s: int) -> Moves | None:
        """The moves of ``s``, or None when ``s`` is on the frontier."""
        try:
            return self._moves[s]
        except KeyError:
            found = self._moves[s] = self.expand(s)
            return found

    def expanded(self) -> dict[int, Moves | None]:
        """Every state expanded so far, with its moves."""
        return self._moves

    def status(self, s: int) -> int:
        return self.statuses[s]

    @property
    def size(self) -> int:
        return len(self.statuses)

    def stuck(self, s: int, moves: Moves) -> bool:
        """Whether ``s`` is stuck as ``rs analyze`` counts it: running, with no move
        but tick self-loops."""
        if self.statuses[s] != RUNNING:
            return False
        labels = self.labels
        return all(labels[a] == TICK and t == s for a, t in moves)


def on_the_fly(succ: Successors, max_states: int) -> Space:
    """The LTS of ``succ``, discovered as the search asks for moves; at most
    ``max_states`` states (beyond them a state stays on the frontier)."""
    index: dict[RootState, int] = {succ.initial: 0}
    roots: list[RootState] = [succ.initial]
    statuses: list[int] = [root_status(succ.initial)]
    label_ids: dict[str, int] = {}
    space = Space(lambda s: None, statuses, [], roots, succ.ports)
    labels = space.labels
    moves_of = succ.moves

    def expand(s: int) -> Moves | None:
        try:
            return intern(moves_of(roots[s]))
        except Unexpandable as e:
            space.complete = False
            space.reason = e.reason
        except RecursionError:  # in the semantics, or hashing a very deep state
            space.complete = False
            space.reason = DEEP
        return None

    def intern(found: list[tuple[str, RootState]]) -> Moves | None:
        out: list[tuple[int, int]] = []
        fresh: dict[RootState, int] = {}
        for label, target in found:
            t = index.get(target)
            if t is None:
                t = fresh.get(target)
                if t is None:
                    if len(roots) + len(fresh) >= max_states:
                        space.complete = False
                        space.reason = f"the state bound ({max_states} states) was reached"
                        return None
                    t = fresh[target] = len(roots) + len(fresh)
            a = label_ids.get(label)
            if a is None:
                a = label_ids[label] = len(labels)
                labels.append(label)
            out.append((a, t))
        for target in fresh:  # in order of their ids
            index[target] = len(roots)
            roots.append(target)
            statuses.append(root_status(target))
        return tuple(out)

    space.expand = expand
    return space


def explicit(lts: LTS, frontier: frozenset[int] | set[int] = frozenset()) -> Space:
    """A :class:`Space` over an LTS already built (``frontier``: its unexpanded states;
    an incomplete LTS with no frontier given is taken as complete but flagged)."""
    succ = lts.successors()
    space = Space(lambda s: None, [int(x) for x in lts.status], list(lts.labels),
                  complete=lts.complete and not frontier)
    if not space.complete:
        space.reason = "the LTS is incomplete"

    def expand(s: int) -> Moves | None:
        if s in frontier:
            return None
        return tuple(succ[s])

    space.expand = expand
    if lts.initial != 0:
        raise ValueError("explicit spaces start in state 0")
    return space

