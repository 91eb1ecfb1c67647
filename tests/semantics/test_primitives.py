"""Hand-worked LTSs of the primitives (docs/semantics.md section 2) and of leaf schemas.

Every expected LTS below is derived by hand from docs/semantics.md and docs/design.md
(sections 3, 4, 6), not copied from the implementation:

* an LTS state is (configuration, slot contents); labels ``p?v`` (environment writes an
  empty input slot), ``q!v`` (environment reads a full output slot), ``tau``, ``tick``;
* a process's own reads and writes of its slots are urgent ``tau`` steps; ``tick`` is
  possible only when no urgent step is enabled (maximal progress); environment moves are
  never urgent;
* an ended process takes no step and no input, but what it left in its output slots can
  still be read (design 3, "After the end"); an ended state has no ``tick``;
* ``RAN`` and, in untimed mode, ``DELAY[t > 0]`` end by a lazy ``tau``;
* ``DELAY[t]`` ends at the ceil(t)-th tick; ``DELAY[t <= 0]`` is ``NULL``.

Port domains default to ``{0, 1}``.
"""

from __future__ import annotations

import pytest

from robotschemas.errors import RSStaticError

from .helpers import assert_lts, explore, lts

BOTH = pytest.mark.parametrize("timed", [False, True], ids=["untimed", "timed"])


# --------------------------------------------------------------- NULL STOP ABORT


@BOTH
@pytest.mark.parametrize("term", ["NULL", "STOP", "DELAY[0]", "DELAY[-1]", "DELAY[0 * 5]"])
def test_ends_ok_at_once(term: str, timed: bool) -> None:
    # one state, already ended ok; no ports, so no environment moves; no tick after the end
    r = explore(term, timed)
    assert_lts(r.lts, lts(["e"], [], ok=["e"]))
    assert r.complete and r.lts.labels == ()


@BOTH
def test_abort_ends_abort_at_once(timed: bool) -> None:
    assert_lts(explore("ABORT", timed).lts, lts(["e"], [], abort=["e"]))


# ------------------------------------------------------------------------ INF


def test_inf_untimed_is_one_running_state_without_moves() -> None:
    assert_lts(explore("INF", False).lts, lts(["i"], []))


def test_inf_lets_time_pass() -> None:
    # INF never ends and has no urgent step: time passes (a tick self-loop)
    assert_lts(explore("INF", True).lts, lts(["i"], [("i", "tick", "i")]))


# ------------------------------------------------------------------------ RAN


def test_ran_untimed_ends_after_one_lazy_step() -> None:
    assert_lts(explore("RAN", False).lts, lts(["r", "e"], [("r", "tau", "e")], ok=["e"]))


def test_ran_timed_may_end_now_or_let_time_pass() -> None:
    # the end step is lazy: it never blocks tick, so any delay >= 0 is possible
    expected = lts(["r", "e"], [("r", "tau", "e"), ("r", "tick", "r")], ok=["e"])
    assert_lts(explore("RAN", True).lts, expected)


# ------------------------------------------------------------------------- IN


@BOTH
def test_in_reads_one_value_and_ends(timed: bool) -> None:
    # w: waiting, slot a empty; w0/w1: the environment has written 0/1 (urgent read
    # enabled, so no tick there); e: ended ok (the ended process takes no more input).
    edges = [("w", "a?0", "w0"), ("w", "a?1", "w1"), ("w0", "tau", "e"), ("w1", "tau", "e")]
    if timed:
        edges.append(("w", "tick", "w"))
    assert_lts(explore("IN[a]<v>", timed).lts, lts(["w", "w0", "w1", "e"], edges, ok=["e"]))


def test_in_offers_every_value_of_the_port_domain() -> None:
    r = explore("IN[a]<v>", False, program="port a: 0..2")
    edges = [("w", f"a?{v}", f"w{v}") for v in range(3)]
    edges += [(f"w{v}", "tau", "e") for v in range(3)]
    assert_lts(r.lts, lts(["w", "w0", "w1", "w2", "e"], edges, ok=["e"]))


def test_in_without_result_name_is_the_same_process() -> None:
    assert_lts(explore("IN[a]", False).lts, lts(
        ["w", "w0", "w1", "e"],
        [("w", "a?0", "w0"), ("w", "a?1", "w1"), ("w0", "tau", "e"), ("w1", "tau", "e")],
        ok=["e"]))


# ------------------------------------------------------------------------ OUT


@BOTH
def test_out_fills_its_slot_then_the_environment_reads(timed: bool) -> None:
    # o: slot b empty, urgent write enabled (no tick); f: ended ok with b=1 still in
    # the slot (readable after the end); e: ended, slot empty.
    expected = lts(["o", "f", "e"], [("o", "tau", "f"), ("f", "b!1", "e")], ok=["f", "e"])
    assert_lts(explore("OUT[b, 1]", timed).lts, expected)


def test_out_evaluates_its_expression() -> None:
    r = explore("OUT[b, 2 * 3 - 4]", False, program="port b: 0..3")
    expected = lts(["o", "f", "e"], [("o", "tau", "f"), ("f", "b!2", "e")], ok=["f", "e"])
    assert_lts(r.lts, expected)


@BOTH
def test_out_with_a_failing_expression_aborts_and_is_reported(timed: bool) -> None:
    # design 4: a run-time error aborts the process that evaluates the expression and
    # is reported as a note; exploration goes on
    r = explore("OUT[b, 1 / 0]", timed)
    assert_lts(r.lts, lts(["e"], [], abort=["e"]))
    assert r.problems and "zero" in r.problems[0][0]


# ---------------------------------------------------------------------- DELAY


def test_delay_2_5_takes_three_ticks() -> None:
    # ceil(2.5) = 3 ticks; a DELAY has nothing urgent, so each state ticks once
    expected = lts(["d3", "d2", "d1", "e"],
                   [("d3", "tick", "d2"), ("d2", "tick", "d1"), ("d1", "tick", "e")],
                   ok=["e"])
    assert_lts(explore("DELAY[2.5]", True).lts, expected)


@pytest.mark.parametrize(("t", "ticks"), [(1, 1), (0.1, 1), (2, 2), (3, 3), (1.01, 2)])
def test_delay_ends_at_the_ceiling_tick(t: float, ticks: int) -> None:
    names = [f"d{k}" for k in range(ticks, 0, -1)] + ["e"]
    edges = [(names[i], "tick", names[i + 1]) for i in range(ticks)]
    assert_lts(explore(f"DELAY[{t}]", True).lts, lts(names, edges, ok=["e"]))


def test_delay_untimed_ends_after_one_lazy_step() -> None:
    expected = lts(["d", "e"], [("d", "tau", "e")], ok=["e"])
    assert_lts(explore("DELAY[2.5]", False).lts, expected)


@BOTH
def test_delay_of_a_non_number_aborts(timed: bool) -> None:
    r = explore('DELAY["x"]', timed)
    assert_lts(r.lts, lts(["e"], [], abort=["e"]))
    assert r.problems


def test_delay_reads_a_parameter() -> None:
    r = explore("W[2]", True, program="W[t] = DELAY[t]")
    expected = lts(["d2", "d1", "e"], [("d2", "tick", "d1"), ("d1", "tick", "e")], ok=["e"])
    assert_lts(r.lts, expected)


# -------------------------------------------------------------- EXISTS / LOCATE

EXISTS_PROGRAM = "schema S\nD = INF"


def test_exists_alone_waits_forever() -> None:
    # no SI of S is alive at the top level: EXISTS can never end
    assert_lts(explore("EXISTS[S]<i>", False, EXISTS_PROGRAM).lts, lts(["w"], []))
    assert_lts(explore("EXISTS[S]<i>", True, EXISTS_PROGRAM).lts,
               lts(["w"], [("w", "tick", "w")]))


@BOTH
@pytest.mark.parametrize("prim", ["EXISTS", "LOCATE"])
def test_exists_ends_when_an_instance_is_alive(prim: str, timed: bool) -> None:
    # S is abstract (design 4): it may end ok or abort at any time (lazy steps).
    # n: (S, EXISTS) - EXISTS is enabled (urgent, so no tick here);
    # so/sa: S ended ok/abort first - EXISTS waits forever (no SI alive);
    # s: EXISTS ended ok, S still running; then S ends ok (e) or abort (x).
    edges = [("n", "tau", "so"), ("n", "tau", "sa"), ("n", "tau", "s"),
             ("s", "tau", "e"), ("s", "tau", "x")]
    if timed:
        edges += [("so", "tick", "so"), ("sa", "tick", "sa"), ("s", "tick", "s")]
    expected = lts(["n", "so", "sa", "s", "e", "x"], edges, ok=["e"], abort=["x"])
    assert_lts(explore(f"(S, {prim}[S]<i>)", timed, EXISTS_PROGRAM).lts, expected)


def test_exists_sees_an_instance_of_a_defined_schema() -> None:
    # timed: the DELAY lets one tick pass before D exists; then EXISTS ends at once
    # (urgent) and D (= INF) runs on alone
    expected = lts(["w", "n", "d"],
                   [("w", "tick", "n"), ("n", "tau", "d"), ("d", "tick", "d")])
    assert_lts(explore("(DELAY[1] ; D, EXISTS[D]<i>)", True, EXISTS_PROGRAM).lts, expected)


def test_exists_does_not_see_inside_an_assemblage() -> None:
    # S runs inside [S] (a scope of its own); at the top level no S is alive
    r = explore("([S], EXISTS[S]<i>)", False, EXISTS_PROGRAM)
    assert not any(r.lts.status_name(s) != "running" for s in range(r.lts.num_states))


def test_exists_sees_its_own_assemblage() -> None:
    r = explore("[S, EXISTS[S]<i>]", False, EXISTS_PROGRAM)
    assert {r.lts.status_name(s) for s in range(r.lts.num_states)} == {"running", "ok",
                                                                        "abort"}


@pytest.mark.parametrize(("term", "found"), [
    ("(S, [EXISTS[S]<i>])", False),            # S is outside EXISTS's assemblage
    ("(U, [S, EXISTS[U]<i>])", False),
    ("[S, EXISTS[S]<i> ## INF]", True),         # ## is no scope: same assemblage
    ("[S ## INF, DELAY[1] ; EXISTS[S]<i>]", True),
])
def test_exists_scope_is_the_innermost_assemblage(term: str, found: bool) -> None:
    # "can succeed" needs EXISTS to end (INF, being killed by it, ends too)
    r = explore(term, True, EXISTS_PROGRAM + "\nschema U")
    assert any(r.lts.status_name(s) == "ok" for s in range(r.lts.num_states)) is found


# ----------------------------------------------------------- basic schemas


@BOTH
def test_abstract_schema_without_ports_may_end_either_way(timed: bool) -> None:
    # design 4: an abstract schema may end ok or abort at any time (lazy)
    edges = [("s", "tau", "e"), ("s", "tau", "x")]
    if timed:
        edges.append(("s", "tick", "s"))
    expected = lts(["s", "e", "x"], edges, ok=["e"], abort=["x"])
    assert_lts(explore("S", timed, "schema S").lts, expected)


BLINK = """
port b
automaton Blink()(b) {
    initial s0
    ok s2
    s0 -> s1 : tick
    s1 -> s2 : b!1
}
"""


def test_automaton_with_a_tick_transition_timed() -> None:
    # s0 -tick-> s1 (the automaton's tick transition); s1 writes b (urgent, no tick);
    # s2 is an ok end with b=1 left in the slot
    expected = lts(["s0", "s1", "f", "e"],
                   [("s0", "tick", "s1"), ("s1", "tau", "f"), ("f", "b!1", "e")],
                   ok=["f", "e"])
    assert_lts(explore("Blink", True, BLINK).lts, expected)


def test_automaton_tick_transitions_are_lazy_steps_untimed() -> None:
    # design 6: untimed mode drops tick; like DELAY, an automaton's tick transition
    # becomes a lazy internal step (it may happen after any number of other steps):
    # s0 -tau-> s1 (the former tick), s1 -tau-> f (writes b), f -b!1-> e
    expected = lts(["s0", "s1", "f", "e"],
                   [("s0", "tau", "s1"), ("s1", "tau", "f"), ("f", "b!1", "e")],
                   ok=["f", "e"])
    assert_lts(explore("Blink", False, BLINK).lts, expected)


def test_unbound_name_is_a_static_error() -> None:
    # semantics.md 5: using an unbound name is a static error where it can be seen statically
    with pytest.raises(RSStaticError):
        explore("OUT[b, v]", False)
    with pytest.raises(RSStaticError):
        explore("IN[a]<v> ; OUT[b, v]", False)  # `;` passes no bindings
