"""Hand-worked LTSs of the operators (docs/semantics.md 3-4, docs/design.md 3-4).

Conventions used in the derivations (see test_primitives.py for the primitives):

* a concurrent composition keeps one slot per connected component port; a transfer on
  a by-name connection of port x is a visible, urgent step labelled ``x.v`` (``A.x.v``
  for an explicit ``connect { A.x -> B.y }``; ``tau`` in an assemblage);
* fan-out: one transfer fills every target (all must be empty); fan-in: any full
  producer may transfer; unconnected same-named same-direction ports merge (one slot);
* a network ends when all components have ended, ok iff all ended ok; ``P ## Q`` ends
  when P ends (Q killed) with P's status; ``P # Q`` ends when either ends, with the
  status of the one that ended of its own accord (ok iff all ok on simultaneous ends);
* a killed process ends abort at once and keeps the bindings it had set;
* ``P ; Q`` starts Q whatever P's status; ``P : Q`` aborts at once if P aborts, and
  passes every binding P made; only bindings some context reads are kept in states
  (design 4), so an ended state carries no binding at the top level;
* ``P :: Q = P : (Q, P :: Q)``, ``P :; Q = P : (Q ; P :; Q)`` (32), (34).

State names in the expected LTSs are mnemonic; the comments say what each one is.
Port domains are ``{0, 1}`` unless a program says otherwise.
"""

from __future__ import annotations

import pytest

from robotschemas.loader import explore_definition
from robotschemas.semantics.analysis import analyse, trace_possible

from .helpers import assert_lts, explore, lts, strongly_equal

BOTH = pytest.mark.parametrize("timed", [False, True], ids=["untimed", "timed"])
SLOT = (None, 0, 1)  # the contents of a {0, 1} slot: empty, 0 or 1


def name(*parts: object) -> str:
    return "/".join("-" if p is None else str(p) for p in parts)


def out_lts(port: str = "b", value: int = 1) -> object:
    """OUT[port, value] alone: write (tau), then the environment reads it."""
    return lts(["o", "f", "e"], [("o", "tau", "f"), ("f", f"{port}!{value}", "e")],
               ok=["f", "e"])


# ============================================================================== ;


@BOTH
def test_seq_starts_q_whatever_p_ended_with(timed: bool) -> None:
    # ABORT ends at once; Q = OUT[b, 1] starts at once (no step of its own)
    assert_lts(explore("ABORT ; OUT[b, 1]", timed).lts, out_lts())
    assert_lts(explore("NULL ; OUT[b, 1]", timed).lts, out_lts())


@BOTH
@pytest.mark.parametrize(("term", "status"), [("NULL ; ABORT", "abort"),
                                              ("ABORT ; NULL", "ok"),
                                              ("ABORT ; ABORT", "abort")])
def test_seq_ends_as_q_ends(term: str, status: str, timed: bool) -> None:
    r = explore(term, timed)
    assert r.lts.num_states == 1 and r.lts.status_name(0) == status


@BOTH
def test_seq_shares_the_port_slot(timed: bool) -> None:
    # p0: first OUT, b empty -> writes b=0; q0: second OUT waits (b full, nothing urgent:
    # time may pass); env reads b!0 -> q: second OUT writes b=1 -> f (ended, b=1) -> e
    edges = [("p0", "tau", "q0"), ("q0", "b!0", "q"), ("q", "tau", "f"), ("f", "b!1", "e")]
    if timed:
        edges.append(("q0", "tick", "q0"))
    expected = lts(["p0", "q0", "q", "f", "e"], edges, ok=["f", "e"])
    assert_lts(explore("OUT[b, 0] ; OUT[b, 1]", timed).lts, expected)


@BOTH
def test_seq_after_a_delay(timed: bool) -> None:
    step = "tick" if timed else "tau"  # untimed: DELAY ends after a lazy step
    expected = lts(["d", "o", "f", "e"],
                   [("d", step, "o"), ("o", "tau", "f"), ("f", "b!1", "e")], ok=["f", "e"])
    assert_lts(explore("DELAY[1] ; OUT[b, 1]", timed).lts, expected)


# ============================================================================== :


def relay_lts(timed: bool) -> object:
    """IN[a]<v> : OUT[b, v], derived by hand.

    w/A: IN waiting, slot a holds A; o/V/A: OUT[b, V] created with V (IN's binding),
    slot a holds A (the environment may write a again, nobody reads it); f/V/A: ended
    ok with b=V and a=A; e/A: ended, b read (the binding v is not kept: nobody reads it).
    """
    states, edges = ["w/-"], []
    for a in (0, 1):
        edges.append(("w/-", f"a?{a}", f"w/{a}"))
        edges.append((f"w/{a}", "tau", f"o/{a}/-"))
    for v in (0, 1):
        for a in SLOT:
            if a is None:
                edges += [(f"o/{v}/-", f"a?{k}", f"o/{v}/{k}") for k in (0, 1)]
            edges.append((name("o", v, a), "tau", name("f", v, a)))
            edges.append((name("f", v, a), f"b!{v}", name("e", a)))
    if timed:
        edges.append(("w/-", "tick", "w/-"))  # only the waiting IN lets time pass
    names = {s for e in edges for s in (e[0], e[2])}
    states += sorted(names - {"w/-"})
    ended = [s for s in states if s[0] in "fe"]
    return lts(states, edges, ok=ended)


@BOTH
def test_precondition_passes_the_value(timed: bool) -> None:
    r = explore("IN[a]<v> : OUT[b, v]", timed)
    assert r.lts.num_states == 18  # 3 + 6 + 6 + 3, see relay_lts
    assert_lts(r.lts, relay_lts(timed))


@BOTH
def test_precondition_passes_bindings_made_anywhere_inside_p(timed: bool) -> None:
    # `IN[a]<v> ; NULL` binds v inside the left of `;`; NULL ends at once, so this is
    # exactly the relay
    assert_lts(explore("(IN[a]<v> ; NULL) : OUT[b, v]", timed).lts, relay_lts(timed))


@BOTH
def test_precondition_passes_bindings_of_a_network(timed: bool) -> None:
    # (36)-style: the network's bindings are both components'
    r = explore("(IN[a]<v>, IN[c]<w>) : OUT[b, v + w]", timed, program="port a, c, b: 0..2")
    g = r.lts
    for v in (0, 1):
        for w in (0, 1):
            assert trace_possible(g, [f"a?{v}", f"c?{w}", f"b!{v + w}"])
            assert trace_possible(g, [f"c?{w}", f"a?{v}", f"b!{v + w}"])
            wrong = (v + w + 1) % 3
            assert not trace_possible(g, [f"a?{v}", f"c?{w}", f"b!{wrong}"])


@BOTH
def test_precondition_binding_reaches_a_nested_q(timed: bool) -> None:
    g = explore("IN[a]<v> : (OUT[b, v] ; OUT[c, 1 - v])", timed).lts
    assert trace_possible(g, ["a?1", "b!1", "c!0"])
    assert trace_possible(g, ["a?0", "b!0", "c!1"])
    assert not trace_possible(g, ["a?0", "b!0", "c!0"])


@BOTH
def test_precondition_abort_rule(timed: bool) -> None:
    # P aborts -> the whole ends abort at once, Q never starts
    r = explore("ABORT : OUT[b, 1]", timed)
    assert r.lts.num_states == 1 and r.lts.status_name(0) == "abort"
    edges = [("r", "tau", "x")] + ([("r", "tick", "r")] if timed else [])
    assert_lts(explore("(RAN ; ABORT) : OUT[b, 1]", timed).lts,
               lts(["r", "x"], edges, abort=["x"]))
    # and with `;` the same P lets Q run
    edges = [("r", "tau", "o"), ("o", "tau", "f"), ("f", "b!1", "e")]
    if timed:
        edges.append(("r", "tick", "r"))
    assert_lts(explore("(RAN ; ABORT) ; OUT[b, 1]", timed).lts,
               lts(["r", "o", "f", "e"], edges, ok=["f", "e"]))


@BOTH
def test_precondition_abort_keeps_what_p_wrote(timed: bool) -> None:
    # P writes b=1 and aborts: the whole aborts, b=1 can still be read; c is never written
    expected = lts(["o", "x1", "x"], [("o", "tau", "x1"), ("x1", "b!1", "x")],
                   abort=["x1", "x"])
    assert_lts(explore("(OUT[b, 1] ; ABORT) : OUT[c, 1]", timed).lts, expected)


@BOTH
def test_precondition_after_ran(timed: bool) -> None:
    edges = [("r", "tau", "o"), ("o", "tau", "f"), ("f", "b!1", "e")]
    if timed:
        edges.append(("r", "tick", "r"))
    assert_lts(explore("RAN : OUT[b, 1]", timed).lts,
               lts(["r", "o", "f", "e"], edges, ok=["f", "e"]))


# ============================================================================= ##


@BOTH
def test_trans_p_ends_first(timed: bool) -> None:
    # OUT ends by its (urgent) write: the whole ends ok, INF is killed
    assert_lts(explore("OUT[b, 1] ## INF", timed).lts, out_lts())


@BOTH
def test_trans_q_ends_first_p_goes_on_alone(timed: bool) -> None:
    # n: both run; i1: OUT ended (b=1), INF alone; i: b read; never ends
    edges = [("n", "tau", "i1"), ("i1", "b!1", "i")]
    if timed:
        edges += [("i1", "tick", "i1"), ("i", "tick", "i")]
    assert_lts(explore("INF ## OUT[b, 1]", timed).lts, lts(["n", "i1", "i"], edges))


@BOTH
@pytest.mark.parametrize(("term", "status"), [("ABORT ## INF", "abort"),
                                              ("NULL ## INF", "ok"),
                                              ("NULL ## ABORT", "ok"),
                                              ("ABORT ## NULL", "abort")])
def test_trans_ends_with_p_status(term: str, status: str, timed: bool) -> None:
    r = explore(term, timed)
    assert r.lts.num_states == 1 and r.lts.status_name(0) == status


def test_trans_q_abort_does_not_matter() -> None:
    # timed: Q aborts at once, P (DELAY[1] ; OUT) goes on alone and ends ok
    expected = lts(["d", "o", "f", "e"],
                   [("d", "tick", "o"), ("o", "tau", "f"), ("f", "b!1", "e")],
                   ok=["f", "e"])
    assert_lts(explore("(DELAY[1] ; OUT[b, 1]) ## ABORT", True).lts, expected)


def test_trans_kills_q_timed() -> None:
    # DELAY[1] ends at tick 1 and kills Q, which would write b only at tick 2
    expected = lts(["n", "e"], [("n", "tick", "e")], ok=["e"])
    assert_lts(explore("DELAY[1] ## (DELAY[2] ; OUT[b, 1])", True).lts, expected)


def test_trans_kills_q_untimed() -> None:
    # P = DELAY[1], Q = DELAY[2] ; OUT[b, 1], all DELAY ends lazy.
    # n: both start; q: Q's DELAY ended, OUT running; p1: Q ended (b=1), P alone;
    # p: b read, P alone; f: P ended with b=1 in the slot; e: ended, b empty.
    # P's end at n or q kills Q before it wrote anything.
    edges = [("n", "tau", "e"), ("n", "tau", "q"), ("q", "tau", "e"), ("q", "tau", "p1"),
             ("p1", "tau", "f"), ("p1", "b!1", "p"), ("p", "tau", "e"), ("f", "b!1", "e")]
    expected = lts(["n", "q", "p1", "p", "f", "e"], edges, ok=["f", "e"])
    assert_lts(explore("DELAY[1] ## (DELAY[2] ; OUT[b, 1])", False).lts, expected)


@BOTH
def test_trans_p_status_with_a_written_value(timed: bool) -> None:
    expected = lts(["o", "x1", "x"], [("o", "tau", "x1"), ("x1", "b!1", "x")],
                   abort=["x1", "x"])
    assert_lts(explore("(OUT[b, 1] ; ABORT) ## INF", timed).lts, expected)


# ============================================================================== #


@BOTH
@pytest.mark.parametrize("term", ["INF # OUT[b, 1]", "OUT[b, 1] # INF"])
def test_bitrans_either_end_ends_the_whole(term: str, timed: bool) -> None:
    assert_lts(explore(term, timed).lts, out_lts())


@BOTH
def test_bitrans_status_of_the_one_that_ended(timed: bool) -> None:
    expected = lts(["o", "x1", "x"], [("o", "tau", "x1"), ("x1", "b!1", "x")],
                   abort=["x1", "x"])
    assert_lts(explore("INF # (OUT[b, 1] ; ABORT)", timed).lts, expected)


@BOTH
@pytest.mark.parametrize(("term", "status"), [("ABORT # NULL", "abort"),
                                              ("NULL # ABORT", "abort"),
                                              ("STOP # NULL", "ok"),
                                              ("NULL # INF", "ok"),
                                              ("INF # ABORT", "abort")])
def test_bitrans_simultaneous_ends_at_creation(term: str, status: str, timed: bool) -> None:
    # both end at once: ok iff both ended ok (design 4)
    r = explore(term, timed)
    assert r.lts.num_states == 1 and r.lts.status_name(0) == status


@pytest.mark.parametrize(("term", "status"), [
    ("DELAY[1] # (DELAY[1 + 0] : ABORT)", "abort"),  # both end at tick 1, one aborts
    ("DELAY[1] # (DELAY[1 + 0] ; NULL)", "ok"),      # both end ok at tick 1
    ("(DELAY[1 + 0] : ABORT) # DELAY[1]", "abort"),
    ("DELAY[1] # (DELAY[2] : ABORT)", "ok"),         # P first
    ("DELAY[2] # (DELAY[1] : ABORT)", "abort"),      # Q first
])
def test_bitrans_ends_at_the_same_tick(term: str, status: str) -> None:
    r = explore(term, True)
    end = "x" if status == "abort" else "e"
    expected = lts(["n", end], [("n", "tick", end)], **{status: [end]})  # type: ignore[arg-type]
    assert_lts(r.lts, expected)


# ======================================================================= networks


@BOTH
def test_network_by_name_connection(timed: bool) -> None:
    # n: both run; s: OUT wrote its (connected) slot; t: the value moved to IN's slot by
    # the visible transfer x.1; e: IN read it, both ended ok. Every running state has an
    # urgent step: no tick. x is connected, so it is not a port of the network.
    expected = lts(["n", "s", "t", "e"],
                   [("n", "tau", "s"), ("s", "x.1", "t"), ("t", "tau", "e")], ok=["e"])
    assert_lts(explore("(OUT[x, 1], IN[x]<v>)", timed).lts, expected)


@BOTH
def test_network_value_flows_on(timed: bool) -> None:
    expected = lts(["n", "s", "t", "q", "f", "e"],
                   [("n", "tau", "s"), ("s", "x.1", "t"), ("t", "tau", "q"),
                    ("q", "tau", "f"), ("f", "b!1", "e")], ok=["f", "e"])
    assert_lts(explore("(OUT[x, 1], IN[x]<v> : OUT[b, v])", timed).lts, expected)


READERS = """
port a: 0..0, x
automaton Rd1(x)() {
    initial s0
    ok s1
    s0 -> s1 : x?v
}
automaton Rd2(x)() {
    initial s0
    ok s1
    s0 -> s1 : x?v
}
automaton Never(x)() {
    initial s0
}
automaton RdA1(a)() {
    initial s0
    ok s1
    s0 -> s1 : a?v
}
automaton RdA2(a)() {
    initial s0
    ok s1
    s0 -> s1 : a?v
}
"""


@BOTH
def test_network_fan_out_one_transfer_fills_every_target(timed: bool) -> None:
    # n: all run; s: OUT wrote; t: ONE transfer x.1 filled both readers' slots;
    # r1/r2: one reader has read; e: both read, all ended ok
    expected = lts(["n", "s", "t", "r1", "r2", "e"],
                   [("n", "tau", "s"), ("s", "x.1", "t"), ("t", "tau", "r1"),
                    ("t", "tau", "r2"), ("r1", "tau", "e"), ("r2", "tau", "e")], ok=["e"])
    assert_lts(explore("(OUT[x, 1], Rd1, Rd2)", timed, READERS).lts, expected)


def test_network_fan_out_waits_until_every_target_is_empty() -> None:
    # Never keeps its copy of 0 forever, so the second value can never be transferred
    g = explore("(OUT[x, 0] ; OUT[x, 1], Rd1, Never)", False, READERS).lts
    assert "x.0" in g.labels
    assert "x.1" not in g.labels
    assert all(g.status_name(s) == "running" for s in range(g.num_states))


@BOTH
def test_network_fan_in(timed: bool) -> None:
    # components O1 = OUT[x, 1], O0 = OUT[x, 0], I = IN[x]<v>; slots (O1's, O0's, I's).
    # State k: (O1, O0, I; slots)
    #  0 (run, run, wait; -,-,-)   1 (end, run, wait; 1,-,-)   2 (run, end, wait; -,0,-)
    #  3 (end, end, wait; 1,0,-)   4 (end, run, wait; -,-,1)   5 (run, end, wait; -,-,0)
    #  6 (end, end, wait; -,0,1)   7 (end, end, wait; 1,-,0)   8 (end, run, end; -,-,-)
    #  9 (run, end, end; -,-,-)    e: all ended ok (a value left in a connected slot is
    #  lost with the network). Every running state has an urgent step: no tick.
    edges = [("0", "tau", "1"), ("0", "tau", "2"), ("1", "tau", "3"), ("1", "x.1", "4"),
             ("2", "tau", "3"), ("2", "x.0", "5"), ("3", "x.1", "6"), ("3", "x.0", "7"),
             ("4", "tau", "6"), ("4", "tau", "8"), ("5", "tau", "7"), ("5", "tau", "9"),
             ("6", "tau", "e"), ("7", "tau", "e"), ("8", "tau", "e"), ("9", "tau", "e")]
    expected = lts([*"0123456789", "e"], edges, ok=["e"])
    assert_lts(explore("(OUT[x, 1], OUT[x, 0], IN[x]<v>)", timed).lts, expected)


@BOTH
def test_network_merges_same_named_outputs(timed: bool) -> None:
    # one slot b for both OUTs: n -> w1 (OUT1 wrote 1, OUT0 waits) -> b!1 -> o0 (OUT0
    # alone) -> writes 0 -> f0 (ended, b=0) -> e; symmetrically w0, o1, f1
    edges = [("n", "tau", "w1"), ("n", "tau", "w0"), ("w1", "b!1", "o0"),
             ("w0", "b!0", "o1"), ("o0", "tau", "f0"), ("o1", "tau", "f1"),
             ("f0", "b!0", "e"), ("f1", "b!1", "e")]
    if timed:  # a write blocked by a full slot is not urgent
        edges += [("w1", "tick", "w1"), ("w0", "tick", "w0")]
    expected = lts(["n", "w1", "w0", "o0", "o1", "f0", "f1", "e"], edges,
                   ok=["f0", "f1", "e"])
    assert_lts(explore("(OUT[b, 1], OUT[b, 0])", timed).lts, expected)


@BOTH
def test_network_merges_same_named_inputs(timed: bool) -> None:
    # one slot a (domain {0}): the environment writes it once and ONE reader takes it
    edges = [("n", "a?0", "n0"), ("n0", "tau", "r2"), ("n0", "tau", "r1"),
             ("r2", "a?0", "r20"), ("r1", "a?0", "r10"), ("r20", "tau", "e"),
             ("r10", "tau", "e")]
    if timed:
        edges += [("n", "tick", "n"), ("r2", "tick", "r2"), ("r1", "tick", "r1")]
    expected = lts(["n", "n0", "r1", "r2", "r10", "r20", "e"], edges, ok=["e"])
    assert_lts(explore("(RdA1, RdA2)", timed, READERS).lts, expected)


@BOTH
def test_network_explicit_connect_is_labelled_by_component(timed: bool) -> None:
    expected = lts(["n", "s", "t", "e"],
                   [("n", "tau", "s"), ("s", "o.x.1", "t"), ("t", "tau", "e")], ok=["e"])
    r = explore("(OUT[x, 1] as o, IN[y]<v> as i) connect { o.x -> i.y }", timed)
    assert_lts(r.lts, expected)


@BOTH
def test_network_explicit_connect_by_schema_name(timed: bool) -> None:
    expected = lts(["n", "s", "t", "e"],
                   [("n", "tau", "s"), ("s", "W.u.1", "t"), ("t", "tau", "e")], ok=["e"])
    program = ("port u, x\nautomaton W()(u) {\n initial s0\n ok s1\n s0 -> s1 : u!1\n}\n"
               + READERS.split("\n", 2)[2])
    r = explore("(W, Rd1) connect { W.u -> Rd1.x }", timed, program)
    assert_lts(r.lts, expected)


def test_network_explicit_fan_out() -> None:
    expected = lts(["n", "s", "t", "r1", "r2", "e"],
                   [("n", "tau", "s"), ("s", "o.x.1", "t"), ("t", "tau", "r1"),
                    ("t", "tau", "r2"), ("r1", "tau", "e"), ("r2", "tau", "e")], ok=["e"])
    r = explore("(OUT[x, 1] as o, IN[y]<v> as i, IN[z]<w> as j) "
                "connect { o.x -> i.y, o.x -> j.z }", False)
    assert_lts(r.lts, expected)


def test_network_connect_map_replaces_by_name() -> None:
    # o.x goes to j only; i's x is then an unconnected input: a port of the network
    g = explore("(OUT[x, 1] as o, IN[x]<v> as i, IN[y]<w> as j) connect { o.x -> j.y }",
                False).lts
    assert "o.x.1" in g.labels and "x.1" not in g.labels
    assert trace_possible(g, ["x?0"]) and trace_possible(g, ["o.x.1", "x?1"])
    assert any(g.status_name(s) == "ok" for s in range(g.num_states))


@BOTH
def test_network_ok_iff_all_ok(timed: bool) -> None:
    r = explore("(NULL, ABORT)", timed)
    assert r.lts.num_states == 1 and r.lts.status_name(0) == "abort"
    # an aborted component does not end the network early
    expected = lts(["o", "x1", "x"], [("o", "tau", "x1"), ("x1", "b!1", "x")],
                   abort=["x1", "x"])
    assert_lts(explore("(OUT[b, 1], ABORT)", timed).lts, expected)
    r = explore("(INF, ABORT)", timed)
    assert [r.lts.status_name(s) for s in range(r.lts.num_states)] == ["running"]


# ===================================================================== assemblages


@BOTH
def test_assemblage_hides_transfers(timed: bool) -> None:
    expected = lts(["n", "s", "t", "e"],
                   [("n", "tau", "s"), ("s", "tau", "t"), ("t", "tau", "e")], ok=["e"])
    assert_lts(explore("[OUT[x, 1], IN[x]<v>]", timed).lts, expected)
    assert_lts(explore("[(OUT[x, 1], IN[x]<v>)]", timed).lts, expected)


@BOTH
@pytest.mark.parametrize(("flat", "nested"), [
    ("[OUT[x, 1], IN[x]<v>]", "[(OUT[x, 1], IN[x]<v>)]"),
    ("[OUT[x, 1] as o, IN[y]<v> as i] connect { o.x -> i.y }",
     "[(OUT[x, 1] as o, IN[y]<v> as i) connect { o.x -> i.y }]"),
    ("[OUT[x, 1], IN[x]<v> : OUT[b, v] as q] expose { q.b as c }",
     "[(OUT[x, 1], IN[x]<v> : OUT[b, v] as q)] expose { q.b as c }"),
    ("[IN[a]<v> as i, OUT[b, 0] ; OUT[b, 1]] expose { i.a as a }",
     "[(IN[a]<v> as i, OUT[b, 0] ; OUT[b, 1])] expose { i.a as a }"),
])
def test_assemblage_of_a_network_is_the_assemblage(flat: str, nested: str,
                                                   timed: bool) -> None:
    # semantics.md 4: [(A, B)] equals [A, B] - [ ] is a pure hiding operation
    assert strongly_equal(explore(flat, timed).lts, explore(nested, timed).lts)


@BOTH
def test_assemblage_hidden_output_fills_once(timed: bool) -> None:
    # b is hidden: OUT fills its slot (tau) and ends; nobody ever reads it
    assert_lts(explore("[OUT[b, 1]]", timed).lts,
               lts(["o", "e"], [("o", "tau", "e")], ok=["e"]))
    # a second write into the full hidden slot waits forever
    edges = [("o", "tau", "w")] + ([("w", "tick", "w")] if timed else [])
    assert_lts(explore("[OUT[b, 0] ; OUT[b, 1]]", timed).lts, lts(["o", "w"], edges))


@BOTH
def test_assemblage_expose_with_renaming(timed: bool) -> None:
    assert_lts(explore("[OUT[b, 1] as o] expose { o.b as c }", timed).lts, out_lts("c"))
    edges = [("w", "d?0", "w0"), ("w", "d?1", "w1"), ("w0", "tau", "e"), ("w1", "tau", "e")]
    if timed:
        edges.append(("w", "tick", "w"))
    r = explore("[IN[a]<v> as i] expose { i.a as d }", timed)
    assert_lts(r.lts, lts(["w", "w0", "w1", "e"], edges, ok=["e"]))


def test_assemblage_hidden_input_is_never_written() -> None:
    assert_lts(explore("[IN[a]<v>]", False).lts, lts(["w"], []))


# ========================================================================= :: :;


def test_async_recurring_grows_and_the_bound_is_inconclusive() -> None:
    # every a starts a fresh OUT[b, v] that waits for b: ever more live instances
    for options, why in [({"max_states": 60}, "state bound"),
                         ({"max_live": 2}, "live-instance bound")]:
        r = explore("IN[a]<v> :: OUT[b, v]", False, **options)
        assert not r.complete
        assert r.reason is not None and why in r.reason
        assert r.frontier
        a = analyse(r)
        assert not a.complete
        # no ok state is reachable (P never aborts, :: never ends) and none is stuck
        # (every state can take an input or a read): nothing found, so inconclusive
        assert a.can_succeed is None and a.can_abort is None
        assert a.can_get_stuck is None and a.must_terminate is None
        assert a.trace_possible is None
        assert analyse(r, trace=["b!0", "b!0", "b!0", "b!0", "b!0", "b!0", "b!0"]
                       ).trace_possible is None


def test_async_recurring_bound_keeps_conclusive_answers() -> None:
    # OUT[b, 0] can end the whole at once: "can succeed" is found despite the bound
    r = explore("(IN[a]<v> :: OUT[b, v]) # OUT[b, 0]", False, max_live=2)
    a = analyse(r)
    assert not r.complete and a.can_succeed is True and a.must_terminate is None
    assert analyse(r, trace=["b!0"]).trace_possible is True


@BOTH
def test_async_recurring_finite_case(timed: bool) -> None:
    # IN[a]<v> :: NULL = IN : (NULL, IN :: NULL): NULL ends at once, so after each read
    # the state is the initial one again (w: waiting, w0/w1: a written)
    edges = [("w", "a?0", "w0"), ("w", "a?1", "w1"), ("w0", "tau", "w"), ("w1", "tau", "w")]
    if timed:
        edges.append(("w", "tick", "w"))
    r = explore("IN[a]<v> :: NULL", timed)
    assert r.complete
    assert_lts(r.lts, lts(["w", "w0", "w1"], edges))
    # (32) literally
    assert strongly_equal(r.lts, explore("IN[a]<v> : (NULL, IN[a]<v> :: NULL)", timed).lts)


def sync_relay_lts(timed: bool) -> object:
    """IN[a]<v> :; OUT[b, v], by hand: w/A/B (IN waiting; slots a, b) and o/V/A/B
    (OUT[b, V] running); 9 + 18 = 27 states, never ends."""
    edges = []
    for a in SLOT:
        for b in SLOT:
            w = name("w", a, b)
            if a is None:
                edges += [(w, f"a?{k}", name("w", k, b)) for k in (0, 1)]
                if timed:
                    edges.append((w, "tick", w))  # IN waits, nothing urgent
            else:
                edges.append((w, "tau", name("o", a, None, b)))  # IN reads a
            if b is not None:
                edges.append((w, f"b!{b}", name("w", a, None)))
    for v in (0, 1):
        for a in SLOT:
            for b in SLOT:
                o = name("o", v, a, b)
                if a is None:
                    edges += [(o, f"a?{k}", name("o", v, k, b)) for k in (0, 1)]
                if b is None:
                    edges.append((o, "tau", name("w", a, v)))  # write, restart P
                else:
                    edges.append((o, f"b!{b}", name("o", v, a, None)))
                    if timed:
                        edges.append((o, "tick", o))  # write blocked: time may pass
    names = sorted({s for e in edges for s in (e[0], e[2])} - {"w/-/-"})
    return lts(["w/-/-", *names], edges)


@BOTH
def test_sync_recurring(timed: bool) -> None:
    r = explore("IN[a]<v> :; OUT[b, v]", timed)
    assert r.complete and r.lts.num_states == 27
    assert_lts(r.lts, sync_relay_lts(timed))
    # (34) literally
    assert strongly_equal(
        r.lts, explore("IN[a]<v> : (OUT[b, v] ; IN[a]<v> :; OUT[b, v])", timed).lts)


# ====================================================================== recursion


@BOTH
def test_recursion_through_a_definition(timed: bool) -> None:
    # X = OUT[b, 1] ; X: e: OUT with b empty; f: OUT waiting, b full (time may pass)
    r = explore_definition("port b\nX = OUT[b, 1] ; X", "X", timed=timed)
    edges = [("e", "tau", "f"), ("f", "b!1", "e")] + ([("f", "tick", "f")] if timed else [])
    assert_lts(r.lts, lts(["e", "f"], edges))


def test_recursion_with_a_parameter() -> None:
    r = explore("X[0]", False, "port b\nX[n] = OUT[b, n] ; X[1 - n]")
    expected = lts(["e0", "f0", "e1", "f1"],
                   [("e0", "tau", "f0"), ("f0", "b!0", "e1"), ("e1", "tau", "f1"),
                    ("f1", "b!1", "e0")])
    assert_lts(r.lts, expected)


@BOTH
def test_recursion_is_the_sync_recurring_operator(timed: bool) -> None:
    r = explore_definition("port a, b\nX = (IN[a]<v> : OUT[b, v]) ; X", "X", timed=timed)
    assert_lts(r.lts, sync_relay_lts(timed))


@BOTH
def test_recursion_through_precondition(timed: bool) -> None:
    # design 4: only needed bindings are kept, so X = IN[a]<v> : X is finite
    r = explore_definition("port a\nX = IN[a]<v> : X", "X", timed=timed)
    edges = [("w", "a?0", "w0"), ("w", "a?1", "w1"), ("w0", "tau", "w"), ("w1", "tau", "w")]
    if timed:
        edges.append(("w", "tick", "w"))
    assert_lts(r.lts, lts(["w", "w0", "w1"], edges))


# ====================================================================== kill (30)

DIAL = """
port a, b
automaton Dial <v> {
    initial s0
    s0 -> s1 : v := 1
}
"""


@BOTH
@pytest.mark.parametrize("op", ["#", "##"])
def test_killed_process_keeps_its_bindings(op: str, timed: bool) -> None:
    # (30): Dial sets v and runs on; IN's end kills it; OUT[b, v] still gets v = 1.
    # If IN ends before Dial set v, v is unbound when OUT is created: OUT aborts and
    # the error is reported (semantics.md 2, design 4).
    r = explore(f"(IN[a]<t> {op} Dial<v>) : OUT[b, v]", timed, DIAL)
    g = r.lts
    assert trace_possible(g, ["a?0", "b!1"], timed=timed)
    assert not trace_possible(g, ["a?0", "b!0"], timed=timed)
    a = analyse(r)
    assert a.can_succeed is True and a.can_abort is True
    assert r.problems


def test_killed_process_keeps_its_bindings_exact() -> None:
    # timed: s0: Dial's step (urgent) sets v=1 -> s1: nothing urgent, tick ends DELAY[1]
    # and kills Dial, keeping v -> o: OUT[b, 1] -> f (b=1) -> e
    expected = lts(["s0", "s1", "o", "f", "e"],
                   [("s0", "tau", "s1"), ("s1", "tick", "o"), ("o", "tau", "f"),
                    ("f", "b!1", "e")], ok=["f", "e"])
    assert_lts(explore("(DELAY[1] # Dial<v>) : OUT[b, v]", True, DIAL).lts, expected)
