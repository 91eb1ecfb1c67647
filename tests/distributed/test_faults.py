"""Faults: a node killed mid-run (its instances end abort, naming it, within the
bound) and a coordinator killed mid-run (its nodes end their instances and exit)."""

from __future__ import annotations

import time
from collections.abc import Iterator
from pathlib import Path

import pytest

from robotschemas.distributed.cluster import KillAfter, LocalCluster
from robotschemas.distributed.transport import free_endpoint
from robotschemas.kernel import conforms

from .helpers import SCHEMAS
from .procs import started, wait_for_line

#: a lost node's instances end within this long of its loss (seconds; the figure
#: measured on loopback is far below: see bench/bench_distributed.py)
BOUND = 1.0

LOSS = """\
schema Forever
T = DELAY[50] # Forever
S = Forever : DELAY[1]
Q = Forever ; DELAY[1]
"""


@pytest.fixture
def victim() -> Iterator[LocalCluster]:
    """A worker of its own, to be killed (the shared cluster stays whole)."""
    with LocalCluster(["victim"], schemas=[SCHEMAS]) as c:
        yield c


@pytest.mark.parametrize(("plan", "status"), [("T", "abort"), ("S", "abort"),
                                             ("Q", "ok")])
def test_a_killed_node_ends_its_instances_abort(victim: LocalCluster, plan: str,
                                                 status: str) -> None:
    killer = KillAfter(victim.pids()["victim"], 0.5)
    r = victim.run(LOSS, plan, place={"Forever": "victim"}, realtime=True,
                   observer=killer)
    assert r.status == status
    [err] = r.errors
    assert "node 'victim' was lost" in err["message"]
    [seen] = [e["t"] for e in r.trace.events() if e["kind"] == "error"]
    assert killer.seen_after(seen) < BOUND
    ends = {e["id"]: e for e in r.trace.of_kind("end")}
    assert ends[err["id"]]["status"] == "abort"
    if plan == "T":  # the # partner is killed at once
        [kill] = r.trace.of_kind("kill")
        assert kill["op"] == "#"
        assert r.time < 0.5 + BOUND
    else:  # : does not go on after the lost instance, ; does
        after = ["DELAY"] if plan == "Q" else []
        assert [e["name"] for e in r.trace.of_kind("create")] == [plan, "Forever", *after]
    assert conforms(LOSS, plan, r.trace).conforms  # a basic schema may abort any time


def test_a_killed_coordinator_ends_its_nodes(tmp_path: Path) -> None:
    prog = tmp_path / "loss.rs"
    prog.write_text(LOSS, encoding="utf-8")
    ep = free_endpoint()
    with started("run", str(prog), "T", "--schemas", SCHEMAS, "--place", "Forever=n1",
                 "--listen", ep, "--realtime", "--wait-nodes", "60") as coord, \
            started("node", "n1", "--connect", ep) as node:
        wait_for_line(node, "joined run", 60)
        time.sleep(0.5)  # the run is under way
        coord.kill()
        killed = time.monotonic()
        _, err = node.communicate(timeout=30)
        gone = time.monotonic() - killed
    assert node.returncode == 1
    assert "rs: error: node n1: lost the coordinator; its instances ended (1)" in err
    # loss seen, instances ended, session closed, process gone (on a loaded machine)
    assert gone < BOUND + 4.0
