"""The law checker: every claim of the paper, tested against the semantics.

For a :class:`~.laws.Law`, every instantiation of its metavariables from the family
(:mod:`.family`; all combinations, or a seeded sample of them when there are too many)
gives two closed terms; both are explored (timed by default) and compared under strong
bisimilarity, branching bisimilarity and trace equivalence, each respecting status.  Per
equivalence the result is:

* ``equal`` on every instance (saying how many),
* ``differ``: the first instance found that tells the sides apart, with its
  distinguishing witness, already replayed on both sides by
  :func:`robotschemas.equivalence.compare`,
* ``inconclusive``: no difference found, but some instance hit an exploration bound.

A law claimed ``equal`` is confirmed by ``equal``; one claimed ``differ`` (a "No" entry
of the tables) is confirmed by ``differ``.  Instances that are not valid programs (for
example ``NULL :: A``, unguarded) are skipped and counted.

Examples
--------
>>> r = check_law(find_law("net-comm"), tier="quick", limit=6)
>>> r.verdicts["strong"].verdict, r.confirmed("strong")
('equal', True)
"""

from __future__ import annotations

import itertools
import random
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

from ..equivalence import compare
from ..errors import RSError
from ..loader import resolve_target
from ..semantics.compile import Compiler
from ..semantics.explore import Exploration, explore
from ..syntax import ast as A
from ..syntax.parser import parse_program, parse_term
from ..syntax.printer import format_expr, format_term
from .family import FAMILY_PROGRAM, TIERS, instantiate_member, members
from .laws import LAWS, METAVARIABLES, Law, find_law
from .patterns import map_term

__all__ = ["EQUIVALENCE_ORDER", "LawResult", "Verdict", "check_all", "check_law", "find_law"]

EQUIVALENCE_ORDER = ("strong", "branching", "trace")


@dataclass
class Verdict:
    equivalence: str
    verdict: str  # "equal" | "differ" | "inconclusive"
    instances: int = 0
    skipped: int = 0
    inconclusive: int = 0
    counterexample: dict[str, Any] | None = None
    unchecked: int = 0  # instances left when the time budget ran out

    def to_json(self) -> dict[str, Any]:
        return {"verdict": self.verdict, "instances": self.instances,
                "skipped_invalid": self.skipped, "inconclusive_instances": self.inconclusive,
                "unchecked": self.unchecked,
                "counterexample": self.counterexample}


@dataclass
class LawResult:
    law: Law
    verdicts: dict[str, Verdict] = field(default_factory=dict)
    timed: bool = True
    #: the verdict of each smaller tier (its instances are checked first), by equivalence
    tiers: dict[str, dict[str, str]] = field(default_factory=dict)
    seconds: float = 0.0

    def confirmed(self, equivalence: str) -> bool | None:
        """Whether the semantics confirms the paper's claim (None: inconclusive)."""
        v = self.verdicts[equivalence].verdict
        if v == "inconclusive":
            return None
        return (v == "equal") == (self.law.claim == "equal")

    def to_json(self) -> dict[str, Any]:
        return {
            "law": self.law.name, "table": self.law.table, "property": self.law.property,
            "lhs": self.law.lhs, "rhs": self.law.rhs, "paper_claims": self.law.claim,
            "note": self.law.note, "timed": self.timed,
            "results": {e: v.to_json() for e, v in self.verdicts.items()},
            "confirmed": {e: self.confirmed(e) for e in self.verdicts},
        }


def _roles(pattern: A.Term, roles: dict[str, tuple[str, str, str]]) -> None:
    for s in A.subterms(pattern):
        if isinstance(s, A.Instance) and s.name in METAVARIABLES:
            if s.results:
                roles[s.name] = ("producer", s.results[0], "r")
            elif s.args:
                roles.setdefault(s.name, ("consumer", "r", format_expr(s.args[0].value)))
            else:
                roles.setdefault(s.name, ("plain", "r", "r"))


def _instantiate(pattern: A.Term, choice: dict[str, str],
                 roles: dict[str, tuple[str, str, str]]) -> A.Term:
    def fill(t: A.Term) -> A.Term | None:
        if isinstance(t, A.Instance) and t.name in choice:
            kind, result, expr = roles[t.name]
            if kind == "producer":
                result = t.results[0]
            elif kind == "consumer":
                expr = format_expr(t.args[0].value)
            return parse_term(instantiate_member(choice[t.name], t.name, result, expr))
        return None

    return map_term(pattern, fill)


def _tier_combos(roles: dict[str, tuple[str, str, str]], tier: str, limit: int, seed: int,
                 skip: set[tuple[str, ...]]) -> list[tuple[str, ...]]:
    """The tier's own combinations (those not in ``skip``), sampled down to ``limit``,
    smallest first."""
    names = sorted(roles)
    pools = [members(roles[n][0], tier) for n in names]
    combos = [c for c in itertools.product(*pools) if c not in skip]
    if len(combos) > limit:
        combos = random.Random(seed).sample(combos, limit)
    combos.sort(key=lambda c: (sum(len(x) for x in c), c))
    return combos


def _instantiations(roles: dict[str, tuple[str, str, str]], tier: str, limit: int,
                    seed: int) -> tuple[list[dict[str, str]], dict[str, int]]:
    """The instances of ``tier`` in order, and where each tier's instances end.

    A richer tier checks the instances of every smaller tier first, in the same order,
    then up to ``limit`` of its own: so it finds every counterexample that a smaller
    tier finds (within the time budget).
    """
    names = sorted(roles)
    combos: list[tuple[str, ...]] = []
    ends: dict[str, int] = {}
    for name in TIERS:
        combos += _tier_combos(roles, name, limit, seed, set(combos))
        ends[name] = len(combos)
        if name == tier:
            break
    return [dict(zip(names, c, strict=True)) for c in combos], ends


class _Explorer:
    """Explore closed terms in the family's program, with a cache by text."""

    def __init__(self, timed: bool, max_states: int, program: str = FAMILY_PROGRAM) -> None:
        self.program = parse_program(program, "<family>")
        self.timed = timed
        self.max_states = max_states
        self.cache: dict[str, Exploration | None] = {}

    def get(self, term: A.Term) -> Exploration | None:
        text = format_term(term)
        if text not in self.cache:
            try:
                model, t = resolve_target(self.program, None, text)
            except RSError:
                self.cache[text] = None
            else:
                compiler = Compiler(model)
                node = compiler.term(t)
                try:
                    exp = explore(node, model, timed=self.timed,
                                  max_states=self.max_states, max_live=12, compiler=compiler)
                except RSError:
                    self.cache[text] = None
                else:
                    exp.states = []  # keep the LTS only: process states are large
                    self.cache[text] = exp
        return self.cache[text]


def check_law(law: Law, equivalences: Sequence[str] = EQUIVALENCE_ORDER, *,
              tier: str = "full", timed: bool = True, max_states: int = 3_000,
              limit: int = 120, seed: int = 0, budget: float = 60.0,
              progress: Callable[[str, int, int], None] | None = None,
              explorer: _Explorer | None = None) -> LawResult:
    """Check one law over the family (see the module doc)."""
    lhs, rhs = parse_term(law.lhs), parse_term(law.rhs)
    roles: dict[str, tuple[str, str, str]] = {}
    _roles(lhs, roles)
    _roles(rhs, roles)
    ex = explorer or _Explorer(timed, max_states)
    order = [e for e in EQUIVALENCE_ORDER if e in equivalences]
    verdicts = {e: Verdict(e, "equal") for e in order}
    found = {e: False for e in order}
    todo, ends = _instantiations(roles, tier, limit, seed) if roles else ([{}], {tier: 1})
    marks = {end: name for name, end in ends.items() if name != tier}
    tiers: dict[str, dict[str, str]] = {}
    began = time.process_time()  # CPU time: the budget does not shrink on a loaded machine
    wall = time.perf_counter()
    unchecked = 0
    for k, choice in enumerate(todo):
        if k in marks:
            tiers[marks[k]] = _so_far(verdicts, found, 0)
        if time.process_time() - began > budget:  # say so rather than run for ever
            unchecked = len(todo) - k
            for name, end in ends.items():
                if name != tier and end > k:
                    tiers[name] = _so_far(verdicts, found, end - k)
            break
        if progress is not None:
            progress(law.name, k, len(todo))
        left, right = _instantiate(lhs, choice, roles), _instantiate(rhs, choice, roles)
        a, b = ex.get(left), ex.get(right)
        if a is None or b is None:
            for v in verdicts.values():
                v.skipped += 1
            continue
        if not (a.complete and b.complete):  # a bound was hit: nothing can be concluded
            for v in verdicts.values():
                v.instances += 1
                v.inconclusive += 1
            continue
        incomplete = False
        equal_before = False  # a finer equivalence held: the coarser ones hold too
        for e in order:
            v = verdicts[e]
            v.instances += 1
            if found[e]:
                continue
            if equal_before:
                continue
            result = compare(a.lts, b.lts, e)
            if result.equal:
                equal_before = True
                if incomplete:
                    v.inconclusive += 1
                continue
            if incomplete:
                v.inconclusive += 1  # a difference inside a bounded part proves nothing
                continue
            found[e] = True
            w = result.witness
            assert w is not None
            v.verdict = "differ"
            v.counterexample = {
                "instance": {n: format_term(parse_term(instantiate_member(
                    t, n, roles[n][1], roles[n][2]))) for n, t in choice.items()},
                "lhs": format_term(left), "rhs": format_term(right),
                "trace": list(w.trace), "formula": w.formula,
                "holds_in": "lhs" if w.holds_in == 0 else "rhs",
                "explanation": w.explanation,
            }
        if all(found.values()):
            for name, end in ends.items():  # a counterexample of a smaller tier
                if name != tier and end > k:
                    tiers[name] = _so_far(verdicts, found, 0)
            break
    for e, v in verdicts.items():
        v.unchecked = unchecked
        if not found[e] and (v.inconclusive or unchecked):
            v.verdict = "inconclusive"
        if v.instances == 0 and not found[e]:
            v.verdict = "inconclusive"
    return LawResult(law, verdicts, timed, tiers, time.perf_counter() - wall)


def _so_far(verdicts: dict[str, Verdict], found: dict[str, bool], left: int) -> dict[str, str]:
    """Each equivalence's verdict if checking stopped here with ``left`` unchecked."""
    out = {}
    for e, v in verdicts.items():
        if found[e]:
            out[e] = "differ"
        elif v.inconclusive or left or v.instances == 0:
            out[e] = "inconclusive"
        else:
            out[e] = "equal"
    return out


def check_all(laws: Sequence[Law] = LAWS, **options: Any) -> list[LawResult]:
    """Check every law (same options as :func:`check_law`)."""
    explorer = _Explorer(options.get("timed", True), options.get("max_states", 3_000))
    return [check_law(law, explorer=explorer, **options) for law in laws]
