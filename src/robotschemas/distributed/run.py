"""Run a plan over several nodes: :func:`run_distributed` (``rs run --place ...``).

The coordinator (this process, node ``main``) compiles the plan with the placement,
opens its Zenoh session, starts the local workers (no endpoint given) or waits for the
nodes started elsewhere, says hello to each, runs its kernel, asks every node to finish
and send what is left of its trace, and returns one :class:`RunResult` whose trace has
every node's events (each names its node).  Whatever happens, the local workers are
stopped and the session is closed.
"""

from __future__ import annotations

import os
import secrets
import time
from collections.abc import Mapping, Sequence
from typing import Any

from ..errors import RSError
from ..expressions import Value
from ..kernel._plan import compile_plan
from ..kernel._trace import Trace
from ..kernel._why import who_text
from ..kernel.api import SchemaSet, load_schemas
from ..kernel.run import RunResult, run_header, scripted_inputs
from ..loader import read_source, resolve_target
from ..syntax.printer import format_term
from .join import digests, send_hellos, wait_for_nodes
from .launch import LocalNodes
from .merge import assemble
from .nodekernel import NodeKernel
from .placement import (
    COORDINATOR,
    NodePlacement,
    check_placement,
    deployment_lines,
    describe_placement,
)
from .remote import RemoteProc
from .transport import PeerLost, Transport, free_endpoint, open_session, zenoh_config

__all__ = ["run_distributed"]

#: how long the coordinator waits for a node's last report (seconds), beyond the grace
#: its tasks get
FINISH_WAIT = 10.0


def run_distributed(program: str, name: str | None = None, *, term: str | None = None,
                    schemas: SchemaSet | None = None, schema_paths: Sequence[str] = (),
                    place: Mapping[str, str] | None = None, seed: int = 0,
                    until: float | None = None, realtime: bool = False,
                    time_scale: float = 1.0,
                    inputs: Sequence[str | tuple[str, Value, float]] = (),
                    ran_mean: float = 1.0, max_instant_steps: int = 5_000_000,
                    max_events: int | None = None, file: str | None = None,
                    options: Mapping[str, Any] | None = None,
                    listen: Sequence[str] = (), connect: Sequence[str] = (),
                    wait_nodes: float = 30.0, config_file: str | None = None,
                    peer_timeout: float = 30.0, observer: Any = None,
                    ros2: Sequence[str] = (), ros2_domain: int | None = None) -> RunResult:
    """Run definition ``name`` (or the term ``term``) of the program text ``program``
    over the nodes of ``place`` (plus the program's ``//! place`` lines).

    ``schema_paths`` are the files the schemas come from (the nodes load the same files,
    or their own copies, which must be the same); with no ``listen``/``connect``
    endpoint the nodes are started here as local worker processes.  The other options
    are :func:`robotschemas.kernel.run`'s.
    """
    if (name is None) == (term is None):
        raise RSError("give either a definition name or a term")
    if time_scale <= 0:
        raise RSError("the time scale must be positive")
    file = file or "<input>"
    source = read_source(file, program, options)
    lines = deployment_lines(program, file)
    placed = {d.args[0]: d.args[1] for d in lines if d.kind == "place"}
    placed.update(place or {})
    bindings = [f"{d.args[0]}={d.args[1]}:{d.args[2]}{'.' + d.args[3] if d.args[3] else ''}"
                for d in lines if d.kind == "ros2"] + list(ros2)
    _no_ros2(bindings)
    prog = source.program
    model, target = resolve_target(prog, name, term, results=True)
    warnings = check_placement(model, placed)
    if schemas is None:
        schemas = SchemaSet()
        for p in schema_paths:
            schemas.update(load_schemas(p))
    sset = schemas
    placement = NodePlacement(model, placed, COORDINATOR, RemoteProc)
    plan = compile_plan(model, target, sset.schemas, placement)
    scripted = scripted_inputs(inputs, plan, model, prog, name)
    nodes = sorted(placement.nodes - {COORDINATOR})
    term_text = term if term is not None else format_term(target)
    local = not listen and not connect
    endpoints = list(listen) or ([free_endpoint()] if local else [])
    session = open_session(zenoh_config(listen=endpoints, connect=connect,
                                        config_file=config_file), "the coordinator")
    run_id = secrets.token_hex(6)
    net = Transport(session, run_id, COORDINATOR, peer_timeout)
    workers = None
    try:
        if nodes and local:
            workers = LocalNodes(nodes, endpoints[0], schemas=schema_paths,
                                 zenoh_config=config_file, wait=wait_nodes)
        epoch = time.time()
        pids = _join(session, net, nodes, workers, wait_nodes, {
            "run": run_id, "source": program, "file": file, "name": name, "term": term,
            "options": dict(options) if options else None, "place": placed,
            "nodes": [COORDINATOR, *nodes], "digests": digests(schema_paths),
            "schemas": [os.path.abspath(p) for p in schema_paths], "seed": seed,
            "realtime": realtime, "time_scale": time_scale, "ran_mean": ran_mean,
            "max_instant_steps": max_instant_steps, "peer_timeout": peer_timeout,
            "epoch": epoch})
        k = NodeKernel(plan, sset, node=COORDINATOR, net=net, placement=placement,
                       nodes=[COORDINATOR, *nodes], epoch=epoch, seed=seed, until=until,
                       realtime=realtime, time_scale=time_scale, inputs=scripted,
                       ran_mean=ran_mean, max_instant_steps=max_instant_steps,
                       max_events=max_events)
        if observer is not None:
            observer.start(k)
        try:
            k.run()
        finally:
            if observer is not None:
                observer.stop()
        late, stats = _finish(k, nodes)
        header = run_header(k, plan, file=file, name=name, term=term_text, text=program,
                            scripted=scripted)
        header["nodes"] = [
            {"name": n, "pid": os.getpid() if n == COORDINATOR else pids.get(n),
             "sites": sorted(s for s, at in placement.sites.items() if at == n)}
            for n in [COORDINATOR, *nodes]]
        header["placement"] = describe_placement(placed)
        events = assemble(k.trace, k.splices, late, COORDINATOR, by_time=realtime)
        made = {c["id"]: c for c in events if c["kind"] == "create"}
        errors = [_said(e, made) for e in events if e["kind"] == "error"]
        return RunResult(
            status=k.status, time=k.end_time, bindings=dict(k.final_binds),
            trace=Trace(header, events=events),
            outputs=[{"port": p, "value": v, "time": t} for p, v, t in k.outputs],
            waiting=k.waiting, errors=errors, reason=k.reason, seed=seed,
            warnings=[*warnings, *plan.warnings],
            tasks_created=k.tasks_created + sum(s.get("tasks_created", 0) for s in stats),
            tasks_alive=len(k.live_tasks) + sum(s.get("tasks_alive", 0) for s in stats),
            world=k.world, task_ends=dict(k.task_ends), cause=k.cause,
            notes=[_said(e, made) for e in events if e["kind"] == "note"])
    finally:
        net.close()
        if workers is not None:
            workers.stop()
        session.close()


def _no_ros2(bindings: list[str]) -> None:
    """Ports bound to ROS 2 topics are not built yet: a clear error, before any node
    is started."""
    if bindings:
        raise RSError("binding ports to ROS 2 topics (--ros2, '//! ros2') is not available "
                      "in this version; see docs/distributed.md")


def _join(session: Any, net: Transport, nodes: list[str], workers: LocalNodes | None,
          wait: float, hello: dict[str, Any]) -> dict[str, int]:
    """Every node joins (or the run stops with the reason one refused); their pids."""
    if not nodes:
        return {}
    zids = wait_for_nodes(session, nodes, wait, workers)
    answers = send_hellos(session, net, zids, hello, wait, workers)
    refused = [(n, a.get("why", "")) for n, a in sorted(answers.items()) if not a.get("ok")]
    if refused:
        raise RSError("; ".join(f"node {n} was refused: {why}" for n, why in refused))
    return {n: int(a.get("pid", 0)) for n, a in answers.items()}


def _finish(k: NodeKernel, nodes: list[str]) -> tuple[list[dict[str, Any]],
                                                     list[dict[str, Any]]]:
    """Ask every live node to end and send what is left of its trace."""
    late: list[dict[str, Any]] = []
    stats = []
    k.net.serve = lambda m: None  # the run is over: only the answers count now
    for n in nodes:
        if n in k.gone:
            continue
        try:
            msg = k.net.call(n, "finish", {}, timeout=FINISH_WAIT + 2.0)
        except PeerLost:
            continue
        late.extend(msg[4])
        stats.append(msg[3].get("stats") or {})
        if msg[3].get("problem"):
            raise RSError(f"node {n} failed: {msg[3]['problem']}")
    return late, stats


def _said(e: dict[str, Any], made: dict[int, dict[str, Any]]) -> dict[str, Any]:
    """A note or an error of a distributed run as the result lists it (as one process
    lists them: ``who`` names the instance, from its creation event, and its node)."""
    c = made.get(e["id"])
    who = None if c is None else {"id": e["id"], "label": c["label"], "schema": c["name"],
                                  "kind": "python", "node": e["node"]}
    return {"id": e["id"], "time": e["t"], "message": e["message"], "who": who,
            "node": e["node"], "text": who_text(who, e["message"])}
