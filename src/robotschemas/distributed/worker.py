"""A worker node (``rs node NODE --connect ENDPOINT``): wait for a coordinator's hello,
check the program and schemas, run the instances placed here, report, exit.

Exit codes: 0 after a run (or, with ``--serve``, after the coordinator said bye), 1 when
the coordinator was lost, 2 when the node was refused or could not start.
"""

from __future__ import annotations

import hashlib
import json
import os
import queue
import sys
import time
from collections.abc import Sequence
from pathlib import Path
from typing import IO, Any

from ..errors import RSError
from ..kernel._plan import compile_plan
from ..kernel.api import SchemaSet, load_schemas
from ..loader import read_source, resolve_target
from .join import JOIN, PRESENCE, digests, refusal_of, wait_for_peers
from .nodekernel import NodeKernel
from .placement import COORDINATOR, NodePlacement
from .remote import RemoteProc
from .transport import Transport, open_session, zenoh_config

__all__ = ["serve_node"]


def serve_node(name: str, *, connect: Sequence[str], listen: Sequence[str] = (),
               schemas: Sequence[str] = (), program: str | None = None,
               config_file: str | None = None, wait: float = 30.0, serve: bool = False,
               err: IO[str] | None = None) -> int:
    """Be node ``name`` of the runs of the coordinators reached through ``connect``
    (one run, or until a coordinator says bye with ``serve``)."""
    err = err or sys.stderr
    conf = zenoh_config(listen=listen or ["tcp/127.0.0.1:0"], connect=connect,
                        config_file=config_file)
    session = open_session(conf, f"node {name}")
    try:
        zid = str(session.info.zid())
        hellos: queue.SimpleQueue[bytes] = queue.SimpleQueue()
        sub = session.declare_subscriber(f"{JOIN}/{name}/{zid}",
                                         lambda s: hellos.put(s.payload.to_bytes()))
        token = session.liveliness().declare_token(f"{PRESENCE}/{name}/{zid}")
        code = 0
        seen: set[str] = set()
        while True:
            hello = _next_hello(hellos, wait, seen)
            if hello is None:
                if serve and seen:
                    return code
                err.write(f"rs: error: node {name}: no coordinator said hello within "
                          f"{wait:g} s\n")
                return 2
            if hello.get("bye"):
                return code
            seen.add(hello["run"])
            code = _join_and_run(session, name, hello, schemas, program, wait, err)
            if not serve or code == 1:
                return code
    finally:
        for thing in ("token", "sub"):
            obj = locals().get(thing)
            if obj is not None:
                obj.undeclare()
        session.close()


def _next_hello(hellos: queue.SimpleQueue[bytes], wait: float, seen: set[str]
                ) -> dict[str, Any] | None:
    deadline = time.monotonic() + wait
    while True:
        left = deadline - time.monotonic()
        if left <= 0:
            return None
        try:
            data = hellos.get(timeout=min(left, 0.25))
        except queue.Empty:
            continue
        try:
            hello = json.loads(data)
        except ValueError:
            continue
        if isinstance(hello, dict) and (hello.get("bye") or hello.get("run") not in seen):
            return hello


def _join_and_run(session: Any, name: str, hello: dict[str, Any], schemas: Sequence[str],
                  program: str | None, wait: float, err: IO[str]) -> int:
    net = Transport(session, hello["run"], name, float(hello["peer_timeout"]))
    try:
        try:
            k = _prepare(name, hello, net, schemas, program)
        except RSError as e:
            net.send(COORDINATOR, "joined", {"ok": False, "why": str(e)})
            err.write(f"rs: error: node {name} refused: {e}\n")
            return 2
        try:
            wait_for_peers(net, hello["nodes"], wait)
        except RSError as e:
            net.send(COORDINATOR, "joined", {"ok": False, "why": str(e)})
            err.write(f"rs: error: node {name}: {e}\n")
            return 2
        net.send(COORDINATOR, "joined", {"ok": True, "pid": os.getpid()})
        err.write(f"node {name}: joined run {hello['run']} of {hello['file']}\n")
        err.flush()
        problem = ""
        try:
            k.run()
        except Exception as e:  # a bug in the kernel: reported to the coordinator too
            problem = f"{type(e).__name__}: {e}"
        if k.coordinator_lost:
            ended = sum(1 for p in k.adopted.values() if p.proc is not None)
            err.write(f"rs: error: node {name}: lost the coordinator; its instances ended"
                      f"{f' ({ended})' if ended else ''}\n")
            return 1
        if k.finish_call is not None:
            k.answer(k.finish_call, {"stats": _stats(k), "problem": problem})
        if problem:
            err.write(f"rs: error: node {name}: internal error: {problem}\n")
            return 2
        return 0
    finally:
        time.sleep(0.05)  # let the last message leave before the inbox closes
        net.close()


def _prepare(name: str, hello: dict[str, Any], net: Transport, schemas: Sequence[str],
             program: str | None) -> NodeKernel:
    """Check the node against the hello and compile its plan (RSError: refused)."""
    source: str = hello["source"]
    if program is not None:
        try:
            text = Path(program).read_text(encoding="utf-8")
        except OSError as e:
            raise RSError(f"cannot read {program}: {e.strerror}") from None
        if text != source:
            mine = hashlib.sha256(text.encode()).hexdigest()[:12]
            theirs = hashlib.sha256(source.encode()).hexdigest()[:12]
            raise RSError(f"its program {program} (SHA-256 {mine}…) is not the "
                          f"coordinator's {hello['file']} (SHA-256 {theirs}…)")
    paths = list(schemas) or list(hello["schemas"])
    why = refusal_of(digests(paths), hello["digests"])
    if why is not None:
        raise RSError(why)
    sset = SchemaSet()
    for p in paths:
        sset.update(load_schemas(p))
    prog = read_source(hello["file"], source, hello.get("options")).program
    model, target = resolve_target(prog, hello.get("name"), hello.get("term"), results=True)
    placement = NodePlacement(model, hello["place"], name, RemoteProc)
    plan = compile_plan(model, target, sset.schemas, placement)
    if not placement.local:
        raise RSError("no instance of the plan is placed on it")
    return NodeKernel(plan, sset, node=name, net=net, placement=placement,
                      nodes=hello["nodes"], epoch=hello["epoch"], seed=hello["seed"],
                      realtime=hello["realtime"], time_scale=hello["time_scale"],
                      ran_mean=hello["ran_mean"],
                      max_instant_steps=hello["max_instant_steps"])


def _stats(k: NodeKernel) -> dict[str, Any]:
    return {"tasks_created": k.tasks_created, "tasks_alive": len(k.live_tasks),
            "left_behind": k.left_behind, "stray_tasks": k.stray_tasks}
