"""Check properties of a plan: the entry point of ``rs verify`` and of the API.

For every LTL property the negation becomes a Büchi automaton (:mod:`.buchi`) and
the product with the plan's LTS is searched on the fly (:mod:`.search`): breadth-first
for a safety property, nested depth-first otherwise.  The LTS comes from the same
successor function ``rs analyze`` explores, shared by the plan's properties (each
state of the semantics is computed once).  A mu-calculus property (:mod:`.mu`) is
evaluated on the whole LTS, explored and minimised.

The verdict is ``holds`` True, False, or None (inconclusive: a bound kept part of the
LTS from being explored and no violation was found in the rest).  In timed mode a
reachable cycle that never ticks is reported beside the verdict (time bounds hold
vacuously on it).

Examples
--------
>>> src = "port a, b\\nRelay = IN[a]<v> : OUT[b, v]"
>>> [(v.holds, v.method) for v in verify(src, "Relay", [
...     Property("P", "Relay", "always (a?1 -> eventually[<=0] b!1)", "ltl")],
...     timed=False).verdicts]
[(False, 'safety: breadth-first search of the product')]
>>> v = verify(src, "Relay", [Property("Q", "Relay", "<true*.b!1>true", "mu")]).verdicts[0]
>>> v.holds, v.states
(True, 18)
"""

from __future__ import annotations

import gc
import time
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

from .._limits import deep_recursion
from ..errors import RSError, Span
from ..loader import program_of, resolve_target
from ..semantics.compile import Compiler
from ..semantics.explore import Exploration, explore, successors
from ..semantics.lts import LTS
from ..syntax import ast as A
from . import formula as F
from .buchi import Automaton
from .counterexample import Counterexample, build
from .ltl import Core
from .mu import MuError, holds_at_initial
from .parse import parse_ltl, parse_mu
from .search import Letters, search_liveness, search_safety
from .space import Space, on_the_fly
from .variables import FORMULA
from .zeno import zero_time_cycle

__all__ = ["Property", "Report", "Verdict", "ZenoNote", "check_ltl", "declared", "verify"]


@dataclass(frozen=True)
class Property:
    """A property to check: ``name`` (the declared name, or the formula's text), the
    plan (a definition), the formula's text and its logic (``ltl`` or ``mu``);
    ``where`` locates the text for syntax errors."""

    name: str
    plan: str
    text: str
    logic: str = "ltl"
    where: Span = FORMULA


@dataclass(frozen=True)
class ZenoNote:
    """A reachable cycle that never ticks: ``environment`` when the environment takes
    part in it (it writes or reads forever in no time)."""

    environment: bool
    lasso: Counterexample


@dataclass
class Verdict:
    prop: Property
    holds: bool | None
    complete: bool
    states: int
    method: str
    counterexample: Counterexample | None = None
    reason: str | None = None
    seconds: float = 0.0
    zeno: list[ZenoNote] = field(default_factory=list)
    bounded: bool = False  # the formula has a time bound

    def to_json(self) -> dict[str, Any]:
        """One entry of ``rs verify --json``'s ``results``."""
        return {"property": self.prop.name, "holds": self.holds, "complete": self.complete,
                "states": self.states, "counterexample": None if self.counterexample is
                None else self.counterexample.to_json()}


@dataclass
class Report:
    """The verdicts, in the order of the properties, and what the exploration noted:
    ``problems`` are run-time errors met in the semantics (message, where), ``ins`` and
    ``outs`` the plan's top-level ports, ``term`` the plan as checked."""

    verdicts: list[Verdict]
    problems: list[tuple[str, Span]]
    ins: tuple[str, ...]
    outs: tuple[str, ...]
    space: Space | None = None
    constants: dict[str, Any] = field(default_factory=dict)


def declared(program: A.Program, plan: str | None = None) -> list[Property]:
    """The properties declared in ``program`` (of ``plan`` only, when given)."""
    return [Property(s.name, s.plan, s.formula, s.logic, s.formula_span)
            for s in program.statements
            if isinstance(s, A.PropertyDecl) and (plan is None or s.plan == plan)]


def _has_bound(f: F.Formula) -> bool:
    if isinstance(f, F.Atom):
        return False
    if isinstance(f, F.Unary):
        return f.bound is not None or _has_bound(f.arg)
    if isinstance(f, F.Binary):
        return f.bound is not None or _has_bound(f.left) or _has_bound(f.right)
    return f.within is not None or any(_has_bound(a) for a in f.args) or (
        f.scope is not None and any(_has_bound(x) for x in (f.scope.first, f.scope.second)
                                    if x is not None))


def verify(program: A.Program | str, plan: str, properties: Sequence[Property], *,
           timed: bool = True, max_states: int = 200_000, max_live: int | None = 1_000
           ) -> Report:
    """Check every property of ``properties`` on definition ``plan`` of ``program``.

    Raises :class:`~robotschemas.errors.RSSyntaxError` for a formula that does not
    parse (located where its text is), :class:`~robotschemas.errors.RSStaticError`
    for a program with errors, :class:`~robotschemas.errors.RSError` for other bad
    input (an unknown plan, a mu-calculus formula that is not alternation-free).
    """
    with deep_recursion():  # starting a plan nests calls (see robotschemas._limits)
        return _verify(program_of(program), plan, properties, timed, max_states, max_live)


def _verify(prog: A.Program, plan: str, properties: Sequence[Property], timed: bool,
            max_states: int, max_live: int | None) -> Report:
    model, term = resolve_target(prog, plan, None)
    parsed: list[F.Formula | F.MuFormula] = []
    for p in properties:  # every formula parses before anything is explored
        w = p.where
        parsed.append(parse_mu(p.text, w.file, w.line, w.col) if p.logic == "mu" else
                      parse_ltl(p.text, w.file, w.line, w.col))
    compiler = Compiler(model)
    node = compiler.term(term)
    space: Space | None = None
    whole: Exploration | None = None  # the whole LTS, for the mu-calculus
    small: LTS | None = None  # and minimised
    out: list[Verdict] = []
    problems: dict[str, Span] = {}
    constants: dict[str, Any] = dict(model.enum_constants)
    for p, f in zip(properties, parsed, strict=True):
        began = time.perf_counter()
        if p.logic == "mu":
            assert not isinstance(f, F.Atom | F.Unary | F.Binary | F.Pattern)
            if whole is None:  # every mu-calculus property of the plan uses it
                whole = explore(node, model, timed=timed, max_states=max_states,
                                max_live=max_live, compiler=compiler)
                problems.update(whole.problems)
                if whole.complete:
                    from ..equivalence import minimize

                    small = minimize(whole.lts, "strong")
            if not whole.complete or small is None:
                verdict = Verdict(p, None, False, whole.lts.num_states, _MU,
                                  reason=whole.reason)
            else:
                try:
                    holds = holds_at_initial(f, small, constants)
                except MuError as e:
                    raise RSError(f"{p.name}: {e}") from None
                verdict = Verdict(p, holds, True, whole.lts.num_states, _MU)
            verdict.seconds = time.perf_counter() - began
            out.append(verdict)
            continue
        assert isinstance(f, F.Atom | F.Unary | F.Binary | F.Pattern)
        if space is None:
            succ = successors(node, model, timed=timed, max_live=max_live,
                              compiler=compiler)
            space = on_the_fly(succ, max_states)
        verdict = check_ltl(space, p, f, model.domain, constants)
        verdict.seconds = time.perf_counter() - began
        if timed:
            verdict.zeno = _zeno(space, verdict.bounded)
        out.append(verdict)
    if space is not None:
        problems.update(succ.ctx.problems)
    return Report(out, list(problems.items()), node.ins, node.outs, space, constants)


_MU = "mu-calculus: global fixpoints on the minimised LTS"
_SAFETY = "safety: breadth-first search of the product"
_LIVENESS = "liveness: nested depth-first search of the product"


def check_ltl(space: Space, p: Property, f: F.Formula, domain: Any,
              constants: dict[str, Any]) -> Verdict:
    """Check the LTL formula ``f`` (of property ``p``) on ``space``."""
    core = Core(constants, domain)
    phi = core.translate(f, p.where)
    aut = Automaton(core, core.neg(phi))
    letters = Letters(core)
    safety = core.is_safety(phi)
    gc_was_on = gc.isenabled()
    gc.disable()  # the states are acyclic tuples: collecting them is wasted work
    try:
        with deep_recursion():
            result = (search_safety if safety else search_liveness)(space, aut, letters)
    finally:
        if gc_was_on:
            gc.enable()
    cex = build(space, result.counterexample) if result.counterexample else None
    reason = space.reason if not result.complete else None
    return Verdict(p, result.holds, result.complete, result.states,
                   _SAFETY if safety else _LIVENESS, cex, reason, bounded=_has_bound(f))


def _zeno(space: Space, bounded: bool) -> list[ZenoNote]:
    notes = []
    own = zero_time_cycle(space, environment=False)
    if own is not None:
        notes.append(ZenoNote(False, build(space, own)))
    elif bounded:
        env = zero_time_cycle(space, environment=True)
        if env is not None:
            notes.append(ZenoNote(True, build(space, env)))
    return notes
