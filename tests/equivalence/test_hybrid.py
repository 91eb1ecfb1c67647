"""The branching default: signature rounds handed over to Groote–Wijs.

Groote–Wijs must refine any partition between the status classes and branching
bisimilarity to bisimilarity (the hand-over relies on it), and the hybrid must agree
with the naive fixpoint for every round budget, on both backends.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest
from equivalence_strategies import ltss
from hypothesis import given, settings
from hypothesis import strategies as st

from robotschemas.equivalence import METHODS, branching_signature, minimize, naive_branching
from robotschemas.equivalence._common import canonical, status_classes
from robotschemas.equivalence.branching import collapse_tau_cycles, refine_rounds
from robotschemas.equivalence.groote_wijs import refine_collapsed
from robotschemas.equivalence.hybrid import branching_hybrid
from robotschemas.errors import RSError
from robotschemas.semantics.lts import LTS

pytestmark = pytest.mark.usefixtures("backend")

TAU_HEAVY = ("a", "tau", "tau", "b")
WITH_TICKS = ("a", "tau", "tick", "b")


@settings(max_examples=120, deadline=None)
@given(ltss(max_states=9, max_transitions=22, labels=TAU_HEAVY), st.booleans(),
       st.integers(0, 3))
def test_every_budget_agrees_with_naive(lts: LTS, ignore: bool, rounds: int) -> None:
    want = naive_branching(lts, ignore_status=ignore).tolist()
    assert branching_hybrid(lts, ignore_status=ignore, rounds=rounds).tolist() == want


@settings(max_examples=60, deadline=None)
@given(ltss(max_states=9, max_transitions=22, labels=WITH_TICKS, quiet_ends=False))
def test_default_budget_agrees_with_naive(lts: LTS) -> None:
    assert branching_hybrid(lts).tolist() == naive_branching(lts).tolist()


@settings(max_examples=100, deadline=None)
@given(ltss(max_states=10, max_transitions=24, labels=TAU_HEAVY), st.booleans(),
       st.randoms(use_true_random=False))
def test_groote_wijs_from_any_partition_between_status_and_bisimilarity(
    lts: LTS, ignore: bool, rnd: Any
) -> None:
    small, _ = collapse_tau_cycles(lts, ignore)
    exact = naive_branching(small, ignore_status=ignore).tolist()
    status = status_classes(small, ignore).tolist()
    first = {b: exact.index(b) for b in set(exact)}
    # merge some classes of the same status: still coarser than bisimilarity
    merged = {b: rnd.choice([c for c in first if status[first[c]] == status[first[b]]])
              for b in sorted(first)}
    start = canonical(np.array([merged[b] for b in exact], dtype=np.int64))
    blocks, work = refine_collapsed(small, ignore, start)
    assert canonical(blocks).tolist() == exact
    assert work > 0


def test_a_tau_ladder_is_handed_over() -> None:
    n = 300
    edges = [(i, "tau", i + 1) for i in range(n - 1)]
    edges += [(i, "a" if i % 2 else "b", n) for i in range(n)]
    lts = LTS.from_edges(n + 1, edges)
    small, _ = collapse_tau_cycles(lts, False)
    blk, stable = refine_rounds(small, False, 0, 5)
    assert not stable and int(blk.max()) + 1 < n
    want = branching_signature(lts).tolist()
    assert want == [*range(n), n]  # every rung its own class
    assert branching_hybrid(lts, rounds=5).tolist() == want
    assert branching_hybrid(lts).tolist() == want


def test_it_is_the_branching_default() -> None:
    assert next(iter(METHODS["branching"])) == "hybrid"
    lts = LTS.from_edges(3, [(0, "tau", 1), (1, "a", 2)])
    assert minimize(lts, "branching").num_states == 2


@pytest.mark.parametrize("rounds", [-1, True, 1.5])
def test_bad_budgets(rounds: object) -> None:
    with pytest.raises(RSError, match="rounds"):
        branching_hybrid(LTS.from_edges(1, []), rounds=rounds)  # type: ignore[arg-type]
