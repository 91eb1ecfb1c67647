"""Port automata (Definitions 1-3) and the paper's constructions on them.

Expected values are worked out by hand from the paper's definitions (seed section 1.1:
Definition 2's reduced input tuple and free outputs, R and W, Definition 3's
admissible sequences and behaviours) and from docs/semantics.md section 4 for the network rules
(fan-out copies to every empty target in one step, fan-in lets any full producer
transfer, unconnected same-named ports merge).
"""

from __future__ import annotations

import pytest

from robotschemas.automata import (
    PortAutomaton,
    Transition,
    abstract,
    automaton,
    bitranscondition,
    env_reads,
    env_writes,
    from_automaton,
    hide,
    initial_full_states,
    is_admissible,
    is_behaviour,
    network,
    pa_to_lts,
    phi,
    precondition,
    primitive,
    sequential,
    transcondition,
)
from robotschemas.syntax import ast as A
from robotschemas.syntax.parser import parse_program

from .helpers import dump, lts, same

BOTH = pytest.mark.parametrize("timed", [False, True], ids=["untimed", "timed"])

# a relay: in w it reads a (any value v) and goes to (got, v); there it writes b = v
RELAY = PortAutomaton(
    inputs=("a",), outputs=("b",), domains=(("a", (0, 1)), ("b", (0, 1))),
    initial=("w",), ok=frozenset({"done"}), abort=frozenset(),
    transitions=(Transition("w", ("got", 0), reads=(("a", 0),)),
                 Transition("w", ("got", 1), reads=(("a", 1),)),
                 Transition(("got", 0), "done", writes=(("b", 0),)),
                 Transition(("got", 1), "done", writes=(("b", 1),))))

# two inputs read together, an internal step, a literal read, nondeterminism
BOTH_IN = automaton(
    ["a", "c"], ["b"],
    [("s", "t", {"a": 1, "c": 0}, {}),   # reads a = 1 and c = 0 in one step
     ("s", "u", {"a": 1}, {}),           # reads only a = 1
     ("t", "t2"),                        # internal
     ("t", "v", {}, {"b": 1})],
    initial=["s"], ok=["t2", "v", "u"])


def out(port: str, value: int) -> PortAutomaton:
    return primitive("OUT", port=port, value=value)


def inp(port: str, result: str | None = None, values: tuple[int, ...] = (0, 1)
        ) -> PortAutomaton:
    return primitive("IN", port=port, result=result, domains={port: values})


# ==================================================================== Definition 1


def test_definition_1_parts() -> None:
    assert RELAY.inputs == ("a",) and RELAY.outputs == ("b",)
    assert RELAY.final == frozenset({"done"})
    assert set(RELAY.states) == {"w", ("got", 0), ("got", 1), "done"}
    assert RELAY.domain("a") == (0, 1)
    assert RELAY.status("done") == "ok" and RELAY.status("w") == "running"


def test_delta_takes_exactly_the_reduced_input() -> None:
    # delta(q, x-bar) for a reduced input tuple x-bar: only transitions reading exactly it
    assert RELAY.delta("w", {"a": 1}) == [(("got", 1), {})]
    assert RELAY.delta("w", {}) == []
    assert RELAY.delta(("got", 0), {}) == [("done", {"b": 0})]
    assert BOTH_IN.delta("s", {"a": 1, "c": 0}) == [("t", {})]
    assert BOTH_IN.delta("s", {"a": 1}) == [("u", {})]


# ==================================================================== Definition 2


def successors(pa: PortAutomaton, fs: object) -> set[object]:
    return {f for _, f in phi(pa, fs)}  # type: ignore[arg-type]


def test_phi_reads_a_full_input_slot_and_empties_it() -> None:
    assert successors(RELAY, ((1,), "w", (None,))) == {((None,), ("got", 1), (None,))}
    assert successors(RELAY, ((0,), "w", (None,))) == {((None,), ("got", 0), (None,))}


def test_phi_needs_the_input() -> None:
    assert successors(RELAY, ((None,), "w", (None,))) == set()


def test_phi_writes_only_a_free_output() -> None:
    # "for all i, y_i != # implies y-bar_i = #": a full output slot blocks the write
    assert successors(RELAY, ((None,), ("got", 1), (None,))) == {((None,), "done", (1,))}
    assert successors(RELAY, ((None,), ("got", 1), (0,))) == set()


def test_phi_leaves_unread_inputs_alone() -> None:
    # the write step reads nothing: the value waiting in a stays there
    assert successors(RELAY, ((0,), ("got", 1), (None,))) == {((0,), "done", (1,))}


def test_phi_reduced_tuples_and_nondeterminism() -> None:
    # inputs (a, c), output b. With a = 1 and c = 0 both transitions are candidates:
    # one reads both slots, the other only a (c stays)
    assert successors(BOTH_IN, ((1, 0), "s", (None,))) == {
        ((None, None), "t", (None,)), ((None, 0), "u", (None,))}
    # a literal read needs that value
    assert successors(BOTH_IN, ((0, 0), "s", (None,))) == set()
    # an internal step is enabled whatever the slots hold; the write needs b empty
    assert successors(BOTH_IN, ((None, None), "t", (1,))) == {((None, None), "t2", (1,))}
    assert successors(BOTH_IN, ((1, 1), "t", (None,))) == {((1, 1), "t2", (None,)),
                                                           ((1, 1), "v", (1,))}


# ====================================================================== R and W


def test_environment_fills_an_empty_input_slot() -> None:
    moves = env_reads(RELAY, ((None,), "w", (None,)))
    assert moves == [(("a", 0), ((0,), "w", (None,))), (("a", 1), ((1,), "w", (None,)))]
    assert env_reads(RELAY, ((1,), "w", (None,))) == []
    # one move per empty slot and value; the state and the outputs do not change
    moves = env_reads(BOTH_IN, ((None, 1), "s", (0,)))
    assert moves == [(("a", 0), ((0, 1), "s", (0,))), (("a", 1), ((1, 1), "s", (0,)))]
    three = primitive("IN", port="a", domains={"a": (0, 1, 2)})
    assert len(env_reads(three, ((None,), "in", ()))) == 3


def test_environment_empties_a_full_output_slot() -> None:
    assert env_writes(RELAY, ((None,), "done", (1,))) == [(("b", 1),
                                                           ((None,), "done", (None,)))]
    assert env_writes(RELAY, ((None,), "done", (None,))) == []


# ==================================================================== Definition 3

ADMISSIBLE = [((None,), "w", (None,)),      # R: the environment writes a = 1
              ((1,), "w", (None,)),         # phi: read
              ((None,), ("got", 1), (None,)),
              ((None,), "done", (1,)),      # phi: write b
              ((None,), "done", (None,))]   # W: the environment reads b


def test_admissible_sequences() -> None:
    assert is_admissible(RELAY, ADMISSIBLE)
    assert is_admissible(RELAY, ADMISSIBLE[:1])
    assert is_admissible(RELAY, [])


@pytest.mark.parametrize("bad", [
    [((None,), "w", (None,)), ((None,), ("got", 1), (None,))],  # a step without input
    [((1,), "w", (None,)), ((0,), "w", (None,))],              # R only fills empty slots
    [((None,), "done", (None,)), ((None,), "done", (None,))],  # no stuttering step
    [((None,), ("got", 1), (None,)), ((None,), "done", (0,))],  # wrong value written
    [((None,), "done", (1,)), ((None,), "done", (0,))],        # W only empties
])
def test_inadmissible_sequences(bad: list[object]) -> None:
    assert not is_admissible(RELAY, bad)  # type: ignore[arg-type]


@pytest.mark.parametrize(("events", "expected"), [
    ([("in", "a", 1), ("out", "b", 1)], True),
    ([("in", "a", 0), ("out", "b", 0)], True),
    ([("in", "a", 1), ("out", "b", 0)], False),
    ([("out", "b", 1)], False),
    ([], True),
    ([("in", "a", 1), ("in", "a", 0), ("out", "b", 1)], True),   # 0 waits, unread
    ([("in", "a", 1), ("in", "a", 0), ("in", "a", 1)], False),   # a is full
    ([("in", "a", 1), ("out", "b", 1), ("out", "b", 1)], False),
    # Definition 3's R has no condition on the state: an ended automaton's empty input
    # slot can still be written (the LTS of design 3 takes no input after the end)
    ([("in", "a", 0), ("out", "b", 0), ("in", "a", 1)], True),
])
def test_behaviours(events: list[tuple[str, str, int]], expected: bool) -> None:
    assert is_behaviour(RELAY, events) is expected


def test_initial_full_states_are_empty() -> None:
    assert initial_full_states(RELAY) == [((None,), "w", (None,))]
    two = abstract([], [], results=[("r", (0, 1))])
    assert len(initial_full_states(two)) == 2


# ============================================================== basic automata


def test_primitive_automata() -> None:
    null, abort, inf = primitive("NULL"), primitive("ABORT"), primitive("INF")
    assert null.initial[0] in null.ok and abort.initial[0] in abort.abort
    assert inf.final == frozenset() and inf.transitions == ()
    ran = primitive("RAN")
    assert [t.urgent for t in ran.transitions] == [False]  # RAN's end is lazy
    d = primitive("DELAY", delay=2.5)
    assert len(d.ticks) == 3 and d.transitions == ()
    assert primitive("DELAY", delay=0).initial[0] in primitive("DELAY", delay=0).ok
    untimed = primitive("DELAY", delay=2, timed=False)
    assert [t.urgent for t in untimed.transitions] == [False]
    o = out("q", 1)
    assert o.transitions[0].writes == (("q", 1),) and o.transitions[0].urgent


def test_abstract_schema_automaton() -> None:
    pa = abstract(["a"], ["b"], results=[("r", (0, 1))])
    assert len(pa.initial) == 2  # one per result value
    assert all(not t.urgent for t in pa.transitions)
    # from a running state: end ok, end abort, read each a value, write each b value
    run = pa.initial[0]
    assert len([t for t in pa.transitions if t.source == run]) == 2 + 2 + 2
    assert pa.binds(run) == (("r", 0),) or pa.binds(run) == (("r", 1),)


COUNTER = """
automaton Cnt[k]()(b) <r> {
    initial s[k]
    ok done
    abort bad
    s[n] -> s[n - 1] when n > 0 : b!n
    s[n] -> done when n == 0 : r := 7
    s[n] -> bad when n == 0 : tick
}
"""


def test_from_automaton_expands_parameters_guards_and_results() -> None:
    decl = parse_program(COUNTER).statements[0]
    assert isinstance(decl, A.AutomatonDecl)
    pa = from_automaton(decl, {"k": 2}, port_map={"b": "out"})
    assert pa.outputs == ("out",)
    start = ("s", (2,), (None,))
    assert pa.initial == (start,)
    writes = sorted((t.source[1], t.writes) for t in pa.transitions if t.writes)
    assert writes == [((1,), (("out", 1),)), ((2,), (("out", 2),))]
    done = ("done", (), (7,))
    assert done in pa.ok and pa.binds(done) == (("r", 7),)
    assert pa.ticks == ((("s", (0,), (None,)), ("bad", (), (None,))),)
    assert ("bad", (), (None,)) in pa.abort


# ================================================================ constructions


@BOTH
def test_network_fan_out_is_one_transfer(timed: bool) -> None:
    net = network([out("x", 1), inp("x"), inp("x")])
    assert net.inputs == () and net.outputs == ()
    transfers = [t for t in net.transitions if t.label != "tau"]
    assert [t.label for t in transfers] == ["x.1"]
    expected = lts(["n", "s", "t", "r1", "r2", "e"],
                   [("n", "tau", "s"), ("s", "x.1", "t"), ("t", "tau", "r1"),
                    ("t", "tau", "r2"), ("r1", "tau", "e"), ("r2", "tau", "e")], ok=["e"])
    g = pa_to_lts(net, timed=timed)
    assert g.num_states == 6 and same(g, expected), dump(g)


@BOTH
def test_network_fan_in(timed: bool) -> None:
    # (OUT[x, 1], OUT[x, 0], IN[x]) without a result: the 11 states of
    # tests/semantics/test_operators.py::test_network_fan_in
    edges = [("0", "tau", "1"), ("0", "tau", "2"), ("1", "tau", "3"), ("1", "x.1", "4"),
             ("2", "tau", "3"), ("2", "x.0", "5"), ("3", "x.1", "6"), ("3", "x.0", "7"),
             ("4", "tau", "6"), ("4", "tau", "8"), ("5", "tau", "7"), ("5", "tau", "9"),
             ("6", "tau", "e"), ("7", "tau", "e"), ("8", "tau", "e"), ("9", "tau", "e")]
    expected = lts([*"0123456789", "e"], edges, ok=["e"])
    g = pa_to_lts(network([out("x", 1), out("x", 0), inp("x")]), timed=timed)
    assert g.num_states == 11 and same(g, expected), dump(g)


def test_network_fan_out_waits_for_every_target() -> None:
    never = automaton(["x"], [], [], initial=["s"])
    writer = sequential(out("x", 0), out("x", 1))
    g = pa_to_lts(network([writer, inp("x"), never]), timed=False)
    assert "x.0" in g.labels and "x.1" not in g.labels


def test_network_merges_unconnected_same_named_ports() -> None:
    net = network([out("b", 1), out("b", 0)])
    assert net.outputs == ("b",)
    edges = [("n", "tau", "w1"), ("n", "tau", "w0"), ("w1", "b!1", "o0"),
             ("w0", "b!0", "o1"), ("o0", "tau", "f0"), ("o1", "tau", "f1"),
             ("f0", "b!0", "e"), ("f1", "b!1", "e")]
    expected = lts(["n", "w1", "w0", "o0", "o1", "f0", "f1", "e"], edges,
                   ok=["f0", "f1", "e"])
    assert same(pa_to_lts(net, timed=False), expected)
    ins = network([inp("a"), inp("a")])
    assert ins.inputs == ("a",)


def test_network_ends_ok_iff_all_ok() -> None:
    assert network([primitive("NULL"), primitive("ABORT")]).initial[0] in \
        network([primitive("NULL"), primitive("ABORT")]).abort
    both = network([primitive("NULL"), primitive("NULL")])
    assert both.initial[0] in both.ok


def test_hide_makes_everything_internal() -> None:
    net = network([out("x", 1), inp("x")])
    hidden = hide(net, {})
    assert hidden.inputs == () and hidden.outputs == ()
    assert {t.label for t in hidden.transitions} == {"tau"}
    expected = lts(["n", "s", "t", "e"], [("n", "tau", "s"), ("s", "tau", "t"),
                                          ("t", "tau", "e")], ok=["e"])
    assert same(pa_to_lts(hidden, timed=True), expected)


def test_hide_with_renaming() -> None:
    h = hide(out("b", 1), {"b": "c"})
    assert h.outputs == ("c",)
    expected = lts(["o", "f", "e"], [("o", "tau", "f"), ("f", "c!1", "e")], ok=["f", "e"])
    assert same(pa_to_lts(h, timed=False), expected)
    h = hide(inp("a"), {"a": "d"})
    assert h.inputs == ("d",)
    assert {"d?0", "d?1"} <= set(pa_to_lts(h, timed=False).labels)


def test_hidden_slots() -> None:
    # a hidden output fills once; a second write waits forever; a hidden input is never
    # written
    assert same(pa_to_lts(hide(out("b", 1), {}), timed=False),
                lts(["o", "e"], [("o", "tau", "e")], ok=["e"]))
    two = hide(sequential(out("b", 0), out("b", 1)), {})
    assert same(pa_to_lts(two, timed=False), lts(["o", "w"], [("o", "tau", "w")]))
    assert same(pa_to_lts(hide(inp("a"), {}), timed=False), lts(["w"], []))


@BOTH
def test_sequential_starts_q_whatever_p_ended_with(timed: bool) -> None:
    expected = lts(["o", "f", "e"], [("o", "tau", "f"), ("f", "b!1", "e")], ok=["f", "e"])
    for p in (primitive("ABORT"), primitive("NULL")):
        g = pa_to_lts(sequential(p, out("b", 1)), timed=timed)
        assert same(g, expected), dump(g)
    s = sequential(inp("a"), out("b", 1))
    assert s.inputs == ("a",) and s.outputs == ("b",)  # ports: the union
    # the whole ends as Q ends
    assert sequential(primitive("NULL"), primitive("ABORT")).initial[0] in \
        sequential(primitive("NULL"), primitive("ABORT")).abort


def test_sequential_shares_the_slot() -> None:
    # OUT[b, 0] ; OUT[b, 1], timed: the second write waits for the read (tick there)
    edges = [("p0", "tau", "q0"), ("q0", "b!0", "q"), ("q", "tau", "f"), ("f", "b!1", "e"),
             ("q0", "tick", "q0")]
    expected = lts(["p0", "q0", "q", "f", "e"], edges, ok=["f", "e"])
    assert same(pa_to_lts(sequential(out("b", 0), out("b", 1)), timed=True), expected)


def test_precondition_passes_bindings() -> None:
    calls: list[object] = []

    def make_q(binds: tuple[tuple[str, object], ...]) -> PortAutomaton:
        calls.append(binds)
        return out("b", dict(binds)["v"])  # type: ignore[arg-type]

    pa = precondition(inp("a", "v", (0,)), make_q)
    assert calls == [(("v", 0),)]  # one Q per binding of an ok end of P
    # IN[a]<v> : OUT[b, v] with a's domain {0}: w/A: IN waiting (slot a = A);
    # o/A: OUT[b, 0] running; f/A: ended with b = 0; e/A: ended, b read
    edges = [("w-", "a?0", "w0"), ("w0", "tau", "o-"), ("o-", "a?0", "o0"),
             ("o-", "tau", "f-"), ("o0", "tau", "f0"), ("f-", "b!0", "e-"),
             ("f0", "b!0", "e0")]
    expected = lts(["w-", "w0", "o-", "o0", "f-", "f0", "e-", "e0"], edges,
                   ok=["f-", "f0", "e-", "e0"])
    g = pa_to_lts(pa, timed=False)
    assert same(g, expected), dump(g)


def test_precondition_abort_rule() -> None:
    calls: list[object] = []

    def make_q(binds: tuple[tuple[str, object], ...]) -> PortAutomaton:
        calls.append(binds)
        return out("b", 1)

    pa = precondition(primitive("ABORT"), make_q)
    assert calls == []  # Q is never made: P has no ok end
    assert len(pa.initial) == 1 and pa.initial[0] in pa.abort
    # an automaton ending either way: the abort end of P is an abort end of the whole
    p = automaton([], [], [("s", "ok"), ("s", "bad")], initial=["s"], ok=["ok"],
                  abort=["bad"])
    g = pa_to_lts(precondition(p, make_q), timed=False)
    expected = lts(["s", "x", "o", "f", "e"],
                   [("s", "tau", "x"), ("s", "tau", "o"), ("o", "tau", "f"),
                    ("f", "b!1", "e")], ok=["f", "e"], abort=["x"])
    assert same(g, expected), dump(g)


def test_precondition_keeps_the_ports_of_q() -> None:
    def make_q(binds: tuple[tuple[str, object], ...]) -> PortAutomaton:
        return inp("a", "v")

    # P never ends ok, so no Q is built: Q's ports come from the `ports` argument
    # (term_automaton passes the static interface of Q), L^T = L^P u L^Q
    pa = precondition(primitive("INF"), make_q, ports=(("a",), ()))
    assert pa.inputs == ("a",)
    assert precondition(primitive("INF"), make_q).inputs == ()  # nothing to go on


@BOTH
def test_transcondition(timed: bool) -> None:
    inf = primitive("INF")
    p_first = pa_to_lts(transcondition(out("b", 1), inf), timed=timed)
    assert same(p_first, lts(["o", "f", "e"], [("o", "tau", "f"), ("f", "b!1", "e")],
                             ok=["f", "e"]))
    # Q ends first: P goes on alone, never ends
    edges = [("n", "tau", "i1"), ("i1", "b!1", "i")]
    if timed:
        edges += [("i1", "tick", "i1"), ("i", "tick", "i")]
    assert same(pa_to_lts(transcondition(inf, out("b", 1)), timed=timed),
                lts(["n", "i1", "i"], edges))
    assert transcondition(primitive("ABORT"), inf).initial[0] in \
        transcondition(primitive("ABORT"), inf).abort
    ok_first = transcondition(primitive("NULL"), primitive("ABORT"))
    assert ok_first.initial[0] in ok_first.ok  # P's status, Q's does not matter


def test_transcondition_kills_q_and_keeps_its_bindings() -> None:
    # P = DELAY[1] ends at tick 1 and forces Q (which set r = 1 at once and waits) to
    # abort: the end state carries Q's binding
    q = automaton([], [], [("s0", "s1")], initial=["s0"], bindings={"s1": {"r": 1}})
    t = transcondition(primitive("DELAY", delay=1), q)
    g = pa_to_lts(t, timed=True)
    assert same(g, lts(["s0", "s1", "e"], [("s0", "tau", "s1"), ("s1", "tick", "e")],
                       ok=["e"])), dump(g)
    # (the automaton also has an end with no binding, for a tick before Q's step; the
    # urgent step makes it unreachable in the LTS)
    assert (("r", 1),) in [t.binds(e) for e in t.ok]
    delayed = transcondition(primitive("DELAY", delay=1),
                             sequential(primitive("DELAY", delay=2), out("b", 1)))
    assert same(pa_to_lts(delayed, timed=True), lts(["n", "e"], [("n", "tick", "e")],
                                                     ok=["e"]))


def test_bitranscondition() -> None:
    inf = primitive("INF")
    expected = lts(["o", "f", "e"], [("o", "tau", "f"), ("f", "b!1", "e")], ok=["f", "e"])
    assert same(pa_to_lts(bitranscondition(inf, out("b", 1)), timed=False), expected)
    assert same(pa_to_lts(bitranscondition(out("b", 1), inf), timed=False), expected)
    both = bitranscondition(primitive("ABORT"), primitive("NULL"))
    assert both.initial[0] in both.abort  # simultaneous: ok iff both ok
    both = bitranscondition(primitive("NULL"), primitive("STOP"))
    assert both.initial[0] in both.ok
    # simultaneous ends at one tick
    d1 = primitive("DELAY", delay=1)
    then_abort = sequential(primitive("DELAY", delay=1), primitive("ABORT"))
    g = pa_to_lts(bitranscondition(d1, then_abort), timed=True)
    assert same(g, lts(["n", "x"], [("n", "tick", "x")], abort=["x"])), dump(g)


def test_pa_to_lts_of_in() -> None:
    # IN with a result: its two ends carry different bindings (v = 0, v = 1)
    g = pa_to_lts(inp("a", "v"), timed=True)
    assert g.num_states == 5
    assert sorted(g.labels) == ["a?0", "a?1", "tau", "tick"]
    expected = lts(["w", "w0", "w1", "e0", "e1"],
                   [("w", "a?0", "w0"), ("w", "a?1", "w1"), ("w0", "tau", "e0"),
                    ("w1", "tau", "e1"), ("w", "tick", "w")], ok=["e0", "e1"])
    assert same(g, expected)


def test_pa_to_lts_several_initial_states_hang_below_a_creation_step() -> None:
    g = pa_to_lts(abstract([], [], results=[("r", (0, 1))]), timed=False)
    # creating -tau-> run(0) | run(1); each ends ok or abort
    expected = lts(["c", "r0", "r1", "o0", "a0", "o1", "a1"],
                   [("c", "tau", "r0"), ("c", "tau", "r1"), ("r0", "tau", "o0"),
                    ("r0", "tau", "a0"), ("r1", "tau", "o1"), ("r1", "tau", "a1")],
                   ok=["o0", "o1"], abort=["a0", "a1"])
    assert same(g, expected)
