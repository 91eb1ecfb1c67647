"""Taking steps: the queue of poked watchers, slot operations, transfers and the run's
environment (scripted inputs, the eager reader of outputs), mixed into the kernel.

Watchers that may have a step enabled are *poked* into a FIFO queue; draining the queue
lets each re-check its condition and take its step, and every step is settled at once
(``_settle``).  Time advances only when the queue is empty and no asyncio task can run
(``_clock``), so the kernel's timing is the analyser's ``tick`` semantics.
"""

from __future__ import annotations

import asyncio
from collections import deque
from typing import TYPE_CHECKING, Any

from ..expressions import Value
from ._core import EMPTY, Proc, Slot, Watcher
from ._trace import INPUT, OUTPUT, READ, TRANSFER, WRITE

__all__ = ["Feeder", "OutputReader", "Stepping"]


class OutputReader(Watcher):
    """The run's environment reads every top-level output as soon as it is written."""

    __slots__ = ("k", "port", "slot")

    def __init__(self, k: Stepping, slot: Slot, port: str) -> None:
        self.queued = False
        self.k, self.slot, self.port = k, slot, port
        slot.readers.append(self)

    def step(self) -> None:
        slot = self.slot
        v = slot.value
        if v is EMPTY:
            return
        k = self.k
        slot.value = EMPTY
        k.steps += 1
        t = k.now()
        k.trace.extend((OUTPUT, t, self.port, v))
        k.outputs.append((self.port, v, t))
        k.poke_all(slot.writers)
        for env in k.envs:
            env.delivered(self.port, v)


class Feeder(Watcher):
    """Scripted inputs of one top-level port, written when due and the slot is empty."""

    __slots__ = ("due", "k", "port", "slot")

    def __init__(self, k: Stepping, slot: Slot, port: str) -> None:
        self.queued = False
        self.k, self.slot, self.port = k, slot, port
        self.due: deque[Value] = deque()
        slot.writers.append(self)

    def step(self) -> None:
        if self.k.finished or not self.due or self.slot.value is not EMPTY:
            return
        self.k.env_input(self.slot, self.port, self.due.popleft())


class Stepping:
    """The stepping half of the kernel (see the module doc)."""

    jobs: deque[Watcher]
    pending: list[Proc]
    dirty: list[Any]
    trace: list[Any]
    full: bool
    unrecorded: int
    flush_at: int
    outputs: list[tuple[str, Value, float]]
    envs: list[Any]
    steps: int
    steps_mark: int
    max_instant_steps: int
    max_events: int | None
    drain_pending: bool
    finished: bool
    loop: asyncio.AbstractEventLoop
    feeders: dict[str, Feeder]

    if TYPE_CHECKING:  # provided by the kernel or another of its parts
        def now(self) -> float:
            ...

        def settle(self) -> None:
            ...

        def _check_events(self) -> None:
            ...

        def flush_trace(self) -> None:
            ...

        def _finish_run(self, status: str, reason: str = "") -> None:
            ...

    def poke(self, w: Watcher) -> None:
        if not w.queued:
            w.queued = True
            self.jobs.append(w)
            if not self.drain_pending:
                self.drain_pending = True
                self.loop.call_soon(self.drain)

    def poke_all(self, ws: list[Any]) -> None:
        jobs = self.jobs
        for w in ws:
            if not w.queued:
                w.queued = True
                jobs.append(w)
        if jobs and not self.drain_pending:
            self.drain_pending = True
            self.loop.call_soon(self.drain)

    def drain(self) -> None:
        self.drain_pending = False
        jobs = self.jobs
        pending = self.pending
        limit = self.max_instant_steps
        trace = self.trace
        while jobs:
            w = jobs.popleft()
            w.queued = False
            w.step()
            if pending or self.dirty:
                self.settle()
            elif self.max_events is not None:
                self._check_events()
            if self.finished:
                jobs.clear()
                return
            if self.steps - self.steps_mark > limit:
                self._overrun()
            if len(trace) > self.flush_at:
                self.flush_trace()

    def after_step(self) -> None:
        """Settle after a step taken outside the queue (by a Python task)."""
        if self.pending or self.dirty:
            self.settle()
        elif self.max_events is not None:
            self._check_events()
        if self.steps - self.steps_mark > self.max_instant_steps:
            self._overrun()
        if len(self.trace) > self.flush_at:
            self.flush_trace()

    def _overrun(self) -> None:
        self.steps_mark = self.steps
        self._finish_run("running", f"livelock: more than {self.max_instant_steps} steps "
                         "without time passing")

    def take(self, slot: Slot, proc: Proc, port: str) -> Any:
        v = slot.value
        slot.value = EMPTY
        self.steps += 1
        if self.full:
            self.trace.extend((READ, self.now(), proc.id, port, v))
        else:
            self.unrecorded += 1
        if slot.writers:
            self.poke_all(slot.writers)
        return v

    def put(self, slot: Slot, v: Any, proc: Proc, port: str) -> None:
        slot.value = v
        self.steps += 1
        if self.full:
            self.trace.extend((WRITE, self.now(), proc.id, port, v))
        else:
            self.unrecorded += 1
        if slot.readers:
            self.poke_all(slot.readers)

    def transfer(self, tr: Any, v: Any) -> None:
        src = tr.src
        src.value = EMPTY
        self.steps += 1
        if self.full:
            self.trace.extend((TRANSFER, self.now(), tr.label, v, tr.visible))
        else:
            self.unrecorded += 1
        for t in tr.targets:
            t.value = v
            if t.readers:
                self.poke_all(t.readers)
        if src.writers:
            self.poke_all(src.writers)

    def env_input(self, slot: Slot, port: str, v: Value) -> None:
        slot.value = v
        self.steps += 1
        self.trace.extend((INPUT, self.now(), port, v))
        if slot.readers:
            self.poke_all(slot.readers)

    def input_due(self, port: str, value: Value) -> None:
        feeder = self.feeders[port]
        feeder.due.append(value)
        self.poke(feeder)
