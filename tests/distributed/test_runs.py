"""Distributed runs in virtual time are runs of the single-process kernel."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from robotschemas.distributed.cluster import LocalCluster
from robotschemas.kernel import conforms, run
from robotschemas.viz.timeline import draw_timeline, timeline_rows

from .helpers import (
    ALARM_RS,
    ALARM_SCHEMAS,
    RELAY,
    SCHEMAS,
    SPAWN,
    by_instant,
    canonical,
    nodes_of,
    outcome,
)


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


def test_the_alarm_clock_with_its_bell_on_another_node(cluster: LocalCluster) -> None:
    src = ALARM_RS.read_text(encoding="utf-8")
    opts: dict[str, Any] = {"inputs": ["press=1@30"]}
    one = run(src, "Alarm", schemas=ALARM_SCHEMAS, **opts)
    two = cluster.run(src, "Alarm", place={"Ring": "w2"}, schema_paths=[ALARM_SCHEMAS],
                      **opts)
    assert outcome(two) == outcome(one)
    rings = [(e["t"], e["node"]) for e in two.trace.of_kind("note")]
    assert rings == [(5.0, "w2"), (12.0, "w2"), (19.0, "w2"), (26.0, "w2")]
    assert canonical(two.trace.events()) == canonical(one.trace.events())
    assert conforms(src, "Alarm", two.trace).conforms


def test_a_plan_over_three_nodes_conforms(cluster: LocalCluster, tmp_path: Path) -> None:
    place = {"Src": "w1", "Relay": "w2", "Sink": "w3"}
    three = cluster.run(RELAY, "Pipe", place=place)
    one = run(RELAY, "Pipe", schemas=SCHEMAS)
    assert outcome(three) == outcome(one)
    assert nodes_of(three).keys() == {"main", "w1", "w2", "w3"}
    assert by_instant(three.trace.events()) == by_instant(one.trace.events())
    assert conforms(RELAY, "Pipe", three.trace).conforms
    assert [n["name"] for n in three.trace.header["nodes"]] == ["main", "w1", "w2", "w3"]
    lanes = [(r.node, r.label) for r in timeline_rows(three.trace)]
    assert lanes == [("main", "Pipe"), ("w1", "Src[5]"), ("w2", "Relay"),
                     ("w2", "IN[x]<v>"), ("w2", "OUT[y, v]"), ("w3", "Sink")]
    draw_timeline(three.trace, tmp_path / "three.svg")


def test_copies_of_a_spawn_run_on_a_remote_node(cluster: LocalCluster) -> None:
    one = run(SPAWN, "Top", schemas=SCHEMAS, until=10)
    two = cluster.run(SPAWN, "Top", place={"Work": "w3"}, until=10)
    assert outcome(two) == outcome(one)
    assert [o["value"] for o in two.outputs] == [0, 10]
    writes = [e for e in two.trace.of_kind("write") if e["port"] == "out"]
    assert [e["node"] for e in writes] == ["w3", "w3"]  # each copy writes on w3
    assert by_instant(two.trace.events()) == by_instant(one.trace.events())
    assert conforms(SPAWN, "Top", two.trace).conforms


def test_the_same_seed_gives_the_same_distributed_run(cluster: LocalCluster) -> None:
    src = "schema Work[v]()(out)\nport out: 0..99\nT = RAN ; Work[2] ; RAN\n"
    a = cluster.run(src, "T", place={"Work": "w1"}, seed=7)
    b = cluster.run(src, "T", place={"Work": "w1"}, seed=7)
    assert a.trace.events() == b.trace.events()
    assert outcome(a) == outcome(run(src, "T", schemas=SCHEMAS, seed=7))


SHARED = """\
port a, b, c: 0..9
R1 = IN[a]<v> : OUT[b, v]
R2 = IN[a]<v> : OUT[c, v]
T = (R1, R2)
Outer = Inner ; DELAY[1]
Inner = IN[a]<v> : OUT[b, v]
N = Outer
"""


def test_a_port_read_on_two_nodes(cluster: LocalCluster) -> None:
    # both read the top-level input a: the slot is lent to one node at a time
    inputs = ["a=1@0", "a=2@1"]
    one = run(SHARED, "T", inputs=inputs)
    two = cluster.run(SHARED, "T", place={"R1": "w1", "R2": "w2"}, inputs=inputs)
    assert outcome(two) == outcome(one)
    assert {e["node"] for e in two.trace.of_kind("read")} == {"w1", "w2"}
    assert conforms(SHARED, "T", two.trace).conforms


def test_placement_nests(cluster: LocalCluster) -> None:
    # Outer runs on w1 and holds Inner, which runs on w2
    inputs = ["a=1@0", "a=2@1"]
    one = run(SHARED, "N", inputs=inputs)
    two = cluster.run(SHARED, "N", place={"Outer": "w1", "Inner": "w2"}, inputs=inputs)
    assert outcome(two) == outcome(one)
    made = {e["name"]: e["node"] for e in two.trace.of_kind("create")}
    assert made["Outer"] == "main" and made["Inner"] == "w1"  # recorded by the holder
    assert made["IN"] == "w2" and made["DELAY"] == "w1"  # run where they are placed
    assert by_instant(two.trace.events()) == by_instant(one.trace.events())


def test_a_virtual_time_run_repeats_exactly(cluster: LocalCluster) -> None:
    # a worker never runs its loop without the token, whatever the messages' timing
    one = canonical(run(RELAY, "Pipe", schemas=SCHEMAS).trace.events())
    for _ in range(8):
        r = cluster.run(RELAY, "Pipe", place={"Relay": "w1"})
        assert canonical(r.trace.events()) == one


def test_the_alarm_clock_in_real_time_follows_the_coordinators_ticks(
        cluster: LocalCluster) -> None:
    src = ALARM_RS.read_text(encoding="utf-8")
    r = cluster.run(src, "Alarm", place={"Ring": "w2"}, schema_paths=[ALARM_SCHEMAS],
                    inputs=["press=1@30"], realtime=True, time_scale=0.1)
    assert r.status == "ok" and 30 <= r.time < 31
    # each ring on w2 at its tick, as its node's clock reads it (messages take time)
    rings = [(e["t"], e["node"]) for e in r.trace.of_kind("note")]
    assert [node for _, node in rings] == ["w2"] * 4
    assert all(k - 0.01 <= t < k + 1 for k, (t, _) in zip((5, 12, 19, 26), rings,
                                                          strict=True)), rings
    assert conforms(src, "Alarm", r.trace).conforms


def test_a_deployment_line_places_and_the_command_line_overrides_it(
        cluster: LocalCluster) -> None:
    src = "//! place Relay = w1\n" + RELAY
    by_line = cluster.run(src, "Pipe")
    assert {e["node"] for e in by_line.trace.of_kind("read") if e["port"] == "x"} == {"w1"}
    moved = cluster.run(src, "Pipe", place={"Relay": "w3"})
    assert {e["node"] for e in moved.trace.of_kind("read") if e["port"] == "x"} == {"w3"}
    assert outcome(by_line) == outcome(moved) == outcome(run(RELAY, "Pipe", schemas=SCHEMAS))


def test_a_run_decided_by_a_remote_instance_names_it_and_its_node(
        cluster: LocalCluster) -> None:
    # the end of the plan is decided by the Button, placed on w1: the explanation of
    # the end names the remote instance, its schema and its node
    src = ALARM_RS.read_text(encoding="utf-8")
    opts: dict[str, Any] = {"inputs": ["press=1@30"]}
    one = run(src, "Alarm", schemas=ALARM_SCHEMAS, **opts)
    two = cluster.run(src, "Alarm", place={"Button": "w1", "Ring": "w2"},
                      schema_paths=[ALARM_SCHEMAS], **opts)
    assert outcome(two) == outcome(one)
    assert one.cause is not None and two.cause is not None
    assert one.cause["by"]["schema"] == "Button" and one.cause["by"]["kind"] == "python"
    by = two.cause["by"]
    assert (by["schema"], by["kind"], by["node"]) == ("Button", "remote", "w1"), two.cause
    assert "Button" in two.reason
