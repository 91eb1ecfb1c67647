"""Properties over generated plans: every kernel run is a behaviour of the semantics,
no task outlives its instance, every instance ends exactly once."""

from __future__ import annotations

import asyncio
import dataclasses

from hypothesis import given, settings
from hypothesis import strategies as st

from robotschemas.kernel import conforms, run, schema
from robotschemas.loader import explore_term
from robotschemas.semantics.analysis import trace_possible
from robotschemas.strategies import closed_terms
from robotschemas.syntax import ast as A
from robotschemas.syntax.interface import term_interface
from robotschemas.syntax.model import Model
from robotschemas.syntax.printer import format_term

from .helpers import assert_each_instance_ends_once

PORTS = "port a, b, x, y\n"
AUTOMATA = PORTS + """\
automaton Tock { initial s0  ok s2  s0 -> s1 : tick  s1 -> s2 : tick }
automaton Pass(a)(x) { initial s0  ok s2  s0 -> s1[v] : a?v  s1[v] -> s2 : x!v }
automaton Flip()(y) { initial s0  s0 -> s1 : tick  s1 -> s0 : y!1  s1 -> s0 : y!0 }
"""
SWAPS = {"INF": A.Instance("Flip"), "NULL": A.Instance("Tock")}


def _with_automata(t: A.Term, picks: list[bool]) -> A.Term:
    """Replace some INF/NULL leaves by instances of the automata above."""
    it = iter(picks)

    def go(t: A.Term) -> A.Term:
        if isinstance(t, A.Primitive) and t.name in SWAPS and t.label is None \
                and next(it, False):
            return SWAPS[t.name]
        if isinstance(t, A.Compose):
            return dataclasses.replace(t, left=go(t.left), right=go(t.right))
        if isinstance(t, A.Network | A.Assemblage):
            return dataclasses.replace(t, components=tuple(go(c) for c in t.components))
        return t

    return go(t)


_EMPTY = Model(A.Program(()))
inputs = st.lists(st.tuples(st.sampled_from("ab"), st.integers(0, 1), st.integers(0, 6)),
                  max_size=4)


def _inputs(t: A.Term, items: list[tuple[str, int, int]]) -> list[str]:
    ins = term_interface(t, _EMPTY).ins
    return [f"{p}={v}@{at}" for p, v, at in items if p in ins]


@settings(max_examples=70)
@given(closed_terms(max_leaves=6), st.lists(st.booleans(), max_size=8),
       st.integers(0, 10_000), inputs)
def test_every_run_of_a_generated_plan_conforms(t: A.Term, picks: list[bool], seed: int,
                                                items: list[tuple[str, int, int]]) -> None:
    t = _with_automata(t, picks)
    text = format_term(t)
    r = run(AUTOMATA, term=text, seed=seed, until=10, inputs=_inputs(t, items),
            max_instant_steps=400)
    assert_each_instance_ends_once(r)
    c = conforms(AUTOMATA, None, r.trace, term=text, max_states=20_000)
    assert c.conforms is not False, f"{text} (seed {seed}): {c.message}"


@settings(max_examples=25)
@given(closed_terms(max_leaves=4, networks=False), st.integers(0, 1000), inputs)
def test_the_checker_agrees_with_the_explored_lts(t: A.Term, seed: int,
                                                  items: list[tuple[str, int, int]]) -> None:
    text = format_term(t)
    r = run(PORTS, term=text, seed=seed, until=6, inputs=_inputs(t, items),
            max_instant_steps=400)
    # small bounds: a tick with n RANs running has 2**n successors
    exp = explore_term(PORTS, text, timed=True, max_states=1_000, max_live=4)
    if not exp.complete:
        return
    c = conforms(PORTS, None, r.trace, term=text, max_states=1_000)
    assert c.conforms is True, c.message
    assert trace_possible(exp.lts, c.labels, timed=True)


def test_a_tampered_trace_is_caught_at_its_first_impossible_step() -> None:
    src = PORTS + "Relay = IN[a]<v> : OUT[x, v]\n"
    r = run(src, "Relay", inputs=["a=1@2"])
    for e in r.trace.events():
        if e["kind"] == "output":
            e["value"] = 0
    c = conforms(src, "Relay", r.trace)
    assert c.conforms is False
    assert c.labels[c.failed_at] == "x!0" and c.time == 2.0
    assert "x!1" in c.possible


def test_a_wrong_final_status_is_caught() -> None:
    src = PORTS + "T = DELAY[2] ; ABORT\n"
    r = run(src, "T")
    r.trace.header["status"] = "ok"
    c = conforms(src, "T", r.trace)
    assert c.conforms is False and "the semantics is then abort" in c.message


# ------------------------------------------------------------------- leaks

@schema("Hold")
async def hold(ctx):
    await asyncio.Event().wait()


@schema("Nap[n]")
async def nap(ctx, n):
    await ctx.sleep(n)


@schema("Stubborn")
async def stubborn(ctx):
    try:
        await asyncio.Event().wait()
    except asyncio.CancelledError:
        await asyncio.sleep(0)  # clean-up that takes a loop turn
        raise


@schema("Chat()(x)")
async def chat(ctx):
    i = 0
    while True:
        await ctx.write("x", i % 2)
        await ctx.sleep(0.5)
        i += 1


PY = PORTS + "schema Hold\nschema Nap[n]\nschema Stubborn\nschema Chat()(x)\n"
LEAVES = ["Hold", "Nap[1]", "Nap[3]", "Stubborn", "Chat", "IN[a]<v>", "NULL", "RAN",
          "DELAY[2]", "ABORT", "INF"]


@st.composite
def python_plans(draw: st.DrawFn, depth: int = 3) -> str:
    if depth == 0 or draw(st.integers(0, 3)) == 0:
        return draw(st.sampled_from(LEAVES))
    op = draw(st.sampled_from(["#", "##", ";", ":", "net", "asm", "::", ":;"]))
    left, right = draw(python_plans(depth - 1)), draw(python_plans(depth - 1))
    if op == "net":
        return f"({left}, {right})"
    if op == "asm":
        return f"[{left}, {right}]"
    if op in ("::", ":;"):
        left = f"(DELAY[1] ; {left})"
    return f"({left} {op} {right})"


@settings(max_examples=60)
@given(python_plans(), st.integers(0, 8), st.integers(0, 1000))
def test_no_task_outlives_its_instance_after_random_kills(plan: str, kill_at: int,
                                                          seed: int) -> None:
    term = f"DELAY[{kill_at}] ## {plan}"  # the kill comes at a random time
    r = run(PY, term=term, schemas=[hold, nap, stubborn, chat], seed=seed, until=12)
    assert r.tasks_alive == 0
    assert_each_instance_ends_once(r)
    ends = {e["id"]: e["t"] for e in r.trace.of_kind("end")}
    for name, finished in r.task_ends.items():
        pid = int(name.rsplit("#", 1)[1])
        assert finished == ends[pid], f"task {name} outlived its instance"


#: the family of tools/conform_campaign.py: few distinct leaves, so identical subterms
#: (Definition 7 sharing) and kills in the same step as ends are common.  150 examples
#: are a broad guard only: the disagreements the campaign found came about twice in
#: 1,000 plans (each one is a regression case in test_operators.py); run the campaign
#: (thousands of plans) after changing how the kernel or the analyser settles a step
_LEAVES = st.sampled_from(["NULL", "ABORT", "INF", "DELAY[1]", "IN[a]<v>", "OUT[x, 1]"])
_OPS = st.sampled_from(["#", "##", ",", ";", ":"])


@st.composite
def _campaign_plans(draw: st.DrawFn, depth: int = 4) -> str:
    """A term of depth at most ``depth``: a leaf with probability 0.3 below the top."""
    if depth == 0 or draw(st.integers(0, 9)) < 3:
        return draw(_LEAVES)
    op = draw(_OPS)
    left, right = draw(_campaign_plans(depth - 1)), draw(_campaign_plans(depth - 1))
    return f"({left}, {right})" if op == "," else f"({left} {op} {right})"


@settings(max_examples=150, deadline=None)
@given(_campaign_plans(), st.integers(0, 1000))
def test_runs_with_shared_parts_and_same_step_kills_conform(text: str, seed: int) -> None:
    inputs = ["a=1@1"] if "IN[a]" in text else []
    r = run(PORTS, term=text, seed=seed, until=5, inputs=inputs)
    assert_each_instance_ends_once(r)
    c = conforms(PORTS, None, r.trace, term=text, max_states=5_000)
    assert c.conforms is not False, f"{text} (seed {seed}): {c.message}"
