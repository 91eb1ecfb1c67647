"""Timeline labels (viz/timeline.py): placed apart, or counted as left out."""

from __future__ import annotations

import itertools
from pathlib import Path

from hypothesis import given, settings
from hypothesis import strategies as st

from robotschemas.kernel import run
from robotschemas.viz.timeline import draw_timeline, place_labels


@settings(max_examples=100, deadline=None)
@given(st.lists(st.tuples(st.floats(0, 10, allow_nan=False), st.text("ab=1", min_size=1,
                                                                      max_size=6)),
                max_size=30),
       st.floats(0.001, 1.0), st.integers(1, 4))
def test_labels_on_one_level_never_overlap(items: list[tuple[float, str]], per_char: float,
                                           levels: int) -> None:
    placed, dropped = place_labels(items, per_char, levels)
    assert len(placed) + dropped == len(items)
    rest = list(items)
    for t, x, _ in placed:  # every placed label is one of the items, once
        rest.remove((t, x))
    for level in range(levels):
        spans = sorted((t, t + len(x) * per_char) for t, x, lv in placed if lv == level)
        for (_, end), (start, _) in itertools.pairwise(spans):
            assert end <= start
    assert all(0 <= lv < levels for _, _, lv in placed)


def test_two_outputs_at_one_time_get_two_levels() -> None:
    placed, dropped = place_labels([(1.0, "q!1"), (1.0, "r!1")], 0.01)
    assert dropped == 0 and sorted(lv for _, _, lv in placed) == [0, 1]


def test_a_busy_row_is_drawn_with_labels_left_out(tmp_path: Path) -> None:
    inputs = [f"a={k % 9}@{1 + k * 0.01:.2f}" for k in range(30)]
    r = run("port a: 0..9, q: 0..9\nServer = IN[a]<v> :: OUT[q, v]", "Server",
            inputs=inputs, until=3)
    path = tmp_path / "busy.svg"
    draw_timeline(r.trace, path)
    text = path.read_text()
    assert "labels left out where they would overlap" in text
