"""Discrete time (docs/semantics.md section 7, docs/design.md section 6).

* ``tick`` advances every clock by one; it is possible only when no urgent internal step
  is enabled (maximal progress); environment moves are never urgent;
* ``DELAY[t]`` ends at the ceil(t)-th tick after its creation, ``DELAY[t <= 0]`` is NULL;
* ``RAN`` ends by a lazy step (possible at any time, never blocks tick);
* untimed mode has no ``tick`` at all.

The paper's (16): ``T1 = DELAY[t1] ; DELAY[t2] ; A`` and ``T2 = DELAY[t1 + t2] ; B`` started
together start A and B at the same tick.  A and B are replaced by observable writes
``OUT[a, 1]`` and ``OUT[b, 1]``; the tests count, on every path, the ticks taken before
the write of a and before the write of b.
"""

from __future__ import annotations

import pytest

from robotschemas.semantics.analysis import trace_possible

from .helpers import TICK, assert_lts, explore, lts, reachable_by, tick_counts_at

PLANS = """
port a, b
T1[t1, t2] = DELAY[t1] ; DELAY[t2] ; OUT[a, 1]
T2[t1, t2] = DELAY[t1 + t2] ; OUT[b, 1]
"""


# ==================================================================== (16)


@pytest.mark.parametrize(("t1", "t2"), [(1, 2), (2, 1), (0, 3), (3, 0), (2, 2), (1, 1),
                                        (0, 0)])
def test_equation_16_both_last_processes_start_at_the_same_tick(t1: int, t2: int) -> None:
    r = explore(f"(T1[{t1}, {t2}], T2[{t1}, {t2}])", True, PLANS)
    assert r.complete
    # on every path a's slot fills after exactly t1 + t2 ticks, and so does b's
    assert tick_counts_at(r, "a") == {t1 + t2}
    assert tick_counts_at(r, "b") == {t1 + t2}
    g = r.lts
    ticks = [TICK] * (t1 + t2)
    assert trace_possible(g, [*ticks, "a!1", "b!1"], timed=True)
    assert trace_possible(g, [*ticks, "b!1", "a!1"], timed=True)
    if t1 + t2 > 0:
        # neither can be written a tick early
        early = [TICK] * (t1 + t2 - 1)
        assert not trace_possible(g, [*early, "a!1"], timed=True)
        assert not trace_possible(g, [*early, "b!1"], timed=True)
    # no tick can separate the two writes: both are urgent at the same instant
    assert not trace_possible(g, [*ticks, "a!1", TICK, "b!1"], timed=True)
    assert not trace_possible(g, [*ticks, "b!1", TICK, "a!1"], timed=True)


def test_equation_16_shape_of_the_lts() -> None:
    # (T1[1, 2], T2[1, 2]) with A, B = OUT[a, 1], OUT[b, 1]: three ticks (no choice: the
    # DELAYs have nothing urgent, and nothing else runs), then both urgent writes in
    # either order, then the environment reads in any order.
    # t0..t3: after 0..3 ticks; wa/wb: only a/b written; w: both written (the network
    # has ended: ok with both slots full); ra/rb: one read; e: both read
    edges = [("t0", "tick", "t1"), ("t1", "tick", "t2"), ("t2", "tick", "t3"),
             ("t3", "tau", "wa"), ("t3", "tau", "wb"), ("wa", "tau", "w"),
             ("wb", "tau", "w"), ("wa", "a!1", "xa"), ("wb", "b!1", "xb"),
             ("xa", "tau", "rb0"), ("xb", "tau", "ra0"),
             ("w", "a!1", "rb0"), ("w", "b!1", "ra0"), ("rb0", "b!1", "e"),
             ("ra0", "a!1", "e")]
    expected = lts(["t0", "t1", "t2", "t3", "wa", "wb", "xa", "xb", "w", "ra0", "rb0", "e"],
                   edges, ok=["w", "ra0", "rb0", "e"])
    assert_lts(explore("(T1[1, 2], T2[1, 2])", True, PLANS).lts, expected)


def test_equation_16_with_non_integer_delays_follows_the_ceiling_rule() -> None:
    # design 6: DELAY[t] ends at the ceil(t)-th tick.  With t1 = t2 = 1.5, T1 waits
    # ceil(1.5) + ceil(1.5) = 4 ticks and T2 ceil(3) = 3: in discrete time (16) holds
    # only for whole delays (see the report).
    r = explore("(T1[1.5, 1.5], T2[1.5, 1.5])", True, PLANS)
    assert tick_counts_at(r, "a") == {4}
    assert tick_counts_at(r, "b") == {3}


def test_equation_16_untimed_imposes_no_order() -> None:
    # without time both orders of the writes and of the reads are possible
    g = explore("(T1[1, 2], T2[1, 2])", False, PLANS).lts
    assert TICK not in g.labels
    assert trace_possible(g, ["a!1", "b!1"]) and trace_possible(g, ["b!1", "a!1"])


# ======================================================== maximal progress


def has_tick(g: object, state: int) -> bool:
    return any(s == state and lab == TICK for s, lab, _ in g.transitions())  # type: ignore[attr-defined]


def test_no_tick_while_a_write_is_enabled() -> None:
    # (OUT[a, 1], DELAY[1]): the write is urgent, so the tick comes after it
    g = explore("(OUT[a, 1], DELAY[1])", True, PLANS).lts
    assert not has_tick(g, g.initial)
    assert reachable_by(g, [TICK]) == set()
    assert reachable_by(g, ["tau", TICK])  # first the write, then time passes
    assert trace_possible(g, [TICK, "a!1"], timed=True)  # the read may come later


def test_no_tick_while_a_read_or_a_transfer_is_enabled() -> None:
    program = "port a, x"
    g = explore("(IN[a]<v>, INF)", True, program).lts
    # right after the environment wrote a, IN's read is enabled (urgent): no tick there;
    # once it has read, only INF is left and time passes
    for v in (0, 1):
        after = reachable_by(g, [f"a?{v}"])
        assert after and not any(has_tick(g, s) for s in after)
        assert all(has_tick(g, s) for s in reachable_by(g, [f"a?{v}", "tau"]))
    # a connection's transfer is urgent too: the value moves before any time passes
    g = explore("(OUT[x, 1], IN[x]<v> ; INF)", True, program).lts
    assert trace_possible(g, ["x.1", TICK], timed=True)
    assert not trace_possible(g, [TICK, "x.1"], timed=True)


def test_environment_moves_are_not_urgent() -> None:
    # b full and unread: time may pass before the environment reads it
    g = explore("OUT[b, 1] ; INF", True, PLANS).lts
    assert trace_possible(g, [TICK, TICK, "b!1"], timed=True)
    # an input slot may stay empty while time passes
    g = explore("IN[a]<v> : OUT[b, v]", True, PLANS).lts
    assert trace_possible(g, [TICK, TICK, "a?1", "b!1"], timed=True)


def test_a_blocked_write_lets_time_pass() -> None:
    # the second OUT cannot write into the full slot: nothing urgent, tick possible
    g = explore("OUT[b, 0] ; OUT[b, 1]", True, PLANS).lts
    assert trace_possible(g, [TICK, TICK, "b!0", "b!1"], timed=True)
    assert not trace_possible(g, ["b!0", TICK, "b!1"], timed=True)


# ========================================================================= RAN


@pytest.mark.parametrize("k", [0, 1, 2, 5])
def test_ran_lets_any_number_of_ticks_pass(k: int) -> None:
    g = explore("RAN ; OUT[a, 1]", True, PLANS).lts
    assert trace_possible(g, [TICK] * k + ["a!1"], timed=True)


def test_ran_then_delay() -> None:
    # RAN ; DELAY[2] ; A: A starts at least 2 ticks after creation, any time later
    g = explore("RAN ; DELAY[2] ; OUT[a, 1]", True, PLANS).lts
    assert not trace_possible(g, [TICK, "a!1"], timed=True)
    for k in (2, 3, 6):
        assert trace_possible(g, [TICK] * k + ["a!1"], timed=True)


# ======================================================================= DELAY


def test_delay_2_5_takes_three_ticks() -> None:
    g = explore("DELAY[2.5] ; OUT[a, 1]", True, PLANS).lts
    assert trace_possible(g, [TICK] * 3 + ["a!1"], timed=True)
    assert not trace_possible(g, [TICK] * 2 + ["a!1"], timed=True)
    assert not trace_possible(g, [TICK] * 4 + ["a!1"], timed=True)


@pytest.mark.parametrize("zero", ["DELAY[0]", "DELAY[0.0]", "DELAY[1 - 1]", "DELAY[-2]"])
@pytest.mark.parametrize("timed", [False, True])
def test_delay_zero_is_null(zero: str, timed: bool) -> None:
    assert_lts(explore(zero, timed, PLANS).lts, explore("NULL", timed, PLANS).lts)
    assert_lts(explore(f"{zero} ; OUT[a, 1]", timed, PLANS).lts,
               explore("OUT[a, 1]", timed, PLANS).lts)


def test_delays_in_sequence_add_up() -> None:
    g = explore("DELAY[1] ; DELAY[2] ; OUT[a, 1]", True, PLANS).lts
    assert trace_possible(g, [TICK] * 3 + ["a!1"], timed=True)
    assert not trace_possible(g, [TICK] * 2 + ["a!1"], timed=True)


def test_concurrent_delays_share_one_clock() -> None:
    # one tick advances every clock: both DELAY[2] end at tick 2, and the network with
    # them (4 states would be wrong: tick 1 for one and 2 for the other is impossible)
    expected = lts(["t0", "t1", "e"], [("t0", "tick", "t1"), ("t1", "tick", "e")], ok=["e"])
    assert_lts(explore("(DELAY[2], DELAY[2 + 0])", True, PLANS).lts, expected)
    expected = lts(["t0", "t1", "e"], [("t0", "tick", "t1"), ("t1", "tick", "e")], ok=["e"])
    assert_lts(explore("(DELAY[1], DELAY[2])", True, PLANS).lts, expected)


# ================================================================ untimed mode


@pytest.mark.parametrize("term", [
    "INF", "RAN", "DELAY[3]", "IN[a]<v> : OUT[b, v]", "(T1[1, 2], T2[1, 2])",
    "RAN ; DELAY[2] ; OUT[a, 1]", "(OUT[a, 1], DELAY[1])", "OUT[b, 0] ; OUT[b, 1]",
    "DELAY[1] # (DELAY[2] ; OUT[a, 1])", "IN[a]<v> :; OUT[b, v]",
])
def test_untimed_mode_has_no_tick(term: str) -> None:
    assert TICK not in explore(term, False, PLANS).lts.labels


@pytest.mark.parametrize("term", ["INF", "RAN", "DELAY[3]", "OUT[b, 0] ; OUT[b, 1]"])
def test_timed_mode_has_tick(term: str) -> None:
    assert TICK in explore(term, True, PLANS).lts.labels


def test_untimed_delay_may_end_after_any_number_of_steps() -> None:
    # DELAY[5] # OUT-loop: untimed, the DELAY may end before or after any write
    # DELAY[5] ## (two writes): untimed, the DELAY may end (and kill the writer)
    # before the first write, between them or after the second
    g = explore("DELAY[5] ## (OUT[a, 1] ; OUT[a, 0])", False, PLANS).lts

    def ends_ok(path: list[str]) -> bool:
        return any(g.status_name(s) == "ok" for s in reachable_by(g, path))

    assert ends_ok(["tau"])                                  # DELAY first
    assert ends_ok(["tau", "tau"])                           # write 1, DELAY
    assert ends_ok(["tau", "a!1", "tau", "tau"])             # write 1, read, write 0, DELAY
