"""Groote–Wijs O(m log n) branching bisimulation: agrees with the references, and the
counted work stays within c·(m + n)·log2(n + 2)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from equivalence_strategies import ltss
from hypothesis import given, settings
from hypothesis import strategies as st

from robotschemas.equivalence import branching_signature, naive_branching
from robotschemas.equivalence._kripke import kripke
from robotschemas.equivalence.groote_wijs import groote_wijs, groote_wijs_with_work
from robotschemas.semantics.lts import ABORT, LTS, OK, RUNNING

pytestmark = pytest.mark.usefixtures("backend")

TAU_HEAVY = ("a", "tau", "tau", "b")
WITH_TICKS = ("a", "tau", "tick", "b")

#: the work-bound constant; measured maxima are about 3.3 (random, 300 states) and
#: fall with size (about 2.0 at 30 000); a quadratic method exceeds it on the chains
WORK_CONSTANT = 5.0


@settings(max_examples=150, deadline=None)
@given(ltss(labels=TAU_HEAVY), st.booleans())
def test_agrees_with_naive_tau_heavy(lts: LTS, ignore: bool) -> None:
    want = naive_branching(lts, ignore_status=ignore).tolist()
    assert groote_wijs(lts, ignore_status=ignore).tolist() == want


@settings(max_examples=150, deadline=None)
@given(ltss(max_states=8, max_transitions=18, labels=WITH_TICKS), st.booleans())
def test_agrees_with_naive_with_ticks(lts: LTS, ignore: bool) -> None:
    want = naive_branching(lts, ignore_status=ignore).tolist()
    assert groote_wijs(lts, ignore_status=ignore).tolist() == want


@settings(max_examples=60, deadline=None)
@given(ltss(max_states=10, max_transitions=26, labels=TAU_HEAVY, quiet_ends=False))
def test_agrees_with_naive_when_ended_states_move(lts: LTS) -> None:
    for ignore in (False, True):
        want = naive_branching(lts, ignore_status=ignore).tolist()
        assert groote_wijs(lts, ignore_status=ignore).tolist() == want


def _random(n: int, m: int, labels: tuple[str, ...], seed: int, ended: bool = True) -> LTS:
    rng = np.random.default_rng(seed)
    status = (
        rng.choice([RUNNING] * 4 + [OK, ABORT], size=n) if ended else np.full(n, RUNNING)
    ).astype(np.int8)
    return LTS(
        labels,
        0,
        status,
        rng.integers(0, n, m),
        rng.integers(0, len(labels), m),
        rng.integers(0, n, m),
    )


def _tau_ladder(n: int) -> LTS:
    """0 -tau-> 1 -tau-> ... -tau-> n-1, state i also a or b to a sink: n + 1 classes,
    found one state at a time from the end."""
    edges = [(i, "tau", i + 1) for i in range(n - 1)]
    edges += [(i, "a" if i % 2 else "b", n) for i in range(n)]
    return LTS.from_edges(n + 1, edges)


def _a_chain(n: int) -> LTS:
    """i -a-> i+1 (the last does b), some tau steps along: every state its own class."""
    edges = [(i, "a", i + 1) for i in range(n - 1)] + [(n - 1, "b", n - 1)]
    edges += [(i, "tau", i + 1) for i in range(0, n - 1, 3)]
    return LTS.from_edges(n, edges)


def _blown_up(small: LTS, copies: int, seed: int) -> LTS:
    """Every state copied; each copy's transitions go to random copies of the targets."""
    rng = np.random.default_rng(seed)
    k = small.num_transitions
    src = np.repeat(small.src, copies) * copies + np.tile(np.arange(copies), k)
    dst = np.repeat(small.dst, copies) * copies + rng.integers(0, copies, k * copies)
    return LTS(
        small.labels,
        0,
        np.repeat(small.status, copies),
        src,
        np.repeat(small.lab, copies),
        dst.astype(np.int64),
    )


def _tau_cycles(n: int, seed: int) -> LTS:
    """Random LTS plus tau-rings of random length (collapsed by the preprocessing)."""
    base = _random(n, 2 * n, ("a", "b", "tau"), seed, ended=False)
    rng = np.random.default_rng(seed + 7)
    perm = rng.permutation(n)
    cut = np.sort(rng.choice(np.arange(1, n), size=n // 10, replace=False))
    src, dst = [], []
    for ring in np.split(perm, cut):
        if ring.size > 1:
            src.extend(ring.tolist())
            dst.extend(np.roll(ring, -1).tolist())
    tau = base.labels.index("tau")
    return LTS(
        base.labels,
        0,
        base.status,
        np.concatenate([base.src, src]).astype(np.int64),
        np.concatenate([base.lab, np.full(len(src), tau)]).astype(np.int64),
        np.concatenate([base.dst, dst]).astype(np.int64),
    )


LARGE = [
    pytest.param(lambda: _random(400, 1200, ("a", "b", "tau", "tau"), 1), id="random-400"),
    pytest.param(lambda: _random(3000, 9000, ("a", "b", "c", "tau"), 2), id="random-3000"),
    pytest.param(lambda: _random(1500, 2000, ("a", "tau", "tau", "tau"), 3), id="tau-rich"),
    pytest.param(lambda: _tau_ladder(120), id="tau-ladder"),
    pytest.param(lambda: _a_chain(1000), id="a-chain"),
    pytest.param(lambda: _tau_cycles(2000, 4), id="tau-cycles"),
    pytest.param(lambda: _blown_up(_random(200, 600, ("a", "b", "tau"), 5), 10, 6), id="blown-up"),
    pytest.param(
        lambda: _blown_up(_random(100, 300, ("a", "tau", "tau"), 7, ended=False), 20, 8),
        id="blown-up-tau",
    ),
]


@pytest.mark.parametrize("make", LARGE)
def test_agrees_with_signature_on_larger_systems(make: object) -> None:
    lts = make()  # type: ignore[operator]
    for ignore in (False, True):
        want = branching_signature(lts, ignore_status=ignore).tolist()
        assert groote_wijs(lts, ignore_status=ignore).tolist() == want


def test_blown_up_copies_collapse_to_the_small_quotient() -> None:
    small = _random(150, 450, ("a", "b", "tau"), 9)
    big = _blown_up(small, 10, 10)
    blocks_small = groote_wijs(small)
    blocks_big = groote_wijs(big)
    assert blocks_big.max() == blocks_small.max()
    assert (blocks_big.reshape(-1, 10) == blocks_big.reshape(-1, 10)[:, :1]).all()


@pytest.mark.parametrize(
    "family",
    [
        pytest.param(_tau_ladder, id="tau-ladder"),
        pytest.param(_a_chain, id="a-chain"),
        pytest.param(lambda n: _random(n, 3 * n, ("a", "b", "tau"), n, ended=False), id="random"),
    ],
)
def test_work_is_within_m_log_n(family: object) -> None:
    for n in (200, 2000):
        lts = family(n)  # type: ignore[operator]
        blocks, work = groote_wijs_with_work(lts)
        assert blocks.tolist() == groote_wijs(lts).tolist()
        size = lts.num_states + lts.num_transitions
        assert work <= WORK_CONSTANT * size * math.log2(lts.num_states + 2), (n, work)


def test_kripke_reduction_shares_intermediate_states() -> None:
    lts = LTS.from_edges(
        4,
        [(0, "a", 3), (1, "a", 3), (2, "b", 3), (0, "tau", 1), (1, "tau", 2)],
        status=[RUNNING, RUNNING, OK, RUNNING],
    )
    k = kripke(lts, False)
    assert k.n == 6  # x(a, 3) and x(b, 3)
    assert k.candidate.tolist().count(True) == 1  # 1 -tau-> 2 changes status: never inert
    assert k.initial.tolist()[:4] == [0, 0, 1, 0]
    assert k.initial[4] != k.initial[5]


def test_small_examples() -> None:
    # a + tau.b versus a + tau.b + b: not branching bisimilar
    lts = LTS.from_edges(
        8,
        [
            (0, "a", 2),
            (0, "tau", 1),
            (1, "b", 2),
            (4, "a", 2),
            (4, "tau", 5),
            (5, "b", 2),
            (4, "b", 2),
        ],
    )
    blocks = groote_wijs(lts)
    assert blocks[0] != blocks[4]
    # a tau-move that ends the process is not inert
    ends = LTS.from_edges(3, [(0, "tau", 1), (2, "a", 2)], status=[RUNNING, OK, RUNNING])
    assert groote_wijs(ends).tolist() == [0, 1, 2]
    assert groote_wijs(LTS.from_edges(1, [])).tolist() == [0]
    assert groote_wijs(
        LTS.from_edges(3, [], status=[OK, ABORT, RUNNING]), ignore_status=True
    ).tolist() == [0, 0, 1]


def test_bad_arguments() -> None:
    with pytest.raises(TypeError, match="lts must be an LTS"):
        groote_wijs("x")  # type: ignore[arg-type]
    with pytest.raises(TypeError, match="ignore_status must be a bool"):
        groote_wijs(LTS.from_edges(1, []), ignore_status=1)  # type: ignore[arg-type]
    bad = LTS(("a",), 0, np.zeros(2, dtype=np.int8), np.array([0]), np.array([0]), np.array([7]))
    with pytest.raises(ValueError, match=r"lts\.dst"):
        groote_wijs(bad)
    with pytest.raises(ValueError, match="no states"):
        groote_wijs_with_work(
            LTS(
                (),
                0,
                np.zeros(0, dtype=np.int8),
                np.zeros(0, np.int64),
                np.zeros(0, np.int64),
                np.zeros(0, np.int64),
            )
        )
