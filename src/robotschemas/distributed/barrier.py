"""Time in a distributed run: the token and the tick barrier (virtual time), the
coordinator's ticks (real time).

**Virtual time: one thread of control.**  Exactly one node runs its event loop at a
time: the one that holds the *token*.  The coordinator starts with it.  A worker is
given it by a ``run`` call and answers the call when its loop has nothing left to do
(the point where a single-process kernel would let time jump); meanwhile it serves the
calls of the others without running its loop.  Every answer carries what the node knows
of every node's state (work waiting, next timer, next tick, deepest pending end), so
the coordinator knows whom to give the token next.

**The barrier.**  When no node has work, the coordinator moves every clock to the
earliest timer of any node.  At a tick k every node runs the effects of tick k first
(before every other event at k), and the ends they caused are then settled deepest
first *across nodes*: the node with the deepest pending end settles what lies deeper
than any other node's (``Settling.floor``), an end of a placed instance is handed to its
holder to wait there, and so on until nothing is pending anywhere; the scopes commit
last.  So a composite sees together every part that ended in the tick, wherever the
parts run.

**Real time.**  Every node runs freely; the coordinator sends tick k to every worker
when its clock passes k, and a worker processes ticks only up to the last it was told
(``Clock.tick_limit``).
"""

from __future__ import annotations

import contextlib
import queue
from typing import TYPE_CHECKING, Any

from ..kernel._clock import Clock
from .placement import COORDINATOR
from .transport import Message, PeerLost, Transport

__all__ = ["LATER", "CoordinatorBarrier", "TimeKeeping", "WorkerBarrier", "attach_barrier"]

#: a handler's answer that is sent later (the token's ``run``: at quiescence)
LATER: dict[str, Any] = {"later": True}


def attach_barrier(k: TimeKeeping) -> None:
    """Give node ``k``'s clock what its kind of time needs."""
    if k.sync:
        k.clock.barrier = CoordinatorBarrier(k) if k.coord else WorkerBarrier(k)
    elif k.coord:
        k.loop.call_at(k.clock.to_loop(1), k.real_tick, 1)


class CoordinatorBarrier:
    """The coordinator's idle loop in virtual time (see the module doc)."""

    def __init__(self, k: TimeKeeping) -> None:
        self.k = k

    def idle(self) -> None:
        k = self.k
        while not k.finished:
            if k.losses:
                k.handle_losses()
                continue
            if k.own_busy():
                return
            node = k.next_busy()
            if node is not None:
                k.grant(node)
                continue
            t = k.global_next()
            if t is None:
                k.on_idle()
                return
            if k.until is not None and t > k.until:
                k.set_time(k.until)
                k.on_until()
                return
            k.advance(t)


class WorkerBarrier:
    """A worker's idle loop in virtual time: answer the token's ``run``, then serve
    calls until the token comes back."""

    def __init__(self, k: TimeKeeping) -> None:
        self.k = k

    def idle(self) -> None:
        k = self.k
        if k.run_call is not None:
            msg, k.run_call = k.run_call, None
            k.answer(msg, {})
        net = k.net
        while not k.finished:
            if k.coordinator_lost:
                k.stop_worker()
                return
            try:
                msg = net.inbox.get(timeout=0.25)
            except queue.Empty:
                continue
            net.note_liveliness(msg)
            k.serve(msg)
            if k.run_call is not None:
                return
        net.drain_pipe()


class TimeKeeping:
    """The node kernel's part of the token and the ticks."""

    net: Transport
    clock: Clock
    loop: Any
    sync: bool
    coord: bool
    finished: bool
    losses: list[str]
    coordinator_lost: bool
    board: dict[str, list[Any]]
    jobs: Any
    pending: list[Any]
    dirty: list[Any]
    touched: list[Any]
    floor: int | None
    steps: int
    steps_mark: int
    until: float | None
    run_call: Message | None
    finish_call: Message | None

    if TYPE_CHECKING:  # provided by the node kernel or another of its parts
        def call(self, dest: str, kind: str, body: dict[str, Any]) -> dict[str, Any]:
            ...

        def answer(self, msg: Message, body: dict[str, Any]) -> None:
            ...

        def serve(self, msg: Message) -> None:
            ...

        def live_workers(self) -> list[str]:
            ...

        def set_time(self, vt: float) -> None:
            ...

        def settle_rank(self) -> int:
            ...

        def handle_losses(self) -> None:
            ...

        def stop_worker(self) -> None:
            ...

        def settle(self) -> None:
            ...

        def on_idle(self) -> None:
            ...

        def on_until(self) -> None:
            ...

        def _time_moved(self) -> None:
            ...

    def own_busy(self) -> bool:
        loop: Any = self.loop
        nxt = loop.next_timer()
        return bool(self.jobs) or loop.ready_count() > 0 or (
            nxt is not None and nxt <= loop.vtime)

    def next_busy(self) -> str | None:
        now = self.loop.time()
        for n in self.live_workers():
            entry = self.board.get(n)
            if entry is not None and (entry[1] or (entry[2] is not None and entry[2] <= now)):
                return n
        return None

    def grant(self, node: str) -> None:
        """Give ``node`` the token until it has nothing left to do."""
        with contextlib.suppress(PeerLost):  # noted; handled at the top of the idle loop
            self.call(node, "run", {})

    def global_next(self) -> float | None:
        loop: Any = self.loop
        times = [loop.next_timer()]
        times += [self.board[n][2] for n in self.live_workers() if n in self.board]
        found = [t for t in times if t is not None]
        return min(found) if found else None

    def advance(self, t: float) -> None:
        """Move every clock to ``t``; at a tick, run it on every node that waits for it."""
        self.set_time(t)
        self._time_moved()
        k = int(t)
        if k != t:
            return
        involved = [n for n in self.live_workers()
                    if n in self.board and self.board[n][3] == k]
        own = self.clock.next_tick() == k
        if own and not involved:
            self.tick_effects(k)
            if self.pending or self.dirty:
                self.settle()
            return
        if len(involved) == 1 and not own:
            self._tick_call(involved[0], k, True)
            return
        if own:
            self.tick_effects(k)
        for n in involved:
            self._tick_call(n, k, False)
        self.settle_across()

    def _tick_call(self, node: str, k: int, settle: bool) -> None:
        with contextlib.suppress(PeerLost):
            self.call(node, "tick", {"k": k, "settle": settle})

    def tick_effects(self, k: int) -> None:
        """Tick ``k`` here: its effects, with no settling (the caller settles)."""
        self.steps_mark = self.steps
        for e in self.clock.take_tick(k):
            e.on_tick(k)

    def settle_across(self) -> None:
        """Settle a tick's ends deepest first across nodes, then commit the scopes.

        Depths are ranked in half levels (``NodeKernel.settle_rank``): the node whose
        deepest end ranks highest settles what ranks above every other node's (a
        ``Settling.floor`` of whole levels), so an instance's end reaches its holder
        before the holder settles that level."""
        while True:
            ranks = {COORDINATOR: self.settle_rank()}
            for n in self.live_workers():
                if n in self.board:
                    ranks[n] = self.board[n][4]
            top = max(ranks, key=lambda n: ranks[n])
            best = ranks[top]
            if best < 0:
                break
            others = max((v for n, v in ranks.items() if n != top), default=-1)
            floor = (others + 1) // 2 if best > others else best // 2
            if top == COORDINATOR:
                self.floor = floor
                try:
                    self.settle()
                finally:
                    self.floor = None
            else:
                try:
                    self.call(top, "settle", {"floor": floor})
                except PeerLost:
                    self.board.pop(top, None)
        self.commit_scopes()
        for n in self.live_workers():
            if n in self.board and self.board[n][5]:
                with contextlib.suppress(PeerLost):
                    self.call(n, "commit", {})

    def commit_scopes(self) -> None:
        for scope in self.touched:
            scope.commit()
        self.touched.clear()

    # --------------------------------------------------------- worker side
    def on_run(self, msg: Message) -> dict[str, Any]:
        self.run_call = msg
        return LATER

    def on_tick(self, msg: Message) -> dict[str, Any]:
        self.tick_effects(msg[3]["k"])
        if msg[3].get("settle") and (self.pending or self.dirty):
            self.settle()
        return {}

    def on_settle(self, msg: Message) -> dict[str, Any]:
        self.floor = msg[3]["floor"]
        try:
            self.settle()
        finally:
            self.floor = None
        return {}

    def on_commit(self, msg: Message) -> dict[str, Any]:
        self.commit_scopes()
        return {}

    def on_finish(self, msg: Message) -> dict[str, Any]:
        self.finish_call = msg
        self.stop_worker()
        return LATER

    # ----------------------------------------------------------- real time
    def real_tick(self, k: int) -> None:
        """The coordinator's clock passed tick ``k``: tell every worker."""
        if self.finished:
            return
        for n in self.live_workers():
            self.net.send(n, "rtick", {"k": k})
        self.loop.call_at(self.clock.to_loop(k + 1), self.real_tick, k + 1)

    def on_rtick(self, msg: Message) -> dict[str, Any]:
        self.clock.tick_limit = msg[3]["k"]
        self.clock.process_ticks()
        return {}
