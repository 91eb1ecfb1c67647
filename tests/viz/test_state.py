"""What the page must show at a selected event (the rule the browser tests check)."""

from __future__ import annotations

from robotschemas.kernel import run
from robotschemas.loader import parse_text, resolve_target
from robotschemas.viz.web.state import cex_event_index, end_status, state_at
from robotschemas.viz.web.tree import plan_tree

from .helpers import example_run, example_tree


def states(src: str, name: str, **options: object) -> tuple[list, list, str]:
    r = run(src, name, **options)  # type: ignore[arg-type]
    model, term = resolve_target(parse_text(src), name, None, results=True)
    return plan_tree(model, term, r.trace.sites), r.trace.events(), r.status


def by_label(nodes: list, s: object) -> dict[str, str]:
    return {n.label: s.status[n.id] for n in nodes if n.id in s.status}  # type: ignore[attr-defined]


def test_statuses_follow_creations_and_ends() -> None:
    nodes, events, status = states("port a\nT = DELAY[1] ; IN[a]<v> # INF", "T",
                                   inputs=["a=1@3"])
    first = [i for i, e in enumerate(events) if e["kind"] == "create"]
    at = by_label(nodes, state_at(events, nodes, first[1], status))
    assert at == {"T": "running", "DELAY[1]": "running", "IN[a]<v>": "not-started",
                  "INF": "not-started"}
    last = by_label(nodes, state_at(events, nodes, len(events) - 1, status))
    # IN ends by itself, so # kills INF
    assert last == {"T": "ok", "DELAY[1]": "ok", "IN[a]<v>": "ok", "INF": "killed"}


def test_a_stuck_run_shows_its_waiting_processes_stuck() -> None:
    nodes, events, status = states("port a, b\nT = IN[a]<v> : OUT[b, v] ; IN[a]<w>", "T",
                                   inputs=["a=1@1"])
    assert status == "stuck"
    last = by_label(nodes, state_at(events, nodes, len(events) - 1, status))
    assert last == {"T": "stuck", "IN[a]<v>": "ok", "OUT[b, v]": "ok", "IN[a]<w>": "stuck"}
    assert end_status("stopped", "stopped", "running") == "stopped"


def test_a_place_runs_while_any_of_its_copies_runs() -> None:
    # (36): copies of AssembleWith overlap under ::
    nodes = example_tree("trays-36")
    _, r = example_run("trays-36")
    events = r.trace.events()
    (node,) = [n for n in nodes if n.label == "AssembleWith[t, r]"]
    ends = [i for i, e in enumerate(events) if e["kind"] == "end" and e["id"] in {
        c["id"] for c in events if c["kind"] == "create" and c["name"] == "AssembleWith"}]
    first_end = ends[0]
    s = state_at(events, nodes, first_end, r.status)
    assert s.status[node.id] == "running"  # the other copy still runs
    assert s.bindings[node.id] == {}


def test_ports_show_the_last_value_that_passed() -> None:
    nodes, events, status = states("port a: 0..3, b: 0..3\nT = IN[a]<v> :; OUT[b, v]", "T",
                                   inputs=["a=1@1", "a=2@2"], until=3)
    in_node = next(n for n in nodes if n.label == "IN[a]<v>")
    out_node = next(n for n in nodes if n.label == "OUT[b, v]")
    reads = [i for i, e in enumerate(events) if e["kind"] == "read"]
    s = state_at(events, nodes, reads[1], status)
    assert s.ports == {"in.a": 2, f"n{in_node.id}.a": 2, "out.b": 1,
                       f"n{out_node.id}.b": 1}
    assert s.bindings[in_node.id] == {"v": 1}  # the second IN has not ended yet


def test_a_counterexamples_steps_point_at_their_events() -> None:
    assert cex_event_index(["tau", "tick", "a?1", "tau", "b!1"]) == [-1, -1, 0, 0, 1]
