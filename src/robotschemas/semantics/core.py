"""Shared vocabulary of the on-the-fly semantics: states, steps, bindings, context.

A *process state* is a tuple whose first element is the compiled :class:`Node` that
interprets it (so ``state[0].steps(state, view, ctx)`` dispatches), or an *ended*
state ``(ENDED, status, bindings)``.  States are immutable and hashable: the explorer
interns them.

A *view* maps the names of a node's interface ports to the values in their slots
(a name is absent when its slot is empty).  A *step* is ``(label, new_state, effects,
urgent)``: ``effects`` lists ``(port, value)`` slot changes on the node's interface
(``None`` empties a slot), ``urgent`` is LAZY (0) or URGENT (1: blocks ``tick``,
SPEC section 4, maximal progress).

Examples
--------
>>> s = ended(OK, {"v": 1})
>>> is_ended(s), s[1] == OK, dict(s[2])
(True, True, {'v': 1})
>>> merge_binds((("a", 1),), (("a", 2), ("b", 3)))
(('a', 2), ('b', 3))
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from typing import Any

from ..errors import RSRuntimeError, Span
from ..expressions import Value
from .rules import ABORT, KILLED, OK, RUNNING

__all__ = [
    "ABORT",
    "ENDED",
    "KILLED",
    "LAZY",
    "OK",
    "RUNNING",
    "URGENT",
    "Binds",
    "Ctx",
    "Node",
    "State",
    "Step",
    "View",
    "collect",
    "ended",
    "is_ended",
    "merge_binds",
    "project",
    "refresh",
]

State = tuple[Any, ...]
Binds = tuple[tuple[str, Value], ...]
View = Mapping[str, Value]
Step = tuple[str, State, tuple[tuple[str, Value | None], ...], int]

#: urgency of a step: LAZY steps never block time; URGENT steps block ``tick``
#: (maximal progress, SPEC section 4)
LAZY, URGENT = 0, 1

TAU = "tau"


class _Ended:
    __slots__ = ()

    def __repr__(self) -> str:
        return "ENDED"


#: first element of every ended state
ENDED = _Ended()


def ended(status: int, binds: Mapping[str, Value] | Binds = ()) -> State:
    """An ended state with ``status`` (OK or ABORT) and sorted bindings."""
    items = binds.items() if isinstance(binds, Mapping) else binds
    return (ENDED, status, tuple(sorted(items)))


def is_ended(state: State) -> bool:
    return state[0] is ENDED


def merge_binds(a: Binds, b: Binds) -> Binds:
    """Union of two binding sets; ``b`` wins on a shared name."""
    if not a:
        return b
    if not b:
        return a
    d = dict(a)
    d.update(b)
    return tuple(sorted(d.items()))


def project(binds: Binds | Iterable[tuple[str, Value]], names: frozenset[str]) -> Binds:
    """Keep only the bindings whose name is in ``names``."""
    return tuple(sorted((k, v) for k, v in binds if k in names))


@dataclass
class Ctx:
    """What every node may consult while it computes steps.

    ``problems`` collects run-time errors met during exploration (an expression that
    fails ends its process with abort, SPEC section 4); ``alive`` is the stack of
    EXISTS scopes (sets of schema names alive in the innermost assemblage).
    """

    timed: bool = True
    problems: dict[str, Span] = field(default_factory=dict)
    alive: list[frozenset[str]] = field(default_factory=list)
    shared: list[Any] = field(default_factory=list)  # stack of Definition 7 tables
    #: recursive starts nested in one another since the last step (the zero-time limit,
    #: ``rules.MAX_ZERO_TIME_STARTS``)
    depth: int = 0
    #: the Definition 7 scope whose references are being resolved (None: any scope's)
    resolving: int | None = None
    #: references resolved so far (a resolution can leave a state equal to what it was:
    #: an activation that ends and starts again; this tells that it happened)
    resolutions: int = 0

    def problem(self, err: RSRuntimeError) -> None:
        if len(self.problems) < 100:
            self.problems.setdefault(err.message, err.span)


class Node:
    """A compiled term: it starts, steps, lets time pass and can be killed.

    Subclasses fill ``ins``/``outs`` (the interface) and implement the methods.
    Invariant: every state a node returns is either ended or has ``state[0] is self``
    (or is the state of a node it hands over to, such as the second half of ``;``).
    """

    ins: tuple[str, ...] = ()
    outs: tuple[str, ...] = ()
    #: binding names the context may read from this node's outcome
    needed: frozenset[str] = frozenset()
    schema_name: str | None = None  # set on nodes that are one SI of a named schema
    #: whether states of this node may hold references to shared SIs of an enclosing
    #: scope, or are a scope (Definition 7): only then do :meth:`refresh` and
    #: :meth:`collect_refs` look inside (fixed at construction)
    has_refs: bool = False

    def start(self, env: Mapping[str, Value], ctx: Ctx) -> list[State]:
        """The states the process can be in when created (several only when an abstract
        schema picks its result values)."""
        raise NotImplementedError

    def steps(self, st: State, view: View, ctx: Ctx) -> list[Step]:
        return []

    def tick(self, st: State, ctx: Ctx) -> list[State]:
        """States after one time unit (called only when no urgent step is enabled)."""
        return [st]

    def kill(self, st: State, ctx: Ctx) -> Binds:
        """Stop the process now; return the bindings it had set (SPEC: kept on kill)."""
        return ()

    def describe(self, st: State) -> str:
        return type(self).__name__

    def live(self, st: State) -> int:
        """Number of running schema instances inside (for the live-instance bound)."""
        return 1

    def alive_schemas(self, st: State, out: set[str]) -> None:
        """Add the names of the schemas with an SI alive in this state (EXISTS)."""
        if self.schema_name is not None:
            out.add(self.schema_name)

    # ------------------------------------------------- Definition 7 protocol
    def refresh(self, st: State, ctx: Ctx) -> list[State]:
        """Re-examine ``st`` after shared SIs changed: references to SIs that have ended
        end with their outcome (see ``sharing.SharedRef``).  Only called when
        :attr:`has_refs`."""
        return [st]

    def collect_refs(self, st: State, out: dict[Any, int]) -> None:
        """Count the live references to shared SIs inside ``st`` into ``out`` (key ->
        count).  Only called when :attr:`has_refs`."""


def refresh(st: State, ctx: Ctx) -> list[State]:
    """``st`` re-examined after shared SIs changed (unchanged unless it holds
    references)."""
    if st[0] is ENDED or not st[0].has_refs:
        return [st]
    return st[0].refresh(st, ctx)  # type: ignore[no-any-return]


def collect(st: State, out: dict[Any, int]) -> None:
    """Count the live references to shared SIs inside ``st``."""
    if st[0] is not ENDED and st[0].has_refs:
        st[0].collect_refs(st, out)
