"""The plan tree and how it is tied to the places of a trace."""

from __future__ import annotations

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from robotschemas.kernel import run
from robotschemas.kernel.demo import EXAMPLES
from robotschemas.loader import parse_text, resolve_target
from robotschemas.strategies import closed_terms
from robotschemas.syntax.interface import term_interface
from robotschemas.syntax.printer import format_term
from robotschemas.viz.web.tree import (
    TreeNode,
    activations,
    instance_tree,
    match_steps,
    plan_tree,
)

from .helpers import ROBOTS, example_run, example_tree


def tree_of(src: str, name: str, **options: object) -> tuple[list[TreeNode], list[dict]]:
    r = run(src, name, **options)  # type: ignore[arg-type]
    model, term = resolve_target(parse_text(src), name, None, results=True)
    return plan_tree(model, term, r.trace.sites), r.trace.events()


def unplaced(nodes: list[TreeNode], events: list[dict]) -> list[dict]:
    """Creations that no node of the tree has; and every one that a node has is in the
    right place: the sites of its enclosing instances are those of the node's
    enclosing instance nodes (recursive copies stand for their alias)."""
    node_of, missing = activations(nodes, events)
    creates = {e["id"]: e for e in events if e["kind"] == "create"}
    for pid, found in node_of.items():
        chain = []
        up = creates[pid]["parent"]
        while up is not None:
            chain.append(creates[up]["site"])
            up = creates[up]["parent"]
        for nid in found:
            assert nodes[nid].site == creates[pid]["site"]
            mine = []
            at = nodes[nid].up
            while at is not None:
                mine.append(nodes[at].site)
                at = nodes[at].up
            # a node below a recursive copy stands for every deeper level of it
            assert chain[:len(mine)] == mine or _recursive(nodes, nid), (creates[pid], nid)
    return missing


def _recursive(nodes: list[TreeNode], nid: int) -> bool:
    at = nodes[nid].up
    while at is not None:
        if any(n.alias == at for n in nodes):
            return True
        at = nodes[at].up
    return False


@pytest.mark.parametrize("name", [ex.name for ex in EXAMPLES])
def test_every_creation_of_the_examples_has_its_node(name: str) -> None:
    _, r = example_run(name)
    nodes = example_tree(name)
    assert unplaced(nodes, r.trace.events()) == []
    sites = r.trace.sites
    for n in nodes:
        if n.site is not None:
            # a node holds the place whose text it has
            assert sites[n.site] == format_term_of_site(n), n


def format_term_of_site(n: TreeNode) -> str:
    from robotschemas.syntax.parser import parse_term
    from robotschemas.viz.web.tree import site_text

    t = parse_term(n.text)
    assert not hasattr(t, "op")
    return site_text(t)  # type: ignore[arg-type]


def test_the_tree_has_operators_and_the_bodies_of_definitions() -> None:
    nodes = example_tree("servo")
    shape = [(n.kind, n.label, n.parent) for n in nodes]
    assert shape == [
        ("def", "Servo", None), ("op", "##", 0), ("inst", "Settled[1, 0.005]", 1),
        ("def", "Joint[1]", 1), ("asm", "[ ]", 3), ("inst", "Jpos[i]()(x)", 4),
        ("inst", "Jset(s, x)(u)", 4), ("inst", "Jmot[i](u)()", 4)]
    assert [n.up for n in nodes] == [None, 0, 0, 0, 3, 3, 3, 3]


def test_one_shared_si_is_one_place_for_both_of_its_terms() -> None:
    # (25): the two Button<t> are one SI (Definition 7)
    nodes = example_tree("machine-25")
    buttons = [n for n in nodes if n.label == "Button<t>"]
    assert len(buttons) == 2 and buttons[0].site == buttons[1].site is not None
    assert buttons[0].results == ("t",)


def test_a_sequence_of_equal_terms_gives_distinct_places() -> None:
    nodes, events = tree_of("port a\nT = DELAY[1] ; DELAY[1] ; IN[a]<v>", "T",
                            inputs=["a=1@3"])
    delays = [n for n in nodes if n.label == "DELAY[1]"]
    assert [n.site for n in delays] == [1, 2]
    assert unplaced(nodes, events) == []


def test_equal_texts_in_two_bodies_get_each_their_place() -> None:
    src = "port a\nP = DELAY[1] ; NULL\nQ = DELAY[1] ; ABORT\nT = P ; Q"
    r = run(src, "T")
    model, term = resolve_target(parse_text(src), "T", None, results=True)
    nodes, sites = plan_tree(model, term, r.trace.sites), r.trace.sites
    assert unplaced(nodes, r.trace.events()) == []
    delays = {nodes[n.up].label: n.site for n in nodes
              if n.label == "DELAY[1]" and n.up is not None}
    assert set(delays) == {"P", "Q"} and delays["P"] != delays["Q"]
    # each DELAY[1] was created inside the instance of its own definition
    site_of = {e["id"]: e["site"] for e in r.trace.of_kind("create")}
    for e in r.trace.of_kind("create"):
        if e["label"] == "DELAY[1]":
            assert e["site"] == delays[sites[site_of[e["parent"]]]]


def test_each_use_of_a_definition_has_its_own_runs() -> None:
    # Acquire (11): Fetch is used for a cup, a box and a ball; the Locate under each
    # Fetch node runs only inside that Fetch
    nodes = example_tree("acquire")
    _, r = example_run("acquire")
    node_of, missing = activations(nodes, r.trace.events())
    assert missing == []
    labels = {e["id"]: e["label"] for e in r.trace.of_kind("create")}
    parents = {e["id"]: e["parent"] for e in r.trace.of_kind("create")}
    for pid, found in node_of.items():
        if labels[pid].startswith("Locate"):
            fetch = parents[parents[pid]]  # Locate <- Acquire <- Fetch
            for nid in found:
                owner = nodes[nodes[nid].up].up
                assert nodes[owner].label == labels[fetch]


def test_recursion_is_expanded_once_below_itself() -> None:
    nodes = example_tree("sleeper-30")
    inner = [n for n in nodes if n.label == "Sleeper30"]
    assert len(inner) == 3  # the root, its recursive call, and that one's call
    assert inner[2].note.startswith("recursive") and inner[1].note == ""
    _, r = example_run("sleeper-30")
    assert unplaced(nodes, r.trace.events()) == []


def test_the_fallback_tree_nests_places_by_their_enclosing_instance() -> None:
    _, r = example_run("servo")
    nodes = instance_tree(r.trace.events(), r.trace.sites)
    assert [(n.label, n.parent) for n in nodes] == [
        ("Servo", None), ("Settled[1, 0.005]", 0), ("Joint[1]", 0), ("Jpos[i]", 2),
        ("Jset", 2), ("Jmot[i]", 2)]
    assert unplaced(nodes, r.trace.events()) == []


def test_steps_find_the_node_of_their_subterm() -> None:
    nodes = example_tree("machine-24")
    found = match_steps(nodes, ["Light", "DELAY[t]", "Button<t> : (DELAY[t] ## Light)",
                                "Nothing", "DELAY"])
    labels = [nodes[i].label if i is not None else None for i in found]
    assert labels == ["Light", "DELAY[t]", ":", None, "DELAY[t]"]


_OPS = st.sampled_from([";", ":", "#", "##", ","])


@settings(max_examples=40)
@given(closed_terms(4), closed_terms(4), closed_terms(3), _OPS, _OPS,
       st.integers(0, 3))
def test_generated_plans_place_every_creation(p: object, q: object, t: object, op1: str,
                                              op2: str, seed: int) -> None:
    def join(op: str, a: str, b: str) -> str:
        return f"({a}, {b})" if op == "," else f"({a}) {op} ({b})"

    body = join(op1, "P", join(op2, format_term(t), "Q"))  # type: ignore[arg-type]
    src = (f"port a, b, x, y\nP = {format_term(p)}\nQ = {format_term(q)}\n"  # type: ignore[arg-type]
           f"T = {body}")
    model, term = resolve_target(parse_text(src), "T", None)
    ins = term_interface(term, model).ins
    inputs = [i for i in ("a=1@0", "b=0@1", "a=0@2") if i[0] in ins]
    nodes, events = tree_of(src, "T", inputs=inputs, seed=seed, until=6, max_events=20_000,
                            max_instant_steps=20_000)
    assert unplaced(nodes, events) == []


def test_places_that_do_not_match_are_not_guessed() -> None:
    from robotschemas.viz.web.data import PlanSource, tree_for
    from robotschemas.viz.web.tree import PlacesUnknown

    ex, r = example_run("machine-24")
    model, term = resolve_target(parse_text((ROBOTS / ex.plan).read_text()), ex.definition,
                                 None, results=True)
    with pytest.raises(PlacesUnknown):
        plan_tree(model, term, [*r.trace.sites, "Extra"])
    # a trace without places (a counterexample) gets the plan with no sites at all
    assert {n.site for n in plan_tree(model, term, None)} == {None}
    header = dict(r.trace.header, sites=["Machine24", "Light", "Button", "DELAY[t]"])
    nodes, note = tree_for(header, r.trace.events(), PlanSource(
        str(ROBOTS / ex.plan), (ROBOTS / ex.plan).read_text()))
    assert note.startswith("the program could not be used (the plan's places are not")
    # the places the trace names, under its own (edited) texts
    assert len(nodes) == 4 and all(n.kind == "inst" for n in nodes)
    assert [n.label for n in nodes] == [header["sites"][n.site] for n in nodes]
