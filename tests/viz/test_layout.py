"""The layered layout of the LTS page."""

from __future__ import annotations

from collections import deque

from hypothesis import given
from hypothesis import strategies as st

from robotschemas.viz.web.layout import DX, DY, layered


@st.composite
def graphs(draw: st.DrawFn) -> tuple[int, list[tuple[int, int]]]:
    n = draw(st.integers(1, 30))
    edges = draw(st.lists(st.tuples(st.integers(0, n - 1), st.integers(0, n - 1)),
                          max_size=3 * n))
    return n, edges


@given(graphs())
def test_states_sit_in_layers_by_distance_and_never_overlap(g: tuple[int, list]) -> None:
    n, edges = g
    pos, width, height = layered(n, 0, edges)
    assert len(set(pos)) == n  # no two states in one place
    succ: list[list[int]] = [[] for _ in range(n)]
    for s, d in edges:
        succ[s].append(d)
    depth = {0: 0}
    queue = deque([0])
    while queue:
        s = queue.popleft()
        for d in succ[s]:
            if d not in depth:
                depth[d] = depth[s] + 1
                queue.append(d)
    for s in range(n):
        if s in depth:
            assert pos[s][1] == depth[s] * DY
        else:
            assert pos[s][1] == (max(depth.values()) + 1) * DY
    assert all(0 <= x <= width and 0 <= y <= height for x, y in pos)
    assert all(x % 1 == 0 for x, _ in pos) and width % DX == 0
    assert layered(n, 0, edges) == (pos, width, height)  # deterministic


def test_the_barycentre_sweeps_undo_a_crossing() -> None:
    # breadth first finds 3 before 4, but 3 is also below 2: 1 -> 4 and 2 -> 3 would
    # cross unless 4 goes first
    edges = [(0, 1), (0, 2), (1, 3), (1, 4), (2, 3)]
    pos, _, _ = layered(5, 0, edges)
    assert pos[1][0] < pos[2][0] and pos[4][0] < pos[3][0]
