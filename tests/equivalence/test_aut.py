"""Aldebaran .aut input and output."""

from __future__ import annotations

import io
from pathlib import Path

import pytest
from equivalence_strategies import ltss, same_lts
from hypothesis import given, settings

from robotschemas.equivalence import AutFormatError, read_aut, write_aut
from robotschemas.semantics.lts import ABORT, LTS, OK


@settings(max_examples=80, deadline=None)
@given(ltss(labels=("a?1", "b!0", "c.1", "tau", "tick"), quiet_ends=True))
def test_round_trip(lts: LTS) -> None:
    buf = io.StringIO()
    write_aut(lts, buf)
    back = read_aut(io.StringIO(buf.getvalue()))
    assert same_lts(lts, back)


def test_round_trip_through_a_file(tmp_path: Path) -> None:
    lts = LTS.from_edges(3, [(0, "a?1", 1), (0, "tau", 2)], status=[0, OK, ABORT])
    path = tmp_path / "x.aut"
    write_aut(lts, path)
    assert path.read_text().splitlines() == [
        "des (0, 4, 3)",
        '(0,"a?1",1)',
        '(0,"tau",2)',
        '(1,"ok",1)',
        '(2,"abort",2)',
    ]
    assert same_lts(read_aut(str(path)), lts)


def test_unquoted_labels_and_cadp_tau() -> None:
    text = "des (1, 3, 3)\n(1, i, 0)\n(0, a !1 !2, 2)\n(2,ok,2)\n\n"
    lts = read_aut(io.StringIO(text))
    assert lts.initial == 1
    assert sorted(lts.transitions()) == [(0, "a !1 !2", 2), (1, "tau", 0)]
    assert lts.status.tolist() == [0, 0, OK]


@pytest.mark.parametrize(
    ("text", "line", "message"),
    [
        ("", 1, "no 'des' header"),
        ("hello\n", 1, "expected 'des"),
        ('des (0, 1, 2)\n(0,"a",1\n', 2, "expected '\\(source"),
        ('des (0, 1, 2)\n(0,"a")\n', 2, "three fields"),
        ('des (0, 1, 2)\n(x,"a",1)\n', 2, "integers"),
        ('des (0, 1, 2)\n(0,"a",5)\n', 2, "out of range"),
        ('des (0, 2, 2)\n(0,"a",1)\n', 2, "announces 2 transitions"),
        ("des (3, 0, 2)\n", 1, "initial state 3"),
        ("des (0, 0, 0)\n", 1, "at least one state"),
        ('des (0, 1, 2)\n(0,"a,1)\n', 2, "badly quoted"),
        ('des (0, 2, 2)\n(1,"ok",1)\n(1,"abort",1)\n', 3, "both ok and abort"),
    ],
)
def test_malformed_files(text: str, line: int, message: str) -> None:
    with pytest.raises(AutFormatError, match=message) as info:
        read_aut(io.StringIO(text))
    assert info.value.line == line
    assert str(info.value).startswith(f"line {line}:")
    assert isinstance(info.value, ValueError)


def test_unwritable_labels() -> None:
    with pytest.raises(ValueError, match="reserved"):
        write_aut(LTS.from_edges(1, [(0, "ok", 0)]), io.StringIO())
    with pytest.raises(ValueError, match="cannot be written"):
        write_aut(LTS.from_edges(1, [(0, 'say "hi"', 0)]), io.StringIO())
    with pytest.raises(TypeError, match="path_or_file"):
        write_aut(LTS.from_edges(1, []), 42)  # type: ignore[arg-type]
    with pytest.raises(TypeError, match="path_or_file"):
        read_aut(42)
