"""Kernel clocks: virtual time that jumps when every task waits, and the wall clock.

Both run on an asyncio ``SelectorEventLoop`` whose selector is wrapped by
:class:`_KernelSelector`.  asyncio calls ``select(timeout)`` exactly when it has nothing
ready to run; ``timeout`` is the delay to the next timer (``None``: no timer at all).

* **Virtual time** (:class:`VirtualEventLoop`): ``select`` never sleeps; it moves the
  loop's clock to the next timer (like trio's ``MockClock(autojump_threshold=0)``), so
  time advances only when no task can run: maximal progress (SPEC section 4).  With no
  timer and nothing ready the run can make no further progress (*idle*: stuck).
* **Real time**: ``select`` sleeps as usual; one time unit is ``scale`` seconds.

Ticks.  Time unit boundaries are the analyser's ``tick``: DELAY counts them, automata
take their ``tick`` transitions at them.  What happens at tick k is registered with
:meth:`Clock.at_tick`; the clock runs it in ``select``, before asyncio pops the timers
due at k, so everything the tick does precedes every other event at time k, as in the
semantics where one tick moves every clock at once.  Between two ticks the kernel's
queue is drained (urgent steps first).  :meth:`Clock.now` never reports a time at or
past a tick that has not been processed yet.

A distributed run (``robotschemas.distributed``) hooks in at two points: a virtual-time
clock with a :attr:`Clock.barrier` asks it, when its loop is idle, instead of letting
time jump (time is global: the coordinator moves it when every node is quiescent), and
:attr:`Clock.tick_limit` is the last tick a real-time node has been told of (the ticks
are the coordinator's).

Examples
--------
>>> import asyncio
>>> loop = VirtualEventLoop()
>>> async def nap() -> float:
...     await asyncio.sleep(3600)
...     return asyncio.get_running_loop().time()
>>> loop.run_until_complete(nap())
3600.0
>>> loop.close()
"""

from __future__ import annotations

import asyncio
import heapq
import math
import selectors
from collections.abc import Callable
from typing import Any, Protocol

from ._core import TickEffect

__all__ = ["Barrier", "Clock", "TickEffect", "VirtualEventLoop", "make_loop"]


class _Host(Protocol):
    """What the clock needs from the kernel."""

    jobs: Any

    def run_tick(self, k: int, effects: list[TickEffect]) -> None: ...

    def on_idle(self) -> None: ...

    def on_until(self) -> None: ...


class Barrier(Protocol):
    """What an idle virtual-time loop of a distributed run asks instead of jumping."""

    def idle(self) -> None:
        """Wait until this node may go on (it may have moved the clock)."""
        ...


def _noop() -> None:
    pass


class _KernelSelector(selectors.BaseSelector):
    """Delegates to a real selector; ``select`` is where time advances."""

    def __init__(self) -> None:
        self.real = selectors.DefaultSelector()
        self.clock: Clock | None = None
        self.vloop: VirtualEventLoop | None = None  # set for virtual time
        #: calls running in an executor thread (``asyncio.to_thread``): while one runs,
        #: the run is not idle and virtual time waits for it
        self.in_flight = 0

    def register(self, fileobj: Any, events: int, data: Any = None) -> selectors.SelectorKey:
        return self.real.register(fileobj, events, data)

    def unregister(self, fileobj: Any) -> selectors.SelectorKey:
        return self.real.unregister(fileobj)

    def modify(self, fileobj: Any, events: int, data: Any = None) -> selectors.SelectorKey:
        return self.real.modify(fileobj, events, data)

    def get_key(self, fileobj: Any) -> selectors.SelectorKey:
        return self.real.get_key(fileobj)

    def get_map(self) -> Any:
        return self.real.get_map()

    def close(self) -> None:
        self.real.close()

    def select(self, timeout: float | None = None) -> list[tuple[selectors.SelectorKey, int]]:
        clock = self.clock
        if clock is None or clock.host is None:
            vloop = self.vloop
            if vloop is None or timeout is None:
                return self.real.select(timeout)
            events = self.real.select(0)
            if not events and timeout:  # no kernel: just jump to the next timer
                target = vloop.next_timer()
                vloop.vtime = max(vloop.vtime, target if target is not None
                                  else vloop.vtime + timeout)
            return events
        if clock.virtual:
            events = self.real.select(0)
            if not events and timeout != 0:
                if self.in_flight:  # a thread works for a schema: wait for it
                    events = self.real.select(None)
                elif clock.barrier is not None:  # distributed: time is global
                    clock.barrier.idle()
                    events = self.real.select(0)
                elif timeout is None:
                    clock.host.on_idle()
                else:
                    clock.jump(timeout)
        elif timeout is None and len(self.real.get_map()) <= 1 and not self.in_flight:
            # only the loop's own wake-up pipe: nothing can ever wake us
            events = self.real.select(0)
            if not events:
                clock.host.on_idle()
        else:
            events = self.real.select(timeout)
        clock.process_ticks()
        return events


class _KernelLoop(asyncio.SelectorEventLoop):
    """A selector event loop that counts the calls it runs in executor threads."""

    _kernel_selector: _KernelSelector

    def run_in_executor(  # type: ignore[override]
            self, executor: Any, func: Callable[..., Any], *args: Any) -> asyncio.Future[Any]:
        fut = super().run_in_executor(executor, func, *args)
        sel = self._kernel_selector
        sel.in_flight += 1

        def done(_: Any) -> None:
            sel.in_flight -= 1

        fut.add_done_callback(done)
        return fut

    def ready_count(self) -> int:
        """How many callbacks are ready to run (the loop is not idle while any are)."""
        return len(getattr(self, "_ready", ()))


class VirtualEventLoop(_KernelLoop):
    """An event loop whose ``time()`` is virtual and jumps to the next timer."""

    def __init__(self) -> None:
        selector = _KernelSelector()
        super().__init__(selector)
        self._kernel_selector = selector
        self.vtime = 0.0
        self.clock: Clock | None = None
        selector.vloop = self

    def time(self) -> float:
        return self.vtime

    def next_timer(self) -> float | None:
        """When the earliest pending timer is due (None: no timer)."""
        scheduled = getattr(self, "_scheduled", None)
        if scheduled:
            when: float = scheduled[0].when()
            return when
        return None


def make_loop(virtual: bool) -> tuple[asyncio.AbstractEventLoop, _KernelSelector]:
    """A fresh event loop for one run, and its selector."""
    if virtual:
        vloop = VirtualEventLoop()
        return vloop, vloop._kernel_selector
    selector = _KernelSelector()
    loop = _KernelLoop(selector)
    loop._kernel_selector = selector
    return loop, selector


class Clock:
    """Kernel time in units: virtual or ``scale`` seconds per unit of wall time."""

    def __init__(self, loop: asyncio.AbstractEventLoop, selector: _KernelSelector,
                 virtual: bool, scale: float = 1.0, until: float | None = None) -> None:
        self.loop = loop
        self.virtual = virtual
        self.scale = 1.0 if virtual else scale
        self.until = until
        self.host: _Host | None = None
        self.t0 = loop.time()
        self.last_tick = 0  # ticks that have passed (the analyser's tick count)
        self._heap: list[int] = []
        self._effects: dict[int, tuple[asyncio.TimerHandle, list[TickEffect]]] = {}
        self.jumped: Callable[[], None] | None = None  # told when virtual time moves
        self.barrier: Barrier | None = None  # distributed, virtual time: asked when idle
        self.tick_limit: int | None = None  # distributed, real time: the last tick told
        #: distributed, real time: the holder's time of the latest instance created here
        #: (a worker's clock may lag behind its holder's; no event is stamped before it)
        self.not_before = 0.0
        selector.clock = self
        if isinstance(loop, VirtualEventLoop):
            loop.clock = self

    # ------------------------------------------------------------------- time
    def raw(self) -> float:
        if self.virtual:
            return self.loop.vtime  # type: ignore[attr-defined, no-any-return]
        return (self.loop.time() - self.t0) / self.scale

    def now(self) -> float:
        """The kernel's time: never at or past a tick that has not been processed."""
        raw = self.raw()
        lt = self.last_tick
        if raw < lt:
            raw = float(lt)
        elif raw >= lt + 1:
            raw = math.nextafter(lt + 1.0, -math.inf)
        return raw if raw >= self.not_before else self.not_before

    def to_loop(self, units: float) -> float:
        return self.t0 + units * self.scale

    # ----------------------------------------------------------------- ticks
    def at_tick(self, k: int, effect: TickEffect) -> None:
        """Run ``effect.on_tick(k)`` at tick ``k`` (> the current tick)."""
        entry = self._effects.get(k)
        if entry is None:
            handle = self.loop.call_at(self.to_loop(k), _noop)  # wakes the loop at k
            self._effects[k] = (handle, [effect])
            heapq.heappush(self._heap, k)
        else:
            entry[1].append(effect)

    def cancel_tick(self, k: int, effect: TickEffect) -> None:
        entry = self._effects.get(k)
        if entry is None:
            return
        handle, effects = entry
        try:
            effects.remove(effect)
        except ValueError:
            return
        if not effects:
            handle.cancel()
            del self._effects[k]

    def process_ticks(self) -> None:
        """Run the ticks that are due, one at a time, each from a quiescent kernel."""
        host = self.host
        if host is None:
            return
        kt = math.floor(self.raw())
        if self.tick_limit is not None:
            kt = min(kt, self.tick_limit)
        if kt <= self.last_tick:
            return
        heap = self._heap
        while heap and heap[0] <= kt:
            k = heap[0]
            if k not in self._effects:
                heapq.heappop(heap)  # every effect of k was cancelled
                continue
            if host.jobs:  # urgent steps first (maximal progress)
                self.last_tick = max(self.last_tick, k - 1)
                return
            heapq.heappop(heap)
            _, effects = self._effects.pop(k)
            self.last_tick = k
            host.run_tick(k, effects)
        self.last_tick = kt

    def next_tick(self) -> int | None:
        """The earliest tick something waits for (None: none)."""
        return min(self._effects) if self._effects else None

    def take_tick(self, k: int) -> list[TickEffect]:
        """Tick ``k`` happens now: what waits for it, taken off the clock (the caller
        runs the effects; a distributed run settles them across nodes)."""
        entry = self._effects.pop(k, None)
        self.last_tick = max(self.last_tick, k)
        if entry is None:
            return []
        entry[0].cancel()
        return entry[1]

    def advance_to(self, t: float) -> None:
        """Virtual time: let time pass to ``t`` (nothing is due before it)."""
        loop = self.loop
        assert isinstance(loop, VirtualEventLoop)
        loop.vtime = max(loop.vtime, t)
        self.process_ticks()

    def jump(self, timeout: float) -> None:
        """Virtual time: move to the next timer (or stop at ``until``)."""
        loop = self.loop
        assert isinstance(loop, VirtualEventLoop)
        target = loop.next_timer()
        if target is None or target < loop.vtime:
            target = loop.vtime + timeout
        target = round(target, 9)  # no drift from adding up decimal sleeps
        if self.until is not None and target > self.until:
            loop.vtime = max(loop.vtime, self.until)
            if self.host is not None:
                self.host.on_until()
            return
        loop.vtime = target
        if self.jumped is not None:
            self.jumped()
