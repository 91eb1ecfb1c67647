"""Distributed runs in virtual time are runs of the single-process kernel."""

from __future__ import annotations

from robotschemas.distributed.cluster import LocalCluster
from robotschemas.kernel import conforms, run

from .helpers import RELAY, SCHEMAS, canonical, nodes_of, outcome


def test_a_relay_split_over_two_nodes_passes_its_values(cluster: LocalCluster) -> None:
    one = run(RELAY, "Pipe", schemas=SCHEMAS)
    two = cluster.run(RELAY, "Pipe", place={"Relay": "w1"})
    assert outcome(two) == outcome(one)
    assert [o["value"] for o in two.outputs] == []
    notes = [e["message"] for e in two.trace.of_kind("note")]
    assert notes == [f"got {i}" for i in range(5)]
    assert nodes_of(two).keys() == {"main", "w1"}
    reads = [e for e in two.trace.of_kind("read") if e["port"] == "x"]
    assert {e["node"] for e in reads} == {"w1"}  # the relay's reads are taken on w1
    assert canonical(two.trace.events()) == canonical(one.trace.events())
    assert conforms(RELAY, "Pipe", two.trace).conforms


def test_a_tick_settles_across_nodes_as_on_one_process(cluster: LocalCluster) -> None:
    # both DELAYs end at tick 2, one on each node: the # sees both sides end in one step
    src = "R = DELAY[2] ; ABORT\nT = DELAY[2] # R\n"
    one = run(src, "T")
    two = cluster.run(src, "T", place={"R": "w1"})
    assert outcome(one) == outcome(two) == ("abort", 2.0, [], {})
    assert canonical(two.trace.events()) == canonical(one.trace.events())


def test_a_start_that_ends_at_once_is_seen_at_once(cluster: LocalCluster) -> None:
    src = "Q = ABORT\nT = NULL # Q\n"
    two = cluster.run(src, "T", place={"Q": "w2"})
    assert two.status == "abort"  # both sides ended in one step: ok iff both are ok
    assert canonical(two.trace.events()) == canonical(run(src, "T").trace.events())
