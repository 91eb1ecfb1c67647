"""The exact LTS comparison used by the hand-worked tests must be able to fail."""

from __future__ import annotations

from .helpers import explore, isomorphic, lts, tick_counts_at


def test_isomorphic_accepts_renamings_only() -> None:
    a = lts(["s", "t", "u"], [("s", "x", "t"), ("t", "y", "u")], ok=["u"])
    renamed = lts(["p", "q", "r"], [("p", "x", "r"), ("r", "y", "q")], ok=["q"])
    assert isomorphic(a, renamed)
    # another shape with the same labels, another status, another initial state
    assert not isomorphic(a, lts(["s", "t", "u"], [("s", "x", "t"), ("s", "y", "u")],
                                 ok=["u"]))
    assert not isomorphic(a, lts(["s", "t", "u"], [("s", "x", "t"), ("t", "y", "u")],
                                 abort=["u"]))
    assert not isomorphic(a, lts(["s", "t", "u"], [("s", "x", "t"), ("t", "y", "u")],
                                 ok=["u"], initial="t"))
    # same label multisets per state, different wiring
    d = lts(["s", "t", "u", "v"], [("s", "x", "t"), ("s", "x", "u"), ("t", "y", "v"),
                                   ("u", "z", "v")])
    e = lts(["s", "t", "u", "v"], [("s", "x", "t"), ("s", "x", "u"), ("t", "y", "v"),
                                   ("u", "z", "u")])
    assert isomorphic(d, d) and not isomorphic(d, e)


def test_isomorphic_sees_a_missing_tick() -> None:
    timed = explore("IN[a]<v>", True).lts
    untimed = explore("IN[a]<v>", False).lts
    assert not isomorphic(timed, untimed)


def test_tick_counts() -> None:
    r = explore("DELAY[2] ; OUT[b, 1]", True)
    assert tick_counts_at(r, "b") == {2}
    r = explore("RAN ; OUT[b, 1]", True)
    assert tick_counts_at(r, "b", limit=3) == {0, 1, 2, 3}
