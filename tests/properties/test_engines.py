"""One contract for every engine: the same plans, the same expected outcomes.

Each row of :data:`CASES` is a plan, the environment's scripted inputs, and what must
happen: the status, the outputs with their times, and the end time (worked out by hand
from the rules in ``docs/semantics.md``).  Every engine runs every row:

* the **kernel** runs the plan and must give exactly that outcome;
* the **analyser** is asked whether that outcome (the inputs, outputs and ticks as an
  observable trace, then the status) is a behaviour of the plan, and which ends it
  allows after it: the expected one, and no other.

A new engine (the distributed kernel, a behaviour-tree import) joins by adding itself
to :data:`ENGINES`.  The **distributed kernel** runs every row as the definition ``T``
placed on a worker node (a real process, shared by the rows): the whole plan runs
there, and the coordinator's top-level ports reach it through leases.  The second
half checks that the analyser's reductions (tail handover, an instance standing for
its body, a network collapsing to its last part, the "aborted" mark) change no
behaviour: exploring without them gives a strongly bisimilar LTS.  The campaign of
random plans (``robotschemas.kernel.campaign``) runs last, as a ``slow`` test with a
small count.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from dataclasses import dataclass

import pytest
from hypothesis import HealthCheck, given, settings

from conftest import campaign_count
from robotschemas.distributed.cluster import LocalCluster
from robotschemas.equivalence import compare
from robotschemas.kernel import RunResult, Trace, conforms, run
from robotschemas.kernel.campaign import campaign
from robotschemas.loader import parse_text, resolve_target
from robotschemas.semantics.compile import Compiler
from robotschemas.semantics.explore import explore
from robotschemas.strategies import closed_terms
from robotschemas.syntax import ast as A

PORTS = "port a, b, x, y\n"
CHAIN = "".join(f"A{i} = A{i + 1}\n" for i in range(100)) + "A100 = OUT[x, 1]\n"
PASS = "automaton Pass(i)(o) {\n  initial s0\n  ok s1\n  s0 -> s1 : i?v, o!v\n}\n"
TAIL = "X = DELAY[1] ; OUT[x, 1] ; X\n"


@dataclass(frozen=True)
class Case:
    term: str
    status: str
    outputs: tuple[tuple[str, int, float], ...] = ()
    time: float = 0.0
    inputs: tuple[str, ...] = ()
    until: float | None = None
    program: str = ""
    why: str = ""
    transfers: tuple[tuple[str, int, float], ...] = ()  # visible ones

    @property
    def id(self) -> str:
        return self.term if len(self.term) <= 40 else self.term[:37] + "..."


X1 = (("x", 1, 0.0),)

CASES = [
    Case("NULL", "ok"),
    Case("STOP", "ok"),
    Case("ABORT", "abort"),
    Case("INF", "running", time=3, until=3, why="INF idles until stopped"),
    Case("DELAY[2]", "ok", time=2),
    Case("DELAY[1.5]", "ok", time=2, why="a fractional delay ends at the next tick"),
    Case("DELAY[1.5] ; DELAY[1.5]", "ok", time=4),
    Case("DELAY[0]", "ok", why="DELAY[0] is NULL"),
    Case("OUT[x, 1]", "ok", X1),
    Case("IN[a]<v> : OUT[x, v]", "ok", (("x", 1, 2.0),), 2, ("a=1@2",)),
    Case("IN[a]<v> ; OUT[x, 1]", "ok", (("x", 1, 1.0),), 1, ("a=0@1",)),
    Case("ABORT ; OUT[x, 1]", "ok", X1, why="';' goes on whatever P's status"),
    Case("ABORT : OUT[x, 1]", "abort", why="':' stops when P aborts"),
    Case("(DELAY[1], DELAY[2])", "ok", time=2),
    Case("(DELAY[1], ABORT)", "abort", time=1, why="a network waits for every part"),
    Case("DELAY[1] ## DELAY[3]", "ok", time=1),
    Case("DELAY[3] ## DELAY[1]", "ok", time=3, why="Q ending first leaves P alone"),
    Case("DELAY[1] # DELAY[3]", "ok", time=1),
    Case("ABORT # DELAY[3]", "abort"),
    Case("NULL # ABORT", "abort", why="both end in one step: ok iff both are ok"),
    Case("(OUT[x, 1], IN[x]<v> : OUT[y, v])", "ok", (("y", 1, 0.0),),
         why="a network connects x by name", transfers=(("x", 1, 0.0),)),
    Case("[OUT[x, 1], IN[x]<v> : OUT[y, v]]", "ok", why="an assemblage hides y too"),
    Case("DELAY[1] :; OUT[x, 1]", "running", (("x", 1, 1.0), ("x", 1, 2.0), ("x", 1, 3.0)),
         3.5, until=3.5),
    Case("DELAY[1] :: OUT[x, 1]", "running", (("x", 1, 1.0), ("x", 1, 2.0), ("x", 1, 3.0)),
         3.5, until=3.5),
    Case("(DELAY[1] ; ABORT) :: OUT[x, 1]", "abort", time=1),
    Case("IN[a]<v> :; OUT[x, v]", "stuck", (("x", 0, 1.0), ("x", 1, 2.0)), 2,
         ("a=0@1", "a=1@2"), until=3, why="no more inputs will come: stuck"),
    Case("(OUT[x, 1], OUT[x, 1])", "ok", X1, why="Definition 7: one SI"),
    Case("(DELAY[1] ; OUT[x, 1], DELAY[1] ; OUT[x, 1])", "ok", (("x", 1, 1.0),), 1),
    Case("OUT[x, 1] ; OUT[x, 1]", "ok", (("x", 1, 0.0), ("x", 1, 0.0)),
         why="terms in sequence are distinct SIs"),
    Case("(NULL # ABORT) # ABORT", "abort", why="the two ABORTs are one SI"),
    Case("(NULL # ABORT) # (ABORT # STOP)", "ok"),
    Case("NULL # ((ABORT, ABORT) : INF)", "abort",
         why="the right side's start includes its scope's normalisation"),
    Case("((ABORT, ABORT) : INF) # NULL", "abort"),
    Case("NULL # ((ABORT, ABORT) ; ABORT)", "abort"),
    Case("A0", "ok", X1, program=CHAIN, why="a chain of definitions is not recursion"),
    Case("X", "running", (("x", 1, 1.0), ("x", 1, 2.0), ("x", 1, 3.0)), 3.5, until=3.5,
         program=TAIL),
    Case("Pass(a)(x)", "ok", (("x", 1, 1.0),), 1, ("a=1@1",), program=PASS,
         why="an automaton's ports renamed where it is used"),
    Case("Z[0]", "abort", program="Z[n] = DELAY[n] :; NULL\n",
         why="a zero-time loop ends abort"),
    Case("Y[0]", "abort", program="Y[n] = DELAY[n] :: NULL\n"),
    Case("W[0]", "abort", program="W[n] = DELAY[n] ; W[n]\n",
         why="a zero-time recursion ends abort"),
    Case("(DELAY[1] ; OUT[x, 1]) # (IN[a]<v> ; ABORT)", "abort", time=0.5,
         inputs=("a=1@0.5",)),
]


# ----------------------------------------------------------------- engines
def _kernel(case: Case) -> None:
    _check_run(case, run(PORTS + case.program, term=case.term, inputs=list(case.inputs),
                         until=case.until))


_CLUSTER: list[LocalCluster] = []


def _distributed(case: Case) -> None:
    if not _CLUSTER:
        _CLUSTER.append(LocalCluster(["w1"]))
    src = f"{PORTS}{case.program}T = {case.term}\n"
    _check_run(case, _CLUSTER[0].run(src, term="T", inputs=list(case.inputs),
                                      until=case.until, place={"T": "w1"}))


@pytest.fixture(scope="module", autouse=True)
def _stop_the_cluster() -> Iterator[None]:
    yield
    while _CLUSTER:
        _CLUSTER.pop().close()


def _check_run(case: Case, r: RunResult) -> None:
    got = tuple((o["port"], o["value"], o["time"]) for o in r.outputs)
    moved = tuple((e["via"], e["value"], e["t"]) for e in r.trace.events()
                  if e["kind"] == "transfer" and e["visible"])
    assert (r.status, got, r.time, moved) == (case.status, case.outputs, case.time,
                                              case.transfers), case.why


def _analyser(case: Case) -> None:
    events: list[tuple[object, ...]] = []
    for item in case.inputs:
        port, _, rest = item.partition("=")
        value, _, at = rest.partition("@")
        events.append(("input", float(at), port, int(value)))
    # at one time, a transfer comes before the outputs it leads to (the rows have none
    # the other way round)
    events += [("transfer", t, c, v, True) for c, v, t in case.transfers]
    events += [("output", t, p, v) for p, v, t in case.outputs]
    events.sort(key=lambda e: e[1])  # type: ignore[arg-type, return-value]
    events.append(("stop", case.time, case.status, ""))
    header = {"status": case.status, "time": case.time, "term": case.term}
    verdict = conforms(PORTS + case.program, None, Trace(header, events), term=case.term,
                       max_states=20_000)
    assert verdict.conforms is True, (verdict.message, case.why)
    ends = {s for s in verdict.reached if s != "running"}
    if case.status not in ("running", "stuck"):
        assert ends == {case.status}, (verdict.reached, case.why)


ENGINES: dict[str, Callable[[Case], None]] = {"kernel": _kernel, "analyser": _analyser,
                                              "distributed": _distributed}


@pytest.mark.parametrize("engine", sorted(ENGINES))
@pytest.mark.parametrize("case", CASES, ids=[c.id for c in CASES])
def test_every_engine_gives_the_expected_outcome(engine: str, case: Case) -> None:
    ENGINES[engine](case)


def test_the_analyser_refuses_a_wrong_outcome() -> None:
    # the contract can fail: a wrong time, a wrong status, a missing output
    for wrong in (Case("DELAY[2]", "ok", time=3), Case("NULL # ABORT", "ok"),
                  Case("OUT[x, 1] ; OUT[x, 1]", "ok", X1)):
        with pytest.raises(AssertionError):
            _analyser(wrong)


# -------------------------------------------------------------- reductions
def _explore_both(term: A.Term, timed: bool) -> tuple[object, object] | None:
    program = parse_text(PORTS)
    model, t = resolve_target(A.Program((*program.statements,
                                         A.Definition(A.Head("T"), term))), "T", None)
    out = []
    for reduce in (True, False):
        compiler = Compiler(model, reduce=reduce)
        e = explore(compiler.term(t), model, timed=timed, max_states=3_000,
                    compiler=compiler)
        if not e.complete:
            return None
        out.append(e.lts)
    return out[0], out[1]


@settings(max_examples=120, deadline=None, suppress_health_check=list(HealthCheck))
@given(closed_terms(max_leaves=5, ins=("a", "b"), outs=("x", "y")))
def test_the_reductions_change_no_behaviour(term: A.Term) -> None:
    for timed in (True, False):
        both = _explore_both(term, timed)
        if both is None:
            continue
        reduced, plain = both
        assert compare(reduced, plain, "strong").equal  # type: ignore[arg-type]


def test_the_reductions_matter() -> None:
    # the property above compares two different constructions: without the reductions
    # a loop nests ever deeper, and its state space no longer fits any bound
    from robotschemas.syntax.parser import parse_term

    assert _explore_both(parse_term("IN[a]<v> :; OUT[x, v]"), True) is None
    program = parse_text(PORTS)
    model, t = resolve_target(program, None, "IN[a]<v> :; OUT[x, v]")
    compiler = Compiler(model)
    assert explore(compiler.term(t), model, compiler=compiler).complete


# ---------------------------------------------------------------- campaign
@pytest.mark.slow
@pytest.mark.parametrize("seed", [1, 2, 3, 4, 5, 6])
def test_random_plans_run_as_the_analyser_allows(seed: int) -> None:
    bad = [v for v in campaign(seed, campaign_count(15)) if v.conforms is False]
    assert not bad, [(v.plan, v.seed, v.inputs, v.message) for v in bad]
