"""The rule book: what every operator *means*, as pure functions both engines call.

The analyser (``semantics/``) and the kernel (``kernel/``) represent a running plan
differently (immutable states explored on the fly, mutable processes run for real),
but neither decides on its own how an operator ends, goes round, or shares: they ask
this module.  Each rule is stated once, over statuses and indices, with no engine data.

* statuses: :data:`RUNNING`, :data:`OK`, :data:`ABORT` and :data:`KILLED` (an abort caused
  by a kill from another context, Definition 7), and their names;
* sequences (``;``, ``:``) and the recurring operators (``:;``, ``::``) after a part
  ends: :func:`after_first`, :func:`passes_bindings`;
* concurrent compositions (networks, assemblages, ``##``, ``#``) given which parts ended,
  and which of them in this step: :func:`concurrent_end`;
* the zero-time limit: :data:`MAX_ZERO_TIME_STARTS`, :class:`ZeroTimeLoop`;
* one round of the Definition 7 normalisation of a sharing scope: :func:`share_round`.

Examples
--------
>>> concurrent_end("#", [OK, ABORT], ended_now=[0, 1])  # both ended in one step
2
>>> concurrent_end("net", [OK, RUNNING], ended_now=[0]) is None
True
>>> after_first(":", ABORT), after_first(";", ABORT)
(2, None)
"""

from __future__ import annotations

from collections.abc import Hashable, Iterable, Mapping, Sequence
from dataclasses import dataclass
from typing import Generic, TypeVar

from ..errors import RSRuntimeError

__all__ = [
    "ABORT",
    "KILLED",
    "MAX_SHARE_RESOLVES",
    "MAX_ZERO_TIME_STARTS",
    "OK",
    "RUNNING",
    "STATUS_TEXT",
    "Holder",
    "Round",
    "SharedSI",
    "ZeroTimeLoop",
    "after_first",
    "concurrent_end",
    "is_abort",
    "passes_bindings",
    "share_round",
]

#: a process that has not ended
RUNNING = 0
#: ended with success
OK = 1
#: ended with failure (or killed)
ABORT = 2
#: an abort caused by a kill from another context (a shared SI killed for every
#: context, Definition 7).  It counts as ABORT everywhere except where a ``#`` asks which
#: parts ended "of their own accord", and in what a composite ended only by such a kill
#: reports; outside the composites it is written ``abort``.
KILLED = 3
#: how each status is written in results and traces
STATUS_TEXT = ("running", "ok", "abort", "abort")


def is_abort(status: int) -> bool:
    """Whether ``status`` is an abort (ABORT or KILLED)."""
    return status in (ABORT, KILLED)


# ---------------------------------------------------------------- sequences
def after_first(op: str, status: int) -> int | None:
    """What ``P op Q`` does when P has ended with ``status``: None starts Q; a status
    ends the whole with it.  ``P ; Q`` starts Q whatever P's status; ``P : Q`` (and the
    first part of ``::`` and ``:;``) starts Q only after success, and otherwise ends
    with P's status (ABORT, or KILLED, which the whole inherits)."""
    if op == ";" or status == OK:
        return None
    return status


def passes_bindings(op: str) -> bool:
    """Whether Q sees the bindings P made (``P<v> : Q_v``); ``;`` passes nothing."""
    return op != ";"


# -------------------------------------------------------------- concurrency
def concurrent_end(kind: str, statuses: Sequence[int], ended_now: Iterable[int]
                   ) -> int | None:
    """How a concurrent composition ends, or None while it goes on.

    ``kind`` is ``"net"`` (a network), ``"asm"`` (an assemblage), ``"##"`` or ``"#"``;
    ``statuses[i]`` is part i's status (RUNNING while it runs); ``ended_now`` lists the
    parts that ended in the step being settled (every part's end is seen in the step it
    happens).

    * ``P ## Q`` ends with P's status when P ends (Q is then killed); if Q ends first P
      goes on alone.
    * ``P # Q`` ends when a part ends: with the status of the parts that ended of their
      own accord in this step, ok iff all of them are ok.  A part ended by a kill from
      another context (KILLED) did not; if only such parts ended, the kill ended the
      whole, which is KILLED too.
    * A network or assemblage ends when every part has ended: ok iff all are ok;
      KILLED if the parts that ended last were all KILLED (that kill ended the whole);
      abort otherwise.  ``P :: Q``, which is ``P : (Q, P :: Q)``, ends by this rule too.
    """
    if kind == "##":
        return statuses[0] if statuses[0] != RUNNING else None
    now = list(ended_now)
    if kind == "#":
        if not now:
            return None
        own = [statuses[i] for i in now if statuses[i] != KILLED]
        if not own:
            return KILLED
        return OK if all(s == OK for s in own) else ABORT
    if any(s == RUNNING for s in statuses):
        return None
    if all(s == OK for s in statuses):
        return OK
    if now and all(statuses[i] == KILLED for i in now):
        return KILLED
    return ABORT


# ----------------------------------------------------------------- zero time
#: how many recursive starts one step may make before the process that makes them is
#: reported as a run-time unguarded recursion (``X[t] = DELAY[t] ; X[t]`` with t = 0,
#: ``NULL :: NULL``).  A *recursive start* is the start of an instance of a definition
#: that can reach itself, or a new round of ``::`` or ``:;``; starts of other
#: definitions (a chain ``A0 = A1``, ..., ``A999 = OUT[x, 1]``) are not counted, as they
#: cannot go on forever.  Both engines count recursive starts nested in one another
#: since the last step (a tick, a slot operation, a transfer, an environment move).
MAX_ZERO_TIME_STARTS = 1000


#: how many times one sharing scope may resolve activations of ended SIs in one step
#: before it is reported as a zero-time loop (shared SIs whose activations restart one
#: another forever: ``(IN[a]<v>, IN[a]<v> :; ABORT)`` once the shared ``IN`` has ended)
#: and ends abort.  Lower than :data:`MAX_ZERO_TIME_STARTS`, so that such a loop is
#: caught by its scope, in both engines, before any one of its parts
MAX_SHARE_RESOLVES = 500


class ZeroTimeLoop(RSRuntimeError):
    """A process restarted itself over and over without any step in between
    (run-time unguarded recursion, e.g. ``X[t] = DELAY[t] ; X[t]`` with t = 0)."""


def zero_time_message(what: str) -> str:
    """The message both engines give when ``what`` passes the zero-time limit (the
    process then ends abort, as a run-time error does)."""
    return (f"{what} restarts itself forever without taking a step (more than "
            f"{MAX_ZERO_TIME_STARTS} recursive starts in one step: unguarded recursion "
            "at run time)")


def share_loop_message() -> str:
    """The message both engines give when a scope passes :data:`MAX_SHARE_RESOLVES`."""
    return (f"shared SIs restart one another forever without taking a step (more than "
            f"{MAX_SHARE_RESOLVES} resolutions of ended shared SIs in one step: "
            "unguarded recursion at run time)")


# ---------------------------------------------------------------- Definition 7
@dataclass(frozen=True)
class SharedSI:
    """What a sharing scope's table knows of one shared SI.

    ``running``: it has not ended.  ``seen``: it has ended and its end has been seen by
    its contexts, so a new activation from the components that created it is a new SI
    (``A ; A`` is two instances).  ``creators``: the components that created it.
    ``holders``: how many contexts held it when the last step was settled.
    """

    running: bool
    seen: bool
    creators: frozenset[int]
    holders: int


@dataclass(frozen=True)
class Holder:
    """The activations of one shared term alive now: how many, and in which
    (flattened) components of the scope they sit (those in a shared SI count as sitting
    in the SI's creators)."""

    count: int
    members: frozenset[int]


K = TypeVar("K", bound=Hashable)


@dataclass(frozen=True)
class Round(Generic[K]):
    """What one round of normalisation does: create one SI (for key ``create``, with
    ``creators``), kill the running SIs ``kill`` for every context, and end the
    activations of the ended SIs ``resolve`` with their outcome."""

    create: K | None = None
    creators: frozenset[int] = frozenset()
    kill: tuple[K, ...] = ()
    resolve: tuple[K, ...] = ()

    @property
    def idle(self) -> bool:
        return self.create is None and not self.kill and not self.resolve


def share_round(table: Mapping[K, SharedSI], holders: Mapping[K, Holder],
                order: Sequence[K]) -> Round[K]:
    """One round of the normalisation of a sharing scope (Definition 7), which takes no
    step and is repeated until it does nothing.

    1. *Create*: the first key in ``order`` whose activations have no SI, or whose SI
       has ended and been seen while every activation sits in a component that created
       it, gets a new SI; all its activations co-create it (so which component is
       written first never matters).  One SI per round: creating it may activate other
       shared terms, which must then count its creators as their holders.
    2. *Kill*: a running SI held by fewer contexts than when the last step was settled
       lost one (a context was killed): it is killed for every context.
    3. *Resolve*: activations of an SI that has ended (or is killed in this round) end
       with its outcome.

    ``order`` lists the keys of ``holders`` in the order creation looks at them (both
    engines sort them the same way).
    """
    for key in order:
        h = holders[key]
        e = table.get(key)
        if e is None or (not e.running and e.seen and h.members <= e.creators):
            return Round(create=key, creators=h.members)
    kill = tuple(k for k, e in table.items()
                 if e.running and holders.get(k, _NONE).count < e.holders)
    resolve = tuple(k for k, e in table.items()
                    if (not e.running or k in kill) and holders.get(k, _NONE).count > 0)
    return Round(kill=kill, resolve=resolve)


_NONE = Holder(0, frozenset())
