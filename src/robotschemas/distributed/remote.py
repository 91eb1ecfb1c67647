"""Instances placed on other nodes: the holder's side (:class:`RemoteProc`) and the
node's side (:class:`Adopted`, the parent of an instance run for a holder), and what the
node kernel does for each (:class:`Holding`, mixed into it).

The node that holds an instance's composite decides what happens to the instance and
records it: its creation (with the evaluated arguments), its kills (with the bindings it
had set and the ids of the instances the kill ended inside it) and its end (with its
bindings).  The node it is placed on runs it and records what happens inside.

* **Creation** is a call: a start can end at once (``NULL # R`` with ``R = ABORT``
  placed elsewhere ends abort because both sides end in one step), so the holder waits
  for the answer.  The node starts the instance's own blueprint under an
  :class:`Adopted` parent, with mirrors of the holder's slots as its ports
  (``links.py``), and does not record the creation again.
* **Kills** are calls: the answer carries the bindings and the victims' ids.
* **Ends** go from the node to the holder (a call in virtual time, so the holder
  settles them at once, as one process would; a message in real time).
"""

from __future__ import annotations

import contextlib
from types import SimpleNamespace
from typing import TYPE_CHECKING, Any, cast

from ..expressions import Value
from ..kernel._core import ABORT, RUNNING, Binds, Ctx, Proc, Slot, XScope
from ..kernel._operators import begin_instance, spawn
from .links import Mirror
from .placement import NodePlacement
from .transport import PeerLost

__all__ = ["Adopted", "Holding", "RemoteProc", "WaitStub"]


class RemoteProc(Proc):
    """An instance placed on another node (``bp`` is a ``placement.RemoteBP``), as its
    holder sees it.  Its creation, kills and end are recorded here."""

    __slots__ = ("params",)

    def start(self) -> None:
        given = self.ports  # the slots under the names the context uses
        params = begin_instance(self)
        if params is None:
            return
        self.params = params
        _host(self).create_remote(self, given)

    def current_binds(self) -> Binds:
        return _host(self).remote_binds(self)

    def kill(self, cause: str = "killed") -> None:
        if self.status:
            return
        _host(self).kill_remote(self, cause)

    def release(self) -> None:
        self.cx.xs.remove(self.bp.schema, self)
        _host(self).remote.pop(self.id, None)

    def waits(self, out: list[tuple[Proc, str]]) -> None:
        _host(self).remote_waits(self, out)

    def describe(self) -> str:
        return f"{self.bp.text} (on node {self.bp.node})"


def _host(p: Proc) -> Holding:
    return cast("Holding", p.cx.k)


class WaitStub:
    """A process on another node in a stuck report: its id and how it is called."""

    def __init__(self, pid: int, name: str) -> None:
        self.id = pid
        self.bp = SimpleNamespace(text=name)
        self.params: dict[str, Value] = {}


class Adopted:
    """The parent of an instance run here for its holder: it stands for the holder's
    remote instance, as the kernel stands for the root's parent."""

    __slots__ = ("cause", "depth", "holder", "k", "key", "mirrors", "proc", "replying")

    def __init__(self, k: Holding, key: int, holder: str, depth: int) -> None:
        self.k = k
        self.key = key  # the instance's id (given by the holder)
        self.holder = holder
        self.depth = depth  # one less than the holder's remote instance
        self.proc: Proc | None = None
        self.mirrors: list[Mirror] = []
        self.cause = "self"
        self.replying = True  # its creation is being answered: an end goes in the answer

    def child_ended(self, child: Proc) -> None:
        self.k.adopted_ended(self, child)

    def children_ended(self, children: list[Proc]) -> None:
        self.child_ended(children[0])

    def replace_child(self, old: Proc, new: Proc) -> None:
        self.proc = new


class Holding:
    """Both sides of placed instances, mixed into the node kernel."""

    remote: dict[int, RemoteProc]
    adopted: dict[int, Adopted]
    adopting: tuple[Adopted, int] | None
    placement: NodePlacement
    base_env: dict[str, Value]
    zdepth: int
    floor: int | None
    pending: list[Proc]
    dirty: list[Any]
    _victims: list[list[int]]
    realtime: bool
    clock: Any

    if TYPE_CHECKING:  # provided by the node kernel or another of its parts
        def now(self) -> float:
            ...

        def call(self, dest: str, kind: str, body: dict[str, Any]) -> dict[str, Any]:
            ...

        def notify(self, dest: str, kind: str, body: dict[str, Any]) -> None:
            ...

        def slot_id(self, slot: Slot) -> tuple[str, int]:
            ...

        def mirror(self, home: str, idx: int, reads: bool, name: str) -> Mirror | Slot:
            ...

        def release_mirrors(self, adopted: Adopted) -> None:
            ...

        def record_end_id(self, pid: int, status: int, cause: str, binds: Any) -> None:
            ...

        def record_error(self, proc: Proc | None, message: str, tb: str | None = None
                         ) -> None:
            ...

        def settle(self) -> None:
            ...

        def settle_inside(self, root: Proc) -> None:
            ...

    # --------------------------------------------------------- holder side
    def create_remote(self, proc: RemoteProc, given: dict[str, Slot]) -> None:
        bp = proc.bp
        ports = {}
        for declared, mine in bp.port_map:
            home, idx = self.slot_id(given[mine])
            ports[mine] = [home, idx, declared in bp.ins]
        env = {n: v for n, v in proc.env.items() if self.base_env.get(n, v) != v
               or n not in self.base_env}
        body = {"id": proc.id, "site": bp.site, "ports": ports, "env": env,
                "depth": proc.depth, "hidden": proc.cx.hidden, "owner": proc.cx.owner,
                "z": self.zdepth, "t": self.now()}
        self.remote[proc.id] = proc
        try:
            answer = self.call(bp.node, "create", body)
        except PeerLost as e:
            self.remote_lost(proc, e)
            return
        if answer.get("s"):
            proc.end(answer["s"], answer.get("b") or {}, answer.get("cause", "self"))

    def kill_remote(self, proc: RemoteProc, cause: str) -> None:
        """Kill ``proc`` on its node; its status is set first, so an end of its own that
        crosses the kill is void (the holder decides)."""
        proc.status = ABORT
        binds: Binds = {}
        try:
            answer = self.call(proc.bp.node, "kill", {"id": proc.id, "cause": cause})
            binds = answer.get("b") or {}
            victims = answer.get("victims") or []
        except PeerLost:
            victims = []
        if self._victims:
            self._victims[-1].extend(victims)
        proc.binds = binds
        proc.release()
        self.record_end_id(proc.id, proc.status, cause, proc.binds or None)

    def remote_binds(self, proc: RemoteProc) -> Binds:
        if proc.status:
            return dict(proc.binds)
        try:
            return dict(self.call(proc.bp.node, "binds", {"id": proc.id}).get("b") or {})
        except PeerLost:
            return {}

    def remote_waits(self, proc: RemoteProc, out: list[tuple[Any, str]]) -> None:
        try:
            found = self.call(proc.bp.node, "waits", {"id": proc.id}).get("w") or []
        except PeerLost as e:
            out.append((proc, f"its node, which {e.why}"))
            return
        for pid, name, what in found:
            out.append((WaitStub(pid, name), what))

    def remote_lost(self, proc: RemoteProc, e: PeerLost) -> None:
        """``proc``'s node was lost: it ends abort, with an error naming the node."""
        if proc.status:
            return
        self.record_error(proc, f"node '{e.node}' {e.why}: instance {proc.id} "
                          f"({proc.bp.text}) ends abort")
        proc.end(ABORT, {}, "error")

    def on_ended(self, msg: list[Any]) -> dict[str, Any]:
        """A placed instance ended on its node (``hold``: settle later, as part of a
        tick settled across nodes)."""
        body = msg[3]
        proc = self.remote.get(body["id"])
        if proc is not None and not proc.status:
            proc.end(body["s"], body.get("b") or {}, body.get("cause", "self"))
            if not body.get("hold") and not proc.starting:
                self.settle()
        return {}

    # ----------------------------------------------------------- node side
    def on_create(self, msg: list[Any]) -> dict[str, Any]:
        body = msg[3]
        key = body["id"]
        bp = self.placement.local[body["site"]]
        if self.realtime:  # never stamp the instance's events before its creation
            self.clock.not_before = max(self.clock.not_before, float(body.get("t", 0.0)))
        adopted = Adopted(self, key, msg[2], body["depth"] - 1)
        ports: dict[str, Slot] = {}
        for mine, (home, idx, reads) in body["ports"].items():
            found = self.mirror(home, idx, reads, mine)
            if isinstance(found, Mirror):
                adopted.mirrors.append(found)
                found = found.slot
            ports[mine] = found
        env: dict[str, Value] = dict(self.base_env)
        env.update(body["env"])
        k: Any = self
        cx = Ctx(k, body["hidden"], XScope(k), {}, body["owner"])
        self.adopting = (adopted, key)
        self.adopted[key] = adopted
        saved, self.zdepth = self.zdepth, body["z"]
        try:
            p = spawn(bp, adopted, ports, env, cx)
            adopted.proc = p
            if not p.status:
                self.settle_inside(p)
        finally:
            self.zdepth = saved
            self.adopting = None
            adopted.replying = False
        if adopted.proc is not None and adopted.proc.status:
            return self._ended_answer(adopted, adopted.proc)
        return {"s": RUNNING}

    def _ended_answer(self, adopted: Adopted, p: Proc) -> dict[str, Any]:
        self.adopted.pop(adopted.key, None)
        self.release_mirrors(adopted)
        return {"s": p.status, "b": dict(p.binds), "cause": adopted.cause}

    def adopted_ended(self, adopted: Adopted, p: Proc) -> None:
        """An instance run here for a holder ended by itself: tell the holder."""
        if adopted.replying or adopted.key not in self.adopted:
            return  # the answer to its creation says it
        body = self._ended_answer(adopted, p)
        body["id"] = adopted.key
        body["hold"] = self.floor is not None
        with contextlib.suppress(PeerLost):  # the holder is gone: handled where it is seen
            self.notify(adopted.holder, "ended", body)

    def on_kill(self, msg: list[Any]) -> dict[str, Any]:
        body = msg[3]
        adopted = self.adopted.get(body["id"])
        if adopted is None or adopted.proc is None:
            return {"b": {}, "victims": []}
        p = adopted.proc
        victims: list[int] = []
        self._victims.append(victims)
        try:
            if p.status:  # it had ended by itself: the holder's kill wins
                binds = dict(p.binds)
            else:
                binds = p.current_binds()
                p.kill(body["cause"])  # its own end is the holder's to record
        finally:
            self._victims.pop()
            del self.adopted[body["id"]]
        self.release_mirrors(adopted)
        if (self.pending or self.dirty) and self.floor is None:
            self.settle()
        return {"b": binds, "victims": victims}

    def on_binds(self, msg: list[Any]) -> dict[str, Any]:
        adopted = self.adopted.get(msg[3]["id"])
        if adopted is None or adopted.proc is None:
            return {"b": {}}
        p = adopted.proc
        return {"b": dict(p.binds) if p.status else p.current_binds()}

    def on_waits(self, msg: list[Any]) -> dict[str, Any]:
        from ..kernel._stuck import collect_waits

        adopted = self.adopted.get(msg[3]["id"])
        if adopted is None or adopted.proc is None:
            return {"w": []}
        found = collect_waits(adopted.proc, {})
        return {"w": [[w["id"], w["name"], w["waits_for"]] for w in found]}

    def holder_lost(self, node: str) -> None:
        """The holder of instances run here was lost: they end here, killed."""
        for key, adopted in list(self.adopted.items()):
            if adopted.holder != node:
                continue
            p = adopted.proc
            if p is not None and not p.status:
                self.record_error(p, f"its holder, node '{node}', was lost")
                p.kill("killed")  # its own end is recorded below, here
            del self.adopted[key]
            self.record_end_id(key, ABORT, "error", None)
            self.release_mirrors(adopted)
