"""Definition 7: identical subterms in different components of one concurrent
composition (nested concurrent compositions flattened) denote ONE SI.

What the tests expect comes from docs/semantics.md section 6 ("Definition 7") and docs/design.md
section 5: instances and primitives are compared without their result names (so
``Select[..]<x>`` and ``Select[..]<y>`` are one SI), restrictions made with ``==`` are
never identified, parameters are compared by value (the key is the term plus the values
of its free names), terms in sequence are distinct instances, killing a shared SI from
one context kills it for all, and sharing adds no step, so ``(A, A)`` and ``A`` are
strongly bisimilar.  Most checks are on observable traces, chosen so that sharing and
not sharing give different answers.
"""

from __future__ import annotations

import contextlib

import pytest

from robotschemas.errors import RSError
from robotschemas.semantics.analysis import analyse, trace_possible
from robotschemas.semantics.compile import Compiler
from robotschemas.syntax.check import check_program
from robotschemas.syntax.parser import parse_program, parse_term

from .helpers import PORTS, assert_lts, explore, lts, strongly_equal

BOTH = pytest.mark.parametrize("timed", [False, True], ids=["untimed", "timed"])

PROGRAM = PORTS + """
schema S
schema K <v>
schema Select[phi, n] <x>
Select1<x> == Select[1, 2]<x>
Select2<x> == Select[1, 2]<x>
R1 == RAN
R2 == RAN
"""


def traces(term: str, timed: bool, program: str = PROGRAM) -> object:
    g = explore(term, timed, program).lts

    def possible(*labels: str) -> bool:
        return trace_possible(g, list(labels), timed=False)

    return possible


# ====================================================================== (A, A) = A


RECURSIVE = PROGRAM + """
X = IN[a]<v> : X
Y = (IN[a]<v> : OUT[b, v]) ; Y
"""


def same_as_itself_twice(a: str, timed: bool) -> bool:
    """Whether (A, A) and A are strongly bisimilar (both explorations complete)."""
    both = explore(f"({a}, {a})", timed, RECURSIVE, max_states=3000)
    alone = explore(a, timed, RECURSIVE, max_states=3000)
    assert alone.complete
    return both.complete and strongly_equal(both.lts, alone.lts)


@BOTH
@pytest.mark.parametrize("a", [
    "OUT[b, 1]", "IN[a]<v>", "RAN", "S", "DELAY[2]", "INF", "ABORT",
    "IN[a]<v> : OUT[b, v]", "RAN ; OUT[b, 1]", "OUT[b, 1] ## INF", "(OUT[b, 1], OUT[c, 1])",
    "(OUT[x, 1], IN[x]<v>) ; OUT[b, 1]", "K<v> : OUT[b, v]", "OUT[b, 0] ; OUT[b, 1]",
    "IN[a] :; NULL", "RAN :; OUT[b, 1]", "IN[a] :; OUT[b, 1]", "X", "Y",
])
def test_network_of_a_term_with_itself_is_the_term(a: str, timed: bool) -> None:
    # design 5: sharing adds no step, so (A, A) and A are strongly bisimilar
    assert same_as_itself_twice(a, timed)


@BOTH
@pytest.mark.parametrize("a", ["K<v>", "K<v> ; NULL"])
def test_network_of_a_result_binding_schema_with_itself(a: str, timed: bool) -> None:
    assert same_as_itself_twice(a, timed)


@BOTH
@pytest.mark.parametrize("a", ["IN[a]<v> :; OUT[b, v]", "IN[a]<v> :: NULL",
                               "IN[a]<v> :; NULL"])
def test_network_of_a_recurring_binding_term_with_itself(a: str, timed: bool) -> None:
    assert same_as_itself_twice(a, timed)


@BOTH
@pytest.mark.parametrize("a", ["OUT[b, 1]", "IN[a]<v> : OUT[b, v]", "RAN ; OUT[b, 1]"])
def test_three_copies_are_one(a: str, timed: bool) -> None:
    assert strongly_equal(explore(f"({a}, {a}, {a})", timed, PROGRAM).lts,
                          explore(a, timed, PROGRAM).lts)
    assert strongly_equal(explore(f"({a}, ({a}, {a}))", timed, PROGRAM).lts,
                          explore(a, timed, PROGRAM).lts)


def test_copies_with_connected_ports_are_not_shared_and_a_warning_says_so() -> None:
    # design 5: a subterm is shared only if its ports are ports of every component it
    # occurs in; here x is connected inside each component, so the copies run as
    # distinct SIs and the compiler warns
    model = check_program(parse_program(PORTS)).model
    compiler = Compiler(model)
    compiler.term(parse_term("((OUT[x, 1], IN[x]<v>), (OUT[x, 1], IN[x]<v>))"))
    assert any("Definition 7 not applied" in w for w in compiler.warnings)


# =================================================== RAN : (A, B) = (RAN : A, RAN : B)

A_B = [("OUT[a, 1]", "OUT[b, 1]"), ("IN[c]<v> : OUT[a, v]", "OUT[b, 1]"),
       ("OUT[a, 1] ; OUT[a, 0]", "DELAY[1] ; OUT[b, 1]")]


@BOTH
@pytest.mark.parametrize(("a", "b"), A_B)
@pytest.mark.parametrize("op", [":", ";"])
def test_ran_distributes_over_network_by_definition_7(a: str, b: str, op: str,
                                                      timed: bool) -> None:
    # the paper's section 4: with Definition 7 both RANs are one SI
    left = explore(f"(RAN {op} ({a}), RAN {op} ({b}))", timed, PROGRAM).lts
    right = explore(f"RAN {op} (({a}), ({b}))", timed, PROGRAM).lts
    assert strongly_equal(left, right)


@BOTH
def test_distinct_restrictions_of_ran_do_not_distribute(timed: bool) -> None:
    right = explore("RAN : (OUT[a, 1], OUT[b, 1])", timed, PROGRAM).lts
    distinct = explore("(R1 : OUT[a, 1], R2 : OUT[b, 1])", timed, PROGRAM).lts
    same = explore("(R1 : OUT[a, 1], R1 : OUT[b, 1])", timed, PROGRAM).lts
    assert not strongly_equal(distinct, right)
    assert strongly_equal(same, right)  # the same restriction twice is one SI
    if timed:
        # two RANs: a may be written, time pass, and b be written later
        assert trace_possible(distinct, ["a!1", "tick", "b!1"], timed=True)
        assert not trace_possible(right, ["a!1", "tick", "b!1"], timed=True)
        assert not trace_possible(same, ["a!1", "tick", "b!1"], timed=True)


# ============================================================= Select (21), (22)


@BOTH
def test_select_with_the_same_parameters_is_one_si(timed: bool) -> None:
    # (21): x and y are the same SI's result, so a and b carry the same value
    possible = traces("(Select[1, 2]<x> : OUT[a, x], Select[1, 2]<y> : OUT[b, y])", timed)
    assert possible("a!0", "b!0") and possible("a!1", "b!1")
    assert not possible("a!0", "b!1") and not possible("a!1", "b!0")


@BOTH
@pytest.mark.parametrize("term", [
    "(Select1<x> : OUT[a, x], Select2<y> : OUT[b, y])",          # (22)
    "(Select[1, 2]<x> : OUT[a, x], Select[1, 3]<y> : OUT[b, y])",  # other parameters
])
def test_distinct_selects_choose_independently(term: str, timed: bool) -> None:
    possible = traces(term, timed)
    for v in (0, 1):
        for w in (0, 1):
            assert possible(f"a!{v}", f"b!{w}")


@BOTH
def test_the_same_restriction_twice_is_one_si(timed: bool) -> None:
    possible = traces("(Select1<x> : OUT[a, x], Select1<y> : OUT[b, y])", timed)
    assert possible("a!0", "b!0") and not possible("a!0", "b!1")


# ================================================================ A ; A: two SIs


@BOTH
def test_sequence_outside_any_scope_is_two_instances(timed: bool) -> None:
    possible = traces("OUT[b, 1] ; OUT[b, 1]", timed)
    assert possible("b!1", "b!1") and not possible("b!1", "b!1", "b!1")


@BOTH
@pytest.mark.parametrize("gap", ["RAN ;", "DELAY[1] ;"])
def test_sequence_inside_a_scope_is_two_instances(gap: str, timed: bool) -> None:
    # the first OUT is shared by both components; the creator's component then starts
    # a second OUT[b, 1] after the first has ended: a new SI, a second write
    possible = traces(f"(OUT[b, 1] ; {gap} OUT[b, 1], OUT[b, 1])", timed)
    assert possible("b!1", "b!1")
    assert not possible("b!1", "b!1", "b!1")


@BOTH
@pytest.mark.parametrize(("term", "trace"), [
    ("(OUT[b, 1] ; OUT[b, 1], OUT[b, 1])", ("b!1", "b!1")),
    ("(IN[a]<v> ; IN[a]<w> : OUT[b, w], IN[a]<u>)", ("a?0", "a?1", "b!1")),
])
def test_immediate_sequence_inside_a_scope_is_two_instances(term: str, trace: tuple[str, ...],
                                                            timed: bool) -> None:
    # design 5: the creator's component starting the term again right after the SI
    # ended (no step between) makes a new SI
    assert traces(term, timed)(*trace)


@BOTH
def test_second_activation_outside_the_creator_attaches_to_the_ended_si(timed: bool) -> None:
    # design 5: component 0 creates IN[a]; component 1 activates the same term later
    # (after RAN), in a component that did not create it, so it attaches to the ended
    # SI and ends at once with its outcome: w is the value component 0 read
    possible = traces("(IN[a]<u>, RAN ; IN[a]<w> : OUT[b, w])", timed)
    assert possible("a?0", "b!0")
    assert possible("a?1", "b!1")
    assert not possible("a?0", "a?1", "b!1")


@BOTH
def test_simultaneous_activations_co_create(timed: bool) -> None:
    # design 5: activations in the same step are all "first": both components created
    # the SI, so component 1's later activation is a new SI whichever order the
    # components are written in (the network stays commutative)
    for term in ("(IN[a]<u>, IN[a]<v> ; RAN ; IN[a]<w> : OUT[b, w])",
                 "(IN[a]<v> ; RAN ; IN[a]<w> : OUT[b, w], IN[a]<u>)"):
        possible = traces(term, timed)
        assert possible("a?0", "a?1", "b!1")
        assert not possible("a?0", "b!0")


# ====================================================== attaching after the end


@BOTH
def test_activation_after_the_end_sees_the_outcome(timed: bool) -> None:
    # component 1 reaches IN[a] later: the shared IN has already read a, so the second
    # activation ends at once with the same binding; one write of a feeds both
    possible = traces("(IN[a]<v> : OUT[b, v], DELAY[1] ; IN[a]<w> : OUT[c, w])", timed)
    assert possible("a?0", "b!0", "c!0") and possible("a?1", "c!1", "b!1")
    assert not possible("a?0", "b!0", "a?1", "c!1")
    assert not possible("a?0", "c!1")


# ==================================================================== killing


def test_killing_a_shared_si_kills_it_for_every_context_timed() -> None:
    # DELAY[1] ends at tick 1 and kills IN[a] in its `##`; that IN is shared with
    # component 1, which therefore sees it end (abort) and goes on with `;`:
    # b is written without any a ever being written
    shared = explore("(DELAY[1] ## IN[a]<v>, IN[a]<w> ; OUT[b, 1])", True, PROGRAM).lts
    assert trace_possible(shared, ["tick", "b!1"], timed=True)
    distinct = explore("(DELAY[1] ## IN[c]<v>, IN[a]<w> ; OUT[b, 1])", True, PROGRAM).lts
    assert not trace_possible(distinct, ["tick", "b!1"], timed=True)
    assert trace_possible(distinct, ["tick", "a?0", "b!1"], timed=True)


@BOTH
def test_killing_a_shared_si_aborts_the_other_context(timed: bool) -> None:
    shared = explore("(DELAY[1] ## IN[a]<v>, IN[a]<w> : OUT[b, 1])", timed, PROGRAM)
    assert analyse(shared).can_abort is True
    assert not trace_possible(shared.lts, ["b!1"])
    distinct = explore("(DELAY[1] ## IN[c]<v>, IN[a]<w> : OUT[b, 1])", timed, PROGRAM)
    assert analyse(distinct).can_abort is False
    assert trace_possible(distinct.lts, ["a?1", "b!1"])


def test_killing_a_shared_si_untimed() -> None:
    possible = traces("(DELAY[1] ## IN[a]<v>, IN[a]<w> ; OUT[b, 1])", False)
    assert possible("b!1")


# ========================================================= sharing by value


@BOTH
def test_shared_by_the_values_of_its_free_names(timed: bool) -> None:
    # OUT[c, x] occurs in both components with x bound differently in each: one SI
    # when the values agree (one write of c), two SIs when they differ
    possible = traces("(IN[a]<x> : OUT[c, x], IN[b]<x> : OUT[c, x])", timed)
    assert possible("a?0", "b?1", "c!0", "c!1")
    assert possible("a?0", "b?0", "c!0")
    assert not possible("a?0", "b?0", "c!0", "c!0")
    assert not possible("a?1", "c!1", "b?1", "c!1")


@BOTH
def test_different_names_are_different_terms(timed: bool) -> None:
    # semantics.md 6 compares syntactically identical subterms: OUT[c, x] and OUT[c, y] differ
    possible = traces("(IN[a]<x> : OUT[c, x], IN[b]<y> : OUT[c, y])", timed)
    assert possible("a?0", "b?0", "c!0", "c!0")


# ============================================================== flattening


@BOTH
def test_identical_subterms_inside_trans_in_a_network_are_shared(timed: bool) -> None:
    g = explore("(OUT[b, 1] ## INF, OUT[b, 1] # INF)", timed, PROGRAM).lts
    assert strongly_equal(g, explore("OUT[b, 1]", timed).lts)
    assert not trace_possible(g, ["b!1", "b!1"])


@BOTH
def test_one_input_feeds_both_nested_contexts(timed: bool) -> None:
    possible = traces("((IN[a]<v> : OUT[b, v]) # INF, (IN[a]<w> : OUT[c, w]) ## INF)", timed)
    assert possible("a?1", "b!1", "c!1") and possible("a?0", "c!0", "b!0")
    assert not possible("a?1", "b!1", "a?0", "c!0")


@BOTH
def test_nested_networks_are_flattened(timed: bool) -> None:
    g = explore("((OUT[b, 1], INF), OUT[b, 1])", timed, PROGRAM).lts
    assert trace_possible(g, ["b!1"]) and not trace_possible(g, ["b!1", "b!1"])
    g = explore("[OUT[b, 1], (OUT[b, 1], INF)] expose { OUT.b as b }", timed, PROGRAM).lts
    assert trace_possible(g, ["b!1"]) and not trace_possible(g, ["b!1", "b!1"])


def test_shared_si_ending_both_contexts_in_one_step_untimed() -> None:
    # the one RAN ends: both `:` go on at once, NULL ends ok and ABORT aborts in the same
    # step, so `#` ends abort (ok iff both ended ok)
    expected = lts(["n", "x"], [("n", "tau", "x")], abort=["x"])
    assert_lts(explore("(RAN : NULL) # (RAN : ABORT)", False).lts, expected)


@pytest.mark.parametrize(("term", "status"), [("DELAY[1] # (DELAY[1] : ABORT)", "abort"),
                                              ("DELAY[1] # (DELAY[1] ; NULL)", "ok")])
def test_shared_si_ending_both_contexts_at_one_tick(term: str, status: str) -> None:
    end = "x" if status == "abort" else "e"
    expected = lts(["n", end], [("n", "tick", end)], **{status: [end]})  # type: ignore[arg-type]
    assert_lts(explore(term, True).lts, expected)


@BOTH
@pytest.mark.parametrize("term", ["(IN[a], IN[a] :; IN[a])", "IN[a] ## (IN[a] :; IN[a])"])
def test_shared_si_in_a_zero_time_recurrence_is_reported(term: str, timed: bool) -> None:
    # IN[a] is shared; once it has read a value, component 1 (not its creator) attaches
    # to the ended SI at every activation, so `IN[a] :; IN[a]` restarts itself in zero
    # time.  Design 4: that is reported (RSRuntimeError), it never crashes.
    with contextlib.suppress(RSError):
        explore(term, timed, PROGRAM)


@pytest.mark.parametrize(("tail", "status"), [("ABORT ; (NULL, NULL)", "ok"),
                                              ("ABORT : (ABORT, ABORT)", "abort")])
def test_a_scope_nested_in_a_component_leaves_the_outer_scope_its_own_id(
        tail: str, status: str) -> None:
    # (NULL, NULL) opens a scope of its own while the outer one is being compiled; the
    # outer scope's shared DELAY[1] must still be found (it once was not: no tick ended it)
    e = explore(f"(DELAY[1], DELAY[1], {tail})", timed=True)
    assert_lts(e.lts, lts(["s", "e"], [("s", "tick", "e")], **{status: ["e"]}))


def test_an_activation_after_the_end_is_new_inside_a_nested_scope_too() -> None:
    # OUT[x, 1] is shared by the two components; the ':' then activates it again, once
    # directly and once inside the scope (NULL, ...) of its own: both are new SIs
    # (terms in sequence are distinct instances), so x is written twice either way
    for inner in ("OUT[x, 1]", "((NULL, OUT[x, 1]), (NULL # ABORT))"):
        e = explore(f"((OUT[x, 1] : {inner}), OUT[x, 1])", timed=True)
        assert e.complete
        assert trace_possible(e.lts, ["x!1", "x!1"]), inner


def test_a_network_ended_only_by_kills_from_elsewhere_is_killed_not_aborted() -> None:
    # OUT ends the left '#' ok and kills the shared DELAY[1]; that kills the right side
    # from another context (DELAY, then the shared IN), so the right side did not end of
    # its own accord and the whole ends ok (once, a collapsed network turned the kill
    # into an abort mark)
    e = explore("(DELAY[1] # OUT[x, 1]) # (IN[a]<v>, DELAY[1] # IN[a]<v>)", timed=True)
    tau = e.lts.label_id("tau")
    first = [int(d) for s, a, d in zip(e.lts.src, e.lts.lab, e.lts.dst, strict=True)
             if s == e.lts.initial and a == tau]
    assert [int(e.lts.status[d]) for d in first] == [1]  # ok


@pytest.mark.parametrize("right", ["(ABORT, DELAY[1])", "(ABORT, (NULL, DELAY[1]))",
                                   "(ABORT, ((ABORT ## ABORT), DELAY[1]))"])
def test_a_network_marked_aborted_and_then_killed_from_elsewhere_is_killed(
        right: str) -> None:
    # the right network's ABORT ends at the start, so it runs on as its DELAY[1] marked
    # "aborted"; that DELAY is shared with the left side, whose '#' kills it when OUT
    # ends: the kill ended the right network, which did not end of its own accord, and
    # the whole ends ok (once, the mark turned the kill into an abort)
    e = explore(f"((DELAY[1] # OUT[x, 1]) # {right})", timed=True)
    tau = e.lts.label_id("tau")
    first = [int(d) for s, a, d in zip(e.lts.src, e.lts.lab, e.lts.dst, strict=True)
             if s == e.lts.initial and a == tau]
    assert [int(e.lts.status[d]) for d in first] == [1]  # ok
