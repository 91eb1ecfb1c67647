"""The kernel's vocabulary: slots, processes, the context a process inherits from its
composite, EXISTS scopes, and what processes may ask of the kernel.

A *process* (:class:`Proc`) is one activation of a lowered term: a schema instance, a
primitive or an operator.  Processes are small state machines driven by the kernel;
they never block a thread.  Starting, ending and killing take no step (the rule book,
``semantics/rules.py``): they are plain method calls that run to completion before the
kernel takes the next step, so a process killed "at once" can never take a step after
its killer ended.

Invariants
    * ``status`` goes from RUNNING to OK, ABORT or KILLED exactly once; ``binds`` is
      final then.
    * a process whose ``starting`` flag is set reports an immediate end through its
      ``status`` (its spawner looks); otherwise it posts its end to the kernel, which
      hands it to ``parent.children_ended`` during settlement.
    * ``parent.children_ended`` is never called for a killed process: its killer has
      already accounted for it.
    * ``depth`` is one more than ``parent.depth``; a process that takes over its
      parent's place (a tail handover) has its depth, and its descendants', lowered
      with it (:func:`shift_depth`), so that the settle order stays structural.

Examples
--------
>>> s = Slot("a")
>>> s.value is EMPTY, repr(EMPTY)
(True, '#')
"""

from __future__ import annotations

import asyncio
import random
from collections.abc import Coroutine, Iterator
from contextlib import AbstractContextManager
from typing import Any, Protocol

from ..expressions import Value
from ..semantics.rules import ABORT, KILLED, OK, RUNNING, STATUS_TEXT

__all__ = [
    "ABORT",
    "EMPTY",
    "KILLED",
    "OK",
    "RUNNING",
    "STATUS_TEXT",
    "ClockServices",
    "Ctx",
    "EnvironmentServices",
    "KernelServices",
    "Proc",
    "Slot",
    "TickEffect",
    "Watcher",
    "XScope",
    "merge",
    "shift_depth",
]

Binds = dict[str, Value]


class _Empty:
    __slots__ = ()

    def __repr__(self) -> str:
        return "#"


#: the content of an empty slot (the paper's ``#``)
EMPTY: Any = _Empty()


class Watcher:
    """Something the kernel can poke: its ``step`` re-checks a condition and, when it
    holds, takes one step.  ``queued`` is true while it waits in the kernel's queue."""

    __slots__ = ("queued",)

    def __init__(self) -> None:
        self.queued = False

    def step(self) -> None:
        raise NotImplementedError


class Slot:
    """A port's one-value buffer (Definition 2).

    ``readers`` are poked when the slot becomes full, ``writers`` when it becomes
    empty.  Changing a slot is done through the kernel's ``put``, ``take`` and
    ``transfer``, which poke them.
    """

    __slots__ = ("name", "readers", "value", "writers")

    def __init__(self, name: str) -> None:
        self.name = name
        self.value: Any = EMPTY
        self.readers: list[Watcher] = []
        self.writers: list[Watcher] = []

    def __repr__(self) -> str:
        return f"Slot({self.name}={self.value!r})"


class TickEffect(Protocol):
    def on_tick(self, k: int) -> None: ...


class ClockServices(Protocol):
    """What processes ask of the kernel's clock (``_clock.Clock``)."""

    last_tick: int
    virtual: bool
    scale: float

    def at_tick(self, k: int, effect: TickEffect) -> None: ...

    def cancel_tick(self, k: int, effect: TickEffect) -> None: ...

    def now(self) -> float: ...

    def raw(self) -> float: ...

    def to_loop(self, units: float) -> float: ...


class KernelServices(Protocol):
    """What processes may ask of the kernel (``_kernel.Kernel``), named here so that
    the processes need not import the kernel that drives them."""

    #: processes that ended (by themselves) in the step being settled
    pending: list[Proc]
    #: Definition 7 scopes to normalise, scopes whose holder counts the step changed,
    #: and scopes whose ending waits for their normalisation
    dirty: list[Any]
    touched: list[Any]
    deferred: list[Any]
    #: steps taken so far (slot operations, transfers, ticks, environment moves)
    steps: int
    #: recursive starts nested in one another since the last step (the zero-time limit)
    zdepth: int
    finished: bool
    base_env: dict[str, Value]
    loop: asyncio.AbstractEventLoop
    world: Any
    rng: random.Random
    realtime: bool

    @property
    def clock(self) -> ClockServices: ...

    def now(self) -> float: ...

    def poke(self, w: Watcher) -> None: ...

    def poke_all(self, ws: list[Any]) -> None: ...

    def take(self, slot: Slot, proc: Proc, port: str) -> Any: ...

    def put(self, slot: Slot, v: Any, proc: Proc, port: str) -> None: ...

    def transfer(self, tr: Any, v: Any) -> None: ...

    def after_step(self) -> None: ...

    def settle_inside(self, root: Proc) -> None: ...

    def record_create(self, proc: Proc, name: str, label: Any, site: int,
                      args: Any = None) -> None: ...

    def record_end_id(self, pid: int, status: int, cause: str, binds: Any) -> None: ...

    def record_error(self, proc: Proc | None, message: str, tb: str | None = None
                     ) -> None: ...

    def record_note(self, proc: Proc | None, message: str) -> None: ...

    def killing(self, proc: Proc, op: str) -> AbstractContextManager[None]: ...

    def choose(self, options: list[Any]) -> Any: ...

    def ran_ticks(self) -> int: ...

    def spawn_task(self, coro: Coroutine[Any, Any, None], name: str,
                   label: str | None = None) -> asyncio.Task[None]: ...


class EnvironmentServices(KernelServices, Protocol):
    """What the run's environment contexts ask of the kernel beyond the processes'."""

    top: dict[str, Slot]
    outputs: list[tuple[str, Value, float]]
    plan: Any  # the plan run: its ``ins`` and ``outs``

    def env_input(self, slot: Slot, port: str, v: Value) -> None: ...


class XScope:
    """The SIs alive in one EXISTS scope, by schema name, and who waits for them."""

    __slots__ = ("alive", "k", "waiters")

    def __init__(self, k: KernelServices) -> None:
        self.k = k
        self.alive: dict[str, list[Proc]] = {}
        self.waiters: dict[str, list[Proc]] = {}

    def add(self, name: str, p: Proc) -> None:
        self.alive.setdefault(name, []).append(p)
        for w in self.waiters.get(name, ()):
            self.k.poke(w)

    def remove(self, name: str, p: Proc) -> None:
        procs = self.alive.get(name)
        if procs is not None and p in procs:
            procs.remove(p)

    def first(self, name: str) -> Proc | None:
        procs = self.alive.get(name)
        return procs[0] if procs else None


class Ctx:
    """What a process inherits from its composite; shared by siblings, replaced only
    where something changes (an assemblage hides, a scope shares, an instance owns)."""

    __slots__ = ("hidden", "k", "owner", "shares", "xs")

    def __init__(self, k: KernelServices, hidden: bool, xs: XScope, shares: dict[int, Any],
                 owner: int | None) -> None:
        self.k = k
        self.hidden = hidden  # inside an assemblage: transfers are tau
        self.xs = xs  # the EXISTS scope (innermost assemblage or the top level)
        self.shares = shares  # Definition 7: scope id -> (scope process, component)
        self.owner = owner  # id of the nearest enclosing schema instance (for the trace)

    def with_owner(self, owner: int) -> Ctx:
        return Ctx(self.k, self.hidden, self.xs, self.shares, owner)


class Proc(Watcher):
    """One activation of a lowered term (see the module doc for the invariants)."""

    __slots__ = (
        "binds",
        "bp",
        "cx",
        "depth",
        "env",
        "id",
        "parent",
        "ports",
        "stand_in",
        "starting",
        "status",
    )

    def __init__(self, bp: Any, parent: Any, ports: dict[str, Slot], env: dict[str, Value],
                 cx: Ctx) -> None:
        self.queued = False
        self.bp = bp
        self.parent = parent
        self.depth: int = parent.depth + 1
        self.ports = ports
        self.env = env
        self.cx = cx
        self.status = RUNNING
        self.binds: Binds = {}
        self.starting = True
        self.id = 0  # > 0 for processes recorded in the trace (instances, primitives)
        #: the process that took this one's place while it was starting (a handover)
        self.stand_in: Proc | None = None

    # ---------------------------------------------------------------- protocol
    def start(self) -> None:
        """Begin; may end at once (then ``status`` is set)."""

    def step(self) -> None:
        """Poked by the kernel: take a step if one is enabled."""

    def children_ended(self, children: list[Proc]) -> None:
        """Some children ended by themselves in the step being settled."""

    def child_ended(self, child: Proc) -> None:
        """One child ended by itself (the common case of :meth:`children_ended`)."""
        self.children_ended([child])

    def replace_child(self, old: Proc, new: Proc) -> None:
        """``new`` takes the place of child ``old`` (a tail handover inside ``old``)."""
        raise TypeError(f"{type(self).__name__} has no child to replace")

    def children(self) -> Iterator[Proc]:
        """The running parts directly inside (for walks over the tree)."""
        return iter(())

    def current_binds(self) -> Binds:
        """The bindings set so far (what a kill keeps)."""
        return dict(self.binds)

    def waits(self, out: list[tuple[Proc, str]]) -> None:
        """Describe what this process (and everything inside) waits for."""

    # ------------------------------------------------------------------ ending
    def end(self, status: int, binds: Binds, cause: str = "self") -> None:
        """End by itself (or by an error): record, release, tell the parent."""
        if self.status != RUNNING:
            return
        self.status = status
        self.binds = binds
        self.release()
        k = self.cx.k
        if self.id:
            k.record_end_id(self.id, status, cause, binds or None)
        if not self.starting:
            k.pending.append(self)

    def kill(self, cause: str = "killed") -> None:
        """End abort at once, keeping the bindings set so far."""
        if self.status != RUNNING:
            return
        binds = self.current_binds()
        self.halt_children(cause)
        self.status = ABORT
        self.binds = binds
        self.release()
        if self.id:
            self.cx.k.record_end_id(self.id, ABORT, cause, binds or None)

    def halt_children(self, cause: str) -> None:
        """Kill every running part inside (composites override)."""

    def release(self) -> None:
        """Give back what the process holds: slot watches, timers, registrations."""

    def describe(self) -> str:
        return str(getattr(self.bp, "text", "") or type(self).__name__)


def shift_depth(root: Proc, depth: int) -> None:
    """Give ``root`` the depth ``depth`` and its descendants theirs (iteratively)."""
    delta = depth - root.depth
    if not delta:
        return
    stack = [root]
    while stack:
        p = stack.pop()
        p.depth += delta
        stack.extend(p.children())


def merge(a: Binds, b: Binds) -> Binds:
    """Union of two binding sets; ``b`` wins on a shared name.

    >>> merge({"a": 1}, {"a": 2, "b": 3})
    {'a': 2, 'b': 3}
    """
    if not a:
        return dict(b)
    if not b:
        return dict(a)
    out = dict(a)
    out.update(b)
    return out
