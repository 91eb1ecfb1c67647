"""Batched O(m log n) Paige–Tarjan (``strong_hopcroft``): agreement and work bound."""

from __future__ import annotations

import math
import sys
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from equivalence_strategies import ltss
from hypothesis import given, settings
from hypothesis import strategies as st

from robotschemas.equivalence import naive_strong, paige_tarjan, strong_signature
from robotschemas.equivalence.hopcroft import (
    HAND_OVER_ROUNDS,
    strong_hopcroft,
    strong_hopcroft_stats,
)
from robotschemas.semantics.lts import LTS, OK

pytestmark = pytest.mark.usefixtures("backend")


def random_lts(n: int, seed: int) -> LTS:
    return _generators().random_lts(n, seed)  # type: ignore[no-any-return]


def blown_up_lts(n: int, seed: int) -> tuple[LTS, LTS]:
    return _generators().blown_up_lts(n, seed)  # type: ignore[no-any-return]


def _generators() -> Any:
    """The benchmark's seeded generators (``bench/_lts_gen.py``)."""
    bench = str(Path(__file__).resolve().parents[2] / "bench")
    if bench not in sys.path:
        sys.path.insert(0, bench)
    import _lts_gen

    return _lts_gen


def chain(n: int) -> LTS:
    """``0 -a-> 1 -a-> ... -a-> n-1``: every round splits off one state."""
    s = np.arange(n - 1, dtype=np.int64)
    return LTS(("a",), 0, np.zeros(n, dtype=np.int8), s, np.zeros(n - 1, dtype=np.int64), s + 1)


@settings(max_examples=150, deadline=None)
@given(ltss(), st.booleans(), st.integers(0, 2**40))
def test_agrees_with_naive(lts: LTS, ignore: bool, seed: int) -> None:
    want = naive_strong(lts, ignore_status=ignore).tolist()
    assert strong_hopcroft(lts, ignore_status=ignore, seed=seed).tolist() == want


@settings(max_examples=60, deadline=None)
@given(ltss(max_states=10, max_transitions=25), st.booleans())
def test_weak_hash_still_exact(lts: LTS, ignore: bool) -> None:
    blocks, _ = strong_hopcroft_stats(lts, ignore_status=ignore, hash_bits=1)
    assert blocks.tolist() == naive_strong(lts, ignore_status=ignore).tolist()


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_agrees_on_larger_random_systems(seed: int) -> None:
    lts = random_lts(3000, seed)
    want = strong_signature(lts).tolist()
    assert paige_tarjan(lts).tolist() == want
    assert strong_hopcroft(lts).tolist() == want
    assert strong_hopcroft(lts, ignore_status=True, seed=seed).tolist() == want


@pytest.mark.parametrize("seed", [1, 2])
def test_agrees_on_blown_up_systems(seed: int) -> None:
    big, small = blown_up_lts(4000, seed)
    got = strong_hopcroft(big)
    assert got.tolist() == strong_signature(big).tolist() == paige_tarjan(big).tolist()
    assert int(got.max()) + 1 == int(strong_hopcroft(small).max()) + 1


def test_statuses_split_random_systems() -> None:
    lts = random_lts(2000, 7)
    status = np.random.default_rng(7).integers(0, 3, size=lts.num_states).astype(np.int8)
    lts = LTS(lts.labels, 0, status, lts.src, lts.lab, lts.dst)
    for ignore in (False, True):
        want = strong_signature(lts, ignore_status=ignore).tolist()
        assert strong_hopcroft(lts, ignore_status=ignore).tolist() == want


def test_forced_collisions_restart_and_stay_exact() -> None:
    restarts = 0
    for seed in range(4):
        lts = random_lts(300, seed)
        blocks, stats = strong_hopcroft_stats(lts, seed=seed, hash_bits=1)
        assert blocks.tolist() == strong_signature(lts).tolist()
        restarts += stats.restarts
    assert restarts > 0  # the exact check caught merged key sets and refinement resumed
    _, stats = strong_hopcroft_stats(random_lts(300, 0))
    assert stats.restarts == 0


def test_small_cases() -> None:
    one = LTS(("a",), 0, np.zeros(1, dtype=np.int8), *(np.zeros(0, dtype=np.int64),) * 3)
    assert strong_hopcroft(one).tolist() == [0]
    loops = LTS.from_edges(3, [(0, "a", 0), (1, "a", 2), (2, "a", 1)], status=[0, 0, OK])
    assert strong_hopcroft(loops).tolist() == [0, 1, 2]
    assert strong_hopcroft(chain(50)).tolist() == list(range(50))


def test_validation() -> None:
    lts = LTS.from_edges(2, [(0, "a", 1)])
    with pytest.raises(TypeError, match="lts must be an LTS"):
        strong_hopcroft("not an lts")  # type: ignore[arg-type]
    with pytest.raises(TypeError, match="ignore_status"):
        strong_hopcroft(lts, ignore_status=1)  # type: ignore[arg-type]
    with pytest.raises(TypeError, match="seed"):
        strong_hopcroft(lts, seed="0")  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="hash_bits"):
        strong_hopcroft_stats(lts, hash_bits=0)
    with pytest.raises(TypeError, match="hash_bits"):
        strong_hopcroft_stats(lts, hash_bits=2.5)  # type: ignore[arg-type]
    bad = LTS(("a",), 0, np.zeros(2, dtype=np.int8), *(np.array([0, 5]),) * 3)
    with pytest.raises(ValueError, match="outside"):
        strong_hopcroft(bad)


@pytest.mark.parametrize(
    ("family", "sizes"),
    [
        ("random", (300, 3000, 30000)),
        ("blown-up", (300, 3000, 30000)),
        ("chain", (30, 300, 3000)),
    ],
)
def test_work_is_within_m_log_n(family: str, sizes: tuple[int, ...]) -> None:
    # each state is gathered only inside a splitter at most half the size of the
    # constellation it leaves, so at most log2(n) times; so is each transition
    for size in sizes:
        if family == "random":
            lts = random_lts(size, 5)
        elif family == "blown-up":
            lts = blown_up_lts(size, 5)[0]
        else:
            lts = chain(size)
        n, m = lts.num_states, lts.num_transitions
        blocks, stats = strong_hopcroft_stats(lts, hand_over=0)  # the batched part alone
        assert stats.restarts == 0
        assert stats.gathered_transitions <= m * math.log2(n + 2)
        assert stats.gathered_states <= n * math.log2(n + 2)
        assert stats.rounds <= int(blocks.max()) + 1
        if family == "chain":
            assert stats.rounds == n - 1


@settings(max_examples=60, deadline=None)
@given(ltss(max_states=12, max_transitions=30))
def test_handing_over_to_paige_tarjan_gives_the_same_classes(lts: LTS) -> None:
    blocks, stats = strong_hopcroft_stats(lts, hand_over=1)
    assert blocks.tolist() == paige_tarjan(lts).tolist() == naive_strong(lts).tolist()
    assert stats.handed_over == stats.rounds  # after its first round, if it had one


def test_a_long_chain_is_handed_over_and_stays_cheap() -> None:
    n = 20_000
    lts = LTS(("a",), 0, np.zeros(n, dtype=np.int8), np.arange(n - 1),
              np.zeros(n - 1, dtype=np.int64), np.arange(1, n))
    blocks, stats = strong_hopcroft_stats(lts)
    assert blocks.tolist() == list(range(n))
    assert 0 < stats.handed_over == stats.rounds <= max(HAND_OVER_ROUNDS, 2 * n // 100) + 1
    never, slow = strong_hopcroft_stats(lts, hand_over=0)
    assert never.tolist() == blocks.tolist() and slow.handed_over == 0
    assert slow.rounds == n - 1


@settings(max_examples=40, deadline=None)
@given(ltss(max_states=12, max_transitions=30), st.randoms(use_true_random=False))
def test_refining_from_any_partition_between_status_and_bisimilarity(
        lts: LTS, rnd: Any) -> None:
    from robotschemas.equivalence._common import status_classes
    from robotschemas.equivalence.partition import refine_from

    exact = naive_strong(lts)
    status = status_classes(lts, False)
    # merge some classes of the same status: still coarser than bisimilarity
    merged = {b: b for b in set(exact.tolist())}
    for b in sorted(merged):
        same = [c for c in sorted(merged) if status[exact.tolist().index(c)] ==
                status[exact.tolist().index(b)]]
        merged[b] = rnd.choice(same)
    start = np.array([merged[b] for b in exact.tolist()])
    assert refine_from(lts, start).tolist() == exact.tolist()
