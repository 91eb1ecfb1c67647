"""The native core against the Python and numpy code it mirrors, on generated LTSs.

Each function of the core is called through its Python caller twice, once inside
:func:`~robotschemas.equivalence._accel.pure_python`, and the answers must be equal
(block numbers canonical, so equal lists mean equal partitions).  The bindings' own
argument checks are tested too: a bad call is a ValueError, never a crash.
"""

from __future__ import annotations

import numpy as np
import pytest
from equivalence_strategies import ltss
from hypothesis import given, settings
from hypothesis import strategies as st

from robotschemas.equivalence import _accel
from robotschemas.equivalence._common import canonical, reachable, status_classes
from robotschemas.equivalence.branching import tau_sccs
from robotschemas.equivalence.groote_wijs import groote_wijs_with_work
from robotschemas.equivalence.partition import refine_from
from robotschemas.semantics.lts import LTS, RUNNING

pytestmark = pytest.mark.skipif(not _accel.available(), reason="native core not built")

TAU_HEAVY = ("a", "tau", "tau", "b")


def _both(call: object, *args: object) -> tuple[object, object]:
    fast = call(*args)  # type: ignore[operator]
    with _accel.pure_python():
        slow = call(*args)  # type: ignore[operator]
    return fast, slow


def _random(n: int, m: int, labels: tuple[str, ...], seed: int) -> LTS:
    rng = np.random.default_rng(seed)
    return LTS(
        labels,
        int(rng.integers(0, n)),
        np.full(n, RUNNING, dtype=np.int8),
        rng.integers(0, n, m),
        rng.integers(0, len(labels), m),
        rng.integers(0, n, m),
    )


@settings(max_examples=150, deadline=None)
@given(ltss(max_states=10, max_transitions=30))
def test_reachable_and_sccs(lts: LTS) -> None:
    fast, slow = _both(reachable, lts)
    assert np.asarray(fast).tolist() == np.asarray(slow).tolist()
    fast, slow = _both(tau_sccs, lts.num_states, lts.src, lts.dst)
    assert canonical(np.asarray(fast)).tolist() == canonical(np.asarray(slow)).tolist()


@settings(max_examples=150, deadline=None)
@given(ltss(max_states=10, max_transitions=30), st.booleans())
def test_paige_tarjan_from_the_status_partition(lts: LTS, ignore: bool) -> None:
    fast, slow = _both(refine_from, lts, status_classes(lts, ignore))
    assert np.asarray(fast).tolist() == np.asarray(slow).tolist()


@settings(max_examples=100, deadline=None)
@given(ltss(max_states=10, max_transitions=30), st.data())
def test_paige_tarjan_from_any_partition(lts: LTS, data: st.DataObject) -> None:
    start = np.asarray(
        data.draw(st.lists(st.integers(0, 2), min_size=lts.num_states, max_size=lts.num_states)),
        dtype=np.int64,
    )
    fast, slow = _both(refine_from, lts, canonical(start))
    assert np.asarray(fast).tolist() == np.asarray(slow).tolist()


@settings(max_examples=150, deadline=None)
@given(ltss(max_states=10, max_transitions=30, labels=TAU_HEAVY), st.booleans())
def test_groote_wijs_blocks_and_work(lts: LTS, ignore: bool) -> None:
    (fast, fast_work), (slow, slow_work) = _both(  # type: ignore[misc]
        lambda x: groote_wijs_with_work(x, ignore_status=ignore), lts
    )
    assert fast.tolist() == slow.tolist()
    assert fast_work > 0 and slow_work > 0


@pytest.mark.parametrize("seed", range(4))
def test_larger_random_systems(seed: int) -> None:
    labels = ("a", "b", "tau", "tau") if seed % 2 else ("a", "b", "c", "tau")
    lts = _random(3000, 7000, labels, seed)
    fast, slow = _both(refine_from, lts, status_classes(lts, False))
    assert np.asarray(fast).tolist() == np.asarray(slow).tolist()
    fast, slow = _both(lambda x: groote_wijs_with_work(x)[0], lts)
    assert np.asarray(fast).tolist() == np.asarray(slow).tolist()
    fast, slow = _both(tau_sccs, lts.num_states, lts.src, lts.dst)
    assert canonical(np.asarray(fast)).tolist() == canonical(np.asarray(slow)).tolist()


def test_bad_calls_are_value_errors() -> None:
    core = _accel.native()
    assert core is not None
    src = np.array([0, 1], dtype=np.int64)
    far = np.array([0, 5], dtype=np.int64)
    with pytest.raises(ValueError, match="outside"):
        core.reachable(0, src, far, np.empty(2, dtype=np.bool_))
    with pytest.raises(ValueError, match="initial"):
        core.reachable(3, src, src, np.empty(2, dtype=np.bool_))
    with pytest.raises(ValueError, match="items"):
        core.sccs(src, src[:1], np.empty(2, dtype=np.int64))
    with pytest.raises(TypeError):
        core.sccs(src, src, b"readonly")
    with pytest.raises(ValueError):
        core.paige_tarjan(1, src, src, src, np.zeros(2, dtype=np.int64), np.empty(2, np.int64))
    table = np.frombuffer(b'"a"', dtype=np.uint8)
    with pytest.raises(ValueError, match="outside"):
        core.aut_lines(src, src, src, table, np.array([0, 3], dtype=np.int64))
    with pytest.raises(ValueError, match="negative"):
        core.aut_lines(-src, src * 0, src, table, np.array([0, 3], dtype=np.int64))


def test_the_switch() -> None:
    assert _accel.native() is not None
    with _accel.pure_python():
        assert _accel.native() is None
    assert _accel.native() is not None


@pytest.mark.parametrize("seed", range(3))
def test_the_aut_writer(seed: int) -> None:
    from robotschemas.equivalence._aut_write import CHUNK, aut_chunks

    rng = np.random.default_rng(seed)
    m = CHUNK + 17 if seed == 0 else 500
    src = rng.integers(0, 10 ** rng.integers(1, 18, m), dtype=np.int64)
    dst = rng.integers(0, 10**12, m, dtype=np.int64)
    labels = ("a", "tau", "i?x", "lab with spaces", "")
    lab = rng.integers(0, len(labels), m)
    fast, slow = _both(lambda: b"".join(aut_chunks(3, 10**18, src, lab, dst, labels)))
    assert fast == slow
