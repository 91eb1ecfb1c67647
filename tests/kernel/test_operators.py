"""Every operator and primitive of docs/semantics.md in virtual time: when things start and
end, with which status and bindings, and what a kill does."""

from __future__ import annotations

import pytest

from .helpers import (
    assert_conforms,
    assert_each_instance_ends_once,
    created,
    events,
    go,
    start_end,
)

# ------------------------------------------------------------------ primitives


@pytest.mark.parametrize(("term", "status", "time"), [
    ("NULL", "ok", 0.0),
    ("STOP", "ok", 0.0),
    ("ABORT", "abort", 0.0),
    ("DELAY[3]", "ok", 3.0),
    ("DELAY[2.5]", "ok", 3.0),      # ceil(t) ticks
    ("DELAY[0]", "ok", 0.0),        # DELAY[t <= 0] is NULL
    ("DELAY[-4]", "ok", 0.0),
    ("DELAY[1] ; DELAY[2]", "ok", 3.0),
])
def test_primitives_end_when_the_spec_says(term: str, status: str, time: float) -> None:
    r = go(term)
    assert (r.status, r.time) == (status, time)
    assert_conforms(r)


def test_inf_never_ends_and_lets_time_pass() -> None:
    r = go("INF # DELAY[50]")
    assert (r.status, r.time) == ("ok", 50.0)
    r = go("INF", until=50)  # it idles: time passes to the stop time
    assert (r.status, r.time, r.reason) == ("running", 50.0, "until")
    r = go("(INF, IN[a]<v>)", until=50)  # a port nothing will write: stuck at once
    assert (r.status, r.time) == ("stuck", 0.0)
    r = go("INF")  # no stop time: nothing will ever happen
    assert (r.status, r.time) == ("stuck", 0.0)


def test_in_and_out_wait_for_their_slots() -> None:
    r = go("IN[a]<v> : OUT[b, v * 10]", inputs=["a=3@4"])
    assert (r.status, r.time, r.bindings) == ("ok", 4.0, {"v": 3})
    assert r.outputs == [{"port": "b", "value": 30, "time": 4.0}]
    assert_conforms(r)


def test_out_evaluates_when_created_and_errors_abort_the_process() -> None:
    r = go("OUT[b, 1 / 0]")
    assert r.status == "abort"
    assert [e["message"] for e in events(r, "error")] == ["division by zero"]
    r = go("DELAY[true]")
    assert r.status == "abort" and "DELAY needs a number" in r.errors[0]["message"]


def test_ran_takes_random_whole_ticks_from_the_seed() -> None:
    times = {go("RAN", seed=s).time for s in range(40)}
    assert 0.0 in times and max(times) >= 2 and all(t == int(t) for t in times)
    assert go("RAN", seed=7).time == go("RAN", seed=7).time


def test_exists_binds_a_real_instance_id() -> None:
    r = go("(Light, EXISTS[Light]<i>) # DELAY[3]")
    (light,) = created(r, "Light")
    assert r.bindings["i"] == f"Light#{light['id']}"
    assert r.status == "ok" and r.time == 3.0


def test_exists_looks_in_the_innermost_assemblage_only() -> None:
    # the Light inside the assemblage is not visible outside it, and the other way round
    r = go("([Light, DELAY[1]], EXISTS[Light]<i>) # DELAY[4]")
    assert "i" not in r.bindings
    r = go("(Light, [EXISTS[Light]<i>]) # DELAY[4]")
    assert "i" not in r.bindings
    r = go("([Light, EXISTS[Light]<i>]) connect { } # DELAY[4]")
    assert r.bindings["i"].startswith("Light#")


# ------------------------------------------------------------------ sequence

def test_sequence_ignores_the_status_of_its_left_side() -> None:
    r = go("ABORT ; DELAY[2]")
    assert (r.status, r.time) == ("ok", 2.0)
    r = go("DELAY[2] ; ABORT")
    assert (r.status, r.time) == ("abort", 2.0)


def test_sequence_passes_no_bindings_but_keeps_them() -> None:
    r = go("Set[5]<r> ; Set[6]<w>")
    assert r.bindings == {"r": 5, "w": 6}


def test_precondition_passes_bindings_and_aborts_at_once() -> None:
    r = go("Set[4]<r> : DELAY[r]")
    assert (r.status, r.time, r.bindings) == ("ok", 4.0, {"r": 4})
    r = go("(DELAY[2] ; ABORT) : DELAY[5]")
    assert (r.status, r.time) == ("abort", 2.0)
    assert created(r, "DELAY")[-1]["label"] == "DELAY[2]"  # DELAY[5] never started


def test_paper_16_starts_a_and_b_at_the_same_time() -> None:
    src = """automaton A { initial s0  ok s1  s0 -> s1 : tick }
automaton B { initial s0  ok s1  s0 -> s1 : tick }
T1[t1, t2] = DELAY[t1] ; DELAY[t2] ; A
T2[t1, t2] = DELAY[t1 + t2] ; B
"""
    for t1, t2 in ((1, 2), (3, 4), (0, 5), (2.5, 1)):
        r = go(f"(T1[{t1}, {t2}], T2[{t1}, {t2}])", src)
        (a,), (b,) = created(r, "A"), created(r, "B")
        assert a["t"] == b["t"], (t1, t2)
        assert_conforms(r, src)


# ---------------------------------------------------------- recurring operators

def test_sync_recurring_precondition_runs_one_q_at_a_time() -> None:
    r = go("(IN[a]<v> :; (DELAY[2] ; OUT[b, v])) # DELAY[20]",
           inputs=["a=1@0", "a=0@0.5", "a=1@1"])
    assert [(o["value"], o["time"]) for o in r.outputs] == [(1, 2.0), (0, 4.0), (1, 6.0)]
    assert_conforms(r)


def test_async_recurring_precondition_starts_q_for_every_success() -> None:
    r = go("(IN[a]<v> :: (DELAY[2] ; OUT[x, v])) # DELAY[20]",
           inputs=["a=1@0", "a=0@0.5", "a=1@1"])
    delays = start_end(r, "DELAY")
    assert [s for s, *_ in delays[1:]] == [0.0, 0.5, 1.0]  # the Qs run concurrently
    assert r.time == 20.0


def test_recurring_operators_end_abort_when_p_aborts() -> None:
    r = go("(DELAY[1] ; ABORT) :; NULL")
    assert (r.status, r.time) == ("abort", 1.0)
    # '::' ends only when every copy of Q has ended: the Gate aborts at 2, the first
    # DELAY[10] ends at 10
    r = go("Gate :: DELAY[10]", inputs=["a=1@0", "a=0@2"])
    assert (r.status, r.time) == ("abort", 10.0)
    assert_conforms(r)


def test_zero_time_loops_are_stopped() -> None:
    r = go("Z[0]", "Z[n] = DELAY[n] :; NULL\n")
    assert r.status == "abort" and "restarts itself forever" in r.errors[0]["message"]
    src = "X[t] = DELAY[t] ; X[t]\n"
    r = go("X[0]", src)
    assert r.status == "abort" and "unguarded recursion" in r.errors[0]["message"]


def test_recursion_runs() -> None:
    src = AUTO = "port a, b\nR = IN[a]<v> : OUT[b, v] ; R\n"
    r = go("R # DELAY[10]", src, inputs=["a=1@1", "a=0@2", "a=1@3"])
    assert [o["value"] for o in r.outputs] == [1, 0, 1]
    assert len(created(r, "R")) == 4
    assert_conforms(r, AUTO)


# ------------------------------------------------------ concurrent compositions

def test_network_ends_when_all_end_ok_iff_all_ok() -> None:
    r = go("(DELAY[1], DELAY[3])")
    assert (r.status, r.time) == ("ok", 3.0)
    r = go("(DELAY[1] ; ABORT, DELAY[3])")
    assert (r.status, r.time) == ("abort", 3.0)


def test_network_transfers_are_visible_and_assemblages_hide_them() -> None:
    r = go("(OUT[x, 1], IN[x]<v>)")
    assert [(e["via"], e["visible"]) for e in events(r, "transfer")] == [("x", True)]
    r = go("[OUT[x, 1], IN[x]<v>]")
    assert [e["visible"] for e in events(r, "transfer")] == [False]
    r = go("(OUT[x, 1] as w, IN[y]<v>) connect { w.x -> IN.y }")
    assert [e["via"] for e in events(r, "transfer")] == ["w.x"]
    assert_conforms(r)


def test_fan_out_delivers_one_copy_to_each_input() -> None:
    r = go("(OUT[x, 7], IN[x]<v>, IN[x]<w>)")
    assert r.bindings == {"v": 7, "w": 7}
    assert len(events(r, "transfer")) == 1


def test_fan_in_lets_any_producer_transfer() -> None:
    r = go("(OUT[x, 1], OUT[x, 2], IN[x]<v> ; IN[x]<w>)")
    assert {r.bindings["v"], r.bindings["w"]} == {1, 2}
    assert_conforms(r)


def test_hidden_slots_still_exist() -> None:
    # the second OUT waits: nobody reads the assemblage's hidden x
    r = go("[OUT[x, 1] ; OUT[x, 2]]")
    assert r.status == "stuck"
    assert any("room on port x" in w["waits_for"] for w in r.waiting)


def test_unidirectional_transcondition() -> None:
    r = go("DELAY[2] ## Light")
    assert (r.status, r.time) == ("ok", 2.0)
    assert start_end(r, "Light") == [(0.0, 2.0, "abort", "killed")]
    r = go("(DELAY[2] ; ABORT) ## Light")
    assert r.status == "abort"
    r = go("DELAY[5] ## DELAY[2]")  # Q ends first: P goes on alone
    assert (r.status, r.time) == ("ok", 5.0)


def test_bidirectional_transcondition() -> None:
    r = go("Light # DELAY[2]")
    assert (r.status, r.time) == ("ok", 2.0)
    r = go("(DELAY[2] ; ABORT) # Light")
    assert (r.status, r.time) == ("abort", 2.0)
    # both end in the same tick: ok iff both ok
    r = go("DELAY[2] # (DELAY[1] ; DELAY[1])")
    assert (r.status, r.time) == ("ok", 2.0)
    r = go("DELAY[2] # (DELAY[1] ; DELAY[1] ; ABORT)")
    assert (r.status, r.time) == ("abort", 2.0)
    assert_conforms(r)


def test_kill_ends_the_victim_abort_with_its_bindings_kept() -> None:
    # at tick 3 DELAY ends and Count takes its tick transition; the kill comes before
    # Count's next (urgent) step could record r = 3: it keeps r = 2, as the LTS does
    r = go("DELAY[3] ## Count[10]<r>")
    (count,) = created(r, "Count")
    end = next(e for e in events(r, "end") if e["id"] == count["id"])
    assert (end["status"], end["cause"], end["bindings"]) == ("abort", "killed", {"r": 2})
    assert r.bindings == {"r": 2}
    assert_conforms(r)
    kill = events(r, "kill")[0]
    assert kill["op"] == "##" and count["id"] in kill["victims"]


def test_a_kill_reaches_everything_inside() -> None:
    r = go("DELAY[2] # ((Light, Blink) ; NULL)")
    assert all(e["cause"] == "killed" for e in events(r, "end")
               if e["id"] in {c["id"] for c in created(r, "Light") + created(r, "Blink")})
    assert_each_instance_ends_once(r)


# ---------------------------------------------------------------- Definition 7

def test_identical_terms_in_a_network_are_one_instance() -> None:
    r = go("(Count[3]<r>, Count[3]<w>)")
    assert len(created(r, "Count")) == 1
    assert r.bindings == {"r": 3, "w": 3}
    r = go("(Count[3]<r>, Count[4]<w>)")  # different parameters: two
    assert len(created(r, "Count")) == 2


def test_terms_in_sequence_are_distinct_instances() -> None:
    r = go("(Count[2] ; Count[2], Light) # DELAY[9]")
    assert len(created(r, "Count")) == 2


def test_killing_a_shared_instance_kills_it_for_every_context() -> None:
    # the Light of the left component is the Light of the right one
    r = go("(DELAY[1] ## Light, DELAY[5] ## Light)")
    (light,) = created(r, "Light")
    assert r.time == 5.0 or r.time == 1.0
    assert [e["cause"] for e in events(r, "end") if e["id"] == light["id"]] == ["killed"]
    assert_conforms(r)


def test_definition_7_follows_the_analyser_on_zero_time_kills() -> None:
    # the reference killed in the step that activated it never held the SI (as the
    # analyser normalises after the step), so the other INF runs on
    r = go("(INF ## (ABORT # INF), NULL) connect { }")
    assert r.status == "stuck"
    assert_conforms(r)


@pytest.mark.parametrize(("term", "status"), [
    ("(NULL # ABORT) # ABORT", "abort"),   # the two ABORTs are one SI
    ("(NULL # ABORT) # NULL", "abort"),
    ("NULL # (ABORT # NULL)", "abort"),
    ("(NULL # NULL) # NULL", "ok"),
])
def test_transcondition_waits_for_shared_ends_of_the_same_step(term: str,
                                                               status: str) -> None:
    # a '#' decides only once its scope has normalised: a shared SI that ends in the
    # same step as the other side is a simultaneous end (ok iff both ok), as in the
    # analyser
    r = go(term)
    assert r.status == status
    assert_each_instance_ends_once(r)
    assert_conforms(r)


@pytest.mark.parametrize("term", [
    # a co-creator killed in the step that created the SI kills it for every context:
    # the shared OUT never writes
    "(((ABORT, ABORT) ## OUT[x, 1]), ((OUT[x, 1] # DELAY[1]) ## (NULL ## NULL)))",
    # an activation after the end is a new SI, inside a nested scope too
    "((OUT[x, 1] : ((NULL, OUT[x, 1]), (NULL # ABORT))), OUT[x, 1])",
    # parts ended only by kills from elsewhere did not end of their own accord
    "(DELAY[1] # OUT[x, 1]) # (IN[a]<v>, DELAY[1] # IN[a]<v>)",
    # the inner '#' of the left part decides (ending it, so that B starts with a new
    # reference to the shared DELAY) before the outer scope counts the references to
    # that DELAY: it is not killed, and the plan goes on
    "((((DELAY[1] # OUT[x, 1]) # (OUT[x, 1] ; OUT[x, 1])) ; ((DELAY[1], OUT[x, 1]) ## "
    "(NULL ; OUT[x, 1]))) # (DELAY[1] : ((ABORT ; DELAY[1]) # (NULL ; INF))))",
    # the network ends abort, not KILLED: its '#' part ended of its own accord in the
    # step in which the shared IN was killed (the two DELAYs are one SI too)
    "(((IN[a]<v>, (DELAY[1] # IN[a]<v>)) : ABORT) # DELAY[1])",
    # a network with a part that ended abort, whose last part is then killed from
    # another context, ends KILLED (the analyser's "aborted" mark once said abort)
    "((DELAY[1] # OUT[x, 1]) # (ABORT, ((ABORT ## ABORT), DELAY[1])))",
    # the shared (NULL, NULL) is a scope of its own that ends as it is created, so the
    # right part's DELAY reference comes a round after the left one's (which its '#'
    # then drops): the DELAY is not killed and runs to the tick
    "(((NULL, NULL) ; (ABORT # DELAY[1])), ((ABORT ; (NULL, NULL)) ; DELAY[1]))",
])
def test_definition_7_corner_cases_agree_with_the_analyser(term: str) -> None:
    r = go(term, src="port a, x\n")
    assert_each_instance_ends_once(r)
    assert_conforms(r, src="port a, x\n")
