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
from robotschemas.viz.web.tree import TreeNode, instance_tree, match_steps, plan_tree

from .helpers import example_run, example_tree


def tree_of(src: str, name: str, **options: object) -> tuple[list[TreeNode], list[dict]]:
    r = run(src, name, **options)  # type: ignore[arg-type]
    model, term = resolve_target(parse_text(src), name, None, results=True)
    return plan_tree(model, term, r.trace.sites), r.trace.events()


def unplaced(nodes: list[TreeNode], events: list[dict]) -> list[dict]:
    """Creations whose place (site, enclosing site) no node of the tree has."""
    keys = {(n.site, n.psite) for n in nodes if n.site is not None}
    site_of: dict[int, int] = {}
    missing = []
    for e in events:
        if e["kind"] == "create":
            site_of[e["id"]] = e["site"]
            key = (e["site"], site_of.get(e["parent"]) if e["parent"] is not None else None)
            if key not in keys:
                missing.append(e)
    return missing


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
    assert [n.psite for n in nodes] == [None, 0, 0, 0, 2, 2, 2, 2]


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
    delays = {sites[n.psite]: n.site for n in nodes
              if n.label == "DELAY[1]" and n.psite is not None}
    assert set(delays) == {"P", "Q"} and delays["P"] != delays["Q"]
    # each DELAY[1] was created inside the instance of its own definition
    site_of = {e["id"]: e["site"] for e in r.trace.of_kind("create")}
    for e in r.trace.of_kind("create"):
        if e["label"] == "DELAY[1]":
            assert e["site"] == delays[sites[site_of[e["parent"]]]]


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
