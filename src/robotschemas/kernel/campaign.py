"""Random plans run in the kernel and checked against the analyser (``rs conform``).

The two engines share the rule book and the lowering pass, but they represent a run
differently; a campaign of random plans is how their agreement is checked.  Each plan
is a random term over the primitives (``NULL``, ``STOP``, ``ABORT``, ``INF``, ``RAN``,
whole, zero and fractional ``DELAY``, ``IN``, ``OUT``) composed with every operator
(``#``, ``##``, networks, assemblages, ``;``, ``:``, ``::``, ``:;``), so Definition 7
sharing, same-step kills and zero-time loops are frequent.  It is run with a seed and
random scripted inputs until time 6, and its trace must be a behaviour of the
semantics.  ``tools/conform_campaign.py`` runs campaigns from the command line, and a
``slow`` test runs a small one.

Examples
--------
>>> import random
>>> plan = random_plan(random.Random(3), 2)
>>> isinstance(plan, str) and len(plan) > 0
True
"""

from __future__ import annotations

import random
from collections.abc import Iterator
from dataclasses import dataclass

from ..errors import RSError
from .conform import conforms
from .run import run

__all__ = ["LEAVES", "OPERATORS", "PORTS", "Verdict", "campaign", "check_plan",
           "random_inputs", "random_plan"]

#: the ports the plans use (undeclared ports have the domain {0, 1})
PORTS = "port a, b, x, y\n"
LEAVES = ("NULL", "STOP", "ABORT", "INF", "RAN", "DELAY[0]", "DELAY[1]", "DELAY[1.5]",
          "DELAY[2]", "IN[a]<v>", "IN[b]<w>", "OUT[x, 1]", "OUT[y, 0]")
OPERATORS = ("#", "##", ",", "[]", ";", ":", "::", ":;")


def random_plan(rng: random.Random, depth: int, leaves: tuple[str, ...] = LEAVES,
                operators: tuple[str, ...] = OPERATORS) -> str:
    """A random term of at most ``depth`` levels of operators."""
    if depth == 0 or rng.random() < 0.3:
        return rng.choice(leaves)
    op = rng.choice(operators)
    left = random_plan(rng, depth - 1, leaves, operators)
    right = random_plan(rng, depth - 1, leaves, operators)
    if op == ",":
        return f"({left}, {right})"
    if op == "[]":
        return f"[{left}, {right}]"
    return f"({left} {op} {right})"


def random_inputs(rng: random.Random, plan: str) -> list[str]:
    """Scripted environment writes (``PORT=VALUE@TIME``) for the inputs ``plan`` reads."""
    out = []
    for port in ("a", "b"):
        if f"IN[{port}]" in plan:
            for _ in range(rng.randint(0, 3)):
                out.append(f"{port}={rng.randint(0, 1)}@{rng.choice((0, 0.5, 1, 1.5, 2.5))}")
    return out


@dataclass(frozen=True)
class Verdict:
    """One plan of a campaign: its run's status and whether the run conforms (None:
    the analyser could not decide within the bound)."""

    plan: str
    seed: int
    inputs: tuple[str, ...]
    status: str
    conforms: bool | None
    message: str


def check_plan(plan: str, seed: int, inputs: list[str], *, until: float = 6.0,
               max_states: int = 5000, max_live: int = 200, timeout: float = 10.0
               ) -> Verdict | None:
    """Run ``plan`` and check its trace (within the bounds: past one the verdict is
    undecided); None when the checker rejects the plan."""
    try:
        r = run(PORTS, term=plan, seed=seed, until=until, inputs=inputs,
                max_instant_steps=20_000, max_events=20_000)
    except RSError:
        return None  # a plan the checker rejects (e.g. a port used both ways)
    verdict = conforms(PORTS, None, r.trace, term=plan, max_states=max_states,
                       max_live=max_live, timeout=timeout)
    return Verdict(plan, seed, tuple(inputs), r.status, verdict.conforms, verdict.message)


def campaign(seed: int, count: int, depth: int = 4, max_states: int = 5000
             ) -> Iterator[Verdict]:
    """``count`` random plans from ``seed``, each run and checked."""
    rng = random.Random(seed)
    for i in range(count):
        plan = random_plan(rng, depth)
        inputs = random_inputs(rng, plan)
        v = check_plan(plan, i, inputs, max_states=max_states)
        if v is not None:
            yield v
