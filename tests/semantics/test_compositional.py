"""Compositional minimisation against the monolithic LTS (docs/design.md section 9).

The claims tested here:

* built with strong minimisation at every step, the compositional LTS is strongly
  bisimilar to the explorer's LTS of the whole plan, timed and untimed;
* built with the default (divergence-preserving branching bisimilarity, with ready sets
  below the root in timed mode), it is the minimal LTS of the plan modulo
  divergence-preserving branching bisimilarity: isomorphic (both being minimal, strongly
  bisimilar with as many states) to the explorer's LTS minimised so, and the analysis
  answers agree;
* plain branching bisimilarity is *not* a congruence for composition under maximal
  progress: two components branching bisimilar alone whose networks with one third
  component differ (not even their traces agree), so the ready sets are needed.

The generated plans have a network or an assemblage of defined parts at the top (parts
may be such compositions themselves), with by-name fan-out and fan-in, explicit
``connect`` maps and exposed ports.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from typing import Any

import pytest
from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st

from conftest import campaign_count
from robotschemas.compose import compose_text
from robotschemas.compose.open_lts import from_exploration
from robotschemas.compose.reduce import minimize_divergence, reduce_open
from robotschemas.equivalence import compare
from robotschemas.errors import RSError
from robotschemas.loader import explore_definition, parse_text, resolve_target
from robotschemas.semantics.analysis import analyse
from robotschemas.semantics.explore import Exploration
from robotschemas.strategies import closed_terms
from robotschemas.syntax.printer import format_term

BOUND = 2_000  # states, per exploration and per product
LIVE = 30  # live instances: a '::' that spawns copies is cut short (the explorer's cost
           # per state grows with their number)


# ------------------------------------------------------------------ generated plans
@dataclass
class Plan:
    text: str
    target: str

    def __repr__(self) -> str:  # readable in Hypothesis' falsifying examples
        return f"Plan(target={self.target!r}, text=\n{self.text})"


@st.composite
def composed_plans(draw: Any, max_parts: int = 3, max_leaves: int = 4) -> Plan:
    """A plan ``T`` whose top is a network or an assemblage of definitions ``C<n>``.

    Part n reads ``a<n>`` (from the environment) and some of ``m1``-``m3`` and ``f``,
    and writes ``m<n>``, ``x<n>`` and maybe ``f``: by name, ``m<j>`` fans out to every
    part that reads it and ``f`` fans in when two parts write it.  Sometimes a
    ``connect`` map replaces the by-name wiring; an assemblage exposes some free ports;
    a part may itself be such a composition (one level down)."""
    lines: list[str] = []
    ports: set[str] = set()
    counter = [0]

    def part(depth: int) -> tuple[str, tuple[str, ...], tuple[str, ...]]:
        counter[0] += 1
        n = counter[0]
        ins = (f"a{n}", *draw(st.lists(st.sampled_from(["m1", "m2", "m3", "f"]),
                                       max_size=2, unique=True)))
        outs = (f"m{n}", f"x{n}", *(["f"] if draw(st.booleans()) else []))
        ins = tuple(p for p in ins if p not in outs)
        if depth > 0 and draw(st.integers(0, 3)) == 0:
            body, ins, outs = group(depth - 1)
        else:
            body = format_term(draw(closed_terms(max_leaves, ins=ins, outs=outs)))
            # the ports the body uses (a connect map or expose may name only those)
            ins = tuple(p for p in ins if re.search(rf"\bIN\[{p}\]", body))
            outs = tuple(p for p in outs if re.search(rf"\bOUT\[{p},", body))
        lines.append(f"C{n} = {body}")
        return f"C{n}", ins, outs

    def group(depth: int) -> tuple[str, tuple[str, ...], tuple[str, ...]]:
        """A composition; its text and the ports it has (exposed or free)."""
        k = draw(st.integers(1, max_parts))
        made = [part(depth) for _ in range(k)]
        asm = k == 1 or draw(st.booleans())
        text = ", ".join(f"{name} as c{name[1:]}" for name, _, _ in made)
        text = f"[{text}]" if asm else f"({text})"
        if k == 1 and not asm:
            text += " connect { }"
        pairs = [(f"c{a[0][1:]}.{o}", f"c{b[0][1:]}.{i}") for a in made for o in a[2]
                 for b in made if b is not a for i in b[1]]
        if pairs and draw(st.integers(0, 3)) == 0:
            chosen = draw(st.lists(st.sampled_from(pairs), max_size=2, unique=True))
            text += " connect { " + ", ".join(f"{s} -> {t}" for s, t in chosen) + " }"
        all_ins = {p for _, ins, _ in made for p in ins}
        all_outs = {p for _, _, outs in made for p in outs}
        names: dict[str, str] = {}
        if asm:
            free = [f"c{name[1:]}.{p}" for name, ins, outs in made for p in (*ins, *outs)]
            shown = draw(st.lists(st.sampled_from(free), max_size=3, unique=True)) \
                if free else []
            for ref in shown:  # an exposed name is one port
                names.setdefault(ref.split(".")[1], ref)
            if names:
                text += " expose { " + ", ".join(f"{r} as {p}" for p, r in names.items()) \
                    + " }"
        for _, ins, outs in made:
            ports.update(ins)
            ports.update(outs)
        if asm:
            return text, tuple(p for p in names if p in all_ins), tuple(
                p for p in names if p not in all_ins)
        return text, tuple(sorted(all_ins - all_outs)), tuple(sorted(all_outs - all_ins))

    lines.append(f"T = {group(1)[0]}")
    lines.insert(0, "port " + ", ".join(sorted(ports | {"a0"})))
    return Plan("\n".join(lines) + "\n", "T")


def _both(plan: Plan, timed: bool, equivalence: str) -> tuple[Exploration, Any] | None:
    """The monolithic and the compositional LTS of ``plan`` (None: not a valid plan, or
    too large to compare)."""
    try:
        resolve_target(parse_text(plan.text), plan.target, None)
    except RSError:
        return None
    mono = explore_definition(plan.text, plan.target, timed=timed, max_states=BOUND,
                              max_live=LIVE)
    if not mono.complete:
        return None
    comp = compose_text(plan.text, plan.target, timed=timed, max_states=BOUND,
                        max_live=LIVE, equivalence=equivalence)
    if not comp.complete:  # a part alone, offered more values, can be larger
        event("compositional incomplete")
        return None
    event("composed" if not comp.notes else "explored whole: " + comp.notes[0][:40])
    return mono, comp


CAMPAIGN = settings(max_examples=campaign_count(25), deadline=None,
                    suppress_health_check=list(HealthCheck))


@pytest.mark.slow
@pytest.mark.parametrize("timed", [True, False], ids=["timed", "untimed"])
@CAMPAIGN
@given(plan=composed_plans())
def test_strong_composition_is_the_plans_semantics(timed: bool, plan: Plan) -> None:
    got = _both(plan, timed, "strong")
    if got is not None:
        mono, comp = got
        assert compare(comp.lts, mono.lts, "strong").equal, plan


@pytest.mark.slow
@pytest.mark.parametrize("timed", [True, False], ids=["timed", "untimed"])
@CAMPAIGN
@given(plan=composed_plans())
def test_branching_composition_is_the_minimal_lts(timed: bool, plan: Plan) -> None:
    got = _both(plan, timed, "branching")
    if got is None:
        return
    mono, comp = got
    target = minimize_divergence(mono.lts)
    assert comp.lts.num_states == target.num_states, plan
    assert compare(comp.lts, target, "strong").equal, plan
    a, b = analyse(comp), analyse(mono)
    assert (a.can_succeed, a.can_abort, a.must_terminate) == (
        b.can_succeed, b.can_abort, b.must_terminate), plan
    # the classes of a compositional LTS do not say what a quiet state waits for, so
    # stuck and idle are not told apart there: both are open exactly when the plan
    # has a quiet state
    quiet = bool(b.stuck or b.idle)
    assert (a.can_get_stuck, a.can_idle) == ((None, None) if quiet else (False, False)), plan


def test_generated_plans_are_mostly_composed() -> None:
    # the properties above say something about composition only if plans get composed
    from hypothesis import Phase, find

    def composed(p: Plan) -> bool:
        got = _both(p, False, "strong")
        return got is not None and not got[1].notes and len(got[1].steps) >= 2

    quick = settings(phases=[Phase.generate], database=None, max_examples=200)
    assert "T = " in find(composed_plans(), composed, settings=quick).text


# ------------------------------------------------- the witness: naive branching is unsound
WITNESS = """port x, z
A1 = OUT[x, 1] ; INF
A2 = RAN ; OUT[x, 1] ; INF
B = IN[x]<v> # (DELAY[1] : OUT[z, 0])
T1 = (A1, B)
T2 = (A2, B)
"""


def _open(name: str, ready: bool) -> Any:
    exp = explore_definition(WITNESS, name, timed=True)
    return reduce_open(from_exploration(exp, (), ("x",), {}, True), "branching",
                       ready=ready)


def test_plain_branching_is_not_a_congruence_under_maximal_progress() -> None:
    # A1 fills x at once (an urgent step: no tick before it); A2 may first let time
    # pass (RAN is lazy).  Alone, as open systems, they are branching bisimilar ...
    a1 = explore_definition(WITNESS, "A1", timed=True).lts
    a2 = explore_definition(WITNESS, "A2", timed=True).lts
    assert compare(a1, a2, "branching").equal
    assert not compare(a1, a2, "strong").equal
    # ... and their plain (divergence-preserving) branching quotients are one LTS ...
    q1, q2 = _open("A1", ready=False), _open("A2", ready=False)
    assert compare(q1.lts, q2.lts, "strong").equal
    assert q1.num_states == q2.num_states
    # ... but beside B they differ: with A1 the transfer on x is urgent at time 0 and B
    # ends before DELAY[1] can; with A2 a tick may come first and B writes z.
    t1 = explore_definition(WITNESS, "T1", timed=True).lts
    t2 = explore_definition(WITNESS, "T2", timed=True).lts
    assert "z!0" not in t1.labels and "z!0" in t2.labels
    assert not compare(t1, t2, "branching").equal
    # the ready sets keep them apart (A1's tau fills x: it changes the ready set)
    r1, r2 = _open("A1", ready=True), _open("A2", ready=True)
    assert not compare(r1.lts, r2.lts, "strong").equal
    # and the compositional LTS of either network is that network's, minimised
    for name, mono in (("T1", t1), ("T2", t2)):
        comp = compose_text(WITNESS, name, timed=True)
        assert not comp.notes and comp.steps
        assert compare(comp.lts, minimize_divergence(mono), "strong").equal


def test_untimed_the_witness_is_harmless() -> None:
    # without tick nothing tells "at once" from "after a lazy step": T1 and T2 agree
    t1 = explore_definition(WITNESS, "T1", timed=False).lts
    t2 = explore_definition(WITNESS, "T2", timed=False).lts
    assert compare(t1, t2, "branching").equal


# ------------------------------------------------------------------ the relay pipeline
def _pipeline(n: int) -> str:
    comps = ", ".join(f"Relay(x{i})(x{i + 1}) as r{i}" for i in range(n))
    return (f"port {', '.join(f'x{i}' for i in range(n + 1))}\n"
            "Relay(a)(b) = IN[a]<v> :; OUT[b, v]\n"
            f"P = [{comps}] expose {{ r0.x0 as x0, r{n - 1}.x{n} as x{n} }}\n")


@pytest.mark.parametrize("timed", [False, True], ids=["untimed", "timed"])
@pytest.mark.parametrize("n", [1, 2, 3])
def test_pipeline_is_a_fifo(n: int, timed: bool) -> None:
    # a relay holds a value in its input slot, its binding and its output slot, so N
    # relays are a FIFO of 3N places over {0, 1}: 2^(3N+1) - 1 contents
    text = _pipeline(n)
    comp = compose_text(text, "P", timed=timed)
    assert comp.complete and not comp.notes
    assert comp.lts.num_states == 2 ** (3 * n + 1) - 1
    mono = explore_definition(text, "P", timed=timed)
    assert mono.lts.num_states == 27 ** n
    assert compare(comp.lts, minimize_divergence(mono.lts), "strong").equal


# ------------------------------------------------------------------ the command line
def test_rs_lts_and_analyze_compositional(tmp_path: Any,
                                          capsys: pytest.CaptureFixture[str]) -> None:
    import json

    from robotschemas.cli.main import main

    path = tmp_path / "p.rs"
    path.write_text(_pipeline(2) + "Q = IN[x0]<v> : OUT[x1, v]\n", encoding="utf-8")
    assert main(["lts", str(path), "P", "--untimed", "--compositional", "--json"]) == 0
    got = json.loads(capsys.readouterr().out)
    assert got["states"] == 127 and got["complete"]
    assert got["compositional"]["products"] == 1
    assert got["compositional"]["explored_whole"] == []
    assert main(["lts", str(path), "P", "--untimed", "--compositional=strong"]) == 0
    assert "729 states" in capsys.readouterr().out  # nothing strongly bisimilar inside
    assert main(["analyze", str(path), "P", "--compositional", "--json"]) == 0
    got = json.loads(capsys.readouterr().out)
    assert (got["can_succeed"], got["can_get_stuck"], got["must_terminate"]) == (
        False, False, False)
    assert main(["analyze", str(path), "Q", "--compositional"]) == 0
    out, err = capsys.readouterr()
    assert "can succeed:    yes" in out
    assert "note: the plan is not an assemblage or a network: explored whole" in err
    assert main(["lts", str(path), "P", "--compositional=weak"]) == 2
    assert "invalid choice: 'weak'" in capsys.readouterr().err


def test_values_that_never_settle_are_explored_whole() -> None:
    # each part adds one to what it reads: every round offers the other a new value, for
    # ever, so the composition is explored whole (and is infinite: the bound stops it)
    text = ("port a, b\n"
            "P = OUT[b, 0] ; (IN[a]<v> :; OUT[b, v + 1])\n"
            "Q = IN[b]<v> :; OUT[a, v + 1]\n"
            "T = [P as p, Q as q]\n")
    comp = compose_text(text, "T", timed=False, max_states=5000)
    assert any("still grow after" in note for note in comp.notes), comp.notes
    assert not comp.complete
