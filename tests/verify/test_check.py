"""Every operator and pattern against verdicts derived by hand, on small plans, timed
and untimed; bounds, inconclusive verdicts, zero-time cycles.

The plans (docs/properties.md works through ``Once``):

* ``Once = IN[a]<v> : OUT[b, v]``.  Untimed its runs are ``a?v, tau, [a?w], tau,
  [a?w], b!v`` and then the end: the first ``tau`` is IN taking the value, the second
  OUT writing it; ``a`` stays an input of the plan until the end, so the environment
  may write it once more (nobody reads that value).  Timed, ``tick`` is possible
  wherever no process step is (before ``a?v``); after the end there is no time, so the
  environment's read ``b!v`` is the only move.
* ``Pulse = DELAY[2] ; OUT[b, 1]``: timed ``tick, tick, tau, b!1``; untimed the delay
  ends by a ``tau`` of its own.
* ``Echo = IN[a]<v> :; OUT[b, v]``: a relay for ever.
* ``StuckP = IN[a]<v> : (OUT[b, v] ; INF)``: INF never ends and, untimed, takes no step:
  once ``b`` is read and ``a`` written (nobody reads it) nothing can happen.
* ``Steps = OUT[s, 1] ; OUT[s, 2] ; OUT[s, 3]``: untimed exactly ``tau, s!1, tau, s!2,
  tau, s!3``; timed the environment may let time pass before each read.
* ``Seq3 = IN[a]<v> : OUT[b, v] ; IN[c]<w> : OUT[d, w]``: ``b`` may be read after ``d``.
"""

from __future__ import annotations

import pytest

from robotschemas.errors import RSError, RSSyntaxError
from robotschemas.verify import Property, verify

PROG = """port a: 0..1, b: 0..1, c: 0..1, d: 0..1, s: 1..3, x1, x2
Once = IN[a]<v> : OUT[b, v]
Pulse = DELAY[2] ; OUT[b, 1]
Echo = IN[a]<v> :; OUT[b, v]
StuckP = IN[a]<v> : (OUT[b, v] ; INF)
Steps = OUT[s, 1] ; OUT[s, 2] ; OUT[s, 3]
Seq3 = IN[a]<v> : OUT[b, v] ; IN[c]<w> : OUT[d, w]
Grow = IN[a]<v> :: OUT[b, v]
Inject = IN[c]<v> : OUT[x1, v]
Relay(i)(o) = IN[i]<v> :; OUT[o, v]
Ring = [Inject, Relay(x1)(x2) as r1, Relay(x2)(x1) as r2] expose { Inject.c }
"""

U, T = False, True
# (plan, timed, formula, verdict, kind and prefix of the counterexample)
CASES = [
    # atoms and the first position
    ("Once", U, "a?_", True, None),
    ("Once", U, "a?1", False, ("finite", ["a?0"])),
    ("Once", U, "always not tick", True, None),
    ("Once", T, "never tick", False, ("finite", ["tick"])),
    ("Once", U, "never @abort", True, None),
    ("Once", U, "never @stuck", True, None),
    # next
    ("Once", U, "next tau", True, None),
    ("Once", U, "next next (tau or a?_)", True, None),
    ("Pulse", T, "next next tau", True, None),
    ("Pulse", T, "next tick", True, None),
    ("Pulse", U, "next tau", True, None),
    # eventually / always: untimed the environment must write a (its only move)...
    ("Once", U, "eventually @ok", True, None),
    ("Once", U, "eventually b!_", True, None),
    ("Pulse", U, "eventually @end", True, None),
    ("Pulse", U, "always not tick", True, None),
    # ... timed it may let time pass for ever instead
    ("Once", T, "eventually @ok", False, ("lasso", [])),
    ("Once", T, "always (a?_ -> eventually @ok)", True, None),
    # until, unless (weak until), release
    ("Once", U, "(not @end) until @ok", True, None),
    ("Once", U, "tau unless @ok", False, ("finite", ["a?0"])),
    ("Once", U, "(a?_ or tau) unless b!_", True, None),
    ("Pulse", T, "tick until tau", True, None),
    ("Once", U, "@end release not b!_", False, ("finite", ["a?0", "tau", "tau", "b!0"])),
    # time bounds (untimed there are no ticks, so every bound is met at once)
    ("Once", U, "eventually[<=0] @ok", True, None),
    ("Once", U, "always[<=0] not @ok", False, ("finite", ["a?0", "tau", "tau", "b!0"])),
    ("Once", T, "always (a?_ -> eventually[<=0] @end)", True, None),
    ("Once", T, "always (a?_ -> eventually[<=0] b!_)", True, None),  # no time after the end
    ("Pulse", T, "eventually[<=2] @end", True, None),
    ("Pulse", T, "eventually[<=1] @end", False, ("finite", ["tick", "tick"])),
    ("Pulse", T, "always[<=1] not @end", True, None),
    ("Pulse", T, "always[<=2] not @end", False, ("finite", ["tick", "tick", "tau", "b!1"])),
    ("Pulse", T, "tick until[<=1] tau", False, ("finite", ["tick", "tick"])),
    ("Pulse", T, "tick until[<=2] tau", True, None),
    # stuck
    ("StuckP", U, "never @stuck", False, ("finite", ["a?0", "tau", "tau", "a?0", "b!0"])),
    ("StuckP", U, "eventually @stuck", True, None),
    ("StuckP", T, "eventually @stuck", False, ("lasso", ["a?0", "tau", "tau", "a?0"])),
    # value variables: Once may take a second value it never passes on; Echo passes
    # every value on untimed, but timed the environment may stop reading
    ("Once", U, "always (a?x -> eventually b!x)", False,
     ("lasso", ["a?0", "tau", "a?1", "tau", "b!0"])),
    ("Once", U, "a?x -> eventually b!x", True, None),
    ("Echo", U, "always (a?x -> eventually b!x)", True, None),
    ("Echo", T, "always (a?x -> eventually b!x)", False, ("lasso", None)),
    # the patterns and their scopes (Steps is deterministic: s!1 s!2 s!3)
    ("Steps", U, "absence(s!2) before s!1", True, None),
    ("Steps", U, "absence(s!2) before s!3", False, ("lasso", None)),
    ("Steps", U, "existence(s!2) between s!1 and s!3", True, None),
    ("Steps", U, "existence(s!3) between s!1 and s!2", False,
     ("finite", ["tau", "s!1", "tau", "s!2"])),
    ("Steps", U, "universality(not s!3) after s!1 until s!2", True, None),
    ("Steps", U, "universality(tau) after s!1 until s!2", False, ("finite", ["tau", "s!1"])),
    ("Steps", U, "universality(not @end) before s!3", True, None),
    ("Steps", U, "existence(tau) before s!2", True, None),
    ("Steps", U, "precedence(s!1, s!3)", True, None),
    ("Steps", U, "precedence(s!3, s!2)", False, ("finite", ["tau", "s!1", "tau", "s!2"])),
    ("Steps", U, "response(s!1, s!3) after s!1", True, None),
    ("Steps", U, "response(s!3, s!1)", False, ("lasso", None)),
    ("Steps", U, "response(s!1, s!2) within 0", True, None),
    ("Steps", T, "response(s!1, s!2) within 0", False,
     ("finite", ["tau", "s!1", "tau", "tick"])),
    ("Once", U, "response(a?_, b!_)", True, None),
    ("Once", T, "response(a?_, b!_)", True, None),
    ("Once", T, "response(a?_, b!_) within 0", True, None),
    ("Seq3", U, "absence(d!_) before b!_", False, ("lasso", None)),
    ("Seq3", U, "existence(c?_) after b!_", False, ("lasso", None)),
    ("Seq3", U, "precedence(a?_, b!_)", True, None),
    ("Seq3", U, "precedence(b!_, a?_)", False, ("finite", ["a?0"])),
]


def one(plan: str, formula: str, timed: bool, **kw: object) -> object:
    (v,) = verify(PROG, plan, [Property(formula, plan, formula)], timed=timed,
                  **kw).verdicts  # type: ignore[arg-type]
    return v


@pytest.mark.parametrize(("plan", "timed", "formula", "holds", "cex"), CASES)
def test_hand_derived(plan: str, timed: bool, formula: str, holds: bool,
                      cex: tuple[str, list[str] | None] | None) -> None:
    v = one(plan, formula, timed)
    assert v.holds is holds and v.complete  # type: ignore[attr-defined]
    c = v.counterexample  # type: ignore[attr-defined]
    if cex is None:
        assert c is None
        return
    kind, prefix = cex
    assert c.kind == kind
    if prefix is not None:
        assert c.prefix == prefix
    if kind == "lasso":
        assert c.cycle  # a cycle that repeats for ever
    else:
        assert c.cycle == []


def test_a_safety_counterexample_is_shortest() -> None:
    # two writes of a are never adjacent (a is full after the first)...
    v = one("Once", "never (a?_ and next a?_)", False)
    assert v.holds is True and v.complete
    # ... but one can follow IN's tau; BFS finds the earliest place
    w = one("Once", "always (tau -> next not a?_)", False)
    assert w.holds is False and w.counterexample.prefix == ["a?0", "tau", "a?0"]


def test_the_method_follows_the_kind_of_property() -> None:
    assert one("Once", "never @abort", False).method.startswith("safety")
    assert one("Once", "eventually @ok", False).method.startswith("liveness")
    assert one("Pulse", "always[<=5] not @abort", True).method.startswith("safety")


def test_a_bound_makes_the_verdict_inconclusive_never_holds() -> None:
    # Grow starts a fresh OUT on every value: its states grow without bound
    v = one("Grow", "never @abort", False, max_states=50)
    assert v.holds is None and not v.complete and "state bound" in v.reason
    # a violation found in the part explored is a violation all the same
    w = one("Grow", "never b!1", False, max_states=50)
    assert w.holds is False and w.counterexample.prefix[-1] == "b!1"


def test_zero_time_cycles_are_reported_in_timed_mode() -> None:
    # once the value is injected it runs round the ring for ever, and time stops
    v = one("Ring", "always (c?_ -> eventually[<=1] @end)", True)
    assert v.holds is True  # vacuously: time never passes again after c?v
    (note,) = v.zeno
    assert not note.environment and note.lasso.cycle and "tick" not in note.lasso.cycle
    assert note.lasso.prefix[0].startswith("c?")
    assert one("Ring", "always (c?_ -> eventually[<=1] @end)", False).zeno == []


def test_environment_cycles_are_reported_for_bounded_properties() -> None:
    # Echo can read and write for ever at one instant: the environment's doing
    v = one("Echo", "always (a?_ -> eventually[<=1] b!_)", True)
    assert [n.environment for n in v.zeno] == [True]
    assert one("Echo", "always (a?_ -> eventually b!_)", True).zeno == []


def test_the_step_after_the_end_matches_no_action() -> None:
    # `any` is every label of the LTS; the step that keeps the ended run matches none
    assert one("Once", "eventually not any", False).holds is True
    assert one("Once", "eventually always @ok", False).holds is True
    assert one("Echo", "always any", False).holds is True  # Echo never ends


def test_formula_errors_are_located() -> None:
    with pytest.raises(RSSyntaxError) as e:
        verify(PROG, "Once", [Property("P", "Once", "always (a?_ ->")])
    assert (e.value.span.file, e.value.span.col) == ("<formula>", 15)
    with pytest.raises(RSSyntaxError, match="first used under a temporal operator"):
        one("Once", "(eventually a?x) and b!x", False)


def test_bad_plans_are_input_errors() -> None:
    with pytest.raises(RSError, match="not defined"):
        one("Nope", "true", False)


def test_a_deep_chain_of_definitions() -> None:
    # starting the plan nests 1,000 instance starts: the checker raises the recursion
    # limit as the explorer does
    text = "port x\n" + "".join(f"A{i} = A{i + 1}\n" for i in range(999)) + \
        "A999 = OUT[x, 1]\n"
    (v,) = verify(text, "A0", [Property("P", "A0", "eventually x!1")], timed=False).verdicts
    assert v.holds is True
