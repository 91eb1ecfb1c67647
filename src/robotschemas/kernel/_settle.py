"""The settle order: how the kernel hands the consequences of one step to the
processes, so that they react as the analyser's nodes do.

A step (a slot operation, a transfer, an automaton transition, EXISTS finding its
instance, RAN ending, an environment read or write, a tick) can end processes, and
their ends end or restart composites, which can activate shared SIs and kill parts.
None of that takes a step; all of it is *settled* before the next step, in this order:

* **Deepest first, grouped by composite.**  The processes that ended in the step go to
  their composites deepest first, one call per composite with every child of it that
  ended, so a composite sees together every part that ended in the same step (the rule
  book's ``concurrent_end`` decides ``#`` and networks from the parts that ended *in
  this step*).
* **A scope's own ``#`` or network waits for Definition 7.**  A shared SI that a scope
  creates can end other parts later in the same step, when the scope normalises.  When
  the ``#`` or network that owns a sharing scope has parts that ended while that scope
  still has to normalise, it defers its decision (``ScopeProc._settle``); the scope is
  normalised first and then decides with every part that ended in the step.
  Normalisations and deferred decisions are taken together, deepest first (at equal
  depth the normalisation first), each only when no end deeper than it is pending: a
  decision inside a scope can end a part and start the next one, with new references,
  before the outer scope counts its references.  A ``#`` nested inside a scope's
  component that is not itself a scope decides at once.
* **A start includes settling what happens inside.**  The analyser's start of a term
  includes every zero-time consequence inside it, so a scope normalises as part of its
  own start, and a shared SI is settled as it is created (:meth:`Settling.settle_inside`
  settles only the ends, normalisations and decisions inside one process).
* Holder counts of the scopes the step touched are committed at the end.

A distributed run settles a tick across nodes deepest first: it sets :attr:`Settling.floor`
on a node to settle there only what lies at least that deep, and commits the scopes
itself once every node is done (``robotschemas.distributed``).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from ._core import Proc
from ._sharing import Entry

__all__ = ["Settling", "deepest"]


class Settling:
    """The settle order, mixed into the kernel (see the module doc)."""

    pending: list[Proc]
    dirty: list[Any]
    deferred: list[Any]
    touched: list[Any]
    max_events: int | None
    #: distributed runs only: settle only what lies at least this deep, and leave the
    #: scopes' commit to the caller (None: settle everything)
    floor: int | None = None

    if TYPE_CHECKING:  # provided by the kernel or another of its parts
        def _check_events(self) -> None:
            ...

    def settle(self) -> None:
        """Hand every process that ended in this step to its composite (deepest first,
        grouped), normalise the Definition 7 scopes the step touched, and take the
        decisions of the scopes that waited for them."""
        pending = self.pending
        dirty = self.dirty
        deferred = self.deferred
        floor = self.floor
        while pending or dirty or deferred:
            if floor is not None and deepest(self) < floor:
                break
            if dirty or deferred:
                w = _ready(dirty, deferred, pending)
                if w is not None:
                    self._run_waiting(w)
                    continue
            if len(pending) == 1:
                p = pending.pop()
                p.parent.child_ended(p)
                continue
            self._deliver_deepest(pending)
        if self.touched and floor is None:
            for scope in self.touched:
                scope.commit()
            self.touched.clear()
        if self.max_events is not None:
            self._check_events()

    def settle_inside(self, root: Proc) -> None:
        """Settle, now, only what happened inside ``root`` as it started: the ends, the
        normalisations and the deferred decisions of its descendants (and its own)."""
        while True:
            ps = [p for p in self.pending if _within(p, root)]
            ds = [d for d in self.dirty if _within(d, root)]
            fs = [d for d in self.deferred if _within(d, root)]
            if not (ps or ds or fs):
                return
            if ds or fs:
                w = _ready(ds, fs, ps)
                if w is not None:
                    self._run_waiting(w)
                    continue
            self._deliver_deepest(ps)

    def _run_waiting(self, w: Any) -> None:
        """Normalise scope ``w`` if it is dirty, else take its deferred decision."""
        if w.dirty:
            self.dirty.remove(w)
            w.normalise()
        else:
            self.deferred.remove(w)
            w.resettle()

    def _deliver_deepest(self, ends: list[Proc]) -> None:
        """Hand the deepest of ``ends`` (all pending) to their composites, one call per
        composite with all of its children that ended."""
        deepest = max(p.depth for p in ends)
        group = [p for p in ends if p.depth == deepest]
        ids = {id(p) for p in group}
        self.pending[:] = [p for p in self.pending if id(p) not in ids]
        parents: dict[int, tuple[Any, list[Proc]]] = {}
        for p in group:
            entry = parents.get(id(p.parent))
            if entry is None:
                parents[id(p.parent)] = (p.parent, [p])
            else:
                entry[1].append(p)
        for parent, children in parents.values():
            parent.children_ended(children)


def deepest(k: Settling) -> int:
    """The depth of the deepest end, normalisation or decision waiting (-1: none)."""
    return max((p.depth for p in (*k.pending, *k.dirty, *k.deferred)), default=-1)


def _ready(dirty: list[Any], deferred: list[Any], pending: list[Proc]) -> Any:
    """The deepest scope that must normalise (``dirty``) or decide how it ends
    (``deferred``), if no pending end lies deeper (else None).  At equal depth
    normalising comes first (a scope's decision waits for its own normalisation)."""
    w: Any = max(dirty, key=_depth) if dirty else None
    if deferred:
        d = max(deferred, key=_depth)
        if w is None or d.depth > w.depth:
            w = d
    if w is None:
        return None
    if not pending or w.depth >= max(p.depth for p in pending):
        return w
    return None


def _within(p: Any, root: Proc) -> bool:
    """Whether process ``p`` is ``root`` or lies inside it (a shared SI lies inside
    the scope that holds it)."""
    while True:
        if p is root:
            return True
        if isinstance(p, Proc):
            p = p.parent
        elif isinstance(p, Entry):
            p = p.scope
        else:
            return False


def _depth(p: Any) -> int:
    return int(p.depth)
