"""Strong bisimulation: all implementations agree with the naive fixpoint."""

from __future__ import annotations

import numpy as np
import pytest
from equivalence_strategies import ltss, same_lts
from hypothesis import given, settings

from robotschemas.equivalence import (
    compare,
    kanellakis_smolka,
    minimize,
    naive_strong,
    paige_tarjan,
    partition,
    quotient,
    strong_signature,
)
from robotschemas.semantics.lts import ABORT, LTS, OK

pytestmark = pytest.mark.usefixtures("backend")


@settings(max_examples=150, deadline=None)
@given(ltss(), ltss(max_states=4).map(lambda x: x.num_states % 2 == 0))
def test_all_strong_methods_agree_with_naive(lts: LTS, ignore: bool) -> None:
    want = naive_strong(lts, ignore_status=ignore).tolist()
    assert paige_tarjan(lts, ignore_status=ignore).tolist() == want
    assert strong_signature(lts, ignore_status=ignore).tolist() == want
    assert strong_signature(lts, ignore_status=ignore, seed=12345).tolist() == want
    assert kanellakis_smolka(lts, ignore_status=ignore).tolist() == want


@settings(max_examples=60, deadline=None)
@given(ltss(max_states=12, max_transitions=30, quiet_ends=True))
def test_bigger_systems_agree(lts: LTS) -> None:
    want = naive_strong(lts).tolist()
    assert paige_tarjan(lts).tolist() == want
    assert strong_signature(lts).tolist() == want


@settings(max_examples=80, deadline=None)
@given(ltss())
def test_minimisation_is_idempotent_and_bisimilar(lts: LTS) -> None:
    small = minimize(lts)
    again = minimize(small)
    assert same_lts(small, again)
    assert small.num_states == int(partition(lts).max()) + 1
    result = compare(lts, small, "strong")
    assert result.equal and result.witness is None


def test_status_is_respected() -> None:
    lts = LTS.from_edges(3, [(0, "a", 1), (0, "a", 2)], status=[0, OK, ABORT])
    assert partition(lts).tolist() == [0, 1, 2]
    assert partition(lts, ignore_status=True).tolist() == [0, 1, 1]
    assert minimize(lts, ignore_status=True).num_states == 2


def test_tau_is_an_ordinary_label_for_strong() -> None:
    tau_a = LTS.from_edges(3, [(0, "tau", 1), (1, "a", 2)])
    a = LTS.from_edges(2, [(0, "a", 1)])
    assert not compare(tau_a, a, "strong").equal


def test_blown_up_system_collapses_to_the_small_one() -> None:
    rng = np.random.default_rng(7)
    n, copies = 40, 5
    labels = ["a", "b", "tau"]
    small_edges = [
        (s, labels[int(rng.integers(3))], int(rng.integers(n))) for s in range(n) for _ in range(2)
    ]
    small = LTS.from_edges(n, small_edges)
    big_edges = [
        (s * copies + c, a, t * copies + int(rng.integers(copies)))
        for s, a, t in small_edges
        for c in range(copies)
    ]
    big = LTS.from_edges(n * copies, big_edges)
    k = int(partition(small).max()) + 1
    for method in ("signature", "paige-tarjan", "kanellakis-smolka"):
        assert int(partition(big, method=method).max()) + 1 == k


def test_quotient_rejects_mixed_blocks() -> None:
    lts = LTS.from_edges(2, [], status=[0, OK])
    with pytest.raises(ValueError, match="running state and an ended state"):
        quotient(lts, [0, 0])
    with pytest.raises(ValueError, match="blocks must be 2 integers"):
        quotient(lts, [0])


def test_quotient_of_ok_abort_block_under_ignore_status() -> None:
    lts = LTS.from_edges(3, [(0, "a", 1), (0, "a", 2)], status=[0, ABORT, OK])
    q = quotient(lts, partition(lts, ignore_status=True))
    assert q.num_states == 2 and q.status.tolist() == [0, OK]


def test_a_hash_collision_cannot_spoil_the_result(monkeypatch: pytest.MonkeyPatch) -> None:
    from robotschemas.equivalence import branching, naive_branching, signature

    real = signature.set_hash
    seeds: list[int] = []

    def colliding(seg, key, count, seed):  # type: ignore[no-untyped-def]
        seeds.append(seed)
        return real(seg, key, count, seed) if seed else np.zeros(count, dtype=np.uint64)

    monkeypatch.setattr(signature, "set_hash", colliding)
    monkeypatch.setattr(branching, "set_hash", colliding)
    lts = LTS.from_edges(
        5, [(0, "a", 1), (1, "b", 2), (3, "a", 4), (0, "tau", 3)], status=[0, 0, OK, 0, 0]
    )
    assert strong_signature(lts).tolist() == naive_strong(lts).tolist()
    assert any(seeds), "the exact check should have forced a new seed"
    seeds.clear()
    assert branching.branching_signature(lts).tolist() == naive_branching(lts).tolist()
    assert any(seeds)


def test_benchmark_generators() -> None:
    import sys
    from pathlib import Path

    sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "bench"))
    from _lts_gen import blown_up_lts, random_lts

    lts = random_lts(500, 3)
    assert lts.num_transitions == 3 * lts.num_states <= 1500
    big, small = blown_up_lts(500, 4)
    assert big.num_states == 10 * small.num_states
    assert int(partition(big).max()) == int(partition(small).max())
    assert int(paige_tarjan(big).max()) == int(paige_tarjan(small).max())
